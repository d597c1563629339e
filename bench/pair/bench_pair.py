"""Helpers of bench/bench_pair.sh.

  bench_pair.py coefficients DATA   shell assignments of the equivalent coefficients of the three styles
  bench_pair.py table LOG_DIR       ns per atom-step (whole loop and Pair section) and ratios, per rank count

Equivalences (physics.md section 1, identical glass beads):
  gran/hertz/mindlin : E nu mu zeta, damping force 2 zeta sqrt(m* K_N) v_n, K_N = 2 E* sqrt(R* h).
  granular tsuji     : damping force alpha(e) sqrt(m* N/h) v_n = alpha(e) sqrt(2/3) sqrt(m* K_N) v_n, so
                       alpha(e) = 2 zeta sqrt(3/2); e solves LAMMPS's polynomial alpha(e).
  gran/hertz/history : N = kn h sqrt(R* h) -> kn = 4 E*/3; K_T = kt sqrt(R* h) -> kt = 8 G*;
                       damping gamman m* sqrt(R* h) v_n, equal to ours at the mean overlap h0 of the
                       packing (ours grows like h^1/4, theirs like h^1/2).
"""
import math
import pathlib
import re
import statistics
import sys

import numpy as np
from scipy.optimize import brentq
from scipy.spatial import cKDTree

YOUNGS = 70.0e9
POISSON = 0.3
MU = 0.3
ZETA = 0.5
STYLES = ("mindlin", "granular", "history")
LABELS = {"mindlin": "gran/hertz/mindlin (ours)", "granular": "granular", "history": "gran/hertz/history"}


def read_packing(path):
    """Box sides, diameters, densities and positions from a write_data file of atom style sphere."""
    lines = pathlib.Path(path).read_text().splitlines()
    sides = []
    for line in lines:
        match = re.match(r"\s*(\S+)\s+(\S+)\s+[xyz]lo [xyz]hi", line)
        if match:
            sides.append(float(match.group(2)) - float(match.group(1)))
    start = next(k for k, line in enumerate(lines) if line.startswith("Atoms"))
    rows = []
    for line in lines[start + 2:]:
        if not line.strip():
            break
        rows.append([float(value) for value in line.split()[:7]])
    atoms = np.array(rows)
    return np.array(sides), atoms[:, 2], atoms[:, 3], atoms[:, 4:7]


def contact_overlaps(sides, diameters, positions):
    radii = 0.5 * diameters
    wrapped = np.mod(positions, sides)
    tree = cKDTree(wrapped, boxsize=sides)
    pairs = tree.query_pairs(r=diameters.max(), output_type="ndarray")
    delta = wrapped[pairs[:, 0]] - wrapped[pairs[:, 1]]
    delta -= sides * np.round(delta / sides)
    overlap = radii[pairs[:, 0]] + radii[pairs[:, 1]] - np.linalg.norm(delta, axis=1)
    return overlap[overlap > 0.0]


def tsuji_alpha(restitution):
    e = restitution
    return (1.2728 - 4.2783 * e + 11.087 * e**2 - 22.348 * e**3 + 27.467 * e**4 - 18.022 * e**5
            + 4.8218 * e**6)


def coefficients(data_path):
    sides, diameters, densities, positions = read_packing(data_path)
    overlaps = contact_overlaps(sides, diameters, positions)
    diameter = float(np.mean(diameters))
    mass = float(np.mean(densities)) * math.pi / 6.0 * diameter**3
    effective_mass, effective_radius = 0.5 * mass, 0.25 * diameter
    effective_modulus = 1.0 / (2.0 * (1.0 - POISSON**2) / YOUNGS)
    effective_shear = 1.0 / (2.0 * 2.0 * (2.0 - POISSON) * (1.0 + POISSON) / YOUNGS)
    mean_overlap = float(np.mean(overlaps))
    root = math.sqrt(effective_radius * mean_overlap)
    normal_stiffness = 2.0 * effective_modulus * root
    gamman = 2.0 * ZETA * math.sqrt(effective_mass * normal_stiffness) / (effective_mass * root)
    target_alpha = 2.0 * ZETA * math.sqrt(1.5)
    if target_alpha > tsuji_alpha(0.0):
        raise SystemExit(f"zeta = {ZETA} is beyond Tsuji damping (largest zeta {tsuji_alpha(0.0) / math.sqrt(6):.4f})")
    restitution = brentq(lambda e: tsuji_alpha(e) - target_alpha, 0.0, 1.0)
    values = {
        "youngs": YOUNGS, "poisson": POISSON, "mu": MU, "zeta": ZETA, "restitution": restitution,
        "kn": 4.0 / 3.0 * effective_modulus, "kt": 8.0 * effective_shear, "gamman": gamman,
        "natoms": len(diameters), "ncontacts": len(overlaps),
        "coordination": 2.0 * len(overlaps) / len(diameters),
        "phi": float(np.sum(math.pi / 6.0 * diameters**3) / np.prod(sides)),
        "mean_overlap_over_d": mean_overlap / diameter,
    }
    for name, value in values.items():
        print(f"{name}={value:.6g}")


def parse_log(path):
    text = pathlib.Path(path).read_text()
    loop = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    pair = re.search(r"^Pair\s+\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)", text, re.MULTILINE)
    builds = re.search(r"Neighbor list builds = (\d+)", text)
    thermo = re.findall(r"^\s+\d+\s+(\S+)\s+(\S+)\s*$", text, re.MULTILINE)
    if not (loop and pair):
        raise SystemExit(f"{path}: no timing breakdown (did the run fail?)")
    atom_steps = int(loop.group(3)) * int(loop.group(4))
    return {
        "loop": float(loop.group(1)) / atom_steps * 1e9,
        "pair": float(pair.group(2)) / atom_steps * 1e9,    # average over ranks
        "pair_max": float(pair.group(3)) / atom_steps * 1e9,
        "steps": int(loop.group(3)), "atoms": int(loop.group(4)), "builds": int(builds.group(1)),
        "pressure": float(thermo[-1][0]) if thermo else float("nan"),
    }


def table(log_dir):
    logs = {}
    for path in sorted(pathlib.Path(log_dir).glob("*.log")):
        match = re.fullmatch(r"(\w+)_np(\d+)_r(\d+)\.log", path.name)
        if match:
            logs.setdefault((match.group(1), int(match.group(2))), []).append(parse_log(path))
    ranks = sorted({np_ for _, np_ in logs})
    print("ns per atom-step, wall clock, best of the repeats (median in brackets); ratio = style / ours")
    print(f"{'ranks':>5} {'style':<26} {'loop':>16} {'Pair':>16} {'loop ratio':>10} {'Pair ratio':>10}"
          f" {'reneigh':>7} {'P end (Pa)':>11}")
    for np_ in ranks:
        ours = logs.get(("mindlin", np_))
        for style in STYLES:
            runs = logs.get((style, np_))
            if not runs:
                continue
            loop = [run["loop"] for run in runs]
            pair = [run["pair"] for run in runs]
            loop_ratio = min(loop) / min(r["loop"] for r in ours) if ours else float("nan")
            pair_ratio = min(pair) / min(r["pair"] for r in ours) if ours else float("nan")
            print(f"{np_:>5} {LABELS[style]:<26} {min(loop):7.1f} ({statistics.median(loop):6.1f})"
                  f" {min(pair):7.1f} ({statistics.median(pair):6.1f}) {loop_ratio:10.2f} {pair_ratio:10.2f}"
                  f" {runs[0]['builds']:>7} {runs[0]['pressure']:11.4g}")
    some = next(iter(logs.values()))[0]
    print(f"{some['atoms']} atoms, {some['steps']} steps per run, {len(next(iter(logs.values())))} repeats")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("coefficients", "table"):
        raise SystemExit(__doc__)
    coefficients(sys.argv[2]) if sys.argv[1] == "coefficients" else table(sys.argv[2])
