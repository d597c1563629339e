# SPDX-License-Identifier: GPL-2.0-only
"""A run directory records what it is (analysis/isopack_analysis/campaign/runrecord.py, RUN/run.json) and refuses to be
continued with anything else; the drivers check their arguments and deck variables before anything
is written (doc/study.md, "Variables" and "Resuming"). No LAMMPS here: a refused command must not
reach it."""
import json
import os

import pytest

from isopack_analysis.campaign import demo
from isopack_analysis.campaign import drivers
from isopack_analysis.campaign import progress
from isopack_analysis.campaign import runner
from isopack_analysis.campaign import runrecord
from isopack_analysis.campaign import study
from isopack_analysis.io import summary
from isopack_analysis.campaign import sweep


@pytest.fixture(autouse=True)
def no_lammps(monkeypatch):
    """A command that got as far as running a deck would fail loudly."""
    monkeypatch.setenv("ISOPACK_LMP", "/nonexistent/lmp-must-not-run")
    monkeypatch.delenv("ISOPACK_ALLOW_CHANGED_CODE", raising=False)


def recorded_demo(run_dir, argv):
    """run_dir as a demo with these arguments would have recorded it."""
    args = demo.parse(argv + ["--out", run_dir])
    jobs = demo.demo_jobs(args.series, args.n, args.pmax)
    runrecord.write(run_dir, jobs, {"thermo_every": 20000}, drivers.command_line("demo", argv + ["--out", run_dir]))


def written(run_dir):
    return sorted(os.listdir(run_dir)) if os.path.isdir(run_dir) else []


def test_demo_refuses_another_pmax_and_says_how_to_start_afresh(tmp_path, capsys):
    run_dir = str(tmp_path / "R")
    recorded_demo(run_dir, ["--n", "100", "--series", "A"])
    before = written(run_dir)
    assert demo.main(["--n", "100", "--series", "A", "--pmax", "1e6", "--out", run_dir]) == 2
    message = capsys.readouterr().err
    assert "A-1: pmax was 1e+08, now 1e+06" in message
    assert f"its last command: ./isopack demo --n 100 --series A --out {run_dir}" in message
    assert "To start afresh, give ./isopack demo another output directory (--out), or remove" in message
    assert written(run_dir) == before == ["run.json"]


def test_demo_refuses_other_beads(tmp_path, capsys):
    run_dir = str(tmp_path / "R")
    recorded_demo(run_dir, ["--n", "100", "--series", "A"])
    assert demo.main(["--n", "50", "--series", "A", "--out", run_dir]) == 2
    assert "A-1: n was 100, now 50" in capsys.readouterr().err


def test_demo_passes_its_variables_and_refuses_a_wrong_one(tmp_path, capsys):
    run_dir = str(tmp_path / "demo")
    assert demo.main(["--n", "100", "--series", "A", "--out", run_dir, "--var", "relax", "viscous"]) == 2
    assert "relax must be one of paper, drag, fire, cundall (got 'viscous')" in capsys.readouterr().err
    assert not os.path.exists(run_dir)
    args = demo.parse(["--var", "relax", "fire", "--var", "relax_dtmax", "3"])
    assert args.var == [["relax", "fire"], ["relax_dtmax", "3"]]


def test_series_and_samples_of_the_same_study_may_be_added(tmp_path):
    run_dir = str(tmp_path / "R")
    common = {"zeta": "0.3", "thermo_every": 50000}
    runrecord.write(run_dir, study.study_jobs(["A"], 1, 100), common)
    more = study.study_jobs(["A", "A0", "D"], 2, 100)
    assert runrecord.check(run_dir, more, dict(common, zeta="3e-1", thermo_every=1000)) == []    # output only
    # but not with other deck variables, or other beads, than the directory's jobs
    assert runrecord.check(run_dir, study.study_jobs(["D"], 1, 100), {}) == \
        ["D-1 (against A-1): assemble.lmp ran with -var zeta 0.3, now with its default",
         "D-1 (against A-1): cycle.lmp ran with -var zeta 0.3, now with its default"]
    assert runrecord.check(run_dir, study.study_jobs(["D"], 1, 200), common) == \
        ["D-1: n = 200, but the directory's jobs have n = 100 (A-1)"]


def test_assembled_only_then_cycled_then_held_to_that_cycle(tmp_path):
    run_dir = str(tmp_path / "R")
    assembled = study.study_jobs(["D"], 1, 100)
    for job in assembled:
        job.cycle = False
    runrecord.write(run_dir, assembled, {"imax": "1e-4"})
    cycled = study.study_jobs(["D"], 1, 100, pmax=1e6)
    assert runrecord.check(run_dir, cycled, {"imax": "1e-4", "imax_up": "2e-3"}) == []
    runrecord.write(run_dir, cycled, {"imax": "1e-4", "imax_up": "2e-3"})
    runrecord.write(run_dir, assembled, {"imax": "1e-4"})    # assembling again keeps the cycle recorded
    assert runrecord.check(run_dir, study.study_jobs(["D"], 1, 100), {"imax": "1e-4", "imax_up": "2e-3"}) == \
        ["D-1: pmax was 1e+06, now 1e+08"]
    assert runrecord.check(run_dir, cycled, {"imax": "1e-4"}) == \
        ["D-1: cycle.lmp ran with -var imax_up 2e-3, now with its default"]


def test_changed_decks_or_sources_are_refused_unless_allowed(tmp_path, monkeypatch):
    run_dir = str(tmp_path / "R")
    jobs = study.study_jobs(["A"], 1, 100)
    runrecord.write(run_dir, jobs)
    with open(runrecord.record_path(run_dir)) as handle:
        record = json.load(handle)
    record["sources"]["lammps-inputs/cycle.lmp"] = "0" * 16
    del record["sources"]["src/fix_press_quasistatic.cpp"]
    with open(runrecord.record_path(run_dir), "w") as handle:
        json.dump(record, handle)
    (problem,) = runrecord.check(run_dir, jobs)
    assert problem.startswith("the decks or the plugin's sources changed since this run was recorded (at commit ")
    assert problem.endswith("lammps-inputs/cycle.lmp, src/fix_press_quasistatic.cpp")
    assert "--allow-changed-code" in runrecord.refusal(run_dir, [problem])
    assert runrecord.check(run_dir, jobs, allow_changed_code=True) == []
    monkeypatch.setenv("ISOPACK_ALLOW_CHANGED_CODE", "1")
    assert runrecord.check(run_dir, jobs) == []


def test_a_sweep_variant_directory_is_run_again_with_its_variables(tmp_path):
    """isopack-analysis sweep runs each variant in its own directory, always with the same Job.extra."""
    dense = tmp_path / "dense"
    variant = {"c_dilation": "0.002", "c_agitation": "0.1"}
    run_dir = str(tmp_path / sweep.variant_label(variant))
    jobs = sweep.variant_jobs("C", 100, 3, variant, str(dense))
    runrecord.write(run_dir, jobs[:2])
    assert runrecord.check(run_dir, sweep.variant_jobs("C", 100, 3, variant, str(dense))) == []
    (problem, *_) = runrecord.check(run_dir, sweep.variant_jobs("C", 100, 2, {"c_dilation": "0.004"}, str(dense)))
    assert problem == "C-1: assemble.lmp ran with -var c_agitation 0.1, now with its default"


def test_run_jobs_refuses_without_running_or_writing(tmp_path):
    run_dir = str(tmp_path / "R")
    recorded_demo(run_dir, ["--n", "100", "--series", "A", "D"])
    jobs = demo.demo_jobs(["A", "D"], 100, 1e6)
    failures = runner.run_jobs(jobs, run_dir, 1, progress.Progress(quiet_thermo=True), common={"thermo_every": 20000})
    assert sorted(failures) == ["A-1", "D-1"]
    assert "A-1: pmax was 1e+08, now 1e+06" in failures["A-1"] and "not run" in failures["D-1"]
    assert written(run_dir) == ["run.json"]
    failures = runner.run_jobs(demo.demo_jobs(["A"], 100, 1e8), run_dir, 1, progress.Progress(),
                               common={"zeeta": "0.3"})
    assert "unknown variable 'zeeta'" in failures["A-1"] and written(run_dir) == ["run.json"]


def legacy_directory(run_dir, n=100, mu=0.3, top=1e8):
    """States written before run.json existed: A-1 assembled at 1e4 Pa and cycled up to `top`."""
    states = os.path.join(run_dir, "states")
    os.makedirs(states)
    levels = [1e4 * 10 ** (0.5 * k) for k in range(3)]
    for index, (leg, pressure) in enumerate([("assemble", 1e4), ("up", levels[1]), ("up", levels[2])]):
        if pressure > top:
            break
        stem = f"A-1-{index:02d}-{leg}"
        row = dict.fromkeys(summary.SUMMARY_COLUMNS, "0")
        row.update(series="A", sample="1", leg=leg, P=f"{pressure:.10g}", state=stem, E="7e+10", nu="0.3",
                   mu="0" if leg == "assemble" else str(mu), diameter="0.001", density="2500")
        with open(os.path.join(states, stem + ".row"), "w") as handle:
            handle.write("\t".join(row[c] for c in summary.SUMMARY_COLUMNS) + "\n")
        with open(os.path.join(states, stem + ".grains"), "w") as handle:
            handle.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\n")


def test_a_directory_without_record_is_checked_against_its_states(tmp_path):
    run_dir = str(tmp_path / "old")
    legacy_directory(run_dir)
    assert runrecord.check(run_dir, demo.demo_jobs(["A"], 100, 1e8)) == []
    assert runrecord.check(run_dir, demo.demo_jobs(["A"], 50, 1e8)) == ["A-1: its states hold 100 beads, now n = 50"]
    assert runrecord.check(run_dir, demo.demo_jobs(["A"], 100, 10 ** 4.25)) == \
        ["A-1: its cycle went up to 100000 Pa, now pmax = 17782.8 Pa"]
    assert runrecord.check(run_dir, demo.demo_jobs(["A"], 100, 1e8), {"E": "5e10"}) == \
        ["A-1: its states have E = 7e+10, now 5e+10"]
    assert runrecord.check(run_dir, demo.demo_jobs(["A0"], 100, 1e8)) == []    # A0-1 has no state yet


def test_study_checks_its_arguments_and_variables_before_anything_is_written(tmp_path, capsys):
    run_dir = str(tmp_path / "R")
    for extra, message in [(["--var", "zeeta", "0.3"], "unknown variable 'zeeta' (-var zeeta 0.3); did you mean 'zeta'?"),
                           (["--var", "zeta", "abc"], "zeta must be a number >= 0 (got 'abc')"),
                           (["--var", "zeta", "-1"], "zeta must be a number >= 0 (got '-1')"),
                           (["--var", "dtfrac", "5"], "dtfrac must be a number in (0, 0.5] (got '5')"),
                           (["--var", "E", "1e400"], "E must be a number > 0 (got '1e400': out of the range"),
                           (["--var", "n", "50"], "--var n: set by the runner from --n"),
                           (["--pmax", "5e3"], "the top of the cycle 5000 Pa must be at least the pressure of its "
                                               "start state, 10000 Pa"),
                           (["--assemble-only", "--var", "imax_up", "1e-3"],
                            "unknown variable 'imax_up' (-var imax_up 1e-3); it is a variable of cycle.lmp")]:
        assert study.main(["--dry-run", "--series", "A", "--samples", "1", "--out", run_dir] + extra) == 2, extra
        assert message in capsys.readouterr().err, extra
    for extra, message in [(["--n", "-5"], "--n must be an integer >= 10, got -5"),
                           (["--n", "3"], "--n must be an integer >= 10, got 3"),
                           # argparse alone took -1e6 for an option: "expected one argument" (issue 27)
                           (["--pmax", "-1e6"], "--pmax must be a pressure > 0 in Pa, got -1000000.0"),
                           (["--samples", "0"], "--samples must be an integer >= 1, got 0"),
                           (["--jobs", "0"], "--jobs must be an integer >= 1, got 0")]:
        with pytest.raises(SystemExit) as stop:
            study.main(["--dry-run", "--series", "A", "--out", run_dir] + extra)
        assert stop.value.code == 2 and message in capsys.readouterr().err, extra
    assert not os.path.exists(run_dir)
    assert study.main(["--dry-run", "--series", "A", "--samples", "1", "--out", run_dir, "--var", "zeta", "0.3"]) == 0
    # a variable of the assembly is for the jobs that assemble: A0 cycles A's state
    assert study.main(["--dry-run", "--series", "A", "A0", "--samples", "1", "--out", run_dir, "--var", "imax", "1e-4"]) == 0
    assert study.main(["--dry-run", "--series", "A0", "--samples", "1", "--out", run_dir, "--var", "imax", "1e-4"]) == 2
    assert "unknown variable 'imax' (-var imax 1e-4); it is a variable of assemble.lmp" in capsys.readouterr().err
