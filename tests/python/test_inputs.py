# SPDX-License-Identifier: GPL-2.0-only
"""Reading what the decks write, and bad input: one clear line, exit status 2."""
import os
import shutil
import subprocess
import sys

import pytest

from isopack_analysis import AnalysisError
from isopack_analysis.cli.report import main
from isopack_analysis.io.readers import read_dump, read_summary_rows
from conftest import PYTHON_DIR, ROOT

DUMP = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp pp pp
-1 1
0 2
0 3
ITEM: ATOMS {columns}
{rows}
"""


def write_dump(path, columns, rows, step=5):
    with open(path, "w") as out:
        out.write(DUMP.format(step=step, columns=columns, rows="\n".join(rows)))


def test_dump_columns_are_selected_by_the_item_header(tmp_path):
    path = tmp_path / "a.grains"
    write_dump(path, "x radius id z y", ["0.5 0.1 7 1.5 0.25", "-0.5 0.2 3 2.5 1.75"])
    snapshot = read_dump(str(path), ["id", "radius", "x", "y", "z"])
    assert list(snapshot.column("id")) == [7, 3]
    assert list(snapshot.column("y")) == [0.25, 1.75]
    assert list(snapshot.box_lo) == [-1, 0, 0] and list(snapshot.box_lengths) == [2, 2, 3]
    assert snapshot.timestep == 5


def test_last_snapshot_of_a_multi_snapshot_dump(tmp_path):
    path = tmp_path / "b.grains"
    write_dump(path, "id radius x y z", ["1 0.1 0 0 0", "2 0.1 0 0 1"], step=1)
    with open(path, "a") as out:
        out.write(DUMP.format(step=9, columns="id radius x y z", rows="1 0.1 0 0 0\n2 0.1 0 0 2"))
    assert read_dump(str(path)).timestep == 9


def test_missing_dump_column_is_named(tmp_path):
    path = tmp_path / "c.grains"
    write_dump(path, "id x y z", ["1 0 0 0", "2 0 0 1"])
    with pytest.raises(AnalysisError, match="column 'radius' missing"):
        read_dump(str(path), ["id", "radius", "x", "y", "z"])


def test_triclinic_box_is_refused(tmp_path):
    path = tmp_path / "d.grains"
    write_dump(path, "id radius x y z", ["1 0.1 0 0 0", "2 0.1 0 0 1"])
    text = open(path).read().replace("BOX BOUNDS pp pp pp", "BOX BOUNDS xy xz yz pp pp pp")
    open(path, "w").write(text)
    with pytest.raises(AnalysisError, match="orthogonal and periodic"):
        read_dump(str(path))


def test_summary_missing_column_is_named(tmp_path):
    (tmp_path / "summary.tsv").write_text("series\tsample\tleg\tP\tstate\tE\nA\t1\tup\t1e4\ts\t7e10\n")
    with pytest.raises(AnalysisError, match="column 'nu' missing"):
        read_summary_rows(str(tmp_path))


def test_empty_directory_exits_2_with_one_line(tmp_path):
    result = subprocess.run([sys.executable, "-m", "isopack_analysis", "report", str(tmp_path)], cwd=ROOT, capture_output=True,
                            text=True, env={**os.environ, "PYTHONPATH": PYTHON_DIR})
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "summary.tsv: file missing" in lines[0]


def test_missing_state_file_is_named(tmp_path, fixture_run, capsys):
    run = tmp_path / "run"
    shutil.copytree(fixture_run, run)
    os.remove(run / "states" / "A-2-01-up.contacts")
    assert main([str(run)]) == 2
    assert "A-2-01-up.contacts: file missing" in capsys.readouterr().err


def test_missing_contact_column_is_named(tmp_path, fixture_run, capsys):
    run = tmp_path / "run"
    shutil.copytree(fixture_run, run)
    path = run / "states" / "A-1-00-assemble.contacts"
    path.write_text(path.read_text().replace(" Tz ", " Tzz "))
    assert main([str(run), "--out", str(tmp_path / "out")]) == 2
    assert "column 'Tz' missing" in capsys.readouterr().err


def test_no_such_run_directory(tmp_path, capsys):
    assert main([str(tmp_path / "nowhere")]) == 2
    assert "no such run directory" in capsys.readouterr().err
