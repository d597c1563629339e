# SPDX-License-Identifier: GPL-2.0-only
"""The committed datasets of paper size and beyond (validation/n4000, validation/n4000-dt15 with the default
time step, validation/n32000 at eight times the size; doc/validation.md): complete, small, and rendered
by the analysis from themselves alone into Table I and the cycle landmarks."""
import os

import numpy as np
import pytest

from isopack_analysis.cli import report as cli
from isopack_analysis.io import readers
from isopack_analysis.campaign.export import jobs_table

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATASETS = [os.path.join(ROOT, "validation", name) for name in ("n4000", "n4000-dt15", "n32000")]
BUDGET_BYTES = 40e6

each_dataset = pytest.mark.parametrize("dataset", DATASETS, ids=os.path.basename)


def dataset_rows(dataset):
    return readers.read_summary_rows(dataset)


@each_dataset
def test_every_state_has_its_file_and_no_dump_is_kept(dataset):
    rows = dataset_rows(dataset)
    assert rows, f"{dataset}/summary.tsv holds no state"
    names = set(os.listdir(os.path.join(dataset, "states")))
    assert {row["state"] + ".npz" for row in rows} == names
    size = sum(os.path.getsize(os.path.join(dataset, "states", name)) for name in names)
    assert size < BUDGET_BYTES


@each_dataset
def test_every_job_is_in_the_jobs_table_and_the_readme(dataset):
    rows = dataset_rows(dataset)
    jobs = {f"{row['series']}-{int(row['sample'])}" for row in rows}
    with open(os.path.join(dataset, "jobs.tsv")) as handle:
        table = [line.rstrip("\n").split("\t") for line in handle][1:]
    assert {f"{fields[0]}-{fields[1]}" for fields in table} == jobs
    with open(os.path.join(dataset, "README.md")) as handle:
        readme = handle.read()
    missing = [job for job in jobs if f"| {job} |" not in readme]
    assert not missing, f"{dataset}/README.md does not list the jobs {missing}"
    assert jobs_table(dataset) in readme, f"README's jobs table is stale: isopack-analysis dataset jobs {dataset}"


@each_dataset
def test_the_dataset_alone_renders_table_one_and_the_cycle_landmarks(dataset, tmp_path):
    rows = dataset_rows(dataset)
    report = cli.run([dataset], str(tmp_path))
    with open(os.path.join(str(tmp_path), "table1.md")) as handle:
        table = handle.read().splitlines()
    with open(report) as handle:
        text = handle.read()
    assert "## Cycle landmarks" in text
    for series in sorted({row["series"] for row in rows if row["leg"] == "assemble"}):
        # a state not equilibrated within the step limit (A-5's assembly) is no state of Table I
        assembled = [row for row in rows if row["series"] == series and row["leg"] == "assemble"
                     and row["equilibrated"] == 1.0]
        left_out = sum(1 for row in rows if row["series"] == series and row["leg"] == "assemble"
                       and row["equilibrated"] != 1.0)
        if not assembled:    # A at 32 000 beads: no row of Table I, and the report says why
            assert not [line for line in table if line.startswith(f"| {series} | this run |")]
            assert f"  {series:6}  0 (+{left_out} not equilibrated, left out)" in text.splitlines()
            continue
        (line,) = [line for line in table if line.startswith(f"| {series} | this run |")]
        cells = [cell.strip() for cell in line.split("|")[1:-1]]
        assert int(cells[2]) == len(assembled)
        phi = float(cells[4].split("±")[0])
        assert phi == pytest.approx(np.mean([row["phi"] for row in assembled]), abs=6e-5)
        assert f"  {series:6} {len(assembled):>2} " in text
        if left_out:
            (landmark,) = [line for line in text.splitlines() if line.startswith(f"  {series:6} {len(assembled):>2} ")]
            assert landmark.endswith(f"(+{left_out} not equilibrated, left out)")


def test_the_paired_d_cycle_agrees_across_time_steps():
    # doc/validation.md, "Whole D jobs at the paper's size": D-1's state cycled at dtfrac 0.05
    # (validation/sweeps/pair-D4000-dt05) against its own cycle at 0.15 in validation/n4000-dt15
    paired = {row["state"]: row for row in readers.read_summary_rows(os.path.join(ROOT, "validation", "sweeps",
                                                                            "pair-D4000-dt05"))}
    default = {row["state"]: row for row in dataset_rows(DATASETS[1]) if row["state"].startswith("D-1-")}
    cycle = [state for state in default if not state.endswith("-00-assemble")]
    assert sorted(cycle) == sorted(state for state in paired if not state.endswith("-00-assemble"))
    for state in cycle:
        assert paired[state]["equilibrated"] == 1.0
        assert abs(paired[state]["phi"] - default[state]["phi"]) < 1.5e-4, state
        assert abs(paired[state]["zstar"] - default[state]["zstar"]) < 0.025, state
        assert abs(paired[state]["x0"] - default[state]["x0"]) < 0.007, state
    steps = sum(default[state]["steps"] for state in cycle) / sum(paired[state]["steps"] for state in cycle)
    assert steps == pytest.approx(681154 / 1868690)
