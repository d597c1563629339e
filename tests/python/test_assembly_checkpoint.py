# SPDX-License-Identifier: GPL-2.0-only
"""An assembly's checkpoints (fix checkpoint in relax.lmp, state_files resume in assemble.lmp; doc/study.md,
"Resuming"): they do not change the assembled state, and an assembly killed midway resumes from the last
one, keeps its step limit, and leaves no checkpoint once its state is recorded."""
import os
import re
import signal
import subprocess
import sys
import time

import pytest

from conftest import PYTHON_DIR, ROOT
from deck_run import LMP, deck
from isopack_analysis.campaign import launch
from isopack_analysis.io import summary

STEM = "A-1-00-assemble"
# 300 frictionless beads at the decks' defaults: about 0.2 M steps, a checkpoint every 20 000
ASSEMBLY = {"protocol": "A", "n": 300, "seed": 1, "thermo_every": 20000}
EVERY = 20000

pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test")


def assemble(run_dir, **extra):
    os.makedirs(os.path.join(run_dir, "states"), exist_ok=True)
    return deck("assemble.lmp", os.path.join(run_dir, f"assemble-{len(os.listdir(run_dir))}.log"),
                dir=run_dir, **ASSEMBLY, **extra)


def the_row(run_dir):
    rows = summary.read_rows(run_dir)
    assert len(rows) == 1, rows
    return dict(zip(summary.SUMMARY_COLUMNS, rows[0]))


def without_wall(row):
    return {name: value for name, value in row.items() if name != "wall_s"}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    run_dir = str(tmp_path_factory.mktemp("uninterrupted"))
    status, output = assemble(run_dir, checkpoint_every=EVERY)
    assert status == 0, output
    return run_dir


def test_checkpoints_do_not_change_the_assembled_state(uninterrupted, tmp_path):
    status, output = assemble(str(tmp_path), checkpoint_every=0)
    assert status == 0, output
    with_checkpoints, without = the_row(uninterrupted), the_row(str(tmp_path))
    assert int(with_checkpoints["steps"]) > 3 * EVERY    # several checkpoints were written
    assert without_wall(with_checkpoints) == without_wall(without)
    assert sorted(os.listdir(os.path.join(uninterrupted, "states"))) == [
        f"{STEM}.{suffix}" for suffix in ("check", "contacts", "grains", "restart", "row")]


def test_a_killed_assembly_resumes_from_its_last_checkpoint(uninterrupted, tmp_path):
    reference = the_row(uninterrupted)
    run_dir = str(tmp_path)
    os.makedirs(os.path.join(run_dir, "states"))
    checkpoint = os.path.join(run_dir, "states", STEM + ".checkpoint")
    variables = dict(ASSEMBLY, dir=run_dir, checkpoint_every=EVERY)
    solver = subprocess.Popen(launch.deck_command("assemble.lmp", variables, os.path.join(run_dir, "killed.log")),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not os.path.exists(checkpoint) and solver.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    time.sleep(0.5)    # past the first checkpoint, before the state
    solver.send_signal(signal.SIGKILL)
    solver.wait()
    assert os.path.exists(checkpoint), "the assembly ended or wrote no checkpoint before it was killed"
    assert not os.path.exists(os.path.join(run_dir, "states", STEM + ".row"))

    status, output = assemble(run_dir, checkpoint_every=EVERY)
    assert status == 0, output
    resumed_at = [int(line.split()[-1]) for line in output.splitlines() if line.startswith(f"RESUMED {STEM} from its checkpoint at step")]
    assert len(resumed_at) == 1 and resumed_at[0] >= EVERY, output
    row = the_row(run_dir)
    assert int(row["steps"]) > resumed_at[0]    # the steps count from the gas, not from the resumption
    assert row["equilibrated"] == "1"
    # after the resumption the trajectory is another one (the restart's set-up rebuilds the lists and
    # sums in another order) of the same gas: another frictionless sample, jammed and isostatic
    assert 0.625 < float(row["phi"]) < 0.642, row["phi"]
    assert float(row["zstar"]) == pytest.approx(6.0, abs=0.1)
    assert row["phi"] != reference["phi"]
    assert not os.path.exists(checkpoint)


def test_a_torn_checkpoint_is_set_aside_and_the_assembly_starts_again(uninterrupted, tmp_path):
    run_dir = str(tmp_path)
    os.makedirs(os.path.join(run_dir, "states"))
    checkpoint = os.path.join(run_dir, "states", STEM + ".checkpoint")
    with open(os.path.join(uninterrupted, "states", STEM + ".restart"), "rb") as whole:
        torn = whole.read()[:-100]
    with open(checkpoint, "wb") as handle:
        handle.write(torn)
    status, output = assemble(run_dir, checkpoint_every=EVERY)
    assert status == 0, output
    assert f"{checkpoint} does not end in LAMMPS's restart magic string (torn); the stage starts again" in output
    assert "RESUMED" not in output
    assert without_wall(the_row(run_dir)) == without_wall(the_row(uninterrupted))
    assert os.path.getsize(checkpoint + ".torn") == len(torn)


def test_a_study_killed_while_assembling_resumes_when_run_again(tmp_path):
    """The driver's way: `./isopack study` killed (SIGTERM: its solver ends with it), then the same command
    again goes on from the checkpoint, and its progress says so."""
    run_dir = str(tmp_path / "R")
    command = [sys.executable, "-m", "isopack_analysis", "study", "--series", "A", "--samples", "1", "--n", "300",
               "--assemble-only", "--var", "checkpoint_every", str(EVERY), "--out", run_dir]
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    checkpoint = os.path.join(run_dir, "states", STEM + ".checkpoint")
    driver = subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not os.path.exists(checkpoint) and driver.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    driver.send_signal(signal.SIGTERM)
    driver.wait(timeout=30)
    assert os.path.exists(checkpoint), "the study ended or wrote no checkpoint before it was killed"
    again = subprocess.run(command, env=env, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stdout + again.stderr
    assert re.search(rf"A-1: RESUMED {STEM} from its checkpoint at step \d+", again.stdout), again.stdout
    assert f"ASSEMBLED {STEM}" in again.stdout
    assert not os.path.exists(checkpoint)
