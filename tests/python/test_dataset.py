# SPDX-License-Identifier: GPL-2.0-only
"""Reference datasets (analysis/isopack_analysis/campaign/export.py): the export of the fixture run analyses as the run does."""
import csv
import os
import shutil
import subprocess
import sys
import time
import zipfile

import numpy as np
import pytest

from isopack_analysis import AnalysisError
from isopack_analysis.campaign.export import cycle_complete, export, main, run_provenance
from isopack_analysis.io import readers
from isopack_analysis.io.dataset import JOB_COLUMNS, MODULI_COLUMNS, TABLE_BEGIN, TABLE_END
from isopack_analysis.io.readers import read_summary_rows
from isopack_analysis.io.state import Contacts, Grains, load_state, wrap
from isopack_analysis.measure import analyse, curves
from isopack_analysis.measure.analyse import analyse_runs, compact_path
from isopack_analysis.report import landmarks
from isopack_analysis.report.figures import FORCE_BINS
from isopack_analysis.report.report import landmark_lines
from isopack_analysis.report.tables import checks, energy_rows, table_one, write_states, write_table_one
from conftest import PYTHON_DIR, ROOT

REFERENCE_STATES = {"A-1-00-assemble", "A-1-02-up", "A-2-00-assemble", "A-2-02-up", "A0-1-00-assemble", "A0-1-02-up"}


@pytest.fixture(scope="session")
def exported(tmp_path_factory, fixture_run):
    dest = str(tmp_path_factory.mktemp("dataset") / "n100")
    assert export([fixture_run], dest) == (15, 0)
    return dest


@pytest.fixture(scope="session")
def both_analyses(fixture_run, exported):
    return analyse_runs([fixture_run]), analyse_runs([exported])


def table(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle, delimiter="\t" if path.endswith(".tsv") else ","))


def test_dataset_holds_no_dumps_and_positions_only_for_reference_states(exported):
    names = sorted(os.listdir(os.path.join(exported, "states")))
    assert all(name.endswith(".npz") for name in names) and len(names) == 15
    for name in names:
        with np.load(os.path.join(exported, "states", name)) as fields:
            assert ("positions" in fields.files) == (name[:-4] in REFERENCE_STATES), name
            # the budget of doc/analysis.md: about 9 kB a state at 100 beads, 12.5 kB with positions
            assert os.path.getsize(os.path.join(exported, "states", name)) < (14000 if "positions" in fields.files
                                                                               else 10500)


def test_dataset_analysis_equals_the_analysis_of_the_dumps(both_analyses):
    run, dataset = both_analyses
    assert all(s.compact for s in dataset.states) and not any(s.compact for s in run.states)
    for mine, theirs in zip(run.states, dataset.states):
        # the export adds the moduli to the dataset's summary.tsv (doc/moduli.md), to 10 digits
        assert {k: v for k, v in theirs.row.items() if k not in MODULI_COLUMNS} == mine.row
        for name in MODULI_COLUMNS:
            assert theirs.row[name] == pytest.approx(mine.metrics[name], rel=1e-9)
        np.testing.assert_equal(theirs.metrics, mine.metrics)
        for name in ("pair_r", "pair_g", "z_one", "z_two", "rattler_contacts"):
            np.testing.assert_array_equal(getattr(theirs, name), getattr(mine, name), err_msg=name)
        exact = np.sort(mine.forces)
        assert theirs.forces == pytest.approx(exact, rel=2.0 ** -10)
        assert np.array_equal(np.histogram(theirs.forces, FORCE_BINS)[0], np.histogram(exact, FORCE_BINS)[0])
        assert (theirs.pairs is None) == (mine.pairs is None) == (mine.row["state"] not in REFERENCE_STATES)
    np.testing.assert_equal(table_one(dataset), table_one(run))
    np.testing.assert_equal(checks(dataset), checks(run))
    np.testing.assert_equal(energy_rows(dataset), energy_rows(run))
    assert landmark_lines(dataset) == landmark_lines(run)


def test_dataset_predictions_equal_those_of_the_dumps(both_analyses):
    run, dataset = both_analyses
    for series in run.series_names():
        for predict in (curves.shrinking_prediction, lambda a, s: curves.shrinking_prediction(a, s, pushed=True),
                        curves.expansion_prediction):
            mine, theirs = predict(run, series), predict(dataset, series)
            assert len(mine["P"]) == 3
            np.testing.assert_equal(theirs, mine)


def test_dataset_tables_are_the_run_tables(both_analyses, tmp_path):
    for analysis, folder in zip(both_analyses, ("run", "dataset")):
        os.makedirs(tmp_path / folder)
        write_table_one(analysis, str(tmp_path / folder))
        write_states(analysis, str(tmp_path / folder))
    for name in ("table1.md", "table1.csv"):
        assert (tmp_path / "dataset" / name).read_text() == (tmp_path / "run" / name).read_text()
    states = [[{k: v for k, v in row.items() if k != "run"} for row in table(str(tmp_path / f / "states.csv"))]
              for f in ("run", "dataset")]
    assert states[1] == states[0] and len(states[0]) == 15


def test_second_export_replaces_rows(tmp_path, fixture_run):
    dest = str(tmp_path / "dataset")
    assert export([fixture_run], dest, series=["A0"]) == (5, 0)
    assert [r["state"][:2] for r in table(os.path.join(dest, "summary.tsv"))] == ["A0"] * 5
    assert export([fixture_run], dest) == (15, 5)
    assert export([fixture_run], dest) == (15, 15)
    # the run's rows as written, and the moduli columns the export adds (doc/moduli.md)
    mine = table(os.path.join(dest, "summary.tsv"))
    assert [{k: v for k, v in row.items() if k not in MODULI_COLUMNS} for row in mine] == \
        table(os.path.join(fixture_run, "summary.tsv"))
    assert all(float(row["B"]) > 0 for row in mine)
    later = tmp_path / "later"    # the A0 job again, finished later with other numbers
    shutil.copytree(fixture_run, later)
    text = (later / "summary.tsv").read_text().splitlines()
    header = text[0].split("\t")
    edited = [line.split("\t") for line in text[1:]]
    for fields in edited:
        if fields[0] == "A0":
            fields[header.index("steps")] = "7"
    (later / "summary.tsv").write_text("\n".join([text[0]] + ["\t".join(f) for f in edited]) + "\n")
    assert export([str(later)], dest, series=["A0"]) == (5, 5)
    rows = table(os.path.join(dest, "summary.tsv"))
    assert len(rows) == 15 and len({r["state"] for r in rows}) == 15
    assert [r["steps"] for r in rows if r["series"] == "A0"] == ["7"] * 5
    jobs = {(r["series"], r["sample"]): r["steps"] for r in table(os.path.join(dest, "jobs.tsv"))}
    assert jobs == {("A", "1"): "0", ("A", "2"): "0", ("A0", "1"): "35"}


def test_jobs_table_has_one_row_per_job(exported):
    rows = table(os.path.join(exported, "jobs.tsv"))
    assert list(rows[0]) == JOB_COLUMNS
    assert [(r["series"], r["sample"], r["states"], r["steps"], r["wall_s"]) for r in rows] == [
        ("A", "1", "5", "0", "0"), ("A", "2", "5", "0", "0"), ("A0", "1", "5", "0", "0")]
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    for row in rows:
        assert row["commit"] == commit and row["host"] and row["cpu"]
        assert row["exported"] == time.strftime("%Y-%m-%d")


def test_missing_state_file_of_a_dataset_is_named(tmp_path, exported, capsys):
    dest = tmp_path / "dataset"
    shutil.copytree(exported, dest)
    os.remove(compact_path(str(dest), "A-2-01-up"))
    with pytest.raises(AnalysisError, match=r"states/A-2-01-up\.npz: file missing, and no dumps"):
        analyse_runs([str(dest)])
    from isopack_analysis.cli.report import main as analysis_main
    assert analysis_main([str(dest)]) == 2
    assert "A-2-01-up.npz: file missing" in capsys.readouterr().err


def test_reference_state_without_positions_is_refused(tmp_path, exported):
    dest = tmp_path / "dataset"
    shutil.copytree(exported, dest)
    path = compact_path(str(dest), "A-1-02-up")
    with np.load(path) as data:
        fields = {name: data[name] for name in data.files if name != "positions"}
    np.savez_compressed(path, **fields)
    with pytest.raises(AnalysisError, match=r"A-1-02-up\.npz: a prediction reference state .* without 'positions'"):
        analyse_runs([str(dest)])


def test_seed_other_than_the_exported_one_is_refused(exported):
    with pytest.raises(AnalysisError, match="pushed with --seed 1 at export, --seed 2 asked"):
        analyse_runs([exported], seed=2)


def test_export_bad_input_is_one_line(tmp_path, fixture_run, capsys):
    assert main(["export", fixture_run, str(tmp_path / "d"), "--series", "Z"]) == 2
    assert "no state of series Z" in capsys.readouterr().err
    assert main(["export", fixture_run, fixture_run]) == 2
    assert "must not be the run directory itself" in capsys.readouterr().err


def test_command_lines_export_and_analyse_a_dataset(tmp_path, fixture_run, analysed_fixture):
    """isopack-analysis dataset export, then isopack-analysis report DEST: the report of the dumps' Table I
    and cycle landmarks."""
    dest = str(tmp_path / "n100")
    environment = {**os.environ, "PYTHONPATH": PYTHON_DIR}
    exported = subprocess.run([sys.executable, "-m", "isopack_analysis", "dataset", "export", fixture_run, dest], cwd=ROOT,
                              capture_output=True, text=True, env=environment)
    assert exported.returncode == 0, exported.stderr
    assert "15 states exported (0 replaced)" in exported.stdout
    analysed = subprocess.run([sys.executable, "-m", "isopack_analysis", "report", dest], cwd=ROOT, capture_output=True,
                              text=True, env=environment)
    assert analysed.returncode == 0, analysed.stderr
    report = open(os.path.join(dest, "analysis", "report.md")).read()
    run_report = open(os.path.join(analysed_fixture, "report.md")).read()
    table_rows = [line for line in open(os.path.join(analysed_fixture, "table1.md")) if line.startswith("| A")]
    assert len(table_rows) == 4 and all(line in report for line in table_rows)
    lines = landmarks.comparison_with_paper(readers.read_summary_rows(fixture_run))
    assert any("after the cycle: z* 6.050 ± 0.071" in line for line in lines)
    for line in lines:    # z* and x0 at the top, z* and the change of Phi after the cycle, flagged states
        assert line in report and line in run_report
    assert "for 15 of 15 states when their reference dataset was exported" in report


def tiled(grains, contacts, rng, tiles=(2, 4, 5)):
    """A 4000-bead state from a 100-bead one: the box tiled 2 x 4 x 5, positions jittered by 1e-6 a and
    forces by 1 %, so that no stored number repeats as it would not in a real state."""
    shifts = np.array([[a, b, c] for a in range(tiles[0]) for b in range(tiles[1]) for c in range(tiles[2])])
    copies, n, m = len(shifts), grains.count, contacts.count
    box = grains.box * np.array(tiles)
    positions = np.concatenate([grains.positions + s * grains.box for s in shifts])
    positions = wrap(positions + rng.normal(scale=1e-6 * grains.mean_diameter, size=positions.shape), box)
    big = Grains(np.arange(1, copies * n + 1), np.tile(grains.radii, copies), positions, box)
    offset = np.repeat(np.arange(copies) * n, m)
    return big, Contacts(np.tile(contacts.i, copies) + offset, np.tile(contacts.j, copies) + offset,
                         np.tile(contacts.normal_force, copies) * (1 + 0.01 * rng.normal(size=copies * m)),
                         np.tile(contacts.viscous_force, copies), np.tile(contacts.tangential, (copies, 1)),
                         np.tile(contacts.overlap, copies))


def test_campaign_budget_at_4000_beads(tmp_path, fixture_run, monkeypatch):
    """The sizes of doc/analysis.md (run with -s to print them): ~600 states of 4000 beads, two
    reference states for each of the 35 jobs, stay under 40 MB."""
    rng = np.random.default_rng(0)
    row = [r for r in read_summary_rows(fixture_run) if r["state"] == "A-1-02-up"][0]
    state = tiled(*load_state(fixture_run, "A-1-02-up"), rng)
    monkeypatch.setattr(analyse, "load_state", lambda run_dir, stem: state)
    sizes = {}
    for reference in (False, True):
        result = analyse._analyse_state(fixture_run, row, analyse.make_gap_grid(), reference, 1)
        path = str(tmp_path / f"{reference}.npz")
        analyse.write_compact(result, path, 1)
        sizes[reference] = os.path.getsize(path)
        fields = {info.filename[:-4]: info.compress_size for info in zipfile.ZipFile(path).infolist()}
        print(f"\n4000 beads, {len(result.forces)} force-carrying contacts, reference={reference}: "
              f"{sizes[reference]} B;", " ".join(f"{name} {size}" for name, size in fields.items()))
    campaign = 70 * sizes[True] + 530 * sizes[False]
    print(f"campaign: {campaign / 1e6:.1f} MB")
    assert sizes[False] < 20000 and sizes[True] < 110000 and campaign < 20e6


def test_a_run_record_gives_each_job_the_commit_and_command_that_ran_it(tmp_path, fixture_run):
    import json
    run = tmp_path / "run"
    shutil.copytree(fixture_run, run)
    history = [{"command": "./isopack study --series A --assemble-only", "commit": "aaaaaaa", "jobs": ["A-1", "A-2"]},
               {"command": "./isopack study --series A A0", "commit": "bbbbbbb", "jobs": ["A-1", "A-2", "A0-1"]}]
    (run / "run.json").write_text(json.dumps({"history": history}))
    assert run_provenance(str(run), "A0-1") == {"commit": "bbbbbbb", "command": "./isopack study --series A A0"}
    assert run_provenance(str(run), "A-2") == {
        "commit": "aaaaaaa, bbbbbbb", "command": "./isopack study --series A --assemble-only; then ./isopack study "
                                                 "--series A A0"}
    dest = str(tmp_path / "dest")
    export([str(run)], dest, jobs=["A0-1"])
    rows = table(os.path.join(dest, "jobs.tsv"))
    assert [(r["series"], r["sample"], r["commit"], r["command"]) for r in rows] == [
        ("A0", "1", "bbbbbbb", "./isopack study --series A A0")]
    with pytest.raises(AnalysisError, match="no state of series .* and jobs B-1"):
        export([str(run)], dest, jobs=["B-1"])


def test_the_jobs_table_is_written_between_its_markers(tmp_path, exported):
    dest = tmp_path / "dest"
    shutil.copytree(exported, dest)
    (dest / "README.md").write_text(f"# title\n\n{TABLE_BEGIN}\nold rows\n{TABLE_END}\n\nnotes\n")
    assert main(["jobs", str(dest)]) == 0
    text = (dest / "README.md").read_text()
    assert "old rows" not in text and text.endswith(f"{TABLE_END}\n\nnotes\n")
    assert "| A0-1 | 5 | yes | 0 |" in text and "| A-2 | 5 | yes |" in text
    (dest / "README.md").write_text("# no markers\n")
    assert main(["jobs", str(dest)]) == 2


def test_a_cycle_is_complete_when_it_is_back_at_its_start_pressure():
    up = [{"leg": "assemble", "P": "1e4"}, {"leg": "up", "P": "31622.7766"}]
    assert cycle_complete(up) == "no: last up at 3.16e+04 Pa"
    assert cycle_complete(up + [{"leg": "down", "P": "10000.0000001"}]) == "yes"
    assert cycle_complete([]) == "no state"


def test_an_assembly_alone_that_reached_its_step_limit_is_not_a_cycle_started_from_it():
    assembled = {"series": "A", "sample": 1, "leg": "assemble", "equilibrated": 0.0, "start_equilibrated": 0.0}
    cycled = [{"series": "D", "sample": 1, "leg": "assemble", "equilibrated": 0.0, "start_equilibrated": 0.0},
              {"series": "D", "sample": 1, "leg": "up", "equilibrated": 1.0, "start_equilibrated": 0.0}]
    assert landmarks.unequilibrated_starts([assembled]) == []
    assert landmarks.unequilibrated_starts([assembled] + cycled) == ["D-1"]
