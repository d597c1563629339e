// SPDX-License-Identifier: GPL-2.0-only
// Unit tests of packing_metrics.h against hand-computed values and the identities of paper II.
#include "contact_law.h"
#include "packing_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace isopack;

namespace {

using M = PackingMetrics;

ContactSample sample(double normal_force, double tangential = 0.0, bool sliding = false)
{
  // overlap and stiffness of a Hertz contact of unit diameter beads, E~ = 1, nu = 0.3
  const double youngs = 1.0 - 0.09, nu = 0.3;
  const double e_star = effective_modulus(youngs, nu, youngs, nu);
  const double g_star = effective_shear_modulus(youngs, nu, youngs, nu);
  const double r_star = 0.25;
  const double h = std::pow(normal_force / ((4.0 / 3.0) * e_star * std::sqrt(r_star)), 2.0 / 3.0);
  const double k_t = mindlin_stiffness(g_star, r_star, h);
  return {normal_force, tangential, h, k_t, 0.4 * normal_force * h + tangential * tangential / (2.0 * k_t), sliding};
}

struct Packing {
  std::vector<GrainSample> grains;
  std::vector<ContactSample> contacts;
  std::vector<std::array<int, 2>> pairs;
  std::vector<double> total_force, distance;
  void contact(int i, int j, const ContactSample &c, double d = 1.0)
  {
    contacts.push_back(c);
    pairs.push_back({i, j});
    total_force.push_back(c.normal_force);
    distance.push_back(d);
  }
  M measure(double volume, double threshold, std::vector<int> *per_grain = nullptr) const
  {
    return measure_packing(grains, contacts, pairs, total_force, distance, volume, threshold, per_grain);
  }
};

Packing unit_beads(int n)
{
  Packing p;
  p.grains.assign(n, GrainSample{0.5, 1.0, 0.0});
  return p;
}

}    // namespace

TEST(PackingMetrics, HandBuiltForcesGiveExactMoments)
{
  // 4 grains in a ring, normal forces 1, 2, 3, 6: <N> = 3.
  Packing p = unit_beads(4);
  p.contact(0, 1, sample(1.0, 0.1));
  p.contact(1, 2, sample(2.0, 0.5, true));
  p.contact(2, 3, sample(3.0, 0.9));
  p.contact(3, 0, sample(6.0, 1.2));
  const auto v = p.measure(10.0, 0.0).value;
  EXPECT_DOUBLE_EQ(v[M::carrying_contacts], 4.0);
  EXPECT_DOUBLE_EQ(v[M::coordination], 2.0);
  EXPECT_DOUBLE_EQ(v[M::backbone_coordination], 2.0);
  EXPECT_DOUBLE_EQ(v[M::rattler_fraction], 0.0);
  EXPECT_DOUBLE_EQ(v[M::mean_normal_force], 3.0);
  EXPECT_DOUBLE_EQ(v[M::z2], (1.0 + 4.0 + 9.0 + 36.0) / 4.0 / 9.0);
  const double mean53 = (1.0 + std::pow(2.0, 5.0 / 3) + std::pow(3.0, 5.0 / 3) + std::pow(6.0, 5.0 / 3)) / 4.0;
  EXPECT_NEAR(v[M::z53], mean53 / std::pow(3.0, 5.0 / 3), 1e-14);
  // M1: N = 6 only (N = 3 equals <N> and belongs to neither); M2: N = 1 and 2.
  EXPECT_DOUBLE_EQ(v[M::m1], 1.2 / 6.0);
  EXPECT_DOUBLE_EQ(v[M::m2], (0.1 / 1.0 + 0.5 / 2.0) / 2.0);
  EXPECT_DOUBLE_EQ(v[M::sliding_fraction], 0.25);
  const double alpha_t = (2.0 - 2.0 * 0.3) / (2.0 - 0.3);
  double tilde = 0.0;
  for (auto [n, t] : {std::pair{1.0, 0.1}, {2.0, 0.5}, {3.0, 0.9}, {6.0, 1.2}})
    tilde += std::pow(n, 5.0 / 3) * (1.0 + 5.0 * (t / n) * (t / n) / (6.0 * alpha_t));
  EXPECT_NEAR(v[M::z53_tilde], tilde / 4.0 / std::pow(3.0, 5.0 / 3), 1e-12);
  EXPECT_DOUBLE_EQ(v[M::solid_fraction], 4.0 * (M_PI / 6.0) / 10.0);
  EXPECT_DOUBLE_EQ(v[M::grains], 4.0);
}

TEST(PackingMetrics, StiffnessRatioIsAlphaT)
{
  const double nu = 0.3;
  EXPECT_NEAR(stiffness_ratio(sample(2.5)), (2.0 - 2.0 * nu) / (2.0 - nu), 1e-12);
}

TEST(PackingMetrics, ThresholdMakesRattlersAndKeepsEnergy)
{
  // grain 3 touches grain 0 with a force below the threshold: a rattler; its energy still counts.
  Packing p = unit_beads(4);
  p.contact(0, 1, sample(2.0));
  p.contact(1, 2, sample(2.0));
  p.contact(2, 0, sample(2.0));
  p.contact(3, 0, sample(1e-3));
  std::vector<int> per_grain;
  const auto v = p.measure(8.0, 1e-2, &per_grain).value;
  EXPECT_EQ(per_grain, (std::vector<int>{2, 2, 2, 0}));
  EXPECT_DOUBLE_EQ(v[M::carrying_contacts], 3.0);
  EXPECT_DOUBLE_EQ(v[M::rattler_fraction], 0.25);
  EXPECT_DOUBLE_EQ(v[M::rattlers], 1.0);
  EXPECT_DOUBLE_EQ(v[M::coordination], 1.5);
  EXPECT_DOUBLE_EQ(v[M::backbone_coordination], 2.0);
  EXPECT_NEAR(v[M::coordination], (1.0 - v[M::rattler_fraction]) * v[M::backbone_coordination], 1e-15);
  double energy = 0.0;
  for (const auto &c : p.contacts) energy += c.energy;
  EXPECT_DOUBLE_EQ(v[M::energy_per_grain], energy / 4.0);
  EXPECT_DOUBLE_EQ(v[M::reduced_energy], energy / 4.0);    // E~ = 1, a = 1
  EXPECT_DOUBLE_EQ(v[M::threshold], 1e-2);
}

TEST(PackingMetrics, EqualForcesGiveUnitMomentsAndNoMobilisation)
{
  Packing p = unit_beads(3);
  for (int k = 0; k < 3; ++k) p.contact(k, (k + 1) % 3, sample(5.0));
  const auto v = p.measure(4.0, 0.0).value;
  EXPECT_DOUBLE_EQ(v[M::z2], 1.0);
  EXPECT_NEAR(v[M::z53], 1.0, 1e-15);
  EXPECT_NEAR(v[M::z53_tilde], 1.0, 1e-15);
  EXPECT_EQ(v[M::m1], 0.0);
  EXPECT_EQ(v[M::m2], 0.0);
}

TEST(PackingMetrics, PressureIsVirialPlusKinetic)
{
  Packing p = unit_beads(2);
  p.grains[0].kinetic_virial = 0.3;
  p.grains[1].kinetic_virial = 0.6;
  p.contact(0, 1, sample(2.0), 0.99);
  p.total_force[0] = 2.5;    // N + N_v
  const auto v = p.measure(5.0, 0.0).value;
  EXPECT_DOUBLE_EQ(v[M::pressure], (2.5 * 0.99 + 0.9) / 15.0);
}

// With centre distances equal to a and no kinetic energy, eq. (7) is exact, so eq. (12) must
// reproduce w~ from the Hertz-Mindlin energies (paper II, "exact provided ... distances equal a").
TEST(PackingMetrics, ReducedEnergyMatchesEquation12WhenEq7IsExact)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> force(0.2, 3.0), mobilisation(0.0, 0.3);
  const int n = 40;
  Packing p = unit_beads(n);
  for (int k = 0; k < 130; ++k) {
    const double f = force(random);
    p.contact(k % n, (7 * k + 3) % n, sample(f, mobilisation(random) * f));
  }
  const auto v = p.measure(70.0, 0.0).value;
  EXPECT_NEAR(v[M::pressure] / v[M::pressure_eq7], 1.0, 1e-13);
  EXPECT_NEAR(v[M::eq12_energy] / v[M::reduced_energy], 1.0, 1e-12);
  // <h^3/2>/a^3/2 = 3 pi / (z Phi kappa^3/2)
  EXPECT_NEAR(v[M::overlap_32] * v[M::coordination] * v[M::solid_fraction] * std::pow(v[M::kappa], 1.5) /
                  (3.0 * M_PI),
              1.0, 1e-12);
}

TEST(PackingMetrics, DefaultThreshold)
{
  EXPECT_DOUBLE_EQ(default_force_threshold(1e4, 1e-3), 1e-4 * 1e4 * 1e-6);
  EXPECT_EQ(default_force_threshold(-1.0, 1e-3), 0.0);
}

TEST(PackingMetrics, EmptyGroupGivesZeros)
{
  const auto v = measure_packing({}, {}, {}, {}, {}, 1.0, 0.0).value;
  for (double x : v) EXPECT_EQ(x, 0.0);
}
