// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: relaxation schemes for the motion of the grains relative to the cell's affine field
   (fix relax/quasistatic, doc/fix_relax_quasistatic.md). Pure: no LAMMPS.

   Each scheme changes the stored velocities v and spins omega once per step, between the force
   evaluation and the second half kick of velocity Verlet; never the forces and torques (the
   equilibrium test of fix press/quasistatic judges those), never the cell's equation or the
   contact law.
   - paper:   nothing (the paper's dynamics).
   - drag:    mass-proportional drag, dv/dt = -rate v and domega/dt = -rate omega, integrated
              exactly over the step (v <- v exp(-rate dt)).
   - fire:    FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175, 109584, 2020; Bitzek et al.,
              PRL 97, 170201, 2006) over translations and rotations, in mass-weighted coordinates
              u = (sqrt(m) v, sqrt(I) omega), g = (F / sqrt(m), torque / sqrt(I)): the power test
              P = u.g = sum F.v + torque.omega, the mixing u <- (1 - alpha) u + alpha |u| g/|g|,
              the bookkeeping of alpha and of the time step.
   - cundall: Cundall's local damping, a force -c |F_k| sign(v_k) per coordinate, applied as the
              velocity change it makes over one step (F itself is left alone).
------------------------------------------------------------------------- */

#ifndef ISOPACK_RELAXATION_H
#define ISOPACK_RELAXATION_H

#include <algorithm>
#include <cmath>
#include <string>

namespace isopack {

enum class RelaxScheme { paper, drag, fire, cundall };

inline bool parse_relax_scheme(const std::string &word, RelaxScheme &scheme)
{
  if (word == "paper") scheme = RelaxScheme::paper;
  else if (word == "drag") scheme = RelaxScheme::drag;
  else if (word == "fire") scheme = RelaxScheme::fire;
  else if (word == "cundall") scheme = RelaxScheme::cundall;
  else return false;
  return true;
}

inline const char *relax_scheme_name(RelaxScheme scheme)
{
  switch (scheme) {
    case RelaxScheme::paper: return "paper";
    case RelaxScheme::drag: return "drag";
    case RelaxScheme::fire: return "fire";
    case RelaxScheme::cundall: return "cundall";
  }
  return "";
}

// ---------------------------------------------------------------- drag

// The factor of one step of dv/dt = -rate v (and of the spins): exact, so that n steps decay as
// exp(-rate n dt) whatever dt.
inline double drag_factor(double rate, double dt)
{
  return std::exp(-rate * dt);
}

// ---------------------------------------------------------------- Cundall's local damping

// One coordinate: the damping force -coefficient |force| sign(velocity) over one step, as a velocity
// change (dt_over_mass = dt / m, or dt / I for a spin). A coordinate at rest is left alone.
inline double cundall_velocity(double velocity, double force, double coefficient, double dt_over_mass)
{
  if (velocity == 0.0) return velocity;
  const double damping = -coefficient * std::fabs(force) * (velocity > 0.0 ? 1.0 : -1.0);
  return velocity + damping * dt_over_mass;
}

// ---------------------------------------------------------------- FIRE 2.0

// Guenole et al. (2020), Table 1 and Algorithm 2; times in units of the time step at the start.
struct FireParameters {
  long delay = 20;              // N_delay: steps with P > 0 before dt grows and alpha shrinks
  double dt_grow = 1.1;         // f_inc
  double dt_shrink = 0.5;       // f_dec
  double alpha_start = 0.25;    // alpha_start
  double alpha_shrink = 0.99;   // f_alpha
  double dt_max = 1.0;          // largest dt / dt at the start (1: the time step never changes)
  double dt_min = 0.02;         // smallest dt / dt at the start
  bool initial_delay = true;    // no dt decrease during the first N_delay steps
};

// "" when the parameters make sense, else what is wrong (for the fix's error message).
inline std::string fire_parameters_problem(const FireParameters &p)
{
  if (p.delay < 0) return "delay must be an integer >= 0";
  if (!(p.dt_grow >= 1.0)) return "the growth factor of dt must be >= 1";
  if (!(p.dt_shrink > 0.0 && p.dt_shrink <= 1.0)) return "the shrink factor of dt must be in (0, 1]";
  if (!(p.alpha_start > 0.0 && p.alpha_start < 1.0)) return "alpha must be in (0, 1)";
  if (!(p.alpha_shrink > 0.0 && p.alpha_shrink <= 1.0)) return "the shrink factor of alpha must be in (0, 1]";
  if (!(p.dt_max >= 1.0)) return "dtmax must be >= 1 (times the time step at the start)";
  if (!(p.dt_min > 0.0 && p.dt_min <= 1.0)) return "dtmin must be in (0, 1] (times the time step at the start)";
  return "";
}

struct FireState {
  double alpha = 0.0;
  double dt = 0.0;              // the time step FIRE asks for
  double dt_start = 0.0;
  long steps = 0;               // steps since the start
  long since_negative = 0;      // consecutive steps with P > 0
  long stops = 0;               // steps with P <= 0 (velocities and spins set to zero)
};

// What to do with the velocities this step: if stop, every velocity and spin of the group is set
// to zero; else u <- keep u + push g, i.e. v <- keep v + push F/m and omega <- keep omega + push torque/I.
struct FireMixing {
  bool stop = false;
  double keep = 1.0;
  double push = 0.0;
};

inline void fire_start(FireState &s, const FireParameters &p, double dt)
{
  s.alpha = p.alpha_start;
  s.dt = s.dt_start = dt;
  s.steps = s.since_negative = s.stops = 0;
}

// One step of FIRE 2.0 from the sums over every grain (in mass-weighted coordinates):
// power = sum F.v + torque.omega, speed_sq = sum m v^2 + I omega^2, force_sq = sum F^2/m + torque^2/I.
// The mixing takes alpha before this step's update, as LAMMPS's min_style fire does. s.dt is the
// time step of the next step.
inline FireMixing fire_step(FireState &s, const FireParameters &p, double power, double speed_sq, double force_sq)
{
  s.steps++;
  FireMixing mixing;
  if (power > 0.0) {
    mixing.keep = 1.0 - s.alpha;
    mixing.push = force_sq > 0.0 ? s.alpha * std::sqrt(speed_sq / force_sq) : 0.0;
    s.since_negative++;
    if (s.since_negative > p.delay) {
      s.dt = std::min(s.dt * p.dt_grow, p.dt_max * s.dt_start);
      s.alpha *= p.alpha_shrink;
    }
  } else {
    mixing.stop = true;
    s.since_negative = 0;
    s.stops++;
    if (!(p.initial_delay && s.steps < p.delay)) {
      if (s.dt * p.dt_shrink >= p.dt_min * s.dt_start) s.dt *= p.dt_shrink;
      s.alpha = p.alpha_start;
    }
  }
  return mixing;
}

// The mixing of one grain's velocity (or spin) with its force (or torque) / mass (or inertia).
inline void fire_mix(double velocity[3], const double force[3], double inverse_mass, const FireMixing &mixing)
{
  for (int k = 0; k < 3; k++)
    velocity[k] = mixing.stop ? 0.0 : mixing.keep * velocity[k] + mixing.push * force[k] * inverse_mass;
}

}    // namespace isopack

#endif
