# SPDX-License-Identifier: GPL-2.0-only
"""report.md: one page per run linking the figures and tables, with the checks, the cycle balance and landmarks."""
import os

from .figures import CAPTIONS
from .landmarks import comparison_with_paper
from .tables import moduli_rows

LANDMARK_COLUMNS = ("phi", "zstar", "x0", "Z2", "M1", "M2")    # the summary columns comparison_with_paper reads


def _pm(pair, digits=3):
    mean, std = pair
    return f"{mean:.{digits}e} ± {std:.{digits}e}"


def _source_sentence(analysis):
    compact = sum(1 for state in analysis.states if state.compact)
    source = "Every quantity below is recomputed from the grain and contact dumps (doc/analysis.md)"
    if compact:
        source = (f"Every quantity below was computed from the grain and contact dumps; for {compact} of "
                  f"{len(analysis.states)} states when their reference dataset was exported, and it is read from "
                  "states/<state>.npz (doc/analysis.md, \"Reference datasets\")")
    return source + ("; summary.tsv is only read for the pressure, the material, the bookkeeping and the cycle "
                     "landmarks.")


def landmark_lines(analysis):
    """z* and x0 at the top, z* and the change of Phi after the cycle, broken and unconverged states."""
    rows = [state.row for state in analysis.states]
    missing = [name for name in LANDMARK_COLUMNS if any(name not in row for row in rows)]
    if missing:
        return [f"summary.tsv has no column '{missing[0]}': no landmarks"]
    return comparison_with_paper(rows)


def moduli_section(analysis):
    """Paper III's moduli of the initial states, per series (doc/moduli.md)."""
    lines = ["## Elastic moduli (paper III)", "",
             "Bulk and shear moduli of the contact network's stiffness matrix (every contact with h > 0 elastic, "
             "K_N = (3/2)N/h, K_T = α_T K_N, or 0 in a frictionless cycle; grains' translations and rotations "
             "relaxed), and their Voigt (affine) estimates B_V, G_V; initial states, MPa (doc/moduli.md). Every "
             "state's values are in states.csv and in the columns B, G, BV, GV of summary.tsv; Figs. 14-16.", "",
             "| series | samples | P (kPa) | B | G | B_V | G_V | B/B_V | G/G_V |", "|---|---|---|---|---|---|---|---|---|"]
    for series, samples, pressure, values in moduli_rows(analysis):
        cells = [_mean_sd(values[name], 1e-6) for name in ("B", "G", "BV", "GV")]
        cells += [_mean_sd(values[name], 1.0) for name in ("B/BV", "G/GV")]
        lines.append(f"| {series} | {samples} | {pressure / 1e3:g} | " + " | ".join(cells) + " |")
    return lines


def _mean_sd(pair, scale):
    mean, std = pair
    return "-" if mean != mean else f"{mean * scale:.4g} ± {std * scale:.2g}"


def _write(out_dir, lines):
    path = os.path.join(out_dir, "report.md")
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")
    return path


def write_paths_report(out_dir, run_dirs, paths_section):
    """report.md of runs that have only stress paths (paths.tsv, no summary.tsv)."""
    os.makedirs(out_dir, exist_ok=True)
    return _write(out_dir, ["# IsoPack analysis report", "", "Runs: " + ", ".join(f"`{r}`" for r in run_dirs)
                            + "; stress paths only (no summary.tsv).", ""] + list(paths_section))


def write_report(analysis, out_dir, figure_paths, table_paths, checks, energy_rows, run_dirs, paths_section=()):
    lines = ["# IsoPack analysis report", "",
             "Runs: " + ", ".join(f"`{r}`" for r in run_dirs) + f"; {len(analysis.states)} states, series "
             + ", ".join(analysis.series_names()) + ".",
             _source_sentence(analysis), "", "## Table I: initial states", ""]
    with open(os.path.join(out_dir, "table1.md")) as table:
        lines += table.read().splitlines()
    lines += ["", "Files: " + ", ".join(f"[{os.path.basename(p)}]({os.path.relpath(p, out_dir)})"
                                        for p in table_paths), ""]
    lines += ["## Cycle landmarks (summary.tsv)", "",
              "As the drivers print them (isopack_analysis/landmarks.py), from the summary rows that compute packing "
              "wrote, not recomputed:", "", "```"] + landmark_lines(analysis) + ["```", ""]
    lines += ["## Energy balance of the cycle (eq. 14)", "",
              "Δw̃_ext = (π/6)∫ΔΦ_irr dP/(ẼΦ²) must cover the change of elastic energy Δw̃_el and of the "
              "potential energy of the imposed pressure Δw̃_pot = (π/6)(P0/Ẽ)(1/Φ_end − 1/Φ_start); the rest "
              "was dissipated (trapezoids over the visited pressures: coarse).", ""]
    if energy_rows:
        lines += ["| series | samples | Δw̃_ext | Δw̃_el | Δw̃_pot | dissipated | ΔΦ over the cycle |",
                  "|---|---|---|---|---|---|---|"]
        for series, count, values in energy_rows:
            lines.append(f"| {series} | {count} | {_pm(values['dw_ext'])} | {_pm(values['dw_elastic'])} | "
                         f"{_pm(values['dw_potential'])} | {_pm(values['dissipated'])} | "
                         f"{_pm(values['dphi_cycle'])} |")
    else:
        lines.append("No complete cycle (back to the initial pressure) in these runs.")
    lines += [""] + moduli_section(analysis)
    lines += ["", "## Checks", "", "| check | min | max |", "|---|---|---|"]
    for name, (low, high) in checks.items():
        lines.append(f"| {name} | {low:.6g} | {high:.6g} |")
    lines += [""] + list(paths_section)
    lines += ["", "## Figures", ""]
    for stem, paths in figure_paths.items():
        png = [p for p in paths if p.endswith(".png")][0]
        pdf = [p for p in paths if p.endswith(".pdf")]
        link = f" ([PDF]({os.path.relpath(pdf[0], out_dir)}))" if pdf else ""
        lines += [f"### {stem}", "", CAPTIONS.get(stem, "") + link, "",
                  f"![{stem}]({os.path.relpath(png, out_dir)})", ""]
    return _write(out_dir, lines)
