# SPDX-License-Identifier: GPL-2.0-only
"""Paper II's figures (PNG and PDF), in its layout: log pressure axis, kappa^-1 on top, Table I
values as reference markers."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt    # noqa: E402
import numpy as np                 # noqa: E402

from ..measure import curves       # noqa: E402
from ..reference import TABLE_I     # noqa: E402
from ..measure.structure import rescaled_gap    # noqa: E402

STYLE = {"A": ("tab:red", "x"), "B": ("tab:blue", "*"), "C": ("black", "s"), "D": ("tab:green", "s"),
         "A0": ("tab:red", "o")}
OTHER_COLOURS = ["tab:purple", "tab:orange", "tab:brown", "tab:cyan", "tab:olive", "tab:pink"]
FORMATS = ("png", "pdf")
FORCE_BINS = np.linspace(0.0, 5.0, 26)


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


def save(fig, out_dir, stem):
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


def _stacked(count):
    return plt.subplots(count, 1, figsize=(6.4, 3.6 * count), squeeze=False)


def _save_stacked(fig, axes, out_dir, stem, title):
    for ax in axes[:, 0]:
        ax.legend(fontsize=7)
    axes[0, 0].set_title(title, fontsize=9)
    return save(fig, out_dir, stem)


def _cycle_figure(analysis, out_dir, stem, panels, title, yscale="linear"):
    fig, axes = _stacked(len(panels))
    for ax, (name, ylabel, scale) in zip(axes[:, 0], panels):
        for series in analysis.series_names():
            plot_cycle(ax, analysis, series, name, scale)
        paper_markers(ax, analysis, name, scale)
        pressure_axis(ax, analysis)
        if any((np.asarray(line.get_ydata(), float) > 0).any() for line in ax.lines):    # a dataset may lack them
            ax.set_yscale(yscale)
        ax.set_ylabel(ylabel)
    return _save_stacked(fig, axes, out_dir, stem, title)


def fig01_phi(analysis, out_dir):
    return _cycle_figure(analysis, out_dir, "fig01_phi", [("phi", r"$\Phi$", 1.0)],
                         "Fig. 1: solid fraction along the cycle")


def fig02_zstar_x0(analysis, out_dir):
    return _cycle_figure(analysis, out_dir, "fig02_zstar_x0",
                         [("zstar", r"$z^*$", 1.0), ("x0", r"$x_0$ (%)", 100.0)],
                         "Fig. 2: backbone coordination number (a) and rattler fraction (b)")


def _one_panel(analysis, out_dir, stem, title, ylabel, draw, pressure=True, height=4.0):
    """A figure of one panel: draw(ax) plots, then the pressure axes (unless pressure is False), the
    y label, the title and the legend."""
    fig, ax = plt.subplots(figsize=(6.4, height))
    draw(ax)
    if pressure:
        pressure_axis(ax, analysis)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    return save(fig, out_dir, stem)


def fig03_cycles_A(analysis, out_dir):
    def draw(ax):
        chosen = [s for s in analysis.series_names() if s.startswith("A")] or analysis.series_names()
        for series in chosen:
            plot_cycle(ax, analysis, series, "zstar")
    return _one_panel(analysis, out_dir, "fig03_cycles_A", "Fig. 3: z* in cycles of A, A0 and shorter A cycles",
                      r"$z^*$", draw)


def fig04_Z2_M1_M2(analysis, out_dir):
    return _cycle_figure(analysis, out_dir, "fig04_Z2_M1_M2",
                         [("M2", r"$M_2$", 1.0), ("M1", r"$M_1$", 1.0), ("Z2", r"$Z(2)$", 1.0)],
                         "Fig. 4: (top to bottom) M2, M1, Z(2)")


def fig05_force_distribution(analysis, out_dir):
    names = analysis.series_names()
    fig, axes = plt.subplots(len(names), 1, figsize=(6.0, 3.2 * len(names)), squeeze=False)
    centres = 0.5 * (FORCE_BINS[1:] + FORCE_BINS[:-1])
    for ax, series in zip(axes[:, 0], names):
        for pressure in curves.loading_pressures(analysis, series):
            forces = curves.pooled_forces(analysis, series, pressure)
            if len(forces) == 0:
                continue
            density, _ = np.histogram(forces, bins=FORCE_BINS)
            ax.plot(centres, density / (len(forces) * np.diff(FORCE_BINS)), marker=".",
                    label=f"P = {pressure / 1e3:g} kPa")
        ax.set_yscale("log")
        ax.set_xlabel(r"$f = N/\langle N\rangle$")
        ax.set_ylabel(f"P(f), series {series}")
        ax.legend(fontsize=7)
    axes[0, 0].set_title("Fig. 5: normal force distributions at growing P", fontsize=9)
    return save(fig, out_dir, "fig05_force_distribution")


def fig06_dphi_irr(analysis, out_dir):
    def draw(ax):
        for series in analysis.series_names():
            p, mean, std = curves.compaction_curve(analysis, series)
            if len(p):
                colour, marker = style(analysis, series)
                ax.errorbar(p, mean, yerr=std, color=colour, marker=marker, capsize=2, label=series)
        ax.axhline(0.0, color="grey", linewidth=0.5)
    return _one_panel(analysis, out_dir, "fig06_dphi_irr", "Fig. 6: irreversible change of solid fraction",
                      r"$\Delta\Phi_{irr}$ = $\Phi$(down) $-$ $\Phi$(up)", draw)


def fig07_pair_correlation(analysis, out_dir):
    names = analysis.series_names()
    fig, axes = plt.subplots(2, len(names), figsize=(5.2 * len(names), 7.0), squeeze=False)
    for column, series in enumerate(names):
        for pressure in curves.loading_pressures(analysis, series):
            profile = curves.mean_profile(analysis, series, pressure, "pair_g")
            r = _first_state(analysis, series).pair_r[:len(profile[0])]
            label = f"{pressure / 1e3:g} kPa"
            axes[0, column].plot(r, profile[0], linewidth=0.8, label=label)
            axes[1, column].plot(r * (profile[1] / profile[2]) ** (1.0 / 3.0), profile[0], linewidth=0.8,
                                 label=label)
        for row in range(2):
            # the contact peak (height ~ 1/bin width) is clipped to show the shells beyond it
            axes[row, column].set_xlim(0.9, None)
            axes[row, column].set_ylim(0.0, 5.0)
        axes[0, column].set_xlabel("r / a")
        axes[1, column].set_xlabel(r"$r^*/a = (r/a)(\Phi/\Phi_0)^{1/3}$")
        for row in range(2):
            axes[row, column].set_ylabel(f"g, series {series}")
            axes[row, column].legend(fontsize=7)
    axes[0, 0].set_title("Fig. 7: g(r) raw (a) and rescaled (b); contact peak clipped", fontsize=9)
    return save(fig, out_dir, "fig07_pair_correlation")


def _first_state(analysis, series):
    return analysis.samples_of(series)[0]["up"][0]


def _gap_figure(analysis, out_dir, stem, attribute, label, title):
    names = analysis.series_names()
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 4.0), squeeze=False)
    h = analysis.gap_grid
    for ax, series in zip(axes[0], names):
        for pressure in curves.loading_pressures(analysis, series):
            z, phi, phi0 = curves.mean_profile(analysis, series, pressure, attribute)
            ax.plot(rescaled_gap(h, phi, phi0, 1.0), z, label=f"{pressure / 1e3:g} kPa")
        ax.set_xlabel(r"$h^*/a = (\Phi/\Phi_0)^{1/3}(1 + h/a) - 1$")
        ax.set_ylabel(f"{label}, series {series}")
        ax.set_xlim(0.0, h[-1])
        ax.legend(fontsize=7)
    axes[0, 0].set_title(title, fontsize=9)
    return save(fig, out_dir, stem)


def fig08_z_one(analysis, out_dir):
    return _gap_figure(analysis, out_dir, "fig08_z_one", "z_one", r"$z_I(h)$",
                       "Fig. 8: gap-dependent coordination z_I, equilibrated positions")


def fig09_z_two(analysis, out_dir):
    return _gap_figure(analysis, out_dir, "fig09_z_two", "z_two", r"$z_{II}(h)$",
                       "Fig. 9: z_II, rattlers pushed against the backbone")


def prediction_figure(analysis, out_dir, stem, title, ylabel, draw_series, pressure=True):
    """Figs. 10-13: per series, measured points and a dotted/dashed prediction (draw_series does both)."""
    def draw(ax):
        for series in analysis.series_names():
            draw_series(ax, series, *style(analysis, series))
    return _one_panel(analysis, out_dir, stem, title, ylabel, draw, pressure, height=4.2)


def measured(ax, x, mean, std, colour, marker, label, **style_options):
    ax.errorbar(x, mean, yerr=std, color=colour, marker=marker, linestyle="none", capsize=2, label=label,
                **style_options)


def fig10_z_prediction(analysis, out_dir):
    def draw(ax, series, colour, marker):
        for name, pushed, face in (("z", False, colour), ("zII0", True, "none")):
            label = f"{series} {'z' if name == 'z' else 'z_II(0)'}"
            p, mean, std = curves.curve(analysis, series, "up", curves.metric(name))
            measured(ax, p, mean, std, colour, marker, f"{label} measured", markerfacecolor=face)
            prediction = curves.shrinking_prediction(analysis, series, pushed)
            ax.plot(prediction["P"], prediction["z"], color=colour, linestyle=":" if pushed else "--",
                    label=f"{label} predicted")
    return prediction_figure(analysis, out_dir, "fig10_z_prediction",
                             "Fig. 10: z and z_II(0) on loading vs homogeneous shrinking", "z", draw)


def fig11_phi_prediction(analysis, out_dir):
    def draw(ax, series, colour, marker):
        p, mean, std = curves.curve(analysis, series, "up", curves.metric("phi"))
        measured(ax, p, mean, std, colour, marker, f"{series} measured")
        prediction = curves.shrinking_prediction(analysis, series)
        ax.plot(prediction["P_pred"], prediction["phi"], color=colour, linestyle=":", label=f"{series} predicted")
    return prediction_figure(analysis, out_dir, "fig11_phi_prediction",
                             "Fig. 11: Phi on loading vs homogeneous shrinking", r"$\Phi$", draw)


def fig12_z_phi_unloading(analysis, out_dir):
    def draw(ax, series, colour, marker):
        phi = curves.curve(analysis, series, "down", curves.metric("phi"))
        z = curves.curve(analysis, series, "down", curves.metric("z"))
        measured(ax, phi[1], z[1], z[2], colour, marker, f"{series} measured", xerr=phi[2])
        prediction = curves.expansion_prediction(analysis, series)
        ax.plot(prediction["phi"], prediction["z"], color=colour, linestyle=":", label=f"{series} predicted")
        ax.set_xlabel(r"$\Phi$")
    return prediction_figure(analysis, out_dir, "fig12_z_phi_unloading",
                             "Fig. 12: z vs Phi on unloading vs homogeneous expansion", "z", draw, pressure=False)


def fig13_z_pressure_unloading(analysis, out_dir):
    def draw(ax, series, colour, marker):
        p, mean, std = curves.curve(analysis, series, "down", curves.metric("z"))
        measured(ax, p, mean, std, colour, marker, f"{series} measured")
        prediction = curves.expansion_prediction(analysis, series)
        positive = prediction["P_pred"] > 0
        ax.plot(prediction["P_pred"][positive], prediction["z"][positive], color=colour, linestyle=":",
                label=f"{series} predicted")
    return prediction_figure(analysis, out_dir, "fig13_z_pressure_unloading",
                             "Fig. 13: z vs P on unloading vs homogeneous expansion", "z", draw)


def fig14_moduli_pressure(analysis, out_dir):
    return _cycle_figure(analysis, out_dir, "fig14_moduli_pressure",
                         [("B", "B (MPa)", 1e-6), ("G", "G (MPa)", 1e-6)],
                         "Paper III: bulk (a) and shear (b) moduli of the stiffness matrix", yscale="log")


def _state_figure(analysis, out_dir, stem, panels, xlabel, title):
    """Every state as a point, per series, loading filled and unloading hollow: panels of (x getter,
    y getter, y label)."""
    fig, axes = _stacked(len(panels))
    for ax, (x_of, y_of, ylabel) in zip(axes[:, 0], panels):
        for series in analysis.series_names():
            colour, marker = style(analysis, series)
            for branch, face in (("up", colour), ("down", "none")):
                states = [s for sample in analysis.samples_of(series) for s in sample[branch]]
                if states:
                    ax.plot([x_of(s) for s in states], [y_of(s) for s in states], linestyle="none",
                            marker=marker, color=colour, markerfacecolor=face, label=f"{series} {branch}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    return _save_stacked(fig, axes, out_dir, stem, title)


def fig15_voigt_ratios(analysis, out_dir):
    ratio = lambda name: (lambda s: s.value(name) / s.value(name + "V"))
    return _state_figure(analysis, out_dir, "fig15_voigt_ratios",
                         [(curves.metric("zstar"), ratio("B"), r"$B/B_V$"),
                          (curves.metric("zstar"), ratio("G"), r"$G/G_V$")], r"$z^*$",
                         "Paper III: moduli over their Voigt (affine) estimates")


def fig16_shear_indeterminacy(analysis, out_dir):
    return _state_figure(analysis, out_dir, "fig16_shear_indeterminacy",
                         [(curves.metric("indeterminacy"), curves.metric("G_reduced"),
                           r"$G a / \langle K_N \rangle$")], "degree of force indeterminacy per grain",
                         "Paper III: shear modulus against the degree of force indeterminacy")


FIGURES = {f.__name__: f for f in (fig01_phi, fig02_zstar_x0, fig03_cycles_A, fig04_Z2_M1_M2,
                                   fig05_force_distribution, fig06_dphi_irr, fig07_pair_correlation,
                                   fig08_z_one, fig09_z_two, fig10_z_prediction, fig11_phi_prediction,
                                   fig12_z_phi_unloading, fig13_z_pressure_unloading, fig14_moduli_pressure,
                                   fig15_voigt_ratios, fig16_shear_indeterminacy)}

CAPTIONS = {
    "fig01_phi": "Solid fraction Phi against P (kappa^-1 on top), loading (filled, solid) and unloading "
                 "(hollow, dotted); stars: Table I.",
    "fig02_zstar_x0": "Backbone coordination number z* and rattler fraction x0 along the cycle.",
    "fig03_cycles_A": "z* along the cycles of series A, A0 and shorter A cycles (series named A...).",
    "fig04_Z2_M1_M2": "Force-distribution width Z(2) and friction mobilisation M1, M2 along the cycle.",
    "fig05_force_distribution": "Normal force distributions P(f), f = N/<N>, at the loading pressures.",
    "fig06_dphi_irr": "Delta Phi_irr(P) = Phi(down) - Phi(up) at equal P.",
    "fig07_pair_correlation": "g(r) at the loading pressures, against r/a and against r* = r (Phi/Phi0)^(1/3).",
    "fig08_z_one": "z_I(h) against the rescaled gap h*, equilibrated positions.",
    "fig09_z_two": "z_II(h) against h*, every rattler pushed against the backbone (three contacts).",
    "fig10_z_prediction": "Measured z and z_II(0) on loading, and their homogeneous-shrinking predictions.",
    "fig11_phi_prediction": "Measured Phi(P) on loading, and Phi against the pressure predicted by shrinking "
                            "the loosest state with the Hertz law.",
    "fig12_z_phi_unloading": "z against Phi on unloading, and the homogeneous-expansion prediction from the "
                             "top state.",
    "fig13_z_pressure_unloading": "z against P on unloading, and the expansion prediction (z, P).",
    "fig14_moduli_pressure": "Bulk and shear moduli B, G of the contact network's stiffness matrix against P "
                             "(doc/moduli.md).",
    "fig15_voigt_ratios": "B/B_V and G/G_V, moduli over their Voigt (affine) estimates, against z*; every "
                          "state, loading filled, unloading hollow.",
    "fig16_shear_indeterminacy": "G a/<K_N> against the degree of force indeterminacy per grain "
                                 "(3 N_c - 6 N_g + zero modes of the load-bearing network, over n).",
}
