"""report.md: one page per run linking the figures and tables, with the checks and the cycle balance."""
import os

from .figures import CAPTIONS


def _pm(pair, digits=3):
    mean, std = pair
    return f"{mean:.{digits}e} ± {std:.{digits}e}"


def write_report(analysis, out_dir, figure_paths, table_paths, checks, energy_rows, run_dirs):
    path = os.path.join(out_dir, "report.md")
    lines = ["# IsoPack analysis report", "",
             "Runs: " + ", ".join(f"`{r}`" for r in run_dirs) + f"; {len(analysis.states)} states, series "
             + ", ".join(analysis.series_names()) + ".",
             "Every quantity below is recomputed from the grain and contact dumps (doc/analysis.md); "
             "summary.tsv is only read for the pressure, the material and the bookkeeping.", "",
             "## Table I: initial states", ""]
    with open(os.path.join(out_dir, "table1.md")) as table:
        lines += table.read().splitlines()
    lines += ["", "Files: " + ", ".join(f"[{os.path.basename(p)}]({os.path.relpath(p, out_dir)})"
                                        for p in table_paths), ""]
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
    lines += ["", "## Checks", "", "| check | min | max |", "|---|---|---|"]
    for name, (low, high) in checks.items():
        lines.append(f"| {name} | {low:.6g} | {high:.6g} |")
    lines += ["", "## Figures", ""]
    for stem, paths in figure_paths.items():
        png = [p for p in paths if p.endswith(".png")][0]
        pdf = [p for p in paths if p.endswith(".pdf")]
        link = f" ([PDF]({os.path.relpath(pdf[0], out_dir)}))" if pdf else ""
        lines += [f"### {stem}", "", CAPTIONS.get(stem, "") + link, "",
                  f"![{stem}]({os.path.relpath(png, out_dir)})", ""]
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")
    return path
