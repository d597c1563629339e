"""Runs the LAMMPS decks of lammps-inputs/ for a study: jobs, resumption, progress, summary.tsv.

A job is one sample of one series: the assembling deck (skipped by the deck itself when the
assembled state is complete) and then the cycle deck (which continues after its last complete
state). A state is complete when its `states/<stem>.row` file exists; that file is written last,
after the restart, grain and contact files (lammps-inputs/record.lmp). summary.tsv is rebuilt from
the row files, so a run killed at any moment loses only the state in progress, and never holds a
row twice (doc/study.md).
"""
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from . import deckvars, runrecord

SUMMARY_COLUMNS = ("series sample leg P kappa phi z zstar x0 Z2 M1 M2 wtilde meanN steps wall_s equilibrated "
                   "state Z53 Z53t sliding P_eq7 E nu mu diameter density broken_steps").split()

# Table I: protocol of each assembled state and its pressure (doc/model.md section 7).
PROTOCOL_PRESSURE = {"A": 1e4, "B": 1e3, "C": 1e4, "D": 1e3}

STEM = re.compile(r"^(?P<series>.+)-(?P<sample>\d+)-(?P<index>\d+)-(?P<leg>assemble|up|down)$")


class RunError(RuntimeError):
    """A deck stopped with an error; the message is LAMMPS's own ERROR line."""


def root_dir():
    return os.environ.get("ISOPACK_ROOT") or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def deck_dir():
    return os.path.join(root_dir(), "lammps-inputs")


def lmp_executable():
    lmp = os.environ.get("ISOPACK_LMP")
    if not lmp:
        raise RunError("ISOPACK_LMP is not set: run through ./isopack (demo, study) or eval \"$(./isopack env)\"")
    return lmp


def mpi_prefix(ranks):
    """mpirun in front of lmp for `ranks` > 1 (MPI_LAUNCHER overrides, e.g. 'srun -n')."""
    if ranks <= 1:
        return []
    launcher = os.environ.get("MPI_LAUNCHER")
    if launcher:
        return shlex.split(launcher) + [str(ranks)]
    extra = ["--allow-run-as-root"] if os.geteuid() == 0 else []
    if ranks > (os.cpu_count() or 1) and not os.environ.get("SLURM_JOB_ID"):
        extra.append("--oversubscribe")
    # Open MPI binds each mpirun's ranks to cores from core 0 on: samples run at once (--jobs) would
    # all share the first cores of the node. Leave the placement to the kernel.
    extra += ["--bind-to", "none"]
    return ["mpirun", "-np", str(ranks)] + extra + ["-x", "LAMMPS_PLUGIN_PATH", "-x", "LD_LIBRARY_PATH"]


def snapshot_decks(run_dir):
    """A copy of lammps-inputs/*.lmp for this invocation: LAMMPS reads its input as it goes (and
    again at every `jump SELF`), so a deck edited during a run must not reach the running ones."""
    target = os.path.join(run_dir, "logs", "decks-" + time.strftime("%Y%m%d-%H%M%S"))
    os.makedirs(target, exist_ok=True)
    for name in os.listdir(deck_dir()):
        if name.endswith((".lmp", ".tsv")):    # the decks and the table of their variables
            shutil.copy2(os.path.join(deck_dir(), name), target)
    return target


def deck_command(deck, variables, log_path, ranks=1, decks=None):
    decks = decks or deck_dir()
    command = mpi_prefix(ranks) + [lmp_executable(), "-in", os.path.join(decks, deck), "-log", log_path,
                                   "-var", "deckdir", decks]
    for name, value in variables.items():
        command += ["-var", name, str(value)]
    return command


# ---------------------------------------------------------------- progress

THERMO_FIELDS = ("step", "P", "phi", "z", "stress_error", "force", "energy", "settled")


def parse_thermo(line):
    """A progress line of system.lmp's thermo_style, as a dict, or None."""
    parts = line.split()
    if len(parts) != len(THERMO_FIELDS):
        return None
    try:
        values = [float(p) for p in parts]
    except ValueError:
        return None
    return dict(zip(THERMO_FIELDS, values))


def describe_thermo(values):
    return (f"step {int(values['step'])}: P {values['P']:.3g} Pa, phi {values['phi']:.5f}, z {values['z']:.2f}, "
            f"far from equilibrium by: stress {values['stress_error']:.1e}, force {values['force']:.1e}, "
            f"energy {values['energy']:.1e}")


class Progress:
    """Prints one line per event, prefixed by the job, from several threads."""

    def __init__(self, stream=sys.stdout, quiet_thermo=False):
        self.stream = stream
        self.quiet_thermo = quiet_thermo
        self.lock = threading.Lock()
        self.start = time.time()

    def say(self, job, text):
        with self.lock:
            elapsed = time.time() - self.start
            self.stream.write(f"[{elapsed:7.0f} s] {job:>8}: {text}\n")
            self.stream.flush()

    def line(self, job, line):
        """One line of LAMMPS's screen output."""
        if line.startswith("WARNING: New thermo_style"):
            return    # protocol C changes the progress line and back
        if line.startswith(("STATE ", "LEVEL ", "WARNING", "ERROR", "ASSEMBLED", "CYCLE DONE")):
            self.say(job, line.strip())
            return
        values = parse_thermo(line)
        if values is not None and not self.quiet_thermo:
            self.say(job, describe_thermo(values))


def launcher_lines(text, limit=40):
    """The distinct lines of a launcher's error output, in order: mpirun and srun repeat their
    messages once per rank, with a "[host:pid] " prefix that differs, between banners of dashes."""
    seen, kept = set(), []
    for line in text.splitlines():
        line = re.sub(r"^\[[^\]\s]*:\d+\]\s*", "", line.strip())
        if not line or set(line) <= set("-*= ") or line in seen:
            continue
        seen.add(line)
        kept.append(line)
    if len(kept) > limit:
        kept = kept[:limit - 1] + [f"... ({len(kept) - limit + 1} more lines)"]
    return kept


def run_deck(deck, variables, log_path, job_name, progress, ranks=1, decks=None):
    """Runs one deck to its end; raises RunError with LAMMPS's ERROR line if it fails, else (the
    launcher failed before LAMMPS could say anything: srun without PMI, a missing mpirun) with the
    launcher's error output, which is also kept next to the log as <log>.stderr."""
    command = deck_command(deck, variables, log_path, ranks, decks)
    errors = []
    last = []    # the last lines of the screen output
    stderr = []

    def drain(stream):
        for line in stream:
            stderr.append(line)
            if line.startswith("ERROR"):
                errors.append(line.strip())
            if line.startswith(("ERROR", "WARNING")):
                progress.line(job_name, line)

    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1) as proc:
        reader = threading.Thread(target=drain, args=(proc.stderr,), daemon=True)
        reader.start()
        for line in proc.stdout:
            if line.startswith("ERROR"):
                errors.append(line.strip())
            last = (last + [line.rstrip()])[-5:]
            progress.line(job_name, line)
        proc.wait()
        reader.join()
    if proc.returncode == 0:
        return
    where = f"log: {log_path}"
    if stderr:
        stderr_path = os.path.splitext(log_path)[0] + ".stderr"
        try:
            with open(stderr_path, "w") as handle:
                handle.write("".join(stderr))
            where += f"; error output: {stderr_path}"
        except OSError:
            pass
    if errors:
        message = errors[-1]
    else:
        message = f"exit status {proc.returncode}"
        said = launcher_lines("".join(stderr))
        if said:
            message += "; the launcher's error output: " + " | ".join(said)
        elif any(last):
            message += "; its last output: " + " | ".join(line for line in last if line)
    raise RunError(f"{job_name}: {deck} failed: {message} ({where}; command: {shlex.join(command)})")


# ---------------------------------------------------------------- summary.tsv

def stem_key(stem):
    match = STEM.match(stem)
    if not match:
        return (stem, 0, 0)
    return (match["series"], int(match["sample"]), int(match["index"]))


def read_rows(run_dir):
    """Complete rows of states/*.row, in order (series, sample, state index)."""
    states = os.path.join(run_dir, "states")
    rows = []
    if not os.path.isdir(states):
        return rows
    for name in os.listdir(states):
        if not name.endswith(".row"):
            continue
        with open(os.path.join(states, name)) as handle:
            text = handle.read()
        fields = text.rstrip("\n").split("\t")
        if text.endswith("\n") and len(fields) == len(SUMMARY_COLUMNS) - 1:
            fields.append("nan")    # written before the column broken_steps existed
        if not text.endswith("\n") or len(fields) != len(SUMMARY_COLUMNS):
            continue    # a row being written: its state is not complete
        rows.append(fields)
    state_column = SUMMARY_COLUMNS.index("state")
    rows.sort(key=lambda fields: stem_key(fields[state_column]))
    return rows


def rebuild_summary(run_dir):
    """Writes summary.tsv from the row files (atomically); returns the number of rows."""
    os.makedirs(os.path.join(run_dir, "states"), exist_ok=True)
    rows = read_rows(run_dir)
    path = os.path.join(run_dir, "summary.tsv")
    temporary = path + ".tmp"
    with open(temporary, "w") as handle:
        handle.write("\t".join(SUMMARY_COLUMNS) + "\n")
        for fields in rows:
            handle.write("\t".join(fields) + "\n")
    os.replace(temporary, path)
    return len(rows)


def read_summary(path):
    """summary.tsv as a list of dicts (numbers converted where they parse)."""
    with open(path) as handle:
        header = handle.readline().rstrip("\n").split("\t")
        table = []
        for line in handle:
            fields = line.rstrip("\n").split("\t")
            if len(fields) != len(header):
                continue
            row = {}
            for name, text in zip(header, fields):
                try:
                    row[name] = float(text) if name not in ("series", "leg", "state") else text
                except ValueError:
                    row[name] = text
            table.append(row)
    return table


# ---------------------------------------------------------------- jobs

@dataclass
class Job:
    """One sample of one series. `source` names the series whose assembled state it cycles (A0 and
    the short A cycles start from A's), or None when it assembles its own."""
    series: str
    sample: int
    protocol: str
    n: int
    seed: int
    pmax: float = 1e8
    mu: float = 0.3
    source: str = None
    extra: dict = field(default_factory=dict)    # more deck variables (both decks)
    cycle: bool = True

    @property
    def name(self):
        return f"{self.series}-{self.sample}"

    @property
    def pressure(self):
        return float(self.extra.get("P0", PROTOCOL_PRESSURE[self.protocol]))

    def assembled_stem(self, series=None):
        return f"{series or self.series}-{self.sample}-00-assemble"


def protocol_seed(protocol, sample):
    """Independent gas for every protocol and sample (A0 and the short cycles share A's)."""
    return 1000 * sample + "ABCD".index(protocol) + 1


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
    if not job.cycle:
        return
    cycle = dict(variables, series=job.series, start=os.path.join(states, start + ".restart"),
                 P0=f"{float(variables.get('P0', job.pressure)):.10g}", Pmax=f"{job.pmax:.10g}", mu=job.mu)
    run_deck("cycle.lmp", deckvars.for_deck(cycle, "cycle.lmp", table),
             os.path.join(logs, f"{job.name}-cycle-{attempt}.log"), job.name, progress, ranks, decks)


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
                 "n": "--n", "seed": "the sample", "start": "the series", "Pmax": "--pmax", "mu": "the series"}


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
    add_variables(common or {}, sorted({deck for job in jobs for deck in runrecord.job_decks(job)}))
    for job in jobs:
        if job.n < 2:
            add(f"n = {job.n}: a packing needs at least 2 beads (--n)")
        if job.cycle and not (math.isfinite(job.pmax) and job.pmax >= job.pressure):
            add(f"{job.series}: the top of the cycle {job.pmax:g} Pa must be at least the pressure of its start "
                f"state, {job.pressure:g} Pa (--pmax)")
        add_variables(job.extra, runrecord.job_decks(job))
    return problems


def parse_driver_arguments(parser, argv):
    """The drivers' last arguments, then their arguments parsed and their counts and pressure
    checked (argparse exits with status 2 on the first wrong one)."""
    parser.add_argument("--allow-changed-code", action="store_true",
                        help="continue a run directory although the decks or the plugin's sources changed since it "
                             "was recorded (doc/study.md, \"Resuming\")")
    args = parser.parse_args(argv)
    check_counts(parser, args)
    return args


def check_counts(parser, args):
    """The drivers' counts and pressure (argparse exits with status 2 on the first wrong one)."""
    for name, least in (("n", 2), ("samples", 1), ("jobs", 1), ("ranks", 1)):
        value = getattr(args, name, None)
        if value is not None and value < least:
            parser.error(f"--{name} must be an integer >= {least}, got {value}")
    pmax = getattr(args, "pmax", None)
    if pmax is not None and not (math.isfinite(pmax) and pmax > 0):
        parser.error(f"--pmax must be a pressure > 0 in Pa, got {pmax}")


def command_line(driver, argv):
    """The driver's command as a user types it, for the run's record."""
    return shlex.join(["./isopack", driver] + list(argv))


def refused(label, run_dir, jobs, common=None, allow_changed_code=False, driver="the driver"):
    """The drivers' checks before anything is written: the jobs' parameters, then whether run_dir
    holds another run. Prints what is wrong and returns True if the command must stop."""
    problems = job_problems(jobs, common)
    for message in problems:
        print(f"{label}: {message}", file=sys.stderr)
    if problems:
        return True
    differences = runrecord.check(run_dir, jobs, common, allow_changed_code)
    if differences:
        print(f"{label}: " + runrecord.refusal(run_dir, differences, driver), file=sys.stderr)
    return bool(differences)


def run_jobs(jobs, run_dir, workers, progress, ranks=1, common=None, command=None, allow_changed_code=False):
    """Runs the jobs, `workers` at a time, each after those it depends on; returns the failures.
    Nothing runs (every job fails with the reason) if a deck variable is wrong or if run_dir holds
    another run (runrecord); otherwise the run is recorded in run_dir/run.json first."""
    problems = job_problems(jobs, common)
    if problems:
        return {job.name: "not run: " + "; ".join(problems) for job in jobs}
    problems = runrecord.check(run_dir, jobs, common, allow_changed_code)
    if problems:
        return {job.name: "not run: " + runrecord.refusal(run_dir, problems) for job in jobs}
    runrecord.write(run_dir, jobs, common, command)
    rebuild_summary(run_dir)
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
    rebuild_summary(run_dir)
    return failures


def cycle_pressures(p0, pmax):
    """The imposed pressures of a cycle, as cycle.lmp computes them."""
    up = round(2.0 * math.log10(pmax / p0))
    levels = [p0 * 10.0 ** (0.5 * k) for k in range(up + 1)]
    return levels + levels[-2::-1]


# ---------------------------------------------------------------- comparison with paper II

# Table I (doc/model.md section 7) and section III B, for the printed comparison; analysis/reference.py
# holds the same numbers for the analysis package.
PAPER_TABLE_I = {
    "A": {"phi": 0.6370, "zstar": 6.074, "x0": 0.013, "Z2": 1.53, "M1": 0.0, "M2": 0.0},
    "B": {"phi": 0.6271, "zstar": 5.80, "x0": 0.0195, "Z2": 1.52, "M1": 0.016, "M2": 0.018},
    "C": {"phi": 0.635, "zstar": 4.56, "x0": 0.133, "Z2": 1.65, "M1": 0.135, "M2": 0.181},
    "D": {"phi": 0.5923, "zstar": 4.546, "x0": 0.111, "Z2": 1.58, "M1": 0.160, "M2": 0.217},
}
PAPER_ZSTAR_AT_TOP = {"A": 7.3, "C": 7.3}
PAPER_X0_AT_TOP = {"C": 0.0, "D": 0.0}
PAPER_ZSTAR_AFTER = {"A": 4.8, "B": 4.5, "C": 4.6, "D": 4.6, "A0": 6.07}


def mean_std(values):
    values = [v for v in values if isinstance(v, float)]
    if not values:
        return float("nan"), float("nan"), 0
    mean = sum(values) / len(values)
    var = sum((v - mean) ** 2 for v in values) / (len(values) - 1) if len(values) > 1 else 0.0
    return mean, math.sqrt(var), len(values)


def _format(mean, std, count, digits):
    if count == 0:
        return "-"
    return f"{mean:.{digits}f}" + (f" ± {std:.{digits}f}" if count > 1 else "")


def comparison_with_paper(rows):
    """Lines comparing a run's summary rows with Table I and section III B of paper II."""
    series_names = sorted({row["series"] for row in rows}, key=lambda s: (len(s), s))
    lines = ["Assembled states (mean ± sd over samples; paper II Table I in brackets):",
             f"  {'series':6} {'n':>2} {'phi':>22} {'z*':>20} {'x0':>20} {'Z2':>14} {'M1':>14} {'M2':>14}"]
    digits = {"phi": 4, "zstar": 3, "x0": 3, "Z2": 2, "M1": 3, "M2": 3}
    for name in series_names:
        assembled = [row for row in rows if row["series"] == name and row["leg"] == "assemble"]
        if not assembled:
            continue
        paper = PAPER_TABLE_I.get(name) or PAPER_TABLE_I.get(name[:1], {})
        cells = []
        for key in ("phi", "zstar", "x0", "Z2", "M1", "M2"):
            mean, std, count = mean_std([row[key] for row in assembled])
            ref = f" [{paper[key]:.{digits[key]}f}]" if key in paper else ""
            cells.append(_format(mean, std, count, digits[key]) + ref)
        widths = (22, 20, 20, 14, 14, 14)
        lines.append(f"  {name:6} {len(assembled):>2} " + " ".join(f"{c:>{w}}" for c, w in zip(cells, widths)))
    lines.append("Along the cycle (paper II section III B in brackets):")
    for name in series_names:
        lines.extend(_cycle_lines(name, [row for row in rows if row["series"] == name]))
    broken = [row["state"] for row in rows if isinstance(row.get("broken_steps"), float) and row["broken_steps"] > 0]
    lines.append(f"States whose contact network broke on the way (cycle.lmp, broken_steps > 0): "
                 f"{', '.join(broken) if broken else 'none'}")
    unconverged = [row["state"] for row in rows if row.get("equilibrated") != 1.0]
    lines.append(f"States not equilibrated within the step limit: {', '.join(unconverged) if unconverged else 'none'}")
    return lines


def _cycle_lines(name, rows):
    samples = sorted({int(row["sample"]) for row in rows})
    top, after, dphi, x0_top = [], [], [], []
    top_pressure = max((row["P"] for row in rows), default=None)
    for sample in samples:
        mine = [row for row in rows if int(row["sample"]) == sample]
        start = [row for row in mine if row["leg"] == "assemble"]
        end = [row for row in mine if row["leg"] == "down"]
        peak = [row for row in mine if row["leg"] == "up" and row["P"] == top_pressure]
        if peak:
            top.append(peak[0]["zstar"])
            x0_top.append(peak[0]["x0"])
        if start and end and end[-1]["P"] == start[0]["P"]:
            after.append(end[-1]["zstar"])
            dphi.append(end[-1]["phi"] - start[0]["phi"])
    if not (top or after):
        return []
    ref_top = PAPER_ZSTAR_AT_TOP.get(name)
    ref_after = PAPER_ZSTAR_AFTER.get(name)
    text = f"  {name:6} at {top_pressure:.3g} Pa: z* {_format(*mean_std(top), 3)}"
    text += f" [{ref_top}]" if ref_top and top_pressure >= 1e8 else ""
    text += f", x0 {_format(*mean_std(x0_top), 3)}" + (" [~0]" if name in PAPER_X0_AT_TOP and top_pressure >= 1e8 else "")
    text += f"; after the cycle: z* {_format(*mean_std(after), 3)}" + (f" [{ref_after}]" if ref_after else "")
    mean, std, count = mean_std(dphi)
    text += f", phi change {mean:+.1e}" + (f" ± {std:.1e}" if count > 1 else "") if count else ""
    text += " [|.| < 2e-4]" if name in ("A", "B", "C") else ""
    return [text]


def run_analysis(label, run_dir):
    """The analysis package's command line on the run (analysis/cli.py), if it is there."""
    if not os.path.exists(os.path.join(os.path.dirname(__file__), "cli.py")):
        print(f"{label}: the analysis package is not installed yet; skipping report and figures")
        return
    result = subprocess.run([sys.executable, "-m", "analysis", run_dir], cwd=root_dir())
    if result.returncode != 0:
        print(f"{label}: the analysis stopped with status {result.returncode} (the summary is complete)")


def finish(label, run_dir, failures, analyse=False):
    """Closing lines of a driver: the summary, the analysis if asked, the comparison with Table I."""
    rows = read_summary(os.path.join(run_dir, "summary.tsv"))
    print(f"{label}: {len(rows)} states in {os.path.join(run_dir, 'summary.tsv')}")
    if analyse:
        run_analysis(label, run_dir)
    print("\n".join(comparison_with_paper(rows)))
    for name, message in failures.items():
        print(f"{label}: {name} failed: {message}", file=sys.stderr)
    return 1 if failures else 0
