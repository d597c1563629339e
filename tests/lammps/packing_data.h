// SPDX-License-Identifier: GPL-2.0-only
// Small deterministic packings written as LAMMPS data files, so every rank count reads the same
// atoms with the same IDs (create_atoms numbers atoms by subdomain).
#ifndef ISOPACK_TEST_PACKING_DATA_H
#define ISOPACK_TEST_PACKING_DATA_H

#include <string>

namespace isopack_test {

struct PackingSpec {
  int cells = 3;                 // FCC cells per side: 4 cells^3 beads
  double diameter = 1e-3;        // m
  double density = 2500.0;       // kg/m^3
  double overlap = 1e-4;         // nearest-neighbour overlap, in diameters
  double jitter = 2e-5;          // position noise, in diameters (breaks the lattice's symmetry)
  double polydispersity = 0.0;   // relative spread of diameters
  double speed = 0.01;           // velocity scale, m/s
  double spin = 20.0;            // angular velocity scale, rad/s
};

// Writes the data file on rank 0 and waits for it on all ranks.
void write_packing_data(const std::string &path, const PackingSpec &spec);

// Standard header of the pair-style tests: units, atom style, comm and the data file.
std::string packing_setup(const std::string &data_path, const std::string &newton = "on");

}    // namespace isopack_test

#endif
