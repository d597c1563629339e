// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md): what it measures of the packing
   at every step (stress, contacts, solid fraction, the grains' forces, moments and energies) and
   the checks of a sane state (finite values, a time step within the contacts').
------------------------------------------------------------------------- */

#include "fix_press_quasistatic.h"

#include "cpu_clones.h"
#include "step_grain_sums.h"
#include "pair_gran_hertz_mindlin.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "math_const.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// What is not finite on one grain, as bits of NONFINITE_NAME.
const char *const NONFINITE_NAME[5] = {"position", "velocity", "spin", "force", "torque"};
int nonfinite_kinds(const double *x, const double *v, const double *omega, const double *f, const double *torque)
{
  const double *values[5] = {x, v, omega, f, torque};
  int kinds = 0;
  for (int q = 0; q < 5; q++)
    if (!std::isfinite(values[q][0]) || !std::isfinite(values[q][1]) || !std::isfinite(values[q][2])) kinds |= 1 << q;
  return kinds;
}

// 0 when all n values of the five arrays are finite, else NaN: a - a is 0 for a finite a and NaN for
// a NaN or an infinity, so the sum is the same in any order and the loop vectorises.
ISOPACK_BATCH_CLONES
double nonfinite_marker(const double *__restrict x, const double *__restrict v, const double *__restrict omega,
                        const double *__restrict f, const double *__restrict torque, int n)
{
  double marker = 0.0;
#pragma omp simd reduction(+ : marker)
  for (int k = 0; k < n; k++) marker += (x[k] - x[k]) + (v[k] - v[k]) + (omega[k] - omega[k]) + (f[k] - f[k]) +
      (torque[k] - torque[k]);
  return marker;
}

// The largest |value| of finite values: the same in any order.
ISOPACK_BATCH_CLONES
double largest_magnitude(const double *__restrict values, int n)
{
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (int k = 0; k < n; k++) {
    const double magnitude = std::fabs(values[k]);
    largest = magnitude > largest ? magnitude : largest;
  }
  return largest;
}

std::string join_tags(const std::vector<tagint> &tags)
{
  std::string text;
  for (const tagint tag : tags) text += (text.empty() ? "" : " ") + std::to_string(tag);
  return text;
}

}    // namespace

void FixPressQuasistatic::check_finite()
{
  if (nonfinite_grains > 0) {
    // the first few IDs of every rank, to name them
    const int nprocs = comm->nprocs;
    std::vector<tagint> mine(NAMED_GRAINS, 0), all(NAMED_GRAINS * nprocs, 0);
    std::copy(local_nonfinite.begin(), local_nonfinite.end(), mine.begin());
    MPI_Allgather(mine.data(), NAMED_GRAINS, MPI_LMP_TAGINT, all.data(), NAMED_GRAINS, MPI_LMP_TAGINT, world);
    std::vector<tagint> named;
    for (const tagint tag : all)
      if (tag > 0) named.push_back(tag);
    std::sort(named.begin(), named.end());
    if (named.size() > NAMED_GRAINS) named.resize(NAMED_GRAINS);
    std::string kinds;
    for (int q = 0; q < 5; q++)
      if (nonfinite_kinds_all & (1 << q)) kinds += (kinds.empty() ? "" : ", ") + std::string(NONFINITE_NAME[q]);
    error->all(FLERR, "fix press/quasistatic: non-finite {} at step {} on {} grain(s), IDs {}{}: the run blew up "
                      "or started from a broken state (coincident grains, a NaN in the data or restart file, a time "
                      "step too large for the contacts)",
               kinds, update->ntimestep, nonfinite_grains, join_tags(named),
               nonfinite_grains > static_cast<bigint>(named.size()) ? " ..." : "");
  }
  for (int k = 0; k < 3; k++)
    if (!std::isfinite(stress[k]) || !std::isfinite(shear_stress[k]))
      error->all(FLERR, "fix press/quasistatic: non-finite stress at step {}: sigma = {} {} {} (yz xz xy: {} {} {}; the "
                        "grains' forces and velocities are finite: another pair style or fix contributes a non-finite "
                        "virial)",
                 update->ntimestep, stress[0], stress[1], stress[2], shear_stress[0], shear_stress[1],
                 shear_stress[2]);
  for (int k = 0; k < 3; k++)
    if (!std::isfinite(domain->prd[k]) || !(domain->prd[k] > 0.0))
      error->all(FLERR, "fix press/quasistatic: the cell length along {} is {} at step {}; it must be finite and > 0",
                 AXIS_NAME[k], domain->prd[k], update->ntimestep);
}

/* ----------------------------------------------------------------------
   At set-up, with gran/hertz/mindlin: the time step against the contacts. Two limits, both
   errors (a run beyond them blows up, and would end in "Lost atoms"):
   - the duration of a binary contact at the imposed pressure, 1.2 kappa^-1/2 tau (doc/model.md
     section 4): dt at most half of it (the decks' dtfrac is in (0, 0.5]);
   - the stiffest contact present: the explicit step of a damped oscillator of frequency
     omega = sqrt(K_N/m*) is stable only for dt < 2 (sqrt(1 + zeta^2) - zeta) / omega.
------------------------------------------------------------------------- */

void FixPressQuasistatic::check_time_step()
{
  if (!hertz_mindlin) return;
  const double dt = update->dt;
  const double pressure_now = mean_target() / force->nktv2p;
  const double mass = mean_mass / force->ftm2v;
  const double plane_modulus =
      hertz_mindlin->youngs_modulus(1) / (1.0 - hertz_mindlin->poisson_ratio(1) * hertz_mindlin->poisson_ratio(1));
  const double contact_duration = 1.2 * std::sqrt(mass / (mean_diameter * pressure_now)) *
      std::pow(pressure_now / plane_modulus, 1.0 / 3.0);
  if (dt > 0.5 * contact_duration)
    error->all(FLERR, "fix press/quasistatic: the time step {:.4g} is {:.3g} times the duration of a binary contact at "
                      "the imposed pressure {:.4g} (1.2 kappa^-1/2 tau = {:.4g}, doc/study.md); it must be at most "
                      "0.5 times it (the decks use dtfrac = 0.15)",
               dt, dt / contact_duration, mean_target(), contact_duration);

  // the stiffest contact: largest omega dt over its limit, and its grains
  double worst = 0.0, worst_overlap = 0.0, worst_zeta = 0.0;
  tagint worst_tags[2] = {0, 0};
  double **x = atom->x;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      const double delta[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double distance = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]);
      const double radius_sum = radius[i] + radius[j];
      if (distance >= radius_sum || !rmass) continue;
      const isopack::ContactCoefficients &c = hertz_mindlin->coefficients(type[i], type[j]);
      const double stiffness = isopack::hertz_stiffness(c.effective_modulus, radius[i] * radius[j] / radius_sum,
                                                        radius_sum - distance);
      const double reduced_mass = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
      const double limit = 2.0 * (std::sqrt(1.0 + c.damping_ratio * c.damping_ratio) - c.damping_ratio) /
          std::sqrt(stiffness / reduced_mass);
      if (dt / limit > worst) {
        worst = dt / limit;
        worst_overlap = (radius_sum - distance) / radius_sum;
        worst_zeta = c.damping_ratio;
        worst_tags[0] = atom->tag[i];
        worst_tags[1] = atom->tag[j];
      }
    }
  }
  struct {
    double value;
    int rank;
  } mine = {worst, comm->me}, largest;
  MPI_Allreduce(&mine, &largest, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (largest.value <= 1.0) return;
  double details[2] = {worst_overlap, worst_zeta};
  MPI_Bcast(details, 2, MPI_DOUBLE, largest.rank, world);
  MPI_Bcast(worst_tags, 2, MPI_LMP_TAGINT, largest.rank, world);
  error->all(FLERR, "fix press/quasistatic: the time step {:.4g} is {:.3g} times the stability limit of the stiffest "
                    "contact at set-up (grains {} and {}, overlap {:.3g} of their mean diameter, zeta {}): the run would "
                    "blow up; lower the time step (dtfrac), the damping zeta, or the overlaps of the start state",
             dt, largest.value, worst_tags[0], worst_tags[1], details[0], details[1]);
}

/* ----------------------------------------------------------------------
   What measure() needs of the atoms, in one pass, and of the contacts, summed over the ranks by one
   reduction (and one for the two maxima). Each sum is accumulated in the order of the atoms, as by
   the separate loops it replaces: the same bits on one rank.
------------------------------------------------------------------------- */

void FixPressQuasistatic::reduce_step_sums(double *totals, double *largest)
{
  pressure->compute_vector();
  double local[STEP_SUMS] = {}, local_max[2] = {0.0, 0.0};
  int local_kinds = 0;
  sum_atoms(local, local_max, local_kinds);
  // the affine stiffness (cell_controller.h) from the overlapping pairs: summed by gran/hertz/mindlin
  // in its force evaluation of this step, else by a loop over the fix's own list
  const isopack::AffineStiffnessSums *from_pair =
      hertz_mindlin ? hertz_mindlin->stiffness_sums_of_step(update->ntimestep) : nullptr;
  const isopack::AffineStiffnessSums contacts = from_pair ? *from_pair : sum_contacts();
  for (int k = 0; k < 3; k++) local[STIFFNESS_WEIGHT + k] = contacts.stiffness_weight[k];
  local[VIRIAL_WEIGHT] = contacts.virial_weight;
  local[CONTACTS] = contacts.contacts;
  MPI_Allreduce(local, totals, STEP_SUMS, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(local_max, largest, 2, MPI_DOUBLE, MPI_MAX, world);
  nonfinite_grains = static_cast<bigint>(totals[NONFINITE]);
  nonfinite_kinds_all = 0;
  if (nonfinite_grains > 0) MPI_Allreduce(&local_kinds, &nonfinite_kinds_all, 1, MPI_INT, MPI_BOR, world);
}

// This rank's sums: the kinetic tensor of eq. (5) over every atom (the stress is the whole cell's),
// the rest over the group; largest |force| and |torque| component; kinds: what is non-finite. The
// common case (group all, every value finite) takes loops without tests: the maxima in any order
// (the same values), the sums atom by atom as in the general loop (the same bits).
void FixPressQuasistatic::sum_atoms(double *sums, double *largest, int &kinds)
{
  const double *x = atom->x[0], *v = atom->v[0], *omega = atom->omega[0], *f = atom->f[0], *torque = atom->torque[0];
  const double *radius = atom->radius, *rmass = atom->rmass, *type_mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  local_nonfinite.clear();
  isopack::StepGrainSums total;
  double max_force = 0.0, max_torque = 0.0;
  const bool kicked = kicked_sums_step == update->ntimestep;    // summed in the second half kick's pass
  kicked_sums_step = -1;
  if (igroup == 0 && nonfinite_marker(x, v, omega, f, torque, 3 * nlocal) == 0.0) {
    max_force = largest_magnitude(f, 3 * nlocal);
    max_torque = largest_magnitude(torque, 3 * nlocal);
    if (kicked) {
      total = kicked_sums;
    } else {
      for (int i = 0; i < nlocal; i++) {
        const double mass = rmass ? rmass[i] : type_mass[type[i]];
        total.add_kinetic(mass, &v[3 * i]);
        total.add_grain(mass, radius[i], &v[3 * i], &omega[3 * i]);
      }
    }
  } else {
    for (int i = 0; i < nlocal; i++) {
      const double mass = rmass ? rmass[i] : type_mass[type[i]];
      total.add_kinetic(mass, &v[3 * i]);
      if (!(mask[i] & groupbit)) continue;
      for (int k = 0; k < 3; k++) {
        max_force = isopack::max_or_nan(max_force, std::fabs(f[3 * i + k]));
        max_torque = isopack::max_or_nan(max_torque, std::fabs(torque[3 * i + k]));
      }
      const int grain_kinds = nonfinite_kinds(&x[3 * i], &v[3 * i], &omega[3 * i], &f[3 * i], &torque[3 * i]);
      if (grain_kinds) {
        kinds |= grain_kinds;
        total.nonfinite += 1.0;
        if (local_nonfinite.size() < NAMED_GRAINS) local_nonfinite.push_back(atom->tag[i]);
      }
      total.add_grain(mass, radius[i], &v[3 * i], &omega[3 * i]);
    }
  }
  for (int k = 0; k < 6; k++) sums[KINETIC + k] = total.kinetic[k];
  for (int k = 0; k < 3; k++) sums[MOMENTUM + k] = total.momentum[k];
  sums[CUBED_RADII] = total.cubed_radii;
  sums[TRANSLATIONAL] = total.translational;
  sums[ROTATIONAL] = total.rotational;
  sums[MASS] = total.mass;
  sums[NONFINITE] = total.nonfinite;
  largest[0] = max_force;
  largest[1] = max_torque;
}

// eq. (5): contact virial from LAMMPS's pressure compute plus the kinetic term of the stored
// velocities, which are the fluctuations since positions follow the cell affinely.
void FixPressQuasistatic::measure_stress(const double *totals)
{
  const double *kinetic = &totals[KINETIC];
  const double volume = domain->xprd * domain->yprd * domain->zprd;
  const double kinetic_unit = force->mvv2e * force->nktv2p / volume;
  for (int k = 0; k < 3; k++) {
    contact_stress[k] = pressure->vector[k];
    stress[k] = contact_stress[k] + kinetic[k] * kinetic_unit;
  }
  // LAMMPS's pressure vector: xx yy zz xy xz yz
  shear_stress[isopack::YZ] = pressure->vector[5] + kinetic[3 + isopack::YZ] * kinetic_unit;
  shear_stress[isopack::XZ] = pressure->vector[4] + kinetic[3 + isopack::XZ] * kinetic_unit;
  shear_stress[isopack::XY] = pressure->vector[3] + kinetic[3 + isopack::XY] * kinetic_unit;
}

void FixPressQuasistatic::measure_contacts(const double *totals)
{
  isopack::AffineStiffnessSums global;
  for (int k = 0; k < 3; k++) global.stiffness_weight[k] = totals[STIFFNESS_WEIGHT + k];
  global.virial_weight = totals[VIRIAL_WEIGHT];
  global.contacts = totals[CONTACTS];
  const double trace = contact_stress[0] + contact_stress[1] + contact_stress[2];
  isopack::affine_stiffness(global, trace, stiffness);
  // z = 2 N_c / n over the group, as every other entry; the cell's stiffness above is that of
  // every contact (the stress is the whole cell's)
  double group_contacts = global.contacts;
  if (igroup != 0) {    // a group other than all
    const double local_contacts = count_group_contacts();
    MPI_Allreduce(&local_contacts, &group_contacts, 1, MPI_DOUBLE, MPI_SUM, world);
  }
  coordination = 2.0 * group_contacts / static_cast<double>(grain_count);
}

// Calls overlapping(i, j, delta, distance_sq, weight) for every overlapping pair of the fix's half
// list; weight 1/2 where the pair is seen by two ranks (a ghost j with newton off), so that the
// sums over the ranks count each contact once.
template <class Overlapping> void FixPressQuasistatic::for_each_overlapping_pair(Overlapping &&overlapping) const
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *neighbours = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = neighbours[jj] & NEIGHMASK;
      const double delta[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double distance_sq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
      const double radius_sum = radius[i] + radius[j];
      if (distance_sq >= radius_sum * radius_sum || distance_sq == 0.0) continue;
      overlapping(i, j, delta, distance_sq, (j < nlocal || newton) ? 1.0 : 0.5);
    }
  }
}

isopack::AffineStiffnessSums FixPressQuasistatic::sum_contacts() const
{
  isopack::AffineStiffnessSums sums;
  const double *radius = atom->radius;
  for_each_overlapping_pair([&](int i, int j, const double *delta, double distance_sq, double weight) {
    const double distance = std::sqrt(distance_sq);
    const double normal[3] = {delta[0] / distance, delta[1] / distance, delta[2] / distance};
    const double radius_sum = radius[i] + radius[j];
    sums.add_contact(radius_sum - distance, distance, normal, radius[i] * radius[j] / radius_sum, weight);
  });
  return sums;
}

// This rank's share of the overlapping pairs of two grains of the group.
double FixPressQuasistatic::count_group_contacts() const
{
  const int *mask = atom->mask;
  double contacts = 0.0;
  for_each_overlapping_pair([&](int i, int j, const double *, double, double weight) {
    if ((mask[i] & groupbit) && (mask[j] & groupbit)) contacts += weight;
  });
  return contacts;
}

isopack::PackingMeasurement FixPressQuasistatic::measure_grains(const double *totals, const double *largest,
                                                                double &translational_energy,
                                                                double &rotational_energy)
{
  const double *sums = &totals[TRANSLATIONAL];    // translational, rotational, momentum (3), mass
  const double mvv2e = force->mvv2e;
  // A uniform translation of the periodic packing is no departure from equilibrium, and it never
  // decays (momentum is conserved): the energy is that of the motion relative to the centre of mass.
  const double momentum_sq = sums[2] * sums[2] + sums[3] * sums[3] + sums[4] * sums[4];
  const double energy[2] = {std::max(sums[0] - 0.5 * momentum_sq / sums[5], 0.0), sums[1]};

  isopack::PackingMeasurement m;
  m.max_force = largest[0];
  m.max_moment = largest[1];
  for (int k = 0; k < 3; k++) {
    m.stress[k] = stress[k];
    m.target[k] = target_now[k];
    m.controlled[k] = control[k] == isopack::AxisControl::stress;
  }
  m.reference_pressure = reference_now / force->nktv2p;
  m.kinetic_energy_per_grain = (energy[0] + energy[1]) * mvv2e / grain_count;
  m.diameter = mean_diameter;
  // P in internal units (energy / volume) so that P a^2 is a force and P a^3 an energy
  for (int k = 0; k < 3; k++) {
    m.stress[k] /= force->nktv2p;
    m.target[k] /= force->nktv2p;
  }
  translational_energy = energy[0] * mvv2e;
  rotational_energy = energy[1] * mvv2e;
  return m;
}

// Sets the spin of the group's grains to zero; returns the rotational energy removed (all ranks).
double FixPressQuasistatic::release_spin_of_group()
{
  double **omega = atom->omega;
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double mass = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
    const double inertia = isopack::SPHERE_INERTIA * mass * atom->radius[i] * atom->radius[i];
    local += 0.5 * inertia * (omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] + omega[i][2] * omega[i][2]);
    omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
  }
  double total;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total * force->mvv2e;
}
