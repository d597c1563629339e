# SPDX-License-Identifier: GPL-2.0-only
"""The stiffness matrix of a contact network (doc/moduli.md; the model in moduli.py's docstring): the
network of an equilibrated state, its contact stiffnesses and compatibility operators, the blocks
K_qq, K_qe, K_ee, and the zero modes removed explicitly (grains that carry no load, clusters that do not
span the cell, each grain's own null space)."""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.csgraph as csgraph


VOIGT = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))
NULL_MODE = 1e-9           # a grain's own stiffness below this (relative to its largest) is a zero mode
WINDING = 1e-6             # a cycle of branch vectors summing to more than this (in a) winds round the cell


@dataclass
class Network:
    """The contacts with h > 0 and N > 0, their grains numbered 0..count-1 (grains without contact are
    not in it)."""
    i: np.ndarray
    j: np.ndarray
    branch: np.ndarray                # r = x_i - x_j, minimum image, (m, 3)
    lever_i: np.ndarray               # l = R - h/2
    lever_j: np.ndarray
    normal_stiffness: np.ndarray      # K_N = (3/2) N / h
    tangential_stiffness: np.ndarray  # K_T = alpha_T K_N
    count: int                        # grains with a contact
    volume: float
    diameter: float                   # mean diameter of all grains

    @property
    def contacts(self):
        return len(self.i)

    @property
    def normal(self):
        return self.branch / np.linalg.norm(self.branch, axis=1)[:, None]

    def subset(self, mask):
        return Network(self.i[mask], self.j[mask], self.branch[mask], self.lever_i[mask], self.lever_j[mask],
                       self.normal_stiffness[mask], self.tangential_stiffness[mask], self.count, self.volume,
                       self.diameter)

    def rotated(self, rotation):
        """The same network turned rigidly (cell, positions and contacts) by the orthogonal `rotation`."""
        return Network(self.i, self.j, self.branch @ rotation.T, self.lever_i, self.lever_j, self.normal_stiffness,
                       self.tangential_stiffness, self.count, self.volume, self.diameter)


def contact_network(grains, contacts, stiffness_ratio):
    loaded = (contacts.overlap > 0) & (contacts.normal_force > 0)
    i, j = contacts.i[loaded], contacts.j[loaded]
    overlap = contacts.overlap[loaded]
    used, index = np.unique(np.concatenate([i, j]), return_inverse=True)
    normal_stiffness = 1.5 * contacts.normal_force[loaded] / overlap
    branch = grains.minimum_image(grains.positions[i] - grains.positions[j])
    return Network(index[:len(i)], index[len(i):], branch, grains.radii[i] - overlap / 2,
                   grains.radii[j] - overlap / 2, normal_stiffness, stiffness_ratio * normal_stiffness,
                   len(used), grains.volume, grains.mean_diameter)


# ---------------------------------------------------------------- the stiffness matrix


def contact_stiffness(network):
    """K = K_N n n + K_T (1 - n n) of every contact, (m, 3, 3)."""
    n = network.normal
    outer = n[:, :, None] * n[:, None, :]
    return (network.tangential_stiffness[:, None, None] * np.eye(3)
            + (network.normal_stiffness - network.tangential_stiffness)[:, None, None] * outer)


def cross_matrix(vectors):
    """[v]x with [v]x a = v x a, (m, 3, 3)."""
    x, y, z = vectors.T
    zero = np.zeros_like(x)
    return np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1), np.stack([-y, x, zero], -1)], 1)


def compatibility(network):
    """delta = G q per contact, G of shape (m, 3, 12) on (u_i, theta_i, u_j, theta_j)."""
    spin = cross_matrix(network.normal)
    identity = np.broadcast_to(np.eye(3), spin.shape)
    return np.concatenate([identity, network.lever_i[:, None, None] * spin, -identity,
                           network.lever_j[:, None, None] * spin], axis=2)


def strain_operator(branch):
    """delta = E eps for the Voigt strain eps (engineering shears): E of shape (m, 3, 6)."""
    operator = np.zeros((len(branch), 3, 6))
    for column, (a, b) in enumerate(VOIGT):
        weight = 1.0 if a == b else 0.5
        operator[:, a, column] += weight * branch[:, b]
        if a != b:
            operator[:, b, column] += weight * branch[:, a]
    return operator


@dataclass
class Blocks:
    """The stiffness matrix of a network on (u, theta) of every grain (6 per grain) and the strains."""
    qq: sparse.csr_matrix     # K_qq
    qe: sparse.csr_matrix     # K_qe, 6 count x 6
    ee: np.ndarray            # K_ee, 6 x 6: the affine energy
    grain_blocks: np.ndarray  # the 6 x 6 diagonal blocks of K_qq, (count, 6, 6)


def stiffness_blocks(network):
    """Sums over the contacts of G^T K G, G^T K E and E^T K E (delta = G q + E eps)."""
    stiffness = contact_stiffness(network)
    g = compatibility(network)
    e = strain_operator(network.branch)
    transposed = np.swapaxes(g, 1, 2)
    qq = transposed @ (stiffness @ g)
    qe = transposed @ (stiffness @ e)
    dofs = np.concatenate([6 * network.i[:, None] + np.arange(6), 6 * network.j[:, None] + np.arange(6)], axis=1)
    size = 6 * network.count
    rows = np.broadcast_to(dofs[:, :, None], qq.shape)
    k_qq = sparse.csr_matrix((qq.ravel(), (rows.ravel(), np.broadcast_to(dofs[:, None, :], qq.shape).ravel())),
                             shape=(size, size))
    rows = np.broadcast_to(dofs[:, :, None], qe.shape)
    k_qe = sparse.csr_matrix((qe.ravel(), (rows.ravel(), np.broadcast_to(np.arange(6), qe.shape).ravel())),
                             shape=(size, 6))
    grain_blocks = np.zeros((network.count, 6, 6))
    np.add.at(grain_blocks, network.i, qq[:, :6, :6])
    np.add.at(grain_blocks, network.j, qq[:, 6:, 6:])
    return Blocks(k_qq, k_qe, np.sum(np.swapaxes(e, 1, 2) @ (stiffness @ e), axis=0), grain_blocks)


# ---------------------------------------------------------------- zero modes, removed explicitly


def load_bearing(network):
    """Contacts that can store energy under a homogeneous strain: those left once grains with a single
    contact have been removed, again and again (such a grain follows its neighbour rigidly), and that
    belong to a cluster spanning the periodic cell (a finite cluster follows any strain rigidly)."""
    keep = np.ones(network.contacts, bool)
    while True:
        degree = grain_degree(network, keep)
        dangling = keep & ((degree[network.i] == 1) | (degree[network.j] == 1))
        if not dangling.any():
            break
        keep &= ~dangling
    labels, spanning = _clusters(network, keep)
    return keep & spanning[labels[network.i]], labels


def grain_degree(network, mask):
    return (np.bincount(network.i[mask], minlength=network.count)
            + np.bincount(network.j[mask], minlength=network.count))


def _graph(network, mask):
    """Grain adjacency with the contact number + 1 as weight: +(c+1) from i to j, -(c+1) from j to i."""
    number = np.flatnonzero(mask) + 1.0
    return sparse.csr_matrix((np.concatenate([number, -number]),
                              (np.concatenate([network.i[mask], network.j[mask]]),
                               np.concatenate([network.j[mask], network.i[mask]]))),
                             shape=(network.count, network.count))


def _clusters(network, mask):
    """Cluster label of every grain and, per label, whether the cluster winds round the periodic cell:
    positions unwrapped along a spanning tree of branch vectors, a contact whose branch vector differs
    from the unwrapped difference closes a cycle that winds."""
    graph = _graph(network, mask)
    count, labels = csgraph.connected_components(graph, directed=False)
    unwrapped = np.zeros((network.count, 3))
    placed = np.zeros(network.count, bool)
    degree = grain_degree(network, mask)
    for root in np.flatnonzero(degree > 0):
        if placed[root]:
            continue
        order, parent = csgraph.breadth_first_order(graph, root, directed=False, return_predecessors=True)
        children = order[1:]
        number = np.asarray(graph[parent[children], children]).ravel()   # +(c+1): the parent is i of c
        step = -np.sign(number)[:, None] * network.branch[np.abs(number).astype(int) - 1]
        for grain, offset in zip(children, step):    # parents come first in breadth-first order
            unwrapped[grain] = unwrapped[parent[grain]] + offset
        placed[order] = True
    closure = unwrapped[network.i] - unwrapped[network.j] - network.branch
    winds = mask & (np.linalg.norm(closure, axis=1) > WINDING * network.diameter)
    spanning = np.zeros(count, bool)
    spanning[labels[network.i[winds]]] = True
    return labels, spanning


def relaxed_basis(network, labels, grain_blocks):
    """Columns spanning the displacements of the load-bearing grains less the zero modes of each grain
    alone: the null space of the grain's own 6 x 6 block of K_qq, i.e. the motions of that grain that
    strain none of its contacts (the spin of a grain whose contacts are collinear, more generally the
    rotation of a two-contact grain about the line through its contact points; every rotation when
    K_T = 0), and the translation of one grain per spanning cluster. Each column is scaled to unit
    stiffness of its own grain, so that the reduced matrix has identity diagonal blocks (block-Jacobi
    preconditioning). Returns the sparse basis (6 count x k) and the number of modes removed."""
    scale = np.concatenate([np.ones(3), np.full(3, 1.0 / network.diameter)])    # rotations as arcs a theta
    blocks = grain_blocks * scale[:, None] * scale[None, :]
    bearing = np.flatnonzero(grain_degree(network, np.ones(network.contacts, bool)) > 0)
    reference = np.trace(blocks[bearing], axis1=1, axis2=2)[:, None]    # between 1 and 6 times the largest
    _, first = np.unique(labels[bearing], return_index=True)
    held = bearing[first]
    blocks[held, :3, :] = 0.0    # the translations of one grain per cluster are not unknowns
    blocks[held, :, :3] = 0.0
    stiffness, modes = np.linalg.eigh(blocks[bearing])
    free = stiffness > NULL_MODE * reference
    grain, column = np.nonzero(free)
    values = scale * modes[grain, :, column] / np.sqrt(stiffness[grain, column])[:, None]
    rows = 6 * bearing[grain][:, None] + np.arange(6)
    columns = np.broadcast_to(np.arange(len(grain))[:, None], rows.shape)
    basis = sparse.csc_matrix((values.ravel(), (rows.ravel(), columns.ravel())),
                              shape=(6 * network.count, len(grain)))
    return basis, int(free.size - np.count_nonzero(free))


