# SPDX-License-Identifier: GPL-2.0-only
"""Cycle quantities: branches, Delta Phi_irr, the energy balance of eq. (14), homogeneous shrinking."""
import numpy as np
import pytest
from scipy.integrate import trapezoid

from isopack_analysis.measure.cycles import (branches, closing_gap, energy_balance, homogeneous_prediction,
                                     irreversible_compaction, pair_set, sample_average)
from isopack_analysis.io.state import Grains
from isopack_analysis.measure.structure import pair_gaps

MODULUS = 70e9 / (1 - 0.09)


def test_branches_order_the_cycle_and_share_the_top_state():
    states = [{"leg": "assemble", "P": 1e3, "phi": 0.60}, {"leg": "up", "P": 1e4, "phi": 0.61},
              {"leg": "up", "P": 1e5, "phi": 0.62}, {"leg": "down", "P": 1e4, "phi": 0.615},
              {"leg": "down", "P": 1e3, "phi": 0.605}]
    up, down = branches(states[::-1])
    assert [s["P"] for s in up] == [1e3, 1e4, 1e5]
    assert [s["P"] for s in down] == [1e5, 1e4, 1e3]
    pressures, dphi, _ = irreversible_compaction(up, down)
    assert list(pressures) == [1e3, 1e4, 1e5]
    assert dphi == pytest.approx([0.005, 0.005, 0.0])


def test_eq14_equals_work_of_the_pressure_plus_potential_energy():
    """On a smooth cycle, (pi/6) int dPhi_irr dP/(E~ Phi^2) is the work -oint P dV per grain plus
    P0 (V_end - V_start), both in units E~ a^3 (integration by parts, independent of eq. 14's form)."""
    p0, p_max = 1e4, 1e8
    pressures = np.linspace(p0, p_max, 4001)
    phi_up = 0.60 + 0.05 * (pressures / p_max) ** 0.5
    phi_down = phi_up + 1e-3 * (p_max - pressures) / p_max
    up = [{"P": p, "phi": f, "wtilde": 0.0} for p, f in zip(pressures, phi_up)]
    down = [{"P": p, "phi": f, "wtilde": 0.0} for p, f in zip(pressures[::-1], phi_down[::-1])]
    balance = energy_balance(up, down, MODULUS)
    volume_up, volume_down = np.pi / 6 / phi_up, np.pi / 6 / phi_down    # per grain, units a^3
    work = -(trapezoid(pressures, volume_up) - trapezoid(pressures, volume_down)) / MODULUS
    potential = p0 * (volume_down[0] - volume_up[0]) / MODULUS
    assert balance["dw_potential"] == pytest.approx(potential, rel=1e-12)
    assert balance["dw_ext"] == pytest.approx(work + potential, rel=1e-4)


def test_energy_balance_of_a_cycle_with_a_closed_form():
    """Branches symmetric about a constant Phi_m, Delta Phi_irr falling linearly to 0 at the top: the
    trapezoids are exact on any pressure grid, Delta w~_ext = (pi/6) dphi0 (Pmax - P0) / (2 E~ Phi_m^2);
    the potential energy is (pi/6)(P0/E~)(1/Phi_end - 1/Phi_start), and what was dissipated is Delta w~_ext
    less it and the change of elastic energy between the end states."""
    p0, p_max, phi_m, dphi0, w_start, w_end = 1e4, 1e8, 0.62, 2e-3, 1e-6, 3e-6
    # uneven steps, as in a cycle; 4 significant digits, as the branches match pressures (pressure_key)
    pressures = np.array([1e4, 2e4, 5e4, 1e5, 3e5, 1e6, 4e6, 1e7, 2.5e7, 1e8])
    dphi = dphi0 * (p_max - pressures) / (p_max - p0)
    up = [{"P": p, "phi": phi_m - d / 2, "wtilde": 5e-6} for p, d in zip(pressures, dphi)]
    down = [{"P": p, "phi": phi_m + d / 2, "wtilde": 5e-6} for p, d in zip(pressures[::-1], dphi[::-1])]
    up[0]["wtilde"], down[-1]["wtilde"] = w_start, w_end
    balance = energy_balance(up, down, MODULUS)
    fed = np.pi / 6 * dphi0 * (p_max - p0) / 2 / (MODULUS * phi_m ** 2)
    potential = np.pi / 6 * p0 / MODULUS * (1 / (phi_m + dphi0 / 2) - 1 / (phi_m - dphi0 / 2))
    assert balance["dw_ext"] == pytest.approx(fed, rel=1e-9)
    assert balance["dw_elastic"] == pytest.approx(w_end - w_start, rel=1e-12)
    assert balance["dw_potential"] == pytest.approx(potential, rel=1e-9)
    assert balance["dissipated"] == pytest.approx(fed - (w_end - w_start) - potential, rel=1e-9)
    assert balance["dphi_cycle"] == pytest.approx(dphi0, rel=1e-9)


def simple_cubic(cells, spacing, diameter):
    grid = np.array([[i, j, k] for i in range(cells) for j in range(cells) for k in range(cells)], float)
    box = np.full(3, cells * spacing)
    return Grains(np.arange(len(grid)), np.full(len(grid), diameter / 2), grid * spacing, box)


def test_homogeneous_shrinking_of_a_cubic_lattice_closes_six_contacts_with_hertz_pressure():
    diameter, gap = 1e-3, 0.01
    grains = simple_cubic(5, diameter * (1 + gap), diameter)
    i, j, gaps = pair_gaps(grains, 0.2 * diameter)
    pairs = pair_set(grains, i, j, gaps, MODULUS)
    phi0 = np.pi / 6 / (1 + gap) ** 3
    h_close = closing_gap(np.array([0.999, 1.001]) * phi0 * (1 + gap) ** 3, phi0, diameter)
    assert h_close[0] < gap * diameter < h_close[1]
    phis = phi0 * np.array([1.02, 1.04, 1.06])    # the gap closes at 1.01^3 = 1.0303
    z, pressure = homogeneous_prediction(pairs, phi0, phis)
    distance = diameter * (1 + gap) * (phi0 / phis) ** (1 / 3)
    overlap = np.clip(diameter - distance, 0, None)
    hertz = MODULUS * np.sqrt(diameter) / 3 * overlap ** 1.5
    assert list(z) == [0.0, 6.0, 6.0]
    assert pressure == pytest.approx(hertz / distance ** 2, rel=1e-12)    # 3 contacts of N d per d^3


def test_sample_average_is_mean_and_sample_deviation():
    assert sample_average([1.0, 2.0, 3.0, float("nan")]) == pytest.approx((2.0, 1.0))
    assert sample_average([4.0]) == (4.0, 0.0)


def test_prediction_without_rescaling_gives_back_the_measured_state(fixture_run):
    from isopack_analysis.measure.metrics import solid_fraction, virial_pressure
    from isopack_analysis.io.readers import read_summary_rows
    from isopack_analysis.io.state import load_state
    row = read_summary_rows(fixture_run)[0]
    grains, contacts = load_state(fixture_run, row["state"])
    pairs = pair_set(grains, *pair_gaps(grains, 0.1 * grains.mean_diameter), MODULUS)
    phi = solid_fraction(grains)
    z, pressure = homogeneous_prediction(pairs, phi, [phi])
    assert z[0] == pytest.approx(2.0 * contacts.count / grains.count)
    assert pressure[0] == pytest.approx(virial_pressure(grains, contacts), rel=1e-9)
