#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# The cost of one quasistatic step (issue 26): the committed jammed state of 4000 beads at 100 kPa
# (bench/step/jammed_4000.data.gz, made by bench/step/make_state.lmp), three stacks side by side in one
# run, alternating inside each repeat so that load from elsewhere hits all alike:
#   gran/hertz/mindlin + press/quasistatic; pair granular + press/berendsen; gran/hertz/history +
#   press/berendsen (fix nve/sphere in each; bench/step/stack_*.lmp); and ours with the integrator in
#   the cell fix (press/quasistatic integrate yes, no nve/sphere: stack_fused.lmp).
# Prints ns per atom-step of the whole step, of Pair and of Modify (LAMMPS's timer), best of the
# repeats, the ratios to ours, and the other stacks' to the fused one.
#   bench/bench_step.sh [steps=4000] [repeats=3]
# Environment: BENCH_STACKS (default "mindlin granular history fused"); BENCH_SCALING=1 also times ours on
# the state replicated R x R x R for each R of BENCH_SCALING_REPLICAS (default 2: 32 000 beads; "2 4"
# adds 256 000) on 1 and 2 ranks, BENCH_SCALING_STEPS=1000 steps at 32 000 beads and as many
# atom-steps at larger sizes (at least 200 steps), and prints the efficiency and the cost per step
# (on a machine whose cores are busy elsewhere, 2 ranks busy-wait: see bench/README.md); BENCH_D_JOB=1
# then runs a whole 4000-bead D job beside the committed one (bench/bench_d_job.sh, 7-25 minutes); BENCH_WORK (default $ISOPACK_BUILD_DIR/bench-step); LAMMPS_PLUGIN_PATH as usual
# (default: the work tree's build, ./isopack env).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
STEPS=${1:-4000}
REPEATS=${2:-3}
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
WORK=${BENCH_WORK:-$ISOPACK_BUILD_DIR/bench-step}
PYTHON=/usr/bin/python3
plugin_path=${LAMMPS_PLUGIN_PATH:-}
eval "$("$ROOT/isopack" env)"
[ -n "$plugin_path" ] && export LAMMPS_PLUGIN_PATH=$plugin_path

mkdir -p "$WORK/logs"
rm -f "$WORK"/logs/*.log
data=$WORK/jammed_4000.data
gzip -dc "$HERE/step/jammed_4000.data.gz" > "$data"
vars=(-var data "$data" -var pressure 1e5)
# dt: 0.15 of the binary contact duration at 100 kPa (the decks' dtfrac, lammps-inputs/settings.lmp);
# press/berendsen: Pdamp 3e-5 s with the packing's bulk modulus (~4e8 Pa), as bench/bench_press_quasistatic.sh
vars+=(-var dt 2.2534e-7 -var pdamp 3e-5 -var modulus 4e8)
while IFS='=' read -r name value; do vars+=(-var "$name" "$value"); done \
  < <("$PYTHON" "$HERE/pair/bench_pair.py" coefficients "$data")

run() {    # run STACK RANKS REPLICATE STEPS REPEAT
  local launch atoms=$((4000 * $3 * $3 * $3))
  mapfile -t launch < <("$ROOT/tools/mpi-prefix" "$2")    # mpirun and its flags, none for 1 rank
  (cd "$WORK" && "${launch[@]}" "$ISOPACK_LMP" -in "$HERE/step/run_step.lmp" "${vars[@]}" -var stack_file \
    "$HERE/step/stack_$1.lmp" -var replicate "$3" -var steps "$4" -log "logs/$1_np$2_n${atoms}_r$5.log" -screen none)
}

echo "LAMMPS $("$ISOPACK_LMP" -h | sed -n 's/^Large-scale .* Simulator - //p' | head -n1), plugin ${LAMMPS_PLUGIN_PATH}," \
  "logs in $WORK/logs; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for repeat in $(seq 1 "$REPEATS"); do
  for stack in ${BENCH_STACKS:-mindlin granular history fused}; do run "$stack" 1 1 "$STEPS" "$repeat"; done
  if [ "${BENCH_SCALING:-0}" = 1 ]; then
    for copies in ${BENCH_SCALING_REPLICAS:-2}; do
      steps=$(( ${BENCH_SCALING_STEPS:-1000} * 8 / (copies * copies * copies) ))
      for ranks in 1 2; do run mindlin "$ranks" "$copies" $(( steps > 200 ? steps : 200 )) "$repeat"; done
    done
  fi
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$PYTHON" "$HERE/step/bench_step.py" table "$WORK/logs"
[ "${BENCH_SCALING:-0}" = 1 ] && "$PYTHON" "$HERE/step/bench_step.py" scaling "$WORK/logs"
[ "${BENCH_D_JOB:-0}" = 1 ] && "$HERE/bench_d_job.sh"
exit 0
