// SPDX-License-Identifier: GPL-2.0-only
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
#include "force.h"
#include "memory.h"
#include "pair_gran_hertz_mindlin.h"
#include "update.h"

using namespace LAMMPS_NS;
using isopack::ContactMoments;
using isopack::GrainSums;
using isopack::Mobilisation;

ComputePacking::ComputePacking(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), contacts(lmp, "packing"), nmax(0), per_atom(nullptr)
{
  contacts.parse(narg, arg, 3);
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
  contacts.init(id);
}

bool ComputePacking::in_group(int i) const
{
  return (atom->mask[i] & groupbit) != 0;
}

double ComputePacking::reduced_modulus(int i) const
{
  const int type = atom->type[i];
  const double nu = contacts.pair()->poisson_ratio(type);
  return contacts.pair()->youngs_modulus(type) / (1.0 - nu * nu);
}

double ComputePacking::cell_volume() const
{
  return domain->xprd * domain->yprd * domain->zprd;
}

void ComputePacking::measure()
{
  contacts.select(groupbit);
  const auto &records = contacts.pair()->contact_records();
  const auto &samples = contacts.samples();
  const auto &record_index = contacts.record_index();
  const double threshold = contacts.threshold();
  const double *radius = atom->radius;

  // stage 1
  const int nall = atom->nlocal + atom->nghost;
  if (static_cast<int>(carrying_count.size()) < nall) carrying_count.resize(atom->nmax);
  std::fill(carrying_count.begin(), carrying_count.begin() + nall, 0.0);
  ContactMoments moments;
  for (size_t c = 0; c < samples.size(); ++c) {
    const auto &r = records[record_index[c]];
    moments.add_contact(samples[c], threshold);
    moments.add_virial(r.normal_force + r.viscous_force, radius[r.i] + radius[r.j] - r.overlap);
    if (contacts.carries_force(c)) {
      carrying_count[r.i] += 1.0;
      carrying_count[r.j] += 1.0;
    }
  }
  comm->reverse_comm(this);
  GrainSums grains;
  for (int i = 0; i < atom->nlocal; ++i)
    if (in_group(i)) grains.add(radius[i], carrying_count[i] == 0.0, reduced_modulus(i), contacts.kinetic_virial(i));
  MPI_Allreduce(MPI_IN_PLACE, moments.value.data(), ContactMoments::size, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(MPI_IN_PLACE, grains.value.data(), GrainSums::size, MPI_DOUBLE, MPI_SUM, world);

  // stage 2
  Mobilisation mobilisation;
  const double mean_force = moments.mean_force();
  for (const auto &contact : samples) mobilisation.add_contact(contact, threshold, mean_force);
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
