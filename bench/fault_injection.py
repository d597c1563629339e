# SPDX-License-Identifier: GPL-2.0-only
"""Fault injection on a whole study (issue 27): a 200-bead study of series A (one sample, cycled to
sqrt(10) P0 and back) is killed, or its disk fills, at each successive write of a state's file; the
same command run again must end with the summary of an uninterrupted run, with no file left torn.

    eval "$(./isopack env)"; /usr/bin/python3 bench/fault_injection.py [--n 200] [--mode kill fill] [--out DIR]

kill: the driver gets SIGKILL as soon as the i-th file of states/ appears (while it, or the next, is
being written); its solver must die with it (no lmp left), and the rerun resumes. fill: the run
directory is a tmpfs one page short of holding the i-th file once written (logs/ on another disk, so
that only the run's own files count); root is needed to mount it. Prints one line per fault and the
totals; exit status 1 if any fault ended otherwise. bench/README.md has the figures."""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

from isopack_analysis.io import summary  # noqa: E402

PAGE = 4096
SUFFIXES = (".restart", ".grains", ".contacts", ".check", ".row")


def study_command(run_dir, n):
    return [sys.executable, "-m", "isopack_analysis", "study", "--series", "A", "--samples", "1", "--n", str(n),
            "--pmax", "3.1622776601683795e4", "--jobs", "1", "--quiet", "--var", "thermo_every", "1000000",
            "--out", run_dir]


def environment():
    return dict(os.environ, PYTHONPATH=os.path.join(ROOT, "analysis"))


def run_study(run_dir, n):
    result = subprocess.run(study_command(run_dir, n), env=environment(), cwd=ROOT, capture_output=True, text=True)
    return result.returncode, result.stdout + result.stderr


def rows_of(run_dir):
    """summary.tsv's rows without their wall-clock column."""
    wall = summary.SUMMARY_COLUMNS.index("wall_s")
    with open(os.path.join(run_dir, "summary.tsv")) as handle:
        lines = handle.read().splitlines()[1:]
    return [line.split("\t")[:wall] + line.split("\t")[wall + 1:] for line in lines]


def state_files(run_dir):
    folder = os.path.join(run_dir, "states")
    if not os.path.isdir(folder):
        return []
    return sorted(name for name in os.listdir(folder) if name.endswith(SUFFIXES))


def newest_first(run_dir):
    folder = os.path.join(run_dir, "states")
    names = os.listdir(folder) if os.path.isdir(folder) else []
    return sorted(names, key=lambda name: -os.path.getmtime(os.path.join(folder, name)))


def lmp_processes():
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/cmdline", "rb") as handle:
                    words = handle.read().split(b"\0")
            except OSError:
                continue
            if words and os.path.basename(words[0]) == b"lmp" and any(b"/fault-" in word for word in words):
                found.append(int(entry))
    return found


def same_rows(resumed, reference, tolerance=1e-6):
    """The same states, text fields equal, numbers within `tolerance` (a resumed state starts from its
    restart: doc/study.md, "Resuming"), steps within 2 %."""
    if len(resumed) != len(reference):
        return False
    steps = summary.SUMMARY_COLUMNS.index("steps")
    for mine, theirs in zip(resumed, reference):
        for k, (a, b) in enumerate(zip(mine, theirs)):
            try:
                x, y = float(a), float(b)
            except ValueError:
                if a != b:
                    return False
                continue
            bound = 0.02 if k == steps else tolerance
            if abs(x - y) > bound * max(abs(x), abs(y), 1e-12) and not (x != x and y != y):
                return False
    return True


def kill_at(base, n, index, reference):
    run_dir = os.path.join(base, f"fault-kill-{index}")
    driver = subprocess.Popen(study_command(run_dir, n), env=environment(), cwd=ROOT, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    while driver.poll() is None and len(state_files(run_dir)) <= index:
        time.sleep(0.005)
    seen = newest_first(run_dir)
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    deadline = time.time() + 10
    while lmp_processes() and time.time() < deadline:
        time.sleep(0.05)
    orphans = lmp_processes()
    status, output = run_study(run_dir, n)
    ok = status == 0 and not orphans and same_rows(rows_of(run_dir), reference["rows"]) \
        and state_files(run_dir) == reference["files"]
    why = "" if status == 0 else "; " + " | ".join(line for line in output.splitlines() if "error" in line.lower())[:200]
    return ok, f"killed with {seen[0] if seen else 'nothing'} the newest file; orphans {len(orphans)}; rerun status {status}{why}"


def mount(path, kib, again=False):
    options = ("remount," if again else "") + f"size={kib}k"
    subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", path], check=True)


def tmpfs_run_dir(base, name, kib):
    """A run directory on a tmpfs of kib KiB, its logs/ on the ordinary disk."""
    run_dir = os.path.join(base, name)
    os.makedirs(run_dir)
    mount(run_dir, kib)
    logs = os.path.join(base, name + "-logs")
    os.makedirs(logs)
    os.symlink(logs, os.path.join(run_dir, "logs"))
    return run_dir


def pages(path):
    return -(-os.path.getsize(path) // PAGE)


def fill_at(base, n, index, reference):
    name, kib = reference["fill"][index]
    run_dir = tmpfs_run_dir(base, f"fault-fill-{index}", kib)
    try:
        status, output = run_study(run_dir, n)
        said = [line for line in output.splitlines() if "No space left on device" in line]
        mount(run_dir, 256 * 1024, again=True)
        again, _ = run_study(run_dir, n)
        ok = status != 0 and bool(said) and again == 0 and same_rows(rows_of(run_dir), reference["rows"]) \
            and state_files(run_dir) == reference["files"]
        return ok, f"full at {name} ({kib} KiB): status {status}, {said[-1][:90] if said else 'no message'}; rerun {again}"
    finally:
        subprocess.run(["umount", run_dir])


def reference_run(base, n):
    run_dir = tmpfs_run_dir(base, "fault-reference", 256 * 1024)
    try:
        start = time.time()
        status, output = run_study(run_dir, n)
        if status != 0:
            sys.exit(f"the uninterrupted study failed:\n{output}")
        wall = time.time() - start
        files = state_files(run_dir)
        rows = rows_of(run_dir)
        state_pages = 0
        order = []
        for row in summary.read_rows(run_dir):
            stem = row[summary.SUMMARY_COLUMNS.index("state")]
            order += [(stem + suffix, pages(os.path.join(run_dir, "states", stem + suffix))) for suffix in SUFFIXES]
        state_pages = sum(count for _, count in order)
        total = int(subprocess.run(["df", "--output=used", "-k", run_dir], capture_output=True,
                                   text=True).stdout.split()[-1]) // 4
        base_pages = total - state_pages    # run.json, summary.tsv: there before the first state
        fill, held = [], base_pages
        for name, count in order:
            fill.append((name, (held + count - 1) * PAGE // 1024))
            held += count
    finally:
        subprocess.run(["umount", run_dir])
    return {"rows": rows, "files": files, "fill": fill, "wall": wall}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--mode", nargs="+", choices=["kill", "fill"], default=["kill", "fill"])
    parser.add_argument("--out", default=os.path.join(ROOT, "results", "fault-injection"))
    args = parser.parse_args()
    if not os.environ.get("ISOPACK_LMP"):
        sys.exit("ISOPACK_LMP is not set: eval \"$(./isopack env)\" first")
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    reference = reference_run(args.out, args.n)
    print(f"uninterrupted: {len(reference['rows'])} states, {len(reference['files'])} files, {reference['wall']:.0f} s")
    failed = 0
    for mode in args.mode:
        start, count = time.time(), len(reference["files"])
        for index in range(count):
            ok, what = (kill_at if mode == "kill" else fill_at)(args.out, args.n, index, reference)
            failed += not ok
            print(f"{mode} {index + 1}/{count}: {'same summary' if ok else 'DIFFERS'}; {what}", flush=True)
        print(f"{mode}: {count} faults in {time.time() - start:.0f} s")
    print(f"faults ending otherwise than in the uninterrupted summary: {failed}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
