#!/usr/bin/env bash
# A/B of two builds of the plugin on the pair benchmark (bench/bench_pair.sh must have made the
# packing): gran/hertz/mindlin only, the two builds alternating in each repeat, so that load from
# elsewhere hits both alike. Prints the Pair section in ns per atom-step and the first thermo line
# (the same line for both builds means the same forces at set-up).
#   bench/pair/ab_plugins.sh PLUGIN_DIR_A PLUGIN_DIR_B [steps=3000] [repeats=3]
# A PLUGIN_DIR holds isopackplugin.so, e.g. build/plugin, or a build configured with
#   cmake -S . -B build-avx2 -DCMAKE_CXX_FLAGS="-DISOPACK_NO_BATCH_CLONES -march=x86-64-v3" ...
# (one clone only: -march=x86-64 for SSE2, x86-64-v3 for AVX2, x86-64-v4 for AVX-512).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
[ $# -ge 2 ] || { sed -n '2,9p' "$0" >&2; exit 2; }
A=$(cd "$1" && pwd)
B=$(cd "$2" && pwd)
STEPS=${3:-3000}
REPEATS=${4:-3}
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
OUT=$ISOPACK_BUILD_DIR/bench-pair
[ -f "$OUT/packing.data" ] || { echo "run bench/bench_pair.sh first (it makes $OUT/packing.data)" >&2; exit 1; }

eval "$("$ROOT/isopack" env)"
vars=(-var data "$OUT/packing.data" -var steps "$STEPS" -var style_file "$HERE/style_mindlin.lmp")
while IFS='=' read -r name value; do vars+=(-var "$name" "$value"); done \
  < <(/usr/bin/python3 "$HERE/bench_pair.py" coefficients "$OUT/packing.data")
log=$OUT/ab.log
for repeat in $(seq 1 "$REPEATS"); do
  for dir in "$A" "$B"; do
    (cd "$OUT" && LAMMPS_PLUGIN_PATH=$dir "$ISOPACK_LMP" -in "$HERE/run_pair.lmp" "${vars[@]}" -log "$log" -screen none)
    pair=$(awk -v steps="$STEPS" '/^Loop time of/ {atoms = $(NF - 1)} /^Pair / {printf "%.1f", $5 * 1e9 / steps / atoms}' "$log")
    first=$(grep -A1 "^ *Step" "$log" | sed -n 2p)
    echo "repeat $repeat  $dir  Pair $pair ns/atom-step  first thermo:$first"
  done
done
