// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: a position carried affinely from one periodic cell to the next, x -> lamda in the old
   cell -> x in the new one, with the very operations of LAMMPS's Domain::x2lamda(n) and lamda2x(n)
   (the same in every version IsoPack builds for; h and h^-1 in LAMMPS's Voigt order xx yy zz yz
   xz xy). Pure: no LAMMPS. Its users are compiled without FMA contraction, as LAMMPS is, so that
   the positions have LAMMPS's bits.
------------------------------------------------------------------------- */

#ifndef ISOPACK_AFFINE_REMAP_H
#define ISOPACK_AFFINE_REMAP_H

namespace isopack {

struct AffineRemap {
  double i0, i1, i2, i3, i4, i5;    // h^-1 of the old cell
  double lo0, lo1, lo2;             // its lower corner
  double h0, h1, h2, h3, h4, h5;    // h of the new cell
  double new0, new1, new2;          // its lower corner

  AffineRemap(const double *inverse, const double *low, const double *h, const double *new_low) :
      i0(inverse[0]), i1(inverse[1]), i2(inverse[2]), i3(inverse[3]), i4(inverse[4]), i5(inverse[5]), lo0(low[0]),
      lo1(low[1]), lo2(low[2]), h0(h[0]), h1(h[1]), h2(h[2]), h3(h[3]), h4(h[4]), h5(h[5]), new0(new_low[0]),
      new1(new_low[1]), new2(new_low[2])
  {
  }

  void apply(double *x) const
  {
    const double delta0 = x[0] - lo0, delta1 = x[1] - lo1, delta2 = x[2] - lo2;
    const double lamda0 = i0 * delta0 + i5 * delta1 + i4 * delta2;
    const double lamda1 = i1 * delta1 + i3 * delta2;
    const double lamda2 = i2 * delta2;
    x[0] = h0 * lamda0 + h5 * lamda1 + h4 * lamda2 + new0;
    x[1] = h1 * lamda1 + h3 * lamda2 + new1;
    x[2] = h2 * lamda2 + new2;
  }
};

}    // namespace isopack

#endif
