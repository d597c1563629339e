// Equations of motion of the sides of a stress-controlled periodic cell (physics.md section 2),
// used by fix press/quasistatic (doc/fix_press_quasistatic.md). Pure and header-only.
//
// The law is first order in the strain: along each axis the strain rate makes the stress error
// relax in a time T_alpha set by the packing itself,
//     de_alpha/dt = (sigma_alpha - Sigma_alpha) / (B_alpha T_alpha),   T_alpha = c_T sqrt(m / (a B_alpha)),
// clamped to |de_alpha/dt| <= I_max sqrt(a P / m) (eq. 10). B_alpha is the affine stiffness of the
// contact network along alpha (the stress change per unit strain when the whole cell strains
// isotropically), so that in the affine approximation sigma - Sigma decays as exp(-t/T_alpha) at
// any pressure: a grain-scale time sqrt(m/(a B)) (about the contact time of the binary collision) is
// the only time scale of the law, and c_T is dimensionless. Without contacts (a gas) B = 0 and the
// cell moves at the rate cap. Strain rates are positive in extension; stresses are compression positive.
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
    const double root = std::sqrt(effective_radius * overlap);
    for (int k = 0; k < 3; k++) stiffness_weight[k] += weight * root * distance * distance * normal[k] * normal[k];
    virial_weight += weight * root * overlap * distance;
    contacts += weight;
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
  double relaxation = 2.0;    // c_T: stress relaxation time in units of sqrt(m/(a B))
  double imax = 1e-3;         // inertia-number cap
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

// Strain rate of one axis for the next step. dt bounds the relaxation time from below (T >= dt),
// so that one step never goes beyond the target in the affine approximation.
inline double controlled_strain_rate(double stress, double target, double stiffness, double pressure,
                                     double diameter, double mass, double dt, const CellParameters &params)
{
  const double cap = strain_rate_cap(params.imax, pressure, diameter, mass);
  const double error = stress - target;
  if (stiffness <= 0.0) return error > 0.0 ? cap : (error < 0.0 ? -cap : 0.0);
  const double relaxation_time = std::max(params.relaxation * std::sqrt(mass / (diameter * stiffness)), dt);
  const double rate = error / (stiffness * relaxation_time);
  return std::clamp(rate, -cap, cap);
}

// New side length after one step at a constant strain rate: dL/dt = rate L.
inline double advance_length(double length, double strain_rate, double dt)
{
  return length * std::exp(strain_rate * dt);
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
