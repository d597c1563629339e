# SPDX-License-Identifier: GPL-2.0-only
"""Runs the LAMMPS decks of lammps-inputs/ for a study: jobs, their order and resumption.

A job is one sample of one series: the assembling deck (skipped by the deck itself when the
assembled state is complete) and then the cycle deck (which continues after its last complete
state). A state is complete when its `states/<stem>.row` file exists; that file is written last,
after the restart, grain and contact files (lammps-inputs/record.lmp). summary.tsv is rebuilt from
the row files (analysis/isopack_analysis/io/summary.py), so a run killed at any moment loses only the state in progress,
and never holds a row twice (doc/study.md). One deck is launched by analysis/isopack_analysis/campaign/launch.py.
"""
import math
import glob
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor

from .. import AnalysisError
from . import deckvars, runlock, runrecord
from .jobs import MIN_BEADS, job_decks, recorded_states
from .launch import RunError, run_deck, snapshot_decks
from ..io.summary import STEM, rebuild_paths, rebuild_summary


def run_job(job, run_dir, progress, ranks=1, common=None, decks=None):
    """Assembles (if needed) and cycles one job; both decks resume by themselves."""
    states = os.path.join(run_dir, "states")
    logs = os.path.join(run_dir, "logs")
    os.makedirs(logs, exist_ok=True)
    variables = {"dir": run_dir, "sample": job.sample, "summary": os.path.join(run_dir, "summary.tsv")}
    variables.update(common or {})
    variables.update(job.extra)
    table = deckvars.load(deckvars.table_path(decks))
    attempt = time.strftime("%Y%m%d-%H%M%S")
    if job.source is None:
        assemble = dict(variables, protocol=job.protocol, series=job.series, n=job.n, seed=job.seed)
        if job.protocol == "C":
            dense = os.path.join(states, job.assembled_stem("A") + ".restart")
            if os.path.exists(os.path.join(states, job.assembled_stem("A") + ".row")):
                assemble["dense"] = dense
        run_deck("assemble.lmp", deckvars.for_deck(assemble, "assemble.lmp", table),
                 os.path.join(logs, f"{job.name}-assemble-{attempt}.log"), job.name, progress, ranks, decks)
        start = job.assembled_stem()
    else:
        start = job.assembled_stem(job.source)
    if job.path:
        run_path(job, variables, os.path.join(states, start + ".restart"), logs, attempt, progress, ranks, decks, table)
        return
    if not job.cycle:
        return
    cycle = dict(variables, series=job.series, start=os.path.join(states, start + ".restart"),
                 P0=f"{float(variables.get('P0', job.pressure)):.10g}", Pmax=f"{job.pmax:.10g}", mu=job.mu)
    run_deck("cycle.lmp", deckvars.for_deck(cycle, "cycle.lmp", table),
             os.path.join(logs, f"{job.name}-cycle-{attempt}.log"), job.name, progress, ranks, decks)


def run_path(job, variables, start, logs, attempt, progress, ranks, decks, table):
    """The job's stress path from its start state (the deck resumes by itself); paths.tsv rebuilt."""
    deck = f"{job.path}.lmp"
    path = dict(variables, series=job.series, start=start, P=f"{job.path_stress:.10g}", mu=job.mu,
                Pmax=f"{job.pmax:.10g}")    # the top of the oedometric path (--pmax); the other paths have none
    try:
        run_deck(deck, deckvars.for_deck(path, deck, table), os.path.join(logs, f"{job.name}-{job.path}-{attempt}.log"),
                 job.name, progress, ranks, decks)
    finally:
        rebuild_paths(variables["dir"])


def dependencies(job, jobs):
    """Jobs that must finish first: the one that assembles this job's start state, and for C the
    frictionless A state it is made from."""
    names = []
    if job.source is not None:
        names.append(f"{job.source}-{job.sample}")
    if job.protocol == "C" and job.source is None:
        names.append(f"A-{job.sample}")
    known = {j.name for j in jobs}
    return [name for name in names if name in known]


# Variables the runner gives the decks itself, from each job: never from a driver's --var.
JOB_VARIABLES = {"dir": "the run directory", "summary": "the run directory", "sample": "the job",
                 "deckdir": "the run's copy of the decks", "protocol": "the series", "series": "the series",
                 "n": "--n", "seed": "the sample", "start": "the series", "Pmax": "--pmax", "mu": "the series",
                 "P": "--path-p"}


def job_problems(jobs, common=None):
    """What is wrong with what the jobs ask, before anything runs: beads, the top of the cycle, and
    deck variables that the jobs' decks do not know or whose values are not of their form
    (deckvars: the table the decks check themselves). A list of messages."""
    table = deckvars.load()
    problems = []

    def add(message):
        if message not in problems:
            problems.append(message)

    def add_variables(variables, decks):
        for name in variables:
            if name in JOB_VARIABLES:
                add(f"--var {name}: set by the runner from {JOB_VARIABLES[name]}, not as a deck variable")
        if decks:
            for message in deckvars.problems({k: v for k, v in variables.items() if k not in JOB_VARIABLES},
                                             decks, table):
                add(message)

    # a common variable goes to every deck of every job that knows it (an assembly's imax is not
    # given to A0's cycle): it must be known to one of them; a job's own, to one of its decks
    add_variables(common or {}, sorted({deck for job in jobs for deck in job_decks(job)}))
    for job in jobs:
        if job.n < MIN_BEADS:
            add(f"n = {job.n}: a packing needs at least {MIN_BEADS} beads, else its periodic cell is less than two "
                "diameters across (--n)")
        if job.cycle and not (math.isfinite(job.pmax) and job.pmax >= job.pressure):
            add(f"{job.series}: the top of the cycle {job.pmax:g} Pa must be at least the pressure of its start "
                f"state, {job.pressure:g} Pa (--pmax)")
        add_variables(job.extra, job_decks(job))
    return problems


def recorded_rows(run_dir, jobs):
    """The isotropic states of these jobs already recorded in run_dir (their states/*.row files)."""
    names = {job.name for job in jobs}
    stems = (os.path.basename(path)[:-len(".row")] for path in glob.glob(os.path.join(run_dir, "states", "*.row")))
    return [stem for stem in stems if (match := STEM.match(stem)) and f"{match['series']}-{match['sample']}" in names]


def run_jobs(jobs, run_dir, workers, progress, ranks=1, common=None, command=None, allow_changed_code=False):
    """Runs the jobs, `workers` at a time, each after those it depends on; returns the failures.
    Nothing runs (every job fails with the reason) if a deck variable is wrong or if run_dir holds
    another run (runrecord); otherwise the run is recorded in run_dir/run.json first. run_dir's lock
    (runlock) is held throughout: another driver there raises AnalysisError naming this one."""
    problems = job_problems(jobs, common)
    if problems:
        return {job.name: "not run: " + "; ".join(problems) for job in jobs}
    with runlock.held(run_dir, command):
        return _run_locked(jobs, run_dir, workers, progress, ranks, common, command, allow_changed_code)


def _run_locked(jobs, run_dir, workers, progress, ranks, common, command, allow_changed_code):
    problems = runrecord.check(run_dir, jobs, common, allow_changed_code)
    if problems:
        return {job.name: "not run: " + runrecord.refusal(run_dir, problems) for job in jobs}
    runrecord.write(run_dir, jobs, common, command)
    rebuild_summary(run_dir)
    progress.expect(sum(recorded_states(job) for job in jobs), len(recorded_rows(run_dir, jobs)))
    decks = snapshot_decks(run_dir)
    done = {job.name: threading.Event() for job in jobs}
    failures = {}

    def work(job):
        for name in dependencies(job, jobs):
            done[name].wait()
            if name in failures:
                failures[job.name] = f"not run: {name} failed"
                done[job.name].set()
                return
        try:
            progress.say(job.name, "started")
            run_job(job, run_dir, progress, ranks, common, decks)
            progress.say(job.name, "finished")
        except RunError as error:
            failures[job.name] = str(error)
            progress.say(job.name, f"FAILED: {error}")
        finally:
            done[job.name].set()

    # a job waits inside its worker for its dependencies: order the queue so that those come first
    ordered = sorted(jobs, key=lambda job: len(dependencies(job, jobs)))
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        list(pool.map(work, ordered))
    try:
        rebuild_summary(run_dir)
        rebuild_paths(run_dir)
    except AnalysisError as error:    # a full disk: said beside the jobs' own failures, not instead of them
        failures["summary"] = str(error)
    return failures

