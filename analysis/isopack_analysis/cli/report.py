# SPDX-License-Identifier: GPL-2.0-only
"""isopack-analysis report RUN_DIR... [--out DIR] [--only FIGURE...] (./isopack analyze): tables, figures and
report.md; a RUN_DIR may be a reference dataset (campaign/export.py)."""
import argparse
import os
import sys

from .. import AnalysisError
from ..measure.analyse import analyse_runs
from ..report.figure_style import WIDTH_HELP, width_argument
from ..report.figures import FIGURES, save_figures
from ..report.report import write_paths_report, write_report
from ..report.path_report import paths_analysis
from ..io.paths_table import paths_only
from ..measure.stress_paths import DEFAULT_WINDOW
from ..report.tables import checks, energy_rows, write_states, write_table_one


def parse(argv):
    parser = argparse.ArgumentParser(prog="isopack-analysis report", description="Tables, figures and report.md for IsoPack "
                                     "runs or reference datasets (doc/analysis.md). Without --out each run is "
                                     "analysed on its own into RUN_DIR/analysis; with --out the runs are pooled.")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR")
    parser.add_argument("--out", help="output directory (pools all runs given)")
    parser.add_argument("--only", nargs="+", choices=sorted(FIGURES), metavar="FIGURE",
                        help="make only these figures (choices: %(choices)s)")
    parser.add_argument("--width", type=width_argument, default=None, metavar="WIDTH", help=WIDTH_HELP)
    parser.add_argument("--seed", type=int, default=1, help="seed of the rattler pushing directions")
    parser.add_argument("--window", type=float, default=DEFAULT_WINDOW,
                        help="stress paths' critical state: the last WINDOW of the strain range (default %(default).3f)")
    return parser.parse_args(argv)


def run(run_dirs, out_dir, figures=None, seed=1, window=DEFAULT_WINDOW, width=None):
    """Analyse `run_dirs` pooled into `out_dir`; returns the path of report.md. The stress paths of the runs
    with a paths.tsv get their section; a run with paths.tsv and no summary.tsv has only that."""
    paths_section = paths_analysis(run_dirs, out_dir, window, width)
    isotropic = [run_dir for run_dir in run_dirs if not paths_only(run_dir)]
    if not isotropic:
        return write_paths_report(out_dir, run_dirs, paths_section)
    analysis = analyse_runs(isotropic, seed)
    figure_dir = os.path.join(out_dir, "figures")
    os.makedirs(figure_dir, exist_ok=True)
    figure_paths = save_figures(analysis, figure_dir, figures, width)
    table_paths = write_table_one(analysis, out_dir) + write_states(analysis, out_dir)
    return write_report(analysis, out_dir, figure_paths, table_paths, checks(analysis), energy_rows(analysis),
                        run_dirs, paths_section)


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    try:
        jobs = [(args.runs, args.out)] if args.out else [([r], os.path.join(r, "analysis")) for r in args.runs]
        for runs, out in jobs:
            report = run(runs, out, args.only, args.seed, args.window, args.width)
            print(f"analysis: wrote {report}")
    except AnalysisError as error:
        print(f"analysis: error: {error}", file=sys.stderr)
        return 2
    return 0
