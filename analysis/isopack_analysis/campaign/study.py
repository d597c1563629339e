# SPDX-License-Identifier: GPL-2.0-only
"""./isopack study: the paper-size campaign of paper II (doc/study.md).

Series A, B, C, D (5 samples of 4000 beads each, assembled by their protocols and cycled to
100 MPa and back with mu = 0.3), A0 (A's states cycled with mu = 0) and the shorter A cycles
(A1M to 1 MPa, A3M to 3.16 MPa), run as independent LAMMPS processes, `--jobs` at a time,
each on `--ranks` MPI ranks. Resumable: run the same command again after an interruption.
"""
import argparse
import os
import sys

from . import drivers, runner
from .jobs import Job, protocol_seed, set_path
from ..io.summary import PATH_NAMES
from .paths import root_dir
from .progress import Progress

# series: (protocol, friction of the cycle, top of the cycle in Pa, series whose assembled state it cycles)
SERIES = {
    "A": ("A", 0.3, 1e8, None),
    "B": ("B", 0.3, 1e8, None),
    "C": ("C", 0.3, 1e8, None),
    "D": ("D", 0.3, 1e8, None),
    "A0": ("A", 0.0, 1e8, "A"),
    "A1M": ("A", 0.3, 1e6, "A"),
    "A3M": ("A", 0.3, 10 ** 6.5, "A"),
}


def parse(argv):
    parser = argparse.ArgumentParser(prog="isopack study", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default=os.path.join(root_dir(), "results", "study"), help="run directory")
    parser.add_argument("--n", type=int, default=4000, help="beads per sample (paper: 4000)")
    parser.add_argument("--samples", type=int, default=5, help="samples per series (paper: 5)")
    parser.add_argument("--series", nargs="+", default=list(SERIES), choices=list(SERIES))
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="samples run at once")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks of each sample's LAMMPS")
    parser.add_argument("--pmax", type=float, help="top of the A-D and A0 cycles, and of the oedometric path, Pa "
                        "(default 1e8)")
    parser.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                        help="a deck variable for every job (doc/study.md), e.g. --var zeta 0.3")
    parser.add_argument("--assemble-only", action="store_true",
                        help="assemble the initial states only (no cycle); a later run without it cycles them")
    parser.add_argument("--path", choices=PATH_NAMES,
                        help="run this stress path (doc/study.md, 'Stress paths') from each job's assembled state "
                             "(assembled first if missing) instead of the cycle; A0 takes A's states with mu = 0")
    parser.add_argument("--path-p", type=float, metavar="P",
                        help="the path's stress, Pa (triaxial: lateral; shear: normal; oedometric: start); "
                             "default the pressure of the start state")
    parser.add_argument("--dry-run", action="store_true", help="list the jobs and their commands, run nothing")
    parser.add_argument("--quiet", action="store_true", help="report states only, not every progress line")
    return drivers.parse_driver_arguments(parser, argv)


def study_jobs(series_names, samples, n, pmax=None):
    jobs = []
    for name in series_names:
        protocol, mu, top, source = SERIES[name]
        if pmax is not None and top == 1e8:
            top = pmax
        for sample in range(1, samples + 1):
            jobs.append(Job(series=name, sample=sample, protocol=protocol, n=n,
                            seed=protocol_seed(protocol, sample), pmax=top, mu=mu, source=source))
    return jobs


def main(argv=None):
    return drivers.driver_main("study", parse, run, argv)


def run(args, argv):
    jobs = study_jobs(args.series, args.samples, args.n, args.pmax)
    if args.path:
        set_path(jobs, args.path, args.path_p)
    if args.assemble_only:
        jobs = [job for job in jobs if job.source is None]
        for job in jobs:
            job.cycle = False
            job.path = None    # the path runs later, from the same command without --assemble-only
    missing = sorted({job.source for job in jobs if job.source and job.source not in args.series})
    if missing:
        print(f"study: series {' '.join(missing)} are not selected: their assembled states must already be in "
              f"{args.out}/states", file=sys.stderr)
    common = dict(args.var)
    common.setdefault("thermo_every", 50000)
    command = drivers.command_line("study", argv)
    with drivers.run_directory("study", args.out, command):
        # a wrong value, or a run directory that holds another run, stops here: nothing is written
        if drivers.refused("study", args.out, jobs, common, args.allow_changed_code, "./isopack study"):
            return 2
        if args.dry_run:
            for job in jobs:
                deps = runner.dependencies(job, jobs)
                then = f"{job.path} at P {job.path_stress:.3g}" if job.path else f"Pmax {job.pmax:.3g}"
                print(f"{job.name}: protocol {job.protocol}, n {job.n}, seed {job.seed}, mu {job.mu}, {then}"
                      + (f", starts from {job.source}-{job.sample}" if job.source else "")
                      + (f", after {' '.join(deps)}" if deps else ""))
            return 0
        print(f"study: {len(jobs)} jobs ({' '.join(args.series)} x {args.samples} samples of {args.n} beads), "
              f"{args.jobs} at once on {args.ranks} rank(s) each, into {args.out}")
        failures = runner.run_jobs(jobs, args.out, args.jobs, Progress(quiet_thermo=args.quiet), args.ranks,
                                   common, command=command, allow_changed_code=args.allow_changed_code)
        return drivers.finish("study", args.out, failures)


if __name__ == "__main__":
    sys.exit(main())
