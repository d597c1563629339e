// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: compute contact/local (doc/compute_contact_local.md).
   Rows are the contact records of pair gran/hertz/mindlin flagged `counted`, so that each contact
   appears once over all ranks, whatever newton_pair is and whichever ranks own its two grains.
------------------------------------------------------------------------- */

#include "compute_contact_local.h"

#include "contact_outputs.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_gran_hertz_mindlin.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
namespace column = isopack::contact_output;    // the columns by name (contact_outputs.h)

ComputeContactLocal::ComputeContactLocal(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), nmax(0), rows(nullptr)
{
  if (narg != 3) error->all(FLERR, "compute contact/local takes no arguments; usage: compute ID group contact/local");
  local_flag = 1;
  // the pair style records contacts only at the steps this compute is due (addstep/matchstep)
  timeflag = 1;
  size_local_rows = 0;
  size_local_cols = column::COUNT;
}

ComputeContactLocal::~ComputeContactLocal()
{
  memory->destroy(rows);
}

void ComputeContactLocal::init()
{
  pair = dynamic_cast<PairGranHertzMindlin *>(force->pair_match("gran/hertz/mindlin", 1));
  if (!pair) error->all(FLERR, "compute contact/local requires pair_style gran/hertz/mindlin");
  pair->request_contact_records(id);
}

void ComputeContactLocal::grow(int nrows)
{
  if (nrows <= nmax) return;
  nmax = nrows + nrows / 2 + 16;
  memory->destroy(rows);
  memory->create(rows, nmax, column::COUNT, "contact/local:rows");
  array_local = rows;
}

void ComputeContactLocal::compute_local()
{
  invoked_local = update->ntimestep;
  pair->require_current_records("compute contact/local");
  const int *mask = atom->mask;
  const auto &records = pair->contact_records();
  grow(static_cast<int>(records.size()));
  int count = 0;
  for (const auto &r : records) {
    if (!r.counted || !(mask[r.i] & groupbit) || !(mask[r.j] & groupbit)) continue;
    double *row = rows[count++];
    const double t = std::sqrt(r.tangential[0] * r.tangential[0] + r.tangential[1] * r.tangential[1] +
                               r.tangential[2] * r.tangential[2]);
    row[column::ID1] = static_cast<double>(r.tag_i);
    row[column::ID2] = static_cast<double>(r.tag_j);
    row[column::N] = r.normal_force;
    row[column::NV] = r.viscous_force;
    row[column::TX] = r.tangential[0];
    row[column::TY] = r.tangential[1];
    row[column::TZ] = r.tangential[2];
    row[column::RATIO] = r.normal_force > 0.0 ? t / r.normal_force : 0.0;
    row[column::H] = r.overlap;
    row[column::NX] = r.normal[0];
    row[column::NY] = r.normal[1];
    row[column::NZ] = r.normal[2];
    row[column::SLIDING] = r.sliding ? 1.0 : 0.0;
  }
  size_local_rows = count;
}

double ComputeContactLocal::memory_usage()
{
  return static_cast<double>(nmax) * column::COUNT * sizeof(double);
}
