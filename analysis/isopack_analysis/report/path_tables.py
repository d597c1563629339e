# SPDX-License-Identifier: GPL-2.0-only
"""The report's section "Stress paths": the tables of the strain-controlled paths' peak and critical
values and of K0 on the oedometric path, from the curves measure.stress_paths makes."""
import os

import numpy as np

from ..measure.stress_paths import (DEFAULT_WINDOW, average_at_controls, earth_pressure_ratio, group_summary, groups,
                                    jaky, loading_unloading, series_friction_angles)
from .formatting import format_average


FIGURE_STEMS = {"triaxial": "paths_triaxial", "shear": "paths_shear", "oedometric": "paths_oedometric"}


def _cell(pair, digits, samples=2):
    """mean ± sd over samples, the mean alone for one sample (as formatting.format_samples prints)."""
    return format_average(pair[0], pair[1] if samples > 1 else None, digits)


def _flag(summary, path):
    if summary["tested"] == 0:
        return "not tested for equilibrium (strain-controlled)"
    return f"{summary['tested']} of {summary['states']} tested"


TABLE_CELLS = (("peak_value", 3), ("peak_strain", 4), ("peak_phi_angle", 1), ("peak_psi", 1), ("critical_value", 3),
               ("critical_phi_angle", 1), ("critical_phi", 4), ("critical_zstar", 2), ("critical_anisotropy", 3),
               ("critical_dilatancy", 3))


def path_table(curves, path, window=DEFAULT_WINDOW):
    """Markdown table of one strain-controlled path's peak and critical values per (series, I)."""
    measure = "q/p" if path == "triaxial" else "μ*"
    strain = "ε_axial" if path == "triaxial" else "γ"
    lines = [f"| series | I | samples | peak {measure} | at {strain} | peak φ (°) | ψ at peak (°) | "
             f"critical {measure} | critical φ (°) | Φ | z* | anisotropy | dilatancy | window of {strain} | "
             "equilibrium |", "|" + "---|" * 15]
    for (series, _, inertia), members in groups(curves, path).items():
        s = group_summary(members, window)
        averaged = [_cell(s[name], digits, s["samples"]) for name, digits in TABLE_CELLS]
        cells = [series, f"{inertia:.3g}", str(s["samples"])] + averaged + [
            f"{s['window'][0]:.3g} – {s['window'][1]:.3g}", _flag(s, path)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def oedometric_table(curves, window=DEFAULT_WINDOW):
    """Markdown table of K0 per series and axial target, loading and unloading, with Jaky's 1 - sin phi."""
    angles = series_friction_angles(curves, window)
    lines = ["| series | σ_axial (Pa) | K0 loading | K0 unloading | samples | Jaky 1 − sin φ_c | Jaky 1 − sin φ_peak | "
             "equilibrated |", "|" + "---|" * 8]
    for (series, _, _), members in groups(curves, "oedometric").items():
        loading = average_at_controls(members, earth_pressure_ratio, lambda c: loading_unloading(c)[0])
        unloading = dict(_by_control(average_at_controls(members, earth_pressure_ratio,
                                                         lambda c: loading_unloading(c)[1])))
        equilibrated = dict(_by_control(average_at_controls(members, _equilibrated)))
        phi = angles.get(series)
        jaky_cells = [f"{jaky(phi[kind]):.3f}" if phi else "no triaxial of this series" for kind in ("critical", "peak")]
        for control, k0, spread, count in zip(*loading):
            down = unloading.get(control)
            cells = [series, f"{control:.4g}", format_average(k0, spread, 3),
                     format_average(*down[:2], 3) if down else "-", str(count)] + jaky_cells
            share = equilibrated[control][0]
            cells.append(f"{share * 100:.0f} %" if np.isfinite(share) else "not tested")
            lines.append("| " + " | ".join(cells) + " |")
    return lines


def _by_control(averages):
    controls, means, spreads, counts = averages
    return [(c, (m, s, n)) for c, m, s, n in zip(controls, means, spreads, counts)]


def _equilibrated(curve):
    return np.where(curve["tested"] == 1, curve["equilibrated"], np.nan).astype(float)


def report_section(curves, window=DEFAULT_WINDOW, figure_paths=None, out_dir=".", checks=()):
    """Markdown lines of the report's section "Stress paths"; [] without curves."""
    if not curves:
        return []
    lines = ["## Stress paths", "",
             f"From paths.tsv (doc/analysis.md, \"Stress paths\"). Mean ± sd over samples; the critical state is the "
             f"mean over the last {window:.2f} of each sample's strain range (the window column: its union over the "
             "samples). Compression positive; μ* = −σ_xy/σ_yy × sign(I); φ from sin φ = (σ_1 − σ_3)/(σ_1 + σ_3) "
             "(triaxial) or tan φ = μ* (shear); ψ > 0 for dilation (sin ψ = −dε_v/dε_axial, tan ψ = −dε_yy/dγ); "
             "dilatancy: dε_v/dε_axial (triaxial), −dε_yy/dγ (shear). Strain-controlled states are not tested "
             "for equilibrium.", ""]
    for path, title in (("triaxial", "Triaxial compression"), ("shear", "Simple shear")):
        if groups(curves, path):
            lines += [f"### {title}", ""] + path_table(curves, path, window) + [""]
    if groups(curves, "oedometric"):
        lines += ["### Oedometric compression", "",
                  "K0 = σ_lateral/σ_axial, σ_lateral = (σ_xx + σ_yy)/2, at each axial target, loading and unloading; "
                  "Jaky's 1 − sin φ with the triaxial critical and peak φ of the same series (reported, not fitted); "
                  "equilibrated: share of the tested states that passed the equilibrium test.", ""]
        lines += oedometric_table(curves, window) + [""]
    for run_dir, check in checks:
        if check is not None:
            lines.append(f"Recomputed from the dumps of `{run_dir}` ({check[2]} states): largest |Δσ|/p "
                         f"{check[0]:.2e}, largest |ΔΦ| {check[1]:.2e}.")
    for stem, paths in (figure_paths or {}).items():
        png = [p for p in paths if p.endswith(".png")][0]
        lines += ["", f"![{stem}]({os.path.relpath(png, out_dir)})"]
    return lines + [""]
