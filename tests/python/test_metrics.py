# SPDX-License-Identifier: GPL-2.0-only
"""Per-state quantities: a hand-built contact list with exact answers, and the identities of paper II
(eqs. 7 and 12) on the fixture's equilibrated states."""
import numpy as np
import pytest

from isopack_analysis.measure.metrics import state_metrics, virial_pressure
from isopack_analysis.io.readers import read_summary_rows
from isopack_analysis.io.state import Contacts, Grains, Material, load_state

GLASS = Material(70e9, 0.3)
ALPHA_T = (2 - 2 * 0.3) / (2 - 0.3)


@pytest.fixture
def hand_built():
    """Five grains; contacts 1-2, 1-3, 2-3, 3-4 carry N = 1, 2, 3, 6; 4-5 carries 1e-9 (below the
    threshold), so grain 5 is a rattler."""
    positions = np.array([[1.0, 1, 1], [1.9, 1, 1], [1.0, 1.95, 1], [9.5, 1.9, 1], [8.6, 1.9, 1]])
    grains = Grains(np.arange(1, 6), np.full(5, 0.5), positions, np.full(3, 10.0))
    normal = np.array([1.0, 2.0, 3.0, 6.0, 1e-9])
    tangential = np.array([[0.2, 0, 0], [0, 0, 0.2], [0, 0.9, 0], [0, 0, 0.6], [0, 0, 0]])
    overlap = np.array([0.1, 0.05, 0.02, 0.03, 0.1])
    contacts = Contacts(np.array([0, 0, 1, 2, 3]), np.array([1, 2, 2, 3, 4]), normal, np.zeros(5), tangential,
                        overlap)
    return grains, contacts


def test_hand_built_contacts_give_exact_moments(hand_built):
    grains, contacts = hand_built
    m = state_metrics(grains, contacts, GLASS, pressure=1.0, threshold=1e-6)
    assert m["contacts"] == 4
    assert m["z"] == pytest.approx(1.6) and m["x0"] == pytest.approx(0.2) and m["zstar"] == pytest.approx(2.0)
    assert m["meanN"] == pytest.approx(3.0)
    assert m["Z2"] == pytest.approx(25.0 / 18.0, rel=1e-14)
    n = np.array([1.0, 2, 3, 6])
    ratio = np.array([0.2, 0.1, 0.3, 0.1])
    assert m["Z53"] == pytest.approx(np.mean(n ** (5 / 3)) / 3 ** (5 / 3), rel=1e-14)
    assert m["Z53t"] == pytest.approx(np.mean(n ** (5 / 3) * (1 + 5 * ratio ** 2 / (6 * ALPHA_T)))
                                      / 3 ** (5 / 3), rel=1e-14)
    assert m["M1"] == pytest.approx(0.1, rel=1e-14)      # N = 6 only
    assert m["M2"] == pytest.approx(0.15, rel=1e-14)     # N = 1 and 2; N = <N> = 3 is in neither
    assert m["phi"] == pytest.approx(5 * np.pi / 6 / 1000.0)


def test_hand_built_energy_and_virial_pressure(hand_built):
    grains, contacts = hand_built
    m = state_metrics(grains, contacts, GLASS, pressure=1.0, threshold=1e-6)
    h = contacts.overlap
    t2 = np.sum(contacts.tangential ** 2, axis=1)
    energy = np.sum(0.4 * contacts.normal_force * h + t2 * h / (3.0 * ALPHA_T * contacts.normal_force))
    assert m["wtilde"] == pytest.approx(energy / 5 / (GLASS.plane_modulus * 1.0), rel=1e-13)
    distances = np.array([0.9, 0.95, np.hypot(0.9, 0.95), np.hypot(1.5, 0.05), 0.9])    # 3-4 across the boundary
    assert virial_pressure(grains, contacts) == pytest.approx(np.sum(contacts.normal_force * distances) / 3000.0,
                                                             rel=1e-13)


def test_fixture_states_obey_eqs_7_and_12_and_match_their_summary(fixture_run):
    for row in read_summary_rows(fixture_run):
        grains, contacts = load_state(fixture_run, row["state"])
        m = state_metrics(grains, contacts, Material(row["E"], row["nu"]), pressure=row["P"])
        # eq. (7) and the h^(3/2) identity hold up to O(h/a) ~ 1/kappa (distances taken as a)
        tolerance = 3.0 / m["kappa"]
        assert m["P_eq7"] / row["P"] == pytest.approx(1.0, abs=tolerance)
        assert m["h32"] / m["h32_identity"] == pytest.approx(1.0, abs=tolerance)
        assert m["wtilde"] / m["wtilde_eq12"] == pytest.approx(1.0, abs=2 * tolerance)
        assert m["P_virial"] / row["P"] == pytest.approx(1.0, abs=1e-5)
        assert m["overlap_mismatch"] < 1e-12
        for name in ("phi", "z", "zstar", "x0", "Z2", "M1", "M2", "wtilde", "meanN", "Z53t"):
            assert m[name] == pytest.approx(row[name], rel=1e-8, abs=1e-14), (row["state"], name)
