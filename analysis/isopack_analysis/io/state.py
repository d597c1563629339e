# SPDX-License-Identifier: GPL-2.0-only
"""One equilibrated state: grains and contacts as arrays, contacts indexed into the grain arrays."""
from dataclasses import dataclass

import numpy as np

from .. import AnalysisError
from .readers import read_state


@dataclass
class Material:
    youngs_modulus: float
    poisson_ratio: float

    @property
    def plane_modulus(self):
        """E~ = E / (1 - nu^2)."""
        return self.youngs_modulus / (1.0 - self.poisson_ratio ** 2)

    @property
    def stiffness_ratio(self):
        """alpha_T = K_T / K_N = (2 - 2 nu) / (2 - nu), eq. (2)."""
        return (2.0 - 2.0 * self.poisson_ratio) / (2.0 - self.poisson_ratio)


@dataclass
class Grains:
    ids: np.ndarray
    radii: np.ndarray
    positions: np.ndarray        # wrapped into [0, L), origin at box_lo
    box: np.ndarray              # side lengths L_alpha
    masses: np.ndarray = None
    velocities: np.ndarray = None

    @property
    def count(self):
        return len(self.ids)

    @property
    def volume(self):
        return float(np.prod(self.box))

    @property
    def mean_diameter(self):
        return 2.0 * float(np.mean(self.radii))

    def minimum_image(self, delta):
        return delta - self.box * np.round(delta / self.box)


@dataclass
class Contacts:
    i: np.ndarray                # indices into Grains arrays (batom1)
    j: np.ndarray                # (batom2)
    normal_force: np.ndarray     # N, elastic
    viscous_force: np.ndarray    # N_v, signed along n (zeros when not written)
    tangential: np.ndarray       # T on batom1, shape (m, 3)
    overlap: np.ndarray          # h
    normal: np.ndarray = None    # n, unit vector from batom2 to batom1, shape (m, 3) (None when not written)

    @property
    def count(self):
        return len(self.i)

    @property
    def tangential_magnitude(self):
        return np.linalg.norm(self.tangential, axis=1)

    def subset(self, mask):
        return Contacts(self.i[mask], self.j[mask], self.normal_force[mask], self.viscous_force[mask],
                        self.tangential[mask], self.overlap[mask], None if self.normal is None else self.normal[mask])


def wrap(positions, box):
    wrapped = np.mod(positions, box)
    wrapped[wrapped >= box] = 0.0    # np.mod can return box itself by round-off
    return wrapped


def grains_from_snapshot(snapshot):
    lo, box = snapshot.box_lo, snapshot.box_lengths
    xyz = np.column_stack([snapshot.column(c) for c in ("x", "y", "z")])
    order = np.argsort(snapshot.column("id"))
    velocities = None
    if all(c in snapshot.columns for c in ("vx", "vy", "vz")):
        velocities = np.column_stack([snapshot.columns[c] for c in ("vx", "vy", "vz")])[order]
    masses = snapshot.columns["mass"][order] if "mass" in snapshot.columns else None
    return Grains(snapshot.column("id")[order].astype(np.int64), snapshot.column("radius")[order],
                  wrap(xyz[order] - lo, box), box.copy(), masses, velocities)


def contacts_from_snapshot(snapshot, grains):
    index = _index_of_ids(snapshot, grains)
    count = len(snapshot)
    i = index(snapshot.column("batom1"))
    j = index(snapshot.column("batom2"))
    viscous = snapshot.columns.get("Nv", np.zeros(count))
    tangential = np.column_stack([snapshot.column(c) for c in ("Tx", "Ty", "Tz")]).reshape(count, 3)
    normal = None
    if all(c in snapshot.columns for c in ("nx", "ny", "nz")):
        normal = np.column_stack([snapshot.columns[c] for c in ("nx", "ny", "nz")]).reshape(count, 3)
    return Contacts(i, j, snapshot.column("N"), viscous, tangential, snapshot.column("h"), normal)


def _index_of_ids(snapshot, grains):
    def index(ids):
        ids = ids.astype(np.int64)
        if len(ids) == 0:
            return np.zeros(0, dtype=np.int64)
        position = np.clip(np.searchsorted(grains.ids, ids), 0, grains.count - 1)
        unknown = grains.ids[position] != ids
        if np.any(unknown):
            raise AnalysisError(f"{snapshot.path}: contact names atom {ids[unknown][0]}, "
                                "absent from the grain dump")
        return position
    return index


def load_state(run_dir, state):
    grain_dump, contact_dump = read_state(run_dir, state)
    grains = grains_from_snapshot(grain_dump)
    if grains.count == 0:
        raise AnalysisError(f"{grain_dump.path}: no grains")
    return grains, contacts_from_snapshot(contact_dump, grains)


def replicate(grains, contacts, copies=(2, 2, 2)):
    """The periodic state tiled copies[0] x copies[1] x copies[2] times: still an equilibrium state of the
    larger cell, with the same contacts in every copy (each joined to the copy of its partner that is
    its minimum image in the larger cell). Copy s of grain k is grain k + n (s0 + c0 (s1 + c1 s2))."""
    copies = np.asarray(copies)
    shifts = np.array(np.meshgrid(*[np.arange(c) for c in copies], indexing="ij")).reshape(3, -1).T[:, ::-1]
    shifts = shifts[np.lexsort(shifts.T[::-1])][:, ::-1]    # s0 fastest
    n = grains.count
    number = lambda s: s[..., 0] + copies[0] * (s[..., 1] + copies[1] * s[..., 2])
    positions = (grains.positions[None] + shifts[:, None, :] * grains.box).reshape(-1, 3)
    branch = grains.minimum_image(grains.positions[contacts.i] - grains.positions[contacts.j])
    # the partner of copy s of i lies at x_i + s L - r = x_j + m L: in copy (s + m) mod copies
    image = np.round((grains.positions[contacts.i] - branch - grains.positions[contacts.j]) / grains.box)
    partner = np.mod(shifts[:, None, :] + image[None].astype(int), copies)
    tile = lambda values: np.concatenate([values] * len(shifts))
    replica = Grains(np.arange(1, len(shifts) * n + 1), tile(grains.radii), positions, grains.box * copies,
                     None if grains.masses is None else tile(grains.masses),
                     None if grains.velocities is None else tile(grains.velocities))
    i = (number(shifts)[:, None] * n + contacts.i[None]).ravel()
    j = (number(partner) * n + contacts.j[None]).ravel()
    return replica, Contacts(i, j, tile(contacts.normal_force), tile(contacts.viscous_force),
                             np.concatenate([contacts.tangential] * len(shifts)), tile(contacts.overlap),
                             None if contacts.normal is None else np.concatenate([contacts.normal] * len(shifts)))
