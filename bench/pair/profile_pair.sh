#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Where gran/hertz/mindlin spends its time: builds a copy of the plugin with debug line tables
# (-O3 -g, same flags otherwise) in $ISOPACK_BUILD_DIR-prof, runs the benchmark deck with one rank
# under `perf record`, and prints the share of the pair style's samples per source line, each
# sample charged to the outermost inlined line of contact_law.h (else of the pair style's file).
# Needs bench/bench_pair.sh to have made the packing. usage: bench/pair/profile_pair.sh [steps]
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
STEPS=${1:-4000}
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
OUT=$ISOPACK_BUILD_DIR/bench-pair
PROF_BUILD=$ISOPACK_BUILD_DIR-prof
[ -f "$OUT/packing.data" ] || { echo "run bench/bench_pair.sh first (it makes $OUT/packing.data)" >&2; exit 1; }
command -v perf >/dev/null || { echo "perf is not installed" >&2; exit 1; }

eval "$("$ROOT/isopack" env)"
lammps_src=$(sed -n 's/^LAMMPS_SOURCE_DIR:PATH=//p' "$ISOPACK_BUILD_DIR/CMakeCache.txt")
lammps_bin=$(sed -n 's/^LAMMPS_BINARY_DIR:PATH=//p' "$ISOPACK_BUILD_DIR/CMakeCache.txt")
cmake -S "$ROOT" -B "$PROF_BUILD" -DLAMMPS_SOURCE_DIR="$lammps_src" -DLAMMPS_BINARY_DIR="$lammps_bin" \
  -DISOPACK_TESTS=OFF -DCMAKE_CXX_FLAGS="-g" >"$ISOPACK_BUILD_DIR/profile-build.log" 2>&1
cmake --build "$PROF_BUILD" --target isopackplugin -j "$(nproc)" >>"$ISOPACK_BUILD_DIR/profile-build.log" 2>&1
plugin=$PROF_BUILD/plugin/isopackplugin.so

vars=(-var data "$OUT/packing.data" -var steps "$STEPS" -var style_file "$HERE/style_mindlin.lmp")
while IFS='=' read -r name value; do vars+=(-var "$name" "$value"); done \
  < <(/usr/bin/python3 "$HERE/bench_pair.py" coefficients "$OUT/packing.data")
samples=$OUT/perf_mindlin.data
(cd "$OUT" && LAMMPS_PLUGIN_PATH=$PROF_BUILD/plugin perf record -F 2000 -o "$samples" \
  "$ISOPACK_LMP" -in "$HERE/run_pair.lmp" "${vars[@]}" -log profile.log -screen none 2>/dev/null)
perf report -i "$samples" --stdio --sort dso,symbol 2>/dev/null | awk '/^ +[0-9]/ && n++ < 5' | cut -c1-110
perf annotate -i "$samples" --stdio -s 'LAMMPS_NS::PairGranHertzMindlin::compute' 2>/dev/null \
  | /usr/bin/python3 "$HERE/bench_pair.py" lines "$plugin"
