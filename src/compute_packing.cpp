/* ----------------------------------------------------------------------
   IsoPack: compute packing (doc/compute_packing.md).
   Three reductions over the ranks, in the order packing_metrics.h prescribes: (0) the pressure and
   mean diameter that set the default threshold, (1) force moments, per-grain counts and grain sums,
   (2) friction mobilisation about the global <N>.
------------------------------------------------------------------------- */

#include "compute_packing.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "pair_gran_hertz_mindlin.h"
#include "update.h"
#include "variable.h"

#include <cstring>

using namespace LAMMPS_NS;
using isopack::ContactMoments;
using isopack::GrainSums;
using isopack::Mobilisation;

static const char USAGE[] = "compute ID group packing [threshold F] [pressure P|v_name]";

ComputePacking::ComputePacking(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), threshold_mode(DEFAULT_THRESHOLD), absolute_threshold(0.0),
    given_pressure(0.0), pressure_variable_index(-1), pair(nullptr), nmax(0), per_atom(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 1 >= narg) error->all(FLERR, "compute packing: keyword {} needs a value; usage: {}", arg[iarg], USAGE);
    if (strcmp(arg[iarg], "threshold") == 0) {
      if (threshold_mode != DEFAULT_THRESHOLD)
        error->all(FLERR, "compute packing: give either threshold or pressure, not both; usage: {}", USAGE);
      absolute_threshold = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (absolute_threshold < 0.0)
        error->all(FLERR, "compute packing: threshold must be a force >= 0, got {}", arg[iarg + 1]);
      threshold_mode = ABSOLUTE_THRESHOLD;
    } else if (strcmp(arg[iarg], "pressure") == 0) {
      if (threshold_mode != DEFAULT_THRESHOLD)
        error->all(FLERR, "compute packing: give either threshold or pressure, not both; usage: {}", USAGE);
      if (utils::strmatch(arg[iarg + 1], "^v_")) {
        pressure_variable = &arg[iarg + 1][2];
      } else {
        given_pressure = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (given_pressure < 0.0)
          error->all(FLERR, "compute packing: pressure must be >= 0 or v_name, got {}", arg[iarg + 1]);
      }
      threshold_mode = GIVEN_PRESSURE;
    } else {
      error->all(FLERR, "compute packing: unknown keyword {}; usage: {}", arg[iarg], USAGE);
    }
    iarg += 2;
  }
  if (domain->dimension != 3) error->all(FLERR, "compute packing requires a 3d system");
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "compute packing requires atom attributes radius and rmass (atom_style sphere)");

  vector_flag = 1;
  // the pair style records contacts only at the steps this compute is due (addstep/matchstep)
  timeflag = 1;
  size_vector = isopack::PackingMetrics::size;
  extvector = 0;
  vector = new double[size_vector];
  for (int k = 0; k < size_vector; ++k) vector[k] = 0.0;
  peratom_flag = 1;
  size_peratom_cols = 2;
  comm_reverse = 1;
}

ComputePacking::~ComputePacking()
{
  delete[] vector;
  memory->destroy(per_atom);
}

void ComputePacking::init()
{
  pair = dynamic_cast<PairGranHertzMindlin *>(force->pair_match("gran/hertz/mindlin", 1));
  if (!pair) error->all(FLERR, "compute packing requires pair_style gran/hertz/mindlin");
  pair->request_contact_records(id);
  if (!pressure_variable.empty()) {
    pressure_variable_index = input->variable->find(pressure_variable.c_str());
    if (pressure_variable_index < 0)
      error->all(FLERR, "compute packing: variable {} for keyword pressure does not exist", pressure_variable);
    if (!input->variable->equalstyle(pressure_variable_index))
      error->all(FLERR, "compute packing: variable {} for keyword pressure must be equal-style", pressure_variable);
  }
}

bool ComputePacking::in_group(int i) const
{
  return (atom->mask[i] & groupbit) != 0;
}

double ComputePacking::kinetic_virial(int i) const
{
  const double *v = atom->v[i];
  return atom->rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * force->mvv2e;
}

double ComputePacking::reduced_modulus(int i) const
{
  const int type = atom->type[i];
  const double nu = pair->poisson_ratio(type);
  return pair->youngs_modulus(type) / (1.0 - nu * nu);
}

double ComputePacking::cell_volume() const
{
  return domain->xprd * domain->yprd * domain->zprd;
}

// Records counted on this rank whose two grains are in the group (each contact once over ranks).
std::vector<isopack::ContactSample> ComputePacking::selected_contacts(std::vector<int> &record_index)
{
  const auto &records = pair->contact_records();
  std::vector<isopack::ContactSample> samples;
  record_index.clear();
  for (size_t k = 0; k < records.size(); ++k) {
    const auto &r = records[k];
    if (!r.counted || !in_group(r.i) || !in_group(r.j)) continue;
    const double t = std::sqrt(r.tangential[0] * r.tangential[0] + r.tangential[1] * r.tangential[1] +
                               r.tangential[2] * r.tangential[2]);
    samples.push_back({r.normal_force, t, r.overlap, r.tangential_stiffness, r.energy, r.sliding});
    record_index.push_back(static_cast<int>(k));
  }
  return samples;
}

// Stage 0: eps_F = 1e-4 P a^2 (doc/model.md section 6), P measured from the contacts and velocities
// unless given; or the absolute threshold.
double ComputePacking::force_threshold(const std::vector<int> &record_index)
{
  if (threshold_mode == ABSOLUTE_THRESHOLD) return absolute_threshold;
  const auto &records = pair->contact_records();
  const double *radius = atom->radius;
  double local[4] = {0.0, 0.0, 0.0, 0.0};    // contact virial, kinetic virial, sum of diameters, grains
  for (int k : record_index) {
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
  double pressure = (global[0] + global[1]) / (3.0 * cell_volume());
  // a given pressure is in LAMMPS pressure units; the threshold needs force / area (nktv2p = 1 in si)
  if (threshold_mode == GIVEN_PRESSURE)
    pressure = (pressure_variable.empty() ? given_pressure : input->variable->compute_equal(pressure_variable_index)) /
        force->nktv2p;
  return isopack::default_force_threshold(pressure, mean_diameter);
}

void ComputePacking::measure()
{
  pair->require_current_records("compute packing");
  const auto &records = pair->contact_records();
  std::vector<int> record_index;
  const auto contacts = selected_contacts(record_index);
  const double threshold = force_threshold(record_index);
  const double *radius = atom->radius;

  // stage 1
  const int nall = atom->nlocal + atom->nghost;
  if (static_cast<int>(carrying_count.size()) < nall) carrying_count.resize(atom->nmax);
  std::fill(carrying_count.begin(), carrying_count.begin() + nall, 0.0);
  ContactMoments moments;
  for (size_t c = 0; c < contacts.size(); ++c) {
    const auto &r = records[record_index[c]];
    moments.add_contact(contacts[c], threshold);
    moments.add_virial(r.normal_force + r.viscous_force, radius[r.i] + radius[r.j] - r.overlap);
    if (isopack::force_carrying(contacts[c], threshold)) {
      carrying_count[r.i] += 1.0;
      carrying_count[r.j] += 1.0;
    }
  }
  comm->reverse_comm(this);
  GrainSums grains;
  for (int i = 0; i < atom->nlocal; ++i)
    if (in_group(i)) grains.add(radius[i], carrying_count[i] == 0.0, reduced_modulus(i), kinetic_virial(i));
  MPI_Allreduce(MPI_IN_PLACE, moments.value.data(), ContactMoments::size, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(MPI_IN_PLACE, grains.value.data(), GrainSums::size, MPI_DOUBLE, MPI_SUM, world);

  // stage 2
  Mobilisation mobilisation;
  const double mean_force = moments.mean_force();
  for (const auto &contact : contacts) mobilisation.add_contact(contact, threshold, mean_force);
  MPI_Allreduce(MPI_IN_PLACE, mobilisation.value.data(), Mobilisation::size, MPI_DOUBLE, MPI_SUM, world);

  metrics = isopack::packing_metrics(grains, moments, mobilisation, cell_volume(), threshold);
}

void ComputePacking::compute_vector()
{
  invoked_vector = update->ntimestep;
  measure();
  for (int k = 0; k < size_vector; ++k) vector[k] = metrics.value[k];
  // pressures in LAMMPS pressure units, comparable with thermo press (force / area times nktv2p)
  vector[isopack::PackingMetrics::pressure_eq7] *= force->nktv2p;
  vector[isopack::PackingMetrics::pressure] *= force->nktv2p;
}

void ComputePacking::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  measure();
  fill_per_atom();
}

void ComputePacking::fill_per_atom()
{
  if (atom->nmax > nmax) {
    memory->destroy(per_atom);
    nmax = atom->nmax;
    memory->create(per_atom, nmax, 2, "packing:per_atom");
    array_atom = per_atom;
  }
  for (int i = 0; i < atom->nlocal; ++i) {
    const bool member = in_group(i);
    per_atom[i][0] = member ? carrying_count[i] : 0.0;
    per_atom[i][1] = member && carrying_count[i] == 0.0 ? 1.0 : 0.0;
  }
}

int ComputePacking::pack_reverse_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; ++k) buf[k] = carrying_count[first + k];
  return n;
}

void ComputePacking::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int k = 0; k < n; ++k) carrying_count[list[k]] += buf[k];
}

double ComputePacking::memory_usage()
{
  return static_cast<double>(nmax) * 2 * sizeof(double) + carrying_count.capacity() * sizeof(double);
}
