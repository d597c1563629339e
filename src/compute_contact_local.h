// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: compute contact/local (doc/compute_contact_local.md)
   One row per contact of pair gran/hertz/mindlin, for dump local.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(contact/local,ComputeContactLocal);
// clang-format on
#else

#ifndef ISOPACK_COMPUTE_CONTACT_LOCAL_H
#define ISOPACK_COMPUTE_CONTACT_LOCAL_H

#include "compute.h"

namespace LAMMPS_NS {

class PairGranHertzMindlin;

class ComputeContactLocal : public Compute {
 public:
  ComputeContactLocal(class LAMMPS *, int, char **);
  ~ComputeContactLocal() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  PairGranHertzMindlin *pair;
  int nmax;
  double **rows;

  void grow(int nrows);
};

}    // namespace LAMMPS_NS

#endif
#endif
