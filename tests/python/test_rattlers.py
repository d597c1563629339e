# SPDX-License-Identifier: GPL-2.0-only
"""Rattler pushing: caged grains end touching three neighbours, with no overlap created."""
import numpy as np
import pytest

from isopack_analysis.measure.metrics import rattler_mask, state_metrics
from isopack_analysis.measure.rattlers import push_one, push_rattlers
from isopack_analysis.io.readers import read_summary_rows
from isopack_analysis.io.state import Grains, Material, load_state, wrap
from isopack_analysis.measure.structure import pair_gaps
from conftest import fcc_positions

SPACING = 1e-3
CONTACT = 1e-9 * SPACING


def caged_crystal(seed):
    """FCC crystal of slightly separated grains (gaps 0.02 a, positions jittered so that no four
    neighbours are equidistant), site 0 holding a smaller grain: the rattler."""
    rng = np.random.default_rng(seed)
    positions, box = fcc_positions(3, SPACING)
    positions = positions + rng.uniform(-3e-3, 3e-3, positions.shape) * SPACING
    positions[0] += rng.uniform(-0.02, 0.02, 3) * SPACING
    radii = np.full(len(positions), 0.49 * SPACING)
    radii[0] = 0.35 * SPACING
    grains = Grains(np.arange(1, len(radii) + 1), radii, wrap(positions + 0.3 * SPACING, box), box)
    rattlers = np.zeros(len(radii), bool)
    rattlers[0] = True
    return grains, rattlers


def gaps_of(grains, positions, index):
    moved = Grains(grains.ids, grains.radii, positions, grains.box)
    i, j, gap = pair_gaps(moved, 0.5 * SPACING)
    return gap[(i == index) | (j == index)], gap


@pytest.mark.parametrize("seed", range(8))
def test_rattler_in_crystal_ends_with_three_contacts_and_no_overlap(seed):
    grains, rattlers = caged_crystal(seed)
    before = pair_gaps(grains, 0.5 * SPACING)[2]
    positions, counts = push_rattlers(grains, rattlers, np.random.default_rng(100 + seed))
    rattler_gaps, all_gaps = gaps_of(grains, positions, 0)
    assert list(counts) == [3]
    assert np.count_nonzero(np.abs(rattler_gaps) < CONTACT) == 3
    assert np.min(rattler_gaps) > -CONTACT
    assert np.min(all_gaps) > -CONTACT
    assert np.array_equal(positions[1:], grains.positions[1:])
    assert np.min(before) > 0.0    # the start had no contact at all


def test_rattler_starting_with_a_tiny_overlap_keeps_that_contact_and_finds_two_more():
    grains, rattlers = caged_crystal(11)
    neighbour = np.argsort(np.linalg.norm(grains.minimum_image(grains.positions - grains.positions[0]),
                                          axis=1))[1]
    offset = grains.minimum_image(grains.positions[neighbour] - grains.positions[0])
    contact = grains.radii[0] + grains.radii[neighbour] - 1e-12 * SPACING    # below-threshold overlap
    grains.positions[0] = wrap(grains.positions[0] + offset * (1 - contact / np.linalg.norm(offset)), grains.box)
    radii_sum = grains.radii[1:] + grains.radii[0]
    offsets = grains.minimum_image(grains.positions[1:] - grains.positions[0])
    move, touching = push_one(offsets, radii_sum, np.random.default_rng(5), CONTACT)
    distance = np.linalg.norm(offsets - move, axis=1)
    assert neighbour - 1 in touching and len(touching) == 3
    assert np.min(distance - radii_sum) > -2e-12 * SPACING


def test_every_fixture_rattler_gets_three_contacts_without_overlap(fixture_run):
    pushed_any = False
    for row in read_summary_rows(fixture_run):
        grains, contacts = load_state(fixture_run, row["state"])
        threshold = state_metrics(grains, contacts, Material(row["E"], row["nu"]), row["P"])["threshold"]
        rattlers = rattler_mask(grains, contacts, threshold)
        if not rattlers.any():
            continue
        pushed_any = True
        positions, counts = push_rattlers(grains, rattlers, np.random.default_rng(1))
        assert np.all(counts >= 3)
        for index in np.flatnonzero(rattlers):
            rattler_gaps, _ = gaps_of(grains, positions, index)
            assert np.min(rattler_gaps) > -CONTACT * 1e3    # no overlap beyond the start's tiny ones
        assert np.array_equal(positions[~rattlers], grains.positions[~rattlers])
    assert pushed_any
