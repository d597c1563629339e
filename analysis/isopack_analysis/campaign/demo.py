# SPDX-License-Identifier: GPL-2.0-only
"""./isopack demo: the main job, a small version of paper II's study (doc/study.md).

Series A (frictionless assembling, 10 kPa) and D (direct compression with mu = 0.3, 1 kPa) of one
sample each, cycled to Pmax and back, both at once on one rank each, under results/demo/. Shows
progress while it runs, writes results/demo/summary.tsv, runs the analysis (report, tables,
figures) and prints a comparison with Table I. Run it again after an interruption: it continues
from the last complete state.
"""
import argparse
import os
import sys

from . import drivers, runner
from .jobs import Job, protocol_seed, set_path
from ..io.summary import PATH_NAMES
from .paths import root_dir
from .progress import Progress


def parse(argv):
    parser = argparse.ArgumentParser(prog="isopack demo", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default=os.path.join(root_dir(), "results", "demo"), help="run directory")
    parser.add_argument("--n", type=int, default=500, help="beads per sample (default 500)")
    parser.add_argument("--series", nargs="+", default=["A", "D"], choices=["A", "B", "C", "D", "A0"])
    parser.add_argument("--pmax", type=float, default=1e8, help="top of the cycle, Pa (default 1e8)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="samples run at once")
    parser.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                        help="a deck variable for every job (doc/study.md), e.g. --var relax fire")
    parser.add_argument("--path", choices=PATH_NAMES,
                        help="a stress path from each assembled state instead of the cycle (doc/study.md, 'Stress "
                             "paths'), at a faster rate and to a smaller strain than the study's (DEMO_PATH)")
    parser.add_argument("--quiet", action="store_true", help="report states only, not every progress line")
    return drivers.parse_driver_arguments(parser, argv)


# the demo's short paths (a few minutes at 500 beads): a faster rate, a shorter path
DEMO_PATH = {"triaxial": {"inertia": "1e-3", "strain_max": "0.15"},
             "shear": {"inertia": "1e-3", "gamma_max": "0.5"},
             "oedometric": {"Pmax": "1e6"}}


def demo_jobs(series, n, pmax):
    jobs = []
    for name in series:
        protocol = "A" if name == "A0" else name
        jobs.append(Job(series=name, sample=1, protocol=protocol, n=n, seed=protocol_seed(protocol, 1),
                        pmax=pmax, mu=0.0 if name == "A0" else 0.3, source="A" if name == "A0" else None))
    return jobs


def main(argv=None):
    return drivers.driver_main("demo", parse, run, argv)


def run(args, argv):
    jobs = demo_jobs(args.series, args.n, args.pmax)
    common = dict(args.var)
    common.setdefault("thermo_every", 20000)
    if args.path:
        set_path(jobs, args.path)
        for name, value in DEMO_PATH.get(args.path, {}).items():
            common.setdefault(name, value)
    command = drivers.command_line("demo", argv)
    with drivers.run_directory("demo", args.out, command):
        # a run directory that holds another run (other beads, series parameters, code) stops here
        if drivers.refused("demo", args.out, jobs, common, args.allow_changed_code, "./isopack demo"):
            return 2
        what = f"the {args.path} path" if args.path else f"cycle to {args.pmax:.3g} Pa and back"
        print(f"demo: series {' '.join(args.series)}, {args.n} beads, 1 sample each, {what}, {args.jobs} at once, "
              f"into {args.out}")
        print("demo: each line gives the state being reached and how far it is from equilibrium (tolerances: "
              "stress 1e-4, force 1e-4, energy 1e-7); it resumes where it stopped if run again")
        progress = Progress(quiet_thermo=args.quiet)
        failures = runner.run_jobs(jobs, args.out, args.jobs, progress, common=common, command=command,
                                   allow_changed_code=args.allow_changed_code)
        return drivers.finish("demo", args.out, failures, analyse=True)

if __name__ == "__main__":
    sys.exit(main())
