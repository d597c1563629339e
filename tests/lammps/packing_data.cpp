// SPDX-License-Identifier: GPL-2.0-only
#include "packing_data.h"

#include <cmath>
#include <cstdio>
#include <mpi.h>
#include <stdexcept>

namespace isopack_test {

namespace {

// Deterministic pseudo-random number in [-1, 1] from an integer, independent of any RNG state.
double noise(long n, int channel)
{
  return std::sin(12.9898 * n + 78.233 * channel + 0.5 * n * channel) * 0.999;
}

}    // namespace

void write_packing_data(const std::string &path, const PackingSpec &spec)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    const double spacing = std::sqrt(2.0) * spec.diameter * (1.0 - spec.overlap);    // FCC constant
    const double length = spec.cells * spacing;
    const int natoms = 4 * spec.cells * spec.cells * spec.cells;
    FILE *out = std::fopen(path.c_str(), "w");
    if (!out) throw std::runtime_error("cannot write " + path);
    std::fprintf(out, "IsoPack test packing\n\n%d atoms\n1 atom types\n\n", natoms);
    for (const char *axis : {"x", "y", "z"}) std::fprintf(out, "0 %.17g %slo %shi\n", length, axis, axis);
    std::fprintf(out, "\nAtoms # sphere\n\n");
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    long id = 0;
    for (int a = 0; a < spec.cells; ++a)
      for (int b = 0; b < spec.cells; ++b)
        for (int c = 0; c < spec.cells; ++c)
          for (const auto &site : basis) {
            ++id;
            const double diameter = spec.diameter * (1.0 + spec.polydispersity * noise(id, 7));
            double position[3] = {(a + site[0] + 0.25) * spacing, (b + site[1] + 0.25) * spacing,
                                  (c + site[2] + 0.25) * spacing};
            for (int k = 0; k < 3; ++k) position[k] += spec.jitter * spec.diameter * noise(id, k);
            std::fprintf(out, "%ld 1 %.17g %.17g %.17g %.17g %.17g\n", id, diameter, spec.density, position[0],
                         position[1], position[2]);
          }
    std::fprintf(out, "\nVelocities\n\n");
    for (long n = 1; n <= natoms; ++n)
      std::fprintf(out, "%ld %.17g %.17g %.17g %.17g %.17g %.17g\n", n, spec.speed * noise(n, 3),
                   spec.speed * noise(n, 4), spec.speed * noise(n, 5), spec.spin * noise(n, 8),
                   spec.spin * noise(n, 9), spec.spin * noise(n, 10));
    std::fclose(out);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

std::string packing_setup(const std::string &data_path, const std::string &newton)
{
  return "units si\n"
         "atom_style sphere\n"
         "atom_modify map array\n"
         "boundary p p p\n"
         "newton " + newton + "\n"
         "comm_modify vel yes\n"
         "read_data " + data_path + "\n"
         "neighbor 1e-5 bin\n"
         "neigh_modify delay 0 every 1 check yes\n"
         "timestep 2e-8\n";
}

}    // namespace isopack_test
