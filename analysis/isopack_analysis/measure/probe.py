# SPDX-License-Identifier: GPL-2.0-only
"""Small-strain probes of lammps-inputs/probe_moduli.lmp against the stiffness matrix (doc/moduli.md, "Probes").

    isopack-analysis probe OUT [--E 70e9] [--nu 0.3]

OUT is the deck's `dir`: OUT/probe/probe.tsv (one relaxed configuration a row) and the dumps of the base
state OUT/probe/base.grains, .contacts. For every probe the stress change (tension positive) is compared
with C eps, C the relaxed stiffness of the base state's contact network (analysis/isopack_analysis/measure/moduli.py), through
the modulus the probe measures: B = d(sigma_mean)/(3 e) for the volumetric strain (e, e, e), and
(d sigma_aa - d sigma_bb)/(4 e) for the deviatoric (e, -e) on the axes a, b, the isotropic value of
which is G.
"""
import csv
import os

import numpy as np

from .. import AnalysisError
from .moduli import contact_network, stiffness
from ..io.readers import read_dump, GRAIN_REQUIRED, CONTACT_REQUIRED
from ..io.state import contacts_from_snapshot, grains_from_snapshot

STRESS_COLUMNS = ("pxx", "pyy", "pzz", "pyz", "pxz", "pxy")    # Voigt order; LAMMPS's sign: compression > 0
STRAIN_COLUMNS = ("exx", "eyy", "ezz")
DEVIATORIC_AXES = {"deviatoric_xy": (0, 1), "deviatoric_yz": (1, 2)}


def read_probes(out_dir):
    path = os.path.join(out_dir, "probe", "probe.tsv")
    if not os.path.isfile(path):
        raise AnalysisError(f"{path}: file missing (run lammps-inputs/probe_moduli.lmp with -var dir {out_dir})")
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle, delimiter="\t"))


def base_stiffness(out_dir, material):
    """C of the base state, every contact elastic with K_T = alpha_T K_N (the probes do not let them slide)."""
    base = os.path.join(out_dir, "probe", "base")
    grains = grains_from_snapshot(read_dump(base + ".grains", GRAIN_REQUIRED))
    contacts = contacts_from_snapshot(read_dump(base + ".contacts", CONTACT_REQUIRED), grains)
    return stiffness(contact_network(grains, contacts, material.stiffness_ratio)).relaxed


def probe_modulus(name, strain, stress_change):
    """The modulus a probe measures, from a strain and a stress change (Voigt, tension positive)."""
    if name == "volumetric":
        return float(np.sum(stress_change[:3]) / 3.0 / (3.0 * strain[0]))
    a, b = DEVIATORIC_AXES[name]
    return float((stress_change[a] - stress_change[b]) / (4.0 * strain[a]))


def comparison(out_dir, material):
    """Rows (probe, amplitude, steps, probe modulus, matrix modulus, relative difference, relative
    difference of the whole stress change)."""
    probes = read_probes(out_dir)
    base = [row for row in probes if row["probe"] == "base"]
    if not base:
        raise AnalysisError(f"{out_dir}/probe/probe.tsv: no row 'base'")
    reference = np.array([float(base[0][c]) for c in STRESS_COLUMNS])
    c = base_stiffness(out_dir, material)
    rows = []
    for row in probes:
        if row["probe"] == "base":
            continue
        strain = np.zeros(6)
        strain[:3] = [float(row[name]) for name in STRAIN_COLUMNS]
        measured = -(np.array([float(row[name]) for name in STRESS_COLUMNS]) - reference)
        predicted = c @ strain
        mine, matrix = probe_modulus(row["probe"], strain, measured), probe_modulus(row["probe"], strain, predicted)
        rows.append((row["probe"], float(np.max(np.abs(strain))), int(row["steps"]), mine, matrix, mine / matrix - 1,
                     float(np.linalg.norm(measured - predicted) / np.linalg.norm(predicted))))
    return rows
