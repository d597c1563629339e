# SPDX-License-Identifier: GPL-2.0-only
"""One run directory, one writer, and the drivers' failures as one line (issue 27): the lock taken
before the run-record check, a stale lock cleared, a killed driver leaving no solver, a torn
run.json or summary.tsv named with its file, --out at a file, a demo whose analysis failed."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import PYTHON_DIR, ROOT
from isopack_analysis import AnalysisError
from isopack_analysis.campaign import demo
from isopack_analysis.campaign import drivers
from isopack_analysis.campaign import launch
from isopack_analysis.io import readers
from isopack_analysis.campaign import runlock
from isopack_analysis.campaign import study
from isopack_analysis.io import summary


def test_a_second_writer_is_refused_naming_the_first(tmp_path):
    run_dir = str(tmp_path / "R")
    with runlock.held(run_dir, "./isopack study --out R"):
        holder = subprocess.run([sys.executable, "-c", f"import sys; sys.path.insert(0, {PYTHON_DIR!r}); "
                                 f"from isopack_analysis.campaign import runlock; runlock.acquire({run_dir!r}, 'second')"],
                                capture_output=True, text=True)
        assert holder.returncode != 0
        assert f"{run_dir} is in use by another run (pid {os.getpid()}" in holder.stderr
        assert "./isopack study --out R" in holder.stderr
    assert not os.path.exists(os.path.join(run_dir, "run.lock"))    # a driver that ends removes it


def test_a_stale_lock_is_cleared_with_a_note(tmp_path):
    run_dir = tmp_path / "R"
    run_dir.mkdir()
    # what a driver killed with -9 leaves: the file, naming a process that is gone, and no flock
    (run_dir / "run.lock").write_text(json.dumps({"pid": 999999, "host": "h", "time": "t", "command": "old"}) + "\n")
    note = runlock.acquire(str(run_dir), "new")
    try:
        assert note == "cleared the stale lock of pid 999999 on h, since t: old (that process is gone)"
        assert json.loads((run_dir / "run.lock").read_text())["pid"] == os.getpid()
    finally:
        runlock.release(str(run_dir))


def test_two_studies_started_together_on_one_directory_one_runs(tmp_path):
    """Both passed the run-record check before (a race) and mixed their cycles: now the second one
    stops at the lock, before its check, and nothing of it is written."""
    run_dir = str(tmp_path / "R")
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR, ISOPACK_LMP="/bin/sleep")    # a solver that waits
    with runlock.held(run_dir, "the first study"):
        second = subprocess.run([sys.executable, "-m", "isopack_analysis", "study", "--series", "A", "--samples", "1",
                                 "--n", "50", "--pmax", "1e5", "--out", run_dir], capture_output=True, text=True,
                                env=env, cwd=ROOT)
        assert sorted(os.listdir(run_dir)) == ["run.lock"]    # nothing of the second study
    assert second.returncode == 2
    assert second.stderr.strip().startswith(f"study: error: {run_dir} is in use by another run (pid {os.getpid()}")
    assert "the first study" in second.stderr and "Traceback" not in second.stderr


def children_of(pid):
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as handle:
                    fields = handle.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGKILL])
def test_a_killed_driver_leaves_no_solver(tmp_path, how):
    """The solver is started through setpriv --pdeathsig: it ends with the thread that started it."""
    if not launch.ends_with_parent(["x"])[0].endswith("setpriv"):
        pytest.skip("util-linux's setpriv is missing")
    solver = tmp_path / "lmp"
    solver.write_text("#!/bin/sh\nexec sleep 300\n")
    solver.chmod(0o755)
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR, ISOPACK_LMP=str(solver))
    driver = subprocess.Popen([sys.executable, "-m", "isopack_analysis", "study", "--series", "D", "--samples", "1",
                               "--n", "50", "--pmax", "1e5", "--out", str(tmp_path / "R")], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 30
    solvers = []
    while time.time() < deadline and not solvers:
        solvers = [child for middle in children_of(driver.pid) for child in [middle] + children_of(middle)]
        time.sleep(0.1)
    assert solvers, "the driver started no solver"
    driver.send_signal(how)
    driver.wait(timeout=30)
    deadline = time.time() + 10
    while time.time() < deadline and any(alive(pid) for pid in solvers):
        time.sleep(0.1)
    assert not any(alive(pid) for pid in solvers)


def test_out_at_a_file_or_a_read_only_place_is_one_line(tmp_path, capsys):
    a_file = tmp_path / "file"
    a_file.write_text("x")
    assert study.main(["--series", "A", "--samples", "1", "--n", "50", "--out", str(a_file)]) == 2
    assert capsys.readouterr().err.strip() == f"study: error: --out {a_file}: not a directory"
    assert demo.main(["--n", "50", "--out", "/proc/isopack-run"]) == 2
    message = capsys.readouterr().err.strip()
    assert message.startswith("demo: error: /proc/isopack-run") and "\n" not in message


def test_a_torn_run_record_is_named(tmp_path, capsys):
    run_dir = tmp_path / "R"
    run_dir.mkdir()
    (run_dir / "run.json").write_text('{"format": 2, "jobs": {"A-1"')
    assert demo.main(["--n", "50", "--series", "A", "--out", str(run_dir)]) == 2
    message = capsys.readouterr().err.strip()
    assert message.startswith(f"demo: error: {run_dir}/run.json: not a whole run record") and "\n" not in message


def summary_with(tmp_path, last_line, newline=True):
    run_dir = tmp_path / "R"
    run_dir.mkdir(exist_ok=True)
    fixture = os.path.join(ROOT, "tests", "python", "fixtures", "run", "summary.tsv")
    with open(fixture) as handle:
        lines = handle.read().splitlines()
    (run_dir / "summary.tsv").write_text("\n".join(lines[:3] + [last_line]) + ("\n" if newline else ""))
    return str(run_dir), lines


def test_a_torn_or_garbage_summary_row_is_named_not_read(tmp_path):
    run_dir, lines = summary_with(tmp_path, "")
    whole = lines[3]
    diameter = lines[0].split("\t").index("diameter")
    torn = "\t".join(whole.split("\t")[:diameter] + ["1"])    # 1e-3 torn to 1: a 1 m bead
    for last, newline, message in [(torn, False, "its last line does not end in a newline (torn)"),
                                   (torn, True, f"summary.tsv:4: {diameter + 1} fields, the header has"),
                                   ("\t".join(whole.split("\t")[:21]), True, "summary.tsv:4: 21 fields"),
                                   ("nan\tnan\tnan", True, "summary.tsv:4: 3 fields")]:
        run_dir, _ = summary_with(tmp_path, last, newline)
        with pytest.raises(AnalysisError) as error:
            readers.read_summary_rows(run_dir)
        assert message in str(error.value), last


def test_a_torn_row_file_is_not_read_and_said(tmp_path, capsys):
    states = tmp_path / "R" / "states"
    states.mkdir(parents=True)
    row = "\t".join(["A", "1", "assemble"] + ["1"] * (len(summary.SUMMARY_COLUMNS) - 3))
    (states / "A-1-00-assemble.row").write_text(row + "\n")
    (states / "A-1-01-up.row").write_text(row[:40])
    assert len(summary.read_rows(str(tmp_path / "R"))) == 1
    assert f"{states}/A-1-01-up.row does not hold one whole line (torn): not read" in capsys.readouterr().err


def test_a_demo_whose_analysis_failed_fails(tmp_path, monkeypatch, capsys):
    """The demo said "the analysis stopped with status 1" and exited 0."""
    run_dir = tmp_path / "R"
    run_dir.mkdir()
    fixture = os.path.join(ROOT, "tests", "python", "fixtures", "run", "summary.tsv")
    (run_dir / "summary.tsv").write_text(open(fixture).read())    # rows whose dumps are missing
    assert drivers.finish("demo", str(run_dir), {}, analyse=True) == 1
    assert "demo: the analysis FAILED with status 2" in capsys.readouterr().err


def test_a_full_disk_while_the_summary_is_rebuilt_is_one_line_and_leaves_no_aside_copy(tmp_path):
    """rebuild_summary died with an OSError traceback and left an empty summary.tsv.tmp."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=8k", "tmpfs", str(disk)]).returncode:
        pytest.skip("needs root to mount a tmpfs")
    try:
        states = disk / "states"
        states.mkdir()
        row = "\t".join(["A", "1", "assemble"] + ["1"] * (len(summary.SUMMARY_COLUMNS) - 4) + ["A-1-00-assemble"])
        (states / "A-1-00-assemble.row").write_text(row + "\n")
        filler = os.open(disk / "filler", os.O_WRONLY | os.O_CREAT)
        try:
            while os.write(filler, b"x" * 4096):
                pass
        except OSError:
            pass
        os.close(filler)
        with pytest.raises(AnalysisError) as error:
            summary.rebuild_summary(str(disk))
        assert str(error.value).startswith(f"{disk}/summary.tsv: cannot be written (No space left on device)")
        assert not os.path.exists(disk / "summary.tsv.tmp")
    finally:
        subprocess.run(["umount", str(disk)])
