# SPDX-License-Identifier: GPL-2.0-only
"""Running the decks of lammps-inputs/ on small systems, for the tests of the decks (test_decks.py,
test_path_decks.py, test_probe.py, ...): the quick settings, one deck's run, and (conftest.py) the
100-bead A state the tests start from."""
import os
import subprocess

from isopack_analysis.campaign import launch

LMP = os.environ.get("ISOPACK_LMP")
# Small and quick: loose tolerances, a large time step fraction and a fast approach to jamming.
QUICK = {"tol_force": 1e-3, "tol_stress": 1e-3, "tol_energy": 1e-6, "dtfrac": 0.1, "thermo_every": 20000}
ASSEMBLE = dict(QUICK, imax=1e-2)    # each deck takes only its own variables (variables.tsv)
N_BEADS = 100
CYCLE = {"P0": 1e4, "Pmax": 3.1622776601683795e4, "imax_down": 1e-3}


def deck(name, log, timeout=240, **variables):
    """Runs one deck; returns (exit status, screen output)."""
    command = launch.deck_command(name, {k: v for k, v in variables.items()}, log)
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    return result.returncode, result.stdout + result.stderr
