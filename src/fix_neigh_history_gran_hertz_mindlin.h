// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: the contact history of pair gran/hertz/mindlin (internal; doc/pair_gran_hertz_mindlin.md,
   "Restart info"). LAMMPS's fix NEIGH_HISTORY, but that the pair style holds the history of its near
   pairs between two builds of the neighbour list: before anything of fix NEIGH_HISTORY reads its own
   arrays (pre_exchange(), which a build, the end of a run, a minimisation's build and a restart
   file's writing all call), the pair style hands the history back. The pair style makes it, as pair
   granular makes fix NEIGH_HISTORY; its style name is NEIGH_HISTORY's, so that restart files of
   either read into the other.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(NEIGH_HISTORY/GRAN/HERTZ/MINDLIN,FixNeighHistoryGranHertzMindlin);
// clang-format on
#else

#ifndef ISOPACK_FIX_NEIGH_HISTORY_GRAN_HERTZ_MINDLIN_H
#define ISOPACK_FIX_NEIGH_HISTORY_GRAN_HERTZ_MINDLIN_H

#include "fix_neigh_history.h"

namespace LAMMPS_NS {

class FixNeighHistoryGranHertzMindlin : public FixNeighHistory {
 public:
  static constexpr const char *STYLE = "NEIGH_HISTORY/GRAN/HERTZ/MINDLIN";
  FixNeighHistoryGranHertzMindlin(class LAMMPS *, int, char **);
  void pre_exchange() override;
};

}    // namespace LAMMPS_NS

#endif
#endif
