# SPDX-License-Identifier: GPL-2.0-only
"""Pressure cycles: branches, Delta Phi_irr(P), the energy balance of eq. (14), the homogeneous
shrinking / expansion predictions of section III D, and averages over samples."""
import numpy as np
from scipy.integrate import trapezoid    # np.trapz is gone in NumPy 2, np.trapezoid not in 1.24

from .metrics import hertz_normal_force

PRESSURE_DIGITS = 4    # pressures equal to this many significant digits are the same level


def pressure_key(pressure):
    return float(f"{pressure:.{PRESSURE_DIGITS - 1}e}")


def branches(states):
    """Split one sample's states into the loading branch (the assembled state, then `up`, by rising
    P) and the unloading branch (the top state, then `down`, by falling P). `states` are dicts with
    'leg' and 'P'. The assembled state opens the cycle (doc/data-formats.md)."""
    up = {}
    for state in states:
        if state["leg"] in ("assemble", "up"):
            key = pressure_key(state["P"])
            if key not in up or state["leg"] == "up":
                up[key] = state
    up_branch = [up[k] for k in sorted(up)]
    down = {pressure_key(s["P"]): s for s in states if s["leg"] == "down"}
    if up_branch and down:
        top = up_branch[-1]
        down.setdefault(pressure_key(top["P"]), top)
    down_branch = [down[k] for k in sorted(down, reverse=True)]
    return up_branch, down_branch


def irreversible_compaction(up_branch, down_branch):
    """Delta Phi_irr(P) = Phi(down) - Phi(up) at the pressures both branches visit, rising P."""
    up = {pressure_key(s["P"]): s["phi"] for s in up_branch}
    down = {pressure_key(s["P"]): s["phi"] for s in down_branch}
    common = sorted(set(up) & set(down))
    pressures = np.array(common)
    return pressures, np.array([down[k] - up[k] for k in common]), np.array([0.5 * (up[k] + down[k])
                                                                         for k in common])


def energy_balance(up_branch, down_branch, plane_modulus):
    """Eq. (14): Delta w~_ext = (pi/6) int Delta Phi_irr dP / (E~ Phi^2) (trapezoids over the visited
    pressures), next to the change of elastic energy and of the potential energy of the imposed
    pressure over the cycle, P0 (V_end - V_start) / (n E~ a^3). What remains was dissipated and must be
    non-negative (up to the discretisation of the integral)."""
    pressures, dphi, phi = irreversible_compaction(up_branch, down_branch)
    if len(pressures) < 2 or not down_branch or not up_branch:
        return None
    start, end = up_branch[0], down_branch[-1]
    if pressure_key(start["P"]) != pressure_key(end["P"]):
        return None
    fed = np.pi / 6.0 * trapezoid(dphi / phi ** 2, pressures) / plane_modulus
    elastic = end["wtilde"] - start["wtilde"]
    potential = np.pi / 6.0 * start["P"] / plane_modulus * (1.0 / end["phi"] - 1.0 / start["phi"])
    return {"dw_ext": float(fed), "dw_elastic": float(elastic), "dw_potential": float(potential),
            "dissipated": float(fed - elastic - potential), "dphi_cycle": float(end["phi"] - start["phi"])}


class PairSet:
    """Centre distances of near pairs in one state: what homogeneous rescaling acts on."""

    def __init__(self, distance, contact_distance, effective_radius, grain_count, volume, plane_modulus):
        self.distance = distance
        self.contact_distance = contact_distance
        self.effective_radius = effective_radius
        self.grain_count = grain_count
        self.volume = volume
        self.plane_modulus = plane_modulus

    def rescaled(self, factor):
        """z and P after scaling every distance by `factor` (Hertz law on the rescaled overlaps,
        N = (4/3) E* sqrt(R*) h^(3/2) with E* = E~/2; pressure from the virial, eq. 5)."""
        distance = self.distance * factor
        overlap = self.contact_distance - distance
        touching = overlap > 0
        normal = hertz_normal_force(self.plane_modulus, self.effective_radius[touching], overlap[touching])
        pressure = np.sum(normal * distance[touching]) / (3.0 * self.volume * factor ** 3)
        return 2.0 * np.count_nonzero(touching) / self.grain_count, float(pressure)


def pair_set(grains, i, j, gap, plane_modulus):
    radii_i, radii_j = grains.radii[i], grains.radii[j]
    return PairSet(gap + radii_i + radii_j, radii_i + radii_j, radii_i * radii_j / (radii_i + radii_j),
                   grains.count, grains.volume, plane_modulus)


def homogeneous_prediction(pairs, phi_reference, phi_values):
    """z and P predicted at each Phi by scaling all distances of the reference state by
    (Phi_ref / Phi)^(1/3) (section III D: shrinking from the loosest state on compression, expansion
    from the densest one on decompression)."""
    predictions = [pairs.rescaled((phi_reference / phi) ** (1.0 / 3.0)) for phi in phi_values]
    return np.array([p[0] for p in predictions]), np.array([p[1] for p in predictions])


def closing_gap(phi, phi0, diameter):
    """A gap h closes under homogeneous shrinking from Phi0 to Phi when h < a [(Phi/Phi0)^(1/3) - 1]."""
    return diameter * ((phi / phi0) ** (1.0 / 3.0) - 1.0)


def sample_average(values):
    """Mean and one standard deviation (ddof = 1; 0 for a single sample) over samples, ignoring NaN."""
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    if len(values) == 0:
        return float("nan"), float("nan")
    spread = float(np.std(values, ddof=1)) if len(values) > 1 else 0.0
    return float(np.mean(values)), spread
