# SPDX-License-Identifier: GPL-2.0-only
"""Readers for what a run writes (doc/data-formats.md): summary.tsv (as a pandas DataFrame, or as dicts for
the package's own loops), LAMMPS text dumps, and the run record run.json (campaign/runrecord.py)."""
import csv
import json
import os
from dataclasses import dataclass

import numpy as np

from .. import AnalysisError
from . import statefiles

SUMMARY_REQUIRED = ["series", "sample", "leg", "P", "state", "E", "nu"]
SUMMARY_TEXT_COLUMNS = {"series", "leg", "state"}
GRAIN_REQUIRED = ["id", "radius", "x", "y", "z"]
RUN_RECORD = "run.json"
CONTACT_REQUIRED = ["batom1", "batom2", "N", "Tx", "Ty", "Tz", "h"]
# The contact dumps' atom IDs were id1 id2 before they took the names OVITO maps to a bond by itself.
LEGACY_CONTACT_NAMES = {"id1": "batom1", "id2": "batom2"}


@dataclass
class Snapshot:
    """The last snapshot of a LAMMPS text dump: box and one named column per ITEM field."""
    path: str
    timestep: int
    box_lo: np.ndarray
    box_hi: np.ndarray
    columns: dict
    tilt: np.ndarray = None      # (xy, xz, yz) of a triclinic box read with tilted=True; None if orthogonal

    @property
    def box_lengths(self):
        return self.box_hi - self.box_lo

    def column(self, name):
        if name not in self.columns:
            raise AnalysisError(f"{self.path}: column '{name}' missing (has: {' '.join(self.columns)})")
        return self.columns[name]

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0


def read_summary(run_dir, allow_empty=False):
    """summary.tsv as a pandas DataFrame, one row per state in file order, its columns as written (text
    columns as str, the others float, `sample` int); the checks of read_summary_rows."""
    import pandas as pd    # here: the drivers and the readers' other users do not pay for pandas' import
    header, rows = _summary_table(run_dir, allow_empty)
    frame = pd.DataFrame(rows, columns=header)
    return frame.astype({"sample": int}) if len(frame) else frame


def read_summary_rows(run_dir, allow_empty=False):
    """Rows of summary.tsv as dicts, numbers converted; columns selected by name. A table without rows
    is an error unless `allow_empty` (a run whose jobs all failed before their first state)."""
    return _summary_table(run_dir, allow_empty)[1]


def _summary_table(run_dir, allow_empty):
    """(header, typed rows) of run_dir/summary.tsv."""
    path = os.path.join(run_dir, "summary.tsv")
    if not os.path.isfile(path):
        raise AnalysisError(f"{path}: file missing (is '{run_dir}' a run directory?)")
    with open(path, newline="", errors="replace") as handle:
        text = handle.read()
    if text and not text.endswith("\n"):
        raise AnalysisError(f"{path}: its last line does not end in a newline (torn); rebuild the table from the "
                            f"row files: isopack-analysis summary {run_dir}")
    reader = csv.DictReader(text.splitlines(), delimiter="\t")
    header = reader.fieldnames or []
    missing = [name for name in SUMMARY_REQUIRED if name not in header]
    if missing:
        raise AnalysisError(f"{path}: column '{missing[0]}' missing (has: {' '.join(header)})")
    rows = [_typed_row(row, path, number, len(header)) for number, row in enumerate(reader, start=2)]
    if not rows and not allow_empty:
        raise AnalysisError(f"{path}: no rows")
    return header, rows


def _typed_row(row, path, line_number, width):
    typed = {}
    if None in row.values():
        found = sum(value is not None for value in row.values())
        raise AnalysisError(f"{path}:{line_number}: {found} fields, the header has {width} (torn or garbage line)")
    for name, text in row.items():
        if name is None:
            raise AnalysisError(f"{path}:{line_number}: more fields than header columns")
        text = (text or "").strip()
        if name in SUMMARY_TEXT_COLUMNS:
            typed[name] = text
            continue
        try:
            typed[name] = float(text) if text not in ("", "nan", "NA") else float("nan")
        except ValueError:
            raise AnalysisError(f"{path}:{line_number}: column '{name}' holds '{text}', expected a number")
    if not float(typed["sample"]).is_integer():
        raise AnalysisError(f"{path}:{line_number}: column 'sample' holds '{row['sample']}', expected an integer")
    typed["sample"] = int(typed["sample"])
    return typed


def read_dump(path, required=(), tilted=False):
    """Last snapshot of a LAMMPS text dump (`dump custom` ITEM: ATOMS or `dump local` ITEM: ENTRIES).
    A triclinic box ('BOX BOUNDS xy xz yz pp pp pp', a sheared cell) is refused unless `tilted`."""
    if not os.path.isfile(path):
        raise AnalysisError(f"{path}: file missing")
    with open(path, errors="replace") as handle:
        text = handle.read()
    if text and not text.endswith("\n"):
        raise AnalysisError(f"{path}: does not end in a newline (torn): not read")
    lines = text.splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise AnalysisError(f"{path}: not a LAMMPS text dump (no 'ITEM: TIMESTEP')")
    snapshot = _parse_snapshot(path, lines[starts[-1]:], tilted)
    for name in required:
        snapshot.column(name)
    return snapshot


def _parse_snapshot(path, lines, tilted=False):
    items = {}
    k = 0
    while k < len(lines):
        line = lines[k]
        if not line.startswith("ITEM: "):
            raise AnalysisError(f"{path}: expected an ITEM line, found '{line[:60]}'")
        key = line[6:]
        if key.startswith("TIMESTEP"):
            items["timestep"] = int(_body(path, lines, k, 1)[0])
            k += 2
        elif key.startswith("NUMBER OF"):
            items["count"] = int(_body(path, lines, k, 1)[0])
            k += 2
        elif key.startswith("BOX BOUNDS"):
            items["box"] = _box(path, key, _body(path, lines, k, 3), tilted)
            k += 4
        elif key.startswith("ATOMS") or key.startswith("ENTRIES"):
            names = key.split()[1:]
            if key.startswith("ENTRIES"):
                names = [LEGACY_CONTACT_NAMES.get(name, name) for name in names]
            count = items.get("count")
            if count is None:
                raise AnalysisError(f"{path}: no 'ITEM: NUMBER OF ...' before the data")
            items["columns"] = _table(path, names, _body(path, lines, k, count))
            break
        else:
            raise AnalysisError(f"{path}: unknown item 'ITEM: {key}'")
    for needed in ("timestep", "box", "columns"):
        if needed not in items:
            raise AnalysisError(f"{path}: incomplete dump, no {needed} item")
    lo, hi, tilt = items["box"]
    return Snapshot(path, items["timestep"], lo, hi, items["columns"], tilt)


def _body(path, lines, k, count):
    body = lines[k + 1:k + 1 + count]
    if len(body) < count:
        raise AnalysisError(f"{path}: '{lines[k]}' expects {count} lines, file ends after {len(body)}")
    return body


def _box(path, key, body, tilted=False):
    flags = key.split()[2:]
    triclinic = tilted and flags[:3] == ["xy", "xz", "yz"]
    if triclinic:
        flags = flags[3:]
    if len(flags) != 3 or any(flag != "pp" for flag in flags):
        raise AnalysisError(f"{path}: box must be orthogonal and periodic ('BOX BOUNDS pp pp pp'), got '{key}'")
    if not triclinic:
        bounds = np.array([[float(v) for v in line.split()[:2]] for line in body])
        return bounds[:, 0], bounds[:, 1], None
    bounds = np.array([[float(v) for v in line.split()[:3]] for line in body])
    xy, xz, yz = bounds[:, 2]
    # LAMMPS writes the bounding box of the tilted cell (dump custom, "triclinic"): undo its extension
    low = bounds[:, 0] - np.array([min(0.0, xy, xz, xy + xz), min(0.0, yz), 0.0])
    high = bounds[:, 1] - np.array([max(0.0, xy, xz, xy + xz), max(0.0, yz), 0.0])
    return low, high, np.array([xy, xz, yz])


def _table(path, names, body):
    if not names:
        raise AnalysisError(f"{path}: the ATOMS/ENTRIES item names no columns")
    if not body:
        return {name: np.zeros(0) for name in names}
    try:
        data = np.array([line.split() for line in body], dtype=float)
    except ValueError:
        raise AnalysisError(f"{path}: non-numeric or ragged data under '{' '.join(names)}'")
    if data.ndim != 2 or data.shape[1] != len(names):
        raise AnalysisError(f"{path}: rows have {data.shape[-1]} fields, header names {len(names)}")
    return {name: data[:, k] for k, name in enumerate(names)}


def read_run_record(run_dir):
    """RUN/run.json as a dict (None when the directory has none: a reference dataset, decks run by hand)."""
    path = os.path.join(run_dir, RUN_RECORD)
    if not os.path.exists(path):
        return None
    try:
        with open(path) as handle:
            return json.load(handle)
    except ValueError as error:
        raise AnalysisError(f"{path}: not a whole run record ({error}); it is what lets a driver resume this "
                            "directory: restore it, or start afresh in another --out") from None


def job_seeds(run_dir):
    """{(series, sample): seed} of the jobs RUN/run.json records, or None without a run record."""
    record = read_run_record(run_dir)
    if record is None:
        return None
    seeds = {}
    for name, job in record.get("jobs", {}).items():
        series, _, sample = name.rpartition("-")
        seeds[(series, int(sample))] = job.get("seed")
    return seeds


def state_paths(run_dir, state):
    base = os.path.join(run_dir, "states", state)
    return base + ".grains", base + ".contacts"


def read_state(run_dir, state):
    """The grain and contact dumps of a state, each checked against the state's manifest first."""
    grains_path, contacts_path = state_paths(run_dir, state)
    for suffix in ("grains", "contacts"):
        problem = statefiles.file_problem(os.path.join(run_dir, "states", state), suffix)
        if problem:
            raise AnalysisError(f"{problem}: not read (doc/study.md, \"Resuming\": a resumed deck recomputes "
                                f"the state it continues from; an earlier one only with the states after it)")
    return (read_dump(grains_path, GRAIN_REQUIRED), read_dump(contacts_path, CONTACT_REQUIRED))
