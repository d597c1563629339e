# SPDX-License-Identifier: GPL-2.0-only
"""Cost of the stiffness-matrix moduli (analysis/isopack_analysis/measure/moduli.py, doc/moduli.md) on a 4000-grain state and on
its 2 x 2 x 2 replica (32 000 grains, the same periodic equilibrium state, so the same moduli).

    /usr/bin/python3 bench/bench_moduli.py [RUN_DIR STATE]      # default results/n4000-D D-1-00-assemble

Prints, for each size, the wall and CPU (process) seconds of contact_network + stiffness (the dumps are
read before the clock starts; their reading time is printed apart), the conjugate-gradient residual, B,
G, BV, GV, and the replica's moduli relative to the original's. The machine's load average is printed
too: on the 2 shared cores, wall time is CPU time only when nothing else runs.
"""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "analysis"))

import numpy as np  # noqa: E402

from isopack_analysis.measure import moduli  # noqa: E402
from isopack_analysis.io.state import Material, load_state, replicate  # noqa: E402

GLASS = Material(70e9, 0.3)


def timed(function, *arguments):
    wall, cpu = time.perf_counter(), time.process_time()
    result = function(*arguments)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def measure(grains, contacts):
    network = moduli.contact_network(grains, contacts, GLASS.stiffness_ratio)
    return moduli.stiffness(network)


def main(argv):
    run_dir, state = argv if len(argv) == 2 else ("results/n4000-D", "D-1-00-assemble")
    (grains, contacts), wall, _ = timed(load_state, run_dir, state)
    print(f"{run_dir} {state}: {grains.count} grains, {contacts.count} contacts, dumps read in {wall:.2f} s; "
          f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    results = {}
    for label, copies in (("original", (1, 1, 1)), ("2x2x2 replica", (2, 2, 2))):
        big = replicate(grains, contacts, copies) if copies != (1, 1, 1) else (grains, contacts)
        result, wall, cpu = timed(measure, *big)
        results[label] = result
        values = [moduli.bulk_modulus(result.relaxed), moduli.shear_modulus(result.relaxed),
                  moduli.bulk_modulus(result.affine), moduli.shear_modulus(result.affine)]
        print(f"{label}: {big[0].count} grains, {result.load_bearing} load-bearing contacts: wall {wall:.1f} s, "
              f"CPU {cpu:.1f} s, residual {result.residual:.1e}; B G BV GV = "
              + " ".join(f"{v / 1e6:.6g}" for v in values) + " MPa")
    original, replica = results["original"].relaxed, results["2x2x2 replica"].relaxed
    print(f"replica - original: largest |dC| / max |C| = {np.max(np.abs(replica - original)) / np.max(np.abs(original)):.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
