# SPDX-License-Identifier: GPL-2.0-only
import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON_DIR = os.path.join(ROOT, "analysis")    # holds the package isopack_analysis; ./isopack env puts it on PYTHONPATH
if PYTHON_DIR not in sys.path:
    sys.path.insert(0, PYTHON_DIR)

FIXTURE_RUN = os.path.join(ROOT, "tests", "python", "fixtures", "run")


def fcc_positions(cells, spacing):
    """FCC crystal with nearest-neighbour distance `spacing`: positions and cubic box side."""
    cube = spacing * np.sqrt(2.0)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(cells) for j in range(cells) for k in range(cells)])
    return ((grid[:, None, :] + basis[None]).reshape(-1, 3)) * cube, np.full(3, cells * cube)


@pytest.fixture(scope="session")
def fixture_run():
    return FIXTURE_RUN


@pytest.fixture(scope="session")
def analysed_fixture(tmp_path_factory):
    """The whole command line once on the fixture run: report, tables, every figure."""
    from isopack_analysis.cli.report import main
    out = str(tmp_path_factory.mktemp("analysis"))
    assert main([FIXTURE_RUN, "--out", out]) == 0
    return out


@pytest.fixture(scope="session")
def assembled(tmp_path_factory):
    """State A of 100 beads at 10 kPa (tests/python/deck_run.py; the decks' tests start from it)."""
    from deck_run import ASSEMBLE, LMP, N_BEADS, deck
    if not LMP:
        pytest.skip("ISOPACK_LMP is not set: run through ./isopack test")
    run_dir = str(tmp_path_factory.mktemp("decks"))
    status, output = deck("assemble.lmp", os.path.join(run_dir, "assemble.log"), protocol="A", n=N_BEADS, seed=5,
                          dir=run_dir, **ASSEMBLE)
    assert status == 0, output
    return run_dir
