// SPDX-License-Identifier: GPL-2.0-only
// Unit tests of structure_factor.h: the CIC + FFT estimate against the direct sum over points,
// an FCC lattice's Bragg peaks, an ideal gas, and exact single-point results.
#include "structure_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

using namespace isopack;

namespace {

using Points = std::vector<std::array<double, 3>>;

CicGrid fill_grid(int m, const Points &x, const std::array<double, 3> &length)
{
  CicGrid grid(m);
  for (const auto &p : x) grid.add_point({p[0] / length[0], p[1] / length[1], p[2] / length[2]});
  return grid;
}

Points random_points(int n, const std::array<double, 3> &length, unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points x(n);
  for (auto &p : x)
    for (int a = 0; a < 3; ++a) p[a] = u(random) * length[a];
  return x;
}

// FCC lattice of cells x cells x cells cubic cells of side lattice, shifted by offset.
Points fcc(int cells, double lattice, std::array<double, 3> offset)
{
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  Points x;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto &b : basis)
          x.push_back({(i + b[0]) * lattice + offset[0], (j + b[1]) * lattice + offset[1],
                       (k + b[2]) * lattice + offset[2]});
  return x;
}

}    // namespace

TEST(StructureFactor, CicConservesMass)
{
  const std::array<double, 3> length = {1.0, 1.3, 0.8};
  const auto grid = fill_grid(8, random_points(50, length, 1), length);
  EXPECT_NEAR(std::accumulate(grid.density.begin(), grid.density.end(), 0.0), 50.0, 1e-12);
  EXPECT_DOUBLE_EQ(grid.points, 50.0);
}

TEST(StructureFactor, SinglePointIsExactlyOne)
{
  // One point: |rho_g|^2 is its own self term at every mode, so S = 1 exactly.
  const std::array<double, 3> length = {2.0, 2.0, 2.0};
  const auto grid = fill_grid(16, {{0.37, 1.21, 1.9}}, length);
  for (const auto &row : gridded_structure_factor(grid, length, nyquist_wavenumber(16, length), 10))
    if (row[2] > 0) {
      EXPECT_NEAR(row[1], 1.0, 1e-10);
    }
}

TEST(StructureFactor, MatchesDirectSumAtSmallK)
{
  // Random points with some order: a jittered simple cubic lattice, so S is far from 1 and from 0.
  const std::array<double, 3> length = {6.0, 6.0, 6.0};
  Points x;
  std::mt19937 random(3);
  std::normal_distribution<double> jitter(0.0, 0.15);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) x.push_back({i + 0.5 + jitter(random), j + 0.5 + jitter(random), k + 0.5 + jitter(random)});
  const int m = 64;
  const double kmax = 0.25 * nyquist_wavenumber(m, length);    // k H <= pi/4
  const int nbins = 8;
  const auto gridded = gridded_structure_factor(fill_grid(m, x, length), length, kmax, nbins);
  const auto direct = direct_structure_factor(x, length, kmax, nbins);
  for (int b = 0; b < nbins; ++b) {
    ASSERT_EQ(gridded[b][2], direct[b][2]) << "bin " << b;
    if (direct[b][2] == 0) continue;
    EXPECT_NEAR(gridded[b][0], direct[b][0], 1e-12);
    EXPECT_NEAR(gridded[b][1], direct[b][1], 0.01 * direct[b][1] + 2e-3) << "bin " << b;
  }
}

TEST(StructureFactor, FccBraggPeaks)
{
  // 3 x 3 x 3 cells, n = 108; modes k = 2 pi m / L with L = 3 a_lat. Reciprocal lattice vectors
  // of FCC: 2 pi/a_lat (h, k, l) with h, k, l all even or all odd, where S = n; S = 0 elsewhere.
  const int cells = 3;
  const double lattice = 1.0;
  const std::array<double, 3> length = {cells * lattice, cells * lattice, cells * lattice};
  const auto x = fcc(cells, lattice, {0.113, 0.271, 0.049});
  const int m = 64;
  const double k111 = 2.0 * M_PI * std::sqrt(3.0) / lattice, k200 = 4.0 * M_PI / lattice;
  const double kmax = 1.1 * k200;
  const int nbins = 60;
  const auto direct = direct_structure_factor(x, length, kmax, nbins);
  const auto gridded = gridded_structure_factor(fill_grid(m, x, length), length, kmax, nbins);
  const double n = static_cast<double>(x.size());
  for (int b = 0; b < nbins; ++b) {
    if (direct[b][2] == 0) continue;
    const double k = direct[b][0];
    const bool holds_peak = b == static_cast<int>(k111 / kmax * nbins) || b == static_cast<int>(k200 / kmax * nbins);
    if (holds_peak) {
      EXPECT_GT(direct[b][1], 0.05 * n) << "k = " << k;
    } else {
      EXPECT_NEAR(direct[b][1], 0.0, 1e-9) << "k = " << k;
    }
    EXPECT_NEAR(gridded[b][1], direct[b][1], 0.03 * direct[b][1] + 0.05) << "k = " << k;
  }
  // The 8 modes (+-1, +-1, +-1) 2 pi / a_lat carry S = n each.
  const int peak_bin = static_cast<int>(k111 / kmax * nbins);
  double bragg_modes = 0.0;
  for (int mx = -6; mx <= 6; ++mx)
    for (int my = -6; my <= 6; ++my)
      for (int mz = -6; mz <= 6; ++mz) {
        const double k = 2.0 * M_PI * std::sqrt(mx * mx + my * my + mz * mz) / length[0];
        if (static_cast<int>(k / kmax * nbins) == peak_bin && k > 0 && mx % 3 == 0 && my % 3 == 0 && mz % 3 == 0 &&
            ((mx / 3 + my / 3) % 2 == 0) && ((my / 3 + mz / 3) % 2 == 0))
          bragg_modes += 1.0;
      }
  EXPECT_EQ(bragg_modes, 8.0);
  EXPECT_NEAR(direct[peak_bin][1] * direct[peak_bin][2], bragg_modes * n, 1e-6 * n);
}

TEST(StructureFactor, IdealGasIsOne)
{
  const std::array<double, 3> length = {10.0, 10.0, 10.0};
  const int n = 4000, m = 32;
  const auto grid = fill_grid(m, random_points(n, length, 11), length);
  const double kmax = nyquist_wavenumber(m, length);
  const auto rows = gridded_structure_factor(grid, length, kmax, 8);
  for (const auto &row : rows) {
    ASSERT_GT(row[2], 10.0);
    // each mode's S is exponentially distributed with mean 1: the bin mean has sd 1/sqrt(modes)
    EXPECT_NEAR(row[1], 1.0, 5.0 / std::sqrt(row[2])) << "k = " << row[0];
  }
}

TEST(StructureFactor, RejectsKmaxBeyondNyquist)
{
  const std::array<double, 3> length = {1.0, 1.0, 2.0};
  const auto grid = fill_grid(8, {{0.1, 0.2, 0.3}}, length);
  EXPECT_THROW(gridded_structure_factor(grid, length, 1.01 * M_PI * 8 / 2.0, 4), std::invalid_argument);
}

TEST(StructureFactor, ModeNumbers)
{
  EXPECT_EQ(mode_number(0, 8), 0);
  EXPECT_EQ(mode_number(3, 8), 3);
  EXPECT_EQ(mode_number(4, 8), nyquist_mode);
  EXPECT_EQ(mode_number(5, 8), -3);
}
