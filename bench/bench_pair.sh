#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Speed of pair gran/hertz/mindlin against LAMMPS's pair granular (same elastic law) and
# pair gran/hertz/history, on one dense 4000-bead packing, with 1 and 2 MPI ranks (issue 3).
# usage: bench/bench_pair.sh [steps per run, default 8000] [repeats, default 3]
# Environment: ISOPACK_LAMMPS_VERSION and ISOPACK_BUILD_DIR (as for ./isopack; default ./build),
# BENCH_RANKS (default "1 2"), BENCH_PACKING_RANKS (ranks that make the packing, default 2), BENCH_STYLES (default
# "mindlin granular history hooke_history hooke"; the last two are LAMMPS's cheapest granular styles,
# a different, linear law, timed as reference points).
# The packing is made once and cached in $ISOPACK_BUILD_DIR/bench-pair/packing.data (the same for every
# LAMMPS version); logs of the timed runs go to $ISOPACK_BUILD_DIR/bench-pair/logs-<LAMMPS version>/.
# Prints ns per atom-step and the ratios.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
STEPS=${1:-8000}
REPEATS=${2:-3}
RANKS=${BENCH_RANKS:-1 2}
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
OUT=$ISOPACK_BUILD_DIR/bench-pair
DECKS=$HERE/pair
PYTHON=/usr/bin/python3

eval "$("$ROOT/isopack" env)"
LOGS=$OUT/logs-${ISOPACK_LAMMPS_VERSION:-own}
lmp_np() {    # lmp_np N ARGS...
  local launch
  mapfile -t launch < <("$ROOT/tools/mpi-prefix" "$1")    # mpirun and its flags, none for 1 rank
  shift
  "${launch[@]}" "$ISOPACK_LMP" "$@"
}

mkdir -p "$LOGS"
if [ ! -f "$OUT/packing.data" ]; then
  echo "making the packing (once, a few minutes): $OUT/packing.data"
  (cd "$OUT" && lmp_np "${BENCH_PACKING_RANKS:-2}" -in "$DECKS/make_packing.lmp" -var out packing.data.tmp -log make_packing.log \
    -screen none)
  mv "$OUT/packing.data.tmp" "$OUT/packing.data"
fi

declare -A coeff
while IFS='=' read -r name value; do coeff[$name]=$value; done \
  < <("$PYTHON" "$DECKS/bench_pair.py" coefficients "$OUT/packing.data")
echo "packing: ${coeff[natoms]} beads, phi = ${coeff[phi]}, z = ${coeff[coordination]}," \
  "mean overlap / d = ${coeff[mean_overlap_over_d]}"
echo "ours: E = ${coeff[youngs]} nu = ${coeff[poisson]} mu = ${coeff[mu]} zeta = ${coeff[zeta]};" \
  "granular: tsuji restitution e = ${coeff[restitution]};" \
  "gran/hertz/history: kn = ${coeff[kn]} kt = ${coeff[kt]} gamman = ${coeff[gamman]} gammat = 0;" \
  "references gran/hooke(/history): kn = ${coeff[kn_linear]} kt = ${coeff[kt_linear]} gamman = ${coeff[gamman_linear]}"

rm -f "$LOGS"/*.log
vars=(-var data "$OUT/packing.data" -var steps "$STEPS")
for name in youngs poisson mu zeta restitution kn kt gamman kn_linear kt_linear gamman_linear; do vars+=(-var "$name" "${coeff[$name]}"); done
echo "LAMMPS $("$ISOPACK_LMP" -h | sed -n 's/^Large-scale .* Simulator - //p' | head -n1), logs in $LOGS"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for repeat in $(seq 1 "$REPEATS"); do
  for np in $RANKS; do
    # Styles interleaved, so that a burst of load from elsewhere hits all of them alike.
    for style in ${BENCH_STYLES:-mindlin granular history hooke_history hooke}; do
      (cd "$OUT" && lmp_np "$np" -in "$DECKS/run_pair.lmp" "${vars[@]}" -var style_file "$DECKS/style_$style.lmp" \
        -log "$LOGS/${style}_np${np}_r${repeat}.log" -screen none)
    done
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$PYTHON" "$DECKS/bench_pair.py" table "$LOGS"
