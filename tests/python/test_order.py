# SPDX-License-Identifier: GPL-2.0-only
"""analysis/isopack_analysis/measure/order.py against the analytic bond order of perfect lattices and of an ideal gas."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from isopack_analysis.measure.order import bond_harmonics, nearest_neighbours, order_parameters, rotational_invariant
from isopack_analysis.io.state import Grains


def lattice(basis, cells, spacing=1.0):
    grid = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    positions = (grid[:, None, :] + np.asarray(basis)[None]).reshape(-1, 3) * spacing
    count = len(positions)
    return Grains(ids=np.arange(1, count + 1), radii=np.full(count, 0.25), positions=positions,
                  box=np.full(3, cells * spacing))


FCC = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]


def test_fcc_has_the_textbook_q4_q6_and_is_all_crystal():
    # Steinhardt et al. (1983), 12 nearest neighbours of fcc: q4 = 0.19094, q6 = 0.57452
    values = order_parameters(lattice(FCC, 5))
    assert values["q4"] == pytest.approx(0.19094, abs=1e-4)
    assert values["q6"] == pytest.approx(0.57452, abs=1e-4)
    assert values["Q6"] == pytest.approx(0.57452, abs=1e-4)
    assert values["crystal_fraction"] == 1.0
    assert values["largest_crystal"] == 500


def test_an_ideal_gas_has_no_crystal():
    rng = np.random.default_rng(3)
    count = 2000
    gas = Grains(ids=np.arange(count), radii=np.full(count, 0.1), positions=rng.random((count, 3)) * 10.0,
                 box=np.full(3, 10.0))
    values = order_parameters(gas)
    assert values["crystal_fraction"] < 0.01
    assert values["Q6"] < 0.05           # ~ (12 n)^(-1/2) for random bonds
    assert 0.2 < values["q6"] < 0.45     # 12 random unit vectors: q6 ~ 12^(-1/2) x O(1)


def test_local_order_does_not_depend_on_the_frame():
    rng = np.random.default_rng(5)
    count = 500
    gas = Grains(ids=np.arange(count), radii=np.full(count, 0.1), positions=rng.random((count, 3)) * 6.0,
                 box=np.full(3, 6.0))
    _, bonds = nearest_neighbours(gas)
    rotated = bonds @ Rotation.from_euler("zyx", [0.3, 1.1, -0.7]).as_matrix().T
    for degree in (4, 6):
        before = rotational_invariant(bond_harmonics(bonds, degree).mean(axis=1), degree)
        after = rotational_invariant(bond_harmonics(rotated, degree).mean(axis=1), degree)
        np.testing.assert_allclose(after, before, rtol=1e-10)


def test_a_disordered_fcc_loses_its_crystal():
    rng = np.random.default_rng(7)
    crystal = lattice(FCC, 5)
    shaken = Grains(ids=crystal.ids, radii=crystal.radii, box=crystal.box,
                    positions=(crystal.positions + rng.normal(0, 0.15, crystal.positions.shape)) % crystal.box)
    assert order_parameters(shaken)["crystal_fraction"] < 0.5
