// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: compute packing (doc/compute_packing.md)
   The measurements themselves are in packing_metrics.h; this class gathers the contact records of
   pair gran/hertz/mindlin and the grains of its group, and reduces the sums over the ranks. Which
   contacts carry force, and the threshold keywords, are force_carrying_contacts.h's (shared with
   compute contact/fabric).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(packing,ComputePacking);
// clang-format on
#else

#ifndef ISOPACK_COMPUTE_PACKING_H
#define ISOPACK_COMPUTE_PACKING_H

#include "compute.h"

#include "force_carrying_contacts.h"
#include "packing_metrics.h"

#include <vector>

namespace LAMMPS_NS {

class ComputePacking : public Compute {
 public:
  ComputePacking(class LAMMPS *, int, char **);
  ~ComputePacking() override;
  void init() override;
  void compute_vector() override;
  void compute_peratom() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 private:
  ForceCarryingContacts contacts;
  std::vector<double> carrying_count;    // per local + ghost atom, reverse-communicated
  int nmax;
  double **per_atom;
  isopack::PackingMetrics metrics;

  void measure();
  bool in_group(int i) const;
  double reduced_modulus(int i) const;
  double cell_volume() const;
  void fill_per_atom();
};

}    // namespace LAMMPS_NS

#endif
#endif
