# SPDX-License-Identifier: GPL-2.0-only
"""The cycle landmarks the drivers print at the end of a run and the report repeats: a run's summary
rows (as compute packing wrote them, not recomputed) next to paper II's Table I and section III B."""
import math

import numpy as np

from ..reference import CYCLE, TABLE_COLUMNS, TABLE_I
from ..io.summary import STEM
from .formatting import DIGITS, format_samples, quantity_samples

WIDTHS = (22, 20, 20, 14, 14, 14)    # of the columns TABLE_COLUMNS


def comparison_with_paper(rows):
    """Lines comparing a run's summary rows with Table I and section III B of paper II."""
    series_names = sorted({row["series"] for row in rows}, key=lambda s: (len(s), s))
    lines = ["Assembled states (mean ± sd over samples; paper II Table I in brackets):",
             f"  {'series':6} {'n':>2} {'phi':>22} {'z*':>20} {'x0':>20} {'Z2':>14} {'M1':>14} {'M2':>14}"]
    for name in series_names:
        assembled = [row for row in rows if row["series"] == name and row["leg"] == "assemble"]
        equilibrated = [row for row in assembled if row.get("equilibrated") == 1.0]
        if equilibrated:
            lines.append(_assembled_line(name, equilibrated, len(assembled) - len(equilibrated)))
        elif assembled:    # no row of Table I: say why
            lines.append(f"  {name:6}  0 (+{len(assembled)} not equilibrated, left out)")
    lines.append("Along the cycle (paper II section III B in brackets):")
    for name in series_names:
        lines.extend(_cycle_lines(name, [row for row in rows if row["series"] == name]))
    broken = [row["state"] for row in rows if isinstance(row.get("broken_steps"), float) and row["broken_steps"] > 0]
    lines.append(f"States whose contact network broke on the way (cycle.lmp, broken_steps > 0): "
                 f"{', '.join(broken) if broken else 'none'}")
    unconverged = [row["state"] for row in rows if row.get("equilibrated") != 1.0]
    lines.append(f"States not equilibrated within the step limit: {', '.join(unconverged) if unconverged else 'none'}")
    unsettled = unequilibrated_starts(rows)
    lines.append("Cycles started from a state not equilibrated (their rows' start_equilibrated, or their state 0): "
                 f"{', '.join(unsettled) if unsettled else 'none'}")
    return lines


def _assembled_line(name, assembled, left_out=0):
    """One series' assembled states, the paper's value of its protocol (A1M: A's) in brackets; a state
    that did not reach equilibrium within the step limit is no state of Table I: the `left_out` of them
    are counted after the line, not averaged."""
    paper = TABLE_I.get(name) or TABLE_I.get(name[:1], {})
    cells = []
    for key in TABLE_COLUMNS:
        ref = f" [{paper[key][0]:.{DIGITS[key]}f}]" if key in paper else ""
        cells.append(quantity_samples([row[key] for row in assembled], key, percent=False) + ref)
    line = f"  {name:6} {len(assembled):>2} " + " ".join(f"{c:>{w}}" for c, w in zip(cells, WIDTHS))
    return line + (f" (+{left_out} not equilibrated, left out)" if left_out else "")


def cycle_ends(states):
    """(assembled row, last row) of one sample's states (in state order) if its cycle is complete: the
    last state is a `down` state back at the pressure of the assembled state; else None. The one
    definition of "after the cycle" (z* after it, the change of Phi over it) for these lines,
    compare.py and the jobs table of a dataset (rows as read_summary_rows or dataset.read_table gives them)."""
    start = next((row for row in states if row["leg"] == "assemble"), None)
    if start and states[-1]["leg"] == "down" and math.isclose(float(states[-1]["P"]), float(start["P"]),
                                                              rel_tol=1e-6):
        return start, states[-1]
    return None


def complete_cycles(rows):
    """{(series, sample): (assembled row, last row)} of the samples whose cycle is complete (cycle_ends)."""
    by_sample = {}
    for row in rows:
        by_sample.setdefault((row["series"], row["sample"]), []).append(row)
    complete = {}
    for key, states in by_sample.items():
        ends = cycle_ends(sorted(states, key=lambda row: int(STEM.match(row["state"])["index"])))
        if ends:
            complete[key] = ends
    return complete


def _cycle_lines(name, rows):
    samples = sorted({int(row["sample"]) for row in rows})
    top, after, dphi, x0_top = [], [], [], []
    top_pressure = max((row["P"] for row in rows), default=None)
    ends = {int(sample): pair for (_, sample), pair in complete_cycles(rows).items()}
    for sample in samples:
        mine = [row for row in rows if int(row["sample"]) == sample]
        peak = [row for row in mine if row["leg"] == "up" and row["P"] == top_pressure]
        if peak:
            top.append(peak[0]["zstar"])
            x0_top.append(peak[0]["x0"])
        if sample in ends:
            start, end = ends[sample]
            after.append(end["zstar"])
            dphi.append(end["phi"] - start["phi"])
    if not (top or after):
        return []
    at_max = top_pressure >= CYCLE["max_pressure"]    # the paper's numbers at the top are at 100 MPa
    ref_top = CYCLE["zstar_at_max"].get(name)
    ref_after = CYCLE["zstar_after_cycle"].get(name)
    text = f"  {name:6} at {top_pressure:.3g} Pa: z* {format_samples(top, 3)}"
    text += f" [{ref_top}]" if ref_top and at_max else ""
    text += f", x0 {format_samples(x0_top, 3)}" + (" [~0]" if name in CYCLE["x0_vanishes_at_max"] and at_max else "")
    text += f"; after the cycle: z* {format_samples(after, 3)}" + (f" [{ref_after}]" if ref_after else "")
    text += _phi_change(dphi)
    bound = CYCLE["phi_change_after_cycle_bound"]
    text += f" [|.| < {bound:.0e}]".replace("e-0", "e-") if name in CYCLE["phi_change_bounded"] else ""
    return [text]


def _phi_change(dphi):
    """', phi change <mean> ± <sd>' over the samples back at their start pressure ('' for none)."""
    if not dphi:
        return ""
    text = f", phi change {np.mean(dphi):+.1e}"
    return text + (f" ± {np.std(dphi, ddof=1):.1e}" if len(dphi) > 1 else "")


def unequilibrated_starts(rows):
    """The jobs (series-sample) whose cycle started from a state that did not reach equilibrium: rows
    with start_equilibrated 0 (cycle.lmp, start_unequilibrated run), or, in rows written before that
    column, a state 0 with equilibrated 0 and a cycle after it. An assembly alone is no cycle (its
    row carries its own flag as start_equilibrated)."""
    jobs = {}
    for row in rows:
        jobs.setdefault(f"{row['series']}-{row['sample']}", []).append(row)
    found = []
    for name, states in jobs.items():
        flagged = any(row.get("start_equilibrated") == 0.0 and row["leg"] != "assemble" for row in states)
        start = [row for row in states if row["leg"] == "assemble"]
        legacy = bool(start) and start[0].get("equilibrated") != 1.0 and len(states) > 1
        if flagged or legacy:
            found.append(name)
    return found
