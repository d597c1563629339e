# SPDX-License-Identifier: GPL-2.0-only
"""Tables of bench/bench_step.sh: ns per atom-step of LAMMPS's timer breakdown.

  bench_step.py table LOG_DIR      the stacks side by side (best of the repeats), ratios to ours, and
                                   the other stacks' to the fused one (ours with integrate yes)
  bench_step.py scaling LOG_DIR    the 1 -> 2 rank efficiency of the replicated state

Logs are named STACK_npRANKS_nATOMS_rREPEAT.log (bench_step.sh writes them so).
"""
import pathlib
import re
import sys

STACKS = ("mindlin", "granular", "history", "fused")
LABELS = {"mindlin": "gran/hertz/mindlin + press/quasistatic",
          "fused": "gran/hertz/mindlin + press/quasistatic integrate yes (no nve/sphere)",
          "granular": "granular (hertz/material, mindlin_rescale/force) + press/berendsen",
          "history": "gran/hertz/history + press/berendsen"}
SECTIONS = ("Pair", "Neigh", "Comm", "Modify", "Output", "Other")
NAME = re.compile(r"(\w+)_np(\d+)_n(\d+)_r(\d+)\.log")


def parse_log(path):
    """Wall seconds of the loop and of each section (averaged over ranks), steps, atoms."""
    text = pathlib.Path(path).read_text()
    loop = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not loop:
        raise SystemExit(f"{path}: no loop time (did the run fail?)")
    run = {"loop": float(loop.group(1)), "ranks": int(loop.group(2)), "steps": int(loop.group(3)),
           "atoms": int(loop.group(4))}
    for section in SECTIONS:    # Section | min | avg | max | %varavg | [%CPU |] %total
        match = re.search(rf"^{section}\s+\|\s*\S+\s*\|\s*(\S+)\s*\|", text, re.MULTILINE)
        run[section] = float(match.group(1)) if match else 0.0
    return run


def read_logs(log_dir):
    logs = {}
    for path in sorted(pathlib.Path(log_dir).glob("*.log")):
        match = NAME.fullmatch(path.name)
        if match:
            key = (match.group(1), int(match.group(2)), int(match.group(3)))
            logs.setdefault(key, []).append(parse_log(path))
    return logs


def per_atom_step(run, key):
    return run[key] * 1e9 / (run["steps"] * run["atoms"])


def best(runs, key):
    return min(per_atom_step(run, key) for run in runs)


def table(log_dir):
    logs = read_logs(log_dir)
    keys = [key for key in logs if key[1] == 1 and key[2] == min(k[2] for k in logs)]
    if not keys:
        raise SystemExit(f"{log_dir}: no 1-rank logs")
    some = logs[keys[0]][0]
    print(f"ns per atom-step, 1 rank, {some['atoms']} atoms, {some['steps']} steps, best of "
          f"{len(logs[keys[0]])} (wall; Modify = the cell fix + nve/sphere); x = the stack's / ours")
    ours = next((logs[key] for key in keys if key[0] == "mindlin"), None)
    print(f"| {'stack':<68} | {'step':>6} | {'x':>5} | {'Pair':>6} | {'x':>5} | {'Modify':>6} | {'x':>5} |"
          f" {'Comm':>5} |")
    print(f"|{'-' * 70}|{'-' * 8}|{'-' * 7}|{'-' * 8}|{'-' * 7}|{'-' * 8}|{'-' * 7}|{'-' * 7}|")
    for stack in STACKS:
        runs = next((logs[key] for key in keys if key[0] == stack), None)
        if not runs:
            continue
        cells = []
        for key in ("loop", "Pair", "Modify"):
            value = best(runs, key)
            ratio = value / best(ours, key) if ours else float("nan")
            cells.append(f"{value:6.1f} | {ratio:5.2f}")
        print(f"| {LABELS[stack]:<68} | {' | '.join(cells)} | {best(runs, 'Comm'):5.1f} |")
    # the fused stack is ours with the integrator in the cell fix: the other stacks against it
    fused = next((logs[key] for key in keys if key[0] == "fused"), None)
    if fused:
        for stack in ("granular", "history", "mindlin"):
            runs = next((logs[key] for key in keys if key[0] == stack), None)
            if runs:
                ratios = ", ".join(f"{key} {best(runs, key) / best(fused, key):.2f}" for key in ("loop", "Pair", "Modify"))
                print(f"{stack} / fused: {ratios}")


def scaling(log_dir):
    logs = read_logs(log_dir)
    sizes = sorted({key[2] for key in logs if key[0] == "mindlin" and key[1] == 2})
    for atoms in sizes:
        one, two = logs.get(("mindlin", 1, atoms)), logs.get(("mindlin", 2, atoms))
        if not one or not two:
            continue
        t1 = min(run["loop"] for run in one)
        t2 = min(run["loop"] for run in two)
        steps = one[0]["steps"]
        print(f"gran/hertz/mindlin + press/quasistatic, {atoms} atoms, {steps} steps (best of "
              f"{len(one)}): 1 rank {t1:.2f} s, 2 ranks {t2:.2f} s; speed-up {t1 / t2:.2f}, "
              f"efficiency {t1 / (2.0 * t2):.1%}; a step {1e3 * t1 / steps:.2f} ms on 1 rank, "
              f"{1e3 * t2 / steps:.2f} ms on 2 ({1e9 * t1 / (steps * atoms):.0f} and "
              f"{2e9 * t2 / (steps * atoms):.0f} ns per atom-step and rank)")


if __name__ == "__main__":
    {"table": table, "scaling": scaling}[sys.argv[1]](sys.argv[2])
