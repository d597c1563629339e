#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# A/B of builds of the plugin on the pair benchmark (bench/bench_pair.sh must have made the
# packing): gran/hertz/mindlin only, the builds alternating in each repeat, so that load from
# elsewhere hits all alike. Prints every run (Pair section in ns per atom-step, and the first thermo
# line: the same line for all builds means the same forces at set-up), then each build's times sorted
# (compare the best ones: on a shared machine the others carry the load of the moment), wall and CPU
# (wall x LAMMPS's %CPU: the steadier of the two when other jobs share the cores).
#   bench/pair/ab_plugins.sh PLUGIN_DIR_A PLUGIN_DIR_B [steps=3000] [repeats=3]
#   AB_STEPS=3000 AB_REPEATS=6 AB_RANKS=2 bench/pair/ab_plugins.sh PLUGIN_DIR...
# AB_BENCH=step: the whole quasistatic step instead (bench/bench_step.sh's state and IsoPack stack:
# gran/hertz/mindlin + nve/sphere + press/quasistatic at 100 kPa; no packing to make first); prints
# the loop, Pair and Modify in ns per atom-step. AB_STACK=fused: the cell fix's own integrator
# (bench/step/stack_fused.lmp) instead of fix nve/sphere.
# A PLUGIN_DIR holds isopackplugin.so: build/plugin, a copy of it, or a build configured with
#   cmake -S . -B build-avx2 -DCMAKE_CXX_FLAGS="-DISOPACK_NO_BATCH_CLONES -march=x86-64-v3" ...
# (one clone only: -march=x86-64 for SSE2, x86-64-v3 for AVX2, x86-64-v4 for AVX-512).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
[ $# -ge 2 ] || { sed -n '2,15p' "$0" >&2; exit 2; }
STEPS=${AB_STEPS:-3000}
REPEATS=${AB_REPEATS:-3}
RANKS=${AB_RANKS:-1}
dirs=()
numbers=()    # the two-build form: steps, then repeats
for arg in "$@"; do
  if [[ $arg =~ ^[0-9]+$ ]]; then numbers+=("$arg")
  elif [ -d "$arg" ]; then dirs+=("$(cd "$arg" && pwd)")
  else echo "not a plugin directory: $arg" >&2; exit 2
  fi
done
[ ${#numbers[@]} -ge 1 ] && STEPS=${numbers[0]}
[ ${#numbers[@]} -ge 2 ] && REPEATS=${numbers[1]}
[ ${#dirs[@]} -ge 2 ] || { echo "give at least two plugin directories" >&2; exit 2; }
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
BENCH=${AB_BENCH:-pair}
if [ "$BENCH" = step ]; then
  OUT=$ISOPACK_BUILD_DIR/bench-step
  mkdir -p "$OUT"
  data=$OUT/ab_state.data
  gzip -dc "$ROOT/bench/step/jammed_4000.data.gz" > "$data"
  deck=$ROOT/bench/step/run_step.lmp
  # as bench/bench_step.sh
  vars=(-var data "$data" -var steps "$STEPS" -var stack_file "$ROOT/bench/step/stack_${AB_STACK:-mindlin}.lmp" -var replicate 1
        -var pressure 1e5 -var dt 2.2534e-7 -var timer_mode full)
else
  OUT=$ISOPACK_BUILD_DIR/bench-pair
  data=$OUT/packing.data
  [ -f "$data" ] || { echo "run bench/bench_pair.sh first (it makes $data)" >&2; exit 1; }
  deck=$HERE/run_pair.lmp
  vars=(-var data "$data" -var steps "$STEPS" -var style_file "$HERE/style_mindlin.lmp")
fi

eval "$("$ROOT/isopack" env)"
mapfile -t launch < <("$ROOT/tools/mpi-prefix" "$RANKS")    # mpirun and its flags, none for 1 rank
while IFS='=' read -r name value; do vars+=(-var "$name" "$value"); done \
  < <(/usr/bin/python3 "$HERE/bench_pair.py" coefficients "$data")
log=$OUT/ab.log
declare -A times cpu_times loops modifies
for repeat in $(seq 1 "$REPEATS"); do
  for dir in "${dirs[@]}"; do
    (cd "$OUT" && LAMMPS_PLUGIN_PATH=$dir "${launch[@]}" "$ISOPACK_LMP" -in "$deck" "${vars[@]}" \
      -log "$log" -screen none)
    # the Pair line: min | avg | max | %varavg | %CPU | %total over ranks; the average, and the CPU
    # time of it (avg x %CPU): on a loaded machine the wall time carries the time spent descheduled
    read -r pair cpu < <(awk -v steps="$STEPS" '/^Loop time of/ {atoms = $(NF - 1)}
      /^Pair / {printf "%.1f %.1f\n", $5 * 1e9 / steps / atoms, $5 * $11 / 100 * 1e9 / steps / atoms}' "$log")
    first=$(grep -A1 "^ *Step" "$log" | sed -n 2p)
    if [ "$BENCH" = step ]; then
      read -r loop modify < <(awk -v steps="$STEPS" '/^Loop time of/ {loop = $4; atoms = $(NF - 1)}
        /^Modify / {printf "%.1f %.1f\n", loop * 1e9 / steps / atoms, $5 * 1e9 / steps / atoms}' "$log")
      echo "repeat $repeat  $dir  step $loop  Pair $pair  Modify $modify ns/atom-step  first thermo:$first"
      loops[$dir]="${loops[$dir]:-} $loop"
      modifies[$dir]="${modifies[$dir]:-} $modify"
    else
      echo "repeat $repeat  $dir  Pair $pair ns/atom-step (CPU $cpu)  first thermo:$first"
    fi
    times[$dir]="${times[$dir]:-} $pair"
    cpu_times[$dir]="${cpu_times[$dir]:-} $cpu"
  done
done
echo "Pair ns/atom-step, $RANKS rank(s), $STEPS steps, sorted:"
for dir in "${dirs[@]}"; do echo "  $dir: $(tr ' ' '\n' <<<"${times[$dir]}" | sort -n | tr '\n' ' ')"; done
echo "Pair CPU ns/atom-step (wall x %CPU), sorted:"
for dir in "${dirs[@]}"; do echo "  $dir: $(tr ' ' '\n' <<<"${cpu_times[$dir]}" | sort -n | tr '\n' ' ')"; done
[ "$BENCH" = step ] || exit 0
for measure in loops modifies; do
  [ $measure = loops ] && echo "whole step ns/atom-step, sorted:" || echo "Modify ns/atom-step, sorted:"
  declare -n values=$measure
  for dir in "${dirs[@]}"; do echo "  $dir: $(tr ' ' '\n' <<<"${values[$dir]}" | sort -n | tr '\n' ' ')"; done
done
