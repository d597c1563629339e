// SPDX-License-Identifier: GPL-2.0-only
// The equilibrium test of paper II section III A (equilibrium_test.h): each criterion alone decides,
// with the paper's units P a^2 and P a^3, and the rattler-spin release rule.
#include "equilibrium_test.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace isopack;

namespace {

constexpr double PRESSURE = 1e4, DIAMETER = 1e-3;
const double FORCE_UNIT = PRESSURE * DIAMETER * DIAMETER;
const double ENERGY_UNIT = FORCE_UNIT * DIAMETER;

// A state that passes every criterion by a factor 10.
PackingMeasurement at_rest()
{
  PackingMeasurement m;
  m.max_force = 1e-5 * FORCE_UNIT;
  m.max_moment = 1e-5 * ENERGY_UNIT;
  for (int k = 0; k < 3; k++) {
    m.target[k] = PRESSURE;
    m.stress[k] = PRESSURE * (1.0 + 1e-5);
  }
  m.kinetic_energy_per_grain = 1e-8 * ENERGY_UNIT;
  m.diameter = DIAMETER;
  return m;
}

}    // namespace

TEST(EquilibriumTest, StateAtRestPasses)
{
  const auto report = assess_equilibrium(at_rest(), EquilibriumTolerances{});
  EXPECT_TRUE(report.equilibrium());
  EXPECT_NEAR(report.force_ratio, 1e-5, 1e-15);
  EXPECT_NEAR(report.moment_ratio, 1e-5, 1e-15);
  EXPECT_NEAR(report.stress_error, 1e-5, 1e-12);
  EXPECT_NEAR(report.energy_ratio, 1e-8, 1e-18);
}

TEST(EquilibriumTest, EachCriterionAloneKeepsTheStateOutOfEquilibrium)
{
  const EquilibriumTolerances tol;
  auto force = at_rest();
  force.max_force = 2e-4 * FORCE_UNIT;
  auto moment = at_rest();
  moment.max_moment = 2e-4 * ENERGY_UNIT;    // a moment of eps_F a is the limit, not eps_F
  auto stress = at_rest();
  stress.stress[1] = PRESSURE * (1.0 - 2e-4);
  auto energy = at_rest();
  energy.kinetic_energy_per_grain = 2e-7 * ENERGY_UNIT;

  const auto f = assess_equilibrium(force, tol), m = assess_equilibrium(moment, tol),
             s = assess_equilibrium(stress, tol), e = assess_equilibrium(energy, tol);
  EXPECT_FALSE(f.force_ok);
  EXPECT_TRUE(f.moment_ok && f.stress_ok && f.energy_ok);
  EXPECT_FALSE(m.moment_ok);
  EXPECT_TRUE(m.force_ok && m.stress_ok && m.energy_ok);
  EXPECT_FALSE(s.stress_ok);
  EXPECT_TRUE(s.force_ok && s.moment_ok && s.energy_ok);
  EXPECT_FALSE(e.energy_ok);
  EXPECT_TRUE(e.force_ok && e.moment_ok && e.stress_ok);
  for (const auto &r : {f, m, s, e}) EXPECT_FALSE(r.equilibrium());
}

TEST(EquilibriumTest, NanIsNeverEquilibrium)
{
  const double nan = std::nan("");
  auto stress = at_rest();
  stress.stress[0] = nan;    // std::max(0, NaN) is 0: a NaN stress passed for a stress error of 0
  auto force = at_rest();
  force.max_force = nan;
  auto energy = at_rest();
  energy.kinetic_energy_per_grain = nan;
  for (const auto &m : {stress, force, energy}) EXPECT_FALSE(assess_equilibrium(m, EquilibriumTolerances{}).equilibrium());
  EXPECT_TRUE(std::isnan(assess_equilibrium(stress, EquilibriumTolerances{}).stress_error));
  EXPECT_TRUE(std::isnan(max_or_nan(0.0, nan)) && std::isnan(max_or_nan(nan, 0.0)));
  EXPECT_EQ(max_or_nan(1.0, 2.0), 2.0);
}

TEST(EquilibriumTest, MomentLimitScalesWithDiameter)
{
  auto m = at_rest();
  m.max_moment = 5e-5 * FORCE_UNIT;    // below eps_F as a number, but in units of P a^3 it is 0.05
  EXPECT_FALSE(assess_equilibrium(m, EquilibriumTolerances{}).moment_ok);
}

TEST(EquilibriumTest, AnisotropicTargetsUseEachAxisOwnStress)
{
  auto m = at_rest();
  const double targets[3] = {1e4, 2e4, 4e4};
  for (int k = 0; k < 3; k++) m.target[k] = m.stress[k] = targets[k];
  m.stress[2] = targets[2] * (1.0 + 5e-5);
  auto report = assess_equilibrium(m, EquilibriumTolerances{});
  EXPECT_NEAR(report.stress_error, 5e-5, 1e-12);
  EXPECT_TRUE(report.stress_ok);
  // force and energy units use the mean target P = 7/3 1e4
  m.max_force = 1.5e-4 * FORCE_UNIT;    // 1.5e-4 / (7/3) = 6.4e-5 in units of P a^2
  report = assess_equilibrium(m, EquilibriumTolerances{});
  EXPECT_NEAR(report.force_ratio, 1.5e-4 * 3.0 / 7.0, 1e-15);
  EXPECT_TRUE(report.force_ok);
}

TEST(EquilibriumTest, TolerancesAreParameters)
{
  EquilibriumTolerances loose;
  loose.force = 1e-3;
  loose.stress = 1e-3;
  loose.energy = 1e-6;
  auto m = at_rest();
  m.max_force = 5e-4 * FORCE_UNIT;
  m.max_moment = 5e-4 * ENERGY_UNIT;
  m.stress[0] = PRESSURE * (1 + 5e-4);
  m.kinetic_energy_per_grain = 5e-7 * ENERGY_UNIT;
  EXPECT_FALSE(assess_equilibrium(m, EquilibriumTolerances{}).equilibrium());
  EXPECT_TRUE(assess_equilibrium(m, loose).equilibrium());
}

TEST(EquilibriumTest, FreeSpinIsReleasedOnlyWhenItIsTheLastObstacle)
{
  const EquilibriumTolerances tol;
  auto spinning = at_rest();
  spinning.kinetic_energy_per_grain = 4e-6 * ENERGY_UNIT;    // free spin (doc/model.md section 5): rattler spin
  const auto report = assess_equilibrium(spinning, tol);
  ASSERT_FALSE(report.energy_ok);
  EXPECT_TRUE(release_free_spin(report, 5e-8, tol));
  // not when the translational energy is still too high
  EXPECT_FALSE(release_free_spin(report, 2e-7, tol));
  // not while forces are out of balance
  auto moving = spinning;
  moving.max_force = 1e-3 * FORCE_UNIT;
  EXPECT_FALSE(release_free_spin(assess_equilibrium(moving, tol), 5e-8, tol));
  // not when nothing is needed
  EXPECT_FALSE(release_free_spin(assess_equilibrium(at_rest(), tol), 5e-9, tol));
}

// Mixed control: an axis whose strain is imposed has no target, and its stress never fails the
// test; with no controlled axis the unit of the other criteria is the reference pressure.
TEST(EquilibriumTest, OnlyStressControlledAxesAreTested)
{
  auto m = at_rest();
  m.controlled[2] = false;
  m.target[2] = 0.0;                   // no target: a division by it would give inf or NaN
  m.stress[2] = 3.0 * PRESSURE;        // far from the others, and not tested
  const auto report = assess_equilibrium(m, EquilibriumTolerances{});
  EXPECT_TRUE(report.stress_ok);
  EXPECT_NEAR(report.stress_error, 1e-5, 1e-12);
  m.stress[0] = PRESSURE * (1.0 + 2e-4);    // a controlled axis out of tolerance still fails
  EXPECT_FALSE(assess_equilibrium(m, EquilibriumTolerances{}).stress_ok);

  auto none = at_rest();
  for (int k = 0; k < 3; k++) none.controlled[k] = false;
  none.reference_pressure = 10.0 * PRESSURE;    // the force unit grows tenfold
  none.max_force = 5e-4 * PRESSURE * DIAMETER * DIAMETER;
  const auto unreferenced = assess_equilibrium(none, EquilibriumTolerances{});
  EXPECT_EQ(unreferenced.stress_error, 0.0);
  EXPECT_NEAR(unreferenced.force_ratio, 5e-5, 1e-15);
  EXPECT_TRUE(unreferenced.force_ok);
  EXPECT_DOUBLE_EQ(mean_target(none), 10.0 * PRESSURE);
}
