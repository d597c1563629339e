// SPDX-License-Identifier: GPL-2.0-only
// What the pair style gran/hertz/mindlin publishes about each contact at the last force evaluation,
// for the measurement computes (compute packing, compute contact/local). No LAMMPS dependency.
#ifndef ISOPACK_CONTACT_RECORD_H
#define ISOPACK_CONTACT_RECORD_H

#include <cstdint>

namespace isopack {

struct ContactRecord {
  int i, j;                  // local indices on this rank; j may be a ghost (j >= nlocal)
  int64_t tag_i, tag_j;      // atom IDs
  double normal_force;       // N, elastic Hertz force (eq. 1), > 0
  double viscous_force;      // N_v = -alpha(h) v_n (eq. 3), signed, along n
  double tangential[3];      // T, elastic tangential force on i (after the Coulomb cap)
  double overlap;            // h = R_i + R_j - d > 0
  double normal[3];          // n, unit vector from j to i
  double tangential_stiffness;    // K_T(h) (eq. 2)
  double energy;             // w_c = (2/5) N h + |T|^2 / (2 K_T)
  bool sliding;              // the Coulomb cap was active at this step
  // True on exactly one rank for each physical contact, whatever newton_pair is and whichever
  // ranks own i and j: sum quantities over records with counted == true and each contact is
  // counted once. Per-atom sums must still be reverse-communicated to the owner of a ghost j.
  bool counted;
};

}    // namespace isopack

#endif
