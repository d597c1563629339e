"""From run directories to per-state results: every state's dumps are read once and measured."""
import os
import zlib
from dataclasses import dataclass, field

import numpy as np

from . import AnalysisError
from .cycles import branches, pair_set
from .metrics import force_carrying, rattler_mask, state_metrics
from .rattlers import TOUCH_TOLERANCE, push_rattlers
from .readers import read_summary
from .state import Grains, Material, load_state
from .structure import gap_coordination, pair_correlation, pair_gaps

GAP_RANGE = 0.15         # z(h) for 0 <= h <= GAP_RANGE a
GAP_POINTS = 301
PAIR_RANGE = 3.0         # g(r) up to 3 a (or just under half the box)
PAIR_BIN = 0.005         # g(r) bin width, in a


@dataclass
class StateResult:
    row: dict                     # the summary.tsv row
    run_dir: str
    metrics: dict                 # recomputed from the dumps
    forces: np.ndarray            # f = N/<N> of force-carrying contacts
    pair_r: np.ndarray            # g(r) abscissae, in a
    pair_g: np.ndarray
    z_one: np.ndarray             # z_I(h) on Analysis.gap_grid
    z_two: np.ndarray             # z_II(h), rattlers pushed
    rattler_contacts: np.ndarray  # contacts of each pushed rattler
    pairs: object = None          # PairSet, kept for the prediction reference states
    pushed_pairs: object = None   # the same after pushing the rattlers

    @property
    def sample_key(self):
        return (self.run_dir, self.row["series"], self.row["sample"])

    def value(self, name):
        return self.metrics[name] if name in self.metrics else self.row.get(name, float("nan"))


@dataclass
class Analysis:
    states: list
    gap_grid: np.ndarray          # h / a
    samples: dict = field(default_factory=dict)    # sample key -> {"up": [...], "down": [...]}
    material: Material = None

    def series_names(self):
        names = []
        for state in self.states:
            if state.row["series"] not in names:
                names.append(state.row["series"])
        return names

    def samples_of(self, series):
        return [branches for key, branches in self.samples.items() if key[1] == series]


def analyse_runs(run_dirs, seed=1):
    rows = []
    for run_dir in run_dirs:
        if not os.path.isdir(run_dir):
            raise AnalysisError(f"{run_dir}: no such run directory")
        rows += [(run_dir, row) for row in read_summary(run_dir)]
    reference_states = _prediction_references(rows)
    gap_grid = np.linspace(0.0, GAP_RANGE, GAP_POINTS)
    states = [_analyse_state(run_dir, row, gap_grid, (run_dir, row["state"]) in reference_states, seed)
              for run_dir, row in rows]
    analysis = Analysis(states, gap_grid, material=_material(states[0].row))
    for state in states:
        analysis.samples.setdefault(state.sample_key, []).append(state)
    for key, members in analysis.samples.items():
        up, down = branches([_branch_entry(s) for s in members])
        analysis.samples[key] = {"up": [e["result"] for e in up], "down": [e["result"] for e in down]}
    return analysis


def _branch_entry(state):
    return {"leg": state.row["leg"], "P": state.row["P"], "phi": state.metrics["phi"],
            "wtilde": state.metrics["wtilde"], "result": state}


def _prediction_references(rows):
    """States whose pair distances the predictions need: each sample's loosest loading state and its
    top state."""
    by_sample = {}
    for run_dir, row in rows:
        by_sample.setdefault((run_dir, row["series"], row["sample"]), []).append(
            {"leg": row["leg"], "P": row["P"], "state": row["state"]})
    wanted = set()
    for (run_dir, _, _), members in by_sample.items():
        up, _ = branches(members)
        if up:
            wanted.add((run_dir, up[0]["state"]))
            wanted.add((run_dir, up[-1]["state"]))
    return wanted


def _material(row):
    return Material(row["E"], row["nu"])


def _analyse_state(run_dir, row, gap_grid, keep_pairs, seed):
    grains, contacts = load_state(run_dir, row["state"])
    material = _material(row)
    metrics = state_metrics(grains, contacts, material, pressure=row["P"])
    carrying = force_carrying(contacts, metrics["threshold"])
    diameter = metrics["diameter"]
    forces = carrying.normal_force / metrics["meanN"] if carrying.count else np.zeros(0)
    pair_r, pair_g = _pair_correlation(grains, diameter)
    # GAP_RANGE also bounds the shrinking prediction: it closes gaps up to a [(Phi/Phi0)^(1/3) - 1]
    max_gap = min(GAP_RANGE * diameter, 0.49 * float(np.min(grains.box)) - 2.0 * float(np.max(grains.radii)))
    i, j, gap = pair_gaps(grains, max_gap)
    z_one = gap_coordination(gap, grains.count, gap_grid * diameter)
    rng = np.random.default_rng([seed, zlib.crc32(row["state"].encode())])
    rattlers = rattler_mask(grains, contacts, metrics["threshold"])
    pushed_positions, rattler_contacts = push_rattlers(grains, rattlers, rng)
    pushed = Grains(grains.ids, grains.radii, pushed_positions, grains.box)
    pushed_i, pushed_j, pushed_gap = pair_gaps(pushed, max_gap)
    z_two = gap_coordination(pushed_gap, grains.count, gap_grid * diameter, TOUCH_TOLERANCE * diameter)
    metrics["zI0"] = float(z_one[0])
    metrics["zII0"] = float(z_two[0])
    pairs = pushed_pairs = None
    if keep_pairs:
        pairs = pair_set(grains, i, j, gap, material.plane_modulus)
        pushed_pairs = pair_set(pushed, pushed_i, pushed_j, pushed_gap, material.plane_modulus)
    return StateResult(row, run_dir, metrics, forces, pair_r, pair_g, z_one, z_two, rattler_contacts, pairs,
                       pushed_pairs)


def _pair_correlation(grains, diameter):
    r_max = min(PAIR_RANGE * diameter, 0.499 * float(np.min(grains.box)))
    bins = max(int(round(r_max / (PAIR_BIN * diameter))), 10)
    r, g, _ = pair_correlation(grains, r_max, bins)
    return r / diameter, g
