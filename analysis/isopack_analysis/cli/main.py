# SPDX-License-Identifier: GPL-2.0-only
"""isopack-analysis COMMAND [ARGS]: the one console command of the analysis (doc/analysis.md); every
COMMAND has its own --help. `./isopack analyze ...` is `isopack-analysis report ...`, `./isopack demo`,
`./isopack study` are `isopack-analysis demo`, `study`; `./isopack analysis COMMAND ...` reaches any."""
import importlib
import sys

import matplotlib

matplotlib.use("Agg")    # files only, never a window: before any figure module imports pyplot

# name: (module, function, what it does), in the order `help` lists them
COMMANDS = {
    "report": ("cli.report", "main", "tables, figures and report.md of runs or datasets"),
    "path-report": ("report.path_report", "main", "the stress paths' tables, figures and report"),
    "compare": ("report.compare", "main", "runs against a reference run, state by state or contact by contact"),
    "backbone": ("cli.measures", "backbone_main", "x0 and z* under stricter rattler rules"),
    "order": ("cli.measures", "order_main", "crystalline order (Steinhardt, ten Wolde) per state"),
    "probe": ("cli.measures", "probe_main", "small-strain probes against the stiffness matrix"),
    "summary": ("cli.summary", "main", "summary.tsv (and paths.tsv) of a run made again from its row files"),
    "dataset": ("campaign.export", "main", "reference datasets: export runs' states, write the jobs table"),
    "demo": ("campaign.demo", "main", "the demo study (./isopack demo)"),
    "study": ("campaign.study", "main", "the paper-size campaign (./isopack study)"),
    "sweep": ("campaign.sweep", "main", "a sweep of an assembling protocol's variables"),
}


def usage():
    lines = ["usage: isopack-analysis COMMAND [ARGS]   (COMMAND --help for its arguments)", "commands:"]
    lines += [f"  {name:12} {what}" for name, (_, _, what) in COMMANDS.items()]
    return "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("help", "-h", "--help"):
        print(usage(), file=sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        print(f"{usage()}\nisopack-analysis: error: unknown command '{name}'", file=sys.stderr)
        return 2
    module, function, _ = COMMANDS[name]
    package = __package__.rsplit(".", 1)[0]    # isopack_analysis
    command = getattr(importlib.import_module(f".{module}", package), function)
    return command(rest) or 0
