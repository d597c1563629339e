// The contact law of Agnolin & Roux (paper II, eqs. 1-4; doc/model.md sections 2-3):
// Hertz normal force, normal viscous damping at a fixed fraction of critical, the tangent Mindlin
// stiffness with scale-down on unloading, objectivity and Coulomb friction.
//
// Pure and header-only: state in, force and new state out. No LAMMPS dependency, no virtual
// dispatch; the pair style gran/hertz/mindlin calls evaluate_contact() in its inner loop and the
// unit tests call it directly.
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

// Kinematics of a touching pair. delta = x_i - x_j (minimum image), distance = |delta| < R_i + R_j,
// affine_velocity = L delta, the relative velocity the cell's deformation imposes (doc/model.md section 2).
// The contact point lies in the middle of the overlap, so a rigid motion of the pair gives v_rel = 0.
inline ContactState contact_state(Vec delta, double distance, const Grain &grain_i, const Grain &grain_j,
                                  Vec affine_velocity)
{
  ContactState state;
  const double radius_sum = grain_i.radius + grain_j.radius;
  const double mass_sum = grain_i.mass + grain_j.mass;
  // one division for 1/d, R* and m* (the inner loop is bound by divisions and square roots)
  const double inverse = 1.0 / (distance * radius_sum * mass_sum);
  state.overlap = radius_sum - distance;
  state.normal = (radius_sum * mass_sum * inverse) * delta;
  state.effective_radius = grain_i.radius * grain_j.radius * distance * mass_sum * inverse;
  state.effective_mass = grain_i.mass * grain_j.mass * distance * radius_sum * inverse;
  state.lever_i = grain_i.radius - 0.5 * state.overlap;
  state.lever_j = grain_j.radius - 0.5 * state.overlap;
  const Vec lever_spin = state.lever_i * grain_i.spin + state.lever_j * grain_j.spin;
  state.relative_velocity =
      (grain_i.velocity - grain_j.velocity) + affine_velocity - cross(lever_spin, state.normal);
  state.normal_spin = 0.5 * dot(grain_i.spin + grain_j.spin, state.normal);
  return state;
}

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

inline double hertz_force(double effective_modulus, double effective_radius, double overlap)
{
  return (4.0 / 3.0) * effective_modulus * std::sqrt(effective_radius * overlap) * overlap;
}

inline double hertz_stiffness(double effective_modulus, double effective_radius, double overlap)
{
  return 2.0 * effective_modulus * std::sqrt(effective_radius * overlap);
}

inline double mindlin_stiffness(double effective_shear_modulus, double effective_radius, double overlap)
{
  return 8.0 * effective_shear_modulus * std::sqrt(effective_radius * overlap);
}

// Elastic energy of a contact: (2/5) N h + |T|^2 / (2 K_T).
inline double contact_energy(const ContactForce &force, double overlap)
{
  const double tangential_part = force.tangential_stiffness > 0.0
      ? dot(force.tangential_force, force.tangential_force) / (2.0 * force.tangential_stiffness)
      : 0.0;
  return 0.4 * force.normal_force * overlap + tangential_part;
}

// Stage 1, objectivity: T follows the contact. It is projected on the new tangent plane (tumbling of
// n), turned about n by the pair's spin angle (to first order: by atan(angle)), and its magnitude is
// restored. The magnitude factor 1/sqrt(1+e) is a short series when e is small, as it is at every
// quasistatic step (e ~ (rotation per step)^2), and exact otherwise.
inline Vec follow_contact(Vec tangential_force, Vec normal, double spin_angle)
{
  const double magnitude_sq = dot(tangential_force, tangential_force);
  if (magnitude_sq == 0.0) return tangential_force;
  const double along_normal = dot(tangential_force, normal);
  const Vec projected = tangential_force - along_normal * normal;
  const Vec turned = projected + spin_angle * cross(normal, projected);
  // |turned|^2 = |T|^2 (1 - q)(1 + angle^2), q = (T.n)^2 / |T|^2
  const double lost = along_normal * along_normal / magnitude_sq;
  if (lost >= 1.0) return {0.0, 0.0, 0.0};
  const double angle_sq = spin_angle * spin_angle;
  const double e = angle_sq - lost - lost * angle_sq;
  const double scale = std::fabs(e) < 1e-3 ? 1.0 - e * (0.5 - e * (0.375 - 0.3125 * e)) : 1.0 / std::sqrt(1.0 + e);
  return scale * turned;
}

// Force on i (on j: its opposite) and torques on both grains: tau = -lever n x T.
struct GrainLoads {
  Vec force_on_i;
  Vec torque_on_i;
  Vec torque_on_j;
};

inline GrainLoads grain_loads(const ContactState &state, const ContactForce &force)
{
  const Vec normal_cross_tangential = cross(state.normal, force.tangential_force);
  return {(force.normal_force + force.viscous_force) * state.normal + force.tangential_force,
          -state.lever_i * normal_cross_tangential, -state.lever_j * normal_cross_tangential};
}

// One update of a contact (doc/model.md section 3, stages 1-4). With advance == false (LAMMPS's set-up
// force evaluation) the history is left as it is and the force is that of the stored state.
inline ContactForce evaluate_contact(const ContactCoefficients &coeff, const LawOptions &options,
                                     const ContactState &state, double dt, TangentialHistory &history,
                                     bool advance)
{
  ContactForce force;
  const double overlap = state.overlap;
  // hertz_force, hertz_stiffness and mindlin_stiffness, sharing one square root
  const double root_overlap_radius = std::sqrt(state.effective_radius * overlap);
  force.contact_radius = root_overlap_radius;
  force.normal_force = (4.0 / 3.0) * coeff.effective_modulus * root_overlap_radius * overlap;
  force.normal_stiffness = 2.0 * coeff.effective_modulus * root_overlap_radius;
  force.tangential_stiffness = 8.0 * coeff.effective_shear_modulus * root_overlap_radius;

  const double normal_velocity = dot(state.relative_velocity, state.normal);
  force.viscous_force = coeff.damping_ratio > 0.0
      ? -2.0 * coeff.damping_ratio * std::sqrt(state.effective_mass * force.normal_stiffness) * normal_velocity
      : 0.0;

  Vec tangential = history.tangential_force;
  force.stiffness_loss = 0.0;
  if (advance) {
    tangential = follow_contact(tangential, state.normal, dt * state.normal_spin);
    const double previous_stiffness = history.previous_tangential_stiffness;
    const double carried_sq = options.track_dissipation ? dot(tangential, tangential) : 0.0;
    if (options.rescale && force.tangential_stiffness < previous_stiffness)
      tangential = (force.tangential_stiffness / previous_stiffness) * tangential;
    if (carried_sq > 0.0 && previous_stiffness > 0.0)
      force.stiffness_loss = (carried_sq * force.tangential_stiffness - dot(tangential, tangential) * previous_stiffness) /
          (2.0 * force.tangential_stiffness * previous_stiffness);
    const Vec tangential_velocity = state.relative_velocity - normal_velocity * state.normal;
    tangential = tangential - (force.tangential_stiffness * dt) * tangential_velocity;
  } else {
    tangential = follow_contact(tangential, state.normal, 0.0);
  }

  const double load = options.coulomb_total ? force.normal_force + force.viscous_force : force.normal_force;
  const double limit = coeff.friction * (load > 0.0 ? load : 0.0);
  const double magnitude_sq = dot(tangential, tangential);
  force.sliding = magnitude_sq > limit * limit;
  if (force.sliding) tangential = (limit / std::sqrt(magnitude_sq)) * tangential;
  force.tangential_force = tangential;

  if (advance) {
    history.tangential_force = tangential;
    history.previous_tangential_stiffness = force.tangential_stiffness;
  }

  force.dissipation_rate = 0.0;
  if (options.track_dissipation) {
    force.dissipation_rate = -force.viscous_force * normal_velocity;
    const double slip_power = -dot(tangential, state.relative_velocity);    // T is normal to n
    if (force.sliding && slip_power > 0.0) force.dissipation_rate += slip_power;
  }
  return force;
}

}    // namespace isopack

#endif
