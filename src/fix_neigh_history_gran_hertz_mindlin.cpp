// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: the contact history of pair gran/hertz/mindlin (fix_neigh_history_gran_hertz_mindlin.h).
------------------------------------------------------------------------- */

#include "fix_neigh_history_gran_hertz_mindlin.h"

#include "pair_gran_hertz_mindlin.h"

#include "utils.h"

using namespace LAMMPS_NS;

FixNeighHistoryGranHertzMindlin::FixNeighHistoryGranHertzMindlin(LAMMPS *lmp, int narg, char **arg) :
    FixNeighHistory(lmp, narg, arg)
{
  // LAMMPS matches a restart file's per-atom data to a fix by ID and style (Modify::add_fix), as it
  // renames a fix it made with a suffix
  delete[] style;
  style = utils::strdup("NEIGH_HISTORY");
}

// Every caller of fix NEIGH_HISTORY's copy of its arrays to the atoms comes here (its min_pre_exchange(),
// post_run() and write_restart() call pre_exchange()).
void FixNeighHistoryGranHertzMindlin::pre_exchange()
{
  if (pair) static_cast<PairGranHertzMindlin *>(pair)->hand_back_history();
  FixNeighHistory::pre_exchange();
}
