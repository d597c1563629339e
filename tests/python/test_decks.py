# SPDX-License-Identifier: GPL-2.0-only
"""The LAMMPS decks of lammps-inputs/ on small systems (doc/study.md): every deck runs and writes
what it promises (doc/data-formats.md), the summary table parses, a killed run resumes without
losing or repeating a state, the driver rebuilds summary.tsv from complete states only, and wrong
variables stop with a message that names them."""
import os
import re
import shutil
import signal
import subprocess
import time

import numpy as np
import pytest

from isopack_analysis.campaign import deckvars
from isopack_analysis.campaign import jobs
from isopack_analysis.campaign import launch
from isopack_analysis.campaign import paths
from isopack_analysis.campaign import progress
from isopack_analysis.io import readers
from isopack_analysis.campaign import runner
from isopack_analysis.campaign import runrecord
from isopack_analysis.io import summary
from deck_run import ASSEMBLE, CYCLE, LMP, N_BEADS, QUICK, deck

pytestmark = pytest.mark.skipif(not LMP, reason="ISOPACK_LMP is not set: run through ./isopack test, or "
                                "eval \"$(./isopack env)\" first")


def grains_dump(path):
    with open(path) as handle:
        lines = handle.read().splitlines()
    assert lines[0] == "ITEM: TIMESTEP"
    assert lines[2] == "ITEM: NUMBER OF ATOMS"
    count = int(lines[3])
    assert lines[4] == "ITEM: BOX BOUNDS pp pp pp"
    box = np.array([[float(x) for x in line.split()] for line in lines[5:8]])
    assert lines[8] == "ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz"
    atoms = np.array([[float(x) for x in line.split()] for line in lines[9:]])
    assert atoms.shape == (count, 13)
    return box, atoms


def contacts_dump(path):
    with open(path) as handle:
        lines = handle.read().splitlines()
    assert lines[0] == "ITEM: TIMESTEP" and lines[2] == "ITEM: NUMBER OF ENTRIES"
    assert lines[8] == "ITEM: ENTRIES batom1 batom2 N Nv Tx Ty Tz ratio h nx ny nz sliding"
    rows = np.array([[float(x) for x in line.split()] for line in lines[9:]])
    assert rows.shape == (int(lines[3]), 13)
    return rows


def test_assembling_writes_the_state_in_full(assembled):
    states = os.path.join(assembled, "states")
    for suffix in ("restart", "grains", "contacts", "row"):
        assert os.path.exists(os.path.join(states, f"A-1-00-assemble.{suffix}")), suffix
    rows = readers.read_summary_rows(assembled)
    with open(os.path.join(assembled, "summary.tsv")) as handle:
        assert handle.readline().rstrip("\n").split("\t") == summary.SUMMARY_COLUMNS
    assert len(rows) == 1
    row = rows[0]
    assert (row["series"], row["sample"], row["leg"], row["state"]) == ("A", 1.0, "assemble", "A-1-00-assemble")
    assert row["equilibrated"] == 1.0 and row["steps"] > 0 and row["mu"] == 0.0
    assert row["P"] == 1e4
    assert row["kappa"] == pytest.approx((70e9 / (1 - 0.09) / 1e4) ** (2 / 3), rel=1e-9)
    # frictionless, near random close packing (Table I: 0.637; 100 beads are looser)
    assert 0.60 < row["phi"] < 0.65 and row["M1"] == 0.0 and row["M2"] == 0.0
    # eq. (7) from the mean force holds to O(h/a) + the stress tolerance
    assert row["P_eq7"] == pytest.approx(1e4, rel=1e-2)
    assert row["zstar"] == pytest.approx(row["z"] / (1 - row["x0"]), rel=1e-9)

    box, atoms = grains_dump(os.path.join(states, "A-1-00-assemble.grains"))
    assert len(atoms) == N_BEADS
    assert np.all(atoms[:, 2] == 5e-4)
    side = box[:, 1] - box[:, 0]
    assert row["phi"] == pytest.approx(N_BEADS * np.pi / 6 * 1e-9 / np.prod(side), rel=1e-8)
    contacts = contacts_dump(os.path.join(states, "A-1-00-assemble.contacts"))
    # z = 2 N_c / n over force-carrying contacts: at most all overlapping pairs
    assert row["z"] <= 2 * len(contacts) / N_BEADS + 1e-12
    assert row["meanN"] == pytest.approx(contacts[contacts[:, 2] > 1e-4 * 1e4 * 1e-6, 2].mean(), rel=1e-6)


def test_cycle_steps_up_then_back_down(assembled, tmp_path):
    run_dir = str(tmp_path)
    status, output = deck("cycle.lmp", os.path.join(run_dir, "cycle.log"), series="A0", mu=0.0, dir=run_dir,
                          start=os.path.join(assembled, "states", "A-1-00-assemble.restart"), **CYCLE, **QUICK)
    assert status == 0, output
    rows = readers.read_summary_rows(run_dir)
    assert [r["state"] for r in rows] == ["A0-1-00-assemble", "A0-1-01-up", "A0-1-02-down"]
    assert [r["P"] for r in rows] == pytest.approx([1e4, 10 ** 4.5, 1e4], rel=1e-9)
    assert all(r["equilibrated"] == 1.0 for r in rows)
    assert rows[0]["steps"] == 0 and rows[1]["steps"] > 0
    # compression densifies; frictionless, the cycle is nearly reversible
    assert rows[1]["phi"] > rows[0]["phi"]
    assert rows[2]["phi"] == pytest.approx(rows[0]["phi"], abs=2e-3)
    for r in rows:
        for suffix in ("restart", "grains", "contacts"):
            assert os.path.getsize(os.path.join(run_dir, "states", f"{r['state']}.{suffix}")) > 0
    # run again: complete, nothing rewritten or repeated
    status, output = deck("cycle.lmp", os.path.join(run_dir, "again.log"), series="A0", mu=0.0, dir=run_dir,
                          start=os.path.join(assembled, "states", "A-1-00-assemble.restart"), **CYCLE, **QUICK)
    assert status == 0 and "nothing to do" in output, output
    assert len(readers.read_summary_rows(run_dir)) == 3


def test_killed_cycle_resumes_from_its_last_complete_state(assembled, tmp_path):
    run_dir = str(tmp_path)
    variables = dict(series="A", dir=run_dir, start=os.path.join(assembled, "states", "A-1-00-assemble.restart"),
                     **dict(CYCLE, Pmax=1e6), **QUICK)
    # 1e4 -> 1e6 Pa and back in half decades: 4 states up, 4 down, enough left after the first to be
    # killed in the middle however fast the steps are
    expected = ["A-1-00-assemble"] + [f"A-1-{k:02d}-up" for k in range(1, 5)] + \
        [f"A-1-{k:02d}-down" for k in range(5, 9)]
    command = launch.deck_command("cycle.lmp", variables, os.path.join(run_dir, "killed.log"))
    first_up = os.path.join(run_dir, "states", "A-1-01-up.row")
    with subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as proc:
        deadline = time.time() + 120
        while not os.path.exists(first_up) and proc.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        proc.send_signal(signal.SIGKILL)
    assert os.path.exists(first_up), "the cycle did not record its first state"
    done_before = sorted(name for name in os.listdir(os.path.join(run_dir, "states")) if name.endswith(".row"))
    assert expected[-1] + ".row" not in done_before, "the cycle ended before it was killed: nothing to resume"
    with open(first_up) as handle:
        first_row = handle.read()

    status, output = deck("cycle.lmp", os.path.join(run_dir, "resumed.log"), **variables)
    assert status == 0, output
    assert "starts at state" in output and "from " + os.path.join(run_dir, "states") in output
    with open(first_up) as handle:
        assert handle.read() == first_row    # a complete state is never rewritten
    summary.rebuild_summary(run_dir)
    rows = readers.read_summary_rows(run_dir)
    assert [r["state"] for r in rows] == expected
    assert all(r["equilibrated"] == 1.0 for r in rows)
    # the deck's own appended table holds each state once as well
    with open(os.path.join(run_dir, "summary.tsv")) as handle:
        states = [line.split("\t")[17] for line in handle.read().splitlines()[1:]]
    assert len(states) == len(set(states))


def test_reconstructed_vibration_C_from_a_dense_state(assembled, tmp_path):
    run_dir = str(tmp_path)
    status, output = deck("assemble.lmp", os.path.join(run_dir, "c.log"), protocol="C", n=N_BEADS, dir=run_dir,
                          dense=os.path.join(assembled, "states", "A-1-00-assemble.restart"), **ASSEMBLE)
    assert status == 0, output
    (row,) = readers.read_summary_rows(run_dir)
    assert row["state"] == "C-1-00-assemble" and row["mu"] == 0.3 and row["P"] == 1e4
    assert row["equilibrated"] == 1.0
    # recompressed with friction: mobilised, fewer contacts than the frictionless start
    assert row["M1"] > 0 and row["M2"] > 0
    (start,) = readers.read_summary_rows(assembled)
    assert row["zstar"] < start["zstar"]


def test_direct_compression_D_is_loose(tmp_path):
    run_dir = str(tmp_path)
    status, output = deck("assemble.lmp", os.path.join(run_dir, "d.log"), protocol="D", n=N_BEADS, seed=3,
                          dir=run_dir, **ASSEMBLE)
    assert status == 0, output
    (row,) = readers.read_summary_rows(run_dir)
    assert row["P"] == 1e3 and row["mu"] == 0.3 and row["equilibrated"] == 1.0
    # loose, few contacts, rattlers (Table I: 0.5923, 4.546, 11 %; 100 beads scatter more)
    assert 0.53 < row["phi"] < 0.61 and row["zstar"] < 5.2 and row["x0"] > 0.0


def test_unconverged_state_is_recorded_as_such(assembled, tmp_path):
    run_dir = str(tmp_path)
    status, output = deck("cycle.lmp", os.path.join(run_dir, "short.log"), series="S", dir=run_dir, maxsteps=50,
                          start=os.path.join(assembled, "states", "A-1-00-assemble.restart"), **CYCLE, **QUICK)
    assert status == 0, output
    assert "did not reach equilibrium in 50 steps" in output
    rows = readers.read_summary_rows(run_dir)
    assert [(r["steps"], r["equilibrated"]) for r in rows[1:]] == [(50.0, 0.0), (50.0, 0.0)]


@pytest.mark.parametrize("deck_name, variables, message", [
    ("assemble.lmp", {"protocol": "E"}, "assemble.lmp: protocol must be one of A, B, C, D (got 'E')"),
    ("assemble.lmp", {}, "unknown protocol NONE"),
    ("assemble.lmp", {"protocol": "A", "P0": 0}, "assemble.lmp: P0 must be a number > 0 (got '0')"),
    ("assemble.lmp", {"protocol": "D", "P0": -5}, "P0 must be a number > 0 (got '-5')"),
    ("assemble.lmp", {"protocol": "C", "dense": "/nonexistent/dense.restart"},
     "input file /nonexistent/dense.restart (-var dense) does not exist"),
    ("assemble.lmp", {"protocol": "A", "dtfrac": 0}, "dtfrac must be a number in (0, 0.5] (got '0')"),
    # the probe of issue 16: each of these ran (a misspelled name with the default), or failed late or obscurely
    ("assemble.lmp", {"protocol": "A", "zeeta": 0.3},
     "assemble.lmp: unknown variable 'zeeta' (-var zeeta 0.3); did you mean 'zeta'?"),
    ("assemble.lmp", {"protocol": "A", "zeta": "abc"}, "assemble.lmp: zeta must be a number >= 0 (got 'abc')"),
    ("assemble.lmp", {"protocol": "A", "E": "1e400"}, "E must be a number > 0 (got '1e400': out of the range"),
    ("assemble.lmp", {"protocol": "A", "imax": 0, "n": 100}, "assemble.lmp: imax must be a number > 0 (got '0')"),
    ("assemble.lmp", {"protocol": "A", "mu": 0.3}, "unknown variable 'mu' (-var mu 0.3); it is a variable of cycle.lmp"),
    ("cycle.lmp", {"series": "A", "P0": 1e4, "start": "/nonexistent/A.restart"},
     "input file /nonexistent/A.restart (-var start) does not exist"),
    ("cycle.lmp", {"series": "A", "P0": 1e4}, "give the start state with -var start FILE.restart"),
    ("cycle.lmp", {"series": "A", "start": "STATE"}, "give the pressure of the start state with -var P0"),
    ("cycle.lmp", {"start": "STATE"}, "give the series name with -var series NAME"),
    ("cycle.lmp", {"series": "A", "P0": 0, "start": "STATE"}, "cycle.lmp: P0 must be a number > 0 (got '0')"),
    ("cycle.lmp", {"series": "A", "P0": 1e4, "Pmax": 1e3, "start": "STATE"}, "Pmax (1000.0) must be >= P0"),
    ("cycle.lmp", {"series": "A", "P0": 1e4, "start": "STATE", "imax": 1e-3},
     "cycle.lmp: unknown variable 'imax' (-var imax 0.001); it is a variable of assemble.lmp, not of this deck"),
    ("assemble.lmp", {"protocol": "A", "relax": "viscous"},
     "assemble.lmp: relax must be one of paper, drag, fire, cundall (got 'viscous')"),
    ("cycle.lmp", {"series": "A", "P0": 1e4, "start": "STATE", "relax_dtmax": 0.5},
     "cycle.lmp: relax_dtmax must be a number >= 1 (got '0.5')"),
    ("cycle.lmp", {"series": "A", "P0": 1e4, "start": "STATE", "relax_when": "jammed"},
     "cycle.lmp: relax_when must be one of always, stress, auto (got 'jammed')"),
    ("cycle.lmp", {"series": "A", "P0": 1e4, "start": "STATE", "relax": "fire", "relax_dtmax": 2},
     "the stability limit of the damped contact: dtfrac (times relax_dtmax with relax fire) = 0.3 must be <= 0.2 "
     "with zeta = 0.7"),
    # zeta 3 ended in "Lost atoms" before the limit took the damping into account (issue 27)
    ("cycle.lmp", {"series": "A", "P0": 1e4, "start": "STATE", "zeta": 3},
     "dtfrac (times relax_dtmax with relax fire) = 0.15 must be <= 0.0623 with zeta = 3"),
    ("assemble.lmp", {"protocol": "A", "n": 3}, "assemble.lmp: n must be an integer >= 10 (got '3')"),
])
def test_wrong_variables_stop_with_a_message(assembled, tmp_path, deck_name, variables, message):
    variables = dict(variables, dir=str(tmp_path))
    if variables.get("start") == "STATE":
        variables["start"] = os.path.join(assembled, "states", "A-1-00-assemble.restart")
    status, output = deck(deck_name, os.path.join(str(tmp_path), "bad.log"), **variables)
    assert status != 0
    assert "ERROR: " in output and message in output, output
    assert not os.path.exists(os.path.join(str(tmp_path), "summary.tsv"))


def test_relax_paper_is_the_run_without_a_scheme(assembled, tmp_path):
    """-var relax paper (the default), whatever the other scheme parameters, gives bit for bit the states
    of a run that does not name it: fix relax paper is never called (and is bit for bit the run without
    the fix: tests/lammps, PaperIsBitForBitTheRunWithoutTheFix)."""
    dumps = {}
    for label, extra in (("default", {}), ("paper", {"relax": "paper", "relax_rate": 3})):
        run_dir = str(tmp_path / label)
        status, output = deck("cycle.lmp", os.path.join(run_dir + ".log"), series="A", dir=run_dir,
                              start=os.path.join(assembled, "states", "A-1-00-assemble.restart"), **CYCLE, **QUICK,
                              **extra)
        assert status == 0, output
        with open(os.path.join(run_dir, "states", "A-1-02-down.grains")) as handle:
            dumps[label] = handle.read()
    assert dumps["paper"] == dumps["default"]


@pytest.mark.parametrize("relax", [{"relax": "drag"}, {"relax": "fire"}, {"relax": "fire", "relax_dtmax": 1},
                                   {"relax": "cundall"}, {"relax": "fire", "relax_when": "stress"}])
def test_every_relaxation_scheme_reaches_the_equilibrium_of_the_cycle(assembled, tmp_path, relax):
    """Each scheme through the decks (scheme.lmp): a step up and back down, every state in equilibrium
    (the cell's own test: forces, moments, stress, kinetic energy), near the states of paper."""
    run_dir = str(tmp_path)
    status, output = deck("cycle.lmp", os.path.join(run_dir, "cycle.log"), series="A", dir=run_dir,
                          start=os.path.join(assembled, "states", "A-1-00-assemble.restart"), **CYCLE, **QUICK,
                          **relax)
    assert status == 0, output
    rows = readers.read_summary_rows(run_dir)
    assert [r["state"] for r in rows] == ["A-1-00-assemble", "A-1-01-up", "A-1-02-down"]
    assert all(r["equilibrated"] == 1.0 and r["steps"] < 3000000 for r in rows)
    assert rows[1]["phi"] > rows[0]["phi"]
    assert rows[2]["phi"] == pytest.approx(rows[0]["phi"], abs=5e-3)


def test_reconstructed_vibration_C_runs_its_flight_without_the_scheme(assembled, tmp_path):
    """C's dilation and free flight are the protocol's own dynamics: assemble.lmp removes the scheme
    there (and its gate, which reads fix cell: relax_when auto is stress while assembling) and puts it
    back for the recompression."""
    run_dir = str(tmp_path)
    status, output = deck("assemble.lmp", os.path.join(run_dir, "c.log"), protocol="C", n=N_BEADS, dir=run_dir,
                          dense=os.path.join(assembled, "states", "A-1-00-assemble.restart"), relax="drag",
                          **ASSEMBLE)
    assert status == 0, output
    (row,) = readers.read_summary_rows(run_dir)
    assert row["state"] == "C-1-00-assemble" and row["equilibrated"] == 1.0 and row["M1"] > 0


def test_summary_is_rebuilt_from_complete_states_only(assembled, tmp_path):
    run_dir = str(tmp_path)
    os.makedirs(os.path.join(run_dir, "states"))
    with open(os.path.join(assembled, "states", "A-1-00-assemble.row")) as handle:
        row = handle.read()
    fields = row.rstrip("\n").split("\t")
    later = "\t".join(fields[:17] + ["A-1-01-up"] + fields[18:]) + "\n"
    later = later.replace("\tassemble\t", "\tup\t", 1)
    for name, text in [("A-1-01-up.row", later), ("A-1-00-assemble.row", row),
                       ("A-1-02-up.row", row[: len(row) // 2])]:    # torn: being written when killed
        with open(os.path.join(run_dir, "states", name), "w") as handle:
            handle.write(text)
    with open(os.path.join(run_dir, "summary.tsv"), "w") as handle:
        handle.write("stale\n" + row + row)
    assert summary.rebuild_summary(run_dir) == 2
    rows = readers.read_summary_rows(run_dir)
    assert [r["state"] for r in rows] == ["A-1-00-assemble", "A-1-01-up"]


def test_cycle_pressures_match_the_deck():
    levels = jobs.cycle_pressures(1e3, 1e8)
    assert len(levels) == 21 and levels[10] == pytest.approx(1e8) and levels[-1] == 1e3
    assert all(b / a == pytest.approx(10 ** 0.5) for a, b in zip(levels[:10], levels[1:11]))


@pytest.mark.skipif(shutil.which("mpirun") is None, reason="mpirun is not installed")
def test_two_ranks_give_the_same_cycle_as_one(assembled, tmp_path):
    rows = {}
    for ranks in (1, 2):
        run_dir = str(tmp_path / f"np{ranks}")
        variables = dict(series="A", dir=run_dir, start=os.path.join(assembled, "states", "A-1-00-assemble.restart"),
                         **CYCLE, **QUICK)
        command = launch.deck_command("cycle.lmp", variables, os.path.join(str(tmp_path), f"np{ranks}.log"), ranks)
        result = subprocess.run(command, capture_output=True, text=True, timeout=240)
        assert result.returncode == 0, result.stdout + result.stderr
        rows[ranks] = readers.read_summary_rows(run_dir)
    assert [r["state"] for r in rows[1]] == [r["state"] for r in rows[2]]
    for one, two in zip(rows[1], rows[2]):
        assert one["steps"] == two["steps"]
        for key in ("phi", "z", "zstar", "x0", "Z2", "meanN", "wtilde"):
            assert two[key] == pytest.approx(one[key], rel=1e-8), (one["state"], key)


BROKEN_DECOMPRESSION = os.path.join(os.path.dirname(__file__), "fixtures", "decompression-D200")


@pytest.mark.parametrize("imax_contract, breaks", [("1e-5", True), (None, False)])
def test_decompression_that_broke_the_network_no_longer_does(tmp_path, imax_contract, breaks):
    """State 06 of this D packing (31.6 -> 10 kPa) lost its network while a contraction was capped at
    the decompression cap (imax_contract = imax_down, the old rule); capped as a compression it keeps
    its network (doc/study.md, "Decompression")."""
    run_dir = str(tmp_path / "run")
    shutil.copytree(BROKEN_DECOMPRESSION, run_dir)
    start = os.path.join(run_dir, "states", "D-1-05-down.restart")
    extra = {"imax_contract": imax_contract} if imax_contract else {}
    status, output = deck("cycle.lmp", os.path.join(run_dir, "cycle.log"), series="D", P0=1e3, Pmax=1e5,
                          start=start, dir=run_dir, thermo_every=100000, **extra)
    assert status == 0, output
    assert "starts at state 6" in output
    rows = {row["state"]: row for row in readers.read_summary_rows(run_dir)}
    first = rows["D-1-06-down"]
    assert first["equilibrated"] == 1.0
    assert (first["broken_steps"] > 0) == breaks
    assert ("WARNING: cycle.lmp: the contact network of D-1-06-down broke" in output) == breaks
    if not breaks:
        assert all(row["broken_steps"] == 0 for name, row in rows.items() if name >= "D-1-06")


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("deck_name, name, value", [
    ("assemble.lmp", "zeeta", "0.3"), ("assemble.lmp", "dtfrac", "5"), ("assemble.lmp", "n", "-5"),
    ("assemble.lmp", "seed", "1.5"), ("cycle.lmp", "broken_stress", "2"), ("cycle.lmp", "imax_contract", "-1e-5"),
    ("cycle.lmp", "relax", "FIRE"), ("assemble.lmp", "relax_cundall", "1"),
])
def test_decks_and_drivers_refuse_a_variable_in_the_same_words(tmp_path, deck_name, name, value, ranks):
    """check_variables (C++, in the decks, on every rank) and isopack_analysis.campaign.deckvars (the drivers' --var)."""
    if ranks == 2 and shutil.which("mpirun") is None:
        pytest.skip("mpirun is not installed")
    (expected,) = deckvars.problems({name: value}, [deck_name])
    command = launch.deck_command(deck_name, {"dir": str(tmp_path), name: value}, str(tmp_path / "bad.log"), ranks)
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert result.returncode != 0
    assert "ERROR: " + expected in result.stdout + result.stderr
    assert not os.path.exists(tmp_path / "states")


def test_the_variables_table_lists_every_variable_of_the_decks_and_the_docs_name_them():
    """variables.tsv against the decks: each `index` variable and each one looked up with is_defined
    (a variable given only with -var) is in the table for its deck, and each table entry is used."""
    table = deckvars.load()
    used = {}
    for deck_name in ("settings.lmp", "assemble.lmp", "cycle.lmp", "probe_moduli.lmp", "triaxial.lmp", "shear.lmp",
                      "oedometric.lmp"):
        with open(os.path.join(paths.deck_dir(), deck_name)) as handle:
            text = handle.read()
        if deck_name in ("triaxial.lmp", "shear.lmp", "oedometric.lmp"):    # the checks they share
            with open(os.path.join(paths.deck_dir(), "path_checks.lmp")) as handle:
                text += handle.read()
        names = set(re.findall(r"variable\s+(\w+)\s+index", text)) | set(re.findall(r"is_defined\(variable,(\w+)\)", text))
        names.discard("fresh_pair")    # set by assemble.lmp itself, for system.lmp
        for name in names:
            entries = [v for v in table if v.name == name]
            assert entries, f"{deck_name}: variable {name} is not in variables.tsv"
            if deck_name != "settings.lmp":
                assert entries[0].used_by(deck_name), f"variables.tsv: {name} is used by {deck_name}"
            used.setdefault(name, set()).add(deck_name)
    for variable in table:
        assert variable.name in used, f"variables.tsv: {variable.name} is used by no deck"
        if variable.decks == "all":
            assert "settings.lmp" in used[variable.name] or variable.name == "deckdir", variable.name
    with open(os.path.join(paths.root_dir(), "doc", "study.md")) as handle:
        study = handle.read()
    for variable in table:
        assert f"`{variable.name}`" in study, f"doc/study.md does not describe the variable {variable.name}"


def test_the_runner_gives_each_deck_its_own_variables(assembled, tmp_path):
    """run_jobs on a directory written by the decks alone (no run.json: adopted after checking its
    states), with variables of both decks: each deck gets its own, the run is recorded."""
    run_dir = str(tmp_path / "run")
    shutil.copytree(os.path.join(assembled, "states"), os.path.join(run_dir, "states"))
    job = jobs.Job(series="A", sample=1, protocol="A", n=N_BEADS, seed=5, pmax=CYCLE["Pmax"],
                   extra=dict(ASSEMBLE, imax_down=1e-3))
    failures = runner.run_jobs([job], run_dir, 1, progress.Progress(quiet_thermo=True))
    assert failures == {}
    rows = readers.read_summary_rows(run_dir)
    assert [r["state"] for r in rows] == ["A-1-00-assemble", "A-1-01-up", "A-1-02-down"]
    record = runrecord.load(run_dir)
    assert record["jobs"]["A-1"]["n"] == N_BEADS and record["jobs"]["A-1"]["cycle"]["variables"]["imax_down"] == "0.001"
    assert "imax" in record["jobs"]["A-1"]["assemble"] and "imax" not in record["jobs"]["A-1"]["cycle"]["variables"]
    again = runner.run_jobs([jobs.Job(series="A", sample=1, protocol="A", n=2 * N_BEADS, seed=5, pmax=CYCLE["Pmax"],
                                      extra=dict(ASSEMBLE, imax_down=1e-3))], run_dir, 1, progress.Progress())
    assert "A-1: n was 100, now 200" in again["A-1"]
