"""A deck that fails without an ERROR line of LAMMPS (the launcher failed: srun without PMI, a
missing mpirun) is reported with the launcher's own last output, not only its exit status."""
import os
import stat

import pytest

from analysis import runner


def test_a_failing_launcher_is_shown(tmp_path, monkeypatch):
    launcher = tmp_path / "launcher"
    launcher.write_text("#!/bin/sh\necho \"OMPI was not built with SLURM's PMI support\" >&2\nexit 1\n")
    launcher.chmod(launcher.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("MPI_LAUNCHER", f"{launcher} --ntasks")
    monkeypatch.setenv("ISOPACK_LMP", "/bin/true")
    with pytest.raises(runner.RunError) as failure:
        runner.run_deck("assemble.lmp", {}, os.path.join(tmp_path, "x.log"), "A-1", runner.Progress(quiet_thermo=True),
                        ranks=2)
    message = str(failure.value)
    assert "assemble.lmp failed: exit status 1; its last output: OMPI was not built with SLURM's PMI support" in message
