// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: the velocity-Verlet step of finite-size spheres, with the very floating-point
   operations of LAMMPS's FixNVESphere (fix_nve_sphere.cpp, the same in 4 Feb 2025 and 4 Jul 2026),
   for fix press/quasistatic's `integrate yes`. Pure: no LAMMPS.

   Per grain and half kick (dtf = dt/2 ftm2v, LAMMPS's FixNVE::init):
     dtfm = dtf / m,  v += dtfm f;   dtirotate = (dtf / 0.4) / (r r m),  omega += dtirotate torque;
   and in the first half, after the kick of v, x += dt v. The two divisions per grain and pass are
   most of nve/sphere's cost; a grain's two factors depend on its mass and radius alone, so they are
   kept per atom index and made again only where the mass or radius differ from those they were
   made with (atoms reordered or migrated, a changed diameter), or when dt changes: the same bits.
------------------------------------------------------------------------- */

#ifndef ISOPACK_SPHERE_VERLET_H
#define ISOPACK_SPHERE_VERLET_H

#include <cstddef>
#include <limits>
#include <vector>

namespace isopack {

constexpr double SPHERE_INERTIA = 0.4;    // I = 0.4 m r^2, fix nve/sphere's `inertia`

class SphereKickFactors {
 public:
  // Before a pass over n atoms with half-kick factor dtf.
  void start(double dtf, int n)
  {
    if (dtf != step_factor) {
      step_factor = dtf;
      spin_factor = dtf / SPHERE_INERTIA;    // FixNVESphere: dtfrotate = dtf / inertia
      table.assign(table.size(), NOT_MADE);
    }
    if (table.size() < ENTRY * static_cast<size_t>(n)) table.resize(ENTRY * static_cast<size_t>(n), NOT_MADE);
  }

  // {dtf / m, dtfrotate / (r r m)} of atom i.
  const double *of(int i, double mass, double radius)
  {
    double *entry = &table[ENTRY * static_cast<size_t>(i)];
    if (entry[0] != mass || entry[1] != radius) {
      entry[0] = mass;
      entry[1] = radius;
      entry[2] = step_factor / mass;
      entry[3] = spin_factor / (radius * radius * mass);
    }
    return entry + 2;
  }

 private:
  static constexpr size_t ENTRY = 4;    // mass, radius, dtfm, dtirotate
  static constexpr double NOT_MADE = std::numeric_limits<double>::quiet_NaN();    // equal to no mass
  std::vector<double> table;
  double step_factor = NOT_MADE, spin_factor = NOT_MADE;
};

// The half kick of one grain: v += dtfm f, omega += dtirotate torque (factors from SphereKickFactors).
// The callers pass local copies of v, omega and x and store them after: the compiler then keeps them
// in registers, which it cannot prove safe for the atom arrays.
inline void half_kick(const double *factors, const double *f, const double *torque, double *v, double *omega)
{
  const double dtfm = factors[0], dtirotate = factors[1];
  v[0] += dtfm * f[0];
  v[1] += dtfm * f[1];
  v[2] += dtfm * f[2];
  omega[0] += dtirotate * torque[0];
  omega[1] += dtirotate * torque[1];
  omega[2] += dtirotate * torque[2];
}

inline void copy3(const double *from, double *to)
{
  to[0] = from[0];
  to[1] = from[1];
  to[2] = from[2];
}

// The drift of the first half: x += dtv v, with v already kicked.
inline void drift(double dtv, const double *v, double *x)
{
  x[0] += dtv * v[0];
  x[1] += dtv * v[1];
  x[2] += dtv * v[2];
}

}    // namespace isopack

#endif
