# SPDX-License-Identifier: GPL-2.0-only
"""Table I (run next to paper), the per-state table and the consistency checks, as Markdown and CSV."""
import csv
import os

import numpy as np

from ..measure import curves
from ..measure.cycles import sample_average
from ..io.dataset import MODULI_COLUMNS, moduli_columns, write_table
from ..measure.moduli import MODULI_METRICS, STIFFNESS_COMPONENTS
from ..reference import ASSEMBLING, TABLE_COLUMNS, TABLE_I
from .formatting import quantity_cell

SUMMARY_COMPARED = ["phi", "z", "zstar", "x0", "Z2", "M1", "M2", "wtilde", "meanN", "Z53", "Z53t", "P_eq7"]
STATE_COLUMNS = ["P", "P_virial", "kappa", "phi", "z", "zstar", "x0", "Z2", "Z53", "Z53t", "M1", "M2", "meanN",
                 "wtilde", "wtilde_eq12", "P_eq7", "zI0", "zII0", "contacts", "n"] + list(MODULI_METRICS) \
    + list(STIFFNESS_COMPONENTS)


def initial_states(analysis):
    """(series, its initial states of Table I) for each series that has any: each sample's first loading
    state, if it reached equilibrium (a state not equilibrated within the step limit is no state of
    Table I; checks() lists it)."""
    for series in analysis.series_names():
        initial = [sample["up"][0] for sample in analysis.samples_of(series)
                   if sample["up"] and sample["up"][0].row.get("equilibrated", 1.0) == 1.0]
        if initial:
            yield series, initial


def table_one(analysis):
    """Rows (series, source, samples, P, {column: (mean, std)}): the run's initial states, then the paper's."""
    rows = []
    for series, initial in initial_states(analysis):
        values = {c: sample_average([s.metrics[c] for s in initial]) for c in TABLE_COLUMNS}
        pressure = float(np.mean([s.row["P"] for s in initial]))
        rows.append((series, "this run", len(initial), pressure, values))
        if series in TABLE_I:
            paper = {c: TABLE_I[series][c] for c in TABLE_COLUMNS}
            rows.append((series, "paper II", 5, TABLE_I[series]["P"], paper))
    return rows


def write_table_one(analysis, out_dir):
    rows = table_one(analysis)
    md = os.path.join(out_dir, "table1.md")
    with open(md, "w") as out:
        out.write("| series | source | samples | P (kPa) | Φ | z* | x0 (%) | Z(2) | M1 | M2 |\n")
        out.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for series, source, samples, pressure, values in rows:
            cells = [quantity_cell(c, *values[c]) for c in TABLE_COLUMNS]
            out.write(f"| {series} | {source} | {samples} | {pressure / 1e3:g} | " + " | ".join(cells) + " |\n")
        out.write("\nPaper's procedures: " + "; ".join(f"{k}: {v}" for k, v in ASSEMBLING.items()) + ".\n")
    path = os.path.join(out_dir, "table1.csv")
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["series", "source", "samples", "P"] + [f"{c}{s}" for c in TABLE_COLUMNS
                                                                  for s in ("", "_std")])
        for series, source, samples, pressure, values in rows:
            cells = []
            for c in TABLE_COLUMNS:
                mean, std = values[c]
                cells += [_number(mean), _number(std)]
            writer.writerow([series, source, samples, _number(pressure)] + cells)
    return [md, path]


def _number(value):
    return "" if value is None or not np.isfinite(value) else f"{value:.8g}"


def write_states(analysis, out_dir):
    """states.csv in out_dir, and out_dir/summary.tsv: the runs' rows with B, G, BV, GV (write_moduli_summary)."""
    path = os.path.join(out_dir, "states.csv")
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["run", "series", "sample", "leg", "state"] + STATE_COLUMNS
                        + [f"summary_{c}" for c in SUMMARY_COMPARED])
        for s in analysis.states:
            writer.writerow([s.run_dir, s.row["series"], s.row["sample"], s.row["leg"], s.row["state"]]
                            + [_number(s.value(c)) for c in STATE_COLUMNS]
                            + [_number(s.row.get(c, float("nan"))) for c in SUMMARY_COMPARED])
    return [path] + write_moduli_summary(analysis, out_dir)


def write_moduli_summary(analysis, out_dir):
    """out_dir/summary.tsv: the analysed runs' summary rows, with the columns B, G, BV, GV (Pa) after the
    others (doc/moduli.md) and, when runs are pooled, the run directory first. The runs' own files are
    never written by the analysis. Returns the paths written."""
    runs = list(dict.fromkeys(state.run_dir for state in analysis.states))
    header = ["run"] if len(runs) > 1 else []
    for state in analysis.states:
        header += [name for name in state.row if name not in header and name not in MODULI_COLUMNS]
    header += list(MODULI_COLUMNS)
    rows = []
    for state in analysis.states:
        row = {name: _summary_text(value) for name, value in state.row.items()}
        row.update(moduli_columns(state.metrics))
        if len(runs) > 1:
            row["run"] = state.run_dir
        rows.append(row)
    path = os.path.join(out_dir, "summary.tsv")
    write_table(path, header, rows)
    return [path]


def _summary_text(value):
    return value if isinstance(value, str) else f"{value:.10g}"


def checks(analysis):
    """Consistency of each state with eqs. (7) and (12), with its dump and with summary.tsv."""
    states = analysis.states
    def spread(values):
        values = np.array([v for v in values if np.isfinite(v)])
        return (float(values.min()), float(values.max())) if len(values) else (float("nan"), float("nan"))
    result = {
        "eq7 P_eq7/P": spread(s.metrics["P_eq7"] / s.row["P"] for s in states),
        "virial P/P imposed": spread(s.metrics["P_virial"] / s.row["P"] for s in states),
        "eq12 w~/w~(eq12)": spread(s.metrics["wtilde"] / s.metrics["wtilde_eq12"] for s in states),
        "<h^3/2> / (3 pi/(z Phi kappa^3/2))": spread(s.metrics["h32"] / s.metrics["h32_identity"] for s in states),
        "dump overlap vs positions, max |dh|/a": spread(s.metrics["overlap_mismatch"] for s in states),
        "contacts of pushed rattlers": spread(c for s in states for c in s.rattler_contacts),
        "moduli: conjugate-gradient |residual|/|rhs|": spread(s.value("moduli_residual") for s in states),
    }
    missing = float(sum(1 for s in states if not np.isfinite(s.value("B"))))
    if missing:
        result["states without moduli (dataset exported before them, count)"] = (missing, missing)
    flags = [s.row["equilibrated"] for s in states if "equilibrated" in s.row]
    if flags:
        unconverged = float(sum(1 for f in flags if f != 1))
        result["states not equilibrated (summary.tsv, count)"] = (unconverged, unconverged)
    for name in SUMMARY_COMPARED:
        differences = [_relative(s.metrics[name], s.row[name]) for s in states if name in s.row]
        if differences:
            result[f"summary.tsv {name}: max relative difference"] = spread(differences)
    return result


def _relative(mine, theirs):
    if not np.isfinite(theirs) and not np.isfinite(mine):
        return 0.0
    scale = max(abs(theirs), abs(mine), 1e-300)
    return abs(mine - theirs) / scale


def energy_rows(analysis):
    rows = []
    for series in analysis.series_names():
        balances = curves.energy_balances(analysis, series)
        if balances:
            rows.append((series, len(balances), {k: sample_average([b[k] for b in balances])
                                                 for k in balances[0]}))
    return rows


def moduli_rows(analysis):
    """Per series: its initial states' B, G, BV, GV (mean, std over samples) and the ratios B/BV, G/GV."""
    rows = []
    for series, initial in initial_states(analysis):
        values = {name: sample_average([s.value(name) for s in initial]) for name in MODULI_COLUMNS}
        values["B/BV"] = sample_average([s.value("B") / s.value("BV") for s in initial])
        values["G/GV"] = sample_average([s.value("G") / s.value("GV") for s in initial])
        rows.append((series, len(initial), float(np.mean([s.row["P"] for s in initial])), values))
    return rows
