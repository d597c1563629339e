# SPDX-License-Identifier: GPL-2.0-only
"""x0 and z* under a stricter backbone rule: grains with fewer than k force-carrying contacts removed
recursively (a removed grain's contacts no longer count for its neighbours).

k = 1 is the project's definition (doc/model.md section 6: a rattler carries no force) and must give
compute packing's x0 and z*. k = 3 also removes the grains held by two contacts, which friction can
balance only when the two contacts are nearly opposite (within twice the friction angle): a way some
authors count rattlers in frictional packings. The command answers whether the rattler fraction of a
frictional state depends on which rule is used (doc/validation.md, "x0 and the backbone rule").

For a state of a dataset (states/<state>.npz with positions: the assembled and the top states) the
contacts are recomputed from the positions with the Hertz law; in a run directory the contact dump's
elastic normal forces are used.
"""
import os

import numpy as np

from .. import AnalysisError
from .cycles import sample_average
from .metrics import FORCE_TOLERANCE, force_carrying, hertz_normal_force
from ..io.readers import read_summary_rows, state_paths
from ..io.state import Grains, Material, load_state
from .structure import pair_gaps


def contacts_from_positions(grains, plane_modulus):
    """Pairs (i, j) in contact and their elastic normal forces, from overlaps of the positions."""
    i, j, gap = pair_gaps(grains, 0.0)
    touching = gap < 0.0
    i, j, overlap = i[touching], j[touching], -gap[touching]
    effective_radius = grains.radii[i] * grains.radii[j] / (grains.radii[i] + grains.radii[j])
    return i, j, hertz_normal_force(plane_modulus, effective_radius, overlap)


def backbone(i, j, grain_count, min_contacts):
    """Mask of the grains left once every grain with fewer than `min_contacts` contacts among the
    remaining grains has been removed, repeatedly (contacts given as the pairs i, j)."""
    kept = np.ones(grain_count, bool)
    while True:
        both = kept[i] & kept[j]
        contacts = np.bincount(i[both], minlength=grain_count) + np.bincount(j[both], minlength=grain_count)
        removed = kept & (contacts < min_contacts)
        if not np.any(removed):
            return kept
        kept &= ~removed


def backbone_coordination(i, j, grain_count, min_contacts):
    """x0 (fraction of grains outside the backbone) and z* = 2 N_c / (backbone grains)."""
    kept = backbone(i, j, grain_count, min_contacts)
    backbone_contacts = np.count_nonzero(kept[i] & kept[j])
    size = np.count_nonzero(kept)
    return 1.0 - size / grain_count, (2.0 * backbone_contacts / size if size else float("nan"))


def state_contacts(run_dir, row, threshold=FORCE_TOLERANCE):
    """Contacts of one state (pairs i, j) whose elastic normal force exceeds `threshold` P a^2, and its
    grain count; None when the state kept neither dumps nor positions."""
    if any(os.path.isfile(path) for path in state_paths(run_dir, row["state"])):
        grains, contacts = load_state(run_dir, row["state"])
        carrying = force_carrying(contacts, threshold * row["P"] * grains.mean_diameter ** 2)
        return carrying.i, carrying.j, grains.count
    path = os.path.join(run_dir, "states", row["state"] + ".npz")
    if not os.path.isfile(path):
        return None
    with np.load(path, allow_pickle=False) as data:
        if "positions" not in data.files:
            return None
        grains = Grains(np.arange(len(data["radii"])), data["radii"], np.mod(data["positions"], data["box"]),
                        data["box"])
    i, j, normal_force = contacts_from_positions(grains, Material(row["E"], row["nu"]).plane_modulus)
    carrying = normal_force > threshold * row["P"] * grains.mean_diameter ** 2
    return i[carrying], j[carrying], grains.count


def rule_table(run_dir, state="00-assemble", series=None, rules=(1, 3), threshold=FORCE_TOLERANCE):
    """Rows (series, samples, then x0 and z* as (mean, sd) for each rule) over the equilibrated states
    whose name ends in `state` (one per sample)."""
    rows = [row for row in read_summary_rows(run_dir) if row["state"].endswith("-" + state) and row["equilibrated"]]
    names = [name for name in dict.fromkeys(row["series"] for row in rows) if series is None or name in series]
    table = []
    for name in names:
        measured = [state_contacts(run_dir, row, threshold) for row in rows if row["series"] == name]
        measured = [contacts for contacts in measured if contacts is not None]
        if not measured:
            continue
        per_rule = []
        for rule in rules:
            values = np.array([backbone_coordination(i, j, count, rule) for i, j, count in measured])
            per_rule.append((sample_average(values[:, 0]), sample_average(values[:, 1])))
        table.append((name, len(measured), per_rule))
    if not table:
        raise AnalysisError(f"{run_dir}: no equilibrated state '*-{state}' with dumps or stored positions")
    return table
