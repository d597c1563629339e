# SPDX-License-Identifier: GPL-2.0-only
"""What the drivers (demo, study) share around run_jobs: their last arguments and checks, the
command for the run's record, and their closing lines (summary, analysis, cycle landmarks)."""
import json
import math
import os
import shlex
import subprocess
import sys

from .. import AnalysisError
from . import runlock, runrecord
from .jobs import MIN_BEADS
from .launch import RunError
from ..report.landmarks import comparison_with_paper
from .paths import python_env, root_dir
from ..io.readers import read_summary_rows
from .runner import job_problems
from ..io.paths_table import has_paths, read_paths
from ..measure.stress_paths import read_curves
from ..report.path_tables import oedometric_table, path_table
from ..io.summary import PATH_NAMES


def parse_driver_arguments(parser, argv):
    """The drivers' last arguments, then their arguments parsed and their counts and pressure
    checked (argparse exits with status 2 on the first wrong one)."""
    parser.add_argument("--allow-changed-code", action="store_true",
                        help="continue a run directory although the decks or the plugin's sources changed since it "
                             "was recorded (doc/study.md, \"Resuming\")")
    args = parser.parse_args(attached_negative_numbers(parser, argv))
    check_counts(parser, args)
    return args


def attached_negative_numbers(parser, argv):
    """argv with a negative number after a numeric option attached to it (`--pmax -1e6` as
    `--pmax=-1e6`): argparse takes '-1e6' for an option and says only "expected one argument"; so
    the value reaches the checks, which name the option and the expected form."""
    numeric = {option for action in parser._actions if action.type in (int, float) for option in action.option_strings}
    result, argv = [], list(argv)
    for k, word in enumerate(argv):
        if k > 0 and argv[k - 1] in numeric and result and result[-1] == argv[k - 1] and _is_negative_number(word):
            result[-1] = f"{argv[k - 1]}={word}"
            continue
        result.append(word)
    return result


def _is_negative_number(word):
    try:
        return word.startswith("-") and math.isfinite(float(word)) or word.lower() in ("-inf", "-nan")
    except ValueError:
        return False


def driver_main(label, parse, run, argv=None):
    """A driver's main: its arguments parsed (argparse exits with status 2 on a wrong one), then
    run(args, argv) guarded."""
    argv = sys.argv[1:] if argv is None else argv
    args = parse(argv)
    return guarded(label, lambda: run(args, argv))


def guarded(label, body):
    """Runs a driver's body; a failure of its input or of the file system ends as one line naming the
    file and the cause, with status 2 (never a traceback)."""
    try:
        return body()
    except (AnalysisError, RunError) as error:
        print(f"{label}: error: {error}", file=sys.stderr)
    except json.JSONDecodeError as error:
        print(f"{label}: error: a file is not whole JSON ({error})", file=sys.stderr)
    except OSError as error:
        where = error.filename or "a file"
        print(f"{label}: error: {where}: {error.strerror or error}", file=sys.stderr)
    except KeyboardInterrupt:
        print(f"{label}: interrupted; run the same command again to resume", file=sys.stderr)
        return 130
    return 2


class run_directory:
    """`with run_directory(label, out, command):` the run directory made and locked (runlock) for the
    driver's whole run: before the run-record check, so that two drivers cannot both pass it."""

    def __init__(self, label, run_dir, command):
        if os.path.exists(run_dir) and not os.path.isdir(run_dir):
            raise AnalysisError(f"--out {run_dir}: not a directory")
        self.label, self.lock = label, runlock.held(run_dir, command)

    def __enter__(self):
        self.lock.__enter__()
        if self.lock.note:
            print(f"{self.label}: {self.lock.note}")
        return self

    def __exit__(self, *exc):
        return self.lock.__exit__(*exc)


def check_counts(parser, args):
    """The drivers' counts and pressure (argparse exits with status 2 on the first wrong one)."""
    for name, least in (("n", MIN_BEADS), ("samples", 1), ("jobs", 1), ("ranks", 1)):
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


def run_analysis(label, run_dir):
    """The analysis package's command line on the run (isopack-analysis report, cli/report.py), in a process of its
    own; returns its exit status."""
    result = subprocess.run([sys.executable, "-m", "isopack_analysis", "report", run_dir], cwd=root_dir(), env=python_env())
    if result.returncode != 0:
        print(f"{label}: the analysis FAILED with status {result.returncode} (the summary is complete)",
              file=sys.stderr)
    return result.returncode


def path_lines(label, run_dir):
    """The stress paths of a run: their states, and per path the table of the report (stress_paths)."""
    lines = [f"{label}: {len(read_paths(run_dir))} states of stress paths in {os.path.join(run_dir, 'paths.tsv')}"]
    curves = read_curves([run_dir])
    for path in PATH_NAMES:
        if any(curve.path == path for curve in curves):
            table = oedometric_table(curves) if path == "oedometric" else path_table(curves, path)
            lines += [f"{path} (stress_paths, doc/analysis.md \"Stress paths\"):"] + table
    return lines


def finish(label, run_dir, failures, analyse=False):
    """Closing lines of a driver: the summary, the analysis if asked, the comparison with Table I."""
    rows = read_summary_rows(run_dir, allow_empty=True)
    print(f"{label}: {len(rows)} states in {os.path.join(run_dir, 'summary.tsv')}")
    analysed = run_analysis(label, run_dir) if analyse and rows else 0
    if rows:
        print("\n".join(comparison_with_paper(rows)))
    if has_paths(run_dir):
        print("\n".join(path_lines(label, run_dir)))
    for name, message in failures.items():
        print(f"{label}: {name} failed: {message}", file=sys.stderr)
    return 1 if failures or analysed else 0
