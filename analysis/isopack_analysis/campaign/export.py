# SPDX-License-Identifier: GPL-2.0-only
"""Reference datasets: runs kept in a compact, committable form (doc/analysis.md, "Reference datasets").

    isopack-analysis dataset export RUN_DIR... DEST [--series NAME...] [--seed N]

DEST receives the runs' summary.tsv rows (merged with the rows already there, a row of the same state
replaced), one states/<stem>.npz per state (what the analysis computed from the dumps:
analyse.write_compact) and jobs.tsv (one row per series-sample). `isopack-analysis report DEST` then
analyses DEST as it would the runs. Jobs finished at different times or on other machines are added
one export at a time.
"""
import argparse
import json
import os
import platform
import socket
import sys
import time

from .. import AnalysisError
from ..io.dataset import JOB_COLUMNS, TABLE_BEGIN, TABLE_END, dataset_bytes, moduli_columns, read_table, write_table
from ..io.readers import read_summary_rows
from ..io.summary import stem_key
from ..measure.analyse import (compact_path, frictional_samples, make_gap_grid, prediction_references, sample_of,
                               state_result, summary_rows, write_compact)
from ..report.landmarks import cycle_ends, unequilibrated_starts
from .paths import git_commit


def export(run_dirs, dest, series=None, seed=1, jobs=None):
    """Writes the states of `run_dirs` (those of `series` and of `jobs`, names like 'A-2', only, if
    given) into the dataset `dest`; returns (states exported, rows of dest's summary.tsv that they
    replaced)."""
    _refuse_own_run(run_dirs, dest)
    rows = _selected_rows(run_dirs, series, jobs)
    os.makedirs(os.path.join(dest, "states"), exist_ok=True)
    typed = [(run_dir, row) for run_dir, row, _ in rows]
    references = prediction_references(typed)
    frictional = frictional_samples(typed)
    gap_grid = make_gap_grid()
    for run_dir, row, text in rows:
        result = state_result(run_dir, row, gap_grid, (run_dir, row["state"]) in references, seed,
                              frictional[sample_of(run_dir, row)])
        write_compact(result, compact_path(dest, row["state"]), seed)
        text.update(moduli_columns(result.metrics))
    # the tables last: a row never names a state file not yet written
    header, kept, replaced = _merged_summary(dest, rows)
    write_table(os.path.join(dest, "summary.tsv"), header, kept)
    jobs = {(text["series"], text["sample"]): run_dir for run_dir, _, text in rows}
    _write_jobs(dest, kept, jobs)
    return len(rows), replaced


def _refuse_own_run(run_dirs, dest):
    for run_dir in run_dirs:
        if os.path.realpath(run_dir) == os.path.realpath(dest):
            raise AnalysisError(f"{dest}: the dataset must not be the run directory itself")


def _selected_rows(run_dirs, series, jobs=None):
    """(run_dir, typed row, row as written) of every state to export."""
    def wanted(text):
        return (not series or text["series"] in series) and (not jobs or f"{text['series']}-{text['sample']}" in jobs)
    rows = []
    for run_dir in run_dirs:
        typed = [row for _, row in summary_rows([run_dir])]
        _, texts = read_table(os.path.join(run_dir, "summary.tsv"))
        rows += [(run_dir, row, text) for row, text in zip(typed, texts) if wanted(text)]
    if not rows:
        raise AnalysisError(f"{', '.join(run_dirs)}: no state of series {' '.join(series or ['(any)'])} "
                            f"and jobs {' '.join(jobs or ['(any)'])}")
    return rows


def _merged_summary(dest, rows):
    """dest's summary.tsv with the exported rows in place of those of the same state, in state order;
    columns: dest's, then any new ones (a cell a row lacks is nan)."""
    header, kept = read_table(os.path.join(dest, "summary.tsv"))
    exported = {text["state"]: text for _, _, text in rows}
    replaced = sum(1 for row in kept if row["state"] in exported)
    kept = [row for row in kept if row["state"] not in exported] + list(exported.values())
    for _, _, text in rows:
        header += [name for name in text if name not in header]
    kept.sort(key=lambda row: stem_key(row["state"]))
    return header, kept, replaced


def _write_jobs(dest, summary, jobs):
    """jobs.tsv: the rows of `jobs` {(series, sample): run directory} made again from dest's summary
    and the run's record, the others kept."""
    path = os.path.join(dest, "jobs.tsv")
    _, known = read_table(path)
    table = {(row["series"], row["sample"]): row for row in known}
    machine = {"host": socket.gethostname(), "cpu": cpu_model(), "exported": time.strftime("%Y-%m-%d")}
    for (series, sample), run_dir in jobs.items():
        states = [row for row in summary if (row["series"], row["sample"]) == (series, sample)]
        table[(series, sample)] = dict(machine, **run_provenance(run_dir, f"{series}-{sample}"), series=series,
                                       sample=sample, states=str(len(states)), steps=_total(states, "steps"),
                                       wall_s=_total(states, "wall_s"))
    ordered = sorted(table.values(), key=lambda row: (row["series"], int(row["sample"])))
    write_table(path, JOB_COLUMNS, ordered)


def run_provenance(run_dir, job):
    """The commit(s) and driver command(s) that ran `job`, from run_dir/run.json (runrecord.py): every
    recorded invocation that listed the job, oldest first. A run directory without a record
    (made before run.json existed) gives this checkout's commit and no command."""
    try:
        with open(os.path.join(run_dir, "run.json")) as handle:
            history = json.load(handle).get("history", [])
    except (OSError, ValueError):
        return {"commit": git_commit(), "command": ""}
    runs = [entry for entry in history if job in entry.get("jobs", [])]
    unique = lambda values: list(dict.fromkeys(v for v in values if v))
    return {"commit": ", ".join(unique(entry.get("commit", "") for entry in runs)) or git_commit(),
            "command": "; then ".join(unique(entry.get("command", "") for entry in runs))}


def jobs_table(dest):
    """The Markdown table of dest/jobs.tsv (job, states, steps, wall time, commit, command)."""
    _, jobs = read_table(os.path.join(dest, "jobs.tsv"))
    _, summary = read_table(os.path.join(dest, "summary.tsv"))
    lines = ["| job | states | cycle complete | steps | wall (s) | commit | host, exported | command |",
             "|---|---|---|---|---|---|---|---|"]
    for job in jobs:
        states = [row for row in summary if (row["series"], row["sample"]) == (job["series"], job["sample"])]
        command = job.get("command", "nan")
        command = f"`{command}`" if command not in ("", "nan") else "(not recorded)"
        lines.append(f"| {job['series']}-{job['sample']} | {job['states']} | {cycle_complete(states)} | "
                     f"{int(float(job['steps'])):,} | {float(job['wall_s']):.0f} | {job['commit']} | "
                     f"{job['host']}, {job['exported']} | {command} |")
    return "\n".join(lines + ["", equilibrium_statement(dest)])


def equilibrium_statement(dest):
    """What the rows say of equilibrium (written with the jobs table, so that a README cannot claim more):
    how many states reached the paper's strict equilibrium, which did not, and which cycles started
    from a state that did not."""
    rows = read_summary_rows(dest, allow_empty=True)
    unconverged = [row["state"] for row in rows if row.get("equilibrated") != 1.0]
    if not unconverged:
        return f"Equilibrium, from the rows: every one of the {len(rows)} states is in strict equilibrium."
    starts = unequilibrated_starts(rows)
    return (f"Equilibrium, from the rows: {len(rows) - len(unconverged)} of the {len(rows)} states are in strict "
            f"equilibrium; {', '.join(unconverged)} are not (equilibrated 0: the step limit was reached first). "
            f"Cycles started from such a state: {', '.join(starts) if starts else 'none'}.")


def cycle_complete(states):
    """'yes' when a job's states (summary rows in state order) end back at the start pressure on the
    way down (landmarks.cycle_ends), else the leg and pressure of its last state."""
    if not states:
        return "no state"
    if cycle_ends(states):
        return "yes"
    last = states[-1]
    return f"no: last {last['leg']} at {float(last['P']):.3g} Pa"


def write_jobs_table(dest):
    """Replaces the text between TABLE_BEGIN and TABLE_END of dest/README.md by jobs_table(dest)."""
    path = os.path.join(dest, "README.md")
    with open(path) as handle:
        text = handle.read()
    if TABLE_BEGIN not in text or TABLE_END not in text:
        raise AnalysisError(f"{path}: no jobs table markers (a line '{TABLE_BEGIN}' and a line '{TABLE_END}')")
    head, rest = text.split(TABLE_BEGIN, 1)
    _, tail = rest.split(TABLE_END, 1)
    with open(path, "w") as handle:
        handle.write(f"{head}{TABLE_BEGIN}\n{jobs_table(dest)}\n{TABLE_END}{tail}")


def _total(rows, column):
    return f"{sum(float(row.get(column, 'nan')) for row in rows):.10g}"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def parse(argv):
    parser = argparse.ArgumentParser(prog="isopack-analysis dataset",
                                     description="Reference datasets (doc/analysis.md).")
    commands = parser.add_subparsers(dest="command", required=True)
    export_command = commands.add_parser("export", help="add runs' states to a dataset directory",
                                         description="Writes DEST/summary.tsv, DEST/jobs.tsv and DEST/states/*.npz "
                                         "from the run directories (rows of the same state are replaced).")
    export_command.add_argument("runs", nargs="+", metavar="RUN_DIR")
    export_command.add_argument("dest", metavar="DEST")
    export_command.add_argument("--series", nargs="+", metavar="NAME", help="export only these series")
    export_command.add_argument("--jobs", nargs="+", metavar="JOB", help="export only these jobs (e.g. A-2 C-2)")
    export_command.add_argument("--seed", type=int, default=1,
                                help="seed of the rattler pushing directions (the analysis' --seed, default 1)")
    jobs_command = commands.add_parser("jobs", help="write the jobs table of DEST/README.md from DEST/jobs.tsv",
                                       description="Replaces the table between the jobs-table markers of "
                                       "DEST/README.md by the rows of DEST/jobs.tsv.")
    jobs_command.add_argument("dest", metavar="DEST")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    try:
        if args.command == "jobs":
            write_jobs_table(args.dest)
            print(f"dataset: {os.path.join(args.dest, 'README.md')}: jobs table written")
            return 0
        count, replaced = export(args.runs, args.dest, args.series, args.seed, args.jobs)
    except AnalysisError as error:
        print(f"dataset: error: {error}", file=sys.stderr)
        return 2
    print(f"dataset: {args.dest}: {count} states exported ({replaced} replaced), "
          f"{dataset_bytes(args.dest) / 1e6:.2f} MB in all")
    return 0


if __name__ == "__main__":
    sys.exit(main())
