// SPDX-License-Identifier: GPL-2.0-only
// The pure contact law against closed forms and an independent integration (doc/model.md section 3).
#include "contact_law.h"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>

using namespace isopack;

namespace {

constexpr double YOUNGS = 70e9, POISSON = 0.3, DIAMETER = 1e-3, DENSITY = 2500.0;
const double PLANE_MODULUS = YOUNGS / (1.0 - POISSON * POISSON);    // E tilde
const double MASS = DENSITY * M_PI * DIAMETER * DIAMETER * DIAMETER / 6.0;

ContactCoefficients glass(double mu, double zeta)
{
  return {effective_modulus(YOUNGS, POISSON, YOUNGS, POISSON),
          effective_shear_modulus(YOUNGS, POISSON, YOUNGS, POISSON), mu, zeta};
}

// Equal beads of diameter a, i above j along z, at rest unless told.
ContactState pair_state(double overlap, Vec relative_velocity = {0, 0, 0}, double normal_spin = 0.0)
{
  ContactState state;
  state.overlap = overlap;
  state.normal = {0.0, 0.0, 1.0};
  state.effective_radius = DIAMETER / 4.0;
  state.effective_mass = MASS / 2.0;
  state.relative_velocity = relative_velocity;
  state.normal_spin = normal_spin;
  state.lever_i = state.lever_j = DIAMETER / 2.0 - overlap / 2.0;
  return state;
}

double tangential_energy(const ContactForce &force)
{
  return dot(force.tangential_force, force.tangential_force) / (2.0 * force.tangential_stiffness);
}

}    // namespace

TEST(ContactLaw, HertzForceOfEqualBeads)
{
  // Paper II eq. (1) for equal beads: N = (E tilde sqrt(a) / 3) h^(3/2).
  for (double overlap : {1e-8, 1e-6, 1e-5}) {
    TangentialHistory history{};
    const ContactForce force = evaluate_contact(glass(0.3, 0.0), {}, pair_state(overlap), 1e-9, history, true);
    const double expected = PLANE_MODULUS * std::sqrt(DIAMETER) / 3.0 * std::pow(overlap, 1.5);
    EXPECT_NEAR(force.normal_force / expected, 1.0, 1e-13);
    EXPECT_DOUBLE_EQ(force.viscous_force, 0.0);
  }
}

TEST(ContactLaw, StiffnessesAreDerivativesAndRatioIsAlphaT)
{
  const auto coeff = glass(0.3, 0.0);
  const double overlap = 2e-6, step = 1e-12;
  const double derivative = (hertz_force(coeff.effective_modulus, DIAMETER / 4, overlap + step) -
                             hertz_force(coeff.effective_modulus, DIAMETER / 4, overlap - step)) /
      (2 * step);
  const double normal_stiffness = hertz_stiffness(coeff.effective_modulus, DIAMETER / 4, overlap);
  EXPECT_NEAR(derivative / normal_stiffness, 1.0, 1e-7);
  EXPECT_NEAR(normal_stiffness, 1.5 * hertz_force(coeff.effective_modulus, DIAMETER / 4, overlap) / overlap,
              1e-9 * normal_stiffness);
  const double alpha_t = (2.0 - 2.0 * POISSON) / (2.0 - POISSON);
  EXPECT_NEAR(mindlin_stiffness(coeff.effective_shear_modulus, DIAMETER / 4, overlap) / normal_stiffness, alpha_t,
              1e-14);
  EXPECT_NEAR(alpha_t, 0.8235, 1e-4);
}

namespace {

struct Collision {
  double restitution;
  double duration;
};

// Reference: m* h'' = -N(h) - alpha(h) h', classical RK4 with a tiny step, written without the law.
Collision reference_collision(double impact_speed, double zeta)
{
  const double modulus = effective_modulus(YOUNGS, POISSON, YOUNGS, POISSON);
  const double radius = DIAMETER / 4.0, mass = MASS / 2.0;
  auto acceleration = [&](double h, double rate) {
    if (h <= 0.0) return 0.0;
    const double elastic = 4.0 / 3.0 * modulus * std::sqrt(radius) * std::pow(h, 1.5);
    const double stiffness = 2.0 * modulus * std::sqrt(radius * h);
    return (-elastic - 2.0 * zeta * std::sqrt(mass * stiffness) * rate) / mass;
  };
  const double hertz_time = std::pow(15.0 * mass / (16.0 * modulus * std::sqrt(radius)), 0.4) *
      std::pow(impact_speed, -0.2);
  const double dt = hertz_time / 20000.0;
  double h = 0.0, rate = impact_speed, t = 0.0;
  do {
    const double k1h = rate, k1r = acceleration(h, rate);
    const double k2h = rate + 0.5 * dt * k1r, k2r = acceleration(h + 0.5 * dt * k1h, rate + 0.5 * dt * k1r);
    const double k3h = rate + 0.5 * dt * k2r, k3r = acceleration(h + 0.5 * dt * k2h, rate + 0.5 * dt * k2r);
    const double k4h = rate + dt * k3r, k4r = acceleration(h + dt * k3h, rate + dt * k3r);
    const double h_next = h + dt / 6.0 * (k1h + 2 * k2h + 2 * k3h + k4h);
    const double rate_next = rate + dt / 6.0 * (k1r + 2 * k2r + 2 * k3r + k4r);
    if (h_next <= 0.0) {
      const double fraction = h / (h - h_next);    // linear interpolation of the exit
      return {-(rate + fraction * (rate_next - rate)) / impact_speed, t + fraction * dt};
    }
    h = h_next;
    rate = rate_next;
    t += dt;
  } while (t < 100 * hertz_time);
  return {NAN, NAN};
}

// The law driven by velocity Verlet on the two beads, as LAMMPS integrates them.
Collision law_collision(double impact_speed, double zeta, double dt)
{
  const auto coeff = glass(0.3, zeta);
  double v_i = -impact_speed / 2.0, v_j = impact_speed / 2.0;    // centre of mass at rest
  double z_j = 0.0, z_i = DIAMETER + 10.0 * impact_speed * dt;       // i falls on j from a small gap
  TangentialHistory history{};
  auto force_on_i = [&]() {
    const double overlap = DIAMETER - (z_i - z_j);
    if (overlap <= 0.0) return 0.0;
    const ContactForce force =
        evaluate_contact(coeff, {}, pair_state(overlap, {0, 0, v_i - v_j}), dt, history, true);
    return force.normal_force + force.viscous_force;
  };
  double force = 0.0, t = 0.0, entry = 0.0;
  bool in_contact = false;
  while (t < 1.0) {
    v_i += 0.5 * dt * force / MASS;
    v_j -= 0.5 * dt * force / MASS;
    z_i += dt * v_i;
    z_j += dt * v_j;
    t += dt;
    force = force_on_i();
    v_i += 0.5 * dt * force / MASS;
    v_j -= 0.5 * dt * force / MASS;
    const double gap = z_i - z_j - DIAMETER;
    if (gap < 0.0 && !in_contact) {
      in_contact = true;
      entry = t + gap / impact_speed;    // interpolated crossing
    }
    if (gap >= 0.0 && in_contact) return {(v_i - v_j) / impact_speed, t - gap / (v_i - v_j) - entry};
  }
  return {NAN, NAN};
}

}    // namespace

TEST(ContactLaw, BinaryCollisionMatchesIndependentIntegration)
{
  const double speed = 0.1;
  for (double zeta : {0.0, 0.1, 0.3, 0.5}) {
    const Collision reference = reference_collision(speed, zeta);
    const Collision law = law_collision(speed, zeta, reference.duration / 4000.0);
    EXPECT_NEAR(law.restitution, reference.restitution, 2e-3) << "zeta " << zeta;
    EXPECT_NEAR(law.duration / reference.duration, 1.0, 2e-3) << "zeta " << zeta;
    if (zeta == 0.0) {
      EXPECT_NEAR(reference.restitution, 1.0, 1e-6);
      // Hertz's closed form: t_c = 2.9432 h_max / v with h_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
      const double modulus = effective_modulus(YOUNGS, POISSON, YOUNGS, POISSON);
      const double h_max =
          std::pow(15.0 * (MASS / 2) * speed * speed / (16.0 * modulus * std::sqrt(DIAMETER / 4)), 0.4);
      EXPECT_NEAR(reference.duration / (2.9432 * h_max / speed), 1.0, 1e-4);
    } else {
      EXPECT_LT(reference.restitution, 1.0);
    }
  }
  EXPECT_GT(reference_collision(speed, 0.1).restitution, reference_collision(speed, 0.5).restitution);
}

TEST(ContactLaw, MindlinLoadingAtFixedNormalForceUpToSliding)
{
  const double overlap = 1e-6, dt = 1e-8, speed = 1e-3, mu = 0.3;
  const auto coeff = glass(mu, 0.0);
  TangentialHistory history{};
  const ContactState state = pair_state(overlap, {speed, 0.0, 0.0});
  const double stiffness = mindlin_stiffness(coeff.effective_shear_modulus, DIAMETER / 4, overlap);
  const double limit = mu * hertz_force(coeff.effective_modulus, DIAMETER / 4, overlap);
  const int steps_to_slide = static_cast<int>(std::ceil(limit / (stiffness * speed * dt)));
  for (int step = 1; step < steps_to_slide + 20; ++step) {
    const ContactForce force = evaluate_contact(coeff, {}, state, dt, history, true);
    if (step < steps_to_slide) {
      EXPECT_NEAR(force.tangential_force.x, -stiffness * speed * dt * step, 1e-12 * limit) << step;
      EXPECT_FALSE(force.sliding) << step;
    } else {
      EXPECT_NEAR(force.tangential_force.x, -limit, 1e-12 * limit) << step;
      EXPECT_TRUE(force.sliding) << step;
    }
    EXPECT_EQ(force.tangential_force.y, 0.0);
    EXPECT_EQ(force.tangential_force.z, 0.0);
  }
}

TEST(ContactLaw, CoulombCapKeepsDirectionAndUsesChosenLoad)
{
  const double overlap = 1e-6, mu = 0.2;
  const auto coeff = glass(mu, 0.5);
  const double normal_force = hertz_force(coeff.effective_modulus, DIAMETER / 4, overlap);
  const Vec too_large = {3.0 * normal_force, -4.0 * normal_force, 0.0};
  // approaching: the viscous force is repulsive and raises the "total" limit
  const ContactState state = pair_state(overlap, {0.0, 0.0, -0.01});
  TangentialHistory elastic{too_large, 0.0}, total{too_large, 0.0};
  const ContactForce capped = evaluate_contact(coeff, {}, state, 0.0, elastic, true);
  EXPECT_NEAR(norm(capped.tangential_force), mu * normal_force, 1e-12 * normal_force);
  EXPECT_NEAR(capped.tangential_force.x / capped.tangential_force.y, -0.75, 1e-12);
  LawOptions total_load;
  total_load.coulomb_total = true;
  const ContactForce capped_total = evaluate_contact(coeff, total_load, state, 0.0, total, true);
  EXPECT_GT(capped.viscous_force, 0.0);
  EXPECT_NEAR(norm(capped_total.tangential_force), mu * (normal_force + capped.viscous_force), 1e-9 * normal_force);
  // the stored history is the capped force
  EXPECT_NEAR(norm(elastic.tangential_force), mu * normal_force, 1e-12 * normal_force);
}

TEST(ContactLaw, UnloadReloadCreatesNoElasticEnergyOnlyWithRescale)
{
  // At fixed tangential displacement the tangential forces do no work, and the normal part is
  // conservative: the tangential elastic energy may only decrease along an unload-reload path.
  const double loaded = 2e-6, unloaded = 0.5e-6, dt = 1e-8;
  const auto coeff = glass(0.3, 0.0);
  for (bool rescale : {true, false}) {
    LawOptions options;
    options.rescale = rescale;
    TangentialHistory history{};
    // build T by a small tangential displacement at the loaded overlap
    ContactForce force = evaluate_contact(coeff, options, pair_state(loaded, {1e-4, 0, 0}), dt, history, true);
    const double initial_energy = tangential_energy(force);
    ASSERT_FALSE(force.sliding);
    double largest_energy = initial_energy;
    const int steps = 200;
    for (int step = 1; step <= 2 * steps; ++step) {
      const double s = step <= steps ? double(step) / steps : double(2 * steps - step) / steps;
      const double overlap = loaded + s * (unloaded - loaded);
      force = evaluate_contact(coeff, options, pair_state(overlap), dt, history, true);
      ASSERT_FALSE(force.sliding) << "the path must stay below the Coulomb limit";
      largest_energy = std::max(largest_energy, tangential_energy(force));
    }
    if (rescale) {
      EXPECT_LE(largest_energy, initial_energy * (1.0 + 1e-12));
      EXPECT_LT(tangential_energy(force), initial_energy);    // some is dissipated
    } else {
      // without the scale-down the unloaded contact holds (loaded/unloaded)^(1/2) = 2 times the energy
      EXPECT_NEAR(largest_energy / initial_energy, 2.0, 1e-9);
    }
  }
}

namespace {

Vec rotate(Vec vector, Vec axis, double angle)    // Rodrigues, axis unit
{
  return std::cos(angle) * vector + std::sin(angle) * cross(axis, vector) +
      (1.0 - std::cos(angle)) * dot(axis, vector) * axis;
}

// Two touching beads turning rigidly with angular velocity rate * axis about their contact point.
void rigid_rotation(Vec axis, double rate, Vec initial_force, int steps, double dt, Vec &final_force,
                    Vec &expected_force)
{
  const double overlap = 1e-6, distance = DIAMETER - overlap;
  const Vec initial_normal = {0.0, 0.0, 1.0};
  const Vec spin = rate * axis;
  TangentialHistory history{initial_force, 0.0};
  ContactForce force{};
  for (int step = 1; step <= steps; ++step) {
    const Vec normal = rotate(initial_normal, axis, rate * dt * step);
    const Vec arm = (distance / 2.0) * normal;    // centres at +-arm from the contact point
    Grain grain_i{cross(spin, arm), spin, DIAMETER / 2, MASS};
    Grain grain_j{cross(spin, -arm), spin, DIAMETER / 2, MASS};
    const ContactState state = contact_state(distance * normal, distance, grain_i, grain_j, {0, 0, 0});
    EXPECT_LT(norm(state.relative_velocity), 1e-15 * rate * DIAMETER) << "rigid motion must give v_rel = 0";
    force = evaluate_contact(glass(0.3, 0.0), {}, state, dt, history, true);
  }
  final_force = force.tangential_force;
  expected_force = rotate(initial_force, axis, rate * dt * steps);
}

}    // namespace

TEST(ContactLaw, ObjectivityUnderRigidRotationNormalToContact)
{
  const Vec initial = {1e-3, 0.5e-3, 0.0};
  Vec final_force, expected;
  rigid_rotation({0.0, 1.0, 0.0}, 100.0, initial, 20000, M_PI / 2 / 100.0 / 20000, final_force, expected);
  EXPECT_NEAR(norm(final_force) / norm(initial), 1.0, 1e-9);    // round-off over 20000 steps
  EXPECT_LT(norm(final_force - expected) / norm(initial), 1e-4);
  // the normal has turned by 90 degrees: T must have left the original tangent plane
  EXPECT_GT(std::fabs(final_force.z), 0.5 * norm(initial));
}

TEST(ContactLaw, ObjectivityUnderRigidRotationAboutContactNormal)
{
  const Vec initial = {1e-3, 0.0, 0.0};
  Vec final_force, expected;
  rigid_rotation({0.0, 0.0, 1.0}, 100.0, initial, 10000, M_PI / 100.0 / 10000, final_force, expected);
  EXPECT_NEAR(norm(final_force) / norm(initial), 1.0, 1e-9);
  EXPECT_LT(norm(final_force - expected) / norm(initial), 1e-6);
  EXPECT_NEAR(final_force.x / norm(initial), -1.0, 1e-6);    // half a turn
}

TEST(ContactLaw, SetupEvaluationLeavesHistoryUntouched)
{
  TangentialHistory history{{1e-3, 2e-3, 0.0}, 2e-6};
  const TangentialHistory before = history;
  const ContactForce force =
      evaluate_contact(glass(0.3, 0.5), {}, pair_state(1e-6, {1, 2, 3}, 10.0), 1e-8, history, false);
  EXPECT_EQ(history.tangential_force.x, before.tangential_force.x);
  EXPECT_EQ(history.tangential_force.y, before.tangential_force.y);
  EXPECT_EQ(history.previous_tangential_stiffness, before.previous_tangential_stiffness);
  EXPECT_NEAR(force.tangential_force.x, 1e-3, 1e-18);
}

TEST(ContactLaw, NewContactStartsFromZeroAndGetsFirstIncrement)
{
  TangentialHistory history{};
  const double dt = 1e-8, speed = 1e-3, overlap = 1e-7;
  const auto coeff = glass(0.3, 0.0);
  const ContactForce force = evaluate_contact(coeff, {}, pair_state(overlap, {0, speed, 0}), dt, history, true);
  EXPECT_NEAR(force.tangential_force.y, -mindlin_stiffness(coeff.effective_shear_modulus, DIAMETER / 4, overlap) * speed * dt,
              1e-20);
  EXPECT_EQ(history.previous_tangential_stiffness, mindlin_stiffness(coeff.effective_shear_modulus, DIAMETER / 4, overlap));
}

TEST(ContactLaw, DissipationIsTrackedOnlyOnRequestAndChangesNothingElse)
{
  const auto coeff = glass(0.3, 0.5);
  const ContactState state = pair_state(1e-6, {2e-2, 0.0, -1e-2});
  LawOptions tracked;
  tracked.track_dissipation = true;
  TangentialHistory plain_history{{1e-2, 0, 0}, 1.2 * mindlin_stiffness(coeff.effective_shear_modulus, DIAMETER / 4, 1e-6)};
  TangentialHistory tracked_history = plain_history;
  const ContactForce plain = evaluate_contact(coeff, {}, state, 1e-8, plain_history, true);
  const ContactForce with = evaluate_contact(coeff, tracked, state, 1e-8, tracked_history, true);
  EXPECT_EQ(plain.dissipation_rate, 0.0);
  EXPECT_EQ(plain.tangential_force.x, with.tangential_force.x);
  EXPECT_EQ(plain_history.tangential_force.x, tracked_history.tangential_force.x);
  // dashpot power alpha v_n^2, plus the energy of the unloading scale-down
  EXPECT_NEAR(with.dissipation_rate, -with.viscous_force * -1e-2, 1e-12 * std::fabs(with.viscous_force * 1e-2));
  EXPECT_GT(with.stiffness_loss, 0.0);
}

TEST(ContactLaw, ContactEnergyFormula)
{
  TangentialHistory history{{2e-3, 0, 0}, 0.0};
  const ContactForce force = evaluate_contact(glass(0.3, 0.0), {}, pair_state(1e-6), 1e-8, history, true);
  const double expected = 0.4 * force.normal_force * 1e-6 + 4e-6 / (2 * force.tangential_stiffness);
  EXPECT_NEAR(contact_energy(force, 1e-6), expected, 1e-12 * expected);
  // (2/5) N h is the integral of the Hertz force from 0 to h
  const double modulus = glass(0.3, 0.0).effective_modulus;
  EXPECT_NEAR(0.4 * hertz_force(modulus, DIAMETER / 4, 1e-6) * 1e-6,
              (4.0 / 3.0) * modulus * std::sqrt(DIAMETER / 4) * std::pow(1e-6, 2.5) / 2.5, 1e-14 * 3.3e-7);
}

TEST(ContactLaw, MixingRulesForIdenticalMaterial)
{
  EXPECT_NEAR(effective_modulus(YOUNGS, POISSON, YOUNGS, POISSON), PLANE_MODULUS / 2, 1e-3);
  EXPECT_NEAR(effective_shear_modulus(YOUNGS, POISSON, YOUNGS, POISSON),
              YOUNGS / (4.0 * (2.0 - POISSON) * (1.0 + POISSON)), 1e-3);
  // a rigid partner leaves only the soft side
  EXPECT_NEAR(effective_modulus(YOUNGS, POISSON, 1e30, POISSON), PLANE_MODULUS, 1e-3);
}
