# SPDX-License-Identifier: GPL-2.0-only
"""Elastic moduli of an equilibrated state from the stiffness matrix of its contact network (paper III:
Agnolin & Roux, PRE 76, 061304, 2007), doc/moduli.md.

Degrees of freedom: the translation u and rotation theta of every grain with a contact, and the six
homogeneous strains of the periodic cell (Voigt order xx yy zz yz xz xy, engineering shears). The
displacement of the contact point of i relative to j (doc/model.md section 2, lever arms l = R - h/2) is

    delta = eps r + u_i - u_j + l_i n x theta_i + l_j n x theta_j,        r = x_i - x_j, n = r/|r|,

and the contact force on i changes by -K delta, K = K_N n n + K_T (1 - n n), K_N = (3/2) N/h,
K_T = alpha_T K_N: every contact elastic, no sliding, no geometric (prestress) term. The elastic energy
is (1/2) sum delta.K.delta; the relaxed stiffness is the Schur complement on the strains,
C = (K_ee - K_eq K_qq^+ K_qe) / V, and its affine part K_ee / V gives the Voigt estimates.

Zero modes of K_qq do not couple to the strains (K_qq = A K A^T, K_qe = A K B^T), so they change
nothing in C; they are removed explicitly (`load_bearing`, `relaxed_basis`): grains with one contact
(recursively) and clusters that do not span the cell follow any strain rigidly and are left out; one
grain of each spanning cluster has its translation held; and every grain loses the null space of its
own 6 x 6 block, the motions of that grain alone that strain none of its contacts (the spin of a grain
whose contacts are collinear, the rotation of a two-contact grain about the line through its contact
points, every rotation when K_T = 0). The reduced system is solved by conjugate gradients on the six
right-hand sides (`conjugate_gradients`): a sparse factorisation fills in like n^2 in 3D (doc/moduli.md),
and the Schur complement is variational, its error the square of the solver's energy-norm error.
"""
from dataclasses import dataclass

import numpy as np

from .stiffness_matrix import contact_network, grain_degree, load_bearing, relaxed_basis, stiffness_blocks

CG_TOLERANCE = 1e-10       # |residual| / |rhs| of each column
CG_ITERATIONS = 100000


# ---------------------------------------------------------------- the Schur complement

def relaxation(k_qq, k_qe, basis):
    """K_eq K_qq^+ K_qe on the basis, by conjugate gradients on the six right-hand sides at once;
    returns it and the largest relative residual reached."""
    reduced = (basis.T @ k_qq @ basis).tocsr()
    rhs = (basis.T @ k_qe).toarray()
    solution, residual = conjugate_gradients(reduced, rhs)
    correction = rhs.T @ solution
    return 0.5 * (correction + correction.T), residual


def conjugate_gradients(matrix, rhs, tolerance=CG_TOLERANCE, iterations=CG_ITERATIONS):
    """Solves matrix x = rhs for every column (each its own step lengths) with one sparse product per
    iteration for all of them; stops when every |residual| <= tolerance |rhs| (scipy's cg takes one
    column at a time). Returns x and the largest |residual| / |rhs|."""
    x = np.zeros_like(rhs)
    residual = rhs.copy()
    direction = residual.copy()
    squared = np.sum(residual ** 2, axis=0)
    target = tolerance ** 2 * np.sum(rhs ** 2, axis=0)
    for _ in range(iterations):
        active = squared > target
        if not active.any():
            break
        product = matrix @ direction
        curvature = np.einsum("ij,ij->j", direction, product)
        step = np.where(active, squared / np.where(active, curvature, 1.0), 0.0)
        x += step * direction
        residual -= step * product
        new_squared = np.einsum("ij,ij->j", residual, residual)
        direction = residual + np.where(active, new_squared / np.where(active, squared, 1.0), 0.0) * direction
        squared = new_squared
    scale = np.sqrt(np.sum(rhs ** 2, axis=0))
    reached = np.sqrt(squared) / np.where(scale > 0, scale, 1.0)
    return x, float(np.max(reached, initial=0.0))


# ---------------------------------------------------------------- moduli of a state

@dataclass
class Stiffness:
    relaxed: np.ndarray      # C, 6 x 6 Voigt (engineering shears), Pa
    affine: np.ndarray       # K_ee / V over every contact: the Voigt (affine) estimate
    contacts: int            # contacts of the network (h > 0, N > 0)
    load_bearing: int        # of which in the relaxed problem
    grains: int              # grains of the relaxed problem
    removed_modes: int       # zero modes removed (held translations, grains' own null spaces)
    residual: float          # largest relative residual of the conjugate gradients

    @property
    def indeterminacy(self):
        """Degree of force indeterminacy of the load-bearing network, 3 N_c - rank of the equilibrium
        matrix, the rank being 6 N_g less the zero modes of K_qq = A K A^T (those removed; collective
        mechanisms, if any, are not counted)."""
        return 3 * self.load_bearing - 6 * self.grains + self.removed_modes


def stiffness(network):
    """Relaxed and affine stiffness tensors of the network."""
    keep, labels = load_bearing(network)
    bearing = network.subset(keep)
    blocks = stiffness_blocks(bearing)
    basis, removed = relaxed_basis(bearing, labels, blocks.grain_blocks)
    correction, residual = relaxation(blocks.qq, blocks.qe, basis)
    affine = blocks.ee + stiffness_blocks(network.subset(~keep)).ee
    grains = int(np.count_nonzero(grain_degree(bearing, np.ones(bearing.contacts, bool))))
    return Stiffness((blocks.ee - correction) / network.volume, affine / network.volume, network.contacts,
                     bearing.contacts, grains, removed, residual)


def bulk_modulus(c):
    """B = [C11 + C22 + C33 + 2 (C12 + C13 + C23)] / 9."""
    return float((np.trace(c[:3, :3]) + 2.0 * (c[0, 1] + c[0, 2] + c[1, 2])) / 9.0)


def shear_modulus(c):
    """G = [(C11 + C22 + C33) - (C12 + C13 + C23) + 3 (C44 + C55 + C66)] / 15: the isotropic average."""
    return float((np.trace(c[:3, :3]) - (c[0, 1] + c[0, 2] + c[1, 2]) + 3.0 * np.trace(c[3:, 3:])) / 15.0)


def isotropic_stiffness(bulk, shear):
    c = np.zeros((6, 6))
    c[:3, :3] = bulk - 2.0 * shear / 3.0
    c[:3, :3] += 2.0 * shear * np.eye(3)
    c[3:, 3:] = shear * np.eye(3)
    return c


def mandel(c):
    """Voigt (engineering shears) to Mandel form, in which the Frobenius norm is the tensor's."""
    scale = np.array([1.0, 1.0, 1.0, np.sqrt(2.0), np.sqrt(2.0), np.sqrt(2.0)])
    return c * scale[:, None] * scale[None, :]


def anisotropy(c):
    """|C - C_iso| / |C_iso|, C_iso the isotropic tensor of the same B and G (its orthogonal projection
    on the isotropic tensors), Mandel norms: 0 for an isotropic C."""
    iso = isotropic_stiffness(bulk_modulus(c), shear_modulus(c))
    scale = np.linalg.norm(mandel(iso))
    return float(np.linalg.norm(mandel(c - iso)) / scale) if scale > 0 else float("nan")    # no stiffness


# ---------------------------------------------------------------- the analysis' per-state values

MODULI_METRICS = ("B", "G", "BV", "GV", "anisotropy", "indeterminacy", "meanKN", "G_reduced", "moduli_residual",
                  "network_contacts", "load_bearing_contacts")
STIFFNESS_COMPONENTS = tuple(f"C{a + 1}{b + 1}" for a in range(6) for b in range(a, 6))


def state_moduli(grains, contacts, stiffness_ratio, threshold):
    """B, G, BV, GV (Pa), the anisotropy of C, C itself (C11 ... C66), the degree of force indeterminacy
    per grain, <K_N> over the force-carrying contacts (N > threshold) and G a / <K_N>."""
    network = contact_network(grains, contacts, stiffness_ratio)
    result = stiffness(network)
    carrying = contacts.normal_force > threshold
    mean_stiffness = float(np.mean(1.5 * contacts.normal_force[carrying] / contacts.overlap[carrying])) \
        if carrying.any() else float("nan")
    shear = shear_modulus(result.relaxed)
    values = {"B": bulk_modulus(result.relaxed), "G": shear, "BV": bulk_modulus(result.affine),
              "GV": shear_modulus(result.affine), "anisotropy": anisotropy(result.relaxed),
              "indeterminacy": result.indeterminacy / grains.count, "meanKN": mean_stiffness,
              "G_reduced": shear * grains.mean_diameter / mean_stiffness, "moduli_residual": result.residual,
              "network_contacts": result.contacts, "load_bearing_contacts": result.load_bearing}
    values.update({name: float(result.relaxed[int(name[1]) - 1, int(name[2]) - 1]) for name in STIFFNESS_COMPONENTS})
    return values
