# SPDX-License-Identifier: GPL-2.0-only
"""Stress paths run from recorded isotropic states (doc/analysis.md, "Stress paths"): the rows of RUN/paths.tsv
(io.paths_table) as curves, the peak and critical-state measures, friction and dilatancy angles, K0 and
Jaky's law, and the stress and Phi of a recorded state recomputed from its dumps. The tables are
report.path_tables', the figures report.path_figures', the report report.path_report's.
"""
import os
from dataclasses import dataclass

import numpy as np

from .. import AnalysisError
from .cycles import pressure_key, sample_average
from .fabric import fabric_of_state
from .metrics import FORCE_TOLERANCE, coordination, force_carrying, solid_fraction
from ..io.readers import CONTACT_REQUIRED, GRAIN_REQUIRED, read_dump, state_paths
from ..io.state import contacts_from_snapshot, grains_from_snapshot
from ..io.paths_table import read_paths
from ..io.summary import PATHS_COLUMNS

STRESS_COMPONENTS = ("xx", "yy", "zz", "yz", "xz", "xy")          # Voigt order of paths.tsv
VOIGT_INDICES = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))  # sigma_ab = sum r_a F_b (LAMMPS's virial)
DEFAULT_WINDOW = 1.0 / 3.0       # the critical state: the last third of the strain range
STRAIN_OF_PATH = {"triaxial": "strain_z", "shear": "gamma_xy"}


@dataclass
class Curve:
    """One sample's path at one inertia number: every column of its rows as an array, by record index."""
    run_dir: str
    series: str
    sample: int
    path: str
    inertia: float
    columns: dict

    def __getitem__(self, name):
        return self.columns[name]

    def __len__(self):
        return len(self.columns["index"])

    @property
    def group(self):
        """What samples are averaged over: series, path and inertia number."""
        return self.series, self.path, self.inertia


def path_curves(rows, run_dir):
    """Rows grouped into curves per (series, sample, path, I), each ordered by its record index."""
    grouped = {}
    for row in rows:
        grouped.setdefault((row["series"], row["sample"], row["path"], pressure_key(row["I"])), []).append(row)
    curves = []
    for (series, sample, path, inertia), members in grouped.items():
        members = sorted(members, key=lambda row: row["index"])
        columns = {name: np.array([row[name] for row in members]) for name in PATHS_COLUMNS}
        curves.append(Curve(run_dir, series, sample, path, inertia, columns))
    return curves


def read_curves(run_dirs):
    """Curves of every run's paths.tsv (samples of different runs are different samples)."""
    return [curve for run_dir in run_dirs for curve in path_curves(read_paths(run_dir), run_dir)]


# ---------------------------------------------------------------- measures along a curve

def strain_of(curve):
    """The path's abscissa: epsilon_axial = strain_z (triaxial), gamma = gamma_xy (shear), sigma_zz target
    (oedometric)."""
    return curve[STRAIN_OF_PATH.get(curve.path, "control")]


def stress_ratio(curve):
    return curve["q"] / curve["p"]


def triaxial_deviator(curve):
    """q_tx = sigma_zz - (sigma_xx + sigma_yy)/2 (axial minus mean lateral)."""
    return curve["sigma_zz"] - lateral_stress(curve)


def lateral_stress(curve):
    return 0.5 * (curve["sigma_xx"] + curve["sigma_yy"])


def shear_friction(curve):
    """mu* = -sigma_xy/sigma_yy x sign(I): paths.tsv holds the pressure tensor (minus the stress), so a
    positive shear rate gives sigma_xy < 0 and mu* > 0; a negative I (shear the other way) flips it back."""
    direction = -1.0 if curve.inertia < 0 else 1.0
    return -curve["sigma_xy"] / curve["sigma_yy"] * direction


def friction_measure(curve):
    """What the peak and the critical state are of: q/p (triaxial), mu* (shear)."""
    return shear_friction(curve) if curve.path == "shear" else stress_ratio(curve)


def mobilised_sin_phi(curve):
    """sin phi = (sigma_1 - sigma_3)/(sigma_1 + sigma_3), sigma_1 = sigma_zz, sigma_3 the mean lateral stress."""
    lateral = lateral_stress(curve)
    return (curve["sigma_zz"] - lateral) / (curve["sigma_zz"] + lateral)


def friction_angle(curve):
    """Mobilised friction angle, degrees: arcsin of mobilised_sin_phi (triaxial), arctan mu* (shear)."""
    if curve.path == "shear":
        return np.degrees(np.arctan(shear_friction(curve)))
    return _arcsin_degrees(mobilised_sin_phi(curve))


def _arcsin_degrees(values):
    with np.errstate(invalid="ignore"):
        return np.degrees(np.arcsin(values))    # nan where |value| > 1


def derivative(values, abscissa):
    """d values / d abscissa by finite differences (numpy.gradient, second order inside); nan when the
    curve has fewer than two distinct abscissae."""
    if len(abscissa) < 2 or np.any(np.diff(abscissa) == 0):
        return np.full(len(values), np.nan)
    return np.gradient(values, abscissa)


def dilatancy(curve):
    """Triaxial: d eps_v / d eps_axial (negative while the sample dilates, strains compression positive).
    Shear: -d eps_yy / d gamma (positive while it dilates)."""
    if curve.path == "shear":
        return -derivative(curve["strain_y"], curve["gamma_xy"])
    return derivative(curve["strain_v"], curve["strain_z"])


def dilatancy_angle(curve):
    """psi, degrees, positive for dilation: sin psi = -d eps_v/d eps_1 (triaxial), tan psi = -d eps_yy/d gamma
    (shear)."""
    if curve.path == "shear":
        return np.degrees(np.arctan(dilatancy(curve)))
    return _arcsin_degrees(-dilatancy(curve))


def peak(curve):
    """The state of largest q/p (triaxial) or mu* (shear): its value, strain, friction and dilatancy angles."""
    measure = friction_measure(curve)
    k = int(np.nanargmax(measure))
    return {"value": float(measure[k]), "strain": float(strain_of(curve)[k]),
            "phi_angle": float(friction_angle(curve)[k]), "psi": float(dilatancy_angle(curve)[k])}


def window_mask(strain, window=DEFAULT_WINDOW):
    """The last `window` fraction of the strain range: strain >= max - window (max - min)."""
    if not 0.0 < window <= 1.0:
        raise AnalysisError(f"window {window}: expected a fraction of the strain range in (0, 1]")
    low, high = np.min(strain), np.max(strain)
    return strain >= high - window * (high - low)


def critical_state(curve, window=DEFAULT_WINDOW):
    """Mean and sd over the window (window_mask) of q/p or mu*, the friction angle, Phi, z*, anisotropy and
    the dilatancy; with the window's strain bounds and number of states."""
    strain = strain_of(curve)
    inside = window_mask(strain, window)
    series = {"value": friction_measure(curve), "phi_angle": friction_angle(curve), "phi": curve["phi"],
              "zstar": curve["zstar"], "anisotropy": curve["anisotropy"], "dilatancy": dilatancy(curve)}
    result = {name: sample_average(values[inside]) for name, values in series.items()}
    result.update(window=(float(np.min(strain[inside])), float(np.max(strain))), states=int(np.sum(inside)))
    return result


def loading_unloading(curve):
    """Oedometric branches by record index: loading up to the largest axial target (included), unloading
    after it."""
    top = int(np.argmax(curve["control"]))
    order = np.arange(len(curve))
    return order <= top, order > top


def earth_pressure_ratio(curve):
    """K0 = sigma_lateral/sigma_axial, sigma_lateral = (sigma_xx + sigma_yy)/2, per state."""
    return lateral_stress(curve) / curve["sigma_zz"]


def jaky(phi_degrees):
    """Jaky's empirical K0 = 1 - sin phi (reported next to the measured K0, not fitted)."""
    return 1.0 - np.sin(np.radians(phi_degrees))


# ---------------------------------------------------------------- averages over samples

def groups(curves, path):
    """The curves of one path by (series, path, I), in the order met."""
    grouped = {}
    for curve in curves:
        if curve.path == path:
            grouped.setdefault(curve.group, []).append(curve)
    return grouped


def average_at_controls(curves, values_of, mask_of=None):
    """Mean and sd over samples at matching control values (equal to 4 significant digits, the key of
    cycles.pressure_key): control values, means, sds, sample counts, sorted by control value."""
    by_control = {}
    for curve in curves:
        values = values_of(curve)
        keep = np.ones(len(curve), bool) if mask_of is None else mask_of(curve)
        for control, value in zip(curve["control"][keep], values[keep]):
            by_control.setdefault(pressure_key(control), []).append(value)
    controls = sorted(by_control)
    stats = np.array([sample_average(by_control[c]) for c in controls]).reshape(-1, 2)
    counts = np.array([np.count_nonzero(np.isfinite(by_control[c])) for c in controls])
    return np.array(controls), stats[:, 0], stats[:, 1], counts


def group_summary(members, window=DEFAULT_WINDOW):
    """Per-sample peak and critical values of one (series, path, I) group averaged over its samples."""
    peaks = [peak(curve) for curve in members]
    criticals = [critical_state(curve, window) for curve in members]
    summary = {"samples": len(members), "window": (min(c["window"][0] for c in criticals),
                                                    max(c["window"][1] for c in criticals))}
    for name in ("value", "strain", "phi_angle", "psi"):
        summary["peak_" + name] = sample_average([p[name] for p in peaks])
    for name in ("value", "phi_angle", "phi", "zstar", "anisotropy", "dilatancy"):
        summary["critical_" + name] = sample_average([c[name][0] for c in criticals])
    summary["tested"] = int(sum(np.sum(curve["tested"] == 1) for curve in members))
    summary["states"] = int(sum(len(curve) for curve in members))
    return summary


def series_friction_angles(curves, window=DEFAULT_WINDOW):
    """Triaxial peak and critical friction angles per series (mean over its samples and inertia numbers):
    the phi of Jaky's law for the oedometric rows of the same series."""
    angles = {}
    for (series, _, _), members in groups(curves, "triaxial").items():
        entry = angles.setdefault(series, {"peak": [], "critical": []})
        entry["peak"] += [peak(curve)["phi_angle"] for curve in members]
        entry["critical"] += [critical_state(curve, window)["phi_angle"][0] for curve in members]
    return {series: {kind: sample_average(values)[0] for kind, values in entry.items()}
            for series, entry in angles.items()}


# ---------------------------------------------------------------- recomputation from the dumps

def load_path_state(run_dir, state):
    """Grains, contacts and contact normals n (from batom2 to batom1) of one recorded state; the box may be
    tilted (a sheared cell)."""
    grains_path, contacts_path = state_paths(run_dir, state)
    grain_dump = read_dump(grains_path, GRAIN_REQUIRED + ["mass", "vx", "vy", "vz"], tilted=True)
    contact_dump = read_dump(contacts_path, CONTACT_REQUIRED + ["nx", "ny", "nz"], tilted=True)
    grains = grains_from_snapshot(grain_dump)
    if grains.count == 0:
        raise AnalysisError(f"{grain_dump.path}: no grains")
    contacts = contacts_from_snapshot(contact_dump, grains)
    normals = np.column_stack([contact_dump.column(c) for c in ("nx", "ny", "nz")]).reshape(-1, 3)
    return grains, contacts, normals


def stress_tensor(grains, contacts, normals):
    """sigma = (sum_grains m v (x) v + sum_contacts r (x) F)/V, compression positive as LAMMPS's pressure
    tensor: r = x_1 - x_2 = n (R_1 + R_2 - h) (exact for spheres, whatever the box and its tilt), F the
    force on batom1, (N + N_v) n + T; V = Lx Ly Lz (a tilt keeps the volume). sigma_ab = sum r_a F_b, as
    LAMMPS's virial tallies it (xy = r_x F_y)."""
    distance = grains.radii[contacts.i] + grains.radii[contacts.j] - contacts.overlap
    branch = normals * distance[:, None]
    force = normals * (contacts.normal_force + contacts.viscous_force)[:, None] + contacts.tangential
    tensor = np.einsum("ca,cb->ab", branch, force)
    if grains.masses is not None and grains.velocities is not None:
        tensor += np.einsum("g,ga,gb->ab", grains.masses, grains.velocities, grains.velocities)
    return tensor / grains.volume


def invariants(tensor):
    """p = tr/3 and q = sqrt(3 J2), J2 = s:s/2 with s the deviator."""
    mean = np.trace(tensor) / 3.0
    deviator = tensor - mean * np.eye(3)
    return float(mean), float(np.sqrt(1.5 * np.sum(deviator * deviator)))


def recompute_stress_and_packing(run_dir, state, pressure):
    """sigma_* (paths.tsv's Voigt order), p, q, phi, z, zstar, x0 of one recorded state from its dumps;
    rattlers and force-carrying contacts by metrics' rule (N > 1e-4 P a^2, P the row's P)."""
    grains, contacts, normals = load_path_state(run_dir, state)
    tensor = stress_tensor(grains, contacts, normals)
    result = {f"sigma_{name}": float(tensor[a, b]) for name, (a, b) in zip(STRESS_COMPONENTS, VOIGT_INDICES)}
    result["p"], result["q"] = invariants(tensor)
    threshold = FORCE_TOLERANCE * pressure * grains.mean_diameter ** 2
    result["z"], result["x0"], result["zstar"], _ = coordination(grains, force_carrying(contacts, threshold))
    result["phi"] = solid_fraction(grains)
    return result


def recompute_state(run_dir, state, pressure):
    """recompute_stress_and_packing and the fabric of the force-carrying contacts, as the decks' compute
    contact/fabric measures it (its default threshold: 1e-4 a^2 times the measured contact pressure)."""
    result = recompute_stress_and_packing(run_dir, state, pressure)
    grains, contacts, _ = load_path_state(run_dir, state)
    result.update({f"fabric_{name}": value for name, value in fabric_of_state(grains, contacts).items()})
    return result


def dump_check(rows, run_dir):
    """Largest |recomputed - paths.tsv| of the stress components over p, and of phi, over the rows whose
    dumps are in the run; None when none is."""
    stress_error, phi_error, checked = 0.0, 0.0, 0
    for row in rows:
        if not all(os.path.isfile(path) for path in state_paths(run_dir, row["state"])):
            continue
        recomputed = recompute_stress_and_packing(run_dir, row["state"], row["P"])
        stress_error = max(stress_error, max(abs(recomputed[f"sigma_{c}"] - row[f"sigma_{c}"]) / abs(row["p"])
                                             for c in STRESS_COMPONENTS))
        phi_error = max(phi_error, abs(recomputed["phi"] - row["phi"]))
        checked += 1
    return (stress_error, phi_error, checked) if checked else None


