# SPDX-License-Identifier: GPL-2.0-only
"""Figures of the stress paths (stress_paths.py): one column per series, one row per quantity; each
(series, I) group drawn as its mean over samples at matching control values with a +- sd band, over
the samples' own curves as thin lines. The functions return the figure; save_path_figures saves them as
figures.py does (PNG and PDF)."""
import os

import matplotlib.pyplot as plt
import numpy as np

from ..measure.stress_paths import (average_at_controls, dilatancy, earth_pressure_ratio, groups,
                                    loading_unloading, shear_friction, stress_ratio)
from .figure_style import OTHER_COLOURS, save
from .path_tables import FIGURE_STEMS

TRIAXIAL_PANELS = ((stress_ratio, "$q/p$"), (lambda c: c["strain_v"], r"$\varepsilon_v$"),
                   (lambda c: c["phi"], r"$\Phi$"), (lambda c: c["zstar"], "$z^*$"),
                   (lambda c: c["anisotropy"], "fabric anisotropy"))
SHEAR_PANELS = ((shear_friction, r"$\mu^* = -\sigma_{xy}/\sigma_{yy}$"), (lambda c: c["strain_v"], r"$\varepsilon_v$"),
                (dilatancy, r"$-d\varepsilon_{yy}/d\gamma$"), (lambda c: c["phi"], r"$\Phi$"))


def _series_grid(curves, path, rows):
    """Columns of the series of `path` in the order met; one row per quantity."""
    series = list(dict.fromkeys(key[0] for key in groups(curves, path)))
    fig, axes = plt.subplots(rows, len(series), figsize=(4.2 * len(series), 1.6 + 2.6 * rows), squeeze=False,
                             sharex="col")
    return fig, axes, series


def _draw_group(ax, members, values_of, colour, label, mask_of=None):
    for curve in members:
        keep = np.ones(len(curve), bool) if mask_of is None else mask_of(curve)
        ax.plot(curve["control"][keep], values_of(curve)[keep], color=colour, linewidth=0.6, alpha=0.35)
    controls, mean, spread, _ = average_at_controls(members, values_of, mask_of)
    ax.plot(controls, mean, color=colour, label=label)
    ax.fill_between(controls, mean - spread, mean + spread, color=colour, alpha=0.2, linewidth=0)


def _strain_figure(curves, path, panels, xlabel, title):
    fig, axes, series = _series_grid(curves, path, len(panels))
    for column, name in enumerate(series):
        members_by_inertia = [(key[2], members) for key, members in groups(curves, path).items() if key[0] == name]
        for k, (inertia, members) in enumerate(members_by_inertia):
            label = f"{name}, I = {inertia:.2g} ({len(members)} samples)"
            for row, (values_of, ylabel) in enumerate(panels):
                _draw_group(axes[row, column], members, values_of, OTHER_COLOURS[k % len(OTHER_COLOURS)], label)
                axes[row, column].set_ylabel(ylabel)
        axes[0, column].set_title(f"{title}: {name}", fontsize=9)
        axes[0, column].legend(fontsize=7)
        axes[-1, column].set_xlabel(xlabel)
    return fig


def triaxial_figure(curves):
    """q/p, eps_v, Phi, z*, anisotropy against eps_axial = strain_z."""
    return _strain_figure(curves, "triaxial", TRIAXIAL_PANELS, r"$\varepsilon_{axial} = \varepsilon_{zz}$",
                          "triaxial compression")


def shear_figure(curves):
    """mu*, eps_v, -d eps_yy/d gamma, Phi against gamma = gamma_xy."""
    return _strain_figure(curves, "shear", SHEAR_PANELS, r"$\gamma = \gamma_{xy}$", "simple shear")


def oedometric_figure(curves):
    """K0 against the axial stress (log axis), loading solid, unloading dashed."""
    fig, axes, series = _series_grid(curves, "oedometric", 1)
    for column, name in enumerate(series):
        ax = axes[0, column]
        for k, members in enumerate(m for key, m in groups(curves, "oedometric").items() if key[0] == name):
            colour = OTHER_COLOURS[k % len(OTHER_COLOURS)]
            _draw_group(ax, members, earth_pressure_ratio, colour, f"{name} loading",
                        lambda c: loading_unloading(c)[0])
            _draw_group(ax, members, earth_pressure_ratio, colour, f"{name} unloading",
                        lambda c: loading_unloading(c)[1])
            ax.lines[-1].set_linestyle("--")
        ax.set_xscale("log")
        ax.set_xlabel(r"$\sigma_{axial}$ (Pa)")
        ax.set_ylabel(r"$K_0 = \sigma_{lateral}/\sigma_{axial}$")
        ax.set_title(f"oedometric compression: {name}", fontsize=9)
        ax.legend(fontsize=7)
    return fig


FIGURE_MAKERS = {"triaxial": triaxial_figure, "shear": shear_figure, "oedometric": oedometric_figure}


def save_path_figures(curves, figure_dir, width=None):
    """Every path's figure that the curves have, saved (PNG, PDF) into figure_dir, `width` inches wide
    (None: as drawn): stem -> paths."""
    os.makedirs(figure_dir, exist_ok=True)
    return {FIGURE_STEMS[path]: save(make(curves), figure_dir, FIGURE_STEMS[path], width)
            for path, make in FIGURE_MAKERS.items() if groups(curves, path)}
