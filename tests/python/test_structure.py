# SPDX-License-Identifier: GPL-2.0-only
"""g(r) and z(h) on an FCC crystal: shells at a, sqrt2 a, sqrt3 a, 2a with 12, 6, 24, 12 neighbours."""
import numpy as np
import pytest

from isopack_analysis.io.state import Grains, wrap
from isopack_analysis.measure.structure import gap_coordination, neighbour_pairs, pair_correlation, pair_gaps
from conftest import fcc_positions

SPACING = 1e-3
SHELLS = [(1.0, 12), (np.sqrt(2.0), 6), (np.sqrt(3.0), 24), (2.0, 12)]


@pytest.fixture
def crystal():
    positions, box = fcc_positions(4, SPACING)
    rng = np.random.default_rng(3)
    shifted = wrap(positions + rng.random(3) * box, box)    # arbitrary origin: periodic images matter
    return Grains(np.arange(1, len(positions) + 1), np.full(len(positions), SPACING / 2), shifted, box)


def test_pair_correlation_shells_at_fcc_radii_with_fcc_counts(crystal):
    r, g, edges = pair_correlation(crystal, 2.2 * SPACING, bins=230)    # shells mid-bin
    density = crystal.count / crystal.volume
    neighbours_per_bin = g * density * 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3)
    occupied = np.flatnonzero(neighbours_per_bin > 0)
    assert len(occupied) == len(SHELLS)
    for k, (radius, count) in zip(occupied, SHELLS):
        assert edges[k] <= radius * SPACING < edges[k + 1]
        assert neighbours_per_bin[k] == pytest.approx(count, rel=1e-12)


def test_pair_correlation_of_ideal_gas_is_one():
    rng = np.random.default_rng(4)
    box = np.array([1.0, 1.2, 0.9])
    grains = Grains(np.arange(3000), np.zeros(3000), rng.random((3000, 3)) * box, box)
    _, g, _ = pair_correlation(grains, 0.3, bins=3)
    assert np.allclose(g, 1.0, atol=0.03)    # > 8000 pairs per bin


def test_gap_coordination_steps_of_12_6_24(crystal):
    _, _, gaps = pair_gaps(crystal, 1.05 * SPACING)
    h = np.array([-1e-9, 1e-12, 0.40, 0.42, 0.72, 0.74, 0.99, 1.01]) * SPACING
    z = gap_coordination(gaps, crystal.count, h, tolerance=1e-12 * SPACING)
    assert list(z) == pytest.approx([0, 12, 12, 18, 18, 42, 42, 54])


def test_neighbour_pairs_use_minimum_image_and_refuse_long_cutoffs(crystal):
    i, j, r, d = neighbour_pairs(crystal, 1.01 * SPACING)
    assert len(i) == 12 * crystal.count // 2
    assert np.allclose(d, SPACING) and np.allclose(np.linalg.norm(r, axis=1), d)
    with pytest.raises(ValueError, match="half the smallest box side"):
        neighbour_pairs(crystal, 0.6 * crystal.box[0])
