# SPDX-License-Identifier: GPL-2.0-only
"""validation/paths-n4000 (doc/validation.md, "Stress paths"): the committed rows of the stress paths at
4000 beads say what the document says of them. Each claim is checked against the rows themselves, so
that a dataset made again, or a change of the analysis, that no longer supports it fails here."""
import os

import numpy as np
import pytest

from isopack_analysis.measure import stress_paths as sp

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "validation", "paths-n4000")


def curves_of(name):
    run = os.path.join(ROOT, name)
    if not os.path.exists(os.path.join(run, "paths.tsv")):
        pytest.skip(f"{name} is not in validation/paths-n4000")
    return sp.read_curves([run])


def by_series(curves):
    grouped = {}
    for curve in curves:
        grouped.setdefault(curve.series, []).append(curve)
    return grouped


def critical(members, measure):
    return np.array([np.mean(measure(c)[sp.window_mask(sp.strain_of(c))]) for c in members])


@pytest.mark.parametrize("name", ["triaxial-I1e-3", "triaxial-I1e-4"])
def test_triaxial_paths_are_whole_and_start_from_equilibrium(name):
    for curve in curves_of(name):
        assert list(curve["index"]) == list(range(31)), (curve.series, curve.sample)
        assert curve["tested"][0] == 1 and curve["equilibrated"][0] == 1
        assert np.all(curve["tested"][1:] == 0)
        assert curve["control"][-1] == pytest.approx(0.3, abs=1e-4)
        # the lateral stresses are held at P (integral action): on average to 0.5 %, at every state to 3 %
        lateral = 0.5 * (curve["sigma_xx"] + curve["sigma_yy"])[1:] / curve["P"][1:] - 1.0
        assert abs(np.mean(lateral)) < 5e-3 and np.max(np.abs(lateral)) < 3e-2, (curve.series, curve.sample)


@pytest.mark.parametrize("name", ["triaxial-I1e-3", "triaxial-I1e-4"])
def test_dense_states_peak_and_dilate_loose_ones_contract_towards_one_critical_state(name):
    series = by_series(curves_of(name))
    assert set(series) == {"A", "C", "D"}
    ratio = {s: critical(m, sp.stress_ratio) for s, m in series.items()}
    phi = {s: critical(m, lambda c: c["phi"]) for s, m in series.items()}
    means = [ratio[s].mean() for s in series]
    assert max(means) - min(means) < 0.05    # one critical stress ratio, whatever the preparation
    assert max(phi[s].mean() for s in series) - min(phi[s].mean() for s in series) < 4e-3
    for s in ("A", "C"):    # dense: a peak well above the critical state, then dilation
        for curve in series[s]:
            assert sp.peak(curve)["value"] > np.mean(sp.stress_ratio(curve)[sp.window_mask(curve["strain_z"])]) + 0.15
            assert curve["strain_v"][-1] < -0.03
    for curve in series["D"]:    # loose: no marked peak, contraction
        assert curve["strain_v"][-1] > 0.0
        assert curve["phi"][-1] > curve["phi"][0]


def test_frictionless_shear_has_a_friction_of_about_a_tenth_and_no_dilatancy():
    for curve in curves_of("shear-A0-I1e-3"):
        window = sp.window_mask(curve["gamma_xy"])
        friction = np.mean(sp.shear_friction(curve)[window])
        assert 0.10 < friction < 0.15, (curve.sample, friction)
        assert curve["mu"][0] == 0.0
        assert abs(np.mean(curve["phi"][window]) - curve["phi"][0]) < 4e-3    # Phi stays near RCP
        assert abs(curve["strain_y"][-1]) < 6e-3                                # no dilatancy
        assert np.max(np.abs(curve["sigma_yy"][1:] / curve["P"][1:] - 1.0)) < 3e-2    # the normal stress held


def test_shear_to_gamma_two_stays_in_one_steady_state():
    (curve,) = curves_of("shear-A0-gamma2")
    assert curve["gamma_xy"][-1] == pytest.approx(2.0, abs=1e-4)
    friction, gamma = sp.shear_friction(curve), curve["gamma_xy"]
    quarters = [np.mean(friction[(gamma > lo) & (gamma <= hi + 1e-9)]) for lo, hi in ((0.25, 0.5), (0.5, 1.0),
                                                                                      (1.0, 1.5), (1.5, 2.0))]
    assert max(quarters) - min(quarters) < 0.01
    assert np.ptp(curve["phi"][gamma > 0.25]) < 3e-3


def test_oedometric_states_are_equilibrated_and_K0_falls_on_loading():
    for curve in curves_of("oedometric"):
        assert np.all(curve["tested"] == 1) and np.all(curve["equilibrated"] == 1)
        # held to round-off (the dataset's commit re-centred the bounds of a held side, 1e-16)
        assert np.all(np.abs(curve["strain_x"]) < 1e-15) and np.all(np.abs(curve["strain_y"]) < 1e-15)
        loading, unloading = sp.loading_unloading(curve)
        k0 = sp.earth_pressure_ratio(curve)
        assert np.all(np.diff(k0[loading][1:]) < 0.02), (curve.series, curve.sample)    # falls (D scatters)
        assert k0[loading][-1] < k0[loading][1]
        assert k0[unloading][-1] > k0[loading][-1]    # unloaded, the lateral stress stays


def test_frictionless_shear_slower_is_nearer_the_quasistatic_limit():
    (slow,) = curves_of("shear-A0-I1e-4")
    fast = [c for c in curves_of("shear-A0-I1e-3") if c.sample == slow.sample][0]

    def late(curve, values):
        gamma = curve["gamma_xy"]
        return np.mean(values[(gamma >= 0.2) & (gamma <= 0.3 + 1e-9)])

    assert late(slow, sp.shear_friction(slow)) < late(fast, sp.shear_friction(fast))
    assert 0.09 < late(slow, sp.shear_friction(slow)) < 0.14
    assert abs(late(slow, slow["phi"]) - slow["phi"][0]) < abs(late(fast, fast["phi"]) - fast["phi"][0])
    assert late(slow, slow["zstar"]) > late(fast, fast["zstar"])
