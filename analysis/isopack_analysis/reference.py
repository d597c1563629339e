# SPDX-License-Identifier: GPL-2.0-only
"""Paper II's reported values (Agnolin & Roux, PRE 76, 061303; doc/model.md section 7), in one place."""

# Table I: initial states. Each entry: (value, one standard deviation or None when not given).
TABLE_I = {
    "A": {"P": 10e3, "phi": (0.6370, 0.0002), "zstar": (6.074, 0.0015), "x0": (0.013, 0.002),
          "Z2": (1.53, None), "M1": (0.0, None), "M2": (0.0, None)},
    "B": {"P": 1e3, "phi": (0.6271, 0.0002), "zstar": (5.80, 0.007), "x0": (0.0195, 0.0002),
          "Z2": (1.52, None), "M1": (0.016, None), "M2": (0.018, None)},
    "C": {"P": 10e3, "phi": (0.635, 0.002), "zstar": (4.56, 0.03), "x0": (0.133, 0.005),
          "Z2": (1.65, None), "M1": (0.135, None), "M2": (0.181, None)},
    "D": {"P": 1e3, "phi": (0.5923, 0.0006), "zstar": (4.546, 0.009), "x0": (0.111, 0.004),
          "Z2": (1.58, None), "M1": (0.160, None), "M2": (0.217, None)},
}
# Series A0 starts from A's state.
TABLE_I["A0"] = TABLE_I["A"]

ASSEMBLING = {
    "A": "frictionless compression (mu = 0)",
    "B": "compression with mu0 = 0.02 (lubricated)",
    "C": "idealised vibration",
    "D": "direct compression with mu = 0.3",
    "A0": "state A, cycled with mu = 0",
}

# Section III B: numbers reported along the cycle (P up to 100 MPa and back), for the cycle landmarks
# the drivers print (analysis/isopack_analysis/report/landmarks.py).
CYCLE = {
    "max_pressure": 100e6,
    "zstar_at_max": {"A": 7.3, "C": 7.3},
    "x0_vanishes_at_max": ("C", "D"),
    "zstar_after_cycle": {"A": 4.8, "B": 4.5, "C": 4.6, "D": 4.6, "A0": 6.07},    # A0: frictionless, back to A's
    "phi_change_after_cycle_bound": 2e-4,    # |Delta Phi| after the cycle, for these series:
    "phi_change_bounded": ("A", "B", "C"),
}

TABLE_COLUMNS = ["phi", "zstar", "x0", "Z2", "M1", "M2"]
