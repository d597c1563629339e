// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: what fix press/quasistatic sums over its grains at the end of a step (the kinetic
   tensor of eq. 5, the grains' energies, momentum, mass and volume), accumulated grain by grain:
   each sum in the order of the atoms, so that the sums made in the fix's own pass and those made
   in the pass of its second half kick (`integrate yes`) have the same bits. Pure: no LAMMPS.
------------------------------------------------------------------------- */

#ifndef ISOPACK_STEP_GRAIN_SUMS_H
#define ISOPACK_STEP_GRAIN_SUMS_H

#include "cell_controller.h"
#include "sphere_verlet.h"

namespace isopack {

struct StepGrainSums {
  double kinetic[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};    // m v v: xx yy zz, then yz xz xy
  double momentum[3] = {0.0, 0.0, 0.0};
  double cubed_radii = 0.0, translational = 0.0, rotational = 0.0, mass = 0.0, nonfinite = 0.0;

  void add_kinetic(double m, const double *v)
  {
    for (int k = 0; k < 3; k++) kinetic[k] += m * v[k] * v[k];
    kinetic[3 + YZ] += m * v[1] * v[2];
    kinetic[3 + XZ] += m * v[0] * v[2];
    kinetic[3 + XY] += m * v[0] * v[1];
  }
  void add_grain(double m, double radius, const double *v, const double *omega)
  {
    cubed_radii += radius * radius * radius;
    const double inertia = SPHERE_INERTIA * m * radius * radius;
    translational += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    rotational += 0.5 * inertia * (omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2]);
    for (int k = 0; k < 3; k++) momentum[k] += m * v[k];
    mass += m;
  }
};

}    // namespace isopack

#endif
