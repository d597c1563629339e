# SPDX-License-Identifier: GPL-2.0-only
"""The progress lines of the decks: isopack_analysis.campaign.progress reads system.lmp's thermo columns by the names of
fix press/quasistatic's outputs (lammps-inputs/cell_outputs.lmp), not by their positions."""
from isopack_analysis.campaign import progress


def test_thermo_fields_come_from_the_deck_by_name():
    assert progress.THERMO_FIELDS == ("step", "P", "phi", "z", "stress_error", "force", "energy", "settled")
    deck = "thermo_style custom step f_cell[${cell_z}] &\n    f_cell[${cell_phi}] f_cell  # a comment\n"
    assert progress.thermo_fields(deck) == ("step", "z", "phi", "settled")


def test_a_thermo_line_parses_into_named_values():
    values = progress.parse_thermo("1200 10000 0.63 5.9 1e-3 2e-4 3e-7 0")
    assert values["phi"] == 0.63 and values["z"] == 5.9 and values["settled"] == 0.0
    assert progress.parse_thermo("Step v_Pcell f_cell[12]") is None
