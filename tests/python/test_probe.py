# SPDX-License-Identifier: GPL-2.0-only
"""lammps-inputs/probe_moduli.lmp against the stiffness matrix (doc/moduli.md, "Probes"): a frictional D
packing of 200 beads with mobilised friction (tests/python/fixtures/decompression-D200, state 05 at
31.6 kPa), probed at strains 1e-7 and 1e-6, volumetric and deviatoric: every probe modulus within 3 % of
the same combination of the matrix's C (measured: 0.4 %)."""
import os

import pytest

from isopack_analysis.campaign import paths
from isopack_analysis.cli.measures import probe_main
from isopack_analysis.measure import probe
from isopack_analysis.io.state import Material
from deck_run import LMP, deck

pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test, or "
                                "eval \"$(./isopack env)\" first")
START = os.path.join(paths.root_dir(), "tests", "python", "fixtures", "decompression-D200", "states",
                     "D-1-05-down.restart")


@pytest.mark.parametrize("relax", [{}, {"relax": "fire"}])
def test_probes_agree_with_the_stiffness_matrix(tmp_path, relax):
    """Also with FIRE for the fixed-cell relaxations (relax fire: the deck's scheme instead of fix
    viscous; measured 2x fewer steps, the same moduli within 0.25 %)."""
    status, output = deck("probe_moduli.lmp", str(tmp_path / "probe.log"), start=START, dir=str(tmp_path),
                          decades=2, thermo_every=100000, **relax)
    assert status == 0, output
    assert "PROBES DONE" in output
    rows = probe.comparison(str(tmp_path), Material(70e9, 0.3))
    assert sorted((name, amplitude) for name, amplitude, *_ in rows) == sorted(
        (name, amplitude) for name in ("volumetric", "deviatoric_xy", "deviatoric_yz") for amplitude in (1e-7, 1e-6))
    for name, amplitude, steps, mine, matrix, difference, _ in rows:
        assert 0 < steps < 2000000, (name, amplitude)
        assert abs(difference) < 0.03, (name, amplitude, mine, matrix)
    assert probe_main([str(tmp_path)]) == 0


def test_the_probe_deck_refuses_an_unknown_variable(tmp_path):
    status, output = deck("probe_moduli.lmp", str(tmp_path / "probe.log"), start=START, dir=str(tmp_path),
                          strian=1e-7)
    assert status != 0 and "unknown variable 'strian'" in output
