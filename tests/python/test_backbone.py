# SPDX-License-Identifier: GPL-2.0-only
"""analysis/isopack_analysis/measure/backbone.py: the recursive backbone rule on contact graphs whose answer is
known, the Hertz contacts recomputed from positions against eq. (1), and k = 1 against compute packing's
own x0 and z* (the C++ measurement of the same states, from their dumps or the dataset's positions)."""
import os

import numpy as np
import pytest

from isopack_analysis.cli.measures import backbone_main
from isopack_analysis.measure import backbone
from isopack_analysis.io.readers import read_summary_rows
from isopack_analysis.io.state import Grains

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXTURE_RUN = os.path.join(ROOT, "tests", "python", "fixtures", "run")
DATASET = os.path.join(ROOT, "validation", "n4000")


def graph(edges):
    edges = np.array(edges)
    return edges[:, 0], edges[:, 1]


# grains 0-3 a tetrahedron (3 contacts each), 4 hangs on 0 by one contact, 5-6-7 a chain hanging on 1,
# 8 touches nothing
TETRAHEDRON_AND_CHAINS = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3), (0, 4), (1, 5), (5, 6), (6, 7)]


@pytest.mark.parametrize("min_contacts, kept", [
    (1, [0, 1, 2, 3, 4, 5, 6, 7]),
    (2, [0, 1, 2, 3]),        # 7 goes first, then 6 and 5 in turn: the chain is peeled from its end
    (3, [0, 1, 2, 3]),
    (4, []),                  # the tetrahedron falls apart as soon as one grain goes
])
def test_backbone_peels_grains_recursively(min_contacts, kept):
    i, j = graph(TETRAHEDRON_AND_CHAINS)
    mask = backbone.backbone(i, j, 9, min_contacts)
    assert list(np.flatnonzero(mask)) == kept


def test_backbone_coordination_counts_only_contacts_inside_the_backbone():
    i, j = graph(TETRAHEDRON_AND_CHAINS)
    x0, zstar = backbone.backbone_coordination(i, j, 9, 1)
    assert x0 == pytest.approx(1 / 9)
    assert zstar == pytest.approx(2 * 10 / 8)
    x0, zstar = backbone.backbone_coordination(i, j, 9, 3)
    assert x0 == pytest.approx(5 / 9)
    assert zstar == pytest.approx(3.0)


def test_hertz_contacts_from_positions_follow_eq_1():
    # two equal beads of diameter a overlapping by h: N = E~ sqrt(a) h^(3/2) / 3 (eq. 1); a third far away
    a, h, plane_modulus = 1e-3, 2e-6, 7e10 / (1 - 0.3 ** 2)
    grains = Grains(np.arange(3), np.full(3, a / 2), np.array([[1e-3, 1e-3, 1e-3], [2e-3 - h, 1e-3, 1e-3],
                                                              [1e-3, 4e-3, 4e-3]]), np.full(3, 6e-3))
    i, j, normal_force = backbone.contacts_from_positions(grains, plane_modulus)
    assert (list(i), list(j)) == ([0], [1])
    assert normal_force[0] == pytest.approx(plane_modulus * np.sqrt(a) * h ** 1.5 / 3.0, rel=1e-9)


def test_one_contact_rule_gives_compute_packings_x0_and_zstar_from_the_dumps():
    table = backbone.rule_table(FIXTURE_RUN, "00-assemble", rules=(1,))
    rows = [row for row in read_summary_rows(FIXTURE_RUN) if row["state"].endswith("-00-assemble")]
    for name, samples, [((x0, _), (zstar, _))] in table:
        mine = [row for row in rows if row["series"] == name]
        assert samples == len(mine)
        assert x0 == pytest.approx(np.mean([row["x0"] for row in mine]), abs=1e-12)
        assert zstar == pytest.approx(np.mean([row["zstar"] for row in mine]), rel=1e-9)


@pytest.mark.skipif(not os.path.isdir(DATASET), reason="validation/n4000 not in this checkout")
def test_one_contact_rule_gives_compute_packings_x0_from_the_datasets_positions():
    # Hertz forces recomputed from the stored positions: the same force-carrying contacts as compute
    # packing found in LAMMPS (x0 exactly, z* up to the last digits of the positions)
    rows = {row["state"]: row for row in read_summary_rows(DATASET)}
    for state in ("D-1-00-assemble", "C-2-00-assemble", "A-3-00-assemble"):
        i, j, count = backbone.state_contacts(DATASET, rows[state])
        x0, zstar = backbone.backbone_coordination(i, j, count, 1)
        assert x0 == pytest.approx(rows[state]["x0"], abs=0.5 / count)
        assert zstar == pytest.approx(rows[state]["zstar"], abs=1e-3)


def test_rules_below_one_are_refused_by_name(capsys):
    with pytest.raises(SystemExit):
        backbone_main([FIXTURE_RUN, "--rules", "1", "0"])
    assert "--rules expects integers >= 1, got 1 0" in capsys.readouterr().err


def test_a_higher_threshold_drops_weak_contacts_and_a_negative_one_is_refused(capsys):
    rows = {row["state"]: row for row in read_summary_rows(FIXTURE_RUN)}
    row = rows["A-1-00-assemble"]
    default = backbone.state_contacts(FIXTURE_RUN, row)
    strict = backbone.state_contacts(FIXTURE_RUN, row, threshold=1.0)    # N > P a^2: about the mean force
    assert 0 < len(strict[0]) < len(default[0])
    with pytest.raises(SystemExit):
        backbone_main([FIXTURE_RUN, "--threshold", "-1"])
    assert "--threshold expects a number >= 0 (in P a^2), got -1" in capsys.readouterr().err


def test_a_state_nobody_has_is_named(tmp_path, capsys):
    (tmp_path / "summary.tsv").write_text(open(os.path.join(FIXTURE_RUN, "summary.tsv")).read())
    with pytest.raises(SystemExit) as stop:
        backbone_main([str(tmp_path)])
    assert "no equilibrated state '*-00-assemble' with dumps or stored positions" in str(stop.value)
