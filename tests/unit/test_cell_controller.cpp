// SPDX-License-Identifier: GPL-2.0-only
// The cell law of fix press/quasistatic (cell_controller.h) against closed forms: the stiffness
// estimate against finite differences of Hertz contact stresses, the rate cap, and the closed loop
// on an affine Hertz lattice (exponential decay, no overshoot, the same number of steps at any P).
#include "cell_controller.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <array>
#include <random>
#include <vector>

using namespace isopack;

namespace {

constexpr double YOUNGS = 70e9, POISSON = 0.3, DIAMETER = 1e-3, DENSITY = 2500.0;
const double PLANE_MODULUS = YOUNGS / (1.0 - POISSON * POISSON);
const double EFFECTIVE_MODULUS = PLANE_MODULUS / 2.0;    // E* of two equal glass beads
const double MASS = DENSITY * M_PI * DIAMETER * DIAMETER * DIAMETER / 6.0;

double hertz(double effective_radius, double overlap)
{
  return overlap > 0.0 ? 4.0 / 3.0 * EFFECTIVE_MODULUS * std::sqrt(effective_radius) * std::pow(overlap, 1.5) : 0.0;
}

// A periodic cell with a set of contacts given by branch vectors between equal or unequal beads.
struct Contact {
  double branch[3];    // r = x_i - x_j at zero strain
  double radius_sum, effective_radius;
};

// Contact stress sigma^c_alpha = (1/Omega) sum N d n_alpha^2 after an affine strain (extension positive).
void contact_stress(const std::vector<Contact> &contacts, double volume, const double strain[3], double stress[3])
{
  for (int k = 0; k < 3; k++) stress[k] = 0.0;
  double strained_volume = volume;
  for (int k = 0; k < 3; k++) strained_volume *= 1.0 + strain[k];
  for (const auto &c : contacts) {
    double r[3], d2 = 0.0;
    for (int k = 0; k < 3; k++) {
      r[k] = c.branch[k] * (1.0 + strain[k]);
      d2 += r[k] * r[k];
    }
    const double d = std::sqrt(d2);
    const double force = hertz(c.effective_radius, c.radius_sum - d);
    for (int k = 0; k < 3; k++) stress[k] += force * r[k] * r[k] / d / strained_volume;
  }
}

AffineStiffnessSums sums_of(const std::vector<Contact> &contacts)
{
  AffineStiffnessSums sums;
  for (const auto &c : contacts) {
    const double d = std::sqrt(c.branch[0] * c.branch[0] + c.branch[1] * c.branch[1] + c.branch[2] * c.branch[2]);
    const double n[3] = {c.branch[0] / d, c.branch[1] / d, c.branch[2] / d};
    sums.add_contact(c.radius_sum - d, d, n, c.effective_radius);
  }
  return sums;
}

std::vector<Contact> random_contacts(int count, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), size(0.8, 1.2), depth(1e-6, 1e-4);
  std::vector<Contact> contacts;
  while (static_cast<int>(contacts.size()) < count) {
    double n[3] = {uniform(gen), uniform(gen), uniform(gen)};
    const double norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (norm > 1.0 || norm < 0.1) continue;
    const double ri = 0.5e-3 * size(gen), rj = 0.5e-3 * size(gen);
    const double d = (ri + rj) * (1.0 - depth(gen));
    contacts.push_back({{d * n[0] / norm, d * n[1] / norm, d * n[2] / norm}, ri + rj, ri * rj / (ri + rj)});
  }
  return contacts;
}

// Simple cubic lattice of spacing s: one contact per axis per bead, sigma = N(a - s)/s^2.
double simple_cubic_stress(double spacing)
{
  return hertz(DIAMETER / 4.0, DIAMETER - spacing) / (spacing * spacing);
}

double simple_cubic_stiffness(double spacing)
{
  const double overlap = DIAMETER - spacing;
  return 2.0 * EFFECTIVE_MODULUS * std::sqrt(DIAMETER / 4.0 * overlap) / spacing;    // K_N s^2 / s^3
}

}    // namespace

TEST(CellController, StiffnessMatchesFiniteDifferenceOfHertzStress)
{
  const auto contacts = random_contacts(400, 7);
  const double volume = 2e-7;
  const double zero[3] = {0, 0, 0};
  double stress[3];
  contact_stress(contacts, volume, zero, stress);
  double stiffness[3];
  affine_stiffness(sums_of(contacts), stress[0] + stress[1] + stress[2], stiffness);

  // isotropic strain: the row sums of C = d sigma_alpha / d epsilon (normal-only, lever arms fixed)
  const double step = 1e-9;
  const double plus[3] = {step, step, step}, minus[3] = {-step, -step, -step};
  double stress_plus[3], stress_minus[3];
  contact_stress(contacts, volume, plus, stress_plus);
  contact_stress(contacts, volume, minus, stress_minus);
  for (int k = 0; k < 3; k++) {
    const double measured = -(stress_plus[k] - stress_minus[k]) / (2.0 * step);
    // the estimate neglects the change of lever arm and volume: terms of relative order h/a <= 1e-4
    EXPECT_NEAR(stiffness[k], measured, 5e-3 * measured) << "axis " << k;
  }
}

TEST(CellController, StiffnessOfSimpleCubicLatticeIsKnOverSpacing)
{
  const double spacing = DIAMETER * (1.0 - 5e-5);
  const std::vector<Contact> contacts = {{{spacing, 0, 0}, DIAMETER, DIAMETER / 4.0},
                                         {{0, spacing, 0}, DIAMETER, DIAMETER / 4.0},
                                         {{0, 0, spacing}, DIAMETER, DIAMETER / 4.0}};
  const double volume = spacing * spacing * spacing;
  const double zero[3] = {0, 0, 0};
  double stress[3], stiffness[3];
  contact_stress(contacts, volume, zero, stress);
  EXPECT_NEAR(stress[0], simple_cubic_stress(spacing), 1e-12 * stress[0]);
  affine_stiffness(sums_of(contacts), stress[0] + stress[1] + stress[2], stiffness);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(stiffness[k], simple_cubic_stiffness(spacing), 1e-9 * stiffness[k]);
}

TEST(CellController, NoContactOrTensionGivesZeroStiffness)
{
  double stiffness[3] = {1, 1, 1};
  affine_stiffness(AffineStiffnessSums{}, 1e4, stiffness);
  for (double b : stiffness) EXPECT_EQ(b, 0.0);
  const auto contacts = random_contacts(10, 3);
  affine_stiffness(sums_of(contacts), -5.0, stiffness);
  for (double b : stiffness) EXPECT_EQ(b, 0.0);
}

TEST(CellController, RateCapIsTheInertiaNumberBound)
{
  const double pressure = 1e4, dt = 1e-7;
  const double cap = strain_rate_cap(1e-3, pressure, DIAMETER, MASS);
  EXPECT_NEAR(cap, 1e-3 * std::sqrt(pressure * DIAMETER / MASS), 1e-15 * cap);
  EXPECT_NEAR(inertia_number(cap, pressure, DIAMETER, MASS), 1e-3, 1e-15);

  CellParameters params;
  params.imax = 1e-3;
  // a gas (no stiffness) far from its target approaches the cap from rest, never beyond it
  double compress = 0.0, extend = 0.0;
  for (int step = 0; step < 100000; step++) {
    compress = controlled_strain_rate(compress, 0.0, pressure, 0.0, pressure, DIAMETER, MASS, dt, params);
    extend = controlled_strain_rate(extend, 3 * pressure, pressure, 0.0, pressure, DIAMETER, MASS, dt, params);
    ASSERT_LE(std::fabs(compress), cap);
    ASSERT_LE(std::fabs(extend), cap);
  }
  EXPECT_NEAR(compress, -cap, 1e-9 * cap);
  EXPECT_NEAR(extend, cap, 1e-9 * cap);
  EXPECT_EQ(controlled_strain_rate(0.0, pressure, pressure, 0.0, pressure, DIAMETER, MASS, dt, params), 0.0);
  // a cap lowered (or a new target pressure) clamps a rate at once
  EXPECT_DOUBLE_EQ(controlled_strain_rate(10 * cap, 10 * pressure, pressure, 4e8, pressure, DIAMETER, MASS, dt, params),
                   cap);
  // close to the target: one step moves the rate by dt/T_r towards (sigma - Sigma)/(B T)
  const double stiffness = 4e8, stress = pressure + 0.01;
  const double grain_time = std::sqrt(MASS / (DIAMETER * stiffness));
  const double wanted = (stress - pressure) / (stiffness * params.relaxation * grain_time);
  const double previous = 0.3 * wanted;
  const double rate = controlled_strain_rate(previous, stress, pressure, stiffness, pressure, DIAMETER, MASS, dt, params);
  EXPECT_NEAR(rate, previous + dt / (params.response * grain_time) * (wanted - previous), 1e-12 * wanted);
  EXPECT_GT(wanted, 0.0);    // over-compressed: the cell extends
}

TEST(CellController, ViscousFeedbackOfTheOwnRateIsStable)
{
  // sigma = Sigma - eta e: the stress the contacts' viscosity opposes to the cell's own rate.
  // A first-order law (T_r -> 0) alternates in sign when eta > B T; the second-order law settles.
  const double pressure = 1e4, stiffness = 4e8, dt = 1e-7;
  CellParameters params;
  params.imax = 1.0;
  const double grain_time = std::sqrt(MASS / (DIAMETER * stiffness));
  const double eta = 5.0 * stiffness * params.relaxation * grain_time;
  double rate = 1e-3;
  for (int step = 0; step < 20000; step++) {
    const double stress = pressure - eta * rate;
    rate = controlled_strain_rate(rate, stress, pressure, stiffness, pressure, DIAMETER, MASS, dt, params);
  }
  EXPECT_LT(std::fabs(rate), 1e-12);
}

TEST(CellController, AdvanceLengthIntegratesConstantStrainRate)
{
  EXPECT_NEAR(advance_length(2.0, 0.1, 0.5), 2.0 * std::exp(0.05), 1e-15);
  EXPECT_EQ(advance_length(2.0, 0.0, 0.5), 2.0);
}

namespace {

// The closed loop on an affine simple cubic lattice: every step the controller sets the rate from
// the stress and stiffness of the current spacing. Returns the number of steps until the
// relative stress error stays below tol; records the error history.
int steps_to_target(double pressure, double start_spacing, double dt_fraction, double tol, double imax,
                    std::vector<double> *errors = nullptr, double *max_inertia = nullptr)
{
  CellParameters params;
  params.imax = imax;
  const double kappa = std::pow(PLANE_MODULUS / pressure, 2.0 / 3.0);
  const double tau = std::sqrt(MASS / (DIAMETER * pressure));
  const double dt = dt_fraction * 1.2 * tau / std::sqrt(kappa);    // fraction of the contact duration
  double spacing = start_spacing, rate = 0.0;
  for (int step = 0; step < 100000; step++) {
    const double stress = simple_cubic_stress(spacing);
    const double error = (stress - pressure) / pressure;
    if (errors) errors->push_back(error);
    if (std::fabs(error) < tol) return step;
    const double stiffness = simple_cubic_stiffness(spacing);
    rate = controlled_strain_rate(rate, stress, pressure, stiffness, pressure, DIAMETER, MASS, dt, params);
    if (max_inertia) *max_inertia = std::max(*max_inertia, inertia_number(rate, pressure, DIAMETER, MASS));
    spacing = advance_length(spacing, rate, dt);
  }
  return -1;
}

// Spacing of a simple cubic lattice under P: N(a - s) = P s^2, by bisection.
double simple_cubic_spacing(double pressure)
{
  double lo = DIAMETER * 0.9, hi = DIAMETER;
  for (int i = 0; i < 200; i++) {
    const double mid = 0.5 * (lo + hi);
    (simple_cubic_stress(mid) > pressure ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}    // namespace

TEST(CellController, AffineLatticeRelaxesWithoutOvershoot)
{
  const double pressure = 1e4;
  const double start = simple_cubic_spacing(pressure / std::sqrt(10.0));    // the target rose by sqrt(10)
  std::vector<double> errors;
  double max_inertia = 0.0;
  const int steps = steps_to_target(pressure, start, 0.05, 1e-6, 1e-3, &errors, &max_inertia);
  ASSERT_GT(steps, 0);
  EXPECT_LE(max_inertia, 1e-3 * (1 + 1e-12));
  // critically damped in the affine approximation: approached from below, never crossed
  for (size_t i = 1; i < errors.size(); i++) {
    EXPECT_LE(errors[i - 1], 0.0) << "step " << i;
    EXPECT_GE(errors[i], errors[i - 1]) << "step " << i;
  }
}

TEST(CellController, StepsToTargetAreTheSameAtAnyPressure)
{
  // with dt a fixed fraction of the contact duration, the law is dimensionless: the same number of
  // steps from P/sqrt(10) to P at 10 kPa and at 10 MPa (up to the nonlinearity of h/a ~ 1/kappa).
  // The inertia cap is not: it is set in units of tau, the contact time in units of kappa^-1/2 tau,
  // so it is lifted here and checked to bind more at high pressure.
  const int low = steps_to_target(1e4, simple_cubic_spacing(1e4 / std::sqrt(10.0)), 0.05, 1e-4, 1.0);
  const int high = steps_to_target(1e7, simple_cubic_spacing(1e7 / std::sqrt(10.0)), 0.05, 1e-4, 1.0);
  ASSERT_GT(low, 0);
  ASSERT_GT(high, 0);
  EXPECT_NEAR(low, high, 0.05 * low);
  const int capped_low = steps_to_target(1e4, simple_cubic_spacing(1e4 / std::sqrt(10.0)), 0.05, 1e-4, 1e-3);
  const int capped_high = steps_to_target(1e7, simple_cubic_spacing(1e7 / std::sqrt(10.0)), 0.05, 1e-4, 1e-3);
  EXPECT_GE(capped_low, low);
  EXPECT_GT(capped_high - high, capped_low - low);
}

TEST(CellController, NetworkWatchReportsLossOnceDuringExtension)
{
  NetworkWatch watch;
  EXPECT_FALSE(watch.update(0.2, true));     // a gas before it ever was a network: silent
  EXPECT_FALSE(watch.update(4.5, false));    // a rigid packing
  EXPECT_FALSE(watch.update(2.0, true));     // unloading, contacts open, not yet a gas
  EXPECT_FALSE(watch.update(0.5, false));    // few contacts but compressing: not a decompression
  EXPECT_TRUE(watch.update(0.5, true));      // lost while extending
  EXPECT_FALSE(watch.update(0.0, true));     // reported once
  EXPECT_FALSE(watch.update(2.5, true));     // chatter below the rigid threshold does not re-arm
  EXPECT_FALSE(watch.update(0.5, true));
  EXPECT_FALSE(watch.update(6.0, false));    // rigid again: armed
  EXPECT_TRUE(watch.update(0.9, true));
}

// ---- mixed control and the cell's shape ----

// The product h = [[lx, xy, xz], [0, ly, yz], [0, 0, lz]] as a 3x3 matrix.
using Matrix = std::array<std::array<double, 3>, 3>;
Matrix shape_matrix(const CellShape &s)
{
  return {{{s.length[0], s.tilt[XY], s.tilt[XZ]}, {0.0, s.length[1], s.tilt[YZ]}, {0.0, 0.0, s.length[2]}}};
}

// (dh/dt) h^-1 by solving with the upper triangular h, as LAMMPS's domain->h_inv would give it.
Matrix gradient_from_rates(const CellShape &s, const double length_rate[3], const double tilt_rate[3])
{
  const Matrix h = shape_matrix(s);
  const Matrix rate = {{{length_rate[0], tilt_rate[XY], tilt_rate[XZ]},
                        {0.0, length_rate[1], tilt_rate[YZ]},
                        {0.0, 0.0, length_rate[2]}}};
  Matrix gradient{};
  // L h = rate, row by row, h upper triangular: forward substitution over the columns
  for (int row = 0; row < 3; row++)
    for (int col = 0; col < 3; col++) {
      double sum = rate[row][col];
      for (int k = 0; k < col; k++) sum -= gradient[row][k] * h[k][col];
      gradient[row][col] = sum / h[col][col];
    }
  return gradient;
}

TEST(CellController, ImposedStrainRateIsTheInertiaNumberReadBackwards)
{
  for (const double inertia : {1e-4, -3e-3}) {
    const double rate = imposed_strain_rate(inertia, 1e4, DIAMETER, MASS);
    EXPECT_NEAR(rate, inertia * std::sqrt(1e4 * DIAMETER / MASS), 1e-15 * std::fabs(rate));
    EXPECT_NEAR(inertia_number(rate, 1e4, DIAMETER, MASS), std::fabs(inertia), 1e-15);
  }
}

// What a pair style reads back, (dh/dt) h^-1, is the imposed gradient: off-diagonal terms exactly,
// whatever the tilts and the stretch of the lengths.
TEST(CellController, PublishedTiltRatesGiveTheImposedGradient)
{
  CellShape shape;
  shape.length[0] = 1.1e-2;
  shape.length[1] = 0.9e-2;
  shape.length[2] = 1.3e-2;
  shape.tilt[YZ] = 0.3e-2;
  shape.tilt[XZ] = -0.2e-2;
  shape.tilt[XY] = 0.45e-2;
  const double length_rate[3] = {0.2 * shape.length[0], -0.5 * shape.length[1], 0.1 * shape.length[2]};
  const double shear[3] = {0.7, -1.3, 2.1};
  double tilt_rate[3];
  tilt_rates(shape, length_rate, shear, tilt_rate);
  const Matrix gradient = gradient_from_rates(shape, length_rate, tilt_rate);
  EXPECT_NEAR(gradient[1][2], shear[YZ], 1e-13);
  EXPECT_NEAR(gradient[0][2], shear[XZ], 1e-13);
  EXPECT_NEAR(gradient[0][1], shear[XY], 1e-13);
  EXPECT_NEAR(gradient[0][0], 0.2, 1e-13);
  EXPECT_NEAR(gradient[1][1], -0.5, 1e-13);
}

// dh/dt = L h at constant L: the lengths exactly, the tilt of a simple shear at fixed ly grows by
// L_xy ly t, and with stretching the tilts follow the closed form of the linear equation.
TEST(CellController, AdvanceShapeFollowsTheGradient)
{
  CellShape start;
  for (double &length : start.length) length = 1e-2;
  VelocityGradient simple_shear;
  simple_shear.shear[XY] = 3.0;
  CellShape shape = start;
  const double dt = 1e-6;
  const int steps = 100000;
  for (int step = 0; step < steps; step++) shape = advance_shape(shape, simple_shear, dt);
  EXPECT_NEAR(shape.tilt[XY], 3.0 * steps * dt * 1e-2, 1e-12 * 1e-2);
  EXPECT_EQ(shape.tilt[XZ], 0.0);
  for (const double length : shape.length) EXPECT_EQ(length, 1e-2);

  // stretching x at rate a while shearing xy at s: xy(t) = s ly (e^{at} - 1) / a
  VelocityGradient stretched;
  stretched.rate[0] = 0.4;
  stretched.shear[XY] = 1.5;
  shape = start;
  for (int step = 0; step < steps; step++) shape = advance_shape(shape, stretched, dt);
  const double t = steps * dt;
  EXPECT_NEAR(shape.length[0], 1e-2 * std::exp(0.4 * t), 1e-13);
  EXPECT_NEAR(shape.tilt[XY], 1.5 * 1e-2 * (std::exp(0.4 * t) - 1.0) / 0.4, 1e-9 * 1e-2);
}

// A flip gives edge vectors that span the same lattice: each new edge is an integer combination of
// the old ones, and the tilts are back within half a side.
TEST(CellController, FlipKeepsTheLatticeAndBringsTiltsWithinHalfASide)
{
  CellShape shape;
  shape.length[0] = 1.0;
  shape.length[1] = 1.2;
  shape.length[2] = 0.8;
  shape.tilt[YZ] = 0.61;    // past 0.6
  shape.tilt[XZ] = -0.2;
  shape.tilt[XY] = -0.55;   // past -0.5
  const TiltFlip flip = flip_tilts(shape);
  ASSERT_TRUE(flip.any);
  EXPECT_EQ(flip.change[YZ], -1);
  EXPECT_EQ(flip.change[XY], 1);
  const Matrix before = shape_matrix(shape), after = shape_matrix(flip.shape);
  // columns are the edges A, B, C; B' = B + change_xy A, C' = C + change_yz B + change_xz A
  for (int row = 0; row < 3; row++) {
    EXPECT_NEAR(after[row][1], before[row][1] + flip.change[XY] * before[row][0], 1e-15);
    EXPECT_NEAR(after[row][2], before[row][2] + flip.change[YZ] * before[row][1] + flip.change[XZ] * before[row][0],
                1e-15);
  }
  EXPECT_LE(std::fabs(flip.shape.tilt[YZ]), 0.5 * shape.length[1]);
  EXPECT_LE(std::fabs(flip.shape.tilt[XZ]), 0.5 * shape.length[0]);
  EXPECT_LE(std::fabs(flip.shape.tilt[XY]), 0.5 * shape.length[0]);
  shape.tilt[YZ] = 0.59;
  shape.tilt[XY] = 0.49;
  EXPECT_FALSE(flip_tilts(shape).any);
}

namespace {

// The affine simple cubic lattice under a target that rises steadily, as a lateral side's stress
// must follow while the axial one shortens: the last relative errors of the proportional law and of
// the law with integral action (c_i), over `steps` steps at 0.05 of the contact duration.
std::vector<double> ramp_errors(double integral, int steps)
{
  CellParameters params;
  params.imax = 1.0;
  params.integral = integral;
  const double pressure = 1e4;
  const double kappa = std::pow(PLANE_MODULUS / pressure, 2.0 / 3.0);
  const double tau = std::sqrt(MASS / (DIAMETER * pressure));
  const double dt = 0.05 * 1.2 * tau / std::sqrt(kappa);
  const double ramp = 1e-4 / tau;    // the target grows by 1e-4 of itself per tau
  double spacing = simple_cubic_spacing(pressure), rate = 0.0, accumulated = 0.0;
  std::vector<double> errors;
  for (int step = 0; step < steps; step++) {
    const double target = pressure * (1.0 + ramp * step * dt);
    const double stress = simple_cubic_stress(spacing);
    errors.push_back((stress - target) / target);
    rate = controlled_strain_rate(rate, stress, target, simple_cubic_stiffness(spacing), pressure, DIAMETER, MASS, dt,
                                  params, &accumulated);
    spacing = advance_length(spacing, rate, dt);
  }
  return errors;
}

}    // namespace

// The proportional law lags a moving target by a constant error; integral action removes it, and
// the loop stays stable (the error decays without growing oscillations).
TEST(CellController, IntegralActionHoldsAMovingTarget)
{
  const std::vector<double> proportional = ramp_errors(0.0, 40000), integral = ramp_errors(64.0, 40000);
  const double lag = proportional.back();
  std::printf("[ measured ] ramp of 1e-4 per tau: lag %.3g without, %.3g with integral action\n", lag,
              integral.back());
  EXPECT_LT(lag, -1e-6);    // behind: the stress is below the rising target
  EXPECT_NEAR(proportional[30000], lag, 1e-3 * std::fabs(lag));    // a steady lag
  EXPECT_LT(std::fabs(integral.back()), 1e-3 * std::fabs(lag));
  double late = 0.0;
  for (size_t k = 20000; k < integral.size(); k++) late = std::max(late, std::fabs(integral[k]));
  EXPECT_LT(late, 0.05 * std::fabs(lag));
  // without a moving target the integral changes nothing at equilibrium
  CellParameters params;
  params.integral = 64.0;
  double accumulated = 0.0;
  const double spacing = simple_cubic_spacing(1e4);
  EXPECT_NEAR(controlled_strain_rate(0.0, simple_cubic_stress(spacing), simple_cubic_stress(spacing),
                                     simple_cubic_stiffness(spacing), 1e4, DIAMETER, MASS, 1e-8, params, &accumulated),
              0.0, 1e-300);
}

// A step of the target with integral action (c_i = 64, fix press/quasistatic's default in mixed control):
// reached, and the overshoot the integral adds is small (4.8 % at c_i = 32, 8.6 % at 16).
TEST(CellController, IntegralActionKeepsTheStepResponseDamped)
{
  CellParameters params;
  params.integral = 64.0;
  const double pressure = 1e4;
  const double kappa = std::pow(PLANE_MODULUS / pressure, 2.0 / 3.0);
  const double dt = 0.05 * 1.2 * std::sqrt(MASS / (DIAMETER * pressure)) / std::sqrt(kappa);
  double spacing = simple_cubic_spacing(pressure / std::sqrt(10.0)), rate = 0.0, accumulated = 0.0;
  double overshoot = 0.0, error = -1.0;
  for (int step = 0; step < 100000; step++) {
    const double stress = simple_cubic_stress(spacing);
    error = (stress - pressure) / pressure;
    overshoot = std::max(overshoot, error);
    rate = controlled_strain_rate(rate, stress, pressure, simple_cubic_stiffness(spacing), pressure, DIAMETER, MASS, dt,
                                  params, &accumulated);
    spacing = advance_length(spacing, rate, dt);
  }
  std::printf("[ measured ] step of sqrt(10) with integral action: overshoot %.3g, error at the end %.3g\n", overshoot,
              error);
  EXPECT_LT(std::fabs(error), 1e-9);
  EXPECT_LT(overshoot, 0.03);
}
