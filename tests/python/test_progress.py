# SPDX-License-Identifier: GPL-2.0-only
"""The progress lines of the decks: isopack_analysis.campaign.progress reads system.lmp's thermo columns by the names of
fix press/quasistatic's outputs (lammps-inputs/cell_outputs.lmp), not by their positions."""
import io
import re

from isopack_analysis.campaign import jobs as jobs_module
from isopack_analysis.campaign import progress


def test_thermo_fields_come_from_the_deck_by_name():
    assert progress.system_thermo_fields() == ("step", "P", "phi", "z", "stress_error", "force", "energy", "settled")
    deck = "thermo_style custom step f_cell[${cell_z}] &\n    f_cell[${cell_phi}] f_cell  # a comment\n"
    assert progress.thermo_fields(deck) == ("step", "z", "phi", "settled")


def test_a_thermo_line_parses_into_named_values():
    values = progress.parse_thermo("1200 10000 0.63 5.9 1e-3 2e-4 3e-7 0")
    assert values["phi"] == 0.63 and values["z"] == 5.9 and values["settled"] == 0.0
    assert progress.parse_thermo("Step v_Pcell f_cell[12]") is None


def test_state_lines_say_which_state_of_how_many_and_the_time_left():
    """The runner tells Progress how many states the jobs record (jobs.recorded_states) and how many are there
    already; each STATE line of an isotropic state then counts on from those."""
    stream = io.StringIO()
    lines = progress.Progress(stream=stream)
    lines.expect(17, done=2)
    lines.line("A-1", "STATE A-1-02-up P 1e5 steps 100 equilibrated 1 phi 0.64 zstar 6.0 x0 0.01")
    lines.line("A-1", "STATE A-1-triaxial-003 control 0.01 steps 10")    # a stress path's state: not counted
    first, second = stream.getvalue().splitlines()
    assert re.search(r"\[state 3 of 17, about \d+ s left\]$", first), first
    assert "state " not in second.split("STATE")[1]
    assert progress.duration(30) == "30 s" and progress.duration(600) == "10 min" and progress.duration(9000) == "2.5 h"


def test_a_job_records_its_assembled_state_and_its_cycle():
    cycle = jobs_module.Job(series="A", sample=1, protocol="A", n=100, seed=1)    # 10 kPa to 100 MPa and back
    cycled = jobs_module.Job(series="A0", sample=1, protocol="A", n=100, seed=1, source="A")
    assembled = jobs_module.Job(series="D", sample=1, protocol="D", n=100, seed=1, cycle=False)
    assert [jobs_module.recorded_states(job) for job in (cycle, cycled, assembled)] == [17, 16, 1]
