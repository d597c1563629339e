# SPDX-License-Identifier: GPL-2.0-only
"""summary.tsv of a run directory, made from its states/*.row files (doc/study.md): a state is complete
when its row file is, so the table never holds a torn or repeated row."""
import os
import re
import sys

from .. import AnalysisError

SUMMARY_COLUMNS = ("series sample leg P kappa phi z zstar x0 Z2 M1 M2 wtilde meanN steps wall_s equilibrated "
                   "state Z53 Z53t sliding P_eq7 E nu mu diameter density broken_steps start_equilibrated").split()
# rows written before the last columns existed (broken_steps, then start_equilibrated) read as nan there
LEGACY_WIDTHS = (len(SUMMARY_COLUMNS) - 2, len(SUMMARY_COLUMNS) - 1)

STEM = re.compile(r"^(?P<series>.+)-(?P<sample>\d+)-(?P<index>\d+)-(?P<leg>assemble|up|down)$")

# paths.tsv: the states of the stress paths (lammps-inputs/path_record.lmp, doc/data-formats.md)
PATHS_FILE = "paths.tsv"
PATHS_COLUMNS = (
    "series", "sample", "path", "index", "state", "control", "P", "I", "steps", "wall_s", "tested", "equilibrated",
    "sigma_xx", "sigma_yy", "sigma_zz", "sigma_yz", "sigma_xz", "sigma_xy", "p", "q",
    "strain_x", "strain_y", "strain_z", "strain_v", "gamma_yz", "gamma_xz", "gamma_xy",
    "phi", "z", "zstar", "x0", "fabric_xx", "fabric_yy", "fabric_zz", "fabric_yz", "fabric_xz", "fabric_xy",
    "anisotropy", "anisotropy_strong", "anisotropy_weak", "mu", "E", "nu", "diameter", "density")
PATH_NAMES = ("triaxial", "oedometric", "shear")
PATH_STEM = re.compile(r"^(?P<series>.+)-(?P<sample>\d+)-(?P<path>" + "|".join(PATH_NAMES) + r")-(?P<index>\d+)$")


def stem_key(stem):
    match = STEM.match(stem)
    if not match:
        return (stem, 0, 0)
    return (match["series"], int(match["sample"]), int(match["index"]))


def row_problem(text, fields, width):
    """What makes a row file's text not a whole row of `width` fields, or None."""
    if not text.endswith("\n") or text.count("\n") != 1:
        return "does not hold one whole line (torn)"
    if len(fields) != width:
        return f"has {len(fields)} fields, expected {width} (torn)"
    return None


def warn_torn(path, problem):
    """A row that is not read: said once, with its file (a resumed deck moves it aside and recomputes
    the state, or stops if a later state is complete: doc/study.md, "Resuming")."""
    print(f"isopack: {path} {problem}: not read; a resumed deck recomputes that state (doc/study.md, \"Resuming\")",
          file=sys.stderr)


def _row_files(run_dir, of_a_path):
    """(path, text) of every states/*.row file of a stress path's state (of_a_path) or of an isotropic one."""
    states = os.path.join(run_dir, "states")
    if not os.path.isdir(states):
        return []
    found = []
    for name in os.listdir(states):
        stem = name[:-len(".row")]
        if not name.endswith(".row") or bool(PATH_STEM.match(stem)) != of_a_path:
            continue
        path = os.path.join(states, name)
        with open(path, errors="replace") as handle:
            found.append((path, handle.read()))
    return found


def read_rows(run_dir):
    """Complete rows of states/*.row of the isotropic states, in order (series, sample, state index)."""
    rows = []
    for path, text in _row_files(run_dir, of_a_path=False):
        fields = text.rstrip("\n").split("\t")
        if text.endswith("\n") and len(fields) in LEGACY_WIDTHS:
            fields += ["nan"] * (len(SUMMARY_COLUMNS) - len(fields))
        problem = row_problem(text, fields, len(SUMMARY_COLUMNS))
        if problem:
            warn_torn(path, problem)
            continue
        rows.append(fields)
    state_column = SUMMARY_COLUMNS.index("state")
    rows.sort(key=lambda fields: stem_key(fields[state_column]))
    return rows


def _write_table(path, columns, rows):
    """A header and the rows, written aside and renamed (atomic); returns the number of rows."""
    temporary = path + ".tmp"
    try:
        with open(temporary, "w") as handle:
            handle.write("\t".join(columns) + "\n")
            for fields in rows:
                handle.write("\t".join(fields) + "\n")
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    except OSError as error:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise AnalysisError(f"{path}: cannot be written ({error.strerror}); the rows are whole in "
                            f"{os.path.join(os.path.dirname(path), 'states')}/*.row") from None
    return len(rows)


def rebuild_summary(run_dir):
    """Writes summary.tsv from the row files (atomically); returns the number of rows."""
    os.makedirs(os.path.join(run_dir, "states"), exist_ok=True)
    return _write_table(os.path.join(run_dir, "summary.tsv"), SUMMARY_COLUMNS, read_rows(run_dir))


def read_path_rows(run_dir):
    """Complete rows of the stress paths' states/*.row files, in order (series, sample, path, index)."""
    rows = []
    for path, text in _row_files(run_dir, of_a_path=True):
        match = PATH_STEM.match(os.path.basename(path)[:-len(".row")])
        fields = text.rstrip("\n").split("\t")
        problem = row_problem(text, fields, len(PATHS_COLUMNS))
        if problem:
            warn_torn(path, problem)
            continue
        rows.append(((match["series"], int(match["sample"]), match["path"], int(match["index"])), fields))
    return [fields for _, fields in sorted(rows)]


def rebuild_paths(run_dir):
    """Writes paths.tsv from the stress paths' row files (atomically) if there are any; returns their number."""
    rows = read_path_rows(run_dir)
    return _write_table(os.path.join(run_dir, PATHS_FILE), PATHS_COLUMNS, rows) if rows else 0
