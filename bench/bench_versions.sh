#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# The same physics on every LAMMPS version IsoPack builds for (issue 17), then the pair's speed on each.
# usage: bench/bench_versions.sh [steps=2000] [repeats=3]
# For each version (BENCH_VERSIONS, default: every version of tools/setup.sh, the default first), with
# its own LAMMPS and plugin (./isopack env with ISOPACK_LAMMPS_VERSION):
#   - the pair benchmark's 4000-bead packing (bench/bench_pair.sh makes it once), gran/hertz/mindlin
#     and LAMMPS's pair granular: every atom's x v omega f torque at set-up (run 0) and after `steps`
#     steps of run_pair.lmp (and the masses), in full precision (pair-<style>-<masses>-<steps>.dump), with the masses
#     read_data computes (`read`) and with those of `set type 1 density 2500` (`set`; the 2500 of the
#     packing, whose read_data masses LAMMPS 4 Jul 2026 rounds otherwise, bench/README.md);
#   - a short cycle: 100 beads assembled (protocol A) and cycled 1e4 -> 1e5 -> 1e4 Pa with mu = 0.3,
#     every state written in full (bench_versions.py cycle).
# Then each version against the first: values with the same bits, largest differences
# (bench_versions.py compare); then `BENCH_RANKS=1 BENCH_STYLES="mindlin granular" bench/bench_pair.sh
# steps repeats` with each version: ns per atom-step and the ratio against pair granular.
# Outputs in $ISOPACK_BUILD_DIR/bench-versions/<version>/ (default ./build). One LAMMPS at a time, 1 rank.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
STEPS=${1:-2000}
REPEATS=${2:-3}
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
VERSIONS=${BENCH_VERSIONS:-$(bash -c 'source "$1/tools/setup.sh" && echo "$ISOPACK_LAMMPS_VERSIONS"' _ "$ROOT")}
OUT=$ISOPACK_BUILD_DIR/bench-versions
PACKING=$ISOPACK_BUILD_DIR/bench-pair/packing.data
PYTHON=/usr/bin/python3

first=""
for version in $VERSIONS; do
  [ -n "$first" ] || first=$version
  if [ ! -f "$PACKING" ]; then    # made once, by the first version; the same file for all
    ISOPACK_LAMMPS_VERSION=$version BENCH_PACKING_RANKS=${BENCH_PACKING_RANKS:-1} BENCH_STYLES=mindlin BENCH_RANKS=1 \
      "$HERE/bench_pair.sh" 1 1 >/dev/null
  fi
  (
    export ISOPACK_LAMMPS_VERSION=$version
    eval "$("$ROOT/isopack" env)"
    dir=$OUT/$version
    rm -rf "$dir"
    mkdir -p "$dir"
    echo "LAMMPS $version: $ISOPACK_LMP, plugin $ISOPACK_PLUGIN"
    vars=(-var data "$PACKING")
    while IFS='=' read -r name value; do vars+=(-var "$name" "$value"); done \
      < <("$PYTHON" "$HERE/pair/bench_pair.py" coefficients "$PACKING")
    for style in mindlin granular; do
      for masses in read set; do    # read_data's masses, or those of `set density`
        extra=()
        [ "$masses" = set ] && extra=(-var density 2500)
        for steps in 0 "$STEPS"; do
          name=pair-$style-$masses-$steps
          (cd "$dir" && "$ISOPACK_LMP" -in "$HERE/pair/run_pair.lmp" "${vars[@]}" "${extra[@]}" -var steps "$steps" \
            -var style_file "$HERE/pair/style_$style.lmp" -var state "$name.dump" -log "$name.log" -screen none)
        done
      done
    done
    "$PYTHON" "$HERE/bench_versions.py" cycle "$dir/cycle"
  )
done
for version in $VERSIONS; do
  [ "$version" = "$first" ] || "$PYTHON" "$HERE/bench_versions.py" compare "$OUT/$first" "$OUT/$version"
done
for version in $VERSIONS; do
  echo "== pair speed, LAMMPS $version"
  ISOPACK_LAMMPS_VERSION=$version BENCH_RANKS=1 BENCH_STYLES="mindlin granular" "$HERE/bench_pair.sh" "$STEPS" "$REPEATS"
done
