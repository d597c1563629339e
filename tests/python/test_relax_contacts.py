# SPDX-License-Identifier: GPL-2.0-only
"""A state step without rearrangement, contact by contact (issue 13, item 6; doc/validation.md,
"Relaxation schemes and the time step"): the frictional D packing of 200 beads at 31.6 kPa
(fixtures/decompression-D200, state 05) loaded by 2 % with cycle.lmp. Every scheme keeps the
force-carrying contacts of `paper`, and its contact forces are paper's within 1 % of the mean normal
force. Measured: ζ = 0.3 (the paper's own scale of an immaterial change) 0.18 %, Cundall 0.23 %,
FIRE 0.62 % with 3 of 410 contacts sliding where paper has none: FIRE reaches a slightly different
frictional equilibrium. The time step is not a dynamics: with dtfrac 0.15 instead of 0.05 (a third
of the steps) the forces are paper's within 1e-4 of the mean force (measured 3e-5)."""
import pytest

from isopack_analysis.report import compare
from deck_run import LMP, deck
from test_probe import START

pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test, or "
                                "eval \"$(./isopack env)\" first")
P_START = 1e5 / 10 ** 0.5             # state 05 of the fixture
P0 = 1.02 * P_START / 10 ** 0.5       # cycle.lmp's first level is P0 sqrt(10): a 2 % step up
# the time step of the measurements below (and of the decks before 16 Dec 2026), FIRE's dtmax with it
STEP = {"start": START, "series": "S", "P0": P0, "Pmax": P0 * 10 ** 0.5, "dtfrac": 0.05, "relax_dtmax": 2}
CARRYING_FORCE = 1e-4 * 1.02 * P_START * 1e-3 ** 2    # tol_force P a^2
STATE = "S-1-01-up"


def step(tmp_path, label, **variables):
    run_dir = str(tmp_path / label)
    status, output = deck("cycle.lmp", run_dir + ".log", **{**STEP, "dir": run_dir, "thermo_every": 100000, **variables})
    assert status == 0, output
    return run_dir


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    run_dir = step(tmp_path_factory.mktemp("contacts"), "paper")
    stepped = compare.read_contacts(run_dir, STATE)
    start = compare.read_contacts(run_dir, "S-1-00-assemble")
    assert compare.contact_difference(start, stepped, CARRYING_FORCE)[0] == 0, "the step rearranged the packing"
    return stepped


def difference_from_paper(paper, tmp_path, **variables):
    other = compare.read_contacts(step(tmp_path, "other", **variables), STATE)
    return compare.contact_difference(paper, other, CARRYING_FORCE)


@pytest.mark.parametrize("scheme", [{"zeta": 0.3}, {"relax": "cundall"}, {"relax": "fire"}],
                         ids=["zeta0.3", "cundall", "fire"])
def test_a_step_without_rearrangement_keeps_every_contact_force(paper, tmp_path, scheme):
    differ, normal, tangential, _ = difference_from_paper(paper, tmp_path, **scheme)
    assert differ == 0
    assert max(normal, tangential) < 0.01


@pytest.mark.parametrize("dtfrac", [0.025, 0.15])
def test_the_time_step_changes_no_contact_force(paper, tmp_path, dtfrac):
    differ, normal, tangential, sliding = difference_from_paper(paper, tmp_path, dtfrac=dtfrac)
    assert differ == 0 and sliding == 0
    assert max(normal, tangential) < 1e-4
