# SPDX-License-Identifier: GPL-2.0-only
"""The decks' integrator (variable integrator, lammps-inputs/system.lmp): fix cell's own (`fused`,
fix press/quasistatic integrate yes) gives bit for bit the run of fix nve/sphere (`nve`): a whole
pressure cycle of a frictional 100-bead packing, every state's grains and contacts and the summary
rows, at 1 and at 2 ranks; and protocol C, whose flight runs without the cell fix, assembles."""
import os
import subprocess

import pytest

from isopack_analysis.campaign import launch
from isopack_analysis.io import readers
from deck_run import ASSEMBLE, CYCLE, LMP, N_BEADS, QUICK, deck

pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test, or "
                                "eval \"$(./isopack env)\" first")


def cycle(assembled, run_dir, ranks, integrator):
    variables = dict(series="A", dir=run_dir, start=os.path.join(assembled, "states", "A-1-00-assemble.restart"),
                     integrator=integrator, **CYCLE, **QUICK)
    command = launch.deck_command("cycle.lmp", variables, run_dir + ".log", ranks)
    result = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stdout + result.stderr
    rows = [{k: v for k, v in row.items() if "wall" not in k} for row in readers.read_summary_rows(run_dir)]
    files = {}
    for row in rows:
        for suffix in ("grains", "contacts"):
            with open(os.path.join(run_dir, "states", f"{row['state']}.{suffix}")) as handle:
                files[f"{row['state']}.{suffix}"] = handle.read()
    return rows, files


@pytest.mark.parametrize("ranks", [1, 2])
def test_fused_integrator_is_nve_sphere_bit_for_bit(assembled, tmp_path, ranks):
    nve_rows, nve_files = cycle(assembled, str(tmp_path / "nve"), ranks, "nve")
    fused_rows, fused_files = cycle(assembled, str(tmp_path / "fused"), ranks, "fused")
    assert len(nve_rows) == 3 and nve_rows[1]["steps"] > 0
    assert fused_rows == nve_rows
    assert sorted(fused_files) == sorted(nve_files)
    for name, text in nve_files.items():
        assert fused_files[name] == text, name


def test_protocol_C_flies_with_fix_nve_sphere_whatever_the_integrator(assembled, tmp_path):
    run_dir = str(tmp_path)
    status, output = deck("assemble.lmp", os.path.join(run_dir, "c.log"), protocol="C", n=N_BEADS, dir=run_dir,
                          dense=os.path.join(assembled, "states", "A-1-00-assemble.restart"), integrator="fused",
                          **ASSEMBLE)
    assert status == 0, output
    (row,) = readers.read_summary_rows(run_dir)
    assert row["state"] == "C-1-00-assemble" and row["equilibrated"] == 1.0
    with open(os.path.join(run_dir, "c.log")) as handle:
        log = handle.read()
    assert "\nfix nve all nve/sphere\n" in log
    assert "No fixes with time integration" not in log    # LAMMPS's warning: the flight would stand still
