# SPDX-License-Identifier: GPL-2.0-only
"""Quantities of one equilibrated state (doc/model.md section 6), recomputed from the dumps."""
import numpy as np

FORCE_TOLERANCE = 1e-4    # epsilon_F = 1e-4 P a^2: force-carrying contacts have N above it


def hertz_normal_force(plane_modulus, effective_radius, overlap):
    """N = (4/3) E* sqrt(R*) h^(3/2), E* = E~/2 for two grains of one material (eq. 1)."""
    return (2.0 / 3.0) * plane_modulus * np.sqrt(effective_radius) * overlap ** 1.5


def solid_fraction(grains):
    return float(np.sum(4.0 / 3.0 * np.pi * grains.radii ** 3) / grains.volume)


def stiffness_number(material, pressure):
    """kappa = (E~/P)^(2/3), eq. (6)."""
    return (material.plane_modulus / pressure) ** (2.0 / 3.0)


def contact_distances(grains, contacts):
    r = grains.minimum_image(grains.positions[contacts.i] - grains.positions[contacts.j])
    return np.linalg.norm(r, axis=1)


def virial_pressure(grains, contacts):
    """P = tr(sigma)/3 from eq. (5): kinetic term plus sum over contacts of (N + N_v) d (T is normal
    to r and does not contribute)."""
    distance = contact_distances(grains, contacts)
    contact_sum = np.sum((contacts.normal_force + contacts.viscous_force) * distance)
    kinetic = 0.0
    if grains.masses is not None and grains.velocities is not None:
        kinetic = np.sum(grains.masses[:, None] * grains.velocities ** 2)
    return float((kinetic + contact_sum) / (3.0 * grains.volume))


def force_carrying(contacts, threshold):
    return contacts.subset(contacts.normal_force > threshold)


def force_threshold(grains, contacts, pressure=None, threshold=None):
    """The force above which a contact carries force: `threshold` when given, else epsilon_F = 1e-4 P a^2
    with P the imposed `pressure`, or the virial pressure when None (as compute packing)."""
    if threshold is not None:
        return threshold
    reference_pressure = pressure if pressure is not None else virial_pressure(grains, contacts)
    return FORCE_TOLERANCE * reference_pressure * grains.mean_diameter ** 2


def coordination(grains, carrying):
    """z = 2 N_c / n, x0 = fraction of grains without force-carrying contact, z* = z / (1 - x0)."""
    n = grains.count
    touched = np.zeros(n, bool)
    touched[carrying.i] = True
    touched[carrying.j] = True
    z = 2.0 * carrying.count / n
    x0 = 1.0 - np.count_nonzero(touched) / n
    zstar = z / (1.0 - x0) if x0 < 1.0 else float("nan")
    return z, x0, zstar, ~touched


def force_moments(carrying, stiffness_ratio):
    """Z(2), Z(5/3) (eq. 11), Z~(5/3) (eq. 13), M1, M2 and <N> over force-carrying contacts."""
    normal = carrying.normal_force
    if len(normal) == 0:
        return {name: float("nan") for name in ("Z2", "Z53", "Z53t", "M1", "M2", "meanN")}
    mean = float(np.mean(normal))
    ratio = carrying.tangential_magnitude / normal
    strong, weak = normal > mean, normal < mean    # N = <N> exactly belongs to neither
    return {
        "meanN": mean,
        "Z2": float(np.mean(normal ** 2) / mean ** 2),
        "Z53": float(np.mean(normal ** (5.0 / 3.0)) / mean ** (5.0 / 3.0)),
        "Z53t": float(np.mean(normal ** (5.0 / 3.0) * (1.0 + 5.0 * ratio ** 2 / (6.0 * stiffness_ratio)))
                      / mean ** (5.0 / 3.0)),
        "M1": float(np.mean(ratio[strong])) if np.any(strong) else float("nan"),
        "M2": float(np.mean(ratio[weak])) if np.any(weak) else float("nan"),
    }


def elastic_energy_per_grain(grains, contacts, stiffness_ratio):
    """w = (1/n) sum of (2/5) N h + |T|^2 / (2 K_T), K_T = alpha_T (3/2) N / h (doc/model.md section 3)."""
    loaded = (contacts.overlap > 0) & (contacts.normal_force > 0)
    normal, overlap = contacts.normal_force[loaded], contacts.overlap[loaded]
    tangential_stiffness = stiffness_ratio * 1.5 * normal / overlap
    energy = 0.4 * normal * overlap + contacts.tangential_magnitude[loaded] ** 2 / (2.0 * tangential_stiffness)
    return float(np.sum(energy) / grains.count)


def energy_eq12(z, phi, kappa, z53t):
    """w~ = (3^(2/3) pi^(5/3) / 5) Z~(5/3) / (z^(2/3) Phi^(5/3) kappa^(5/2)), eq. (12)."""
    return 3.0 ** (2.0 / 3.0) * np.pi ** (5.0 / 3.0) / 5.0 * z53t / (z ** (2.0 / 3.0) * phi ** (5.0 / 3.0)
                                                                   * kappa ** 2.5)


def pressure_eq7(z, phi, mean_normal, diameter):
    """P = z Phi <N> / (pi a^2), eq. (7)."""
    return z * phi * mean_normal / (np.pi * diameter ** 2)


def overlap_mismatch(grains, contacts):
    """Largest |h_dump - (R_i + R_j - d)| / a: whether the contact dump matches the positions."""
    if contacts.count == 0:
        return 0.0
    from_positions = grains.radii[contacts.i] + grains.radii[contacts.j] - contact_distances(grains, contacts)
    return float(np.max(np.abs(from_positions - contacts.overlap)) / grains.mean_diameter)


def state_metrics(grains, contacts, material, pressure=None, threshold=None):
    """Every scalar of doc/model.md section 6 for one state, and the checks of eqs. (7) and (12).
    `pressure` is the imposed P (the virial pressure when None); `threshold` defaults to epsilon_F."""
    diameter = grains.mean_diameter
    measured_pressure = virial_pressure(grains, contacts)
    reference_pressure = pressure if pressure is not None else measured_pressure
    threshold = force_threshold(grains, contacts, reference_pressure, threshold)
    carrying = force_carrying(contacts, threshold)
    z, x0, zstar, _ = coordination(grains, carrying)
    phi = solid_fraction(grains)
    kappa = stiffness_number(material, reference_pressure)
    moments = force_moments(carrying, material.stiffness_ratio)
    wtilde = elastic_energy_per_grain(grains, contacts, material.stiffness_ratio) / (
        material.plane_modulus * diameter ** 3)
    result = {"n": grains.count, "P": reference_pressure, "P_virial": measured_pressure, "kappa": kappa,
              "phi": phi, "z": z, "zstar": zstar, "x0": x0, "wtilde": wtilde, "contacts": carrying.count,
              "diameter": diameter, "threshold": threshold, "overlap_mismatch": overlap_mismatch(grains, contacts)}
    result.update(moments)
    result["P_eq7"] = pressure_eq7(z, phi, moments["meanN"], diameter)
    result["wtilde_eq12"] = energy_eq12(z, phi, kappa, moments["Z53t"])
    h32 = np.mean(carrying.overlap ** 1.5) / diameter ** 1.5 if carrying.count else float("nan")
    result["h32"] = float(h32)
    result["h32_identity"] = 3.0 * np.pi / (z * phi * kappa ** 1.5) if z > 0 else float("nan")
    return result


def rattler_mask(grains, contacts, threshold):
    return coordination(grains, force_carrying(contacts, threshold))[3]
