# SPDX-License-Identifier: GPL-2.0-only
"""The Python API a notebook uses (doc/analysis.md, "In a script or a notebook"): summary.tsv as a pandas
DataFrame, a state as numpy arrays, figure functions that return their figure; and the analysis never
rewrites a file of the run it reads."""
import hashlib
import os
import shutil

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from isopack_analysis.cli.report import main as report_main
from isopack_analysis.io.readers import read_dump, read_summary, read_summary_rows
from isopack_analysis.io.state import load_state
from isopack_analysis.measure.analyse import analyse_runs
from isopack_analysis.report.figures import FIGURES, fig01_phi


def test_read_summary_is_a_dataframe_of_the_rows(fixture_run):
    frame, rows = read_summary(fixture_run), read_summary_rows(fixture_run)
    assert isinstance(frame, pd.DataFrame) and len(frame) == len(rows)
    assert list(frame.columns) == list(rows[0])
    assert frame["sample"].dtype.kind == "i" and frame["series"].tolist() == [row["series"] for row in rows]
    np.testing.assert_array_equal(frame["phi"].to_numpy(), [row["phi"] for row in rows])
    assert frame.groupby("series")["zstar"].mean().notna().all()


def test_a_state_loads_as_arrays(fixture_run):
    state = read_summary(fixture_run)["state"].iloc[0]
    grains, contacts = load_state(fixture_run, state)
    assert grains.positions.shape == (grains.count, 3) and contacts.tangential.shape == (contacts.count, 3)
    assert isinstance(contacts.normal_force, np.ndarray) and contacts.i.max() < grains.count


def test_a_contact_dump_written_before_the_ovito_names_reads_the_same(fixture_run, tmp_path):
    """The atom IDs of the contact dumps were id1 id2 before batom1 batom2 (the names OVITO maps to a
    bond by itself, doc/data-formats.md): an older file reads under the new names, to the same numbers."""
    state = read_summary(fixture_run)["state"].iloc[0]
    current = os.path.join(fixture_run, "states", state + ".contacts")
    with open(current) as handle:
        text = handle.read()
    assert "ITEM: ENTRIES batom1 batom2 N " in text
    legacy = tmp_path / "legacy.contacts"
    legacy.write_text(text.replace("ITEM: ENTRIES batom1 batom2 ", "ITEM: ENTRIES id1 id2 "))
    old, new = read_dump(str(legacy)), read_dump(current)
    assert list(old.columns) == list(new.columns) and list(new.columns)[:2] == ["batom1", "batom2"]
    for name in new.columns:
        np.testing.assert_array_equal(old.column(name), new.column(name))


def test_a_figure_function_returns_its_figure_and_writes_nothing(fixture_run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    figure = fig01_phi(analyse_runs([fixture_run]))
    assert isinstance(figure, Figure) and figure.axes and figure.axes[0].lines
    assert os.listdir(tmp_path) == [] and set(FIGURES) >= {"fig01_phi"}


def digests(folder):
    """{path: sha256} of every file below folder but its analysis/ output."""
    found = {}
    for parent, _, names in os.walk(folder):
        if os.path.relpath(parent, folder).split(os.sep)[0] == "analysis":
            continue
        for name in names:
            path = os.path.join(parent, name)
            with open(path, "rb") as handle:
                found[os.path.relpath(path, folder)] = hashlib.sha256(handle.read()).hexdigest()
    return found


def test_the_report_leaves_the_run_as_it_was(fixture_run, tmp_path):
    run = str(tmp_path / "run")
    shutil.copytree(fixture_run, run)
    before = digests(run)
    assert report_main([run, "--only", "fig01_phi"]) == 0
    assert digests(run) == before and os.path.isfile(os.path.join(run, "analysis", "report.md"))


def test_figures_in_a_journals_column_width(fixture_run, tmp_path, capsys):
    """--width column: 3.375 in (8.6 cm), PNG at 100 dpi; a width that is no width is refused by name."""
    import matplotlib.image
    assert report_main([fixture_run, "--out", str(tmp_path), "--only", "fig02_zstar_x0", "--width", "column"]) == 0
    assert matplotlib.image.imread(str(tmp_path / "figures" / "fig02_zstar_x0.png")).shape[1] == 337
    with pytest.raises(SystemExit):
        report_main([fixture_run, "--out", str(tmp_path), "--width", "narrow"])
    assert "--width expects column, page, drawn or a width in inches" in capsys.readouterr().err
