// SPDX-License-Identifier: GPL-2.0-only
// Measurements on a granular packing (doc/model.md section 6; paper II eqs. 7, 11-13):
// solid fraction, coordination numbers, rattlers, force moments Z(2), Z(5/3), Z~(5/3), friction
// mobilisation M1, M2, elastic energy, and the pressure predicted by eq. (7).
//
// Pure and header-only. Every average is built from additive sums, so a parallel caller adds the
// sums of its ranks (MPI_Allreduce) between the stages:
//   1. GrainSums and ContactMoments over grains and force-carrying contacts;
//   2. Mobilisation, which needs the global <N> of stage 1;
//   3. packing_metrics() turns the global sums into the reported vector.
// measure_packing() runs the three stages on one process, for tests and serial use.
#ifndef ISOPACK_PACKING_METRICS_H
#define ISOPACK_PACKING_METRICS_H

#include <array>
#include <cmath>
#include <vector>

namespace isopack {

// One contact as the measurements see it.
struct ContactSample {
  double normal_force;            // N, elastic (eq. 1)
  double tangential_magnitude;    // |T|
  double overlap;                 // h
  double tangential_stiffness;    // K_T(h)
  double energy;                  // w_c = (2/5) N h + |T|^2 / (2 K_T)
  bool sliding;
};

// Force-carrying: the elastic normal force exceeds the threshold (doc/model.md section 6).
inline bool force_carrying(const ContactSample &contact, double threshold)
{
  return contact.normal_force > threshold;
}

// Ratio alpha_T = K_T/K_N of one contact, with K_N = (3/2) N/h (eq. 2). For identical materials it
// is (2 - 2 nu)/(2 - nu); taking it per contact keeps eq. (13) right for mixed materials too.
inline double stiffness_ratio(const ContactSample &contact)
{
  const double normal_stiffness = 1.5 * contact.normal_force / contact.overlap;
  return contact.tangential_stiffness / normal_stiffness;
}

inline double friction_ratio(const ContactSample &contact)
{
  return contact.normal_force > 0.0 ? contact.tangential_magnitude / contact.normal_force : 0.0;
}

// Sums over the grains of the measured group.
struct GrainSums {
  enum { count, rattlers, solid_volume, diameter, reduced_modulus, kinetic_virial, size };
  std::array<double, size> value{};
  // rattler: no force-carrying contact. reduced_modulus: E~ = E/(1 - nu^2) of the grain's material.
  // kinetic_virial: m |v|^2, the kinetic part of trace(sigma) Omega (eq. 5).
  void add(double radius, bool rattler, double reduced_modulus_of_grain, double kinetic_virial_of_grain)
  {
    value[count] += 1.0;
    value[rattlers] += rattler ? 1.0 : 0.0;
    value[solid_volume] += (4.0 / 3.0) * M_PI * radius * radius * radius;
    value[diameter] += 2.0 * radius;
    value[reduced_modulus] += reduced_modulus_of_grain;
    value[kinetic_virial] += kinetic_virial_of_grain;
  }
};

// Stage 1: sums over contacts. Energy and the contact virial run over all contacts; the force
// moments over force-carrying ones only.
struct ContactMoments {
  enum {
    carrying,             // N_c
    force,                // sum N
    force_sq,             // sum N^2
    force_53,             // sum N^(5/3)
    force_53_friction,    // sum N^(5/3) (1 + 5 r_TN^2 / (6 alpha_T))   (eq. 13)
    sliding,              // force-carrying contacts at the Coulomb limit
    overlap_32,           // sum h^(3/2)
    energy,               // sum w_c, all contacts
    contact_virial,       // sum (N + N_v) d, all contacts: F.r with r = d n (T is normal to n)
    size
  };
  std::array<double, size> value{};

  void add_contact(const ContactSample &contact, double threshold)
  {
    value[energy] += contact.energy;
    if (!force_carrying(contact, threshold)) return;
    const double n = contact.normal_force;
    const double r = friction_ratio(contact);
    const double n53 = std::cbrt(n * n * n * n * n);
    value[carrying] += 1.0;
    value[force] += n;
    value[force_sq] += n * n;
    value[force_53] += n53;
    value[force_53_friction] += n53 * (1.0 + 5.0 * r * r / (6.0 * stiffness_ratio(contact)));
    value[sliding] += contact.sliding ? 1.0 : 0.0;
    value[overlap_32] += contact.overlap * std::sqrt(contact.overlap);
  }
  void add_virial(double total_normal_force, double distance)
  {
    value[contact_virial] += total_normal_force * distance;
  }
  double mean_force() const { return value[carrying] > 0.0 ? value[force] / value[carrying] : 0.0; }
};

// Stage 2: friction mobilisation |T|/N above and below the global <N> (force-carrying contacts).
struct Mobilisation {
  enum { above_count, above_ratio, below_count, below_ratio, size };
  std::array<double, size> value{};
  void add_contact(const ContactSample &contact, double threshold, double mean_force)
  {
    if (!force_carrying(contact, threshold)) return;
    if (contact.normal_force > mean_force) {
      value[above_count] += 1.0;
      value[above_ratio] += friction_ratio(contact);
    } else if (contact.normal_force < mean_force) {
      value[below_count] += 1.0;
      value[below_ratio] += friction_ratio(contact);
    }
  }
};

// The global vector of compute packing, 1-based index = enum value + 1 (doc/compute_packing.md).
struct PackingMetrics {
  enum {
    solid_fraction,           // 1  Phi
    coordination,             // 2  z = 2 N_c / n
    backbone_coordination,    // 3  z* = z / (1 - x0)
    rattler_fraction,         // 4  x0
    carrying_contacts,        // 5  N_c
    mean_normal_force,        // 6  <N>
    z2,                       // 7  Z(2) = <N^2>/<N>^2   (eq. 11)
    z53,                      // 8  Z(5/3)
    z53_tilde,                // 9  Z~(5/3)              (eq. 13)
    m1,                       // 10 M1 = <|T|/N>, N > <N>
    m2,                       // 11 M2 = <|T|/N>, N < <N>
    sliding_fraction,         // 12 sliding among force-carrying contacts
    energy_per_grain,         // 13 w
    reduced_energy,           // 14 w~ = w / (E~ a^3)
    pressure_eq7,             // 15 z Phi <N> / (pi a^2)  (eq. 7)
    pressure,                 // 16 (sum F.r + sum m v^2) / (3 Omega)  (eq. 5)
    threshold,                // 17 force threshold used
    kappa,                    // 18 (E~/P)^(2/3) with P of entry 16  (eq. 6)
    grains,                   // 19 n
    rattlers,                 // 20 number of rattlers
    overlap_32,               // 21 <h^(3/2)> / a^(3/2)
    eq12_energy,              // 22 w~ predicted by eq. (12) from entries 1, 2, 9, 18
    size
  };
  std::array<double, size> value{};
};

// Pressure of the cell from the sums (eq. 5, trace / 3).
inline double measured_pressure(const GrainSums &grains, const ContactMoments &contacts, double cell_volume)
{
  return (contacts.value[ContactMoments::contact_virial] + grains.value[GrainSums::kinetic_virial]) /
      (3.0 * cell_volume);
}

// Stage 3. a is the mean diameter of the group, E~ the mean over its grains.
inline PackingMetrics packing_metrics(const GrainSums &grains, const ContactMoments &contacts,
                                      const Mobilisation &mobilisation, double cell_volume,
                                      double threshold)
{
  using M = PackingMetrics;
  using C = ContactMoments;
  PackingMetrics out;
  auto &v = out.value;
  const auto &g = grains.value;
  const auto &c = contacts.value;
  const auto &mob = mobilisation.value;
  const double n = g[GrainSums::count];
  if (n <= 0.0) return out;
  const double a = g[GrainSums::diameter] / n;
  const double reduced_modulus = g[GrainSums::reduced_modulus] / n;
  const double nc = c[C::carrying];
  const double mean_n = contacts.mean_force();

  v[M::solid_fraction] = g[GrainSums::solid_volume] / cell_volume;
  v[M::coordination] = 2.0 * nc / n;
  v[M::rattler_fraction] = g[GrainSums::rattlers] / n;
  v[M::backbone_coordination] =
      g[GrainSums::rattlers] < n ? 2.0 * nc / (n - g[GrainSums::rattlers]) : 0.0;
  v[M::carrying_contacts] = nc;
  v[M::mean_normal_force] = mean_n;
  if (nc > 0.0 && mean_n > 0.0) {
    v[M::z2] = (c[C::force_sq] / nc) / (mean_n * mean_n);
    const double mean_n53 = std::cbrt(mean_n * mean_n * mean_n * mean_n * mean_n);
    v[M::z53] = (c[C::force_53] / nc) / mean_n53;
    v[M::z53_tilde] = (c[C::force_53_friction] / nc) / mean_n53;
    v[M::sliding_fraction] = c[C::sliding] / nc;
    v[M::overlap_32] = (c[C::overlap_32] / nc) / (a * std::sqrt(a));
  }
  if (mob[Mobilisation::above_count] > 0.0)
    v[M::m1] = mob[Mobilisation::above_ratio] / mob[Mobilisation::above_count];
  if (mob[Mobilisation::below_count] > 0.0)
    v[M::m2] = mob[Mobilisation::below_ratio] / mob[Mobilisation::below_count];
  v[M::energy_per_grain] = c[C::energy] / n;
  v[M::reduced_energy] = v[M::energy_per_grain] / (reduced_modulus * a * a * a);
  v[M::pressure_eq7] = v[M::coordination] * v[M::solid_fraction] * mean_n / (M_PI * a * a);
  v[M::pressure] = measured_pressure(grains, contacts, cell_volume);
  v[M::threshold] = threshold;
  v[M::kappa] = v[M::pressure] > 0.0 ? std::pow(reduced_modulus / v[M::pressure], 2.0 / 3.0) : 0.0;
  v[M::grains] = n;
  v[M::rattlers] = g[GrainSums::rattlers];
  const double z = v[M::coordination], phi = v[M::solid_fraction], kappa = v[M::kappa];
  if (z > 0.0 && kappa > 0.0)
    v[M::eq12_energy] = std::cbrt(9.0) * std::pow(M_PI, 5.0 / 3.0) / 5.0 * v[M::z53_tilde] /
        (std::cbrt(z * z) * std::pow(phi, 5.0 / 3.0) * std::pow(kappa, 2.5));
  return out;
}

// Serial driver: one grain list, one contact list (each contact once). contact_grains[k] holds the
// indices of the two grains of contact k; per-grain counts of force-carrying contacts are returned
// in carrying_per_grain when it is not null. distance: centre distance of each contact.
struct GrainSample {
  double radius;
  double reduced_modulus;
  double kinetic_virial;
};

inline PackingMetrics measure_packing(const std::vector<GrainSample> &grains, const std::vector<ContactSample> &contacts,
                                      const std::vector<std::array<int, 2>> &contact_grains,
                                      const std::vector<double> &total_normal_force,
                                      const std::vector<double> &distance, double cell_volume,
                                      double threshold, std::vector<int> *carrying_per_grain = nullptr)
{
  std::vector<int> carrying(grains.size(), 0);
  ContactMoments moments;
  for (size_t k = 0; k < contacts.size(); ++k) {
    moments.add_contact(contacts[k], threshold);
    moments.add_virial(total_normal_force[k], distance[k]);
    if (force_carrying(contacts[k], threshold)) {
      ++carrying[contact_grains[k][0]];
      ++carrying[contact_grains[k][1]];
    }
  }
  GrainSums sums;
  for (size_t i = 0; i < grains.size(); ++i)
    sums.add(grains[i].radius, carrying[i] == 0, grains[i].reduced_modulus, grains[i].kinetic_virial);
  Mobilisation mobilisation;
  const double mean_force = moments.mean_force();
  for (const auto &contact : contacts) mobilisation.add_contact(contact, threshold, mean_force);
  if (carrying_per_grain) *carrying_per_grain = carrying;
  return packing_metrics(sums, moments, mobilisation, cell_volume, threshold);
}

// Default threshold of doc/model.md section 6: eps_F = 1e-4 P a^2.
inline double default_force_threshold(double pressure, double mean_diameter)
{
  return pressure > 0.0 ? 1e-4 * pressure * mean_diameter * mean_diameter : 0.0;
}

}    // namespace isopack

#endif
