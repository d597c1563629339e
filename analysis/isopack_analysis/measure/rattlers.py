# SPDX-License-Identifier: GPL-2.0-only
"""Pushing rattlers against the backbone (paper II section II D, z_II(h)).

Each rattler is moved, with all other grains fixed, along a random direction u until it touches a
first grain (slide), then rolled on that grain (its centre on the sphere of radius R_i + R_k) in the
direction of u until it touches a second, then rolled on both (its centre on the circle where the two
spheres meet) in the direction that advances along u until it touches a third. Every move stops at the
first new contact along the path, found in closed form, so no overlap is ever created. A roll that
meets nothing over a full turn (a very loose cage) restarts from the current contacts with a new
random direction. Rattlers are pushed one after the other; a pushed rattler is an obstacle for the
following ones (inter-rattler contacts are possible, as in the paper).
"""
import numpy as np

from .. import AnalysisError
from ..io.state import wrap

TOUCH_TOLERANCE = 1e-9    # gaps below this fraction of the mean diameter are contacts
MAX_ATTEMPTS = 50


def push_rattlers(grains, rattlers, rng, tolerance=TOUCH_TOLERANCE):
    """Positions after pushing every grain flagged in `rattlers`; also the contact count of each."""
    positions = grains.positions.copy()
    diameter = grains.mean_diameter
    reach = 2.0 * float(np.max(grains.radii)) + 2.0 * diameter
    contact_counts = []
    for index in np.flatnonzero(rattlers):
        offsets, radii_sum = _obstacles(grains, positions, index, reach)
        move, touching = push_one(offsets, radii_sum, rng, tolerance * diameter)
        positions[index] = wrap(positions[index] + move, grains.box)
        contact_counts.append(len(touching))
    return positions, np.array(contact_counts, int)


def _obstacles(grains, positions, index, reach):
    """Displacements from grain `index` to every other grain (all periodic images within reach)
    and the contact distances R_index + R_k."""
    others = np.arange(grains.count) != index
    delta = grains.minimum_image(positions[others] - positions[index])
    radii = grains.radii[others]
    if reach > 0.5 * float(np.min(grains.box)):
        shifts = np.array([[a, b, c] for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)]) * grains.box
        delta = (delta[None, :, :] + shifts[:, None, :]).reshape(-1, 3)
        radii = np.tile(radii, len(shifts))
    near = np.linalg.norm(delta, axis=1) < reach
    return delta[near], radii[near] + grains.radii[index]


def push_one(offsets, radii_sum, rng, tolerance):
    """Displacement of one grain at the origin pushed until it touches three obstacles (centres at
    `offsets`, contact distances `radii_sum`), and the indices of the obstacles it touches.
    A grain starting with a tiny overlap (a contact below the force threshold) keeps that distance."""
    contact_distance = np.minimum(radii_sum, np.linalg.norm(offsets, axis=1))
    position = np.zeros(3)
    direction = _random_unit(rng)
    for _ in range(MAX_ATTEMPTS):
        touching = _touching(position, offsets, contact_distance, tolerance)
        if len(touching) >= 3:
            return position, touching
        new_position = _advance(position, direction, touching, offsets, contact_distance)
        if new_position is None and len(touching) == 2:
            new_position = _roll_off_second(position, rng, touching, offsets, contact_distance)
        if new_position is None:
            direction = _random_unit(rng)
            continue
        _check_no_overlap(new_position, offsets, contact_distance, tolerance)
        position = new_position
    raise AnalysisError(f"rattler pushing: no third contact after {MAX_ATTEMPTS} attempts (empty cage?)")


def _roll_off_second(position, rng, touching, offsets, contact_distance):
    """Free turn about two contacts: roll on the first, away from the second, in a random plane."""
    centre, radius = offsets[touching[0]], contact_distance[touching[0]]
    radial = (position - centre) / radius
    away = position - offsets[touching[1]]
    tangent = _perpendicular_part(away / np.linalg.norm(away) + 0.5 * _random_unit(rng), radial)
    if tangent is None or tangent @ away <= 0:
        return None
    return _roll(centre, radius, radial, tangent, touching[:1], offsets, contact_distance)


def _check_no_overlap(position, offsets, contact_distance, tolerance):
    gap = np.linalg.norm(offsets - position, axis=1) - contact_distance
    if np.min(gap) < -tolerance:
        raise AnalysisError(f"rattler pushing created an overlap of {-np.min(gap):.3g} (a bug)")


def _touching(position, offsets, contact_distance, tolerance):
    gap = np.linalg.norm(offsets - position, axis=1) - contact_distance
    return list(np.flatnonzero(gap < tolerance))


def _advance(position, direction, touching, offsets, contact_distance):
    if len(touching) == 0:
        return _slide(position, direction, offsets, contact_distance)
    if len(touching) == 1:
        centre = offsets[touching[0]]
        radius = contact_distance[touching[0]]
        radial = (position - centre) / np.linalg.norm(position - centre)
        tangent = _perpendicular_part(direction, radial)
        if tangent is None:
            return None
        return _roll(centre, radius, radial, tangent, touching, offsets, contact_distance)
    circle = _two_sphere_circle(position, direction, offsets[touching[:2]], contact_distance[touching[:2]])
    if circle is None:
        return None
    return _roll(*circle, touching, offsets, contact_distance)


def _slide(position, direction, offsets, contact_distance):
    """Move along `direction` to the first contact: |x + t u - d_k| = rho_k, smallest t > 0."""
    w = offsets - position
    b = w @ direction
    disc = b ** 2 - (np.sum(w ** 2, axis=1) - contact_distance ** 2)
    ahead = (b > 0) & (disc >= 0)
    if not np.any(ahead):
        return None
    t = b[ahead] - np.sqrt(disc[ahead])
    return position + np.min(t) * direction


def _roll(centre, radius, e1, e2, touching, offsets, contact_distance):
    """Move along x(t) = centre + radius (cos t e1 + sin t e2), t in (0, 2 pi), to the first angle at
    which the grain enters contact with an obstacle not yet touched."""
    g = centre - offsets
    a = 2.0 * radius * (g @ e1)
    b = 2.0 * radius * (g @ e2)
    c = contact_distance ** 2 - np.sum(g ** 2, axis=1) - radius ** 2
    amplitude = np.hypot(a, b)
    candidates = np.ones(len(offsets), bool)
    candidates[touching] = False
    candidates &= amplitude >= np.abs(c)
    if not np.any(candidates):
        return None
    phase = np.arctan2(b[candidates], a[candidates])
    spread = np.arccos(np.clip(c[candidates] / amplitude[candidates], -1.0, 1.0))
    # F(t) = a cos t + b sin t - c is |x - d_k|^2 - rho_k^2; F decreases through zero at t = phase + spread
    entering = np.mod(phase + spread, 2.0 * np.pi)
    entering[entering < 1e-12] += 2.0 * np.pi
    angle = np.min(entering)
    if angle >= 2.0 * np.pi:
        return None
    return centre + radius * (np.cos(angle) * e1 + np.sin(angle) * e2)


def _two_sphere_circle(position, direction, centres, radii):
    """Circle of the points at distance radii[0] from centres[0] and radii[1] from centres[1],
    parametrised from the current position, oriented so the motion advances along `direction`."""
    axis = centres[1] - centres[0]
    separation = np.linalg.norm(axis)
    axis /= separation
    along = (separation ** 2 + radii[0] ** 2 - radii[1] ** 2) / (2.0 * separation)
    radius_sq = radii[0] ** 2 - along ** 2
    if radius_sq <= 0:
        return None
    centre = centres[0] + along * axis
    radial = _perpendicular_part(position - centre, axis)
    if radial is None:
        return None
    tangent = np.cross(axis, radial)
    if tangent @ direction < 0:
        tangent = -tangent
    return centre, np.sqrt(radius_sq), radial, tangent


def _perpendicular_part(vector, unit):
    part = vector - (vector @ unit) * unit
    size = np.linalg.norm(part)
    if size < 1e-12 * max(np.linalg.norm(vector), 1e-300):
        return None
    return part / size


def _random_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)
