// SPDX-License-Identifier: GPL-2.0-only
// The pair's part of the global virial (xx, yy, zz, xy, xz, yz of Σ r_ij f_ij, r_ij = x_i - x_j and
// f_ij the force on i, as LAMMPS's ev_tally_xyz sums it with newton on), summed over the contacts in
// 8 lanes: contact c of a force evaluation into lane c % 8. gran/hertz/mindlin sums it so where
// LAMMPS asks for its F.r virial (vflag_fdotr), instead of a pass over every local and ghost atom:
// its batched loop adds a batch's lanes in a loop the compiler vectorises, its scalar loop contact by
// contact, both with add_terms(), so both give the same bits; the lanes are then added in one order.
//
// Pure and header-only, no LAMMPS dependency.
#ifndef ISOPACK_CONTACT_VIRIAL_H
#define ISOPACK_CONTACT_VIRIAL_H

namespace isopack {

struct ContactVirial {
  static constexpr int LANES = 8;
  double lanes[6][LANES];
  int contacts;    // so far in this evaluation: the lane of the next

  void clear()
  {
    for (auto &component : lanes)
      for (double &lane : component) lane = 0.0;
    contacts = 0;
  }
  static void add_terms(double (&sums)[6][LANES], int lane, double delx, double dely, double delz, double fx,
                        double fy, double fz)
  {
    sums[0][lane] += delx * fx;
    sums[1][lane] += dely * fy;
    sums[2][lane] += delz * fz;
    sums[3][lane] += delx * fy;
    sums[4][lane] += delx * fz;
    sums[5][lane] += dely * fz;
  }
  void add(double delx, double dely, double delz, double fx, double fy, double fz)
  {
    add_terms(lanes, contacts++ % LANES, delx, dely, delz, fx, fy, fz);
  }
  void add_to(double *virial) const
  {
    for (int m = 0; m < 6; m++) {
      double sum = 0.0;
      for (int lane = 0; lane < LANES; lane++) sum += lanes[m][lane];
      virial[m] += sum;
    }
  }
};

}    // namespace isopack

#endif
