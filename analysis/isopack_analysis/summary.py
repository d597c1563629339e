# SPDX-License-Identifier: GPL-2.0-only
"""summary.tsv of a run directory, made from its states/*.row files (doc/study.md): a state is complete
when its row file is, so the table never holds a torn or repeated row."""
import os
import re

SUMMARY_COLUMNS = ("series sample leg P kappa phi z zstar x0 Z2 M1 M2 wtilde meanN steps wall_s equilibrated "
                   "state Z53 Z53t sliding P_eq7 E nu mu diameter density broken_steps").split()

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


def _row_files(run_dir, of_a_path):
    """(stem, text) of every states/*.row file of a stress path's state (of_a_path) or of an isotropic one."""
    states = os.path.join(run_dir, "states")
    if not os.path.isdir(states):
        return []
    found = []
    for name in os.listdir(states):
        stem = name[:-len(".row")]
        if not name.endswith(".row") or bool(PATH_STEM.match(stem)) != of_a_path:
            continue
        with open(os.path.join(states, name)) as handle:
            found.append((stem, handle.read()))
    return found


def read_rows(run_dir):
    """Complete rows of states/*.row of the isotropic states, in order (series, sample, state index)."""
    rows = []
    for _, text in _row_files(run_dir, of_a_path=False):
        fields = text.rstrip("\n").split("\t")
        if text.endswith("\n") and len(fields) == len(SUMMARY_COLUMNS) - 1:
            fields.append("nan")    # written before the column broken_steps existed
        if not text.endswith("\n") or len(fields) != len(SUMMARY_COLUMNS):
            continue    # a row being written: its state is not complete
        rows.append(fields)
    state_column = SUMMARY_COLUMNS.index("state")
    rows.sort(key=lambda fields: stem_key(fields[state_column]))
    return rows


def _write_table(path, columns, rows):
    """A header and the rows, written aside and renamed (atomic); returns the number of rows."""
    temporary = path + ".tmp"
    with open(temporary, "w") as handle:
        handle.write("\t".join(columns) + "\n")
        for fields in rows:
            handle.write("\t".join(fields) + "\n")
    os.replace(temporary, path)
    return len(rows)


def rebuild_summary(run_dir):
    """Writes summary.tsv from the row files (atomically); returns the number of rows."""
    os.makedirs(os.path.join(run_dir, "states"), exist_ok=True)
    return _write_table(os.path.join(run_dir, "summary.tsv"), SUMMARY_COLUMNS, read_rows(run_dir))


def read_path_rows(run_dir):
    """Complete rows of the stress paths' states/*.row files, in order (series, sample, path, index)."""
    rows = []
    for stem, text in _row_files(run_dir, of_a_path=True):
        match = PATH_STEM.match(stem)
        fields = text.rstrip("\n").split("\t")
        if text.endswith("\n") and len(fields) == len(PATHS_COLUMNS):
            rows.append(((match["series"], int(match["sample"]), match["path"], int(match["index"])), fields))
    return [fields for _, fields in sorted(rows)]


def rebuild_paths(run_dir):
    """Writes paths.tsv from the stress paths' row files (atomically) if there are any; returns their number."""
    rows = read_path_rows(run_dir)
    return _write_table(os.path.join(run_dir, PATHS_FILE), PATHS_COLUMNS, rows) if rows else 0
