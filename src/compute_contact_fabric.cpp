// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: compute contact/fabric (doc/compute_contact_fabric.md).
   Two reductions over the ranks, in the order fabric_tensor.h prescribes: (1) the count and sum of N
   of the force-carrying contacts, for <N>; (2) the sums of n (x) n of all, strong and weak ones.
------------------------------------------------------------------------- */

#include "compute_contact_fabric.h"

#include "pair_gran_hertz_mindlin.h"
#include "update.h"

using namespace LAMMPS_NS;
using isopack::FabricSums;

ComputeContactFabric::ComputeContactFabric(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg), contacts(lmp, "contact/fabric")
{
  contacts.parse(narg, arg, 3);
  vector_flag = 1;
  // the pair style records contacts only at the steps this compute is due (addstep/matchstep)
  timeflag = 1;
  size_vector = isopack::fabric_output::COUNT;
  extvector = 0;
  vector = new double[size_vector];
  for (int k = 0; k < size_vector; ++k) vector[k] = 0.0;
}

ComputeContactFabric::~ComputeContactFabric()
{
  delete[] vector;
}

void ComputeContactFabric::init()
{
  contacts.init(id);
}

// Stage 1: <N> over the force-carrying contacts of all ranks.
double ComputeContactFabric::mean_carrying_force()
{
  isopack::MeanForce mean;
  const auto &samples = contacts.samples();
  for (size_t c = 0; c < samples.size(); ++c)
    if (contacts.carries_force(c)) mean.add(samples[c].normal_force);
  MPI_Allreduce(MPI_IN_PLACE, mean.value.data(), isopack::MeanForce::size, MPI_DOUBLE, MPI_SUM, world);
  return mean.mean();
}

// Stage 2: n (x) n of each force-carrying contact into its classes, summed over the ranks.
FabricSums ComputeContactFabric::class_sums(double mean_force)
{
  FabricSums sums;
  const auto &records = contacts.pair()->contact_records();
  const auto &samples = contacts.samples();
  for (size_t c = 0; c < samples.size(); ++c)
    if (contacts.carries_force(c))
      sums.add(records[contacts.record_index()[c]].normal, samples[c].normal_force, mean_force);
  MPI_Allreduce(MPI_IN_PLACE, sums.value.data(), FabricSums::size, MPI_DOUBLE, MPI_SUM, world);
  return sums;
}

void ComputeContactFabric::compute_vector()
{
  invoked_vector = update->ntimestep;
  contacts.select(groupbit);
  const auto fabric = isopack::fabric_vector(class_sums(mean_carrying_force()));
  for (int k = 0; k < size_vector; ++k) vector[k] = fabric.value[k];
}
