# SPDX-License-Identifier: GPL-2.0-only
"""Pair geometry with periodic boundaries: neighbour pairs, g(r), gap-dependent coordination z(h)."""
import numpy as np
from scipy.spatial import cKDTree


def neighbour_pairs(grains, cutoff):
    """Pairs (i < j) with centre distance below `cutoff`, their minimum-image vectors r = x_i - x_j
    and distances. cKDTree with boxsize does the periodic search; needs cutoff < L/2."""
    if cutoff >= 0.5 * float(np.min(grains.box)):
        raise ValueError(f"cutoff {cutoff:g} must be below half the smallest box side {np.min(grains.box):g}")
    tree = cKDTree(grains.positions, boxsize=grains.box)
    pairs = tree.query_pairs(cutoff, output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros(0, int), np.zeros(0, int), np.zeros((0, 3)), np.zeros(0)
    i, j = pairs[:, 0], pairs[:, 1]
    r = grains.minimum_image(grains.positions[i] - grains.positions[j])
    return i, j, r, np.linalg.norm(r, axis=1)


def pair_gaps(grains, max_gap):
    """Gaps d - R_i - R_j (negative for overlaps) of all pairs whose gap is below max_gap."""
    cutoff = 2.0 * float(np.max(grains.radii)) + max_gap
    i, j, _, distance = neighbour_pairs(grains, cutoff)
    gap = distance - grains.radii[i] - grains.radii[j]
    keep = gap < max_gap
    return i[keep], j[keep], gap[keep]


def pair_correlation(grains, r_max, bins=200):
    """g(r) on `bins` shells up to r_max: pair counts over the ideal-gas count at the same density."""
    _, _, _, distance = neighbour_pairs(grains, r_max)
    edges = np.linspace(0.0, r_max, bins + 1)
    counts, _ = np.histogram(distance, bins=edges)
    density = grains.count / grains.volume
    shell = 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3)
    ideal = 0.5 * grains.count * density * shell
    return 0.5 * (edges[1:] + edges[:-1]), counts / ideal, edges


def gap_coordination(gaps, grain_count, h_values, tolerance=0.0):
    """z(h): mean number of neighbours per grain whose gap is below h (gaps within `tolerance`
    above h count, for grains placed in contact to round-off by the rattler pushing)."""
    ordered = np.sort(gaps)
    below = np.searchsorted(ordered, np.asarray(h_values, float) + tolerance, side="left")
    return 2.0 * below / grain_count


def rescaled_gap(h, phi, phi0, diameter):
    """h* = (Phi/Phi0)^(1/3) (a + h) - a (paper II, Figs. 8-9)."""
    return (phi / phi0) ** (1.0 / 3.0) * (diameter + np.asarray(h)) - diameter
