# SPDX-License-Identifier: GPL-2.0-only
"""The stress paths' report: figures (path_figures) and the section's tables (stress_paths) of runs, and
the command line (doc/analysis.md, "Stress paths"):

    isopack-analysis path-report RUN [RUN...] [--out DIR] [--window 0.33] [--width column]
"""
import argparse
import os
import sys

from .. import AnalysisError
from .figure_style import WIDTH_HELP, width_argument
from .path_figures import save_path_figures
from ..io.paths_table import read_paths
from ..io.summary import PATHS_FILE
from ..measure.stress_paths import DEFAULT_WINDOW, dump_check, read_curves
from .path_tables import report_section


def paths_analysis(run_dirs, out_dir, window=DEFAULT_WINDOW, width=None):
    """Figures of the runs' paths into out_dir/figures (`width` inches wide, None: as drawn) and the report
    section's lines ([] without paths)."""
    curves = read_curves(run_dirs)
    if not curves:
        return []
    figure_paths = save_path_figures(curves, os.path.join(out_dir, "figures"), width)
    checks = [(run_dir, dump_check(read_paths(run_dir), run_dir)) for run_dir in run_dirs]
    return report_section(curves, window, figure_paths, out_dir, checks)


# ---------------------------------------------------------------- command line

def main(argv=None):
    parser = argparse.ArgumentParser(prog="isopack-analysis path-report",
                                     description="Peak and critical states, K0, figures of the stress paths in "
                                                 "RUN/paths.tsv (doc/analysis.md, \"Stress paths\").")
    parser.add_argument("runs", nargs="+", metavar="RUN")
    parser.add_argument("--out", help="output directory (pools the runs; default RUN/analysis for each run)")
    parser.add_argument("--window", type=float, default=DEFAULT_WINDOW,
                        help="critical state: the last WINDOW of the strain range (default %(default).3f)")
    parser.add_argument("--width", type=width_argument, default=None, metavar="WIDTH", help=WIDTH_HELP)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        jobs = [(args.runs, args.out)] if args.out else [([r], os.path.join(r, "analysis")) for r in args.runs]
        for runs, out in jobs:
            lines = paths_analysis(runs, out, args.window, args.width)
            print("\n".join(lines) if lines else f"path_report: no {PATHS_FILE} in {', '.join(runs)}")
    except AnalysisError as error:
        print(f"analysis: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
