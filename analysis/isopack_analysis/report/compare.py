# SPDX-License-Identifier: GPL-2.0-only
"""Does a relaxation scheme change the states? (issue 13, item 6; doc/validation.md, "Relaxation schemes").

    isopack-analysis compare REF RUN [RUN ...] [--scale RUN ...] [--series A D ...] [--states]
    isopack-analysis compare REF RUN [RUN ...] --contacts STATE

REF and every RUN are run directories of the same study (same beads, seeds, series) made with
different deck variables, e.g. `./isopack study ... --var relax fire`. State by state (series, index
and leg, over the samples both hold) the mean of Φ, z*, x0, Z(2), M1, M2 in RUN minus that in REF,
against the combined standard error of the two means, sqrt(sd_ref²/n_ref + sd_run²/n_run), and ΔΦ
over the cycle (the last state of the cycle minus the assembled one, per sample). A difference is
`noise` when within 2 combined standard errors. The `--scale` runs are REF's own dynamics changed in
a way the paper holds immaterial (ζ 0.7 → 0.3, halved caps): a RUN's difference is `within scale`
when no larger than the largest |difference| of a scale run at that state. A scheme passes when its
differences are both (issue 13). With many states some exceed 2 standard errors by chance: for a normal
variable 4.55 % of them, the summary's expectation next to the count.

Paired samples (the same seed, so the same initial gas, in REF and RUN) are compared as pairs: the
difference is the mean over the samples of RUN - REF, its standard error sd(RUN - REF)/sqrt(n), which
the correlation of the pairs makes far smaller than the combined one. The threshold stays 2 standard
errors, and the chance of passing it without a real difference is then Student's, P(|t| > 2) with n - 1
degrees of freedom (18 % for 3 samples, 12 % for 5), which the summary's expectation uses. By default
(--pairing auto) the samples are pairs when both run records (run.json) give every job both hold the
same seed, and the output says which test it used and why; --pairing paired or unpaired decides.

With --contacts, one state of one sample contact by contact (a step without rearrangement, where the
same contacts carry the force): the force-carrying contacts (N above tol_force P a², P the state's
pressure) that only one run has, the largest |N - N_ref| and |T - T_ref| over the contacts of both in
units of the reference's mean normal force, and the sliding contacts of each.
"""
import argparse
import math
import os
import sys

import numpy as np
from scipy import stats

from ..measure.cycles import sample_average
from .landmarks import complete_cycles
from ..io.readers import job_seeds, read_dump, read_summary_rows, state_paths
from ..io.summary import STEM
from .formatting import DIFFERENCE_DIGITS as DIGITS

QUANTITIES = ("phi", "zstar", "x0", "Z2", "M1", "M2")
CHANCE = 0.0455    # P(|z| > 2) for a normal variable


def state_key(name):
    """'A-3-05-up' -> ('A', '05-up'): the same state of every sample."""
    match = STEM.match(name)
    if not match:
        raise ValueError(f"state name '{name}' is not SERIES-SAMPLE-INDEX-LEG")
    return match["series"], f"{match['index']}-{match['leg']}"


def values_by_state(run_dir, series=None):
    """{(series, state): {quantity: {sample: value}}}, with 'dphi' under (series, 'cycle') and the
    steps of every state."""
    rows = read_summary_rows(run_dir)
    table = {}
    for row in rows:
        key = state_key(row["state"])
        if series and key[0] not in series:
            continue
        entry = table.setdefault(key, {})
        for quantity in QUANTITIES + ("steps",):
            entry.setdefault(quantity, {})[row["sample"]] = row[quantity]
    for (name, sample), (start, end) in complete_cycles(rows).items():    # ΔΦ over the cycle
        if not series or name in series:
            table.setdefault((name, "cycle"), {}).setdefault("dphi", {})[sample] = end["phi"] - start["phi"]
    return table


def mean_and_error(values):
    """Mean, its standard error (sample sd / sqrt(n)) and n of the finite values."""
    count = int(np.count_nonzero(np.isfinite(np.asarray(values, float))))
    mean, spread = sample_average(values)
    return mean, (spread / np.sqrt(count) if count > 1 else float("nan")), count


def difference(reference, other, paired=False):
    """(difference of the means, its standard error, samples) over the samples both hold: the combined
    standard error of two means, or with `paired` the standard error of the mean of the differences."""
    samples = sorted(set(reference) & set(other))
    if len(samples) < 2:
        return None
    if paired:
        return mean_and_error([other[s] - reference[s] for s in samples])
    ref_mean, ref_error, n = mean_and_error([reference[s] for s in samples])
    run_mean, run_error, _ = mean_and_error([other[s] for s in samples])
    return run_mean - ref_mean, math.hypot(ref_error, run_error), n


def chance(samples, paired=False):
    """The probability that a difference passes 2 standard errors without a real one: a normal variable's,
    or Student's with samples - 1 degrees of freedom for the paired test."""
    return float(2.0 * stats.t.sf(2.0, samples - 1)) if paired and samples > 1 else CHANCE


def compare(reference, run, scales=(), paired=False):
    """Rows (series, state, quantity, diff, error, n, scale) for every state and quantity both hold;
    scale is the largest |difference| of the scale runs there (nan without scale runs)."""
    rows = []
    for key in sorted(set(reference) & set(run)):
        for quantity in QUANTITIES + ("dphi",):
            if quantity not in reference[key] or quantity not in run[key]:
                continue
            result = difference(reference[key][quantity], run[key][quantity], paired)
            if result is None:
                continue
            scale_diffs = [difference(reference[key][quantity], s[key][quantity], paired)
                           for s in scales if key in s and quantity in s[key]]
            scale = max((abs(d[0]) for d in scale_diffs if d), default=float("nan"))
            rows.append((*key, quantity, *result, scale))
    return rows


def pairing(reference_dir, run_dir, asked="auto"):
    """(paired, why): whether the samples of REF and RUN are compared as pairs, and the reason in words."""
    if asked != "auto":
        return asked == "paired", f"--pairing {asked}"
    seeds = {path: job_seeds(path) for path in (reference_dir, run_dir)}
    missing = [path for path, found in seeds.items() if found is None]
    if missing:
        return False, f"{missing[0]} has no run.json to show its seeds (--pairing paired if its samples are pairs)"
    common = sorted(set(seeds[reference_dir]) & set(seeds[run_dir]))
    differ = [f"{series}-{sample}" for series, sample in common
              if seeds[reference_dir][(series, sample)] != seeds[run_dir][(series, sample)]]
    if not common or differ:
        return False, f"seeds differ ({', '.join(differ)})" if differ else "no job in both run records"
    return True, f"the {len(common)} jobs both hold have the same seeds in both run.json"


def steps_ratio(reference, run):
    """Total steps of RUN over those of REF, over the states and samples both ran (a cycle started from
    REF's assembled states has that state with 0 steps: it is left out)."""
    ref_total = run_total = 0.0
    for key in set(reference) & set(run):
        for sample in set(reference[key].get("steps", {})) & set(run[key].get("steps", {})):
            if run[key]["steps"][sample] > 0 and reference[key]["steps"][sample] > 0:
                ref_total += reference[key]["steps"][sample]
                run_total += run[key]["steps"][sample]
    return run_total / ref_total if ref_total else float("nan")


def verdict(diff, error, scale):
    noise = abs(diff) <= 2.0 * error if np.isfinite(error) and error > 0 else diff == 0.0
    within = abs(diff) <= scale if np.isfinite(scale) else None
    return noise, within


def summary_lines(name, rows, ratio, paired=False):
    lines = [f"{name}: steps {ratio:.3f} of the reference's"]
    lines.append("| series | quantity | states | beyond 2 SE (chance ≈) | largest |diff|/SE | beyond scale | largest |diff| (scale there) |")
    lines.append("|---|---|---|---|---|---|---|")
    groups = {}
    for series, state, quantity, diff, error, n, scale in rows:
        groups.setdefault((series, quantity), []).append((state, diff, error, scale, chance(n, paired)))
    order = {q: k for k, q in enumerate(QUANTITIES + ("dphi",))}
    for (series, quantity), entries in sorted(groups.items(), key=lambda g: (g[0][0], order[g[0][1]])):
        noisy = [verdict(d, e, s) for _, d, e, s, _ in entries]
        beyond_noise = sum(1 for noise, _ in noisy if not noise)
        beyond_scale = [within for _, within in noisy if within is not None]
        ratios = [abs(d) / e for _, d, e, _, _ in entries if np.isfinite(e) and e > 0]
        expected = sum(entry[4] for entry in entries)
        worst = max(entries, key=lambda e: abs(e[1]))
        digits = DIGITS[quantity]
        scale_text = (f"{sum(1 for w in beyond_scale if not w)}" if beyond_scale else "-")
        worst_scale = f" ({worst[3]:.{digits}f})" if np.isfinite(worst[3]) else ""
        lines.append(f"| {series} | {quantity} | {len(entries)} | {beyond_noise} ({expected:.1f}) | "
                     f"{max(ratios, default=float('nan')):.1f} | {scale_text} | "
                     f"{worst[1]:+.{digits}f} at {worst[0]}{worst_scale} |")
    return lines


def pairing_line(paired, why):
    test = ("paired: mean of RUN - REF over the samples, SE sd(RUN - REF)/sqrt(n)" if paired else
            "unpaired: difference of the means, SE sqrt(sd_ref^2/n + sd_run^2/n)")
    return f"pairing: {test} ({why}); 'beyond 2 SE' counts differences beyond 2 of these SE"


def state_lines(rows):
    lines = ["| series | state | quantity | n | diff | combined SE | scale | noise | within scale |",
             "|---|---|---|---|---|---|---|---|---|"]
    for series, state, quantity, diff, error, n, scale in rows:
        digits = DIGITS[quantity]
        noise, within = verdict(diff, error, scale)
        lines.append(f"| {series} | {state} | {quantity} | {n} | {diff:+.{digits}f} | {error:.{digits}f} | "
                     f"{scale:.{digits}f} | {'yes' if noise else 'NO'} | "
                     f"{'-' if within is None else ('yes' if within else 'NO')} |")
    return lines


def read_contacts(run_dir, state):
    """{(smaller id, larger id): (N, T vector, sliding)} of a state's contacts."""
    dump = read_dump(state_paths(run_dir, state)[1], ("batom1", "batom2", "N", "Tx", "Ty", "Tz", "sliding"))
    column = dump.column
    ids = np.sort(np.column_stack([column("batom1"), column("batom2")]).astype(int), axis=1)
    tangential = np.column_stack([column("Tx"), column("Ty"), column("Tz")])
    return {tuple(pair): (n, t, s) for pair, n, t, s in zip(ids, column("N"), tangential, column("sliding"))}


def contact_difference(reference, other, carrying_force):
    """(force-carrying contacts in only one of the two, largest |dN| and |dT| over the contacts of both
    in units of the reference's mean N, sliding contacts of the other)."""
    def carrying(contacts):
        return {pair for pair, (n, _, _) in contacts.items() if n > carrying_force}
    common = sorted(set(reference) & set(other))
    mean_normal = np.mean([reference[c][0] for c in common])
    normal = max(abs(reference[c][0] - other[c][0]) for c in common) / mean_normal
    tangential = max(np.linalg.norm(reference[c][1] - other[c][1]) for c in common) / mean_normal
    sliding = int(sum(s for _, _, s in other.values()))
    return len(carrying(reference) ^ carrying(other)), normal, tangential, sliding


def contact_lines(reference_dir, run_dirs, state, tol_force=1e-4):
    rows = [r for r in read_summary_rows(reference_dir) if r["state"] == state]
    if not rows:
        raise ValueError(f"{reference_dir}: no state {state} in summary.tsv")
    carrying_force = tol_force * rows[0]["P"] * rows[0]["diameter"] ** 2
    reference = read_contacts(reference_dir, state)
    lines = [f"{state}, contact by contact against {reference_dir} ({len(reference)} contacts, "
             f"{int(sum(s for _, _, s in reference.values()))} sliding):",
             "| run | steps | force-carrying contacts not in both | max abs(dN) / mean N | max abs(dT) / mean N | sliding |",
             "|---|---|---|---|---|---|"]
    for run_dir in run_dirs:
        steps = [r["steps"] for r in read_summary_rows(run_dir) if r["state"] == state]
        differ, normal, tangential, sliding = contact_difference(reference, read_contacts(run_dir, state),
                                                                 carrying_force)
        lines.append(f"| {run_dir} | {int(steps[0]) if steps else '-'} | {differ} | {normal:.1e} | "
                     f"{tangential:.1e} | {sliding} |")
    return lines


def parse(argv):
    parser = argparse.ArgumentParser(prog="isopack-analysis compare", description=__doc__.split("\n\n")[0])
    parser.add_argument("reference", help="run directory of the reference (relax paper)")
    parser.add_argument("runs", nargs="+", help="run directories to judge against it")
    parser.add_argument("--scale", nargs="*", default=[], help="runs of the reference's dynamics changed "
                        "immaterially (zeta 0.3, halved caps): the scale of an acceptable difference")
    parser.add_argument("--series", nargs="*", help="only these series")
    parser.add_argument("--states", action="store_true", help="also every state's row")
    parser.add_argument("--contacts", metavar="STATE", help="compare this state contact by contact instead")
    parser.add_argument("--pairing", choices=("auto", "paired", "unpaired"), default="auto",
                        help="paired: the samples of the same number are pairs (the standard error of the mean "
                        "difference, Student's chance of passing 2 of them); auto (default): paired when both "
                        "run.json give the jobs the same seeds")
    parser.add_argument("--paired", dest="pairing", action="store_const", const="paired",
                        help="the same as --pairing paired")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse(argv)
    for path in [args.reference, *args.runs, *args.scale]:
        if not os.path.isdir(path):
            print(f"compare: {path}: not a run directory", file=sys.stderr)
            return 2
    if args.contacts:
        print("\n".join(contact_lines(args.reference, args.runs, args.contacts)))
        return 0
    reference = values_by_state(args.reference, args.series)
    scales = [values_by_state(path, args.series) for path in args.scale]
    for path, scale in zip(args.scale, scales):
        paired, why = pairing(args.reference, path, args.pairing)
        print(pairing_line(paired, why))
        print("\n".join(summary_lines(f"scale {path}", compare(reference, scale, paired=paired),
                                     steps_ratio(reference, scale), paired)) + "\n")
    for path in args.runs:
        paired, why = pairing(args.reference, path, args.pairing)
        run = values_by_state(path, args.series)
        rows = compare(reference, run, scales, paired)
        print(pairing_line(paired, why))
        print("\n".join(summary_lines(path, rows, steps_ratio(reference, run), paired)) + "\n")
        if args.states:
            print("\n".join(state_lines(rows)) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
