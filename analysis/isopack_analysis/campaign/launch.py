# SPDX-License-Identifier: GPL-2.0-only
"""Launching one deck: the command line (mpirun or MPI_LAUNCHER, lmp, the deck's variables), a
snapshot of the decks for a run, and the deck's end, with LAMMPS's or the launcher's own words when
it fails."""
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import threading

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
    """A copy of lammps-inputs/*.lmp and its table of variables for this run: LAMMPS reads its input
    as it goes (and again at every `jump SELF`), so a deck edited during a run must not reach the
    running ones. Named by the digest of its contents, logs/decks-<digest>: invocations with the
    same decks share one copy (written aside and renamed, so that a copy is whole or absent)."""
    names = sorted(name for name in os.listdir(deck_dir()) if name.endswith((".lmp", ".tsv")))
    digest = hashlib.sha256()
    for name in names:
        with open(os.path.join(deck_dir(), name), "rb") as handle:
            digest.update(name.encode() + b"\0" + handle.read() + b"\0")
    target = os.path.join(run_dir, "logs", "decks-" + digest.hexdigest()[:12])
    if os.path.isdir(target):
        return target
    aside = f"{target}.tmp-{os.getpid()}"
    os.makedirs(aside, exist_ok=True)
    for name in names:
        shutil.copy2(os.path.join(deck_dir(), name), aside)
    os.replace(aside, target)
    return target


def ends_with_parent(command):
    """The command run so that the kernel sends it SIGTERM when the driver's thread that started it
    ends, however it ends (PR_SET_PDEATHSIG through util-linux's setpriv, Linux): a killed driver
    leaves no solver behind (mpirun passes the signal to its ranks). Unchanged where setpriv is
    missing (doc/study.md, "Resuming")."""
    setpriv = shutil.which("setpriv")
    return [setpriv, "--pdeathsig", "TERM", "--"] + command if setpriv else command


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


# The first IsoPack command of every deck, and the styles: LAMMPS's words when they are not there
PLUGIN_MISSING = re.compile(r"Unknown command: check_variables|Unrecognized (pair|fix|compute) style "
                            r"'(gran/hertz/mindlin|press/quasistatic|relax/quasistatic|packing|contact/\w+)'")


def plugin_not_loaded(error, lines):
    """The explanation added to an error that says the plugin's styles are missing: LAMMPS then had not
    loaded the plugin, most often one built for another LAMMPS version (dlopen: undefined symbol)."""
    if not PLUGIN_MISSING.search(error):
        return ""
    said = [line.strip() for line in lines if line.startswith("Open of file")]
    why = f" (LAMMPS said: {said[-1]})" if said else ""
    return ("; the IsoPack plugin is not loaded into this LAMMPS: LAMMPS_PLUGIN_PATH must name the folder of an "
            "isopackplugin.so built for this LAMMPS version (./isopack env sets both; a plugin built for another "
            f"version fails to load){why}")


def run_deck(deck, variables, log_path, job_name, progress, ranks=1, decks=None):
    """Runs one deck to its end; raises RunError with LAMMPS's ERROR line if it fails, else (the
    launcher failed before LAMMPS could say anything: srun without PMI, a missing mpirun) with the
    launcher's error output, which is also kept next to the log as <log>.stderr."""
    command = deck_command(deck, variables, log_path, ranks, decks)
    errors = []
    last = []    # the last lines of the screen output
    stderr = []
    last_lines = []    # LAMMPS's words when a plugin fails to load

    def drain(stream):
        for line in stream:
            stderr.append(line)
            if line.startswith("ERROR"):
                errors.append(line.strip())
            if line.startswith(("ERROR", "WARNING")):
                progress.line(job_name, line)

    with subprocess.Popen(ends_with_parent(command), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1) as proc:
        reader = threading.Thread(target=drain, args=(proc.stderr,), daemon=True)
        reader.start()
        for line in proc.stdout:
            if line.startswith("ERROR"):
                errors.append(line.strip())
            last = (last + [line.rstrip()])[-5:]
            if line.startswith("Open of file"):
                last_lines.append(line)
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
        message = errors[-1] + plugin_not_loaded(errors[-1], stderr + last_lines)
    else:
        message = f"exit status {proc.returncode}"
        said = launcher_lines("".join(stderr))
        if said:
            message += "; the launcher's error output: " + " | ".join(said)
        elif any(last):
            message += "; its last output: " + " | ".join(line for line in last if line)
    raise RunError(f"{job_name}: {deck} failed: {message} ({where}; command: {shlex.join(command)})")
