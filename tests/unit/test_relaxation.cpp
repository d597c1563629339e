// SPDX-License-Identifier: GPL-2.0-only
// The relaxation schemes of fix relax/quasistatic (relaxation.h) against closed forms: drag's exact
// exponential decay, FIRE's bookkeeping (the power test resetting, dt and alpha), its mixing (never
// faster, unchanged along the force), FIRE on harmonic wells (translations and rotations, fixed and
// adaptive dt), Cundall's local damping.
#include "relaxation.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using namespace isopack;

TEST(Relaxation, SchemeNamesRoundTrip)
{
  for (const RelaxScheme scheme : {RelaxScheme::paper, RelaxScheme::drag, RelaxScheme::fire, RelaxScheme::cundall}) {
    RelaxScheme parsed = RelaxScheme::paper;
    ASSERT_TRUE(parse_relax_scheme(relax_scheme_name(scheme), parsed));
    EXPECT_EQ(parsed, scheme);
  }
  RelaxScheme untouched = RelaxScheme::drag;
  EXPECT_FALSE(parse_relax_scheme("Fire", untouched));
  EXPECT_FALSE(parse_relax_scheme("", untouched));
  EXPECT_EQ(untouched, RelaxScheme::drag);
}

// ---------------------------------------------------------------- drag

TEST(Relaxation, DragDecaysExactlyExponentiallyWhateverTheStep)
{
  const double rate = 3.7e4, v0 = 0.02;
  for (const double dt : {1e-7, 1e-6, 1e-5}) {
    double v = v0;
    const double factor = drag_factor(rate, dt);
    for (int n = 1; n <= 1000; n++) {
      v *= factor;
      if (n % 100 == 0) EXPECT_NEAR(v / (v0 * std::exp(-rate * n * dt)), 1.0, 1e-12) << "dt " << dt << " n " << n;
    }
  }
  EXPECT_EQ(drag_factor(0.0, 1e-7), 1.0);
  EXPECT_GE(drag_factor(1e12, 1.0), 0.0);    // no sign change however strong (explicit drag would)
}

// ---------------------------------------------------------------- Cundall

TEST(Relaxation, CundallOpposesTheVelocityWithAFractionOfTheForce)
{
  const double c = 0.3, dt_over_m = 2e-3;
  EXPECT_DOUBLE_EQ(cundall_velocity(1.0, 5.0, c, dt_over_m), 1.0 - c * 5.0 * dt_over_m);
  EXPECT_DOUBLE_EQ(cundall_velocity(1.0, -5.0, c, dt_over_m), 1.0 - c * 5.0 * dt_over_m);
  EXPECT_DOUBLE_EQ(cundall_velocity(-1.0, 5.0, c, dt_over_m), -1.0 + c * 5.0 * dt_over_m);
  EXPECT_DOUBLE_EQ(cundall_velocity(0.0, 5.0, c, dt_over_m), 0.0);
  EXPECT_DOUBLE_EQ(cundall_velocity(2.0, 0.0, c, dt_over_m), 2.0);    // no force, no damping
}

// ---------------------------------------------------------------- FIRE's bookkeeping

TEST(Relaxation, FirePowerTestGrowsAfterTheDelayAndResetsOnNegativePower)
{
  FireParameters p;
  p.dt_max = 2.0;
  FireState s;
  fire_start(s, p, 1.0);
  EXPECT_EQ(s.alpha, p.alpha_start);
  // P > 0 for delay steps: nothing changes yet; the mixing takes alpha as it was
  for (int n = 0; n < p.delay; n++) {
    const FireMixing m = fire_step(s, p, 1.0, 4.0, 1.0);
    EXPECT_FALSE(m.stop);
    EXPECT_DOUBLE_EQ(m.keep, 1.0 - p.alpha_start);
    EXPECT_DOUBLE_EQ(m.push, p.alpha_start * 2.0);    // alpha |u| / |g|
  }
  EXPECT_EQ(s.dt, 1.0);
  EXPECT_EQ(s.alpha, p.alpha_start);
  // then each P > 0 step multiplies dt by dt_grow (up to dt_max) and alpha by alpha_shrink
  for (int n = 1; n <= 5; n++) {
    fire_step(s, p, 1.0, 4.0, 1.0);
    EXPECT_NEAR(s.dt, std::pow(p.dt_grow, n), 1e-14);
    EXPECT_NEAR(s.alpha, p.alpha_start * std::pow(p.alpha_shrink, n), 1e-15);
  }
  for (int n = 0; n < 20; n++) fire_step(s, p, 1.0, 4.0, 1.0);
  EXPECT_EQ(s.dt, 2.0);    // capped
  // P <= 0 (after the initial delay): stop, alpha back to its start, dt halved, the count restarts
  const FireMixing m = fire_step(s, p, -1e-30, 4.0, 1.0);
  EXPECT_TRUE(m.stop);
  EXPECT_EQ(s.alpha, p.alpha_start);
  EXPECT_EQ(s.dt, 1.0);
  EXPECT_EQ(s.since_negative, 0);
  EXPECT_EQ(s.stops, 1);
  // P = 0 is no descent either
  EXPECT_TRUE(fire_step(s, p, 0.0, 4.0, 1.0).stop);
  EXPECT_EQ(s.dt, 0.5);
  // and dt never goes below dt_min
  for (int n = 0; n < 20; n++) fire_step(s, p, -1.0, 4.0, 1.0);
  EXPECT_GE(s.dt, p.dt_min);
  EXPECT_LT(s.dt, 2.0 * p.dt_min);
}

TEST(Relaxation, FireKeepsItsTimeStepDuringTheInitialDelayAndWithDtmaxOne)
{
  FireParameters p;    // dt_max = 1: the time step never changes
  FireState s;
  fire_start(s, p, 1e-7);
  for (int n = 0; n < p.delay - 1; n++) EXPECT_TRUE(fire_step(s, p, -1.0, 1.0, 1.0).stop);
  EXPECT_EQ(s.dt, 1e-7);    // initial delay: no shrink
  for (int n = 0; n < 100; n++) fire_step(s, p, 1.0, 1.0, 1.0);
  EXPECT_EQ(s.dt, 1e-7);    // dt_max = 1: no growth
  EXPECT_LT(s.alpha, p.alpha_start);
  fire_step(s, p, -1.0, 1.0, 1.0);
  EXPECT_EQ(s.dt, 1e-7 * p.dt_shrink);    // a shrink is still a shrink (the stability safeguard)
}

TEST(Relaxation, FireParametersAreChecked)
{
  EXPECT_EQ(fire_parameters_problem(FireParameters()), "");
  FireParameters p;
  p.dt_max = 0.5;
  EXPECT_NE(fire_parameters_problem(p).find("dtmax"), std::string::npos);
  p = FireParameters();
  p.alpha_start = 1.0;
  EXPECT_NE(fire_parameters_problem(p).find("alpha"), std::string::npos);
  p = FireParameters();
  p.delay = -1;
  EXPECT_NE(fire_parameters_problem(p).find("delay"), std::string::npos);
}

TEST(Relaxation, FireMixingNeverSpeedsUpAndLeavesAVelocityAlongTheForce)
{
  std::mt19937 gen(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; trial++) {
    const int grains = 7;
    std::vector<double> v(3 * grains), f(3 * grains), m(grains);
    double speed_sq = 0.0, force_sq = 0.0, power = 0.0;
    for (int i = 0; i < grains; i++) {
      m[i] = 0.5 + std::fabs(normal(gen));
      for (int k = 0; k < 3; k++) {
        v[3 * i + k] = normal(gen);
        f[3 * i + k] = normal(gen);
        speed_sq += m[i] * v[3 * i + k] * v[3 * i + k];
        force_sq += f[3 * i + k] * f[3 * i + k] / m[i];
        power += f[3 * i + k] * v[3 * i + k];
      }
    }
    FireParameters p;
    FireState s;
    fire_start(s, p, 1.0);
    const FireMixing mixing = fire_step(s, p, std::fabs(power) + 1e-12, speed_sq, force_sq);
    double mixed_sq = 0.0;
    for (int i = 0; i < grains; i++) {
      fire_mix(&v[3 * i], &f[3 * i], 1.0 / m[i], mixing);
      for (int k = 0; k < 3; k++) mixed_sq += m[i] * v[3 * i + k] * v[3 * i + k];
    }
    EXPECT_LE(mixed_sq, speed_sq * (1.0 + 1e-12)) << "trial " << trial;    // |(1-a)u + a|u|g^| <= |u|
  }
  // u parallel to g: the mixing changes nothing
  const double mass = 2.0;
  double v[3] = {0.3, -0.6, 0.9};
  const double f[3] = {mass * 1.0, mass * -2.0, mass * 3.0};    // F/m = v / 0.3
  double speed_sq = 0.0, force_sq = 0.0;
  for (int k = 0; k < 3; k++) {
    speed_sq += mass * v[k] * v[k];
    force_sq += f[k] * f[k] / mass;
  }
  FireParameters p;
  FireState s;
  fire_start(s, p, 1.0);
  const FireMixing mixing = fire_step(s, p, 1.0, speed_sq, force_sq);
  const double before[3] = {v[0], v[1], v[2]};
  fire_mix(v, f, 1.0 / mass, mixing);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(v[k], before[k], 1e-15);
}

// ---------------------------------------------------------------- FIRE on harmonic wells

namespace {

// Grains in independent harmonic wells, translations (F = -k x) and rotations (torque = -k_r theta),
// integrated as LAMMPS does with fix nve/sphere and fix relax/quasistatic: half kick, drift, forces,
// the scheme (on the half-step velocities and the new forces), half kick. Returns the steps to reach
// max |x| < tol x0 and max |theta| < tol theta0, or -1.
struct Wells {
  std::vector<double> mass, inertia, stiffness, torsion;    // per degree of freedom
};

Wells anisotropic_wells(int dofs, double ratio)
{
  Wells w;
  for (int d = 0; d < dofs; d++) {
    const double s = std::pow(ratio, static_cast<double>(d) / (dofs - 1));    // from 1 to ratio
    w.mass.push_back(1.0 + 0.3 * (d % 3));
    w.inertia.push_back(0.1 * w.mass.back());
    w.stiffness.push_back(s);
    w.torsion.push_back(0.1 * s);
  }
  return w;
}

enum class Damping { none, fire, drag };

long relax(const Wells &w, Damping damping, const FireParameters &p, double dt, double drag_rate, long max_steps,
           double tol, double *dt_final = nullptr)
{
  const size_t n = w.mass.size();
  std::vector<double> x(n, 1.0), v(n, 0.0), f(n), th(n, 0.5), om(n, 0.0), tq(n);
  for (size_t d = 0; d < n; d++) {
    f[d] = -w.stiffness[d] * x[d];
    tq[d] = -w.torsion[d] * th[d];
  }
  FireState s;
  fire_start(s, p, dt);
  for (long step = 1; step <= max_steps; step++) {
    for (size_t d = 0; d < n; d++) {
      v[d] += 0.5 * dt * f[d] / w.mass[d];
      om[d] += 0.5 * dt * tq[d] / w.inertia[d];
      x[d] += dt * v[d];
      th[d] += dt * om[d];
      f[d] = -w.stiffness[d] * x[d];
      tq[d] = -w.torsion[d] * th[d];
    }
    double next_dt = dt;
    if (damping == Damping::fire) {
      double power = 0.0, speed_sq = 0.0, force_sq = 0.0;
      for (size_t d = 0; d < n; d++) {
        power += f[d] * v[d] + tq[d] * om[d];
        speed_sq += w.mass[d] * v[d] * v[d] + w.inertia[d] * om[d] * om[d];
        force_sq += f[d] * f[d] / w.mass[d] + tq[d] * tq[d] / w.inertia[d];
      }
      const FireMixing mixing = fire_step(s, p, power, speed_sq, force_sq);
      for (size_t d = 0; d < n; d++) {
        v[d] = mixing.stop ? 0.0 : mixing.keep * v[d] + mixing.push * f[d] / w.mass[d];
        om[d] = mixing.stop ? 0.0 : mixing.keep * om[d] + mixing.push * tq[d] / w.inertia[d];
      }
      next_dt = s.dt;
    } else if (damping == Damping::drag) {
      const double factor = drag_factor(drag_rate, dt);
      for (size_t d = 0; d < n; d++) {
        v[d] *= factor;
        om[d] *= factor;
      }
    }
    double largest = 0.0;
    for (size_t d = 0; d < n; d++) {
      v[d] += 0.5 * dt * f[d] / w.mass[d];
      om[d] += 0.5 * dt * tq[d] / w.inertia[d];
      largest = std::max({largest, std::fabs(x[d]), std::fabs(th[d]) / 0.5});
    }
    dt = next_dt;
    if (largest < tol) {
      if (dt_final) *dt_final = dt;
      return step;
    }
  }
  return -1;
}

}    // namespace

TEST(Relaxation, FireFindsTheMinimumOfAHarmonicWellOverTranslationsAndRotations)
{
  // 1:100 in stiffness (1:10 in frequency), 1/20 of the fastest period per step, as the decks
  const Wells wells = anisotropic_wells(12, 100.0);
  const double fastest = std::sqrt(100.0 / 1.0);
  const double dt = 2.0 * M_PI / fastest / 20.0;
  const FireParameters fixed;    // dt_max = 1
  EXPECT_EQ(relax(wells, Damping::none, fixed, dt, 0.0, 20000, 1e-8), -1) << "undamped: never at rest";
  const long fire_fixed = relax(wells, Damping::fire, fixed, dt, 0.0, 20000, 1e-8);
  ASSERT_GT(fire_fixed, 0);
  // the best drag for the slowest mode (critical for it: rate 2 sqrt(k/m) of the softest well) is
  // the benchmark of a tuned fixed damping; FIRE, which needs no tuning, is within 2x of it
  const double slowest = std::sqrt(1.0 / 1.6);
  const long drag_best = relax(wells, Damping::drag, fixed, dt, 2.0 * slowest, 20000, 1e-8);
  ASSERT_GT(drag_best, 0);
  std::printf("steps to 1e-8: fire (fixed dt) %ld, critical drag of the slowest mode %ld\n", fire_fixed, drag_best);
  EXPECT_LT(fire_fixed, 2 * drag_best);
  // with its own time step (up to 10 dt) FIRE needs fewer steps still, and stays stable
  FireParameters adaptive;
  adaptive.dt_max = 10.0;
  double dt_final = 0.0;
  const long fire_adaptive = relax(wells, Damping::fire, adaptive, dt, 0.0, 20000, 1e-8, &dt_final);
  ASSERT_GT(fire_adaptive, 0);
  EXPECT_LT(fire_adaptive, fire_fixed);
  EXPECT_LE(dt_final, 10.0 * dt * (1.0 + 1e-12));
}

TEST(Relaxation, FireOnOneGrainStopsAtTheFirstOvershoot)
{
  // one degree of freedom: the mixing is the identity (v is along F while P > 0), so FIRE is plain
  // dynamics stopped where the grain passes the minimum: the amplitude after the first stop is
  // at most the distance travelled in one step near the bottom, omega dt x0
  FireParameters p;
  const double dt = 2.0 * M_PI / 20.0;
  // run by hand: the first stop
  double x = 1.0, v = 0.0, f = -1.0;
  FireState s;
  fire_start(s, p, dt);
  for (int step = 1; step < 100; step++) {
    v += 0.5 * dt * f;
    x += dt * v;
    f = -x;
    const FireMixing m = fire_step(s, p, f * v, v * v, f * f);
    if (m.stop) {
      EXPECT_LT(std::fabs(x), dt * 1.0 * 1.0);
      EXPECT_LT(x, 0.0);    // just past the minimum
      EXPECT_NEAR(step * dt, M_PI / 2.0, dt);    // a quarter period
      return;
    }
    v = m.keep * v + m.push * f;
    v += 0.5 * dt * f;
  }
  FAIL() << "no stop in 100 steps";
}
