# SPDX-License-Identifier: GPL-2.0-only
"""Running the project's LAMMPS on a fixture state, for the tests that compare a compute with its Python
twin (test_compute_packing.py, test_fabric.py).

Needs ISOPACK_LMP (set by ./isopack test or `eval "$(./isopack env)"`) with the plugin; the tests skip,
with the reason, otherwise. The state's positions are written as a data file and LAMMPS recomputes
every contact from them (run 0: T = 0, as in a frictionless state)."""
import os
import shutil
import subprocess

import numpy as np
import pytest

from isopack_analysis.campaign.launch import mpi_prefix
from isopack_analysis.io.readers import read_dump


def lammps_command(ranks):
    lmp = os.environ.get("ISOPACK_LMP")
    if not lmp or not os.path.exists(lmp):
        pytest.skip("ISOPACK_LMP not set: run through ./isopack test or eval \"$(./isopack env)\"")
    prefix = mpi_prefix(ranks)
    if prefix and not shutil.which(prefix[0]):
        pytest.skip(f"{prefix[0]} not found")
    return prefix + [lmp]


def plugin_line():
    """`plugin load` of the built plugin unless LAMMPS_PLUGIN_PATH loads it."""
    if not os.environ.get("LAMMPS_PLUGIN_PATH") and os.environ.get("ISOPACK_PLUGIN"):
        return f"plugin load {os.environ['ISOPACK_PLUGIN']}\n"
    return ""


def write_data(path, grains_dump, title):
    d = read_dump(grains_dump)
    diameter = 2 * d.column("radius")
    density = d.column("mass") / (np.pi / 6 * diameter ** 3)
    with open(path, "w") as out:
        out.write(f"fixture state {title}\n\n{len(d)} atoms\n1 atom types\n\n")
        for axis, lo, hi in zip("xyz", d.box_lo, d.box_hi):
            out.write(f"{lo:.17g} {hi:.17g} {axis}lo {axis}hi\n")
        out.write("\nAtoms # sphere\n\n")
        for k in range(len(d)):
            out.write(f"{int(d.column('id')[k])} 1 {diameter[k]:.17g} {density[k]:.17g} "
                      + " ".join(f"{d.column(c)[k]:.17g}" for c in "xyz") + " 0 0 0\n")


def state_deck(data, row, computes, printed):
    """A deck that reads the state's data file with the row's material, defines `computes`, runs 0 steps
    and prints `printed` (a line of $(...) values)."""
    return (f"{plugin_line()}units si\natom_style sphere\natom_modify map array\nboundary p p p\ncomm_modify vel yes\n"
            f"read_data {data}\nneighbor 1e-5 bin\n"
            f"pair_style gran/hertz/mindlin\npair_coeff * * {row['E']:.17g} {row['nu']:.17g} {row['mu']:.17g} 0.5\n"
            f"{computes}run 0 post no\nprint \"{printed}\"\n")


def run_deck(tmp_path, name, text, ranks):
    """LAMMPS's screen output of the deck `text` (written as tmp_path/name) at `ranks` ranks; it must succeed."""
    (tmp_path / name).write_text(text)
    command = lammps_command(ranks) + ["-in", name, "-log", "none", "-echo", "none"]
    result = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output[-3000:]
    return output


def printed_values(output, tag):
    """The numbers of the last line printed as `tag v1 v2 ...`."""
    line = [ln for ln in output.splitlines() if ln.startswith(tag + " ")][-1]
    return list(map(float, line.split()[1:]))
