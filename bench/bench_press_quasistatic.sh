#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Steps (and seconds) from one equilibrium to the next: fix press/quasistatic against LAMMPS's
# fix deform/pressure and fix press/berendsen, same pair style, same criteria (paper II, III A)
# checked through variables for all three (doc/fix_press_quasistatic.md, bench/README.md).
#
#   bench/bench_press_quasistatic.sh [N=4000] [NP=1] [WORKDIR=results/bench_press_quasistatic]
#
# 1. N glass beads (a = 1 mm) from a gas at solid fraction 0.3 are compressed with fix
#    press/quasistatic (imax 0.1, mu = 0.3, zeta = 0.7) to equilibrium at 10 kPa; restart file.
# 2. From that restart, P is multiplied by sqrt(10) (imax 1e-3) and divided by sqrt(10) (imax 1e-4,
#    the paper's caps); each method runs until the four criteria hold (checked every 100 steps).
#    The spin of all grains is released when forces, moments, stresses and the translational kinetic
#    energy meet their tolerances, for every method (fix press/quasistatic does it itself).
# 3. Prints steps and seconds per method and setting, and the ratio to the best LAMMPS method.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-4000}
NP=${2:-1}
WORK=${3:-$ROOT/results/bench_press_quasistatic}
MAXSTEPS=${MAXSTEPS:-400000}    # per run; GAINS, PDAMPS: the scanned settings
                                # (empty: that method is skipped)
mkdir -p "$WORK"
cd "$WORK"

# LMP: the LAMMPS command with the plugin (default: the project's, via ./isopack lmp -np NP)
lmp() { # deck, log
  ${LMP:-"$ROOT/isopack" lmp -np "$NP"} -in "$1" -log "$2" -screen none "${@:3}" >/dev/null 2>&1 \
    || { echo "LAMMPS failed, see $WORK/$2" >&2; tail -n 5 "$2" >&2; return 1; }
}

DT=1.2e-7    # 0.055 of the binary contact duration at 10 kPa, 0.08 at 31.6 kPa

cat > prepare.lmp <<DECK
units si
atom_style sphere
boundary p p p
comm_modify vel yes
variable side equal (${N}*PI/6*1e-9/0.3)^(1/3)
region box block 0 \${side} 0 \${side} 0 \${side}
create_box 1 box
create_atoms 1 random ${N} 8123 NULL overlap 1.0e-3 maxtry 500
set type 1 diameter 1.0e-3
set type 1 density 2500
pair_style gran/hertz/mindlin
pair_coeff * * 70e9 0.3 0.3 0.7
timestep ${DT}
neighbor 1e-4 bin
fix nve all nve/sphere
fix cell all press/quasistatic iso 1e4 imax 0.1
include $ROOT/lammps-inputs/cell_outputs.lmp
variable equilibrium equal f_cell
fix stop all halt 100 v_equilibrium == 1 error continue
thermo 10000
thermo_style custom step f_cell f_cell[\${cell_sigma1}] f_cell[\${cell_force}] f_cell[\${cell_stress_error}] &
  f_cell[\${cell_energy}] f_cell[\${cell_phi}] f_cell[\${cell_z}]
run 3000000
variable phi_now equal f_cell[\${cell_phi}]
variable z_now equal f_cell[\${cell_z}]
print "PREPARED step \$(step) equilibrium \$(f_cell) phi \$(v_phi_now) z \$(v_z_now)"
unfix stop
unfix cell
thermo_style custom step pe
run 0 post no
write_restart packing.restart noinit
DECK

cat > criteria.lmp <<'DECK'
# the four criteria of paper II, III A, for any method (a = mean diameter = 1 mm)
variable a equal 1e-3
compute bench_temp all temp
compute bench_press all pressure bench_temp
variable afx atom abs(fx)
variable afy atom abs(fy)
variable afz atom abs(fz)
compute bench_tq all property/atom tqx tqy tqz
variable atx atom abs(c_bench_tq[1])
variable aty atom abs(c_bench_tq[2])
variable atz atom abs(c_bench_tq[3])
compute bench_max all reduce max v_afx v_afy v_afz v_atx v_aty v_atz
compute bench_ke all ke
compute bench_rot all erotate/sphere
# max(x, y) = (x + y + |x - y|) / 2: equal-style variables have no two-argument max
variable f12 equal 0.5*(c_bench_max[1]+c_bench_max[2]+abs(c_bench_max[1]-c_bench_max[2]))
variable fcrit equal 0.5*(v_f12+c_bench_max[3]+abs(v_f12-c_bench_max[3]))/(v_P*v_a^2)
variable m12 equal 0.5*(c_bench_max[4]+c_bench_max[5]+abs(c_bench_max[4]-c_bench_max[5]))
variable mcrit equal 0.5*(v_m12+c_bench_max[6]+abs(v_m12-c_bench_max[6]))/(v_P*v_a^3)
variable e1 equal abs(c_bench_press[1]-v_P)
variable e2 equal abs(c_bench_press[2]-v_P)
variable e3 equal abs(c_bench_press[3]-v_P)
variable e12 equal 0.5*(v_e1+v_e2+abs(v_e1-v_e2))
variable scrit equal 0.5*(v_e12+v_e3+abs(v_e12-v_e3))/v_P
variable ktr equal c_bench_ke/atoms/(v_P*v_a^3)
variable krot equal c_bench_rot/atoms/(v_P*v_a^3)
variable static equal (v_fcrit<1e-4)&&(v_mcrit<1e-4)&&(v_scrit<1e-4)&&(v_ktr<1e-7)
variable equilibrium equal v_static&&((v_ktr+v_krot)<1e-7)
DECK

cat > step.lmp <<'DECK'
read_restart packing.restart
neighbor 1e-4 bin
timestep ${dt}
fix nve all nve/sphere
variable P equal ${target}
include criteria.lmp
include method_${method}.lmp
fix stop all halt 100 v_static == 1 error continue
thermo 20000
thermo_style custom step v_fcrit v_mcrit v_scrit v_ktr v_krot
run ${maxsteps}
set group all omega 0.0 0.0 0.0
run 0 post no
print "RESULT steps $(step-v_start) equilibrium $(v_equilibrium)"
DECK

cat > method_quasistatic.lmp <<'DECK'
fix cell all press/quasistatic iso v_P imax ${imax}
DECK
cat > method_deform.lmp <<'DECK'
# each axis to its own stress (a frictional packing keeps a small stress anisotropy that an
# isotropic control cannot remove); normalize/pressure: dL/dt = L k (P - P_t)/P_t; cap = the
# inertia-number cap of the others. This LAMMPS version stores the strain rate (1/time), not dL/dt,
# in domain->h_rate for its pressure styles: the pair style would add a 1/L-times too large affine
# velocity, so the affine term is switched off here (as for press/berendsen, which sets no h_rate).
pair_style gran/hertz/mindlin affine no
variable cap equal ${imax}*sqrt(v_P*1e-3/(2500*PI/6*1e-9))
fix def all deform/pressure 1 x pressure v_P ${gain} y pressure v_P ${gain} z pressure v_P ${gain} normalize/pressure yes max/rate ${cap} remap x
DECK
cat > method_berendsen.lmp <<'DECK'
# aniso: each axis to its own stress (see method_deform.lmp); no rate cap exists in this fix
fix ber all press/berendsen aniso ${target} ${target} ${pdamp} modulus ${modulus} dilate all
DECK

if [ ! -f packing.restart ]; then
  echo "preparing $N beads at 10 kPa ..."
  start=$(date +%s)
  lmp prepare.lmp prepare.log
  grep PREPARED prepare.log
  echo "  ($(( $(date +%s) - start )) s)"
fi
start_step=$(awk '/^PREPARED/ {print $3}' prepare.log)

result() { # log -> steps seconds equilibrium
  local steps eq seconds
  steps=$(awk '/^RESULT/ {print $3}' "$1")
  eq=$(awk '/^RESULT/ {print $5}' "$1")
  seconds=$(awk '/^Loop time of/ {print $4; exit}' "$1")
  echo "$steps $seconds $eq"
}

printf '%-12s %-6s %-26s %10s %10s %s\n' change method setting steps seconds equilibrium | tee results.txt
for change in up down; do
  if [ "$change" = up ]; then target=3.1622776601683795e4; imax=1e-3; else target=3.1622776601683795e3; imax=1e-4; fi
  common=(-var dt "$DT" -var target "$target" -var imax "$imax" -var maxsteps "$MAXSTEPS" -var start "$start_step")
  run_one() { # method setting-label extra-vars...
    local method=$1 label=$2; shift 2
    local log="run_${change}_${method}_${label//[^A-Za-z0-9.]/_}.log"
    lmp step.lmp "$log" "${common[@]}" -var method "$method" "$@" || return 0
    read -r steps seconds eq < <(result "$log")
    printf '%-12s %-6s %-26s %10s %10s %s\n' "$change" "${method:0:6}" "$label" "$steps" "$seconds" "$eq" | tee -a results.txt
  }
  run_one quasistatic "defaults"
  for gain in ${GAINS-3 15 75}; do run_one deform "k=${gain}/s" -var gain "$gain"; done
  for pdamp in ${PDAMPS-3e-6 3e-5 3e-4}; do run_one berendsen "Pdamp=${pdamp}s,B=1e8" -var pdamp "$pdamp" -var modulus 1e8; done
done

echo
echo "steps of fix press/quasistatic relative to the best converged LAMMPS method:"
awk '$1 != "change" {
       key = $1; if ($2 == "quasis") q[key] = $4;
       else if ($6 == 1 && (!(key in best) || $4 < best[key])) { best[key] = $4; which[key] = $2 " " $3 }
     }
     END { for (k in q) printf "  %-5s press/quasistatic %s steps; best other %s steps (%s): ratio %.2f\n",
                                k, q[k], best[k], which[k], (k in best) ? best[k] / q[k] : 0 }' results.txt
