# SPDX-License-Identifier: GPL-2.0-only
"""Helpers of bench/bench_versions.sh: the same physics on every LAMMPS version IsoPack builds for.

  bench_versions.py cycle OUT            assembles 100 beads (protocol A) and cycles them 1e4 -> 1e5 -> 1e4 Pa
                                         with mu = 0.3, with the LAMMPS of the environment (ISOPACK_LMP)
  bench_versions.py compare DIR_A DIR_B  the pair benchmark's dumps (pair-*.dump) and the cycle's states
                                         (cycle/summary.tsv but its wall_s, cycle/states/*) of B against A:
                                         per quantity, how many values are the same bits, and the largest
                                         difference
"""
import math
import os
import pathlib
import subprocess
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "analysis"))
from isopack_analysis.campaign import launch
from isopack_analysis.io import readers    # noqa: E402

# the quick settings of tests/python/test_decks.py: a small cycle in a minute or two
QUICK = {"tol_force": 1e-3, "tol_stress": 1e-3, "tol_energy": 1e-6, "dtfrac": 0.1, "thermo_every": 20000}
N_BEADS = 100
TIMINGS = ("wall_s",)    # summary.tsv's columns of time taken, not of the physics: not compared


def run_deck(name, out, log, **variables):
    command = launch.deck_command(name, variables, os.path.join(out, log))
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{name} failed:\n{result.stdout[-3000:]}{result.stderr[-3000:]}")


def cycle(out):
    os.makedirs(out, exist_ok=True)
    run_deck("assemble.lmp", out, "assemble.log", protocol="A", n=N_BEADS, seed=5, dir=out, imax=1e-2, **QUICK)
    run_deck("cycle.lmp", out, "cycle.log", series="A", dir=out, P0=1e4, Pmax=1e5, imax_down=1e-3,
             start=os.path.join(out, "states", "A-1-00-assemble.restart"), **QUICK)
    rows = readers.read_summary_rows(out)
    print(f"cycle: {len(rows)} states in {out}: " + ", ".join(f"{r['state']} P={r['P']:.4g}" for r in rows))


def numbers(path):
    """The numeric table of a dump (rows after its ITEM: ATOMS/ENTRIES line) or of summary.tsv, and
    the column names."""
    lines = pathlib.Path(path).read_text().splitlines()
    if path.suffix == ".tsv":
        header = lines[0].split("\t")
        rows = [line.split("\t") for line in lines[1:] if line.strip()]
        keep = [k for k, name in enumerate(header) if name not in ("series", "leg", "state") + TIMINGS]
        return [header[k] for k in keep], np.array([[float(row[k]) for k in keep] for row in rows])
    start = next(k for k, line in enumerate(lines) if line.startswith(("ITEM: ATOMS", "ITEM: ENTRIES")))
    header = lines[start].split()[2:]
    return header, np.array([[float(x) for x in line.split()] for line in lines[start + 1:]]).reshape(-1, len(header))


GROUPS = {"x": ("x", "y", "z"), "v": ("vx", "vy", "vz"), "omega": ("omegax", "omegay", "omegaz"),
          "f": ("fx", "fy", "fz"), "torque": ("tqx", "tqy", "tqz"), "T": ("Tx", "Ty", "Tz"),
          "n": ("nx", "ny", "nz")}


def grouped(header):
    """Columns gathered by quantity: vectors together, every other column alone."""
    groups, seen = {}, set()
    for name, parts in GROUPS.items():
        if all(p in header for p in parts):
            groups[name] = [header.index(p) for p in parts]
            seen.update(parts)
    for k, name in enumerate(header):
        if name not in seen:
            groups[name] = [k]
    return groups


def compare_file(a, b):
    """Rows of (quantity, same bits / values, largest |b - a|, that over the largest |a|)."""
    header_a, table_a = numbers(a)
    header_b, table_b = numbers(b)
    if header_a != header_b or table_a.shape != table_b.shape:
        return [("(shape)", f"{table_a.shape} vs {table_b.shape}", math.inf, math.inf)]
    result = []
    for name, columns in grouped(header_a).items():
        va, vb = table_a[:, columns], table_b[:, columns]
        same = int(np.count_nonzero(va.view(np.int64) == vb.view(np.int64)))
        diff = float(np.max(np.abs(vb - va))) if va.size else 0.0
        scale = float(np.max(np.abs(va))) if va.size else 0.0
        result.append((name, f"{same}/{va.size}", diff, diff / scale if scale > 0 else 0.0))
    return result


def compare(dir_a, dir_b):
    dir_a, dir_b = pathlib.Path(dir_a), pathlib.Path(dir_b)
    files = sorted(dir_a.glob("pair-*.dump")) + [dir_a / "cycle" / "summary.tsv"] + \
        sorted((dir_a / "cycle" / "states").glob("*.grains")) + sorted((dir_a / "cycle" / "states").glob("*.contacts"))
    print(f"{dir_b.name} against {dir_a.name}: per quantity, values with the same bits, largest difference "
          "(absolute, and over the largest |value|)")
    print(f"| {'file':<38} | {'quantity':<10} | {'same bits':>13} | {'max |diff|':>10} | {'relative':>9} |")
    every_bit = True
    for path in files:
        other = dir_b / path.relative_to(dir_a)
        if not other.exists():
            print(f"| {str(path.relative_to(dir_a)):<38} | missing in {dir_b}")
            every_bit = False
            continue
        rows = compare_file(path, other)
        identical = [row for row in rows if row[2] == 0.0 and row[1].split("/")[0] == row[1].split("/")[1]]
        every_bit &= len(identical) == len(rows)
        if identical:    # the quantities with every value the same, in one row
            count = sum(int(row[1].split("/")[1]) for row in identical)
            names = "all" if len(identical) == len(rows) else "the others"
            rows = [row for row in rows if row not in identical] + [(names, f"{count}/{count}", 0.0, 0.0)]
        for name, same, diff, relative in rows:
            print(f"| {str(path.relative_to(dir_a)):<38} | {name:<10} | {same:>13} | {diff:10.3g} | {relative:9.2g} |")
    print("every value the same, bit for bit" if every_bit else "some values differ (see the rows above)")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "cycle":
        cycle(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        compare(sys.argv[2], sys.argv[3])
    else:
        raise SystemExit(__doc__)
