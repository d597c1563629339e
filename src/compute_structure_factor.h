// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: compute structure/factor (doc/compute_structure_factor.md)
   The estimate (cloud-in-cell grid, FFT, deconvolution, self term) is in structure_factor.h; this
   class fills the grid from the group's atoms on every rank and reduces it on rank 0.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(structure/factor,ComputeStructureFactor);
// clang-format on
#else

#ifndef ISOPACK_COMPUTE_STRUCTURE_FACTOR_H
#define ISOPACK_COMPUTE_STRUCTURE_FACTOR_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeStructureFactor : public Compute {
 public:
  ComputeStructureFactor(class LAMMPS *, int, char **);
  ~ComputeStructureFactor() override;
  void init() override {}
  void compute_array() override;
  double memory_usage() override;

 private:
  int grid_size;    // M
  double kmax;
  int nbins;
  double **table;    // nbins x 3: k, S(k), modes

  void require_resolved_kmax() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
