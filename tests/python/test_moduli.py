# SPDX-License-Identifier: GPL-2.0-only
"""Stiffness-matrix moduli (isopack_analysis/moduli.py, doc/moduli.md): Hertz crystals against their affine moduli
derived here, the contact displacements against doc/model.md section 2, the reduced sparse solution against a
dense pseudo-inverse on every degree of freedom (disordered packings with rattlers, a collinear two-contact
grain, a one-contact grain, frictionless contacts), invariance under a rigid rotation and under replication."""
import csv
import os
import shutil

import numpy as np
import pytest

from isopack_analysis.measure import moduli
from isopack_analysis.measure import stiffness_matrix
from isopack_analysis.measure.stiffness_matrix import VOIGT
from isopack_analysis.io.readers import read_summary_rows
from isopack_analysis.io.state import Contacts, Grains, Material, load_state, replicate
from conftest import fcc_positions

GLASS = Material(70e9, 0.3)
DIAMETER = 1e-3


def hertz_force(overlap):
    """N = (E~ sqrt(a) / 3) h^(3/2) for equal beads of diameter a (doc/model.md section 3)."""
    return GLASS.plane_modulus * np.sqrt(DIAMETER) / 3.0 * overlap ** 1.5


def crystal(positions, box, spacing):
    """Grains at `positions` and a contact between every pair at distance `spacing` (< a), Hertz forces."""
    grains = Grains(np.arange(1, len(positions) + 1), np.full(len(positions), DIAMETER / 2), positions, box)
    delta = grains.minimum_image(positions[:, None, :] - positions[None, :, :])
    i, j = np.nonzero(np.triu(np.abs(np.linalg.norm(delta, axis=2) - spacing) < 1e-9 * spacing, 1))
    overlap = np.full(len(i), DIAMETER - spacing)
    return grains, Contacts(i, j, hertz_force(overlap), np.zeros(len(i)), np.zeros((len(i), 3)), overlap)


def isotropic_spacing(pressure, contacts_per_grain, volume_factor):
    """Spacing d at which the virial pressure P = k N d / (3 v) is the imposed one, k contacts per grain,
    v = volume_factor d^3 per grain: N = 3 P v / (k d), by fixed-point iteration on h = a - d."""
    spacing = DIAMETER
    for _ in range(100):
        force = 3.0 * pressure * volume_factor * spacing ** 2 / contacts_per_grain
        spacing = DIAMETER - (3.0 * force / (GLASS.plane_modulus * np.sqrt(DIAMETER))) ** (2.0 / 3.0)
    return spacing


def crystal_stiffnesses(spacing):
    normal = 1.5 * hertz_force(DIAMETER - spacing) / (DIAMETER - spacing)
    return normal, GLASS.stiffness_ratio * normal


def computed(grains, contacts, stiffness_ratio=GLASS.stiffness_ratio):
    return moduli.stiffness(stiffness_matrix.contact_network(grains, contacts, stiffness_ratio))


def test_simple_cubic_crystal_has_its_affine_moduli():
    """Per grain 3 contacts along x, y, z at spacing d, volume d^3. With delta = eps r, a contact along x
    stores (1/2) d^2 [K_N eps_xx^2 + K_T (eps_xy^2 + eps_xz^2)], so W/V = (1/2d) [K_N sum eps_ii^2 +
    (K_T/2) sum gamma^2]: C11 = K_N/d, C12 = 0, C44 = K_T/(2d); B = K_N/(3d), G = (K_N + 3 K_T/2)/(5d).
    Every grain is a centre of inversion with an isotropic shell (sum n n = 2/3 of the unit matrix per
    pair), so the affine forces and torques balance: the relaxed moduli are the affine ones."""
    spacing = isotropic_spacing(1e5, 3, 1.0)
    cells = 3
    grid = np.array(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij")).reshape(3, -1).T * spacing
    grains, contacts = crystal(grid.astype(float), np.full(3, cells * spacing), spacing)
    assert contacts.count == 3 * cells ** 3
    assert hertz_force(DIAMETER - spacing) / spacing ** 2 == pytest.approx(1e5, rel=1e-12)
    k_n, k_t = crystal_stiffnesses(spacing)
    expected = np.zeros((6, 6))
    expected[:3, :3] = np.eye(3) * k_n / spacing
    expected[3:, 3:] = np.eye(3) * k_t / (2 * spacing)
    result = computed(grains, contacts)
    np.testing.assert_allclose(result.relaxed, expected, rtol=0, atol=1e-10 * k_n / spacing)
    np.testing.assert_allclose(result.affine, expected, rtol=0, atol=1e-10 * k_n / spacing)
    assert moduli.bulk_modulus(result.relaxed) == pytest.approx(k_n / (3 * spacing), rel=1e-10)
    assert moduli.shear_modulus(result.relaxed) == pytest.approx((k_n + 1.5 * k_t) / (5 * spacing), rel=1e-10)


def test_fcc_crystal_has_its_affine_moduli():
    """Per grain 6 contacts along the (110) directions n, volume d^3/sqrt 2. A contact stores
    (1/2) d^2 [K_T |eps n|^2 + (K_N - K_T) (n.eps.n)^2], and over the six: sum n_j n_k = 2 delta_jk,
    sum n_x^4 = 1, sum n_x^2 n_y^2 = 1/2. Hence C11 = sqrt2 (K_N + K_T)/d, C12 = sqrt2 (K_N - K_T)/(2d),
    C44 = sqrt2 (K_N + K_T)/(2d); B = 2 sqrt2 K_N/(3d), G = sqrt2 (2 K_N + 3 K_T)/(5d). As in the simple
    cubic crystal, inversion symmetry and the isotropic second moment of the shell make them exact."""
    spacing = isotropic_spacing(1e6, 6, 1.0 / np.sqrt(2.0))
    positions, box = fcc_positions(3, spacing)
    grains, contacts = crystal(positions, box, spacing)
    assert contacts.count == 6 * len(positions)
    k_n, k_t = crystal_stiffnesses(spacing)
    root2 = np.sqrt(2.0)
    expected = np.zeros((6, 6))
    expected[:3, :3] = root2 * (k_n - k_t) / (2 * spacing)
    expected[:3, :3] += np.eye(3) * (root2 * (k_n + k_t) / spacing - root2 * (k_n - k_t) / (2 * spacing))
    expected[3:, 3:] = np.eye(3) * root2 * (k_n + k_t) / (2 * spacing)
    result = computed(grains, contacts)
    scale = k_n / spacing
    np.testing.assert_allclose(result.relaxed, expected, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(result.affine, expected, rtol=0, atol=1e-10 * scale)
    assert moduli.bulk_modulus(result.relaxed) == pytest.approx(2 * root2 * k_n / (3 * spacing), rel=1e-10)
    assert moduli.shear_modulus(result.relaxed) == pytest.approx(root2 * (2 * k_n + 3 * k_t) / (5 * spacing),
                                                                 rel=1e-10)
    assert moduli.anisotropy(result.relaxed) > 0.01    # a cubic crystal is not isotropic


def test_the_crystals_are_at_the_imposed_pressure():
    from isopack_analysis.measure.metrics import virial_pressure
    for pressure, contacts_per_grain, volume_factor, lattice in (
            (1e5, 3, 1.0, lambda d: (np.array(np.meshgrid(*[np.arange(3)] * 3)).reshape(3, -1).T * d, np.full(3, 3 * d))),
            (1e6, 6, 1.0 / np.sqrt(2.0), lambda d: fcc_positions(3, d))):
        spacing = isotropic_spacing(pressure, contacts_per_grain, volume_factor)
        grains, contacts = crystal(*lattice(spacing), spacing)
        assert virial_pressure(grains, contacts) == pytest.approx(pressure, rel=1e-10)


# ---------------------------------------------------------------- the stiffness matrix itself

def fixture_state(fixture_run, state="A-1-00-assemble"):
    return load_state(fixture_run, state)


def random_motion(network, rng):
    return rng.normal(size=6) * 1e-6, rng.normal(size=(network.count, 3)) * 1e-9, \
        rng.normal(size=(network.count, 3)) * 1e-6


def contact_displacements(network, strain, translation, rotation):
    """doc/model.md section 2: delta = eps r + u_i - u_j - (l_i theta_i + l_j theta_j) x n."""
    tensor = np.zeros((3, 3))
    for k, (a, b) in enumerate(VOIGT):
        tensor[a, b] = tensor[b, a] = strain[k] if a == b else strain[k] / 2
    n = network.normal
    arms = network.lever_i[:, None] * rotation[network.i] + network.lever_j[:, None] * rotation[network.j]
    return network.branch @ tensor + translation[network.i] - translation[network.j] - np.cross(arms, n)


def test_stiffness_matrix_is_the_energy_of_the_contact_displacements(fixture_run):
    grains, contacts = fixture_state(fixture_run)
    network = stiffness_matrix.contact_network(grains, contacts, GLASS.stiffness_ratio)
    blocks = stiffness_matrix.stiffness_blocks(network)
    rng = np.random.default_rng(3)
    strain, translation, rotation = random_motion(network, rng)
    delta = contact_displacements(network, strain, translation, rotation)
    energy = 0.5 * np.einsum("ci,cij,cj->", delta, stiffness_matrix.contact_stiffness(network), delta)
    q = np.column_stack([translation, rotation]).ravel()
    quadratic = 0.5 * (q @ (blocks.qq @ q) + 2 * q @ (blocks.qe @ strain) + strain @ blocks.ee @ strain)
    assert quadratic == pytest.approx(energy, rel=1e-12)
    np.testing.assert_allclose(blocks.grain_blocks[0], blocks.qq[:6, :6].toarray(), rtol=1e-14, atol=0)


def test_a_rigid_rotation_of_a_contact_pair_strains_no_contact(fixture_run):
    """With the lever arms R - h/2 (l_i + l_j = d) u = w x x, theta = w is a zero mode of every contact."""
    grains, contacts = fixture_state(fixture_run)
    network = stiffness_matrix.contact_network(grains, contacts, GLASS.stiffness_ratio)
    spin = np.array([0.3, -1.1, 0.7])
    # each contact on its own: i at the origin, j at -r
    delta = np.cross(spin, network.branch) - np.cross((network.lever_i + network.lever_j)[:, None] * spin,
                                                      network.normal)
    assert np.max(np.abs(delta)) < 1e-15 * np.max(np.abs(network.branch))
    np.testing.assert_allclose(network.lever_i + network.lever_j, np.linalg.norm(network.branch, axis=1),
                               rtol=1e-12)


def dense_relaxed(network):
    """C from a dense pseudo-inverse of K_qq on every degree of freedom of every grain of the network:
    no pruning, no held translation, no removed rotation. Rotations as arcs (a theta) for the cut-off."""
    blocks = stiffness_matrix.stiffness_blocks(network)
    scale = np.tile(np.concatenate([np.ones(3), np.full(3, 1.0 / network.diameter)]), network.count)
    qq = blocks.qq.toarray() * scale[:, None] * scale[None, :]
    qe = blocks.qe.toarray() * scale[:, None]
    correction = qe.T @ np.linalg.lstsq(qq, qe, rcond=1e-11)[0]
    return (blocks.ee - correction) / network.volume


def assert_same_stiffness(actual, expected, rel=1e-8):
    np.testing.assert_allclose(actual, expected, rtol=0, atol=rel * np.max(np.abs(expected)))


@pytest.mark.parametrize("state,stiffness_ratio", [("A-1-00-assemble", GLASS.stiffness_ratio),
                                                   ("A-1-02-up", GLASS.stiffness_ratio),
                                                   ("A0-1-00-assemble", 0.0)])
def test_disordered_packing_with_rattlers_matches_the_dense_pseudo_inverse(fixture_run, state, stiffness_ratio):
    grains, contacts = fixture_state(fixture_run, state)
    row = next(r for r in read_summary_rows(fixture_run) if r["state"] == state)
    assert row["x0"] > 0 or state != "A-1-00-assemble"    # the assembled state has a rattler
    network = stiffness_matrix.contact_network(grains, contacts, stiffness_ratio)
    assert network.count < grains.count or row["x0"] == 0    # grains without contact are not in it
    result = moduli.stiffness(network)
    assert result.residual < 1e-9
    assert_same_stiffness(result.relaxed, dense_relaxed(network))
    assert 0 < moduli.shear_modulus(result.relaxed) < moduli.shear_modulus(result.affine)
    assert 0 < moduli.bulk_modulus(result.relaxed) <= moduli.bulk_modulus(result.affine)
    if stiffness_ratio == 0:    # frictionless: every rotation is a zero mode, removed
        assert result.removed_modes >= 3 * result.grains


def simple_cubic(cells=3):
    spacing = isotropic_spacing(1e5, 3, 1.0)
    grid = np.array(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij")).reshape(3, -1).T * spacing
    return crystal(grid.astype(float), np.full(3, cells * spacing), spacing)


def keep_only(grains, contacts, grain, directions):
    """The crystal with `grain`'s contacts reduced to those along `directions` (unit vectors from the
    grain towards its neighbour)."""
    toward = grains.minimum_image(grains.positions[contacts.j] - grains.positions[contacts.i])
    toward /= np.linalg.norm(toward, axis=1)[:, None]
    mine = (contacts.i == grain) | (contacts.j == grain)
    sign = np.where(contacts.i == grain, 1.0, -1.0)[:, None]
    kept = np.zeros(contacts.count, bool)
    for direction in directions:
        kept |= mine & (np.abs((sign * toward) @ direction - 1) < 1e-9)
    return contacts.subset(~mine | kept)


@pytest.mark.parametrize("directions,grain_modes", [
    ([[1, 0, 0], [-1, 0, 0]], 1),     # collinear: the spin about x
    ([[1, 0, 0], [0, 1, 0]], 1),      # two contacts: the rotation about the line through both contact points
    ([[1, 0, 0]], 0),                 # one contact: the grain and its contact are left out
])
def test_zero_modes_of_a_grain_are_removed_and_change_nothing(directions, grain_modes):
    grains, contacts = simple_cubic()
    reduced = keep_only(grains, contacts, 13, np.array(directions, float))
    assert reduced.count == contacts.count - 6 + len(directions)
    network = stiffness_matrix.contact_network(grains, reduced, GLASS.stiffness_ratio)
    result = moduli.stiffness(network)
    assert result.removed_modes == 3 + grain_modes    # the held translation, and the grain's own
    assert result.load_bearing == reduced.count - (1 if len(directions) == 1 else 0)
    assert_same_stiffness(result.relaxed, dense_relaxed(network))
    intact = computed(grains, contacts)
    assert moduli.shear_modulus(result.relaxed) < moduli.shear_modulus(intact.relaxed)


def test_a_network_that_spans_nothing_has_no_relaxed_stiffness(fixture_run):
    """Two grains touching each other only, and an empty contact list."""
    grains = Grains(np.arange(1, 4), np.full(3, DIAMETER / 2), np.array([[1e-3, 1e-3, 1e-3], [1.999e-3, 1e-3, 1e-3],
                                                                          [3.5e-3, 3.5e-3, 3.5e-3]]), np.full(3, 5e-3))
    overlap = np.array([1e-6])
    pair = Contacts(np.array([0]), np.array([1]), hertz_force(overlap), np.zeros(1), np.zeros((1, 3)), overlap)
    for contacts in (pair, pair.subset(np.zeros(1, bool))):
        result = computed(grains, contacts)
        assert np.all(result.relaxed == 0) and result.load_bearing == 0
        assert (moduli.bulk_modulus(result.affine) > 0) == (contacts.count > 0)


def voigt_tensor(c):
    """The fourth-order tensor of a Voigt stiffness (engineering shears: C_ijkl = C_IJ)."""
    index = {}
    for k, (a, b) in enumerate(VOIGT):
        index[(a, b)] = index[(b, a)] = k
    tensor = np.zeros((3, 3, 3, 3))
    for a, b, c_, d in np.ndindex(3, 3, 3, 3):
        tensor[a, b, c_, d] = c[index[(a, b)], index[(c_, d)]]
    return tensor, index


def test_moduli_are_invariant_under_a_rigid_rotation_of_the_state(fixture_run):
    grains, contacts = fixture_state(fixture_run, "A-1-01-up")
    network = stiffness_matrix.contact_network(grains, contacts, GLASS.stiffness_ratio)
    rotation, _ = np.linalg.qr(np.random.default_rng(7).normal(size=(3, 3)))
    original, turned = moduli.stiffness(network), moduli.stiffness(network.rotated(rotation))
    for name in ("bulk_modulus", "shear_modulus", "anisotropy"):
        for part in ("relaxed", "affine"):
            f = getattr(moduli, name)
            assert f(getattr(turned, part)) == pytest.approx(f(getattr(original, part)), rel=1e-9)
    tensor, index = voigt_tensor(original.relaxed)
    rotated = np.einsum("ia,jb,kc,ld,abcd->ijkl", rotation, rotation, rotation, rotation, tensor)
    expected = np.array([[rotated[a, b, c, d] for c, d in VOIGT] for a, b in VOIGT])
    assert_same_stiffness(turned.relaxed, expected, rel=1e-9)


def test_a_replicated_state_has_the_same_moduli(fixture_run):
    grains, contacts = fixture_state(fixture_run, "A-1-02-up")
    big_grains, big_contacts = replicate(grains, contacts)
    assert big_grains.count == 8 * grains.count and big_contacts.count == 8 * contacts.count
    from isopack_analysis.measure.metrics import overlap_mismatch
    assert overlap_mismatch(big_grains, big_contacts) < 1e-12
    small, big = computed(grains, contacts), computed(big_grains, big_contacts)
    assert_same_stiffness(big.relaxed, small.relaxed, rel=1e-8)
    assert_same_stiffness(big.affine, small.affine, rel=1e-12)
    # one held translation in all instead of one per copy
    assert big.indeterminacy == 8 * small.indeterminacy - 7 * 3


# ---------------------------------------------------------------- in the analysis

def deck_run(tmp_path, fixture_run):
    """The fixture run as the decks leave one: a row file per state, which the drivers rebuild
    summary.tsv from."""
    run = tmp_path / "run"
    shutil.copytree(fixture_run, run)
    lines = (run / "summary.tsv").read_text().splitlines()
    state = lines[0].split("\t").index("state")
    for line in lines[1:]:
        (run / "states" / (line.split("\t")[state] + ".row")).write_text(line + "\n")
    return str(run)


def test_the_analysis_writes_the_moduli_into_its_own_summary_and_never_into_the_run(tmp_path, fixture_run):
    from isopack_analysis.cli.report import main
    run = deck_run(tmp_path, fixture_run)
    before = {name: (tmp_path / "run" / name).read_bytes() for name in ("summary.tsv",)}
    states_before = sorted(os.listdir(tmp_path / "run" / "states"))
    assert main([run, "--out", str(tmp_path / "out"), "--only", "fig14_moduli_pressure"]) == 0
    summary = read_summary_rows(str(tmp_path / "out"))
    with open(tmp_path / "out" / "states.csv", newline="") as handle:
        states = {row["state"]: row for row in csv.DictReader(handle)}
    assert len(summary) == len(states) == 15
    for row in summary:
        for name in ("B", "G", "BV", "GV"):
            assert row[name] == pytest.approx(float(states[row["state"]][name]), rel=1e-7)    # 8 digits there
        assert 0 < row["G"] < row["GV"] and 0 < row["B"] <= row["BV"]
        assert row["phi"] == pytest.approx(float(states[row["state"]]["summary_phi"]))    # the rest as written
    assert {name: (tmp_path / "run" / name).read_bytes() for name in before} == before
    assert sorted(os.listdir(tmp_path / "run" / "states")) == states_before


def test_the_analysis_does_not_write_a_summary_that_is_the_record(analysed_fixture, fixture_run):
    """The fixture (no row files) and reference datasets keep their summary.tsv as it is."""
    header = open(os.path.join(fixture_run, "summary.tsv")).readline().split("\t")
    assert "B" not in header
    with open(os.path.join(analysed_fixture, "states.csv"), newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert all(float(row["G"]) > 0 for row in rows)
    frictionless = [row for row in rows if row["series"] == "A0"]
    # A0 is cycled with mu = 0: no tangential stiffness, a much smaller G (near isostatic); A's assembled
    # state, made frictionless too, is cycled with mu = 0.3 and takes K_T = alpha_T K_N
    assert max(float(r["G"]) / float(r["GV"]) for r in frictionless) < 0.4 < min(
        float(r["G"]) / float(r["GV"]) for r in rows if r["series"] == "A")
    report = open(os.path.join(analysed_fixture, "report.md")).read()
    assert "## Elastic moduli (paper III)" in report and "fig16_shear_indeterminacy" in report
