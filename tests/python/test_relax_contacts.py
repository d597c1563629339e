"""A state step without rearrangement, contact by contact (issue 13, item 6; doc/validation.md,
"Relaxation schemes"): the frictional D packing of 200 beads at 31.6 kPa (fixtures/decompression-D200,
state 05) loaded by 2 % with cycle.lmp. Every scheme keeps the force-carrying contact set of `paper`,
and its contact forces are those of `paper` within 1 % of the mean normal force. Measured: ζ = 0.3
(the paper's own scale of an immaterial change) 0.2 %, Cundall 0.2 %, FIRE 0.6 % with 3 of 410
contacts sliding where paper has none: FIRE reaches a slightly different frictional equilibrium.
The time step is not a dynamics: with dtfrac 0.15 instead of 0.05 (a third of the steps) the forces
are paper's within 1e-4 of the mean force (measured 3e-5)."""
import os

import numpy as np
import pytest

from test_decks import LMP, contacts_dump, deck
from test_probe import START

pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test, or "
                                "eval \"$(./isopack env)\" first")
P_START = 1e5 / np.sqrt(10)           # state 05 of the fixture
P0 = 1.02 * P_START / np.sqrt(10)     # cycle.lmp's first level is P0 sqrt(10): a 2 % step up
STEP = {"start": START, "series": "S", "P0": P0, "Pmax": P0 * np.sqrt(10)}
FORCE_UNIT = 1.02 * P_START * 1e-3 ** 2     # P a^2
CARRYING = 1e-4                             # tol_force: a force below it carries nothing


def read_contacts(run_dir, state):
    rows = contacts_dump(os.path.join(run_dir, "states", f"{state}.contacts"))
    return {(int(min(r[0], r[1])), int(max(r[0], r[1]))): r for r in rows}


def step_contacts(tmp_path, label, **variables):
    run_dir = str(tmp_path / label)
    status, output = deck("cycle.lmp", run_dir + ".log", dir=run_dir, thermo_every=100000, **STEP, **variables)
    assert status == 0, output
    return read_contacts(run_dir, "S-1-01-up")


def carrying(contacts):
    return {pair for pair, row in contacts.items() if row[2] > CARRYING * FORCE_UNIT}


def largest_force_difference(reference, other):
    """max over the contacts of both of |dN| and |dT|, in units of the mean normal force."""
    common = sorted(set(reference) & set(other))
    normal = max(abs(reference[c][2] - other[c][2]) for c in common)
    tangential = max(np.linalg.norm(reference[c][4:7] - other[c][4:7]) for c in common)
    mean_normal = np.mean([reference[c][2] for c in common])
    return max(normal, tangential) / mean_normal


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    work = tmp_path_factory.mktemp("contacts")
    stepped = step_contacts(work, "paper")
    start = read_contacts(str(work / "paper"), "S-1-00-assemble")
    assert carrying(start) == carrying(stepped), "the step rearranged the packing"
    return stepped


@pytest.mark.parametrize("scheme", [{"zeta": 0.3}, {"relax": "cundall"}, {"relax": "fire"}],
                         ids=["zeta0.3", "cundall", "fire"])
def test_a_step_without_rearrangement_keeps_every_contact_force(paper, tmp_path, scheme):
    other = step_contacts(tmp_path, "other", **scheme)
    assert carrying(other) == carrying(paper)
    assert largest_force_difference(paper, other) < 0.01


@pytest.mark.parametrize("dtfrac", [0.025, 0.15])
def test_the_time_step_changes_no_contact_force(paper, tmp_path, dtfrac):
    other = step_contacts(tmp_path, "dt", dtfrac=dtfrac)
    assert carrying(other) == carrying(paper)
    assert largest_force_difference(paper, other) < 1e-4
