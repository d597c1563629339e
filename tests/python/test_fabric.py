# SPDX-License-Identifier: GPL-2.0-only
"""isopack_analysis.measure.fabric, the Python twin of compute contact/fabric: analytic direction sets, an
independent numpy sum on every fixture state, and the compute itself on fixture states (at 1 and 2
ranks; skipped without the project's LAMMPS, see lammps_run.py)."""
import itertools
import os

import numpy as np
import pytest

from conftest import ROOT
from lammps_run import printed_values, run_deck, state_deck, write_data
from isopack_analysis.measure.fabric import NAMES, anisotropy, contact_normals, fabric_of_contacts, fabric_of_state
from isopack_analysis.measure.metrics import rattler_mask, state_metrics
from isopack_analysis.io.readers import read_summary_rows, state_paths
from isopack_analysis.io.state import Material, load_state

THIRD = {"xx": 1 / 3, "yy": 1 / 3, "zz": 1 / 3, "yz": 0.0, "xz": 0.0, "xy": 0.0, "anisotropy": 0.0}


def signed_permutations(vector):
    """Every distinct signed permutation of `vector`, normalised."""
    vector = np.asarray(vector, float) / np.linalg.norm(vector)
    found = {tuple(np.array(p) * s) for p in itertools.permutations(vector)
             for s in itertools.product((1, -1), repeat=3)}
    return np.array(sorted(found))


def expect(result, expected, prefix="", tolerance=1e-15):
    for name, value in expected.items():
        assert result[prefix + name] == pytest.approx(value, abs=tolerance), prefix + name


@pytest.mark.parametrize("neighbour, count", [((1, 0, 0), 6), ((1, 1, 0), 12)], ids=["sc", "fcc"])
def test_crystal_neighbours_are_isotropic(neighbour, count):
    directions = signed_permutations(neighbour)
    assert len(directions) == count
    result = fabric_of_contacts(directions, np.ones(count))
    expect(result, THIRD)
    assert result["contacts"] == count and result["strong_contacts"] == 0    # equal forces: all weak
    expect(result, THIRD, "weak_")


def test_random_directions_are_nearly_isotropic():
    directions = np.random.default_rng(3).normal(size=(40000, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    result = fabric_of_contacts(directions, np.random.default_rng(4).uniform(0, 2, 40000))
    for prefix in ("", "strong_", "weak_"):
        expect(result, THIRD, prefix, tolerance=0.02)


def test_contacts_along_one_axis_and_axisymmetric_anisotropy():
    result = fabric_of_contacts([[0, 0, 1], [0, 0, -1]], [1.0, 2.0])
    expect(result, {"xx": 0, "yy": 0, "zz": 1, "anisotropy": 1})
    # diag(l, l, f): a = |f - l|
    assert anisotropy([0.25, 0.25, 0.5, 0, 0, 0]) == pytest.approx(0.25, abs=1e-15)
    assert anisotropy([0.4, 0.4, 0.2, 0, 0, 0]) == pytest.approx(0.2, abs=1e-15)


def test_strong_and_weak_split_about_the_mean_force():
    """N = 5, 4 along z; 1, 3 along x; 2 along y: <N> = 3, and N = 3 is weak."""
    result = fabric_of_contacts([[0, 0, 1], [0, 0, -1], [1, 0, 0], [-1, 0, 0], [0, 1, 0]], [5, 4, 1, 3, 2])
    assert (result["contacts"], result["strong_contacts"]) == (5, 2)
    expect(result, {"xx": 0.4, "yy": 0.2, "zz": 0.4, "anisotropy": 0.2})
    expect(result, {"xx": 0, "zz": 1, "anisotropy": 1}, "strong_")
    expect(result, {"xx": 2 / 3, "yy": 1 / 3, "zz": 0, "anisotropy": np.sqrt(1 / 3)}, "weak_")


def test_no_contacts_give_zeros():
    assert all(value == 0 for value in fabric_of_contacts(np.zeros((0, 3)), np.zeros(0)).values())


def test_names_are_those_of_the_decks_file():
    """fabric_outputs.lmp is the C++ table's (ComputeContactFabric.OutputNamesFileIsTheComputes)."""
    variables = {}
    with open(os.path.join(ROOT, "lammps-inputs", "fabric_outputs.lmp")) as deck:
        for line in deck:
            words = line.split()
            if words[:1] == ["variable"]:
                variables[int(words[3])] = words[1].removeprefix("fabric_")
    assert tuple(variables[k] for k in sorted(variables)) == NAMES
    assert sorted(variables) == list(range(1, len(NAMES) + 1))


def rows_by_state(fixture_run):
    return {row["state"]: row for row in read_summary_rows(fixture_run)}


def independent_fabric(normals):
    """<n n> as a 3x3 matrix and a from its eigenvalues."""
    tensor = np.einsum("ki,kj->ij", normals, normals) / len(normals)
    return tensor, np.sqrt(1.5 * np.sum((np.linalg.eigvalsh(tensor) - np.trace(tensor) / 3) ** 2))


def test_fixture_states_against_an_independent_sum(fixture_run):
    rows = rows_by_state(fixture_run)
    states = sorted({name.split(".")[0] for name in os.listdir(os.path.join(fixture_run, "states"))})
    assert len(states) >= 10
    for state in states:
        grains, contacts = load_state(fixture_run, state)
        result = fabric_of_state(grains, contacts, pressure=rows[state]["P"])
        metrics = state_metrics(grains, contacts, Material(rows[state]["E"], rows[state]["nu"]), pressure=rows[state]["P"])
        assert result["contacts"] == metrics["contacts"], state    # the contacts of z*
        carrying = contacts.normal_force > metrics["threshold"]
        rattlers = rattler_mask(grains, contacts, metrics["threshold"])
        assert not np.any(rattlers[contacts.i[carrying]] | rattlers[contacts.j[carrying]]), state
        branch = grains.minimum_image(grains.positions[contacts.i] - grains.positions[contacts.j])
        normals = (branch / np.linalg.norm(branch, axis=1)[:, None])[carrying]
        assert np.max(np.abs(normals - contacts.normal[carrying])) < 1e-8, "the dump's n is the positions'"
        strong = contacts.normal_force[carrying] > np.mean(contacts.normal_force[carrying])
        assert result["strong_contacts"] == np.count_nonzero(strong)
        for prefix, members in (("", slice(None)), ("strong_", strong), ("weak_", ~strong)):
            tensor, a = independent_fabric(normals[members])
            voigt = [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[1, 2], tensor[0, 2], tensor[0, 1]]
            for name, value in zip(("xx", "yy", "zz", "yz", "xz", "xy"), voigt):
                assert result[prefix + name] == pytest.approx(value, abs=1e-8), (state, prefix + name)
            assert result[prefix + "anisotropy"] == pytest.approx(a, abs=1e-8), (state, prefix)
            assert sum(result[prefix + c] for c in ("xx", "yy", "zz")) == pytest.approx(1.0, abs=1e-8)


def test_normals_from_positions_when_the_dump_has_none(fixture_run):
    grains, contacts = load_state(fixture_run, "A-1-00-assemble")
    without = contacts.subset(np.ones(contacts.count, bool))
    without.normal = None
    assert np.max(np.abs(contact_normals(grains, without) - contacts.normal)) < 1e-8


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("state", ["A0-1-00-assemble", "A-1-02-up"])
def test_python_fabric_equals_compute_contact_fabric(tmp_path, fixture_run, state, ranks):
    row = rows_by_state(fixture_run)[state]
    data = tmp_path / "state.data"
    write_data(data, state_paths(fixture_run, state)[0], state)
    values = " ".join(f"$(c_f[{k}]:%.17g)" for k in range(1, len(NAMES) + 1))
    deck = state_deck(data, row, f"compute f all contact/fabric pressure {row['P']:.17g}\n"
                      "thermo_style custom step c_f[1]\n", f"FABRIC {values}")
    lammps = dict(zip(NAMES, printed_values(run_deck(tmp_path, "in.fabric", deck, ranks), "FABRIC")))
    grains, contacts = load_state(fixture_run, state)
    mine = fabric_of_state(grains, contacts, pressure=row["P"])
    assert mine["contacts"] > 200 and 0 < mine["strong_contacts"] < mine["contacts"]
    for name in NAMES:
        assert lammps[name] == pytest.approx(mine[name], abs=1e-8), name
