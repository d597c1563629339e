// SPDX-License-Identifier: GPL-2.0-only
// Equations of motion of the sides of a stress-controlled periodic cell (doc/model.md section 4),
// used by fix press/quasistatic (doc/fix_press_quasistatic.md). Pure and header-only.
//
// Along each axis alpha the strain rate e_alpha (extension positive; stresses compression positive)
// follows a damped second-order law: it relaxes, in a response time T_r, towards the rate that
// would bring the stress to its target in a time T,
//     T_r de_alpha/dt = clamp((sigma_alpha - Sigma_alpha) / (B_alpha T), +-e_max) - e_alpha,
//     T = c_T t_alpha,  T_r = c_r t_alpha,  t_alpha = sqrt(m / (a B_alpha)),
//     |e_alpha| <= e_max = I_max sqrt(a P / m)  (eq. 10, a hard clamp at every step),
// with B_alpha the affine stiffness of the contact network along alpha (the stress change per unit
// isotropic strain, estimated from the contacts, see AffineStiffnessSums), never less than P (the
// bulk modulus of a gas is of order P). In the affine approximation sigma - Sigma obeys
// T_r T x'' + T x' + x = 0: c_T = 4 c_r is critical damping, and the only time scale is the grain-scale
// time t_alpha (about a binary contact duration), so c_T and c_r are dimensionless and no gain depends
// on the pressure. The response time T_r keeps the law stable against the viscous stress its own
// rate creates in the contacts (-eta e), which a first-order law would feed back step by step.
#ifndef ISOPACK_CELL_CONTROLLER_H
#define ISOPACK_CELL_CONTROLLER_H

#include <algorithm>
#include <cmath>

namespace isopack {

// Sums over contacts from which the affine stiffness follows, for Hertz contacts (eq. 1):
// K_N = 2E* sqrt(R* h) and N = (4/3) E* sqrt(R*) h^{3/2}. E* cancels once it is fitted to the
// measured contact virial, so the estimate needs geometry only (any Hertz pair style).
struct AffineStiffnessSums {
  double stiffness_weight[3] = {0.0, 0.0, 0.0};    // sum sqrt(R* h) d^2 n_alpha^2   (K_N d^2 n_alpha^2 / 2E*)
  double virial_weight = 0.0;                      // sum sqrt(R*) h^{3/2} d          (N d / (4/3 E*))
  double contacts = 0.0;                           // number of overlapping pairs

  // One overlapping pair: overlap h > 0, centre distance d, unit normal n, effective radius R*.
  // weight is 1, or 1/2 for a pair seen by two ranks.
  void add_contact(double overlap, double distance, const double normal[3], double effective_radius,
                   double weight = 1.0)
  {
    add_contact_radius(std::sqrt(effective_radius * overlap), overlap, distance, normal, weight);
  }

  // The same, given Hertz's contact radius sqrt(R* h) (the pair style has it already).
  void add_contact_radius(double contact_radius, double overlap, double distance, const double normal[3],
                          double weight = 1.0)
  {
    const double weighted_radius = weight * contact_radius;
    for (int k = 0; k < 3; k++) stiffness_weight[k] += stiffness_term(weighted_radius, distance, normal[k]);
    virial_weight += virial_term(weighted_radius, overlap, distance);
    contacts += weight;
  }
  // One contact's terms, weighted_radius = weight x sqrt(R* h). Apart from the sums, so that the pair
  // style's batch can compute them in a vectorised loop and add them in contact order (the same bits).
  static double stiffness_term(double weighted_radius, double distance, double normal_component)
  {
    return weighted_radius * distance * distance * normal_component * normal_component;
  }
  static double virial_term(double weighted_radius, double overlap, double distance)
  {
    return weighted_radius * overlap * distance;
  }
};

// B_alpha = sum_beta C_alpha,beta with C = (1/Omega) sum K_N d^2 n_alpha^2 n_beta^2, the affine,
// normal-only stiffness; contact_pressure_trace = sigma^c_11 + sigma^c_22 + sigma^c_33 = W/Omega.
// Tensile or vanishing contact stress gives zero stiffness (a gas for the controller).
inline void affine_stiffness(const AffineStiffnessSums &sums, double contact_pressure_trace, double stiffness[3])
{
  for (int k = 0; k < 3; k++) stiffness[k] = 0.0;
  if (sums.virial_weight <= 0.0 || contact_pressure_trace <= 0.0) return;
  const double fitted = 1.5 * contact_pressure_trace / sums.virial_weight;    // 2E*/Omega
  for (int k = 0; k < 3; k++) stiffness[k] = fitted * sums.stiffness_weight[k];
}

struct CellParameters {
  double relaxation = 4.0;    // c_T: stress relaxation time in units of sqrt(m/(a B))
  double response = 1.0;      // c_r: response time of the strain rate, same units
  double imax = 1e-3;         // inertia-number cap
  double integral = 0.0;      // c_i: integral time of the stress error, same units (0: no integral action)
};

// |de/dt| <= I_max sqrt(a P / m), with P the imposed (mean) pressure.
inline double strain_rate_cap(double imax, double pressure, double diameter, double mass)
{
  return imax * std::sqrt(pressure * diameter / mass);
}

// Inertia number of a strain rate (eq. 10).
inline double inertia_number(double strain_rate, double pressure, double diameter, double mass)
{
  return std::fabs(strain_rate) * std::sqrt(mass / (diameter * pressure));
}

// Strain rate of one axis for the next step, from the rate of the last step. The time step bounds
// T from below by dt and T_r by 2 dt, the limits of stability of the explicit update.
//
// Integral action (error_integral given and c_i > 0): the rate the law wants is that of the error
// plus its integral y over T_i = c_i t_alpha, so that an axis that must keep moving (the lateral
// sides of a triaxial test, opening as the axial one shortens) holds its stress without the steady
// error B T e_needed that the proportional law needs to move. In the affine approximation the loop
// is then T T_r T_i s^3 + T T_i s^2 + T_i s + 1 = 0, stable for T_i > T_r (Routh-Hurwitz); y grows
// only while the wanted rate is within the cap (no wind-up).
inline double controlled_strain_rate(double previous_rate, double stress, double target, double stiffness,
                                     double pressure, double diameter, double mass, double dt,
                                     const CellParameters &params, double *error_integral = nullptr)
{
  const double cap = strain_rate_cap(params.imax, pressure, diameter, mass);
  const double modulus = std::max(stiffness, pressure);
  const double grain_time = std::sqrt(mass / (diameter * modulus));
  const double relaxation_time = std::max(params.relaxation * grain_time, dt);
  const double response_time = std::max(params.response * grain_time, 2.0 * dt);
  double error = stress - target;
  if (error_integral && params.integral > 0.0) {
    const double integral_time = std::max(params.integral * grain_time, dt);
    if (std::fabs(error + *error_integral / integral_time) < cap * modulus * relaxation_time)
      *error_integral += error * dt;
    error += *error_integral / integral_time;
  }
  const double wanted = std::clamp(error / (modulus * relaxation_time), -cap, cap);
  const double rate = previous_rate + (dt / response_time) * (wanted - previous_rate);
  return std::clamp(rate, -cap, cap);
}

// New side length after one step at a constant strain rate: dL/dt = rate L.
inline double advance_length(double length, double strain_rate, double dt)
{
  return length * std::exp(strain_rate * dt);
}

// ---- Mixed control and the cell's shape (doc/fix_press_quasistatic.md, "Mixed control") ----

// How one diagonal component of the strain rate is set: by the stress law above, by an imposed
// inertia number, or held at zero (an oedometric lateral axis).
enum class AxisControl { stress, rate, fixed };

// An imposed inertia number I as a strain rate: e = I sqrt(a P_ref / m) (eq. 10 read backwards).
inline double imposed_strain_rate(double inertia, double pressure, double diameter, double mass)
{
  return inertia * std::sqrt(pressure * diameter / mass);
}

// LAMMPS's cell: edge vectors A = (lx, 0, 0), B = (xy, ly, 0), C = (xz, yz, lz), the shape matrix
// h upper triangular. Tilts in LAMMPS's Voigt order: yz, xz, xy.
struct CellShape {
  double length[3] = {0.0, 0.0, 0.0};
  double tilt[3] = {0.0, 0.0, 0.0};
};
enum TiltIndex { YZ = 0, XZ = 1, XY = 2 };

// The affine velocity gradient L, upper triangular like h: its diagonal (the strain rates) and
// its off-diagonal terms shear[YZ] = dv_y/dz, shear[XZ] = dv_x/dz, shear[XY] = dv_x/dy.
struct VelocityGradient {
  double rate[3] = {0.0, 0.0, 0.0};
  double shear[3] = {0.0, 0.0, 0.0};
};

// dh/dt of the tilts, given the rates of the lengths that are published (length_rate) and L's
// off-diagonal terms, chosen so that (dh/dt) h^-1 -- what a pair style reads from LAMMPS's
// domain->h_rate and h_inv -- has exactly those off-diagonal terms: dh/dt = L h with
// L_aa = length_rate_a / l_a.
inline void tilt_rates(const CellShape &shape, const double length_rate[3], const double shear[3], double rates[3])
{
  const double stretch_x = length_rate[0] / shape.length[0];
  const double stretch_y = length_rate[1] / shape.length[1];
  rates[YZ] = stretch_y * shape.tilt[YZ] + shear[YZ] * shape.length[2];
  rates[XZ] = stretch_x * shape.tilt[XZ] + shear[XY] * shape.tilt[YZ] + shear[XZ] * shape.length[2];
  rates[XY] = stretch_x * shape.tilt[XY] + shear[XY] * shape.length[1];
}

// One step of dh/dt = L h at constant L. The lengths are exact (advance_length); each tilt obeys
// dt_i/dt = L_aa t_i + s_i(t), integrated as t_i e^{L_aa dt} + s_i(mid-step) dt, second order in dt.
// yz first, since xz's source holds it.
inline CellShape advance_shape(const CellShape &shape, const VelocityGradient &gradient, double dt)
{
  CellShape next;
  double middle[3];
  for (int k = 0; k < 3; k++) {
    next.length[k] = advance_length(shape.length[k], gradient.rate[k], dt);
    middle[k] = advance_length(shape.length[k], gradient.rate[k], 0.5 * dt);
  }
  const double growth_x = std::exp(gradient.rate[0] * dt), growth_y = std::exp(gradient.rate[1] * dt);
  const double half_x = std::exp(0.5 * gradient.rate[0] * dt), half_y = std::exp(0.5 * gradient.rate[1] * dt);
  next.tilt[YZ] = shape.tilt[YZ] * growth_y + gradient.shear[YZ] * middle[2] * half_y * dt;
  const double middle_yz = 0.5 * (shape.tilt[YZ] + next.tilt[YZ]);
  next.tilt[XZ] = shape.tilt[XZ] * growth_x +
      (gradient.shear[XY] * middle_yz + gradient.shear[XZ] * middle[2]) * half_x * dt;
  next.tilt[XY] = shape.tilt[XY] * growth_x + gradient.shear[XY] * middle[1] * half_x * dt;
  return next;
}

// The flip of a periodic cell whose tilt passed half a side (LAMMPS's fix deform, "flip yes"): the
// same lattice described by other edge vectors, C -/+ B when |yz| > ly/2 (which moves xz by -/+ xy),
// C -/+ A when |xz| > lx/2, B -/+ A when |xy| > lx/2. change[k] is the number of edges added to
// tilt k (+1, -1 or 0), in the form Domain::image_flip(xy, xz, yz) takes.
struct TiltFlip {
  bool any = false;
  int change[3] = {0, 0, 0};
  CellShape shape;
};

inline int flip_direction(double tilt, double length)
{
  return tilt < -0.5 * length ? 1 : (tilt > 0.5 * length ? -1 : 0);
}

inline TiltFlip flip_tilts(const CellShape &shape)
{
  TiltFlip flip;
  flip.shape = shape;
  double *tilt = flip.shape.tilt;
  flip.change[YZ] = flip_direction(tilt[YZ], shape.length[1]);
  tilt[YZ] += flip.change[YZ] * shape.length[1];
  tilt[XZ] += flip.change[YZ] * tilt[XY];
  flip.change[XZ] = flip_direction(tilt[XZ], shape.length[0]);
  tilt[XZ] += flip.change[XZ] * shape.length[0];
  flip.change[XY] = flip_direction(tilt[XY], shape.length[0]);
  tilt[XY] += flip.change[XY] * shape.length[0];
  flip.any = flip.change[YZ] != 0 || flip.change[XZ] != 0 || flip.change[XY] != 0;
  return flip;
}

// Watches the contact network during a decompression. The network carries the load while the
// coordination number z = 2 N_c / n (overlapping pairs) is at least `rigid_coordination`; it is
// lost when z falls below `gas_coordination` while the cell extends: most contacts have opened and
// the packing is a gas. The gap between the two thresholds keeps one loss from being reported
// many times; the watch is armed again once the network is rigid again.
struct NetworkWatch {
  double rigid_coordination = 3.0;
  double gas_coordination = 1.0;
  bool carrying = false;

  // Returns true when the network has just been lost.
  bool update(double coordination, bool extending)
  {
    if (coordination >= rigid_coordination) {
      carrying = true;
      return false;
    }
    if (carrying && extending && coordination < gas_coordination) {
      carrying = false;
      return true;
    }
    return false;
  }
};

}    // namespace isopack

#endif
