# SPDX-License-Identifier: GPL-2.0-only
"""isopack-analysis summary RUN_DIR...: summary.tsv (and paths.tsv, when the run has stress paths) made again
from the run's row files, states/*.row, as the drivers make them after each state; for a table torn by a
full disk or a killed process (the readers' message points here). It takes the run's lock (runlock.py),
so it never writes under a driver that is running."""
import argparse
import os
import sys

from .. import AnalysisError
from ..campaign import runlock
from ..io.summary import rebuild_paths, rebuild_summary


def main(argv=None):
    parser = argparse.ArgumentParser(prog="isopack-analysis summary", description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        for run_dir in args.runs:
            if not os.path.isdir(run_dir):
                raise AnalysisError(f"{run_dir}: no such run directory")
            with runlock.held(run_dir, "isopack-analysis summary"):
                states, paths = rebuild_summary(run_dir), rebuild_paths(run_dir)
            print(f"summary: {run_dir}: summary.tsv of {states} states" + (f", paths.tsv of {paths} rows" if paths else ""))
    except (AnalysisError, OSError) as error:
        print(f"summary: error: {error}", file=sys.stderr)
        return 2
    return 0
