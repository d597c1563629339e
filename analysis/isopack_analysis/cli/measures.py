# SPDX-License-Identifier: GPL-2.0-only
"""The subcommands that print one measurement per state or series: `backbone` (x0 and z* under stricter
rattler rules), `order` (crystalline order), `probe` (small-strain probes against the stiffness matrix)."""
import argparse
import sys

import numpy as np

from .. import AnalysisError
from ..io.readers import read_summary_rows
from ..io.state import Material, load_state
from ..measure import backbone, order, probe
from ..measure.metrics import FORCE_TOLERANCE


def parse_backbone(argv):
    parser = argparse.ArgumentParser(prog="isopack-analysis backbone",
                                     description=backbone.__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", help="run directory or dataset (summary.tsv and states/)")
    parser.add_argument("--state", default="00-assemble",
                        help="which state of each sample, as state names end (default 00-assemble; 08-up is A's top)")
    parser.add_argument("--series", nargs="+", help="series to list (default: all)")
    parser.add_argument("--rules", nargs="+", type=int, default=[1, 3], metavar="K",
                        help="fewest force-carrying contacts of a backbone grain (default: 1 3)")
    parser.add_argument("--threshold", type=float, default=FORCE_TOLERANCE, metavar="F",
                        help=f"force-carrying: N above F P a^2 (default {FORCE_TOLERANCE:g}, compute packing's)")
    args = parser.parse_args(argv)
    if not args.threshold >= 0.0:
        parser.error(f"--threshold expects a number >= 0 (in P a^2), got {args.threshold:g}")
    if any(rule < 1 for rule in args.rules):
        parser.error(f"--rules expects integers >= 1, got {' '.join(map(str, args.rules))}")
    return args


def backbone_main(argv=None):
    args = parse_backbone(sys.argv[1:] if argv is None else argv)
    try:
        table = backbone.rule_table(args.run_dir, args.state, args.series, args.rules, args.threshold)
    except AnalysisError as error:
        sys.exit(f"isopack-analysis backbone: {error}")
    header = ["series", "samples"] + [f"{name}(k={rule})" for rule in args.rules for name in ("x0", "z*")]
    print("\t".join(header))
    for name, samples, per_rule in table:
        cells = [f"{x0[0]:.4f} ± {x0[1]:.4f}\t{zstar[0]:.3f} ± {zstar[1]:.3f}" for x0, zstar in per_rule]
        print("\t".join([name, str(samples)] + cells))


def order_main(argv=None):
    parser = argparse.ArgumentParser(prog="isopack-analysis order", description=order.__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("states", nargs="*", help="state names (default: all of summary.tsv)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        states = args.states or [row["state"] for row in read_summary_rows(args.run_dir)]
        print("state\tphi\tq4\tq6\tQ6\tcrystal_fraction\tcrystal_bonds\tlargest_crystal")
        for state in states:
            grains, _ = load_state(args.run_dir, state)
            values = order.order_parameters(grains)
            phi = np.sum(4.0 / 3.0 * np.pi * grains.radii ** 3) / grains.volume
            print(f"{state}\t{phi:.5f}\t{values['q4']:.4f}\t{values['q6']:.4f}\t{values['Q6']:.4f}\t"
                  f"{values['crystal_fraction']:.4f}\t{values['crystal_bonds']:.3f}\t{values['largest_crystal']}")
    except AnalysisError as error:
        sys.exit(f"isopack-analysis order: {error}")


def probe_main(argv=None):
    parser = argparse.ArgumentParser(prog="isopack-analysis probe", description=probe.__doc__.split("\n\n")[0])
    parser.add_argument("out", metavar="OUT", help="the probe deck's dir")
    parser.add_argument("--E", type=float, default=70e9, help="Young's modulus of the deck, Pa")
    parser.add_argument("--nu", type=float, default=0.3, help="Poisson's ratio of the deck")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        rows = probe.comparison(args.out, Material(args.E, args.nu))
    except AnalysisError as error:
        print(f"probe: error: {error}", file=sys.stderr)
        return 2
    print("| probe | strain | steps | probe (MPa) | matrix (MPa) | difference | stress change vs C eps |")
    print("|---|---|---|---|---|---|---|")
    for name, amplitude, steps, mine, matrix, difference, whole in rows:
        print(f"| {name} | {amplitude:.0e} | {steps} | {mine / 1e6:.5g} | {matrix / 1e6:.5g} | {difference:+.2e} | "
              f"{whole:.2e} |")
    return 0
