// SPDX-License-Identifier: GPL-2.0-only
// The equilibrium test of Agnolin & Roux, paper II section III A (doc/model.md section 5): a packing
// under prescribed diagonal stresses Sigma_alpha is in equilibrium when, all at once,
//   - every force coordinate on every grain is below eps_F = tol_F P a^2,
//   - every moment coordinate on every grain is below eps_F a,
//   - |sigma_alpha - Sigma_alpha| / Sigma_alpha < tol_S for every stress-controlled alpha (all three
//     in the paper; an axis whose strain is imposed has no target),
//   - the kinetic energy per grain (translational and rotational) is below eps_E = tol_E P a^3,
// with P the mean prescribed stress (or a reference pressure given when no axis is stress-controlled),
// a the mean diameter. Pure and header-only.
#ifndef ISOPACK_EQUILIBRIUM_TEST_H
#define ISOPACK_EQUILIBRIUM_TEST_H

#include <cmath>

namespace isopack {

struct EquilibriumTolerances {
  double force = 1e-4;     // tol_F, in units of P a^2 (moments: P a^3)
  double stress = 1e-4;    // tol_S, relative
  double energy = 1e-7;    // tol_E, in units of P a^3 per grain
};

// Global measurements of one state, already reduced over all ranks.
struct PackingMeasurement {
  double max_force = 0.0;                   // largest |F_i^alpha| over grains
  double max_moment = 0.0;                  // largest |M_i^alpha| over grains
  double stress[3] = {0.0, 0.0, 0.0};       // sigma_alpha (eq. 5), compression positive
  double target[3] = {0.0, 0.0, 0.0};       // Sigma_alpha > 0 where controlled
  bool controlled[3] = {true, true, true};  // the axes with a target stress
  double reference_pressure = 0.0;          // P when no axis is controlled (else unused)
  double kinetic_energy_per_grain = 0.0;    // translational + rotational
  double diameter = 0.0;                    // a, mean diameter
};

struct EquilibriumReport {
  double force_ratio = 0.0;     // max force / (P a^2)
  double moment_ratio = 0.0;    // max moment / (P a^3)
  double stress_error = 0.0;    // max_alpha |sigma - Sigma| / Sigma
  double energy_ratio = 0.0;    // kinetic energy per grain / (P a^3)
  bool force_ok = false, moment_ok = false, stress_ok = false, energy_ok = false;
  bool equilibrium() const { return force_ok && moment_ok && stress_ok && energy_ok; }
  // All criteria but the kinetic energy hold.
  bool static_criteria() const { return force_ok && moment_ok && stress_ok; }
};

// The larger of a and b, and NaN if either is NaN: std::max(0.0, NaN) is 0, which would let a NaN
// force or stress pass for zero (a NaN ratio then fails its criterion, as it must).
inline double max_or_nan(double a, double b)
{
  return (std::isnan(b) || b > a) ? b : a;
}

// P: the mean of the controlled targets, or the reference pressure when none is controlled.
inline double reference_pressure(const double target[3], const bool controlled[3], double reference)
{
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k < 3; k++)
    if (controlled[k]) {
      sum += target[k];
      count++;
    }
  return count > 0 ? sum / count : reference;
}

inline double mean_target(const PackingMeasurement &m)
{
  return reference_pressure(m.target, m.controlled, m.reference_pressure);
}

inline double relative_stress_error(const PackingMeasurement &m)
{
  double error = 0.0;
  for (int k = 0; k < 3; k++)
    if (m.controlled[k]) error = max_or_nan(error, std::fabs(m.stress[k] - m.target[k]) / m.target[k]);
  return error;
}

inline EquilibriumReport assess_equilibrium(const PackingMeasurement &m, const EquilibriumTolerances &tol)
{
  const double pressure = mean_target(m);
  const double force_unit = pressure * m.diameter * m.diameter;
  const double moment_unit = force_unit * m.diameter;
  EquilibriumReport report;
  report.force_ratio = m.max_force / force_unit;
  report.moment_ratio = m.max_moment / moment_unit;
  report.stress_error = relative_stress_error(m);
  report.energy_ratio = m.kinetic_energy_per_grain / moment_unit;
  report.force_ok = report.force_ratio < tol.force;
  report.moment_ok = report.moment_ratio < tol.force;
  report.stress_ok = report.stress_error < tol.stress;
  report.energy_ok = report.energy_ratio < tol.energy;
  return report;
}

// Free spin (doc/model.md section 5): a rattler keeps the spin it had in the gas forever,
// since nothing exerts a torque on it, and so does a grain spinning about its contact normals, or
// any grain of a frictionless packing. When the force, moment and stress criteria hold and the
// translational kinetic energy alone meets the energy criterion, every remaining spin meets a
// moment below eps_F a: it is spin that nothing opposes and that moves nothing. It is then
// released (set to zero) -- only at that moment, never while the packing is out of equilibrium.
inline bool release_free_spin(const EquilibriumReport &report, double translational_energy_ratio,
                              const EquilibriumTolerances &tol)
{
  return report.static_criteria() && !report.energy_ok && translational_energy_ratio < tol.energy;
}

}    // namespace isopack

#endif
