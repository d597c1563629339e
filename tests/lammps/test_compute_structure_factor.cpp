// SPDX-License-Identifier: GPL-2.0-only
// compute structure/factor inside LAMMPS: against the direct sum over the gathered particles
// (any rank count), the Bragg peaks of an FCC crystal, and S = 1 for an ideal gas.
#include "lammps_session.h"

#include "compute.h"
#include "modify.h"

#include "structure_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using isopack_test::LammpsSession;
using isopack_test::num;

namespace {

// Point particles in a periodic cube; no pair style is needed by the compute itself.
void cube(LammpsSession &s, double length)
{
  s.commands("units si\natom_style atomic\nboundary p p p\nregion box block 0 " + num(length) + " 0 " + num(length) +
             " 0 " + num(length) + " units box\ncreate_box 1 box\nmass 1 1.0\n");
}

std::vector<std::array<double, 3>> table(LammpsSession &s, const std::string &id)
{
  auto *compute = s.lmp->modify->get_compute_by_id(id);
  compute->compute_array();
  std::vector<std::array<double, 3>> rows(compute->size_array_rows);
  for (int b = 0; b < compute->size_array_rows; ++b)
    rows[b] = {compute->array[b][0], compute->array[b][1], compute->array[b][2]};
  return rows;
}

std::vector<std::array<double, 3>> positions(LammpsSession &s)
{
  std::vector<std::array<double, 3>> out;
  for (const auto &entry : s.gather_vec3("x")) out.push_back(entry.second);
  return out;
}

}    // namespace

TEST(ComputeStructureFactor, FccBraggPeaksAndDirectSum)
{
  LammpsSession s;
  const double lattice = 1.4e-3;
  s.commands("units si\natom_style atomic\nboundary p p p\nlattice fcc " + num(lattice) +
             " origin 0.11 0.27 0.05\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\n"
             "mass 1 1.0\n");
  const double k111 = 2.0 * M_PI * std::sqrt(3.0) / lattice;
  const double kmax = 1.1 * 4.0 * M_PI / lattice;    // beyond (200)
  s.command("compute sf all structure/factor grid 64 kmax " + num(kmax) + " bins 60");
  const auto rows = table(s, "sf");
  ASSERT_EQ(rows.size(), 60u);
  const double length = 3.0 * lattice;
  const auto direct = isopack::direct_structure_factor(positions(s), {length, length, length}, kmax, 60);
  const int peak = static_cast<int>(k111 / kmax * 60);
  // 8 modes (+-1 +-1 +-1) 2 pi / a_lat with S = n = 108 in the (111) bin
  EXPECT_NEAR(direct[peak][1] * direct[peak][2], 8.0 * 108.0, 1e-6);
  EXPECT_NEAR(rows[peak][1] * rows[peak][2], 8.0 * 108.0, 0.03 * 8.0 * 108.0);
  for (int b = 0; b < 60; ++b) {
    EXPECT_EQ(rows[b][2], direct[b][2]) << "bin " << b;
    EXPECT_NEAR(rows[b][1], direct[b][1], 0.03 * direct[b][1] + 0.05) << "bin " << b;
  }
}

TEST(ComputeStructureFactor, DisorderedPointsMatchDirectSumAtSmallK)
{
  LammpsSession s;
  const double length = 1e-2;
  cube(s, length);
  s.commands("lattice sc " + num(length / 6.0) + "\ncreate_atoms 1 box\n"
             "displace_atoms all random " + num(0.15 * length / 6.0) + " " + num(0.15 * length / 6.0) + " " +
             num(0.15 * length / 6.0) + " 4321 units box\n");
  const double kmax = 0.25 * M_PI * 64 / length;
  s.command("compute sf all structure/factor grid 64 kmax " + num(kmax) + " bins 8");
  const auto rows = table(s, "sf");
  const auto direct = isopack::direct_structure_factor(positions(s), {length, length, length}, kmax, 8);
  for (int b = 0; b < 8; ++b) {
    ASSERT_EQ(rows[b][2], direct[b][2]);
    if (direct[b][2] == 0) continue;
    EXPECT_NEAR(rows[b][0], direct[b][0], 1e-9 * direct[b][0]);
    EXPECT_NEAR(rows[b][1], direct[b][1], 0.01 * direct[b][1] + 2e-3) << "bin " << b;
  }
}

TEST(ComputeStructureFactor, IdealGasIsOne)
{
  LammpsSession s;
  const double length = 1e-2;
  cube(s, length);
  s.command("create_atoms 1 random 3000 8765 NULL");
  const double kmax = M_PI * 32 / length;
  s.command("compute sf all structure/factor grid 32 kmax " + num(kmax) + " bins 8");
  for (const auto &row : table(s, "sf")) {
    ASSERT_GT(row[2], 10.0);
    EXPECT_NEAR(row[1], 1.0, 5.0 / std::sqrt(row[2])) << "k = " << row[0];
  }
}

TEST(ComputeStructureFactor, UsableFromThermoAndDefaultBins)
{
  LammpsSession s;
  const double length = 1e-2;
  cube(s, length);
  s.commands("create_atoms 1 random 500 1234 NULL\npair_style zero 1e-3\npair_coeff * *\n"
             "compute sf all structure/factor grid 16 kmax " + num(M_PI * 16 / length) + "\n"
             "thermo_style custom step c_sf[2][2] c_sf[2][3]\nrun 0 post no");
  // default bins: as wide as 2 pi / L, so 8 bins up to the Nyquist wavenumber pi 16 / L
  EXPECT_EQ(s.lmp->modify->get_compute_by_id("sf")->size_array_rows, 8);
  EXPECT_GT(s.equal("c_sf[2][3]"), 0.0);
  EXPECT_GT(s.equal("c_sf[2][2]"), 0.0);
}

TEST(ComputeStructureFactor, ErrorsNameTheProblem)
{
  LammpsSession s;
  cube(s, 1.0);
  EXPECT_NE(s.error_of("compute sf all structure/factor kmax 3").find("needs both grid M and kmax K"),
            std::string::npos);
  EXPECT_NE(s.error_of("compute sf all structure/factor grid 1 kmax 3").find("grid M must be an integer from 2"),
            std::string::npos);
  EXPECT_NE(s.error_of("compute sf all structure/factor grid 16 kmax -1").find("kmax must be a wavenumber > 0"),
            std::string::npos);
  EXPECT_NE(s.error_of("compute sf all structure/factor grid 16 kmax 60").find("exceeds the Nyquist wavenumber"),
            std::string::npos);
  EXPECT_NE(s.error_of("compute sf all structure/factor grid 16 kmax 30 bins 0").find("bins B must be"),
            std::string::npos);
  EXPECT_NE(s.error_of("compute sf all structure/factor grid 16 kmax 30 width 2").find("unknown keyword width"),
            std::string::npos);
}
