// SPDX-License-Identifier: GPL-2.0-only
// The glass beads of the tests (doc/model.md section 1) and the lines that set up a deck of them: one
// definition for the tests of the computes and of fix relax/quasistatic.
#ifndef ISOPACK_TEST_GLASS_H
#define ISOPACK_TEST_GLASS_H

#include "lammps_session.h"

#include <cmath>
#include <string>

namespace isopack_test {
namespace glass {

constexpr double YOUNGS = 70e9, POISSON = 0.3, FRICTION = 0.3, DIAMETER = 1e-3, DENSITY = 2500.0;
const double PLANE_MODULUS = YOUNGS / (1.0 - POISSON * POISSON);    // E~ = E / (1 - nu^2)
const double E_STAR = PLANE_MODULUS / 2.0;                           // E* of two equal beads
const double G_STAR = 1.0 / (4.0 * (2.0 - POISSON) * (1.0 + POISSON) / YOUNGS);
const double ALPHA_T = (2.0 - 2.0 * POISSON) / (2.0 - POISSON);      // K_T / K_N
const double MASS = DENSITY * M_PI * DIAMETER * DIAMETER * DIAMETER / 6.0;

// units, atom style, a periodic box, newton `newton` (the lines before create_box)
inline std::string setup(const std::string &newton = "on")
{
  return "units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\nnewton " + newton + "\n";
}

// pair gran/hertz/mindlin with the glass, friction FRICTION, damping zeta = 0.5
inline std::string material()
{
  return "pair_style gran/hertz/mindlin\npair_coeff * * " + num(YOUNGS) + " " + num(POISSON) + " " + num(FRICTION) +
      " 0.5\n";
}

}    // namespace glass
}    // namespace isopack_test

#endif
