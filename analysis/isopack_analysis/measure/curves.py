# SPDX-License-Identifier: GPL-2.0-only
"""Sample averages along the cycle: what the figures and tables plot (mean, one standard deviation)."""
import numpy as np

from .cycles import (energy_balance, homogeneous_prediction, irreversible_compaction, pressure_key,
                     sample_average)


def _collect(pairs):
    """{pressure key: [values...]} -> rising P, means, deviations."""
    keys = sorted(pairs)
    stats = [sample_average(pairs[k]) for k in keys]
    return np.array(keys), np.array([s[0] for s in stats]), np.array([s[1] for s in stats])


def curve(analysis, series, branch, getter):
    """getter(state) averaged over the samples of `series` at each pressure of `branch`."""
    values = {}
    for sample in analysis.samples_of(series):
        for state in sample[branch]:
            values.setdefault(pressure_key(state.row["P"]), []).append(getter(state))
    return _collect(values)


def metric(name):
    return lambda state: state.value(name)


def compaction_curve(analysis, series):
    values = {}
    for sample in analysis.samples_of(series):
        pressures, dphi, _ = irreversible_compaction(_entries(sample["up"]), _entries(sample["down"]))
        for p, d in zip(pressures, dphi):
            values.setdefault(p, []).append(d)
    return _collect(values)


def energy_balances(analysis, series):
    results = []
    for sample in analysis.samples_of(series):
        balance = energy_balance(_entries(sample["up"]), _entries(sample["down"]),
                                 analysis.material.plane_modulus)
        if balance is not None:
            results.append(balance)
    return results


def _entries(states):
    return [{"P": s.row["P"], "phi": s.metrics["phi"], "wtilde": s.metrics["wtilde"]} for s in states]


def shrinking_prediction(analysis, series, pushed=False):
    """Section III D on loading: per sample, distances of the loosest state scaled to the Phi of each
    loading state; returns rising P, and mean/std of measured Phi, predicted z and predicted P."""
    return _prediction(analysis, series, "up", pushed)


def expansion_prediction(analysis, series):
    """Section III D on unloading: distances of the top state expanded to the Phi of each unloading state."""
    return _prediction(analysis, series, "down", False)


def _prediction(analysis, series, branch, pushed):
    phi, z, pressure = {}, {}, {}
    for sample in analysis.samples_of(series):
        states = sample[branch]
        if not states:
            continue
        reference = sample["up"][0] if branch == "up" else sample["up"][-1]
        pairs = reference.pushed_pairs if pushed else reference.pairs
        if pairs is None:
            continue
        phis = np.array([s.metrics["phi"] for s in states])
        z_pred, p_pred = homogeneous_prediction(pairs, reference.metrics["phi"], phis)
        for state, f, zp, pp in zip(states, phis, z_pred, p_pred):
            key = pressure_key(state.row["P"])
            phi.setdefault(key, []).append(f)
            z.setdefault(key, []).append(zp)
            pressure.setdefault(key, []).append(pp)
    keys, phi_mean, phi_std = _collect(phi)
    _, z_mean, z_std = _collect(z)
    _, p_mean, p_std = _collect(pressure)
    return {"P": keys, "phi": phi_mean, "phi_std": phi_std, "z": z_mean, "z_std": z_std,
            "P_pred": p_mean, "P_pred_std": p_std}


def pooled_forces(analysis, series, pressure):
    key = pressure_key(pressure)
    arrays = [s.forces for sample in analysis.samples_of(series) for s in sample["up"]
              if pressure_key(s.row["P"]) == key]
    return np.concatenate(arrays) if arrays else np.zeros(0)


def mean_profile(analysis, series, pressure, attribute):
    """Sample mean of an array attribute (g(r), z_I, z_II) at one loading pressure, truncated to the
    shortest; also the mean Phi and the mean Phi of the loosest loading state (Phi0)."""
    key = pressure_key(pressure)
    arrays, phis, phi0 = [], [], []
    for sample in analysis.samples_of(series):
        for state in sample["up"]:
            if pressure_key(state.row["P"]) == key:
                arrays.append(getattr(state, attribute))
                phis.append(state.metrics["phi"])
                phi0.append(sample["up"][0].metrics["phi"])
    if not arrays:
        return None
    length = min(len(a) for a in arrays)
    return np.mean([a[:length] for a in arrays], axis=0), float(np.mean(phis)), float(np.mean(phi0))


def loading_pressures(analysis, series):
    return sorted({pressure_key(s.row["P"]) for sample in analysis.samples_of(series) for s in sample["up"]})
