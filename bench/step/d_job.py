# SPDX-License-Identifier: GPL-2.0-only
"""bench/bench_d_job.sh's table: a D-1 job's states beside a dataset's D-1, steps, wall time and whether
each state is the same (every column summary.tsv keeps, but the wall time); where it is not, the
difference of Φ and z* in units of the standard deviation of the dataset's D samples at that state (a
changed rounding sends the chaotic trajectory elsewhere: harmless when that stays within the scatter
of the samples).

  d_job.py RUN DATASET
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis"))
from isopack_analysis.io.readers import read_summary_rows    # noqa: E402

JOB = ("D", 1)
SHOWN = ("P", "phi", "zstar", "x0", "Z2")
SCATTERED = ("phi", "zstar")
NOT_COMPARED = {"wall_s"}


def job_rows(directory):
    return {row["state"]: row for row in read_summary_rows(directory) if (row["series"], row["sample"]) == JOB}


def sample_spread(directory):
    """{(state index-leg, quantity): sd over the directory's samples of series D}."""
    values = {}
    for row in read_summary_rows(directory):
        if row["series"] == JOB[0]:
            key = row["state"].split("-", 2)[2]
            for name in SCATTERED:
                values.setdefault((key, name), []).append(row[name])
    return {key: float(np.std(found, ddof=1)) for key, found in values.items() if len(found) > 1}


def differing_columns(run, reference):
    """The columns both rows have, other than the wall time, that differ."""
    return [name for name in run if name in reference and name not in NOT_COMPARED
            and not (run[name] == reference[name] or (run[name] != run[name] and reference[name] != reference[name]))]


def main(run_dir, dataset, atoms=4000):
    run, reference = job_rows(run_dir), job_rows(dataset)
    if not run:
        raise SystemExit(f"{run_dir}: no D-1 rows")
    spread = sample_spread(dataset)
    print(f"D-1, {atoms} beads: {run_dir} against {dataset}")
    print("| state | " + " | ".join(SHOWN) + " | steps | steps there | wall (s) | wall there | same | "
          + " | ".join(f"d{name}/sd" for name in SCATTERED) + " |")
    print("|---" * (len(SHOWN) + 6 + len(SCATTERED)) + "|")
    nan = float("nan")
    scaled, same_states = [], 0
    for state, row in run.items():
        there = reference.get(state)
        differ = differing_columns(row, there) if there else ["(missing there)"]
        same_states += not differ
        key = state.split("-", 2)[2]
        ratios = [(row[name] - there[name]) / spread[(key, name)] if there and spread.get((key, name)) else nan
                  for name in SCATTERED]
        scaled += [abs(r) for r in ratios if r == r]
        verdict = "yes" if not differ else "no: " + " ".join(differ[:4]) + (" ..." if len(differ) > 4 else "")
        print(f"| {state} | " + " | ".join(f"{row[name]:.6g}" for name in SHOWN)
              + f" | {row['steps']:.0f} | {there['steps'] if there else nan:.0f} | {row['wall_s']:.1f} | "
              f"{there['wall_s'] if there else nan:.1f} | {verdict} | " + " | ".join(f"{r:+.2f}" for r in ratios) + " |")
    shared = [state for state in run if state in reference]
    steps, wall = (sum(run[s][name] for s in run) for name in ("steps", "wall_s"))
    steps_there, wall_there = (sum(reference[s][name] for s in shared) for name in ("steps", "wall_s"))
    print(f"whole job: {steps:.0f} steps ({steps_there:.0f} there), {wall:.0f} s ({wall_there:.0f} s there), "
          f"{1e9 * wall / (steps * atoms):.1f} ns of wall time per atom-step with the measurements "
          f"({1e9 * wall_there / (steps_there * atoms):.1f} there); wall / wall there {wall / wall_there:.2f}")
    print(f"states the same in every column but the wall time: {same_states} of {len(run)}")
    if scaled:
        print(f"differences of {' and '.join(SCATTERED)} in sd of the dataset's D samples at the state: largest "
              f"{max(scaled):.2f}, {sum(r > 2 for r in scaled)} of {len(scaled)} beyond 2 "
              f"(about {0.0455 * len(scaled):.1f} expected for a normal variable)")


if __name__ == "__main__":
    main(*sys.argv[1:3])
