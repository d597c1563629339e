# SPDX-License-Identifier: GPL-2.0-only
"""The contact fabric of one state (doc/model.md section 6, doc/compute_contact_fabric.md): the Python twin of
`compute contact/fabric`, from a state's dumps.

F = <n (x) n> over the force-carrying contacts (trace 1), its anisotropy a = sqrt(3/2 F':F') with
F' = F - I/3, and the same over the strong (N > <N>) and the weak (N <= <N>) contacts, each normalised
within its class. Force-carrying is metrics.force_carrying with metrics.force_threshold, the rule of
compute packing's z*: a rattler (metrics.rattler_mask) has no force-carrying contact, so none of its
contacts enters. The result is a dict keyed by the names of compute contact/fabric's vector
(src/fabric_outputs.h, lammps-inputs/fabric_outputs.lmp), in its order.
"""
import numpy as np

from .metrics import force_carrying, force_threshold

COMPONENTS = ("xx", "yy", "zz", "yz", "xz", "xy")    # LAMMPS's Voigt order
CLASSES = ("", "strong_", "weak_")
NAMES = tuple(prefix + name for prefix in CLASSES for name in COMPONENTS + ("anisotropy",)) + (
    "contacts", "strong_contacts")


def fabric_tensor(normals):
    """<n (x) n> of unit vectors (shape (m, 3)) in Voigt order; zeros for none."""
    normals = np.asarray(normals, float).reshape(-1, 3)
    if len(normals) == 0:
        return np.zeros(6)
    x, y, z = normals.T
    return np.array([np.mean(x * x), np.mean(y * y), np.mean(z * z), np.mean(y * z), np.mean(x * z), np.mean(x * y)])


def anisotropy(tensor):
    """sqrt(3/2 F':F') of a symmetric tensor in Voigt order (off-diagonals count twice in F':F')."""
    tensor = np.asarray(tensor, float)
    deviator = tensor[:3] - np.sum(tensor[:3]) / 3.0
    return float(np.sqrt(1.5 * (np.sum(deviator ** 2) + 2.0 * np.sum(tensor[3:] ** 2))))


def fabric_of_contacts(normals, normal_forces):
    """The dict of NAMES from the normals (m, 3) and elastic normal forces of force-carrying contacts."""
    normals = np.asarray(normals, float).reshape(-1, 3)
    normal_forces = np.asarray(normal_forces, float)
    strong = normal_forces > np.mean(normal_forces) if len(normal_forces) else np.zeros(0, bool)
    result = {}
    for prefix, members in zip(CLASSES, (np.ones(len(normals), bool), strong, ~strong)):
        tensor = fabric_tensor(normals[members])
        result.update({prefix + name: float(value) for name, value in zip(COMPONENTS, tensor)})
        result[prefix + "anisotropy"] = anisotropy(tensor)
    result["contacts"] = len(normals)
    result["strong_contacts"] = int(np.count_nonzero(strong))
    return {name: result[name] for name in NAMES}


def contact_normals(grains, contacts):
    """n from batom2 to batom1: the dump's nx ny nz when it has them, else from the positions (minimum image)."""
    if contacts.normal is not None:
        return contacts.normal
    branch = grains.minimum_image(grains.positions[contacts.i] - grains.positions[contacts.j])
    return branch / np.linalg.norm(branch, axis=1)[:, None]


def fabric_of_state(grains, contacts, pressure=None, threshold=None):
    """compute contact/fabric's vector for one state (Grains, Contacts of state.load_state), as a dict of NAMES.
    `pressure`: the P of the default threshold 1e-4 P a^2 (the virial pressure when None, as the compute
    without keywords; the imposed one as `compute contact/fabric pressure P`); `threshold`: an absolute force."""
    carrying = force_carrying(contacts, force_threshold(grains, contacts, pressure, threshold))
    return fabric_of_contacts(contact_normals(grains, carrying), carrying.normal_force)
