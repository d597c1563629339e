#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Writes tests/python/fixtures/run/: a small synthetic run in the format of doc/data-formats.md.

The grain positions are true mechanical equilibria of frictionless Hertzian spheres under an imposed
pressure: the enthalpy H = U + P V (U = sum of (2/15) E~ sqrt(a) h^(5/2), the Hertz energy of eq. 1) is
minimised over the positions and the cubic box side, which gives force balance on every grain and
sigma = P (the virial of eq. 5) at once. The pressure history is a short cycle, 100 kPa -> 10 MPa ->
100 kPa, with a small random shake before each unloading step so that the two branches differ a little.
Series A0 is that frictionless cycle as it is (T = 0). Series A re-uses the same geometries (two
samples) with SYNTHETIC tangential forces: random directions normal to n, |T| <= mu N, some at the
Coulomb limit. They give M1, M2 and Z~(5/3) something to measure but are not in force or torque balance.
The summary.tsv values are computed here by this script's own code, independently of isopack_analysis.

Run: /usr/bin/python3 tests/python/make_fixtures.py   (about half a minute; deterministic)
"""
import os
import shutil

import numpy as np
from scipy.optimize import minimize
from scipy.spatial import cKDTree

GRAINS = 100
DIAMETER = 1e-3
YOUNGS, POISSON, FRICTION, DENSITY = 70e9, 0.3, 0.3, 2500.0
PLANE_MODULUS = YOUNGS / (1 - POISSON ** 2)
CYCLE = [("assemble", 1e5), ("up", 1e6), ("up", 1e7), ("down", 1e6), ("down", 1e5)]
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "fixtures", "run")


def pairs_and_overlaps(reduced, side):
    """Overlapping pairs of unit-diameter spheres at positions side * reduced (periodic cube)."""
    x = np.mod(reduced, 1.0) * side
    x[x >= side] = 0.0
    tree = cKDTree(x, boxsize=side)
    pairs = tree.query_pairs(1.0, output_type="ndarray")
    if len(pairs) == 0:
        return pairs, np.zeros((0, 3)), np.zeros(0)
    r = x[pairs[:, 0]] - x[pairs[:, 1]]
    r -= side * np.round(r / side)
    return pairs, r, np.linalg.norm(r, axis=1)


def enthalpy(variables, pressure):
    """H / P in units E~ = a = 1, and its gradient in (reduced positions, log side)."""
    n = GRAINS
    reduced, side = variables[:3 * n].reshape(n, 3), np.exp(variables[-1])
    pairs, r, d = pairs_and_overlaps(reduced, side)
    h = 1.0 - d
    normal = h ** 1.5 / 3.0
    energy = np.sum(2.0 / 15.0 * h ** 2.5)
    force_on_i = (normal / d)[:, None] * r
    forces = np.zeros((n, 3))
    np.add.at(forces, pairs[:, 0] if len(pairs) else [], force_on_i)
    np.add.at(forces, pairs[:, 1] if len(pairs) else [], -force_on_i)
    grad_positions = -forces * side / pressure
    grad_side = -np.sum(normal * d) / pressure + 3.0 * side ** 3
    return energy / pressure + side ** 3, np.concatenate([grad_positions.ravel(), [grad_side]])


def equilibrate(reduced, side, pressure):
    start = np.concatenate([reduced.ravel(), [np.log(side)]])
    for _ in range(4):
        result = minimize(enthalpy, start, args=(pressure,), jac=True, method="L-BFGS-B",
                          options={"maxiter": 20000, "maxcor": 30, "gtol": 1e-11, "ftol": 1e-15})
        start = result.x
    return np.mod(result.x[:-1].reshape(GRAINS, 3), 1.0), float(np.exp(result.x[-1]))


def cycle_states(seed):
    rng = np.random.default_rng(seed)
    side = (GRAINS * np.pi / 6 / 0.3) ** (1 / 3)
    reduced = rng.random((GRAINS, 3))
    reduced, side = equilibrate(reduced, side, 1e7 / PLANE_MODULUS)    # jam from the gas
    states = []
    for leg, pressure in CYCLE:
        if leg == "down":
            reduced = reduced + rng.normal(scale=2e-3 / side, size=reduced.shape)
        reduced, side = equilibrate(reduced, side, pressure / PLANE_MODULUS)
        states.append((leg, pressure, reduced.copy(), side))
    return states


def contacts_of(reduced, side, rng, friction):
    """Contacts in SI units: batom1 batom2 N Nv T h n sliding, with synthetic T when friction is set."""
    pairs, r, d = pairs_and_overlaps(reduced, side)
    h = (1.0 - d) * DIAMETER
    normal_force = PLANE_MODULUS * np.sqrt(DIAMETER) / 3.0 * h ** 1.5
    n = r / d[:, None]
    tangential = np.zeros_like(n)
    sliding = np.zeros(len(d), int)
    if friction:
        ratio = rng.random(len(d)) * 1.1 * FRICTION
        sliding = (ratio >= FRICTION).astype(int)
        ratio = np.minimum(ratio, FRICTION)
        direction = rng.normal(size=n.shape)
        direction -= np.sum(direction * n, axis=1)[:, None] * n
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        tangential = (ratio * normal_force)[:, None] * direction
    return pairs, normal_force, tangential, h, n, sliding


def summary_values(pairs, normal_force, tangential, h, sliding, side, pressure):
    """This script's own evaluation of the summary.tsv columns (doc/model.md section 6)."""
    threshold = 1e-4 * pressure * DIAMETER ** 2
    keep = normal_force > threshold
    normal, t_size = normal_force[keep], np.linalg.norm(tangential[keep], axis=1)
    grains_with_contact = np.unique(pairs[keep].ravel())
    volume = (side * DIAMETER) ** 3
    phi = GRAINS * np.pi / 6 * DIAMETER ** 3 / volume
    z = 2.0 * keep.sum() / GRAINS
    x0 = 1.0 - len(grains_with_contact) / GRAINS
    mean = normal.mean()
    ratio = t_size / normal
    alpha = (2 - 2 * POISSON) / (2 - POISSON)
    stiffness = alpha * 1.5 * normal_force / h
    energy = np.sum(0.4 * normal_force * h + np.sum(tangential ** 2, axis=1) / (2 * stiffness)) / GRAINS
    return {"kappa": (PLANE_MODULUS / pressure) ** (2 / 3), "phi": phi, "z": z, "zstar": z / (1 - x0),
            "x0": x0, "Z2": np.mean(normal ** 2) / mean ** 2, "M1": ratio[normal > mean].mean(),
            "M2": ratio[normal < mean].mean(), "wtilde": energy / (PLANE_MODULUS * DIAMETER ** 3),
            "meanN": mean, "Z53": np.mean(normal ** (5 / 3)) / mean ** (5 / 3),
            "Z53t": np.mean(normal ** (5 / 3) * (1 + 5 * ratio ** 2 / (6 * alpha))) / mean ** (5 / 3),
            "sliding": sliding[keep].mean(), "P_eq7": z * phi * mean / (np.pi * DIAMETER ** 2)}


def write_grains(path, reduced, side, timestep):
    x = np.mod(reduced, 1.0) * side * DIAMETER
    mass = DENSITY * np.pi / 6 * DIAMETER ** 3
    with open(path, "w") as out:
        out.write(f"ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ATOMS\n{GRAINS}\nITEM: BOX BOUNDS pp pp pp\n")
        out.write(f"0 {side * DIAMETER:.16e}\n" * 3)
        out.write("ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n")
        for k in range(GRAINS):
            out.write(f"{k + 1} 1 {DIAMETER / 2:.10g} {mass:.10g} {x[k, 0]:.16e} {x[k, 1]:.16e} {x[k, 2]:.16e}"
                      " 0 0 0 0 0 0\n")


def write_contacts(path, contacts, side, timestep):
    pairs, normal_force, tangential, h, n, sliding = contacts
    with open(path, "w") as out:
        out.write(f"ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ENTRIES\n{len(h)}\nITEM: BOX BOUNDS pp pp pp\n")
        out.write(f"0 {side * DIAMETER:.16e}\n" * 3)
        out.write("ITEM: ENTRIES batom1 batom2 N Nv Tx Ty Tz ratio h nx ny nz sliding\n")
        for k in range(len(h)):
            t = tangential[k]
            out.write(f"{pairs[k, 0] + 1} {pairs[k, 1] + 1} {normal_force[k]:.12e} 0 {t[0]:.8e} {t[1]:.8e} "
                      f"{t[2]:.8e} {np.linalg.norm(t) / normal_force[k]:.8e} {h[k]:.12e} {n[k, 0]:.10f} "
                      f"{n[k, 1]:.10f} {n[k, 2]:.10f} {sliding[k]}\n")


COLUMNS = ["series", "sample", "leg", "P", "kappa", "phi", "z", "zstar", "x0", "Z2", "M1", "M2", "wtilde",
           "meanN", "steps", "wall_s", "equilibrated", "state", "Z53", "Z53t", "sliding", "P_eq7", "E", "nu",
           "mu", "diameter", "density"]


def main():
    shutil.rmtree(OUT, ignore_errors=True)
    os.makedirs(os.path.join(OUT, "states"))
    rows = []
    cycles = {seed: cycle_states(seed) for seed in (1, 2)}
    plan = [("A", 1, 1, True), ("A", 2, 2, True), ("A0", 1, 1, False)]
    for series, sample, seed, friction in plan:
        rng = np.random.default_rng(100 + seed)
        for k, (leg, pressure, reduced, side) in enumerate(cycles[seed]):
            state = f"{series}-{sample}-{k:02d}-{leg}"
            contacts = contacts_of(reduced, side, rng, friction)
            base = os.path.join(OUT, "states", state)
            write_grains(base + ".grains", reduced, side, 1000 * k)
            write_contacts(base + ".contacts", contacts, side, 1000 * k)
            values = summary_values(*contacts[:4], contacts[5], side, pressure)
            values.update({"series": series, "sample": sample, "leg": leg, "P": pressure, "steps": 0,
                           "wall_s": 0, "equilibrated": 1, "state": state, "E": YOUNGS, "nu": POISSON,
                           "mu": FRICTION if friction else 0.0, "diameter": DIAMETER, "density": DENSITY})
            rows.append(values)
    with open(os.path.join(OUT, "summary.tsv"), "w") as out:
        out.write("\t".join(COLUMNS) + "\n")
        for row in rows:
            out.write("\t".join(_text(row[c]) for c in COLUMNS) + "\n")


def _text(value):
    return value if isinstance(value, str) else f"{value:.10g}"


if __name__ == "__main__":
    main()
