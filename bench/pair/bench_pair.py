# SPDX-License-Identifier: GPL-2.0-only
"""Helpers of bench/bench_pair.sh.

  bench_pair.py coefficients DATA   shell assignments of the equivalent coefficients of the three styles
  bench_pair.py table LOG_DIR       ns per atom-step (whole loop and Pair section) and ratios, per rank count
  bench_pair.py lines PLUGIN        (stdin: perf annotate --stdio) share of samples per source line
  bench_pair.py gaps DATA           the pairs LAMMPS's list holds (gap below the skin of run_pair.lmp):
                                    the share that touch and that gran/hertz/mindlin's near pairs keep

Equivalences (doc/model.md section 3, identical glass beads):
  gran/hertz/mindlin : E nu mu zeta, damping force 2 zeta sqrt(m* K_N) v_n, K_N = 2 E* sqrt(R* h).
  granular tsuji     : damping force alpha(e) sqrt(m* N/h) v_n = alpha(e) sqrt(2/3) sqrt(m* K_N) v_n, so
                       alpha(e) = 2 zeta sqrt(3/2); e solves LAMMPS's polynomial alpha(e).
  gran/hertz/history : N = kn h sqrt(R* h) -> kn = 4 E*/3; K_T = kt sqrt(R* h) -> kt = 8 G*;
                       damping gamman m* sqrt(R* h) v_n, equal to ours at the mean overlap h0 of the
                       packing (ours grows like h^1/4, theirs like h^1/2).
  gran/hooke/history, gran/hooke : not the same law; reference points, the cheapest granular styles of
                       LAMMPS (linear springs, no square root; gran/hooke keeps no history). kn =
                       N(h0)/h0 = (2/3) K_N(h0) (the same force at the mean overlap), kt = K_T(h0),
                       gamman = 2 zeta sqrt(m* K_N(h0)) / m* (damping force m* gamman v_n).
"""
import math
import pathlib
import collections
import re
import subprocess
import sys

import numpy as np
from scipy.optimize import brentq
from scipy.spatial import cKDTree

YOUNGS = 70.0e9
POISSON = 0.3
MU = 0.3
ZETA = 0.5
STYLES = ("mindlin", "granular", "history", "hooke_history", "hooke")
LABELS = {"mindlin": "gran/hertz/mindlin (ours)", "granular": "granular", "history": "gran/hertz/history",
          "hooke_history": "gran/hooke/history (ref.)", "hooke": "gran/hooke (ref.)"}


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


def pair_gaps(sides, diameters, positions, reach=0.0):
    """Surface gaps (negative: overlaps) of the pairs closer than the largest diameter + reach."""
    radii = 0.5 * diameters
    wrapped = np.mod(positions, sides)
    tree = cKDTree(wrapped, boxsize=sides)
    pairs = tree.query_pairs(r=diameters.max() + reach, output_type="ndarray")
    delta = wrapped[pairs[:, 0]] - wrapped[pairs[:, 1]]
    delta -= sides * np.round(delta / sides)
    return np.linalg.norm(delta, axis=1) - radii[pairs[:, 0]] - radii[pairs[:, 1]]


def contact_overlaps(sides, diameters, positions):
    gaps = pair_gaps(sides, diameters, positions)
    return -gaps[gaps < 0.0]


SKIN = 1.0e-4    # neighbor 1.0e-4 bin in run_pair.lmp


def gaps(data_path):
    sides, diameters, _, positions = read_packing(data_path)
    gap = pair_gaps(sides, diameters, positions, SKIN)
    listed = gap[gap < SKIN]
    print(f"pairs in LAMMPS's list (gap < skin = {SKIN:g} m): {listed.size}; touching: "
          f"{np.count_nonzero(listed < 0.0) / listed.size:.3f} of them")
    for fraction in (1 / 32, 1 / 16, 1 / 8, 1 / 4, 1 / 2):
        kept = np.count_nonzero(listed < fraction * SKIN) / listed.size
        print(f"  near pairs with margin skin/{round(1 / fraction)}: {kept:.3f} of the list")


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
        "kn_linear": 2.0 / 3.0 * normal_stiffness, "kt_linear": 8.0 * effective_shear * root,
        "gamman_linear": 2.0 * ZETA * math.sqrt(effective_mass * normal_stiffness) / effective_mass,
        "natoms": len(diameters), "ncontacts": len(overlaps),
        "coordination": 2.0 * len(overlaps) / len(diameters),
        "phi": float(np.sum(math.pi / 6.0 * diameters**3) / np.prod(sides)),
        "mean_overlap_over_d": mean_overlap / diameter,
    }
    for name, value in values.items():
        print(f"{name}={value:.6g}")


def parse_log(path):
    """ns per atom-step of one run: wall and CPU time (timer full), whole loop and Pair section."""
    text = pathlib.Path(path).read_text()
    loop = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    loop_cpu = re.search(r"^(\S+)% CPU use with", text, re.MULTILINE)
    # Section | min | avg | max | %varavg | %CPU | %total  (averages over ranks)
    pair = re.search(r"^Pair\s+\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)", text,
                     re.MULTILINE)
    builds = re.search(r"Neighbor list builds = (\d+)", text)
    thermo = re.findall(r"^\s+\d+\s+(\S+)\s+(\S+)\s*$", text, re.MULTILINE)
    if not (loop and pair and loop_cpu):
        raise SystemExit(f"{path}: no timing breakdown (did the run fail?)")
    per_atom_step = 1e9 / (int(loop.group(3)) * int(loop.group(4)))
    loop_wall, pair_wall = float(loop.group(1)), float(pair.group(2))
    return {
        "loop": loop_wall * per_atom_step,
        "loop_cpu": loop_wall * float(loop_cpu.group(1)) / 100.0 * per_atom_step,
        "pair": pair_wall * per_atom_step,
        "pair_cpu": pair_wall * float(pair.group(5)) / 100.0 * per_atom_step,
        "steps": int(loop.group(3)), "atoms": int(loop.group(4)), "builds": int(builds.group(1)),
        "pressure": float(thermo[-1][0]) if thermo else float("nan"),
    }


MEASURES = (("loop", "loop wall"), ("pair", "Pair wall"), ("loop_cpu", "loop CPU"), ("pair_cpu", "Pair CPU"))


def table(log_dir):
    logs = {}
    for path in sorted(pathlib.Path(log_dir).glob("*.log")):
        match = re.fullmatch(r"(\w+)_np(\d+)_r(\d+)\.log", path.name)
        if match:
            logs.setdefault((match.group(1), int(match.group(2))), []).append(parse_log(path))
    some = next(iter(logs.values()))
    print(f"ns per atom-step ({some[0]['atoms']} atoms, {some[0]['steps']} steps per run, best of {len(some)} "
          "runs); wall = elapsed, CPU = time on a core (wall x LAMMPS's %CPU, timer full);")
    print("Pair = the pair style's section, averaged over ranks; x = that style's time / ours")
    header = " ".join(f"{label:>10} {'x':>5}" for _, label in MEASURES)
    print(f"| {'ranks':>5} | {'style':<26} | {header} | {'reneigh':>7} | {'P end (Pa)':>10} |")
    for np_ in sorted({np_ for _, np_ in logs}):
        ours = logs.get(("mindlin", np_))
        for style in STYLES:
            runs = logs.get((style, np_))
            if not runs:
                continue
            cells = []
            for key, _ in MEASURES:
                best = min(run[key] for run in runs)
                ratio = best / min(run[key] for run in ours) if ours else float("nan")
                cells.append(f"{best:10.1f} {ratio:5.2f}")
            print(f"| {np_:>5} | {LABELS[style]:<26} | {' '.join(cells)} | {runs[0]['builds']:>7} |"
                  f" {runs[0]['pressure']:10.4g} |")


def source_lines(plugin):
    """Samples of perf annotate charged to the outermost inlined line of contact_law.h, else to the
    line of the calling file; prints the 25 heaviest lines with their text."""
    samples = []
    for line in sys.stdin:
        match = re.match(r"\s+([0-9.]+) :\s+([0-9a-f]+):", line)
        if match:
            samples.append((float(match.group(1)), int(match.group(2), 16)))
    result = subprocess.run(["addr2line", "-a", "-i", "-e", plugin] + [hex(address) for _, address in samples],
                            capture_output=True, text=True, check=True).stdout.splitlines()
    frames, current = {}, None
    for line in result:
        if line.startswith("0x"):
            current = int(line, 16)
            frames[current] = []
        else:
            frames[current].append(line.split(" ")[0])    # file:line, innermost first
    shares = collections.Counter()
    for share, address in samples:
        chain = frames.get(address) or ["?:0"]
        law = [location for location in chain if "contact_law.h" in location]
        shares[law[-1] if law else chain[-1]] += share
    texts = {}
    print(f"{'share':>6}  location: source")
    for location, share in shares.most_common(25):
        path, _, number = location.rpartition(":")
        if path not in texts:
            texts[path] = pathlib.Path(path).read_text().splitlines() if pathlib.Path(path).is_file() else []
        number = int(number) if number.isdigit() else 0
        text = texts[path][number - 1].strip() if 0 < number <= len(texts[path]) else ""
        print(f"{share:5.1f}%  {pathlib.Path(path).name}:{number}: {text[:100]}")


if __name__ == "__main__":
    commands = {"coefficients": coefficients, "table": table, "lines": source_lines, "gaps": gaps}
    if len(sys.argv) != 3 or sys.argv[1] not in commands:
        raise SystemExit(__doc__)
    commands[sys.argv[1]](sys.argv[2])
