# SPDX-License-Identifier: GPL-2.0-only
"""A deck that fails without an ERROR line of LAMMPS (the launcher failed: srun without PMI, a
missing mpirun) is reported with the launcher's own error output, not only its exit status; the
whole of it is kept next to the log. The real launchers on a real Slurm: test_slurm_cluster.py."""
import os
import stat

import pytest

from isopack_analysis.campaign import launch
from isopack_analysis.campaign import progress

# What `srun --exclusive --ntasks 2 lmp` printed on stderr inside a Slurm 22.05 allocation (Debian 12,
# Open MPI 4.1.4 without Slurm's PMI), shortened: the same banner once per rank, "[host:pid]" prefixes.
RANK_BANNER = """--------------------------------------------------------------------------
The application appears to have been direct launched using "srun",
but OMPI was not built with SLURM's PMI support and therefore cannot
execute. There are several options for building PMI support under

Please configure as appropriate and try again.
--------------------------------------------------------------------------
*** An error occurred in MPI_Init
[vm:{pid}] Local abort before MPI_INIT completed completed successfully, but am not able to aggregate error messages, and not able to guarantee that all other processes were killed!
"""
SRUN_WITHOUT_PMI = ("[vm:23641] OPAL ERROR: Unreachable in file ext3x_client.c at line 112\n"
                    "[vm:23640] OPAL ERROR: Unreachable in file ext3x_client.c at line 112\n" +
                    RANK_BANNER.format(pid=23640) + RANK_BANNER.format(pid=23641) +
                    "srun: error: vm: tasks 0-1: Exited with exit code 1\n")


def failing_launcher(tmp_path, monkeypatch, stderr_text, stdout_text=""):
    (tmp_path / "stderr.txt").write_text(stderr_text)
    (tmp_path / "stdout.txt").write_text(stdout_text)
    launcher = tmp_path / "launcher"
    launcher.write_text(f"#!/bin/sh\ncat {tmp_path / 'stdout.txt'}\ncat {tmp_path / 'stderr.txt'} >&2\nexit 1\n")
    launcher.chmod(launcher.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("MPI_LAUNCHER", f"{launcher} --ntasks")
    monkeypatch.setenv("ISOPACK_LMP", "/bin/true")
    log = os.path.join(tmp_path, "A-1-assemble-1.log")
    with pytest.raises(launch.RunError) as failure:
        launch.run_deck("assemble.lmp", {}, log, "A-1", progress.Progress(quiet_thermo=True), ranks=2)
    return str(failure.value), log


def test_a_failing_launcher_is_shown(tmp_path, monkeypatch):
    message, _ = failing_launcher(tmp_path, monkeypatch, "OMPI was not built with SLURM's PMI support\n")
    assert "assemble.lmp failed: exit status 1; the launcher's error output: OMPI was not built with SLURM's PMI " \
           "support" in message


def test_srun_without_pmi_is_shown_once_with_its_last_word(tmp_path, monkeypatch):
    message, log = failing_launcher(tmp_path, monkeypatch, SRUN_WITHOUT_PMI)
    assert "but OMPI was not built with SLURM's PMI support and therefore cannot" in message
    assert message.count("OMPI was not built") == 1 and message.count("OPAL ERROR") == 1    # once, not per rank
    assert "srun: error: vm: tasks 0-1: Exited with exit code 1" in message
    assert "-----" not in message and "[vm:" not in message
    stderr_file = log[:-len(".log")] + ".stderr"
    assert f"error output: {stderr_file}" in message
    with open(stderr_file) as handle:
        assert handle.read() == SRUN_WITHOUT_PMI


def test_lammps_own_error_line_comes_first(tmp_path, monkeypatch):
    message, _ = failing_launcher(tmp_path, monkeypatch, "MPI_ABORT was invoked on rank 0\n",
                                  "ERROR: Unrecognized pair style 'gran/hertz/mindlin' (src/force.cpp:275)\n")
    assert "assemble.lmp failed: ERROR: Unrecognized pair style 'gran/hertz/mindlin'" in message


def test_a_plugin_that_did_not_load_is_said_with_lammps_reason(tmp_path, monkeypatch):
    """A plugin built for another LAMMPS version fails in dlopen; LAMMPS then stops at the first IsoPack
    command with "Unknown command" only (issue 27)."""
    undefined = ("Open of file /p/isopackplugin.so failed: /p/isopackplugin.so: undefined symbol: "
                 "_ZNK9LAMMPS_NS8Variable8get_nameEi")
    message, _ = failing_launcher(tmp_path, monkeypatch, "", f"LAMMPS (4 Feb 2025)\n{undefined}\nLoaded 0 plugins from "
                                  "/p\nERROR: Unknown command: check_variables assemble.lmp x (src/input.cpp:314)\n")
    assert "Unknown command: check_variables" in message
    assert f"; the IsoPack plugin is not loaded into this LAMMPS: LAMMPS_PLUGIN_PATH must name" in message
    assert f"(LAMMPS said: {undefined})" in message
    other, _ = failing_launcher(tmp_path, monkeypatch, "", "ERROR: Unknown command: velocityy all (src/input.cpp:314)\n")
    assert "plugin is not loaded" not in other


def test_the_decks_are_copied_once_per_content(tmp_path):
    """One logs/decks-<time> copy piled up per invocation (issue 27)."""
    first = launch.snapshot_decks(str(tmp_path))
    assert launch.snapshot_decks(str(tmp_path)) == first
    assert sorted(os.listdir(tmp_path / "logs")) == [os.path.basename(first)]
    assert sorted(os.listdir(first)) == sorted(name for name in os.listdir(launch.deck_dir())
                                               if name.endswith((".lmp", ".tsv")))


def test_a_silent_failure_shows_the_last_screen_lines(tmp_path, monkeypatch):
    message, _ = failing_launcher(tmp_path, monkeypatch, "", "launcher: no such host\n")
    assert "exit status 1; its last output: launcher: no such host" in message


def test_samples_run_at_once_are_not_bound_to_the_same_cores(monkeypatch):
    monkeypatch.delenv("MPI_LAUNCHER", raising=False)
    command = launch.mpi_prefix(2)
    assert command[:3] == ["mpirun", "-np", "2"]
    assert command[command.index("--bind-to") + 1] == "none"
    assert launch.mpi_prefix(1) == []
