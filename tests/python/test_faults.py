# SPDX-License-Identifier: GPL-2.0-only
"""Faults while a run writes its states (issue 27): a disk that fills at each successive write of a
cycle's files, torn and corrupt state files, a missing middle state. After the fault, a resumed
run must end with the rows of an uninterrupted one, nothing torn read or kept.

The full disk is a tmpfs of the size at which the write fails (root and mount needed; the test is
skipped otherwise). tmpfs counts whole pages, so the size for write i is one page less than the
pages the uninterrupted run holds once write i is done."""
import os
import shutil
import subprocess
import uuid

import pytest

from deck_run import CYCLE, LMP, QUICK, deck
from isopack_analysis.io import summary

PAGE = 4096
START = "A-1-00-assemble"
SERIES = "F"    # the cycle records its start state under its own name: state 0 is written too


def cycle(run_dir, log, **extra):
    variables = dict(QUICK, **CYCLE, series=SERIES, sample=1, dir=run_dir, start=os.path.join(os.path.dirname(run_dir),
                     "start", START + ".restart"), summary=os.path.join(run_dir, "summary.tsv"), **extra)
    return deck("cycle.lmp", log, **variables)


def pages(directory):
    total = 0
    for folder, _, names in os.walk(directory):
        total += sum(-(-os.path.getsize(os.path.join(folder, name)) // PAGE) for name in names)
    return total


def assert_same_rows(resumed, uninterrupted):
    """The same states, with the same values: a resumed state starts from the restart file, whose set-up
    evaluates the viscous forces at full-step velocities (doc/study.md, "Resuming"), so the values are
    compared to 1e-6 and the steps to 2 %; wall_s not at all."""
    names = summary.SUMMARY_COLUMNS
    assert [row[names.index("state")] for row in resumed] == [row[names.index("state")] for row in uninterrupted]
    for mine, theirs in zip(resumed, uninterrupted):
        for name, a, b in zip(names, mine, theirs):
            if name in ("series", "leg", "state"):
                assert a == b, (name, mine)
            elif name == "steps":
                assert float(a) == pytest.approx(float(b), rel=0.02), (name, mine[names.index("state")])
            elif name != "wall_s":
                assert float(a) == pytest.approx(float(b), rel=1e-6, abs=1e-12, nan_ok=True), \
                    (name, mine[names.index("state")])


class Tmpfs:
    def __init__(self, path):
        self.path = path
        os.makedirs(path, exist_ok=True)
        self.mounted = False

    def mount(self, kib):
        options = f"size={kib}k"
        if self.mounted:
            options = "remount," + options
        result = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", self.path], capture_output=True,
                                text=True)
        if result.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs ({result.stderr.strip()}): the full-disk test needs root")
        self.mounted = True

    def unmount(self):
        if self.mounted:
            subprocess.run(["umount", self.path], check=True)
            self.mounted = False


@pytest.fixture(scope="module")
def cycle_reference(assembled, tmp_path_factory):
    """The uninterrupted cycle's rows, and the pages its run directory holds after each of its writes
    (state by state: restart, grains, contacts, manifest, row, summary), measured on tmpfs."""
    if not LMP:
        pytest.skip("ISOPACK_LMP is not set: run through ./isopack test")
    if os.geteuid() != 0 or not shutil.which("mount"):
        pytest.skip("the full-disk test mounts a tmpfs: it needs root")
    base = str(tmp_path_factory.mktemp("faults"))
    os.makedirs(os.path.join(base, "start"))
    for suffix in (".restart", ".row", ".check", ".grains", ".contacts"):
        if os.path.exists(os.path.join(assembled, "states", START + suffix)):
            shutil.copy(os.path.join(assembled, "states", START + suffix), os.path.join(base, "start"))
    disk = Tmpfs(os.path.join(base, "run"))
    disk.mount(64 * 1024)
    try:
        status, output = cycle(disk.path, os.path.join(base, "reference.log"))
        assert status == 0, output
        rows = summary.read_rows(disk.path)
        states = sorted(os.listdir(os.path.join(disk.path, "states")))
        usage = []
        for row in rows:
            stem = row[summary.SUMMARY_COLUMNS.index("state")]
            for suffix in (".restart", ".grains", ".contacts", ".check", ".row"):
                size = os.path.getsize(os.path.join(disk.path, "states", stem + suffix))
                usage.append((stem + suffix, -(-size // PAGE)))
        total = pages(disk.path)
    finally:
        disk.unmount()
    return {"base": base, "rows": rows, "usage": usage, "pages": total, "states": states}


def fill_points(reference):
    """(file, tmpfs size in KiB) at which each write fails: one page short of what the run holds once
    the file is written (summary.tsv's one page counted from the first row, whose append is a write too)."""
    points, held, summary_pages = [], 0, 0
    for name, count in reference["usage"]:
        points.append((name, (held + summary_pages + count - 1) * PAGE // 1024))
        held += count
        if name.endswith(".row") and not summary_pages:
            points.append(("summary.tsv", (held + summary_pages) * PAGE // 1024))
            summary_pages = 1
    return points


@pytest.mark.parametrize("which", range(16))
def test_a_disk_full_at_each_write_resumes_to_the_uninterrupted_rows(cycle_reference, which):
    reference = cycle_reference
    points = fill_points(reference)
    name, kib = points[which]
    disk = Tmpfs(os.path.join(reference["base"], "fault-" + uuid.uuid4().hex[:8]))
    disk.mount(kib)
    try:
        status, output = cycle(disk.path, os.path.join(reference["base"], f"fault-{which}.log"))
        # the disk filled while this file was written: LAMMPS stopped with an error (a restart's last
        # buffer is lost silently by LAMMPS's write_restart: the next dump's write then fails)
        errors = [line for line in output.splitlines() if line.startswith("ERROR")]
        assert status != 0 and errors and "No space left on device" in errors[-1], output[-2000:]
        if name.endswith((".check", ".row", ".tsv")):    # IsoPack's own writes name their file
            assert name.split(".")[-1] in errors[-1] and disk.path in errors[-1], errors
        assert not [n for n in os.listdir(os.path.join(disk.path, "states")) if n.endswith(".tmp")]
        disk.mount(64 * 1024)
        status, output = cycle(disk.path, os.path.join(reference["base"], f"resumed-{which}.log"))
        assert status == 0, output[-3000:]
        assert_same_rows(summary.read_rows(disk.path), reference["rows"])
        assert sorted(os.listdir(os.path.join(disk.path, "states"))) == reference["states"]
    finally:
        disk.unmount()


@pytest.fixture(scope="module")
def complete_cycle(assembled, tmp_path_factory):
    """An uninterrupted cycle in an ordinary directory: the faults below are made on copies of it."""
    if not LMP:
        pytest.skip("ISOPACK_LMP is not set: run through ./isopack test")
    base = str(tmp_path_factory.mktemp("torn"))
    os.makedirs(os.path.join(base, "start"))
    for suffix in (".restart", ".row", ".check", ".grains", ".contacts"):
        shutil.copy(os.path.join(assembled, "states", START + suffix), os.path.join(base, "start"))
    run_dir = os.path.join(base, "complete")
    status, output = cycle(run_dir, os.path.join(base, "complete.log"))
    assert status == 0, output
    return run_dir


def copy_of(complete, tmp_path):
    run_dir = str(tmp_path / "run")
    shutil.copytree(complete, run_dir)
    shutil.copytree(os.path.join(complete, "..", "start"), str(tmp_path / "start"))
    return run_dir


def flip_a_byte(path, at):
    with open(path, "r+b") as handle:
        handle.seek(at)
        byte = handle.read(1)
        handle.seek(at)
        handle.write(bytes([byte[0] ^ 0x10]))


def truncate_by(path, count):
    with open(path, "r+b") as handle:
        handle.truncate(os.path.getsize(path) - count)


LAST = f"{SERIES}-1-02-down"


@pytest.mark.parametrize("fault", ["restart bit flipped", "contacts torn", "grains torn", "row torn",
                                   "manifest missing a file"])
def test_a_torn_or_corrupt_last_state_is_said_and_recomputed(complete_cycle, tmp_path, fault):
    """A bit-flipped restart said only "Lost atoms" when a run resumed from it; a torn dump was read."""
    run_dir = copy_of(complete_cycle, tmp_path)
    stem = os.path.join(run_dir, "states", LAST)
    if fault == "restart bit flipped":
        flip_a_byte(stem + ".restart", os.path.getsize(stem + ".restart") // 2)
    elif fault == "contacts torn":
        truncate_by(stem + ".contacts", 30)
    elif fault == "grains torn":
        truncate_by(stem + ".grains", 1)
    elif fault == "row torn":
        truncate_by(stem + ".row", 5)
    else:
        with open(stem + ".check") as handle:
            kept = [line for line in handle if not line.startswith("grains")]
        with open(stem + ".check", "w") as handle:
            handle.writelines(kept)
    rows_before = summary.read_rows(complete_cycle)
    status, output = cycle(run_dir, str(tmp_path / "resumed.log"))
    assert status == 0, output[-3000:]
    warning = [line for line in output.splitlines() if line.startswith("WARNING: state_files:")]
    assert warning and f"the state is recomputed (its row is kept as {stem}.row.torn)" in warning[0], output[-3000:]
    named = {"restart bit flipped": f"{stem}.restart differs from its size and checksum in {stem}.check (corrupt)",
             "contacts torn": f"{stem}.contacts ", "grains torn": f"{stem}.grains does not end in a newline (torn)",
             "row torn": f"{stem}.row does not end in a newline (torn)",
             "manifest missing a file": f"{stem}.grains differs from its size and checksum in {stem}.check"}[fault]
    assert named in warning[0]
    assert_same_rows(summary.read_rows(run_dir), rows_before)
    assert os.path.exists(stem + ".row.torn")


def test_a_state_whose_restart_is_corrupt_is_not_resumed_from(complete_cycle, tmp_path):
    """The restart a deck reads is verified first: a corrupt start state stops the cycle with its name."""
    run_dir = copy_of(complete_cycle, tmp_path)
    shutil.rmtree(run_dir)
    start = str(tmp_path / "start" / (START + ".restart"))
    flip_a_byte(start, 200)
    status, output = cycle(run_dir, str(tmp_path / "corrupt.log"))
    assert status != 0
    assert f"ERROR: state_files verify: {start} differs from its size and checksum in" in output, output[-2000:]
    assert not os.path.exists(os.path.join(run_dir, "summary.tsv"))


def test_a_missing_middle_state_does_not_rewrite_the_later_ones(complete_cycle, tmp_path):
    """doc/study.md says resuming rewrites nothing complete: a deleted middle row made the rerun recompute
    and overwrite every later state."""
    run_dir = copy_of(complete_cycle, tmp_path)
    middle = os.path.join(run_dir, "states", f"{SERIES}-1-01-up")
    os.remove(middle + ".row")
    later = {name: os.path.getmtime(os.path.join(run_dir, "states", name))
             for name in os.listdir(os.path.join(run_dir, "states")) if name.startswith(LAST)}
    status, output = cycle(run_dir, str(tmp_path / "resumed.log"))
    assert status != 0
    assert (f"ERROR: cycle.lmp: state 1 of {SERIES}-1 is missing but the later state {LAST} is complete: resuming "
            "would rewrite it") in output, output[-2000:]
    assert {name: os.path.getmtime(os.path.join(run_dir, "states", name)) for name in later} == later


def test_the_manifest_is_the_crc_python_computes(complete_cycle):
    """src/whole_files.h's CRC-32 against zlib's (statefiles.py): independent implementations."""
    from isopack_analysis.io import statefiles
    for row in summary.read_rows(complete_cycle):
        stem = os.path.join(complete_cycle, "states", row[summary.SUMMARY_COLUMNS.index("state")])
        listed = statefiles.manifest(stem)
        assert set(listed) == set(statefiles.STATE_FILE_SUFFIXES)
        for suffix in statefiles.STATE_FILE_SUFFIXES:
            assert statefiles.digest(f"{stem}.{suffix}") == listed[suffix]
            assert statefiles.file_problem(stem, suffix) is None


def column(rows, name):
    return [row[summary.SUMMARY_COLUMNS.index(name)] for row in rows]


def test_a_cycle_keeps_its_start_state_flag_and_marks_every_row(complete_cycle):
    """State 0 is the start state under the cycle's name: its flag is the source row's, not a `run 0`'s
    test of the forces of v(t+dt)."""
    with open(os.path.join(complete_cycle, "..", "start", START + ".row")) as handle:
        source = handle.read().rstrip("\n").split("\t")
    rows = summary.read_rows(complete_cycle)
    assert column(rows, "equilibrated")[0] == source[summary.SUMMARY_COLUMNS.index("equilibrated")] == "1"
    assert column(rows, "start_equilibrated") == ["1"] * len(rows)


def test_a_cycle_from_an_unequilibrated_state_runs_only_when_asked_and_says_so(complete_cycle, tmp_path):
    """validation/n4000's A-5, A1M-5 and A3M-5 were cycled from an assembly stopped at the step limit,
    and nothing said so."""
    run_dir = copy_of(complete_cycle, tmp_path)
    shutil.rmtree(run_dir)
    row_path = str(tmp_path / "start" / (START + ".row"))
    with open(row_path) as handle:
        fields = handle.read().rstrip("\n").split("\t")
    fields[summary.SUMMARY_COLUMNS.index("equilibrated")] = "0"
    with open(row_path, "w") as handle:
        handle.write("\t".join(fields) + "\n")
    status, output = cycle(run_dir, str(tmp_path / "refused.log"))
    assert status != 0
    assert "did not reach equilibrium (its row says equilibrated 0); give -var start_unequilibrated run" in output
    assert not os.path.exists(os.path.join(run_dir, "summary.tsv"))
    status, output = cycle(run_dir, str(tmp_path / "asked.log"), start_unequilibrated="run")
    assert status == 0, output[-2000:]
    assert "WARNING: cycle.lmp: the start state" in output
    rows = summary.read_rows(run_dir)
    assert column(rows, "equilibrated")[0] == "0"
    assert column(rows, "start_equilibrated") == ["0"] * len(rows)
