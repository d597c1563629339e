# SPDX-License-Identifier: GPL-2.0-only
"""RUN/paths.tsv, the rows of the stress paths (doc/data-formats.md): where it is, and its rows typed."""
import csv
import os

from .. import AnalysisError
from .summary import PATH_NAMES, PATHS_COLUMNS, PATHS_FILE


TEXT_COLUMNS = ("series", "path", "state")


INTEGER_COLUMNS = ("sample", "index", "steps", "tested", "equilibrated")
def paths_file(run_dir):
    return os.path.join(run_dir, PATHS_FILE)


def has_paths(run_dir):
    return os.path.isfile(paths_file(run_dir))


def paths_only(run_dir):
    """A run directory of stress paths alone: paths.tsv and no summary.tsv (nothing for analyse_runs)."""
    return has_paths(run_dir) and not os.path.isfile(os.path.join(run_dir, "summary.tsv"))


def read_paths(run_dir):
    """Rows of RUN/paths.tsv as dicts of typed values (str, int or float), in file order; [] when the run
    has no paths.tsv. A header other than PATHS_COLUMNS, a row of another length, a value that is not
    a number or an unknown path name stops with the file and line."""
    path = paths_file(run_dir)
    if not os.path.isfile(path):
        return []
    with open(path, newline="") as handle:
        lines = list(csv.reader(handle, delimiter="\t"))
    if not lines or tuple(name.strip() for name in lines[0]) != PATHS_COLUMNS:
        found = " ".join(lines[0]) if lines else "an empty file"
        raise AnalysisError(f"{path}:1: header is not the paths.tsv columns of doc/data-formats.md "
                            f"(expected '{' '.join(PATHS_COLUMNS[:6])} ...', {len(PATHS_COLUMNS)} columns; "
                            f"found '{found[:80]}')")
    return [_typed_path_row(fields, path, number) for number, fields in enumerate(lines[1:], start=2) if fields]


def _typed_path_row(fields, path, line_number):
    if len(fields) != len(PATHS_COLUMNS):
        raise AnalysisError(f"{path}:{line_number}: {len(fields)} fields, the header has {len(PATHS_COLUMNS)} "
                            "(a torn or malformed row)")
    row = {}
    for name, text in zip(PATHS_COLUMNS, (field.strip() for field in fields)):
        row[name] = text if name in TEXT_COLUMNS else _number(text, name, path, line_number)
    if row["path"] not in PATH_NAMES:
        raise AnalysisError(f"{path}:{line_number}: path '{row['path']}', expected one of {', '.join(PATH_NAMES)}")
    return row


def _number(text, name, path, line_number):
    try:
        value = float(text) if text not in ("", "nan", "NA") else float("nan")
    except ValueError:
        raise AnalysisError(f"{path}:{line_number}: column '{name}' holds '{text}', expected a number")
    if name in INTEGER_COLUMNS:
        if not float(value).is_integer():
            raise AnalysisError(f"{path}:{line_number}: column '{name}' holds '{text}', expected an integer")
        return int(value)
    return value
