# SPDX-License-Identifier: GPL-2.0-only
"""Paper II's figures in its layout: log pressure axis, kappa^-1 on top, Table I values as reference
markers. Each figNN(analysis) returns its matplotlib figure (for a notebook); save_figures writes them
as PNG and PDF."""
import matplotlib.pyplot as plt
import numpy as np

from ..measure import curves
from ..measure.structure import rescaled_gap
from .figure_style import (finish_stacked, measured, paper_markers, plot_cycle, pressure_axis, save,
                           stacked, style)

FORCE_BINS = np.linspace(0.0, 5.0, 26)


def _cycle_figure(analysis, panels, title, yscale="linear"):
    fig, axes = stacked(len(panels))
    for ax, (name, ylabel, scale) in zip(axes[:, 0], panels):
        for series in analysis.series_names():
            plot_cycle(ax, analysis, series, name, scale)
        paper_markers(ax, analysis, name, scale)
        pressure_axis(ax, analysis)
        if any((np.asarray(line.get_ydata(), float) > 0).any() for line in ax.lines):    # a dataset may lack them
            ax.set_yscale(yscale)
        ax.set_ylabel(ylabel)
    return finish_stacked(fig, axes, title)


def fig01_phi(analysis):
    return _cycle_figure(analysis, [("phi", r"$\Phi$", 1.0)],
                         "Fig. 1: solid fraction along the cycle")


def fig02_zstar_x0(analysis):
    return _cycle_figure(analysis, [("zstar", r"$z^*$", 1.0), ("x0", r"$x_0$ (%)", 100.0)],
                         "Fig. 2: backbone coordination number (a) and rattler fraction (b)")


def _one_panel(analysis, title, ylabel, draw, pressure=True, height=4.0):
    """A figure of one panel: draw(ax) plots, then the pressure axes (unless pressure is False), the
    y label, the title and the legend."""
    fig, ax = plt.subplots(figsize=(6.4, height))
    draw(ax)
    if pressure:
        pressure_axis(ax, analysis)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    return fig


def fig03_cycles_A(analysis):
    def draw(ax):
        chosen = [s for s in analysis.series_names() if s.startswith("A")] or analysis.series_names()
        for series in chosen:
            plot_cycle(ax, analysis, series, "zstar")
    return _one_panel(analysis, "Fig. 3: z* in cycles of A, A0 and shorter A cycles",
                      r"$z^*$", draw)


def fig04_Z2_M1_M2(analysis):
    return _cycle_figure(analysis, [("M2", r"$M_2$", 1.0), ("M1", r"$M_1$", 1.0), ("Z2", r"$Z(2)$", 1.0)],
                         "Fig. 4: (top to bottom) M2, M1, Z(2)")


def fig05_force_distribution(analysis):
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
    return fig


def fig06_dphi_irr(analysis):
    def draw(ax):
        for series in analysis.series_names():
            p, mean, std = curves.compaction_curve(analysis, series)
            if len(p):
                colour, marker = style(analysis, series)
                ax.errorbar(p, mean, yerr=std, color=colour, marker=marker, capsize=2, label=series)
        ax.axhline(0.0, color="grey", linewidth=0.5)
    return _one_panel(analysis, "Fig. 6: irreversible change of solid fraction",
                      r"$\Delta\Phi_{irr}$ = $\Phi$(down) $-$ $\Phi$(up)", draw)


def fig07_pair_correlation(analysis):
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
    return fig


def _first_state(analysis, series):
    return analysis.samples_of(series)[0]["up"][0]


def _gap_figure(analysis, attribute, label, title):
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
    return fig


def fig08_z_one(analysis):
    return _gap_figure(analysis, "z_one", r"$z_I(h)$",
                       "Fig. 8: gap-dependent coordination z_I, equilibrated positions")


def fig09_z_two(analysis):
    return _gap_figure(analysis, "z_two", r"$z_{II}(h)$",
                       "Fig. 9: z_II, rattlers pushed against the backbone")


def prediction_figure(analysis, title, ylabel, draw_series, pressure=True):
    """Figs. 10-13: per series, measured points and a dotted/dashed prediction (draw_series does both)."""
    def draw(ax):
        for series in analysis.series_names():
            draw_series(ax, series, *style(analysis, series))
    return _one_panel(analysis, title, ylabel, draw, pressure, height=4.2)


def fig10_z_prediction(analysis):
    def draw(ax, series, colour, marker):
        for name, pushed, face in (("z", False, colour), ("zII0", True, "none")):
            label = f"{series} {'z' if name == 'z' else 'z_II(0)'}"
            p, mean, std = curves.curve(analysis, series, "up", curves.metric(name))
            measured(ax, p, mean, std, colour, marker, f"{label} measured", markerfacecolor=face)
            prediction = curves.shrinking_prediction(analysis, series, pushed)
            ax.plot(prediction["P"], prediction["z"], color=colour, linestyle=":" if pushed else "--",
                    label=f"{label} predicted")
    return prediction_figure(analysis, "Fig. 10: z and z_II(0) on loading vs homogeneous shrinking", "z", draw)


def fig11_phi_prediction(analysis):
    def draw(ax, series, colour, marker):
        p, mean, std = curves.curve(analysis, series, "up", curves.metric("phi"))
        measured(ax, p, mean, std, colour, marker, f"{series} measured")
        prediction = curves.shrinking_prediction(analysis, series)
        ax.plot(prediction["P_pred"], prediction["phi"], color=colour, linestyle=":", label=f"{series} predicted")
    return prediction_figure(analysis, "Fig. 11: Phi on loading vs homogeneous shrinking", r"$\Phi$", draw)


def fig12_z_phi_unloading(analysis):
    def draw(ax, series, colour, marker):
        phi = curves.curve(analysis, series, "down", curves.metric("phi"))
        z = curves.curve(analysis, series, "down", curves.metric("z"))
        measured(ax, phi[1], z[1], z[2], colour, marker, f"{series} measured", xerr=phi[2])
        prediction = curves.expansion_prediction(analysis, series)
        ax.plot(prediction["phi"], prediction["z"], color=colour, linestyle=":", label=f"{series} predicted")
        ax.set_xlabel(r"$\Phi$")
    return prediction_figure(analysis, "Fig. 12: z vs Phi on unloading vs homogeneous expansion", "z", draw, pressure=False)


def fig13_z_pressure_unloading(analysis):
    def draw(ax, series, colour, marker):
        p, mean, std = curves.curve(analysis, series, "down", curves.metric("z"))
        measured(ax, p, mean, std, colour, marker, f"{series} measured")
        prediction = curves.expansion_prediction(analysis, series)
        positive = prediction["P_pred"] > 0
        ax.plot(prediction["P_pred"][positive], prediction["z"][positive], color=colour, linestyle=":",
                label=f"{series} predicted")
    return prediction_figure(analysis, "Fig. 13: z vs P on unloading vs homogeneous expansion", "z", draw)


def fig14_moduli_pressure(analysis):
    return _cycle_figure(analysis, [("B", "B (MPa)", 1e-6), ("G", "G (MPa)", 1e-6)],
                         "Paper III: bulk (a) and shear (b) moduli of the stiffness matrix", yscale="log")


def _state_figure(analysis, panels, xlabel, title):
    """Every state as a point, per series, loading filled and unloading hollow: panels of (x getter,
    y getter, y label)."""
    fig, axes = stacked(len(panels))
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
    return finish_stacked(fig, axes, title)


def fig15_voigt_ratios(analysis):
    ratio = lambda name: (lambda s: s.value(name) / s.value(name + "V"))
    return _state_figure(analysis, [(curves.metric("zstar"), ratio("B"), r"$B/B_V$"),
                          (curves.metric("zstar"), ratio("G"), r"$G/G_V$")], r"$z^*$",
                         "Paper III: moduli over their Voigt (affine) estimates")


def fig16_shear_indeterminacy(analysis):
    return _state_figure(analysis, [(curves.metric("indeterminacy"), curves.metric("G_reduced"),
                           r"$G a / \langle K_N \rangle$")], "degree of force indeterminacy per grain",
                         "Paper III: shear modulus against the degree of force indeterminacy")


FIGURES = {f.__name__: f for f in (fig01_phi, fig02_zstar_x0, fig03_cycles_A, fig04_Z2_M1_M2,
                                   fig05_force_distribution, fig06_dphi_irr, fig07_pair_correlation,
                                   fig08_z_one, fig09_z_two, fig10_z_prediction, fig11_phi_prediction,
                                   fig12_z_phi_unloading, fig13_z_pressure_unloading, fig14_moduli_pressure,
                                   fig15_voigt_ratios, fig16_shear_indeterminacy)}


def save_figures(analysis, out_dir, names=None, width=None):
    """Makes the figures `names` (all of FIGURES by default) and writes each into out_dir, `width` inches wide
    if given (figure_style.WIDTHS): {name: paths}."""
    return {name: save(FIGURES[name](analysis), out_dir, name, width) for name in (names or FIGURES)}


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
