#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Whether two builds of the plugin give the same bits on the step benchmark's state (issue 26: a change
# meant to keep the arithmetic must keep every bit): bench/step/run_step.lmp with `exact 1` (thermo every
# 100 steps with 17 digits, then a 17-digit dump of x, v and omega) for each build, stack and rank
# count, then cmp of the two builds' thermo and dumps. Prints one line per case; exit status 1 if any
# differs.
#   bench/step/same_bits.sh PLUGIN_DIR_A PLUGIN_DIR_B [steps=2000]
# Environment: SAME_BITS_STACKS (default "mindlin fused"), SAME_BITS_RANKS (default "1 2"), SAME_BITS_WORK
# (default $ISOPACK_BUILD_DIR/same-bits).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
[ $# -ge 2 ] || { echo "usage: $0 PLUGIN_DIR_A PLUGIN_DIR_B [steps]" >&2; exit 2; }
A=$(cd "$1" && pwd)
B=$(cd "$2" && pwd)
STEPS=${3:-2000}
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
WORK=${SAME_BITS_WORK:-$ISOPACK_BUILD_DIR/same-bits}
eval "$("$ROOT/isopack" env)"
mkdir -p "$WORK"
data=$WORK/jammed_4000.data
gzip -dc "$HERE/jammed_4000.data.gz" > "$data"
vars=(-var data "$data" -var pressure 1e5 -var dt 2.2534e-7 -var pdamp 3e-5 -var modulus 4e8 -var replicate 1)
while IFS='=' read -r name value; do vars+=(-var "$name" "$value"); done \
  < <(/usr/bin/python3 "$HERE/../pair/bench_pair.py" coefficients "$data")

status=0
for stack in ${SAME_BITS_STACKS:-mindlin fused}; do
  for ranks in ${SAME_BITS_RANKS:-1 2}; do
    mapfile -t launch < <("$ROOT/tools/mpi-prefix" "$ranks")
    for side in A B; do
      plugin=$A; [ "$side" = B ] && plugin=$B
      (cd "$WORK" && LAMMPS_PLUGIN_PATH=$plugin "${launch[@]}" "$ISOPACK_LMP" -in "$HERE/run_step.lmp" "${vars[@]}" \
        -var stack_file "$HERE/stack_$stack.lmp" -var steps "$STEPS" -var exact 1 \
        -var exact_dump "$stack-np$ranks-$side.dump" -log "$stack-np$ranks-$side.log" -screen none)
      # the thermo lines of the run: from its header to the loop time
      sed -n '/^ *Step /,/^Loop time/p' "$WORK/$stack-np$ranks-$side.log" | grep -v '^Loop time' \
        > "$WORK/$stack-np$ranks-$side.thermo"
    done
    if cmp -s "$WORK/$stack-np$ranks-A.thermo" "$WORK/$stack-np$ranks-B.thermo" &&
       cmp -s "$WORK/$stack-np$ranks-A.dump" "$WORK/$stack-np$ranks-B.dump"; then
      echo "stack $stack, $ranks rank(s), $STEPS steps: the same bits ($(wc -l < "$WORK/$stack-np$ranks-A.thermo") thermo lines, dump of $(($(wc -l < "$WORK/$stack-np$ranks-A.dump") - 9)) atoms)"
    else
      echo "stack $stack, $ranks rank(s), $STEPS steps: DIFFERENT (files in $WORK)"
      status=1
    fi
  done
done
exit $status
