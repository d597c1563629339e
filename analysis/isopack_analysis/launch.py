# SPDX-License-Identifier: GPL-2.0-only
"""Launching one deck: the command line (mpirun or MPI_LAUNCHER, lmp, the deck's variables), a
snapshot of the decks for a run, and the deck's end, with LAMMPS's or the launcher's own words when
it fails."""
import os
import re
import shlex
import shutil
import subprocess
import threading
import time

from .paths import CHECKOUT, deck_dir


class RunError(RuntimeError):
    """A deck stopped with an error; the message is LAMMPS's own ERROR line."""


def lmp_executable():
    lmp = os.environ.get("ISOPACK_LMP")
    if not lmp:
        raise RunError("ISOPACK_LMP is not set: run through ./isopack (demo, study) or eval \"$(./isopack env)\"")
    return lmp


# tools/mpi-prefix holds the mpirun flags for every caller, bash and Python; it travels with this package
MPI_PREFIX = os.path.join(CHECKOUT, "tools", "mpi-prefix")


def mpi_prefix(ranks):
    """The words in front of lmp for `ranks` ranks: mpirun and its flags, MPI_LAUNCHER's if set, none for 1."""
    result = subprocess.run([MPI_PREFIX, str(ranks)], capture_output=True, text=True)
    if result.returncode != 0:
        raise RunError(f"{MPI_PREFIX} {ranks}: {result.stderr.strip()}")
    return result.stdout.split("\n")[:-1]


def snapshot_decks(run_dir):
    """A copy of lammps-inputs/*.lmp for this invocation: LAMMPS reads its input as it goes (and
    again at every `jump SELF`), so a deck edited during a run must not reach the running ones."""
    target = os.path.join(run_dir, "logs", "decks-" + time.strftime("%Y%m%d-%H%M%S"))
    os.makedirs(target, exist_ok=True)
    for name in os.listdir(deck_dir()):
        if name.endswith((".lmp", ".tsv")):    # the decks and the table of their variables
            shutil.copy2(os.path.join(deck_dir(), name), target)
    return target


def deck_command(deck, variables, log_path, ranks=1, decks=None):
    decks = decks or deck_dir()
    command = mpi_prefix(ranks) + [lmp_executable(), "-in", os.path.join(decks, deck), "-log", log_path,
                                   "-var", "deckdir", decks]
    for name, value in variables.items():
        command += ["-var", name, str(value)]
    return command


def launcher_lines(text, limit=40):
    """The distinct lines of a launcher's error output, in order: mpirun and srun repeat their
    messages once per rank, with a "[host:pid] " prefix that differs, between banners of dashes."""
    seen, kept = set(), []
    for line in text.splitlines():
        line = re.sub(r"^\[[^\]\s]*:\d+\]\s*", "", line.strip())
        if not line or set(line) <= set("-*= ") or line in seen:
            continue
        seen.add(line)
        kept.append(line)
    if len(kept) > limit:
        kept = kept[:limit - 1] + [f"... ({len(kept) - limit + 1} more lines)"]
    return kept


def run_deck(deck, variables, log_path, job_name, progress, ranks=1, decks=None):
    """Runs one deck to its end; raises RunError with LAMMPS's ERROR line if it fails, else (the
    launcher failed before LAMMPS could say anything: srun without PMI, a missing mpirun) with the
    launcher's error output, which is also kept next to the log as <log>.stderr."""
    command = deck_command(deck, variables, log_path, ranks, decks)
    errors = []
    last = []    # the last lines of the screen output
    stderr = []

    def drain(stream):
        for line in stream:
            stderr.append(line)
            if line.startswith("ERROR"):
                errors.append(line.strip())
            if line.startswith(("ERROR", "WARNING")):
                progress.line(job_name, line)

    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1) as proc:
        reader = threading.Thread(target=drain, args=(proc.stderr,), daemon=True)
        reader.start()
        for line in proc.stdout:
            if line.startswith("ERROR"):
                errors.append(line.strip())
            last = (last + [line.rstrip()])[-5:]
            progress.line(job_name, line)
        proc.wait()
        reader.join()
    if proc.returncode == 0:
        return
    where = f"log: {log_path}"
    if stderr:
        stderr_path = os.path.splitext(log_path)[0] + ".stderr"
        try:
            with open(stderr_path, "w") as handle:
                handle.write("".join(stderr))
            where += f"; error output: {stderr_path}"
        except OSError:
            pass
    if errors:
        message = errors[-1]
    else:
        message = f"exit status {proc.returncode}"
        said = launcher_lines("".join(stderr))
        if said:
            message += "; the launcher's error output: " + " | ".join(said)
        elif any(last):
            message += "; its last output: " + " | ".join(line for line in last if line)
    raise RunError(f"{job_name}: {deck} failed: {message} ({where}; command: {shlex.join(command)})")
