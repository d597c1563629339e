# SPDX-License-Identifier: GPL-2.0-only
"""From run directories to per-state results: every state's dumps are read once and measured. Where a
state's dumps are not there but a reference dataset's states/<stem>.npz is (analysis/isopack_analysis/campaign/export.py), its
results are read from that file instead (doc/analysis.md, "Reference datasets")."""
import os
import zipfile
import zlib
from dataclasses import dataclass, field

import numpy as np

from .. import AnalysisError
from .cycles import branches, pair_set
from .metrics import force_carrying, rattler_mask, state_metrics
from .moduli import MODULI_METRICS, STIFFNESS_COMPONENTS, state_moduli
from .rattlers import TOUCH_TOLERANCE, push_rattlers
from ..io.readers import read_summary_rows, state_paths
from ..io.state import Grains, Material, load_state
from .structure import gap_coordination, pair_correlation, pair_gaps

GAP_RANGE = 0.15         # z(h) for 0 <= h <= GAP_RANGE a
GAP_POINTS = 301
PAIR_RANGE = 3.0         # g(r) up to 3 a (or just under half the box)
PAIR_BIN = 0.005         # g(r) bin width, in a

COMPACT_FORMAT = 1       # layout version of states/<stem>.npz
COMPACT_FIELDS = ("format", "seed", "gap_range", "metric_names", "metric_values", "forces", "pair_r", "pair_g",
                  "z_one", "z_two", "rattler_contacts")
GEOMETRY_FIELDS = ("radii", "positions", "box", "moved", "moved_positions")
INTEGER_METRICS = {"n", "contacts", "network_contacts", "load_bearing_contacts"}
FORCE_GRID = 0.01        # a stored f stays on the side of every multiple of this that its exact value is on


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
    geometry: tuple = None        # (grains, pushed grains) of a reference state: what the PairSets come from
    compact: str = None           # the states/<stem>.npz read instead of the dumps, if any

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
    rows = summary_rows(run_dirs)
    reference_states = prediction_references(rows)
    frictional = frictional_samples(rows)
    gap_grid = make_gap_grid()
    states = [state_result(run_dir, row, gap_grid, (run_dir, row["state"]) in reference_states, seed,
                           frictional[sample_of(run_dir, row)])
              for run_dir, row in rows]
    analysis = Analysis(states, gap_grid, material=_material(states[0].row))
    for state in states:
        analysis.samples.setdefault(state.sample_key, []).append(state)
    for key, members in analysis.samples.items():
        up, down = branches([_branch_entry(s) for s in members])
        analysis.samples[key] = {"up": [e["result"] for e in up], "down": [e["result"] for e in down]}
    return analysis


def summary_rows(run_dirs):
    """(run_dir, summary row) of every state of the runs, in their order."""
    rows = []
    for run_dir in run_dirs:
        if not os.path.isdir(run_dir):
            raise AnalysisError(f"{run_dir}: no such run directory")
        rows += [(run_dir, row) for row in read_summary_rows(run_dir)]
    return rows


def make_gap_grid():
    return np.linspace(0.0, GAP_RANGE, GAP_POINTS)


def sample_of(run_dir, row):
    return run_dir, row["series"], row["sample"]


def frictional_samples(rows):
    """Whether each sample's contacts have a tangential stiffness in the moduli (doc/moduli.md): those of
    a sample cycled with mu > 0. The assembled state is the first state of its sample's cycle, so it
    takes the cycle's friction (A's frictionless assembly is cycled with mu = 0.3, A0's with 0); a sample
    with no cycle state yet is frictional, as the study cycles every series but A0 with mu = 0.3."""
    cycle = {}
    for run_dir, row in rows:
        if row["leg"] != "assemble":
            cycle.setdefault(sample_of(run_dir, row), []).append(row.get("mu", float("nan")))
    return {sample_of(run_dir, row): not all(mu == 0 for mu in cycle.get(sample_of(run_dir, row), [1.0]))
            for run_dir, row in rows}


def _branch_entry(state):
    return {"leg": state.row["leg"], "P": state.row["P"], "phi": state.metrics["phi"],
            "wtilde": state.metrics["wtilde"], "result": state}


def prediction_references(rows):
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


def state_result(run_dir, row, gap_grid, keep_pairs, seed, frictional=True):
    """One state measured from its dumps or, when neither dump is there, read from its states/<stem>.npz.
    `frictional`: whether its contacts have a tangential stiffness in the moduli (frictional_samples)."""
    dumps = state_paths(run_dir, row["state"])
    if any(os.path.isfile(path) for path in dumps):
        return _analyse_state(run_dir, row, gap_grid, keep_pairs, seed, frictional)
    path = compact_path(run_dir, row["state"])
    if not os.path.isfile(path):
        raise AnalysisError(f"{path}: file missing, and no dumps ({', '.join(os.path.basename(p) for p in dumps)}) "
                            "to measure the state from")
    return read_compact(path, row, run_dir, gap_grid, keep_pairs, seed)


def _analyse_state(run_dir, row, gap_grid, keep_pairs, seed, frictional=True):
    grains, contacts = load_state(run_dir, row["state"])
    material = _material(row)
    metrics = state_metrics(grains, contacts, material, pressure=row["P"])
    stiffness_ratio = material.stiffness_ratio if frictional else 0.0    # K_T = alpha_T K_N, or none
    metrics.update(state_moduli(grains, contacts, stiffness_ratio, metrics["threshold"]))
    carrying = force_carrying(contacts, metrics["threshold"])
    diameter = metrics["diameter"]
    forces = carrying.normal_force / metrics["meanN"] if carrying.count else np.zeros(0)
    pair_r, pair_g = _pair_correlation(grains, diameter)
    max_gap = _max_gap(grains, diameter)
    _, _, gap = pair_gaps(grains, max_gap)
    z_one = gap_coordination(gap, grains.count, gap_grid * diameter)
    rng = np.random.default_rng([seed, zlib.crc32(row["state"].encode())])
    rattlers = rattler_mask(grains, contacts, metrics["threshold"])
    pushed_positions, rattler_contacts = push_rattlers(grains, rattlers, rng)
    pushed = Grains(grains.ids, grains.radii, pushed_positions, grains.box)
    _, _, pushed_gap = pair_gaps(pushed, max_gap)
    z_two = gap_coordination(pushed_gap, grains.count, gap_grid * diameter, TOUCH_TOLERANCE * diameter)
    metrics["zI0"] = float(z_one[0])
    metrics["zII0"] = float(z_two[0])
    geometry = (grains, pushed) if keep_pairs else None
    return StateResult(row, run_dir, metrics, forces, pair_r, pair_g, z_one, z_two, rattler_contacts,
                       *_pair_sets(geometry, diameter, material), geometry)


def _max_gap(grains, diameter):
    # GAP_RANGE also bounds the shrinking prediction: it closes gaps up to a [(Phi/Phi0)^(1/3) - 1]
    return min(GAP_RANGE * diameter, 0.49 * float(np.min(grains.box)) - 2.0 * float(np.max(grains.radii)))


def _pair_sets(geometry, diameter, material):
    """PairSets of a prediction reference state on its dumped and on its rattler-pushed positions, made
    from the positions alone so that a dataset's stored positions give the same ones."""
    if geometry is None:
        return None, None
    return tuple(pair_set(grains, *pair_gaps(grains, _max_gap(grains, diameter)), material.plane_modulus)
                 for grains in geometry)


def _pair_correlation(grains, diameter):
    r_max = min(PAIR_RANGE * diameter, 0.499 * float(np.min(grains.box)))
    bins = max(int(round(r_max / (PAIR_BIN * diameter))), 10)
    r, g, _ = pair_correlation(grains, r_max, bins)
    return r / diameter, g


# ---------------------------------------------------------------- states/<stem>.npz of a reference dataset

def compact_path(run_dir, state):
    return os.path.join(run_dir, "states", state + ".npz")


def write_compact(result, path, seed):
    """The state's results as computed from its dumps (f as sorted float16, the rest exact) and, for a
    prediction reference state, the positions its PairSets are made from (doc/analysis.md)."""
    names = sorted(result.metrics)
    fields = {"format": COMPACT_FORMAT, "seed": seed, "gap_range": GAP_RANGE, "metric_names": np.array(names),
              "metric_values": np.array([result.metrics[name] for name in names], float),
              "forces": compact_forces(result.forces), "pair_r": result.pair_r,
              "pair_g": result.pair_g, "z_one": result.z_one, "z_two": result.z_two,
              "rattler_contacts": result.rattler_contacts.astype(np.uint8)}
    if result.geometry is not None:
        grains, pushed = result.geometry
        # pushing moves only rattlers: the other grains of `pushed` are grains' own positions
        moved = np.flatnonzero(np.any(pushed.positions != grains.positions, axis=1))
        fields.update(radii=grains.radii, positions=grains.positions, box=grains.box, moved=moved.astype(np.int32),
                      moved_positions=pushed.positions[moved])
    temporary = path + ".tmp"
    with open(temporary, "wb") as out:
        np.savez_compressed(out, **fields)
    os.replace(temporary, path)    # a dataset never holds half a file


def compact_forces(forces):
    """Sorted f as float16 (relative error below 2^-10 for f > 6e-5, float16's smallest normal number).
    A value that rounding carried across a multiple of FORCE_GRID, or onto one (float16 holds the
    multiples of 0.25 exactly), is moved one step back towards the exact value, so that a histogram on
    edges at such multiples (Fig. 5's are 0.2 apart), however they were rounded, counts as on the exact
    values; this holds up to f = 16, where the float16 step reaches FORCE_GRID."""
    exact = np.sort(forces)
    rounded = exact.astype(np.float16)
    stored = rounded.astype(float)
    crossed = np.floor(stored / FORCE_GRID) != np.floor(exact / FORCE_GRID)
    on_edge = np.abs(stored - FORCE_GRID * np.round(stored / FORCE_GRID)) < 1e-9 * FORCE_GRID
    moved = (crossed | on_edge) & (stored != exact)
    back = np.where(stored[moved] > exact[moved], -np.inf, np.inf).astype(np.float16)
    rounded[moved] = np.nextafter(rounded[moved], back)
    return rounded


def read_compact(path, row, run_dir, gap_grid, keep_pairs, seed):
    fields = _compact_fields(path)
    _check_compact(path, fields, gap_grid, seed)
    metrics = {str(name): int(value) if name in INTEGER_METRICS else float(value)
               for name, value in zip(fields["metric_names"], fields["metric_values"])}
    for name in MODULI_METRICS + STIFFNESS_COMPONENTS:    # a dataset exported before the moduli lacks them
        metrics.setdefault(name, float("nan"))
    geometry = _compact_geometry(path, fields) if keep_pairs else None
    return StateResult(row, run_dir, metrics, fields["forces"].astype(float), fields["pair_r"], fields["pair_g"],
                       fields["z_one"], fields["z_two"], fields["rattler_contacts"].astype(int),
                       *_pair_sets(geometry, metrics["diameter"], _material(row)), geometry, path)


def _compact_fields(path):
    try:
        with np.load(path, allow_pickle=False) as data:
            fields = {name: data[name] for name in data.files}
    except (OSError, ValueError, zipfile.BadZipFile) as error:
        raise AnalysisError(f"{path}: not a readable .npz file ({error})")
    missing = [name for name in COMPACT_FIELDS if name not in fields]
    if missing:
        raise AnalysisError(f"{path}: field '{missing[0]}' missing (has: {' '.join(fields)})")
    return fields


def _check_compact(path, fields, gap_grid, seed):
    """The stored results must be what this analysis would compute: same layout, grid and seed."""
    if int(fields["format"]) != COMPACT_FORMAT:
        raise AnalysisError(f"{path}: layout {int(fields['format'])}, this analysis reads layout {COMPACT_FORMAT}; "
                            "export the dataset again")
    if float(fields["gap_range"]) != gap_grid[-1] or len(fields["z_one"]) != len(gap_grid):
        raise AnalysisError(f"{path}: z(h) on {len(fields['z_one'])} points up to {float(fields['gap_range']):g} a, "
                            f"the analysis uses {len(gap_grid)} up to {gap_grid[-1]:g} a; export the dataset again")
    if int(fields["seed"]) != seed:
        raise AnalysisError(f"{path}: rattlers pushed with --seed {int(fields['seed'])} at export, --seed {seed} "
                            "asked; analyse with that seed or export again from the dumps")


def _compact_geometry(path, fields):
    missing = [name for name in GEOMETRY_FIELDS if name not in fields]
    if missing:
        raise AnalysisError(f"{path}: a prediction reference state (its sample's loosest loading or top state) "
                            f"without '{missing[0]}'; export the sample's whole job again")
    grains = Grains(np.arange(len(fields["radii"])), fields["radii"], fields["positions"], fields["box"])
    pushed_positions = grains.positions.copy()
    pushed_positions[fields["moved"]] = fields["moved_positions"]
    return grains, Grains(grains.ids, grains.radii, pushed_positions, grains.box)
