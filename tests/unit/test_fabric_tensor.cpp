// SPDX-License-Identifier: GPL-2.0-only
// Unit tests of fabric_tensor.h: direction sets whose fabric is known analytically (isotropic ones,
// the neighbours of simple cubic and FCC crystals, a single axis), the strong/weak split on a
// hand-made set, and the additivity that the parallel compute relies on.
#include "fabric_tensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace isopack;
using namespace isopack::fabric_output;

namespace {

using Direction = std::array<double, 3>;

Direction unit(double x, double y, double z)
{
  const double norm = std::sqrt(x * x + y * y + z * z);
  return {x / norm, y / norm, z / norm};
}

// Every sign combination of (a, b, c) under the cyclic permutations, without repeats of zeros.
std::vector<Direction> signed_cyclic(double a, double b, double c)
{
  std::vector<Direction> out;
  const double v[3] = {a, b, c};
  for (int shift = 0; shift < 3; ++shift)
    for (int signs = 0; signs < 8; ++signs) {
      double d[3];
      bool repeat = false;
      for (int k = 0; k < 3; ++k) {
        const double s = (signs >> k & 1) ? -1.0 : 1.0;
        d[k] = s * v[(k + shift) % 3];
        repeat |= (signs >> k & 1) && v[(k + shift) % 3] == 0.0;
      }
      if (!repeat) out.push_back(unit(d[0], d[1], d[2]));
    }
  return out;
}

FabricVector equal_forces(const std::vector<Direction> &directions)
{
  return measure_fabric(directions, std::vector<double>(directions.size(), 1.0));
}

void expect_tensor(const FabricVector &v, int first, const Voigt &expected, double tolerance, const char *label)
{
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(v.value[first - 1 + k], expected[k], tolerance) << label << ", component " << k;
}

const Voigt THIRD = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.0, 0.0, 0.0};

}    // namespace

TEST(FabricTensor, SimpleCubicNeighboursAreIsotropic)
{
  const auto sc = signed_cyclic(1.0, 0.0, 0.0);
  ASSERT_EQ(sc.size(), 6u);
  const auto v = equal_forces(sc);
  expect_tensor(v, XX, THIRD, 1e-15, "sc");
  EXPECT_NEAR(v[ANISOTROPY], 0.0, 1e-15);
  EXPECT_EQ(v[CONTACTS], 6.0);
}

TEST(FabricTensor, FccNeighboursAreIsotropic)
{
  const auto fcc = signed_cyclic(1.0, 1.0, 0.0);
  ASSERT_EQ(fcc.size(), 12u);
  const auto v = equal_forces(fcc);
  expect_tensor(v, XX, THIRD, 1e-15, "fcc");
  EXPECT_NEAR(v[ANISOTROPY], 0.0, 1e-15);
}

TEST(FabricTensor, IsotropicSetsGiveAThirdOfIdentity)
{
  // the icosahedron's 12 vertices (0, +-1, +-phi): a spherical 2-design, so exactly I/3
  const auto icosahedron = signed_cyclic(0.0, 1.0, 0.5 * (1.0 + std::sqrt(5.0)));
  ASSERT_EQ(icosahedron.size(), 12u);
  const auto exact = equal_forces(icosahedron);
  expect_tensor(exact, XX, THIRD, 1e-15, "icosahedron");
  EXPECT_NEAR(exact[ANISOTROPY], 0.0, 1e-14);
  // uniform random directions: I/3 to the statistical error 1/sqrt(count)
  std::mt19937 random(5);
  std::normal_distribution<double> gauss;
  std::vector<Direction> directions;
  std::vector<double> forces;
  std::uniform_real_distribution<double> force(0.0, 2.0);
  for (int k = 0; k < 40000; ++k) {
    directions.push_back(unit(gauss(random), gauss(random), gauss(random)));
    forces.push_back(force(random));
  }
  const auto v = measure_fabric(directions, forces);
  for (int first : {XX, STRONG_XX, WEAK_XX}) expect_tensor(v, first, THIRD, 0.02, "random");
  EXPECT_LT(v[ANISOTROPY], 0.02);
  EXPECT_NEAR(v[STRONG_CONTACTS] / v[CONTACTS], 0.5, 0.02);    // N uniform: half above the mean
}

TEST(FabricTensor, ContactsAlongOneAxisGiveAnisotropyOne)
{
  const auto v = equal_forces({unit(0, 0, 1), unit(0, 0, -1), unit(0, 0, 1)});
  expect_tensor(v, XX, {0.0, 0.0, 1.0, 0.0, 0.0, 0.0}, 0.0, "z only");
  EXPECT_DOUBLE_EQ(v[ANISOTROPY], 1.0);
}

TEST(FabricTensor, AxisymmetricAnisotropyIsTheDifferenceOfEigenvalues)
{
  // x, y, z, z: diag(1/4, 1/4, 1/2), a = |f - l| = 1/4
  const auto v = equal_forces({unit(1, 0, 0), unit(0, 1, 0), unit(0, 0, 1), unit(0, 0, -1)});
  expect_tensor(v, XX, {0.25, 0.25, 0.5, 0.0, 0.0, 0.0}, 1e-16, "x y z z");
  EXPECT_NEAR(v[ANISOTROPY], 0.25, 1e-15);
  // the anisotropy is the same for the set rotated: here 45 degrees about z, and off-diagonals appear
  const auto turned = equal_forces({unit(1, 1, 0), unit(-1, 1, 0), unit(0, 0, 1), unit(0, 0, -1)});
  EXPECT_NEAR(turned[XX], 0.25, 1e-15);
  EXPECT_NEAR(turned[XY], 0.0, 1e-15);
  EXPECT_NEAR(turned[ANISOTROPY], v[ANISOTROPY], 1e-15);
  const auto tilted = equal_forces({unit(1, 0, 1), unit(0, 1, 0), unit(-1, 0, 1), unit(1, 0, 1)});
  EXPECT_GT(std::fabs(tilted[XZ]), 0.1);
  const double trace = tilted[XX] + tilted[YY] + tilted[ZZ];
  EXPECT_NEAR(trace, 1.0, 1e-15);
  EXPECT_NEAR(tilted[XZ], 0.125, 1e-15);    // (1/2 - 1/2 + 1/2 + 0) / 4
}

TEST(FabricTensor, StrongAndWeakSplitAboutTheMeanForce)
{
  // N = 5, 4 along z; 1, 3 along x; 2 along y: <N> = 3, and N = 3 is weak (N <= <N>)
  const auto v = measure_fabric({unit(0, 0, 1), unit(0, 0, -1), unit(1, 0, 0), unit(-1, 0, 0), unit(0, 1, 0)},
                                {5.0, 4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(v[CONTACTS], 5.0);
  EXPECT_EQ(v[STRONG_CONTACTS], 2.0);
  expect_tensor(v, XX, {0.4, 0.2, 0.4, 0.0, 0.0, 0.0}, 1e-16, "all");
  EXPECT_NEAR(v[ANISOTROPY], 0.2, 1e-15);    // axisymmetric about y
  expect_tensor(v, STRONG_XX, {0.0, 0.0, 1.0, 0.0, 0.0, 0.0}, 0.0, "strong");
  EXPECT_DOUBLE_EQ(v[STRONG_ANISOTROPY], 1.0);
  expect_tensor(v, WEAK_XX, {2.0 / 3.0, 1.0 / 3.0, 0.0, 0.0, 0.0, 0.0}, 1e-16, "weak");
  EXPECT_NEAR(v[WEAK_ANISOTROPY], std::sqrt(1.0 / 3.0), 1e-15);    // deviator (1/3, 0, -1/3)
}

TEST(FabricTensor, EqualForcesAreAllWeakAndEmptyClassesAreZero)
{
  const auto v = equal_forces({unit(1, 0, 0), unit(0, 1, 0)});
  EXPECT_EQ(v[STRONG_CONTACTS], 0.0);
  for (int k = STRONG_XX; k <= STRONG_ANISOTROPY; ++k) EXPECT_EQ(v.value[k - 1], 0.0) << k;
  for (int k = XX; k <= ANISOTROPY; ++k) EXPECT_EQ(v.value[k - 1 + 2 * BLOCK], v.value[k - 1]) << k;
  const auto none = measure_fabric({}, {});
  for (double x : none.value) EXPECT_EQ(x, 0.0);
}

// What the compute does over ranks: each rank sums its own contacts, the sums are added, then
// normalised. Splitting a set anyhow gives the fabric of the whole set.
TEST(FabricTensor, SumsOfPartsAreTheSumOfTheWhole)
{
  std::mt19937 random(11);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> force(0.1, 3.0);
  std::vector<Direction> directions;
  std::vector<double> forces;
  for (int k = 0; k < 101; ++k) {
    directions.push_back(unit(gauss(random), gauss(random), 2.0 * gauss(random)));
    forces.push_back(force(random));
  }
  const auto whole = measure_fabric(directions, forces);
  MeanForce mean[2];
  for (size_t k = 0; k < forces.size(); ++k) mean[k % 3 == 0].add(forces[k]);
  for (int k = 0; k < MeanForce::size; ++k) mean[0].value[k] += mean[1].value[k];
  FabricSums part[2];
  for (size_t k = 0; k < forces.size(); ++k) part[k % 3 == 0].add(directions[k].data(), forces[k], mean[0].mean());
  for (int k = 0; k < FabricSums::size; ++k) part[0].value[k] += part[1].value[k];
  const auto summed = fabric_vector(part[0]);
  for (int k = 0; k < COUNT; ++k) EXPECT_NEAR(summed.value[k], whole.value[k], 1e-14) << NAMES[k].name;
  EXPECT_GT(whole[ZZ], 0.5) << "the set leans towards z";
  EXPECT_GT(whole[ANISOTROPY], 0.2);
}

TEST(FabricTensor, NamesTableFollowsTheIndices)
{
  for (int k = 0; k < COUNT; ++k) EXPECT_EQ(NAMES[k].index, k + 1) << NAMES[k].name;
  EXPECT_STREQ(NAMES[STRONG_ANISOTROPY - 1].name, "strong_anisotropy");
  EXPECT_STREQ(NAMES[COUNT - 1].name, "strong_contacts");
}
