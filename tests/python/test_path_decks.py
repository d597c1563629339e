# SPDX-License-Identifier: GPL-2.0-only
"""The stress-path decks (lammps-inputs/triaxial.lmp, shear.lmp, oedometric.lmp; doc/study.md "Stress
paths") on 100 beads: each records what it promises in paths.tsv and states/, its rows are what the
dumps give (recomputed by isopack_analysis.measure.stress_paths), a path resumed from its last state continues
it as if it had not stopped, a shear runs through a flip of the cell, the oedometric sides do not move,
and wrong variables stop with a message. The drivers' side (study --path, paths.tsv rebuilt from the
row files, the run record) is tested without LAMMPS at the end."""
import os

import numpy as np
import pytest

from isopack_analysis.campaign import jobs as jobs_module
from isopack_analysis.campaign import runrecord
from isopack_analysis.io import paths_table
from isopack_analysis.measure import stress_paths
from isopack_analysis.campaign import study
from isopack_analysis.io import summary
from deck_run import LMP, QUICK, deck

needs_lammps = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test")
PATH = dict(QUICK, P=1e4)


@pytest.fixture(scope="module")
def start_state(assembled):
    """State A of 100 beads at 10 kPa (frictionless assembly: test_decks's)."""
    return os.path.join(assembled, "states", "A-1-00-assemble.restart")


def run_path(name, run_dir, start, **variables):
    status, output = deck(f"{name}.lmp", os.path.join(run_dir, f"{name}-{len(os.listdir(run_dir))}.log"),
                          series="A", start=start, dir=run_dir, **dict(PATH, **variables))
    assert status == 0, output
    return output


def rows_of(run_dir):
    return stress_paths.read_paths(run_dir)


def stress_matrix(row):
    tensor = np.zeros((3, 3))
    for name, (a, b) in zip(stress_paths.STRESS_COMPONENTS, stress_paths.VOIGT_INDICES):
        tensor[a, b] = tensor[b, a] = row[f"sigma_{name}"]
    return tensor


@needs_lammps
def test_triaxial_path_records_every_state_as_its_dumps_say(start_state, tmp_path):
    run_dir = str(tmp_path)
    run_path("triaxial", run_dir, start_state, inertia=1e-3, strain_max=0.02, dstrain=0.01)
    rows = rows_of(run_dir)
    assert [r["state"] for r in rows] == [f"A-1-triaxial-{k:03d}" for k in range(3)]
    assert [r["tested"] for r in rows] == [1, 0, 0] and rows[0]["equilibrated"] == 1
    assert [r["control"] for r in rows] == pytest.approx([0.0, 0.01, 0.02], abs=1e-5)
    for row in rows:
        assert row["strain_z"] == row["control"]
        # the invariants from the recorded tensor
        p, q = stress_paths.invariants(stress_matrix(row))
        assert row["p"] == pytest.approx(p, rel=1e-8) and row["q"] == pytest.approx(q, rel=1e-8)
        assert row["fabric_xx"] + row["fabric_yy"] + row["fabric_zz"] == pytest.approx(1.0, abs=1e-8)
    # compressed along z at constant lateral stress: the deviator grows, the fabric leans to z
    assert rows[2]["q"] > 0.3 * rows[2]["p"] and rows[2]["sigma_zz"] > 1.3e4
    assert rows[2]["fabric_zz"] > rows[0]["fabric_zz"]
    assert rows[2]["strain_x"] < 0 and rows[2]["strain_y"] < 0    # the lateral sides open
    largest_stress, largest_phi, checked = stress_paths.dump_check(rows, run_dir)
    assert checked == 3 and largest_stress < 1e-8 and largest_phi < 1e-9


@needs_lammps
def test_triaxial_path_resumed_from_its_last_state_continues_it(start_state, tmp_path):
    continuous, resumed = str(tmp_path / "continuous"), str(tmp_path / "resumed")
    for run_dir in (continuous, resumed):
        os.makedirs(run_dir)
    run_path("triaxial", continuous, start_state, inertia=1e-3, strain_max=0.03, dstrain=0.01)
    run_path("triaxial", resumed, start_state, inertia=1e-3, strain_max=0.01, dstrain=0.01)
    first = open(os.path.join(resumed, "states", "A-1-triaxial-001.row")).read()
    output = run_path("triaxial", resumed, start_state, inertia=1e-3, strain_max=0.03, dstrain=0.01)
    assert "from state 2" in output
    assert open(os.path.join(resumed, "states", "A-1-triaxial-001.row")).read() == first    # nothing rewritten
    summary.rebuild_paths(resumed)
    one, two = rows_of(continuous), rows_of(resumed)
    assert [r["state"] for r in one] == [r["state"] for r in two]
    for a, b in zip(one, two):
        for name in summary.PATHS_COLUMNS:
            if name not in ("wall_s",) + paths_table.TEXT_COLUMNS:
                assert b[name] == pytest.approx(a[name], rel=1e-9, abs=1e-12), (a["state"], name)
    output = run_path("triaxial", resumed, start_state, inertia=1e-3, strain_max=0.03, dstrain=0.01)
    assert "nothing to do" in output


@needs_lammps
def test_simple_shear_runs_through_a_flip_of_the_cell(start_state, tmp_path):
    run_dir = str(tmp_path)
    run_path("shear", run_dir, start_state, mu=0.0, inertia=1e-2, gamma_max=0.6, dgamma=0.3)
    rows = rows_of(run_dir)
    assert [r["control"] for r in rows] == pytest.approx([0.0, 0.3, 0.6], abs=1e-5)
    assert all(r["gamma_xy"] == r["control"] for r in rows)
    # plane strain: x and z held; sigma_yy near P (the normal stress), a shear stress resisting the shear
    assert all(r["strain_x"] == 0.0 and r["strain_z"] == 0.0 for r in rows)
    assert rows[2]["sigma_xy"] < 0 and -rows[2]["sigma_xy"] / rows[2]["sigma_yy"] > 0.02
    with open(os.path.join(run_dir, "states", "A-1-shear-002.grains")) as handle:
        lines = handle.read().splitlines()
    assert lines[4] == "ITEM: BOX BOUNDS xy xz yz pp pp pp"
    # gamma = 0.6 is past half a side: the cell was flipped, its tilt now B - A, about -0.4 L
    xy = float(lines[5].split()[2])
    length = float(lines[6].split()[1]) - float(lines[6].split()[0])
    assert xy / length == pytest.approx(0.6 - 1.0, abs=0.05)
    largest_stress, _, checked = stress_paths.dump_check(rows, run_dir)
    assert checked == 3 and largest_stress < 1e-8


@needs_lammps
def test_oedometric_path_holds_the_sides_and_tests_the_axial_stress(start_state, tmp_path):
    run_dir = str(tmp_path)
    run_path("oedometric", run_dir, start_state, mu=0.3, Pmax=1e5)
    rows = rows_of(run_dir)
    assert [r["control"] for r in rows] == pytest.approx([1e4, 10 ** 4.5, 1e5, 10 ** 4.5, 1e4], rel=1e-9)
    assert all(r["tested"] == 1 and r["equilibrated"] == 1 for r in rows)
    for r in rows:
        assert r["sigma_zz"] == pytest.approx(r["control"], rel=2e-3)    # QUICK's stress tolerance, 1e-3
        assert r["strain_x"] == 0.0 and r["strain_y"] == 0.0
    loading = [r for r in rows[1:3]]
    for r in loading:
        k0 = 0.5 * (r["sigma_xx"] + r["sigma_yy"]) / r["sigma_zz"]
        assert 0.2 < k0 < 1.0
    assert rows[2]["strain_z"] > rows[1]["strain_z"] > 0


@needs_lammps
@pytest.mark.parametrize("deck_name, variables, message", [
    ("triaxial.lmp", {"series": "A", "start": "STATE"}, "give the stress of the path with -var P PRESSURE"),
    ("triaxial.lmp", {"series": "A", "P": 1e4}, "give the start state with -var start FILE.restart"),
    ("triaxial.lmp", {"series": "A", "P": 1e4, "start": "STATE", "inertia": 0},
     "triaxial.lmp: inertia must be a number > 0 (got '0')"),
    ("shear.lmp", {"series": "A", "P": 1e4, "start": "STATE", "shear_lateral": "free"},
     "shear.lmp: shear_lateral must be one of fixed, stress (got 'free')"),
    ("shear.lmp", {"series": "A", "P": 1e4, "start": "STATE", "strain_max": 0.2},
     "unknown variable 'strain_max' (-var strain_max 0.2); it is a variable of triaxial.lmp"),
    ("oedometric.lmp", {"series": "A", "P": 1e4, "Pmax": 1e3, "start": "STATE"}, "Pmax (1000.0) must be >= P"),
])
def test_wrong_path_variables_stop_with_a_message(start_state, tmp_path, deck_name, variables, message):
    variables = dict(variables, dir=str(tmp_path))
    if variables.get("start") == "STATE":
        variables["start"] = start_state
    status, output = deck(deck_name, os.path.join(str(tmp_path), "bad.log"), **variables)
    assert status != 0
    assert "ERROR: " in output and message in output, output
    assert not os.path.exists(os.path.join(str(tmp_path), "paths.tsv"))


# ---------------------------------------------------------------- the drivers, without LAMMPS

def write_path_row(run_dir, state, text):
    os.makedirs(os.path.join(run_dir, "states"), exist_ok=True)
    with open(os.path.join(run_dir, "states", state + ".row"), "w") as handle:
        handle.write(text)


def path_row(state, index):
    values = {name: "0" for name in summary.PATHS_COLUMNS}
    values.update(series="A", sample="1", path="triaxial", index=str(index), state=state, P="1e4", p="1e4", q="0",
                  sigma_xx="1e4", sigma_yy="1e4", sigma_zz="1e4")
    return "\t".join(values[name] for name in summary.PATHS_COLUMNS) + "\n"


def test_paths_table_is_rebuilt_from_complete_path_rows_only(tmp_path):
    run_dir = str(tmp_path)
    write_path_row(run_dir, "A-1-triaxial-010", path_row("A-1-triaxial-010", 10))
    write_path_row(run_dir, "A-1-triaxial-002", path_row("A-1-triaxial-002", 2))
    torn = path_row("A-1-triaxial-011", 11)
    write_path_row(run_dir, "A-1-triaxial-011", torn[: len(torn) // 2])
    write_path_row(run_dir, "A-1-00-assemble", "not a path row\n")    # an isotropic state's row: not a path's
    assert summary.rebuild_paths(run_dir) == 2
    assert [r["state"] for r in stress_paths.read_paths(run_dir)] == ["A-1-triaxial-002", "A-1-triaxial-010"]
    assert summary.read_rows(run_dir) == []    # the isotropic table does not take the path rows


def test_study_with_a_path_runs_the_path_deck_instead_of_the_cycle(capsys, tmp_path):
    out = str(tmp_path / "run")
    assert study.main(["--path", "triaxial", "--path-p", "2e4", "--series", "A", "D", "A0", "--samples", "1",
                       "--n", "50", "--dry-run", "--out", out]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("A-1:") and "triaxial at P 2e+04" in line for line in lines), lines
    assert any(line.startswith("A0-1:") and "mu 0.0" in line and "starts from A-1" in line for line in lines)
    jobs = study.study_jobs(["A", "D"], 1, 50)
    jobs_module.set_path(jobs, "oedometric")
    assert [j.path_stress for j in jobs] == [1e4, 1e3]    # the start states' pressures by default
    from isopack_analysis.campaign.jobs import job_decks
    assert job_decks(jobs[0]) == ["assemble.lmp", "oedometric.lmp"]
    # --assemble-only assembles only; the same command without it runs the path later
    assert study.main(["--path", "triaxial", "--assemble-only", "--series", "A", "--samples", "1", "--n", "50",
                       "--dry-run", "--out", out]) == 0
    assert "triaxial" not in capsys.readouterr().out


def test_run_record_refuses_another_stress_of_the_same_path(tmp_path):
    run_dir = str(tmp_path)
    jobs = study.study_jobs(["A"], 1, 50)
    jobs_module.set_path(jobs, "triaxial", 1e4)
    assert runrecord.check(run_dir, jobs, {"inertia": "1e-4"}) == []
    runrecord.write(run_dir, jobs, {"inertia": "1e-4"}, "test")
    assert runrecord.check(run_dir, jobs, {"inertia": "1e-4"}) == []
    problems = runrecord.check(run_dir, jobs, {"inertia": "1e-3"})
    assert any("triaxial.lmp ran with -var inertia 1e-4, now with -var inertia 1e-3" in p for p in problems), problems
    other = study.study_jobs(["A"], 1, 50)
    jobs_module.set_path(other, "triaxial", 2e4)
    assert any("the triaxial path's P was 10000, now 20000" in p for p in runrecord.check(run_dir, other,
                                                                                         {"inertia": "1e-4"}))
    # another path of the same job adds to the record
    shear = study.study_jobs(["A"], 1, 50)
    jobs_module.set_path(shear, "shear", 1e4)
    assert runrecord.check(run_dir, shear, {"inertia": "1e-4"}) == []
    runrecord.write(run_dir, shear, {"inertia": "1e-4"}, "test")
    assert set(runrecord.load(run_dir)["jobs"]["A-1"]["paths"]) == {"triaxial", "shear"}
