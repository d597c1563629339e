// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md).
   What its loops share (pair_gran_hertz_mindlin_batched.cpp, _scalar.cpp, _near.cpp): the walk over
   the touching pairs, the loads of a pair on its two atoms, the CPU clones of the vectorised loops.
   Private to those files.
------------------------------------------------------------------------- */

#ifndef ISOPACK_PAIR_GRAN_HERTZ_MINDLIN_LOOPS_H
#define ISOPACK_PAIR_GRAN_HERTZ_MINDLIN_LOOPS_H

#include "pair_gran_hertz_mindlin.h"

#include "cpu_clones.h"

#include "atom.h"


namespace LAMMPS_NS {

// Both loops walk the near pairs (update_near_pairs() first) alike: a pair that has come apart loses
// its history (as in pair granular), so that a later contact starts unloaded. uniform_grains (only
// where near_pairs.uniform_grains): the sum of the radii is the same for every pair, and not loaded.
template <bool uniform_grains, class Touching>
inline void PairGranHertzMindlin::for_each_touching_pair(Touching &&touching)
{
  // LAMMPS's per-atom 2d arrays are contiguous: a flat pointer spares the row loads.
  const double *__restrict xf = atom->x[0];
  const double *__restrict radius = atom->radius;
  const double uniform_radius_sum = near_pairs.radius + near_pairs.radius;
  const NearPairs::Pair *__restrict pairs = near_pairs.pairs.data();
  int *__restrict touches = near_pairs.touch.data();
  double *__restrict histories = near_pairs.history.data();
  const int npairs = static_cast<int>(near_pairs.pairs.size());
  for (int p = 0; p < npairs; p++) {
    const int i = pairs[p].i, j = pairs[p].j;
    const double delx = xf[3 * i + 0] - xf[3 * j + 0];
    const double dely = xf[3 * i + 1] - xf[3 * j + 1];
    const double delz = xf[3 * i + 2] - xf[3 * j + 2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    const double radsum = uniform_grains ? uniform_radius_sum : radius[i] + radius[j];
    int &touch = touches[p];
    double *history_values = histories + HISTORY_SIZE * p;
    if (rsq >= radsum * radsum) {
      if (touch) {
        touch = 0;
        for (int m = 0; m < HISTORY_SIZE; m++) history_values[m] = 0.0;
      }
      continue;
    }
    if (rsq == 0.0) {    // no normal: the law would divide by zero (compute() stops the run)
      note_coincident(i, j);
      continue;
    }
    touch = 1;
    touching(i, j, delx, dely, delz, rsq, history_values);
  }
}

// Forces obey Newton's third law, torques do not (two lever arms). With newton off, a ghost j gets
// nothing here: its owner evaluates the pair again.
inline void add_pair_loads(double *__restrict f, double *__restrict torque, int i, int j, bool to_j,
                           const double *force, const double *torque_i, const double *torque_j)
{
  for (int d = 0; d < 3; d++) {
    f[3 * i + d] += force[d];
    torque[3 * i + d] += torque_i[d];
  }
  if (!to_j) return;
  for (int d = 0; d < 3; d++) {
    f[3 * j + d] -= force[d];
    torque[3 * j + d] += torque_j[d];
  }
}

}    // namespace LAMMPS_NS

#endif
