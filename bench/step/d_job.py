# SPDX-License-Identifier: GPL-2.0-only
"""bench/bench_d_job.sh's table: a D-1 job's states beside a dataset's D-1, steps, wall time and whether
each state is the same (every column summary.tsv keeps, but the wall time).

  d_job.py RUN DATASET
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis"))
from isopack_analysis.io.readers import read_summary_rows    # noqa: E402

JOB = ("D", 1)
SHOWN = ("P", "phi", "zstar", "x0", "Z2")
NOT_COMPARED = {"wall_s"}


def job_rows(directory):
    return {row["state"]: row for row in read_summary_rows(directory) if (row["series"], row["sample"]) == JOB}


def differing_columns(run, reference):
    """The columns both rows have, other than the wall time, that differ."""
    return [name for name in run if name in reference and name not in NOT_COMPARED
            and not (run[name] == reference[name] or (run[name] != run[name] and reference[name] != reference[name]))]


def main(run_dir, dataset):
    run, reference = job_rows(run_dir), job_rows(dataset)
    if not run:
        raise SystemExit(f"{run_dir}: no D-1 rows")
    atoms = 4000
    print(f"D-1, {atoms} beads: {run_dir} against {dataset}")
    print("| state | " + " | ".join(SHOWN) + " | steps | steps there | wall (s) | wall there | same |")
    print("|---" * (len(SHOWN) + 6) + "|")
    totals = [0, 0, 0.0, 0.0]
    differing = []
    for state, row in run.items():
        there = reference.get(state)
        differ = differing_columns(row, there) if there else ["(missing there)"]
        if differ:
            differing.append((state, differ))
        values = " | ".join(f"{row[name]:.6g}" for name in SHOWN)
        print(f"| {state} | {values} | {row['steps']:.0f} | {there['steps'] if there else float('nan'):.0f} | "
              f"{row['wall_s']:.1f} | {there['wall_s'] if there else float('nan'):.1f} | "
              f"{'yes' if not differ else 'no: ' + ' '.join(differ)} |")
        totals[0] += row["steps"]
        totals[2] += row["wall_s"]
        if there:
            totals[1] += there["steps"]
            totals[3] += there["wall_s"]
    steps, steps_there, wall, wall_there = totals
    print(f"whole job: {steps:.0f} steps ({steps_there:.0f} there), {wall:.0f} s ({wall_there:.0f} s there), "
          f"{1e9 * wall / (steps * atoms):.1f} ns of wall time per atom-step with the measurements "
          f"({1e9 * wall_there / (steps_there * atoms):.1f} there, on a loaded core); wall / wall there "
          f"{wall / wall_there:.2f}")
    print(f"states the same in every column but the wall time: {len(run) - len(differing)} of {len(run)}"
          + ("" if not differing else "; differing: " + ", ".join(f"{s} ({' '.join(d)})" for s, d in differing)))


if __name__ == "__main__":
    main(*sys.argv[1:3])
