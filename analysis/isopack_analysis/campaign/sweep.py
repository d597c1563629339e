# SPDX-License-Identifier: GPL-2.0-only
"""isopack-analysis sweep: a documented sweep of an assembling protocol (doc/validation.md).

Each variant is a set of deck variables (NAME=VALUE[,NAME=VALUE...]; `default` for none). For every
variant the protocol's initial state is assembled for `--samples` samples of `--n` beads (the
study's seeds, so variant and study samples share their gas) into OUT/<variant>/, resumable like the
study; then one Markdown table row per variant gives mean ± sd over samples of Phi, z*, x0, Z(2),
M1, M2, the steps and whether every sample reached equilibrium, with Table I's row under it.

    isopack-analysis sweep --series D --n 1000 --samples 3 --out results/sweep-D \\
        --variant imax=1e-3 --variant imax=3e-4 --variant imax=1e-4
    isopack-analysis sweep --series C --n 4000 --samples 1 --dense results/n4000 --out results/sweep-C \\
        --variant c_dilation=0.002,c_agitation=0.1

C starts from the frictionless state A of the same sample: `--dense RUN_DIR` names the run whose
states/A-<sample>-00-assemble.restart it uses (the variants then share their dense states).
"""
import argparse
import os
import sys

from . import drivers, runner
from .jobs import Job, protocol_seed
from .progress import Progress
from ..io.readers import read_summary_rows
from ..reference import TABLE_COLUMNS, TABLE_I
from ..report.formatting import quantity_cell, quantity_samples



def parse_variant(text):
    """'imax=1e-4,phi_switch=0.5' -> {'imax': '1e-4', 'phi_switch': '0.5'}; 'default' -> {}."""
    if text == "default":
        return {}
    variables = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        if not sep or not name or not value:
            raise argparse.ArgumentTypeError(f"variant '{text}': expected NAME=VALUE[,NAME=VALUE...] or 'default'")
        variables[name] = value
    return variables


def variant_label(variables):
    return "_".join(f"{name}{value}" for name, value in variables.items()) or "default"


def parse(argv):
    parser = argparse.ArgumentParser(prog="isopack-analysis sweep", description=__doc__.split("\n\n")[0])
    parser.add_argument("--series", required=True, choices=["A", "B", "C", "D"], help="protocol swept")
    parser.add_argument("--n", type=int, default=1000, help="beads per sample")
    parser.add_argument("--samples", type=int, default=3, help="samples per variant")
    parser.add_argument("--variant", action="append", required=True, metavar="NAME=VALUE[,...]|default")
    parser.add_argument("--out", required=True, help="sweep directory (one run directory per variant)")
    parser.add_argument("--dense", metavar="RUN_DIR", help="C: run directory holding the A states to start from")
    parser.add_argument("--jobs", type=int, default=1, help="samples run at once")
    parser.add_argument("--table-only", action="store_true", help="print the table of what is there, run nothing")
    args = parser.parse_args(argv)
    if args.n < 2 or args.samples < 1:
        parser.error("--n must be >= 2 and --samples >= 1")
    if args.series == "C" and not args.table_only and not args.dense:
        parser.error("--series C needs --dense RUN_DIR (the run holding states/A-<sample>-00-assemble.restart)")
    try:
        args.variant = [parse_variant(text) for text in args.variant]
    except argparse.ArgumentTypeError as error:
        parser.error(str(error))
    return args


def variant_jobs(series, n, samples, variables, dense_dir=None):
    jobs = []
    for sample in range(1, samples + 1):
        extra = dict(variables)
        if dense_dir:
            extra["dense"] = os.path.abspath(os.path.join(dense_dir, "states", f"A-{sample}-00-assemble.restart"))
        jobs.append(Job(series=series, sample=sample, protocol=series, n=n,
                        seed=protocol_seed(series, sample), extra=extra, cycle=False))
    return jobs


def _cell(values, column):
    return quantity_samples(values, column)


def table(series, variants, out_dir):
    """Markdown lines: one row per variant (what its run directory holds), then the paper's."""
    lines = ["| variant | samples | Φ | z* | x0 (%) | Z(2) | M1 | M2 | steps (M) | all equilibrated |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for variables in variants:
        run_dir = os.path.join(out_dir, variant_label(variables))
        rows = [row for row in read_summary_rows(run_dir, allow_empty=True) if row["leg"] == "assemble"] \
            if os.path.exists(os.path.join(run_dir, "summary.tsv")) else []
        cells = [_cell([row[c] for row in rows], c) for c in TABLE_COLUMNS]
        steps = _cell([row["steps"] / 1e6 for row in rows], "zstar") if rows else "-"
        settled = "yes" if rows and all(row["equilibrated"] == 1.0 for row in rows) else "no"
        name = ", ".join(f"{k} = {v}" for k, v in variables.items()) or "default"
        lines.append(f"| {name} | {len(rows)} | " + " | ".join(cells) + f" | {steps} | {settled} |")
    cells = [quantity_cell(column, *TABLE_I[series][column]) for column in TABLE_COLUMNS]
    lines.append("| paper II | 5 | " + " | ".join(cells) + " | | |")
    return lines


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    return drivers.guarded("sweep", lambda: run(args))


def run(args):
    failures = {}
    if not args.table_only:
        progress = Progress(quiet_thermo=True)
        for variables in args.variant:
            run_dir = os.path.join(args.out, variant_label(variables))
            os.makedirs(run_dir, exist_ok=True)
            jobs = variant_jobs(args.series, args.n, args.samples, variables, args.dense)
            failures.update({f"{variant_label(variables)}/{k}": v
                             for k, v in runner.run_jobs(jobs, run_dir, args.jobs, progress).items()})
    print(f"Protocol {args.series}, {args.n} beads x {args.samples} samples (mean ± sd over samples):")
    print("\n".join(table(args.series, args.variant, args.out)))
    for name, message in failures.items():
        print(f"sweep: {name} failed: {message}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
