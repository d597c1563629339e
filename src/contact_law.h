// SPDX-License-Identifier: GPL-2.0-only
// The contact law of Agnolin & Roux (paper II, eqs. 1-4; doc/model.md sections 2-3):
// Hertz normal force, normal viscous damping at a fixed fraction of critical, the tangent Mindlin
// stiffness with scale-down on unloading, objectivity and Coulomb friction.
//
// Written once, as stateless stages (in the spirit of LAMMPS GRANULAR's gran_sub_mod_kernel_defs.h):
// plain values in, values out, selects instead of branches and no early returns, so that the same
// functions serve the scalar path here (contact_state(), evaluate_contact(), grain_loads(): the set-up
// evaluation, the recording and dissipation-tallying runs, the unit tests) and the vectorised loop of
// contact_batch.h (the common time step). A change of the law is a change of a stage.
//
// Pure and header-only. No LAMMPS dependency, no virtual dispatch.
#ifndef ISOPACK_CONTACT_LAW_H
#define ISOPACK_CONTACT_LAW_H

#include <cmath>

namespace isopack {

struct Vec {
  double x, y, z;
};
inline Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec operator-(Vec a) { return {-a.x, -a.y, -a.z}; }
inline Vec operator*(double s, Vec a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec cross(Vec a, Vec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(Vec a) { return std::sqrt(dot(a, a)); }

// Material of one pair of types, already mixed (doc/model.md section 2).
struct ContactCoefficients {
  double effective_modulus;          // E*: 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
  double effective_shear_modulus;    // G*: 1/G* = 2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j
  double friction;                   // mu
  double damping_ratio;              // zeta, fraction of critical damping
};

inline double effective_modulus(double youngs_i, double poisson_i, double youngs_j, double poisson_j)
{
  return 1.0 / ((1.0 - poisson_i * poisson_i) / youngs_i + (1.0 - poisson_j * poisson_j) / youngs_j);
}

inline double effective_shear_modulus(double youngs_i, double poisson_i, double youngs_j, double poisson_j)
{
  return 1.0 /
      (2.0 * (2.0 - poisson_i) * (1.0 + poisson_i) / youngs_i + 2.0 * (2.0 - poisson_j) * (1.0 + poisson_j) / youngs_j);
}

struct LawOptions {
  bool coulomb_total = false;    // Coulomb limit mu*(N + N_v) instead of mu*N (paper: elastic N)
  bool rescale = true;           // scale T down with K_T on unloading (paper: yes)
  bool track_dissipation = false;    // fill ContactForce::dissipation_rate and stiffness_loss (costs ~8 %)
};

// Per-contact history, stored by LAMMPS's fix NEIGH_HISTORY as `size` doubles.
struct TangentialHistory {
  static constexpr int size = 4;
  Vec tangential_force;                 // T, elastic, on i
  double previous_tangential_stiffness; // K_T at the previous update (0: new contact). Storing K_T
                                        // rather than h makes the scale-down K_T/K_T,prev one division.
  static TangentialHistory load(const double *values)
  {
    return {{values[0], values[1], values[2]}, values[3]};
  }
  void store(double *values) const
  {
    values[0] = tangential_force.x;
    values[1] = tangential_force.y;
    values[2] = tangential_force.z;
    values[3] = previous_tangential_stiffness;
  }
};

// Geometry and kinematics of one contact, i relative to j.
struct ContactState {
  double overlap;              // h = R_i + R_j - d > 0
  Vec normal;                  // n, unit, from j to i
  double effective_radius;     // R* = R_i R_j / (R_i + R_j)
  double effective_mass;       // m* = m_i m_j / (m_i + m_j)
  Vec relative_velocity;       // v_rel of the contact points (lever arms R - h/2), affine part included
  double normal_spin;          // (omega_i + omega_j).n / 2: spin of the pair about n
  double lever_i, lever_j;     // distances from the centres to the contact point, R - h/2
};

struct Grain {
  Vec velocity;    // fluctuation velocity (the affine part is added separately)
  Vec spin;        // angular velocity omega
  double radius;
  double mass;
};

struct ContactForce {
  double normal_force;         // N, elastic (eq. 1)
  double viscous_force;        // N_v (eq. 3)
  Vec tangential_force;        // T (on i)
  double normal_stiffness;     // K_N
  double contact_radius;       // sqrt(R* h), Hertz's contact radius
  double tangential_stiffness; // K_T (eq. 2)
  bool sliding;                // Coulomb limit reached at this update
  double dissipation_rate;     // power lost in the dashpot, alpha v_n^2, and by sliding, -T.v_t
  double stiffness_loss;       // elastic energy |T|^2/(2K_T) lost, without work, as K_T changed (and
                               // T was scaled down) at this update: >= 0 when rescale is on
};

// Force on i (on j: its opposite) and torques on both grains: tau = -lever n x T.
struct GrainLoads {
  Vec force_on_i;
  Vec torque_on_i;
  Vec torque_on_j;
};

// ---------------------------------------------------------------- the stages
// Each stage is a pure function of values; the callers keep the order of the stages below, which
// is the order of doc/model.md section 3. Inlined always: the batch loop must see through them to
// vectorise, and the scalar path must evaluate the same operations in the same order (no FMA
// contraction: CMakeLists.txt), which is what makes its bits the batch's.
#define ISOPACK_STAGE inline __attribute__((always_inline))

ISOPACK_STAGE Vec select(bool condition, Vec if_true, Vec if_false)
{
  return {condition ? if_true.x : if_false.x, condition ? if_true.y : if_false.y,
          condition ? if_true.z : if_false.z};
}

// Geometry of a touching pair (doc/model.md section 2). delta = x_i - x_j (minimum image), distance
// = |delta| < R_i + R_j. The contact point lies in the middle of the overlap (levers R - h/2).
struct PairGeometry {
  double overlap;              // h = R_i + R_j - d > 0
  Vec normal;                  // n, unit, from j to i
  double effective_radius;     // R* = R_i R_j / (R_i + R_j)
  double effective_mass;       // m* = m_i m_j / (m_i + m_j)
  double lever_i, lever_j;     // distances from the centres to the contact point
};

ISOPACK_STAGE PairGeometry pair_geometry(Vec delta, double distance, double radius_i, double radius_j,
                                         double mass_i, double mass_j)
{
  PairGeometry g;
  const double radius_sum = radius_i + radius_j;
  const double mass_sum = mass_i + mass_j;
  // one division for 1/d, R* and m* (the inner loop is bound by divisions and square roots)
  const double inverse = 1.0 / (distance * radius_sum * mass_sum);
  g.overlap = radius_sum - distance;
  g.normal = (radius_sum * mass_sum * inverse) * delta;
  g.effective_radius = radius_i * radius_j * distance * mass_sum * inverse;
  g.effective_mass = mass_i * mass_j * distance * radius_sum * inverse;
  g.lever_i = radius_i - 0.5 * g.overlap;
  g.lever_j = radius_j - 0.5 * g.overlap;
  return g;
}

// L r, the relative velocity the cell's deformation imposes; L upper triangular in the Voigt order
// of LAMMPS's domain->h (xx, yy, zz, yz, xz, xy).
ISOPACK_STAGE Vec affine_velocity(const double *gradient, Vec delta)
{
  return {gradient[0] * delta.x + gradient[5] * delta.y + gradient[4] * delta.z,
          gradient[1] * delta.y + gradient[3] * delta.z, gradient[2] * delta.z};
}

// v_rel of the contact points, i relative to j: (v_i - v_j) + L r - (l_i w_i + l_j w_j) x n, so
// that a rigid motion of the pair gives 0.
ISOPACK_STAGE Vec contact_point_velocity(Vec centre_velocity, Vec affine, const PairGeometry &g, Vec spin_i,
                                         Vec spin_j)
{
  const Vec lever_spin = g.lever_i * spin_i + g.lever_j * spin_j;
  return (centre_velocity + affine) - cross(lever_spin, g.normal);
}

// (omega_i + omega_j).n / 2: the spin of the pair about n, which turns T (objectivity).
ISOPACK_STAGE double normal_spin(Vec spin_i, Vec spin_j, Vec normal)
{
  return 0.5 * dot(spin_i + spin_j, normal);
}

// Eqs. (1)-(2): N = (4/3) E* sqrt(R* h) h, K_N = 2 E* sqrt(R* h), K_T = 8 G* sqrt(R* h), sharing
// the square root.
struct HertzMindlin {
  double contact_radius;          // sqrt(R* h)
  double normal_force;            // N
  double normal_stiffness;        // K_N
  double tangential_stiffness;    // K_T
};

ISOPACK_STAGE HertzMindlin hertz_mindlin(double effective_modulus, double effective_shear_modulus,
                                         double effective_radius, double overlap)
{
  HertzMindlin h;
  h.contact_radius = std::sqrt(effective_radius * overlap);
  h.normal_force = (4.0 / 3.0) * effective_modulus * h.contact_radius * overlap;
  h.normal_stiffness = 2.0 * effective_modulus * h.contact_radius;
  h.tangential_stiffness = 8.0 * effective_shear_modulus * h.contact_radius;
  return h;
}

// Eqs. (3)-(4): N_v = -2 zeta sqrt(m* K_N) v_n (v_n > 0 when the grains separate).
ISOPACK_STAGE double viscous_force(double damping_ratio, double effective_mass, double normal_stiffness,
                                   double normal_velocity)
{
  const double root = std::sqrt(effective_mass * normal_stiffness);
  return damping_ratio > 0.0 ? -2.0 * damping_ratio * root * normal_velocity : 0.0;
}

// Stage 1, objectivity: T follows the contact. It is projected on the new tangent plane (tumbling of
// n), turned about n by the pair's spin angle (to first order: by atan(angle)), and its magnitude is
// restored; a T wholly along n is dropped. The magnitude factor 1/sqrt(1+e) is a short series when e
// is small, as it is at every quasistatic step (e ~ (rotation per step)^2), and exact otherwise.
// Without exact_scale the series serves every contact (the batch's first pass, which spares a square
// root and a division) and needs_exact_scale is set where it is not good enough.
template <bool exact_scale = true>
ISOPACK_STAGE Vec follow_contact(Vec tangential_force, Vec normal, double spin_angle, int &needs_exact_scale)
{
  const double magnitude_sq = dot(tangential_force, tangential_force);
  const double along_normal = dot(tangential_force, normal);
  const Vec projected = tangential_force - along_normal * normal;
  const Vec turned = projected + spin_angle * cross(normal, projected);
  // |turned|^2 = |T|^2 (1 - q)(1 + angle^2), q = (T.n)^2 / |T|^2
  const bool zero = magnitude_sq == 0.0;
  const double lost = along_normal * along_normal / (zero ? 1.0 : magnitude_sq);
  const double angle_sq = spin_angle * spin_angle;
  const double e = angle_sq - lost - lost * angle_sq;
  const double series = 1.0 - e * (0.5 - e * (0.375 - 0.3125 * e));
  const bool small = std::fabs(e) < 1e-3;
  const double scale = exact_scale ? (small ? series : 1.0 / std::sqrt(1.0 + e)) : series;
  needs_exact_scale |= !small;
  const bool gone = lost >= 1.0;
  return select(zero, tangential_force, select(gone, Vec{0.0, 0.0, 0.0}, scale * turned));
}

inline Vec follow_contact(Vec tangential_force, Vec normal, double spin_angle)
{
  int needs_exact_scale = 0;
  return follow_contact<true>(tangential_force, normal, spin_angle, needs_exact_scale);
}

// Stage 2, scale-down on unloading: T K_T / K_T,prev when K_T < K_T,prev (paper II: "T is scaled
// down in proportion with K_T when N decreases"). K_T,prev = 0 is a new contact: never scaled.
ISOPACK_STAGE Vec scale_down(Vec tangential_force, double tangential_stiffness, double previous_stiffness,
                             bool rescale)
{
  const bool unloading = rescale && tangential_stiffness < previous_stiffness;
  return select(unloading, (tangential_stiffness / previous_stiffness) * tangential_force, tangential_force);
}

// Stage 3, elastic increment: T - K_T v_t dt, v_t the tangential part of v_rel.
ISOPACK_STAGE Vec elastic_increment(Vec tangential_force, double tangential_stiffness, double dt,
                                    Vec relative_velocity, double normal_velocity, Vec normal)
{
  const Vec tangential_velocity = relative_velocity - normal_velocity * normal;
  return tangential_force - (tangential_stiffness * dt) * tangential_velocity;
}

// Stage 4, Coulomb: |T| <= mu max(load, 0), load = N (paper) or N + N_v (coulomb total).
ISOPACK_STAGE double coulomb_limit(double friction, double load)
{
  return friction * (load > 0.0 ? load : 0.0);
}

// Whether T exceeds the limit: the test of coulomb_cap, alone, for the batch's first pass, which
// spares the cap's square root and division where no contact slides (contact_batch.h).
ISOPACK_STAGE bool exceeds_coulomb_limit(Vec tangential_force, double limit)
{
  return dot(tangential_force, tangential_force) > limit * limit;
}

ISOPACK_STAGE Vec coulomb_cap(Vec tangential_force, double friction, double load, bool &sliding)
{
  const double limit = coulomb_limit(friction, load);
  const double magnitude_sq = dot(tangential_force, tangential_force);
  sliding = exceeds_coulomb_limit(tangential_force, limit);
  return select(sliding, (limit / std::sqrt(magnitude_sq)) * tangential_force, tangential_force);
}

ISOPACK_STAGE double coulomb_load(double normal_force, double viscous_force, bool coulomb_total)
{
  return coulomb_total ? normal_force + viscous_force : normal_force;
}

// F_i = (N + N_v) n + T, tau_i = -l_i n x T, tau_j = -l_j n x T.
ISOPACK_STAGE GrainLoads pair_loads(Vec normal, double total_normal_force, Vec tangential_force, double lever_i,
                                    double lever_j)
{
  const Vec normal_cross_tangential = cross(normal, tangential_force);
  return {total_normal_force * normal + tangential_force, -lever_i * normal_cross_tangential,
          -lever_j * normal_cross_tangential};
}

// ---------------------------------------------------------------- the scalar path

inline double hertz_force(double effective_modulus, double effective_radius, double overlap)
{
  return hertz_mindlin(effective_modulus, 0.0, effective_radius, overlap).normal_force;
}

inline double hertz_stiffness(double effective_modulus, double effective_radius, double overlap)
{
  return hertz_mindlin(effective_modulus, 0.0, effective_radius, overlap).normal_stiffness;
}

inline double mindlin_stiffness(double effective_shear_modulus, double effective_radius, double overlap)
{
  return hertz_mindlin(0.0, effective_shear_modulus, effective_radius, overlap).tangential_stiffness;
}

// Elastic energy of a contact: (2/5) N h + |T|^2 / (2 K_T).
inline double contact_energy(const ContactForce &force, double overlap)
{
  const double tangential_part = force.tangential_stiffness > 0.0
      ? dot(force.tangential_force, force.tangential_force) / (2.0 * force.tangential_stiffness)
      : 0.0;
  return 0.4 * force.normal_force * overlap + tangential_part;
}

// Kinematics of a touching pair (doc/model.md section 2); affine = L delta.
inline ContactState contact_state(Vec delta, double distance, const Grain &grain_i, const Grain &grain_j,
                                  Vec affine)
{
  const PairGeometry g = pair_geometry(delta, distance, grain_i.radius, grain_j.radius, grain_i.mass, grain_j.mass);
  ContactState state;
  state.overlap = g.overlap;
  state.normal = g.normal;
  state.effective_radius = g.effective_radius;
  state.effective_mass = g.effective_mass;
  state.lever_i = g.lever_i;
  state.lever_j = g.lever_j;
  state.relative_velocity = contact_point_velocity(grain_i.velocity - grain_j.velocity, affine, g, grain_i.spin,
                                                   grain_j.spin);
  state.normal_spin = normal_spin(grain_i.spin, grain_j.spin, g.normal);
  return state;
}

inline GrainLoads grain_loads(const ContactState &state, const ContactForce &force)
{
  return pair_loads(state.normal, force.normal_force + force.viscous_force, force.tangential_force, state.lever_i,
                    state.lever_j);
}

// Energy |T|^2/(2K_T) lost without work as K_T changed from `previous` to `now` and T from
// |T|^2 = carried_sq to scaled_sq (scale-down): the dissipation tally's share of stage 2.
inline double stiffness_loss(double carried_sq, double scaled_sq, double now, double previous)
{
  return (carried_sq * now - scaled_sq * previous) / (2.0 * now * previous);
}

// Power lost in the dashpot, -N_v v_n, and by sliding, -T.v_rel when positive (T is normal to n).
inline double dissipation_rate(const ContactForce &force, Vec relative_velocity, double normal_velocity)
{
  double rate = -force.viscous_force * normal_velocity;
  const double slip_power = -dot(force.tangential_force, relative_velocity);
  if (force.sliding && slip_power > 0.0) rate += slip_power;
  return rate;
}

// What one contact's update reads, for contact_stages.
struct ContactInput {
  double modulus, shear_modulus;            // E* and G* of the pair
  double effective_radius, overlap;         // R*, h
  double damping, effective_mass;           // fraction of critical, m*
  Vec relative_velocity, normal;            // at the contact point; n from j to i
  double spin_angle;                        // dt times the spin about n
  Vec tangential_force;                     // T carried from the last step
  double previous_stiffness;                // K_T of the last step
  double friction, dt;
};

// Each stage's result, for the callers that report more than the new T.
struct ContactStages {
  HertzMindlin elastic;
  double normal_velocity, viscous;          // v.n and N_v
  Vec carried, scaled;                      // T followed with the contact; then scaled down
  Vec tangential;                           // the new T (capped, or only tested: `sliding`)
  bool sliding;
};

// The stages of one contact update in their order (doc/model.md section 3, stages 1-4), written
// once: evaluate_contact below (the scalar path) and contact_batch.h's loop both call it. Without
// advance (LAMMPS's set-up force evaluation) T is that of the stored state, only capped. Without
// capped, the Coulomb cap is only tested (the batch's first pass).
template <bool exact_scale, bool advance, bool capped>
ISOPACK_STAGE ContactStages contact_stages(const ContactInput &in, bool rescale, bool coulomb_total,
                                           int &needs_exact_scale)
{
  ContactStages s;
  s.elastic = hertz_mindlin(in.modulus, in.shear_modulus, in.effective_radius, in.overlap);
  s.normal_velocity = dot(in.relative_velocity, in.normal);
  s.viscous = viscous_force(in.damping, in.effective_mass, s.elastic.normal_stiffness, s.normal_velocity);
  s.carried = follow_contact<exact_scale>(in.tangential_force, in.normal, advance ? in.spin_angle : 0.0,
                                          needs_exact_scale);
  s.scaled = advance ? scale_down(s.carried, s.elastic.tangential_stiffness, in.previous_stiffness, rescale)
                     : s.carried;
  Vec tangential = advance ? elastic_increment(s.scaled, s.elastic.tangential_stiffness, in.dt,
                                               in.relative_velocity, s.normal_velocity, in.normal)
                           : s.scaled;
  const double load = coulomb_load(s.elastic.normal_force, s.viscous, coulomb_total);
  if (capped) {
    tangential = coulomb_cap(tangential, in.friction, load, s.sliding);
  } else {
    s.sliding = exceeds_coulomb_limit(tangential, coulomb_limit(in.friction, load));
  }
  s.tangential = tangential;
  return s;
}

// One update of a contact (doc/model.md section 3, stages 1-4). With advance == false (LAMMPS's set-up
// force evaluation) the history is left as it is and the force is that of the stored state.
inline ContactForce evaluate_contact(const ContactCoefficients &coeff, const LawOptions &options,
                                     const ContactState &state, double dt, TangentialHistory &history,
                                     bool advance)
{
  const ContactInput in = {coeff.effective_modulus, coeff.effective_shear_modulus, state.effective_radius,
                           state.overlap, coeff.damping_ratio, state.effective_mass, state.relative_velocity,
                           state.normal, dt * state.normal_spin, history.tangential_force,
                           history.previous_tangential_stiffness, coeff.friction, dt};
  int needs_exact_scale = 0;
  const ContactStages s =
      advance ? contact_stages<true, true, true>(in, options.rescale, options.coulomb_total, needs_exact_scale)
              : contact_stages<true, false, true>(in, options.rescale, options.coulomb_total, needs_exact_scale);
  ContactForce force;
  force.contact_radius = s.elastic.contact_radius;
  force.normal_force = s.elastic.normal_force;
  force.normal_stiffness = s.elastic.normal_stiffness;
  force.tangential_stiffness = s.elastic.tangential_stiffness;
  force.viscous_force = s.viscous;
  const double normal_velocity = s.normal_velocity;
  const double carried_sq = advance && options.track_dissipation ? dot(s.carried, s.carried) : 0.0;
  force.stiffness_loss = carried_sq > 0.0 && history.previous_tangential_stiffness > 0.0
                             ? stiffness_loss(carried_sq, dot(s.scaled, s.scaled), force.tangential_stiffness,
                                              history.previous_tangential_stiffness)
                             : 0.0;
  const Vec tangential = s.tangential;
  force.sliding = s.sliding;
  force.tangential_force = tangential;

  if (advance) {
    history.tangential_force = tangential;
    history.previous_tangential_stiffness = force.tangential_stiffness;
  }
  force.dissipation_rate =
      options.track_dissipation ? dissipation_rate(force, state.relative_velocity, normal_velocity) : 0.0;
  return force;
}

}    // namespace isopack

#endif
