# SPDX-License-Identifier: GPL-2.0-only
"""Issue 16, item 5, the reported recipe in new LAMMPS processes: a frictional packing of 72 beads
(zeta 0) runs 500 steps, a plain `write_restart f` follows, a new LAMMPS process with the plugin
loaded reads f and continues 500 steps; its sum |T|/N and forces must be the uninterrupted run's. It
was reported to lose most tangential history (sum |T|/N 13.49 -> 10.40, forces 31 % off); not
reproduced, at 1 and 2 ranks, nor with pair_style and pair_coeff given again after read_restart, nor
read at another rank count. The other forms (`run N post no`, `minimize`, the `restart` command,
`clear` in the same instance) are checked in-process by
tests/lammps/test_pair_gran_hertz_mindlin.cpp (EveryRestartFormKeepsTheHistory)."""
import os
import subprocess

import numpy as np
import pytest

from isopack_analysis.campaign import launch

LMP = os.environ.get("ISOPACK_LMP")
pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test, or "
                                "eval \"$(./isopack env)\" first")

N_BEADS = 72
QUICK = {"tol_force": 1e-3, "tol_stress": 1e-3, "tol_energy": 1e-6, "dtfrac": 0.1, "thermo_every": 20000,
         "imax": 1e-2}

# zeta 0, so that a restarted run is the uninterrupted one to the summation order; agitated and
# compressed, so that every contact's tangential force changes at every step
CELL = "fix cell all press/quasistatic iso 1e5 imax 1e-2\n"
SETUP = """comm_modify vel yes
neighbor 1e-4 bin
fix nve all nve/sphere
compute cl all contact/local
"""
START = """read_restart {state}
reset_timestep 0
pair_coeff * * 70e9 0.3 0.3 0.0
timestep 1e-7
velocity all create 3e10 4711 dist gaussian mom yes rot no
""" + SETUP
OUTPUT = """write_dump all custom {out}.forces id fx fy fz modify format float %.17g sort id
write_dump all local {out}.contacts c_cl[5] c_cl[6] c_cl[7] modify format float %.17g
"""


@pytest.fixture(scope="module")
def state(tmp_path_factory):
    """A frictional state of 72 beads at 10 kPa (protocol A's assembly with mu 0.3)."""
    run_dir = str(tmp_path_factory.mktemp("restart-history"))
    command = launch.deck_command("assemble.lmp", dict(QUICK, protocol="A", n=N_BEADS, seed=3, mu_assemble=0.3,
                                                       dir=run_dir), os.path.join(run_dir, "assemble.log"))
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    return os.path.join(run_dir, "states", "A-1-00-assemble.restart")


def lammps(directory, name, text, ranks):
    deck = os.path.join(directory, name + ".lmp")
    with open(deck, "w") as handle:
        handle.write(text)
    command = launch.mpi_prefix(ranks) + [LMP, "-in", deck, "-log", os.path.join(directory, name + ".log"),
                                          "-screen", "none"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, f"{name}: {result.stdout}{result.stderr}"
    return os.path.join(directory, name)


def forces(out):
    rows = np.loadtxt(out + ".forces", skiprows=9)
    return rows[np.argsort(rows[:, 0])][:, 1:]


def tangential_sum_per_grain(out):
    rows = np.loadtxt(out + ".contacts", skiprows=9, ndmin=2)
    return np.linalg.norm(rows, axis=1).sum() / N_BEADS


def relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("ranks", [1, 2])
def test_a_plain_write_restart_after_a_run_keeps_the_history(state, tmp_path, ranks):
    d = str(tmp_path)
    restart = os.path.join(d, "f.restart")
    uninterrupted = lammps(d, "uninterrupted", START.format(state=state) + CELL + "run 500\nrun 500\n" +
                           OUTPUT.format(out=os.path.join(d, "uninterrupted")), ranks)
    in_memory = lammps(d, "written", START.format(state=state) + CELL + f"run 500\nwrite_restart {restart}\nrun 500\n" +
                       OUTPUT.format(out=os.path.join(d, "written")), ranks)
    read = f"read_restart {restart}\n"
    as_read = lammps(d, "read", read + SETUP + CELL + "run 500\n" + OUTPUT.format(out=os.path.join(d, "read")), ranks)
    given_again = lammps(d, "again", read + "pair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.0\n" +
                         SETUP + CELL + "run 500\n" + OUTPUT.format(out=os.path.join(d, "again")), ranks)
    other_ranks = lammps(d, "other", read + SETUP + CELL + "run 500\n" + OUTPUT.format(out=os.path.join(d, "other")),
                         3 - ranks)
    reference = tangential_sum_per_grain(uninterrupted)
    assert reference > 0.0
    # the same ranks: the same sums to the last bit; other ranks: summation order, grown over 500
    # steps of a cell in motion (1e-9 seen), far below what a lost history does (the test below)
    for out, tolerance in ((in_memory, 1e-12), (as_read, 1e-12), (given_again, 1e-12), (other_ranks, 1e-6)):
        name = os.path.basename(out)
        assert tangential_sum_per_grain(out) == pytest.approx(reference, rel=tolerance), name
        assert relative(forces(out), forces(uninterrupted)) < tolerance, name


def test_the_comparison_sees_a_lost_history(state, tmp_path):
    """A data file keeps no contact history: the same continuation from it is far off (without the
    cell fix, whose state a data file does not keep either)."""
    d = str(tmp_path)
    data = os.path.join(d, "f.data")
    uninterrupted = lammps(d, "uninterrupted", START.format(state=state) + "run 500\nrun 500\n" +
                           OUTPUT.format(out=os.path.join(d, "uninterrupted")), 1)
    lammps(d, "written", START.format(state=state) + f"run 500\nwrite_data {data}\n", 1)
    lost = lammps(d, "lost", f"units si\natom_style sphere\nread_data {data}\npair_style gran/hertz/mindlin\n"
                  "pair_coeff * * 70e9 0.3 0.3 0.0\ntimestep 1e-7\n" + SETUP +
                  "run 500\n" + OUTPUT.format(out=os.path.join(d, "lost")), 1)
    assert relative(forces(lost), forces(uninterrupted)) > 1e-2
    assert abs(tangential_sum_per_grain(lost) / tangential_sum_per_grain(uninterrupted) - 1.0) > 1e-3
