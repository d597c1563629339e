// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: the force-carrying contacts of a group (force_carrying_contacts.h).
------------------------------------------------------------------------- */

#include "force_carrying_contacts.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "pair_gran_hertz_mindlin.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

ForceCarryingContacts::ForceCarryingContacts(LAMMPS *lmp, const std::string &style_name) :
    Pointers(lmp), style(style_name),
    usage("compute ID group " + style_name + " [threshold F] [pressure P|v_name]"),
    threshold_mode(DEFAULT_THRESHOLD), absolute_threshold(0.0), given_pressure(0.0), pressure_variable_index(-1),
    pair_style(nullptr), groupbit(0), force_threshold(0.0)
{
}

void ForceCarryingContacts::set_threshold_mode(ThresholdMode mode)
{
  if (threshold_mode != DEFAULT_THRESHOLD)
    error->all(FLERR, "compute {}: give either threshold or pressure, not both; usage: {}", style, usage);
  threshold_mode = mode;
}

void ForceCarryingContacts::parse(int narg, char **arg, int first)
{
  for (int iarg = first; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "compute {}: keyword {} needs a value; usage: {}", style, arg[iarg], usage);
    const char *value = arg[iarg + 1];
    if (strcmp(arg[iarg], "threshold") == 0) {
      set_threshold_mode(ABSOLUTE_THRESHOLD);
      absolute_threshold = utils::is_double(value) ? utils::numeric(FLERR, value, false, lmp) : -1.0;
      if (absolute_threshold < 0.0)
        error->all(FLERR, "compute {}: threshold must be a force >= 0, got {}", style, value);
    } else if (strcmp(arg[iarg], "pressure") == 0) {
      set_threshold_mode(GIVEN_PRESSURE);
      if (utils::strmatch(value, "^v_")) {
        pressure_variable = &value[2];
      } else {
        given_pressure = utils::is_double(value) ? utils::numeric(FLERR, value, false, lmp) : -1.0;
        if (given_pressure < 0.0)
          error->all(FLERR, "compute {}: pressure must be >= 0 or v_name, got {}", style, value);
      }
    } else {
      error->all(FLERR, "compute {}: unknown keyword {}; usage: {}", style, arg[iarg], usage);
    }
  }
  if (domain->dimension != 3) error->all(FLERR, "compute {} requires a 3d system", style);
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "compute {} requires atom attributes radius and rmass (atom_style sphere)", style);
}

void ForceCarryingContacts::init(const std::string &compute_id)
{
  pair_style = dynamic_cast<PairGranHertzMindlin *>(force->pair_match("gran/hertz/mindlin", 1));
  if (!pair_style) error->all(FLERR, "compute {} requires pair_style gran/hertz/mindlin", style);
  pair_style->request_contact_records(compute_id);
  if (pressure_variable.empty()) return;
  pressure_variable_index = input->variable->find(pressure_variable.c_str());
  if (pressure_variable_index < 0)
    error->all(FLERR, "compute {}: variable {} for keyword pressure does not exist", style, pressure_variable);
  if (!input->variable->equalstyle(pressure_variable_index))
    error->all(FLERR, "compute {}: variable {} for keyword pressure must be equal-style", style, pressure_variable);
}

bool ForceCarryingContacts::in_group(int i) const
{
  return (atom->mask[i] & groupbit) != 0;
}

double ForceCarryingContacts::kinetic_virial(int i) const
{
  const double *v = atom->v[i];
  return atom->rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * force->mvv2e;
}

void ForceCarryingContacts::select(int group_bit)
{
  groupbit = group_bit;
  pair_style->require_current_records("compute " + style);
  select_records();
  force_threshold = threshold_mode == ABSOLUTE_THRESHOLD ? absolute_threshold : measured_threshold();
}

// Records counted on this rank whose two grains are in the group (each contact once over ranks).
void ForceCarryingContacts::select_records()
{
  const auto &records = pair_style->contact_records();
  contact_samples.clear();
  sample_records.clear();
  for (size_t k = 0; k < records.size(); ++k) {
    const auto &r = records[k];
    if (!r.counted || !in_group(r.i) || !in_group(r.j)) continue;
    const double t = std::sqrt(r.tangential[0] * r.tangential[0] + r.tangential[1] * r.tangential[1] +
                               r.tangential[2] * r.tangential[2]);
    contact_samples.push_back({r.normal_force, t, r.overlap, r.tangential_stiffness, r.energy, r.sliding});
    sample_records.push_back(static_cast<int>(k));
  }
}

// eps_F = 1e-4 P a^2 (doc/model.md section 6), P measured from the contacts and velocities unless given.
double ForceCarryingContacts::measured_threshold() const
{
  const auto &records = pair_style->contact_records();
  const double *radius = atom->radius;
  double local[4] = {0.0, 0.0, 0.0, 0.0};    // contact virial, kinetic virial, sum of diameters, grains
  for (int k : sample_records) {
    const auto &r = records[k];
    local[0] += (r.normal_force + r.viscous_force) * (radius[r.i] + radius[r.j] - r.overlap);
  }
  for (int i = 0; i < atom->nlocal; ++i)
    if (in_group(i)) {
      local[1] += kinetic_virial(i);
      local[2] += 2.0 * radius[i];
      local[3] += 1.0;
    }
  double global[4];
  MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_SUM, world);
  const double mean_diameter = global[3] > 0.0 ? global[2] / global[3] : 0.0;
  double pressure = (global[0] + global[1]) / (3.0 * domain->xprd * domain->yprd * domain->zprd);
  // a given pressure is in LAMMPS pressure units; the threshold needs force / area (nktv2p = 1 in si)
  if (threshold_mode == GIVEN_PRESSURE)
    pressure = (pressure_variable.empty() ? given_pressure : input->variable->compute_equal(pressure_variable_index)) /
        force->nktv2p;
  return isopack::default_force_threshold(pressure, mean_diameter);
}
