#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# The cost of a step of the stress paths against the isotropic cell, side by side on one state, and
# what a whole 4000-bead path then costs (doc/study.md "Stress paths", bench/README.md).
#
#   bench/bench_paths.sh START.restart [STEPS=20000] [WORKDIR=results/bench_paths]
#
# START: an equilibrated state at 10 kPa (the study's A-1-00-assemble.restart of 4000 beads, for
# instance). Three runs of STEPS steps from it, in this order, each in its own LAMMPS process on one
# rank: the isotropic cell (iso 1e4, the baseline), the triaxial cell (x 1e4 y 1e4 z rate -1e-4) and
# the simple shear of a triclinic cell (x fixed y 1e4 z fixed xy rate 1e-4). Prints ns per atom-step
# and the ratio to the baseline, the steps a path of the decks takes (triaxial to 0.3 at I = 1e-4,
# shear to gamma = 2 at 1e-4 and 1e-3, at dtfrac 0.15) and the wall time that follows at this cost.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
START=${1:?"usage: bench/bench_paths.sh START.restart [STEPS] [WORKDIR]"}
STEPS=${2:-20000}
WORK=${3:-$ROOT/results/bench_paths}
mkdir -p "$WORK"
cd "$WORK"
[ -f "$START" ] || { echo "bench_paths: no start state $START" >&2; exit 2; }

run_cell() { # name, control words, extra commands before the fix
  cat > "$1.lmp" <<DECK
read_restart $START
comm_modify vel yes
neighbor 1e-4 bin
pair_coeff * * 70e9 0.3 0.3 0.7
$3
fix nve all nve/sphere
fix cell all press/quasistatic $2
# dt of the decks at 10 kPa: dtfrac 0.15 of 1.2 kappa^-1/2 tau
timestep 3.2866e-7
thermo_style custom step f_cell[1] f_cell[2] f_cell[3]
thermo ${STEPS}
run 0 post no
variable start timer
run ${STEPS}
variable stop timer
print "TIMED \$(v_stop-v_start) \$(atoms)"
DECK
  "$ROOT/isopack" lmp -in "$1.lmp" -log "$1.log" -screen none >/dev/null 2>&1 \
    || { echo "bench_paths: LAMMPS failed, see $WORK/$1.log" >&2; tail -n 5 "$1.log" >&2; exit 1; }
  grep '^TIMED' "$1.log" | awk '{print $2, $3}'
}

read -r iso_s atoms < <(run_cell iso "iso 1e4" "")
read -r tx_s _ < <(run_cell triaxial "x 1e4 y 1e4 z rate -1e-4" "")
read -r sh_s _ < <(run_cell shear "x fixed y 1e4 z fixed xy rate 1e-4" "change_box all triclinic")

/usr/bin/python3 - "$iso_s" "$tx_s" "$sh_s" "$atoms" "$STEPS" <<'PY'
import math, sys
iso, tx, sh = (float(v) for v in sys.argv[1:4])
atoms, steps = int(sys.argv[4]), int(sys.argv[5])
print(f"{atoms} beads, {steps} steps each, 1 rank")
print(f"{'cell':<10} {'s':>8} {'ns/atom-step':>13} {'/ iso':>7}")
for name, seconds in (("iso", iso), ("triaxial", tx), ("shear", sh)):
    print(f"{name:<10} {seconds:8.2f} {1e9 * seconds / atoms / steps:13.1f} {seconds / iso:7.3f}")
# steps of a path: strain / (I sqrt(a P / m) dt), glass beads of 1 mm at 10 kPa
rate_unit = math.sqrt(1e-3 * 1e4 / (2500 * math.pi / 6 * 1e-9))
dt = 3.2866e-7
for label, strain, inertia, seconds in (("triaxial to 0.3, I = 1e-4", 0.3, 1e-4, tx),
                                         ("shear to gamma 2, I = 1e-4", 2.0, 1e-4, sh),
                                         ("shear to gamma 2, I = 1e-3", 2.0, 1e-3, sh)):
    path_steps = strain / (inertia * rate_unit * dt)
    print(f"{label}: {path_steps:.3g} steps, {path_steps * seconds / steps / 60:.0f} min at this cost")
PY
