// SPDX-License-Identifier: GPL-2.0-only
// Frozen reference data in the shape of LAMMPS's force-style test harness (unittest/force-styles):
// a small YAML file of named quantities, written once from a run and compared against later, and
// the comparison with its tolerance. Only the subset of YAML this file writes is read back.
#ifndef ISOPACK_TEST_REFERENCE_FILE_H
#define ISOPACK_TEST_REFERENCE_FILE_H

#include "lammps_session.h"

#include <map>
#include <string>
#include <vector>

namespace isopack_test {

// One named quantity: a list of numbers (an energy, a stress, a box length) or, for per-atom
// quantities (forces, torques), one row of three per atom ID.
struct Quantity {
  std::string name;
  std::vector<double> values;
  std::map<long, Vec3> per_atom;
};

struct ReferenceData {
  std::string lammps_version;        // of the run that made it: information, never compared
  std::vector<Quantity> quantities;  // in the order they are written
  const Quantity *find(const std::string &name) const;
};

// Writes the file on rank 0 (the comment goes on top, a '#' line per line of it).
void write_reference(const std::string &path, const ReferenceData &data, const std::string &comment);
ReferenceData read_reference(const std::string &path);

// How far a measured number may be from its reference: relative to the larger of its own size and
// a fraction (floor) of the largest number of the same quantity, so that components that are
// nearly zero by cancellation are held to the round-off of the quantity's scale, not their own.
struct Tolerance {
  double relative;
  double floor;
};

struct Comparison {
  // one line per number out of tolerance (at most `limit` per quantity), naming the quantity, the
  // atom and component, both values and the difference; empty when everything agrees
  std::vector<std::string> failures;
  double worst = 0.0;    // the largest difference, in the units of Tolerance::relative
  std::string worst_at;  // the number it was found at
};
Comparison compare(const ReferenceData &reference, const ReferenceData &measured, const Tolerance &tolerance,
                   size_t limit = 5);

}    // namespace isopack_test

#endif
