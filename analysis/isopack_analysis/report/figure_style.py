# SPDX-License-Identifier: GPL-2.0-only
"""What paper II's figures and the stress paths' share: colours and markers per series, the pressure axis
with kappa^-1 on top, the cycle's curves and Table I's markers, stacked panels, and saving with fixed
margins as PNG and PDF."""
import argparse
import os

import matplotlib.pyplot as plt
import numpy as np

from ..measure import curves
from ..reference import TABLE_I

STYLE = {"A": ("tab:red", "x"), "B": ("tab:blue", "*"), "C": ("black", "s"), "D": ("tab:green", "s"),
         "A0": ("tab:red", "o")}
OTHER_COLOURS = ["tab:purple", "tab:orange", "tab:brown", "tab:cyan", "tab:olive", "tab:pink"]
FORMATS = ("png", "pdf")
# figure widths in inches by name: a journal's column and page (APS: 8.6 cm and 17.8 cm), or as drawn
WIDTHS = {"column": 3.375, "page": 7.0, "drawn": None}


def style(analysis, series):
    if series in STYLE:
        return STYLE[series]
    others = [s for s in analysis.series_names() if s not in STYLE]
    return OTHER_COLOURS[others.index(series) % len(OTHER_COLOURS)], "d"


def pressure_axis(ax, analysis):
    """Log P axis, with the kappa^-1 = (P/E~)^(2/3) axis on top (eq. 6)."""
    modulus = analysis.material.plane_modulus
    ax.set_xscale("log")
    ax.set_xlabel("P (Pa)")
    top = ax.secondary_xaxis("top", functions=(lambda p: (np.clip(p, 1e-30, None) / modulus) ** (2.0 / 3.0),
                                               lambda k: modulus * np.clip(k, 1e-30, None) ** 1.5))
    top.set_xlabel(r"$\kappa^{-1}$")
    return top


def plot_cycle(ax, analysis, series, name, scale=1.0, label_suffix=""):
    colour, marker = style(analysis, series)
    for branch, line, face in (("up", "-", colour), ("down", ":", "none")):
        p, mean, std = curves.curve(analysis, series, branch, curves.metric(name))
        if len(p) == 0:
            continue
        ax.errorbar(p, mean * scale, yerr=std * scale, color=colour, marker=marker, markerfacecolor=face,
                    linestyle=line, capsize=2, label=f"{series} {branch}{label_suffix}")


def paper_markers(ax, analysis, name, scale=1.0):
    """Table I values at the initial pressure of each analysed series the paper has."""
    labelled = False
    for series in analysis.series_names():
        if series not in TABLE_I or name not in TABLE_I[series]:
            continue
        value, spread = TABLE_I[series][name]
        colour, _ = style(analysis, series)
        ax.errorbar([TABLE_I[series]["P"]], [value * scale], yerr=None if spread is None else [spread * scale],
                    marker="*", markersize=13, markerfacecolor="none", markeredgecolor=colour, color=colour,
                    linestyle="none", label=None if labelled else "paper, Table I")
        labelled = True


def figure_width(text):
    """A --width argument: a name of WIDTHS or a width in inches; None keeps each figure as drawn."""
    if text in WIDTHS:
        return WIDTHS[text]
    try:
        width = float(text)
    except ValueError:
        width = -1.0
    if not 1.0 <= width <= 20.0:
        raise ValueError(f"--width expects {', '.join(WIDTHS)} or a width in inches from 1 to 20, got '{text}'")
    return width


def width_argument(text):
    """figure_width as an argparse type, for the --width of report and path-report."""
    try:
        return figure_width(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


WIDTH_HELP = "figure width: column (3.375 in, a journal's column), page (7 in), or inches (default: as drawn)"


def save(fig, out_dir, stem, width=None):
    """Writes `fig` as out_dir/stem.png and .pdf with fixed margins, `width` inches wide (its height and
    its text as drawn, so that the labels stay legible in a journal's column), closes it; returns the paths."""
    if width:
        fig.set_size_inches(width, fig.get_size_inches()[1])
    # fixed margins: tight or constrained layout redo every log-axis tick several times (slow)
    width, height = fig.get_size_inches()
    fig.subplots_adjust(left=0.9 / width, right=1.0 - 0.25 / width, top=1.0 - 0.95 / height,
                        bottom=0.6 / height, hspace=0.75, wspace=0.3)
    paths = []
    for extension in FORMATS:
        path = os.path.join(out_dir, f"{stem}.{extension}")
        fig.savefig(path, dpi=100)
        paths.append(path)
    plt.close(fig)
    return paths


def stacked(count):
    return plt.subplots(count, 1, figsize=(6.4, 3.6 * count), squeeze=False)


def finish_stacked(fig, axes, title):
    for ax in axes[:, 0]:
        ax.legend(fontsize=7)
    axes[0, 0].set_title(title, fontsize=9)
    return fig


def measured(ax, x, mean, std, colour, marker, label, **style_options):
    ax.errorbar(x, mean, yerr=std, color=colour, marker=marker, linestyle="none", capsize=2, label=label,
                **style_options)
