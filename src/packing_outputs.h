// SPDX-License-Identifier: GPL-2.0-only
// The outputs of compute packing (its global vector, 1-based as in c_ID[i]) by name: the entries of
// PackingMetrics (packing_metrics.h), whose order is the vector's, each with the name the decks use
// (lammps-inputs/packing_outputs.lmp, `variable packing_NAME string INDEX`, checked against this table
// by the test ComputePacking.OutputNamesFileIsTheComputes) and, where summary.tsv has it, the column
// of the summary (tests/python/test_decks.py ties the decks' rows to both). doc/compute_packing.md.
//
// Pure, no LAMMPS dependency.
#ifndef ISOPACK_PACKING_OUTPUTS_H
#define ISOPACK_PACKING_OUTPUTS_H

#include "packing_metrics.h"

namespace isopack {
namespace packing_output {

// the 1-based index of the vector of a PackingMetrics entry
constexpr int at(int entry) { return entry + 1; }

struct Name {
  int index;
  const char *name;    // packing_<name> in lammps-inputs/packing_outputs.lmp
};

inline constexpr Name NAMES[PackingMetrics::size] = {
    {at(PackingMetrics::solid_fraction), "phi"},
    {at(PackingMetrics::coordination), "z"},
    {at(PackingMetrics::backbone_coordination), "zstar"},
    {at(PackingMetrics::rattler_fraction), "x0"},
    {at(PackingMetrics::carrying_contacts), "contacts"},
    {at(PackingMetrics::mean_normal_force), "meanN"},
    {at(PackingMetrics::z2), "Z2"},
    {at(PackingMetrics::z53), "Z53"},
    {at(PackingMetrics::z53_tilde), "Z53t"},
    {at(PackingMetrics::m1), "M1"},
    {at(PackingMetrics::m2), "M2"},
    {at(PackingMetrics::sliding_fraction), "sliding"},
    {at(PackingMetrics::energy_per_grain), "w"},
    {at(PackingMetrics::reduced_energy), "wtilde"},
    {at(PackingMetrics::pressure_eq7), "P_eq7"},
    {at(PackingMetrics::pressure), "P_virial"},
    {at(PackingMetrics::threshold), "threshold"},
    {at(PackingMetrics::kappa), "kappa_virial"},
    {at(PackingMetrics::grains), "n"},
    {at(PackingMetrics::rattlers), "rattlers"},
    {at(PackingMetrics::overlap_32), "h32"},
    {at(PackingMetrics::eq12_energy), "wtilde_eq12"}};

// every entry named once, in the vector's order
constexpr bool in_vector_order()
{
  for (int k = 0; k < PackingMetrics::size; ++k)
    if (NAMES[k].index != k + 1) return false;
  return true;
}
static_assert(in_vector_order(), "NAMES lists the entries of PackingMetrics in their order");

}    // namespace packing_output
}    // namespace isopack

#endif
