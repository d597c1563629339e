/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: compute packing (doc/compute_packing.md)
   The measurements themselves are in packing_metrics.h; this class gathers the contact records of
   pair gran/hertz/mindlin and the grains of its group, and reduces the sums over the ranks.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(packing,ComputePacking);
// clang-format on
#else

#ifndef ISOPACK_COMPUTE_PACKING_H
#define ISOPACK_COMPUTE_PACKING_H

#include "compute.h"

#include "packing_metrics.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairGranHertzMindlin;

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
  enum ThresholdMode { DEFAULT_THRESHOLD, ABSOLUTE_THRESHOLD, GIVEN_PRESSURE };
  ThresholdMode threshold_mode;
  double absolute_threshold;
  double given_pressure;            // pressure keyword with a number
  std::string pressure_variable;    // pressure keyword with v_name
  int pressure_variable_index;

  PairGranHertzMindlin *pair;
  std::vector<double> carrying_count;    // per local + ghost atom, reverse-communicated
  int nmax;
  double **per_atom;
  isopack::PackingMetrics metrics;

  void measure();
  bool in_group(int i) const;
  std::vector<isopack::ContactSample> selected_contacts(std::vector<int> &record_index);
  double force_threshold(const std::vector<int> &record_index);
  double kinetic_virial(int i) const;
  double reduced_modulus(int i) const;
  double cell_volume() const;
  void fill_per_atom();
};

}    // namespace LAMMPS_NS

#endif
#endif
