# SPDX-License-Identifier: GPL-2.0-only
"""What a run directory is: RUN/run.json, written by the runner before it runs anything there.

It records every job run in the directory (series-sample: protocol, beads, seed, the start state's
series, the top and friction of the cycle, and every deck variable given to each deck), the commit
and a digest of each file that makes the results (the decks and the plugin's sources), and the
commands that ran there. A later command that would continue the directory with anything else is
refused before anything is run or written, with what differs and how to start afresh
(doc/study.md, "Resuming"):
- a job already recorded must be asked again with the same parameters;
- every job of the directory has the same beads and the same deck variables (but the per-sample
  restart of `dense`), so that the analysis compares like with like; new series and samples of the
  same study may be added;
- the decks and the sources must be those of the record (`allow_changed_code` records the new
  ones and continues).
A directory with states but no record (written before the record existed) is checked against what
its states say (beads, friction, pressures, material) and then recorded.
"""
import hashlib
import json
import math
import os
import subprocess
import time

from .. import AnalysisError
from . import deckvars
from .jobs import cycle_pressures
from .paths import deck_dir, git_commit, root_dir
from ..io.readers import RUN_RECORD as RECORD, read_run_record
from ..io.summary import SUMMARY_COLUMNS, read_rows

FORMAT = 1
OUTPUT_ONLY = {"thermo_every", "checkpoint_every", "integrator"}    # variables that change no result (the same bits)
PER_SAMPLE = {"dense"}               # a restart of the same sample: compared per job only
DECKS = ("assemble.lmp", "cycle.lmp", "triaxial.lmp", "oedometric.lmp", "shear.lmp")


def record_path(run_dir):
    return os.path.join(run_dir, RECORD)


def load(run_dir):
    return read_run_record(run_dir)


# ---------------------------------------------------------------- what a job is

def job_variables(job, common):
    """The deck variables given to the job (the driver's common ones and the job's own), as text."""
    variables = dict(common or {})
    variables.update(job.extra)
    return {name: str(value) for name, value in variables.items() if name not in OUTPUT_ONLY}


def job_record(job, common, table):
    """The parameters of a job that make its results: the assembly, and the cycle if it cycles."""
    variables = job_variables(job, common)
    record = {"protocol": job.protocol, "n": job.n, "seed": job.seed, "source": job.source,
              "assemble": deckvars.for_deck(variables, "assemble.lmp", table), "cycle": None}
    if job.path:
        deck = f"{job.path}.lmp"
        record["paths"] = {job.path: {"P": job.path_stress, "mu": float(job.mu),
                                      "variables": deckvars.for_deck(variables, deck, table)}}
    elif job.cycle:
        record["cycle"] = {"pmax": float(job.pmax), "mu": float(job.mu),
                           "variables": deckvars.for_deck(variables, "cycle.lmp", table)}
    return record


def _number(text):
    return f"{text:.6g}" if isinstance(text, float) else str(text)


def _differences(name, was, now):
    """'A-1: pmax was 1e+08, now 1e+06' lines between two job records."""
    lines = []
    for key in ("protocol", "n", "seed", "source"):
        if was.get(key) != now.get(key):
            lines.append(f"{name}: {key} was {_number(was.get(key))}, now {_number(now.get(key))}")
    lines += _variable_differences(name, "assemble.lmp", was["assemble"], now["assemble"])
    if was.get("cycle") and now.get("cycle"):
        for key in ("pmax", "mu"):
            if not math.isclose(was["cycle"][key], now["cycle"][key], rel_tol=1e-12):
                lines.append(f"{name}: {key} was {_number(was['cycle'][key])}, now {_number(now['cycle'][key])}")
        lines += _variable_differences(name, "cycle.lmp", was["cycle"]["variables"], now["cycle"]["variables"])
    for path in set(was.get("paths") or {}) & set(now.get("paths") or {}):
        before, after = was["paths"][path], now["paths"][path]
        for key in ("P", "mu"):
            if not math.isclose(before[key], after[key], rel_tol=1e-12):
                lines.append(f"{name}: the {path} path's {key} was {_number(before[key])}, now {_number(after[key])}")
        lines += _variable_differences(name, f"{path}.lmp", before["variables"], after["variables"])
    return lines


def _same_value(a, b):
    """The same text, or the same number written otherwise (0.3 and 3e-1)."""
    if a == b:
        return True
    try:
        return a is not None and b is not None and float(a) == float(b)
    except ValueError:
        return False


def _variable_differences(name, deck, was, now, skip=()):
    lines = []
    for key in sorted(set(was) | set(now)):
        if key in skip or _same_value(was.get(key), now.get(key)):
            continue
        before = f"-var {key} {was[key]}" if key in was else "its default"
        after = f"-var {key} {now[key]}" if key in now else "its default"
        lines.append(f"{name}: {deck} ran with {before}, now with {after}")
    return lines


# ---------------------------------------------------------------- the code

def source_files():
    """The files whose content makes the results, relative to the checkout."""
    root = root_dir()
    files = []
    for folder, suffixes in (("lammps-inputs", (".lmp", ".tsv")), ("src", (".h", ".cpp"))):
        path = os.path.join(root, folder)
        if os.path.isdir(path):
            files += [f"{folder}/{name}" for name in sorted(os.listdir(path)) if name.endswith(suffixes)]
    return files


def source_digests():
    digests = {}
    for name in source_files():
        with open(os.path.join(root_dir(), name), "rb") as handle:
            digests[name] = hashlib.sha256(handle.read()).hexdigest()[:16]
    return digests


def commit():
    """git's short commit of the checkout, '+changes' if the decks or sources differ from it."""
    head = git_commit()
    if head == "unknown":
        return head
    try:
        clean = subprocess.run(["git", "-C", root_dir(), "diff", "--quiet", "HEAD", "--", "src", "lammps-inputs"])
    except OSError:
        return "unknown"
    return head + ("" if clean.returncode == 0 else "+changes")


def _code_differences(record):
    now = source_digests()
    was = record.get("sources", {})
    changed = sorted(name for name in set(was) | set(now) if was.get(name) != now.get(name))
    return changed


# ---------------------------------------------------------------- directories without a record

def _legacy_record(run_dir, jobs, common, table):
    """(problems, recorded jobs) for a directory with states and no record: what its states show
    (beads, cycle friction and pressures, material) must be what the jobs ask."""
    rows = {}
    for fields in read_rows(run_dir):
        row = dict(zip(SUMMARY_COLUMNS, fields))
        rows.setdefault(f"{row['series']}-{row['sample']}", []).append(row)
    if not rows:
        return [], {}
    material = _deck_defaults()
    problems, recorded = [], {}
    for job in jobs:
        mine = rows.get(job.name)
        if not mine:
            continue
        asked = job_record(job, common, table)
        variables = job_variables(job, common)
        beads = _beads(run_dir, mine[0]["state"])
        if beads is not None and beads != job.n:
            problems.append(f"{job.name}: its states hold {beads} beads, now n = {job.n}")
        for key in ("E", "nu", "diameter", "density"):
            wanted = float(variables.get(key, material.get(key, "nan")))
            if any(not math.isclose(float(row[key]), wanted, rel_tol=1e-9) for row in mine):
                problems.append(f"{job.name}: its states have {key} = {mine[0][key]}, now {wanted:g}")
        cycled = [row for row in mine if row["leg"] != "assemble"]
        if cycled and job.cycle:
            if any(not math.isclose(float(row["mu"]), job.mu, abs_tol=1e-12) for row in cycled):
                problems.append(f"{job.name}: its cycle has mu = {cycled[0]['mu']}, now {job.mu:g}")
            top = max(float(row["P"]) for row in cycled)
            levels = cycle_pressures(job.pressure, job.pmax)
            if not any(math.isclose(top, level, rel_tol=1e-6) for level in levels) or \
                    (any(row["leg"] == "down" for row in cycled) and not math.isclose(top, max(levels), rel_tol=1e-6)):
                problems.append(f"{job.name}: its cycle went up to {top:.6g} Pa, now pmax = {job.pmax:.6g} Pa")
        recorded[job.name] = asked
    return problems, recorded


def _beads(run_dir, stem):
    try:
        with open(os.path.join(run_dir, "states", stem + ".grains")) as handle:
            lines = [next(handle) for _ in range(4)]
        return int(lines[3])
    except (OSError, StopIteration, ValueError):
        return None


def _deck_defaults():
    """E, nu, diameter and density as settings.lmp sets them (`variable NAME index VALUE`)."""
    defaults = {}
    with open(os.path.join(deck_dir(), "settings.lmp")) as handle:
        for line in handle:
            words = line.split()
            if len(words) >= 4 and words[0] == "variable" and words[2] == "index":
                defaults[words[1]] = words[3]
    return defaults


# ---------------------------------------------------------------- the check and the record

def check(run_dir, jobs, common=None, allow_changed_code=False):
    """What keeps these jobs from continuing run_dir (a list of lines; empty: they may run)."""
    table = deckvars.load()
    record = load(run_dir)
    asked = {job.name: job_record(job, common, table) for job in jobs}
    if record is None:
        problems, recorded = _legacy_record(run_dir, jobs, common, table)
        if problems:
            return problems
        record = {"jobs": recorded}
        changed = []
    else:
        if record.get("format") != FORMAT:
            return [f"{record_path(run_dir)} has format {record.get('format')}, this runner writes {FORMAT}"]
        allow_changed_code = allow_changed_code or os.environ.get("ISOPACK_ALLOW_CHANGED_CODE") == "1"
        changed = [] if allow_changed_code else _code_differences(record)
    problems = []
    for name, now in asked.items():
        if name in record["jobs"]:
            problems += _differences(name, record["jobs"][name], now)
    problems += _run_wide_differences(record["jobs"], asked)
    if changed:
        problems.append(f"the decks or the plugin's sources changed since this run was recorded (at commit "
                        f"{record.get('commit', 'unknown')}): {', '.join(changed)}")
    return problems


def _run_wide_differences(recorded, asked):
    """Beads and deck variables of the new jobs against those of every job of the directory."""
    problems = []
    others = list(recorded.items())
    if not others:
        return problems
    reference_name, reference = others[0]
    for name, job in asked.items():
        if name in recorded:
            continue
        if job["n"] != reference["n"]:
            problems.append(f"{name}: n = {job['n']}, but the directory's jobs have n = {reference['n']} "
                            f"({reference_name})")
        problems += _variable_differences(f"{name} (against {reference_name})", "assemble.lmp", reference["assemble"],
                                          job["assemble"], PER_SAMPLE)
        cycling = next(((other, rec) for other, rec in others if rec.get("cycle")), None)
        if cycling and job.get("cycle"):
            problems += _variable_differences(f"{name} (against {cycling[0]})", "cycle.lmp",
                                              cycling[1]["cycle"]["variables"], job["cycle"]["variables"])
    return problems


def write(run_dir, jobs, common=None, command=None):
    """Records the jobs (a job first run without its cycle gets its cycle when it cycles), the code
    and the command; atomic."""
    table = deckvars.load()
    record = load(run_dir) or {"format": FORMAT, "created": time.strftime("%Y-%m-%d %H:%M:%S"), "jobs": {},
                               "history": []}
    for job in jobs:
        now = job_record(job, common, table)
        was = record["jobs"].get(job.name)
        if was and was.get("cycle") and not now.get("cycle"):
            now["cycle"] = was["cycle"]
        if was and was.get("paths"):
            now["paths"] = dict(was["paths"], **(now.get("paths") or {}))
        record["jobs"][job.name] = now
    record["commit"] = commit()
    record["sources"] = source_digests()
    record["history"].append({"time": time.strftime("%Y-%m-%d %H:%M:%S"), "commit": record["commit"],
                              "command": command or "", "jobs": [job.name for job in jobs]})
    os.makedirs(run_dir, exist_ok=True)
    temporary = record_path(run_dir) + ".tmp"
    try:
        with open(temporary, "w") as handle:
            json.dump(record, handle, indent=1, sort_keys=True)
            handle.write("\n")
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, record_path(run_dir))
    except OSError as error:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise AnalysisError(f"{record_path(run_dir)}: cannot be written ({error.strerror}); nothing was run") from None


def refusal(run_dir, problems, driver="the driver"):
    """The message of a refused continuation: what differs, the command that made the directory,
    and how to start afresh."""
    record = load(run_dir) or {}
    history = record.get("history") or []
    lines = [f"{run_dir} holds another run than this command asks for; nothing was run or written:"]
    lines += [f"  {line}" for line in problems]
    if history and history[-1].get("command"):
        lines.append(f"To continue it, give the parameters it was made with (its last command: "
                     f"{history[-1]['command']}).")
    lines.append(f"To start afresh, give {driver} another output directory (--out), or remove {run_dir}.")
    if any(line.startswith("the decks or the plugin's sources changed") for line in problems):
        lines.append("To continue it with the new code, knowing that its states were made by the old: run again with "
                     "--allow-changed-code (ISOPACK_ALLOW_CHANGED_CODE=1 for isopack-analysis sweep).")
    return "\n".join(lines)
