#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Steps and seconds to the paper's equilibrium per relaxation scheme (fix relax/quasistatic, the
# decks' variable relax; doc/fix_relax_quasistatic.md), the same gas and the same states for every
# scheme, the ratio to `paper` side by side (issue 13, item 5; figures in bench/README.md).
#
#   bench/bench_relax.sh [N=500] [WORKDIR=results/bench_relax]
#
# 1. A (mu = 0, 10 kPa) and D (mu = 0.3, 1 kPa, imax 1e-4 near jamming) assembled by assemble.lmp
#    from the same gas (seed 1), once per scheme.
# 2. From paper's assembled A and D (the same start state for every scheme): cycle.lmp, UP states up
#    by sqrt(10) and UP down (mu = 0.3; caps 1e-3 up, 1e-4 down for A, 1e-5 for D), per scheme.
# 3. One table per protocol: per state, the steps and seconds of every scheme and the ratio to
#    paper; then Phi, z*, x0 of every scheme's states next to paper's.
#
# Environment:
#   SCHEMES  the schemes, each NAME or NAME:VAR=VALUE,VAR=VALUE (deck variables; the first is the
#            reference and should be paper). Default: "paper fire cundall dt05:dtfrac=0.05" (dt05: the
#            decks' time step before 16 Dec 2026). NAME alone is relax NAME.
#   PARTS    which of A D Acycle Dcycle (default all four; a cycle needs paper's assembled state)
#   UP       states up (and as many down) in the cycles (default 3)
#   LMP      the LAMMPS command with the plugin (default: ./isopack lmp); one process at a time
#   VARS     more -var arguments for every run (e.g. "-var maxsteps 1000000"); a scheme's own
#            variables come first and win (LAMMPS keeps the first -var of a name). The tables in
#            bench/README.md before "4000 beads: A's cycle" were made with the decks' dtfrac 0.05 of
#            the time: VARS="-var dtfrac 0.05" (and relax_dtmax 2 for fire) gives them again.
#   TABLE_ONLY=1  run nothing: the tables of what WORKDIR holds for these SCHEMES
# Runs that are complete are not run again (the decks resume): delete WORKDIR/<scheme>/ to redo.
# LAMMPS logs: WORKDIR/logs/<scheme>-<part>-<time>.log (timer breakdowns per state).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-500}
WORK=${2:-$ROOT/results/bench_relax}
SCHEMES=${SCHEMES:-"paper fire cundall dt05:dtfrac=0.05"}
PARTS=${PARTS:-"A D Acycle Dcycle"}
UP=${UP:-3}
DECKS=$ROOT/lammps-inputs
STAMP=$(date +%Y%m%d-%H%M%S)
mkdir -p "$WORK/logs"

lmp() { # log, args...
  local log=$1
  shift
  ${LMP:-"$ROOT/isopack" lmp} -in "$@" -log "$log" -screen none >/dev/null 2>&1 \
    || { echo "LAMMPS failed, see $log" >&2; tail -n 5 "$log" >&2; return 1; }
}

# NAME[:VAR=VALUE,...] -> the -var arguments
scheme_vars() {
  local spec=$1 name=${1%%:*} pairs pair
  if [[ "$spec" == *:* ]]; then
    pairs=${spec#*:}
    local out=()
    IFS=',' read -r -a list <<<"$pairs"
    for pair in "${list[@]}"; do out+=(-var "${pair%%=*}" "${pair#*=}"); done
    echo "${out[@]}"
  else
    echo -var relax "$name"
  fi
}

reference=${SCHEMES%% *}
reference=${reference%%:*}
for spec in $SCHEMES; do
  [ -n "${TABLE_ONLY:-}" ] && break
  name=${spec%%:*}
  # shellcheck disable=SC2046,SC2086
  set -- $(scheme_vars "$spec") ${VARS:-}
  for protocol in A D; do
    [[ " $PARTS " == *" $protocol "* ]] || continue
    echo "bench_relax: $name: assembling $protocol ($N beads)" >&2
    lmp "$WORK/logs/$name-$protocol-$STAMP.log" "$DECKS/assemble.lmp" -var deckdir "$DECKS" -var protocol $protocol \
      -var n "$N" -var dir "$WORK/$name/$protocol" -var thermo_every 100000 "$@"
  done
  for protocol in A D; do
    [[ " $PARTS " == *" ${protocol}cycle "* ]] || continue
    start=$WORK/$reference/$protocol/states/$protocol-1-00-assemble.restart
    [ -f "$start" ] || { echo "bench_relax: no $start (run PARTS=$protocol with $reference first)" >&2; exit 1; }
    P0=$([ $protocol = A ] && echo 1e4 || echo 1e3)
    Pmax=$(/usr/bin/python3 -c "print($P0 * 10 ** ($UP / 2))")
    echo "bench_relax: $name: cycling $protocol, $UP up and $UP down" >&2
    lmp "$WORK/logs/$name-${protocol}cycle-$STAMP.log" "$DECKS/cycle.lmp" -var deckdir "$DECKS" -var series $protocol \
      -var P0 $P0 -var Pmax "$Pmax" -var start "$start" -var dir "$WORK/$name/${protocol}cycle" \
      -var thermo_every 100000 "$@"
  done
done

# ---- the tables
/usr/bin/python3 - "$WORK" "$N" $SCHEMES <<'PY'
import csv, os, sys
work, n, specs = sys.argv[1], sys.argv[2], sys.argv[3:]
names = [s.split(":")[0] for s in specs]
def rows(name, part):
    path = os.path.join(work, name, part, "summary.tsv")
    if not os.path.exists(path):
        return {}
    with open(path) as handle:
        found = {}
        for row in csv.DictReader(handle, delimiter="\t"):
            if part.endswith("cycle") and row["leg"] == "assemble":
                continue    # the start state, not relaxed here
            found[row["state"].split("-", 2)[2]] = row
        return found
for part in ("A", "Acycle", "D", "Dcycle"):
    tables = {name: rows(name, part) for name in names}
    states = sorted({state for table in tables.values() for state in table})
    if not states:
        continue
    print(f"\n{part}, {n} beads: steps (seconds) per state; x = steps / {names[0]}'s steps")
    print("| state | P | " + " | ".join(f"{name} steps | s | x" for name in names) + " |")
    print("|---|---|" + "---|---|---|" * len(names))
    totals = {name: [0, 0.0] for name in names}
    for state in states:
        ref = tables[names[0]].get(state)
        cells = []
        for name in names:
            row = tables[name].get(state)
            if row is None:
                cells += ["", "", ""]
                continue
            steps, wall = int(row["steps"]), float(row["wall_s"])
            totals[name][0] += steps
            totals[name][1] += wall
            mark = "" if row["equilibrated"] == "1" else " (not eq.)"
            ratio = f"{steps / int(ref['steps']):.2f}" if ref and int(ref["steps"]) > 0 else ""
            cells += [f"{steps}{mark}", f"{wall:.1f}", ratio]
        pressure = next(t[state]["P"] for t in tables.values() if state in t)
        print(f"| {state} | {float(pressure):.4g} | " + " | ".join(cells) + " |")
    ref_total = totals[names[0]][0]
    print("| all | | " + " | ".join((f"{totals[name][0]} | {totals[name][1]:.1f} | "
                                     + (f"{totals[name][0] / ref_total:.2f}" if ref_total else ""))
                                    if tables[name] else " | | " for name in names) + " |")
    print(f"\n{part}, {n} beads: Phi, z*, x0 per state")
    print("| state | " + " | ".join(f"{name} Phi | z* | x0" for name in names) + " |")
    print("|---|" + "---|---|---|" * len(names))
    for state in states:
        cells = []
        for name in names:
            row = tables[name].get(state)
            cells += ([f"{float(row['phi']):.4f}", f"{float(row['zstar']):.3f}", f"{float(row['x0']):.3f}"]
                      if row else ["", "", ""])
        print(f"| {state} | " + " | ".join(cells) + " |")
PY
