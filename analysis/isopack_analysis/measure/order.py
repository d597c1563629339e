# SPDX-License-Identifier: GPL-2.0-only
"""Crystalline order of a state: Steinhardt bond-orientational order (Steinhardt, Nelson & Ronchetti,
PRB 28, 784, 1983) and the ten Wolde criterion for crystal-like grains (ten Wolde, Ruiz-Montero &
Frenkel, J. Chem. Phys. 104, 9932, 1996), on the 12 nearest neighbours of each grain.

Why: paper I finds that a frictionless random packing can only be densified beyond its assembled
state by producing crystalline order; a densification under load (series A0) is either such ordering
or a random rearrangement, and these numbers tell which (doc/validation.md, "A0").

    isopack-analysis order RUN_DIR_OR_DATASET [STATE...]
"""

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import sph_harm


NEIGHBOURS = 12          # nearest neighbours per grain (a cut-off radius makes q_l depend on it)
BOND_THRESHOLD = 0.7     # ten Wolde: a bond is crystal-like when d6(i, j) > 0.7 ...
CRYSTAL_BONDS = 7        # ... and a grain is crystal-like with at least 7 such bonds


def nearest_neighbours(grains, count=NEIGHBOURS):
    """Indices (n, count) of each grain's nearest neighbours and the minimum-image bond vectors."""
    tree = cKDTree(grains.positions, boxsize=grains.box)
    _, index = tree.query(grains.positions, k=count + 1)
    neighbours = index[:, 1:]
    bonds = grains.minimum_image(grains.positions[neighbours] - grains.positions[:, None, :])
    return neighbours, bonds


def bond_harmonics(bonds, degree):
    """Y_lm of every bond direction, shape (n, count, 2l+1), m = -l..l."""
    distance = np.linalg.norm(bonds, axis=-1)
    polar = np.arccos(np.clip(bonds[..., 2] / distance, -1.0, 1.0))
    azimuth = np.arctan2(bonds[..., 1], bonds[..., 0])
    orders = np.arange(-degree, degree + 1)
    return sph_harm(orders, degree, azimuth[..., None], polar[..., None])


def rotational_invariant(harmonics, degree):
    """q_l = sqrt(4π/(2l+1) Σ_m |q_lm|²) of averaged harmonics (last axis m)."""
    return np.sqrt(4.0 * np.pi / (2 * degree + 1) * np.sum(np.abs(harmonics) ** 2, axis=-1))


def crystal_like(local_harmonics, neighbours):
    """ten Wolde's test: number of crystal-like bonds per grain and the crystal-like mask."""
    unit = local_harmonics / np.linalg.norm(local_harmonics, axis=1, keepdims=True)
    overlap = np.real(np.einsum("im,ikm->ik", unit, np.conj(unit[neighbours])))
    bonds = np.sum(overlap > BOND_THRESHOLD, axis=1)
    return bonds, bonds >= CRYSTAL_BONDS


def largest_cluster(mask, neighbours):
    """Size of the largest set of crystal-like grains joined by neighbour bonds."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    rows = np.repeat(np.arange(len(mask)), neighbours.shape[1])
    cols = neighbours.ravel()
    keep = mask[rows] & mask[cols]
    graph = coo_matrix((np.ones(keep.sum()), (rows[keep], cols[keep])), shape=(len(mask), len(mask)))
    _, labels = connected_components(graph, directed=False)
    sizes = np.bincount(labels[mask]) if mask.any() else np.zeros(1, int)
    return int(sizes.max())


def order_parameters(grains):
    """Mean local q4, q6, global Q4, Q6 over all bonds, crystal-like fraction and largest cluster."""
    neighbours, bonds = nearest_neighbours(grains)
    result = {}
    for degree in (4, 6):
        harmonics = bond_harmonics(bonds, degree)
        local = harmonics.mean(axis=1)
        result[f"q{degree}"] = float(rotational_invariant(local, degree).mean())
        result[f"Q{degree}"] = float(rotational_invariant(harmonics.reshape(-1, 2 * degree + 1).mean(axis=0),
                                                          degree))
        if degree == 6:
            bond_counts, mask = crystal_like(local, neighbours)
    result["crystal_fraction"] = float(mask.mean())
    result["crystal_bonds"] = float(bond_counts.mean())
    result["largest_crystal"] = largest_cluster(mask, neighbours)
    return result
