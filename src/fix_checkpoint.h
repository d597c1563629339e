// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: fix checkpoint (doc/fix_checkpoint.md)
   A restart file of the whole system every N steps, written whole or not at all (aside, checked,
   renamed over FILE), without the neighbour-list build LAMMPS's own restart output forces: the run
   is the same bits as without it. The checks are whole_files.h's; the writing is LAMMPS's WriteRestart.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(checkpoint,FixCheckpoint);
// clang-format on
#else

#ifndef ISOPACK_FIX_CHECKPOINT_H
#define ISOPACK_FIX_CHECKPOINT_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixCheckpoint : public Fix {
 public:
  FixCheckpoint(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  bigint every;           // N: a checkpoint at each multiple of N
  std::string path;       // FILE
  bigint last_written;    // the step of the last checkpoint, -1 if none yet
  bigint written;         // checkpoints written by this fix

  void check_writable();
  void check_order();
  void write_checkpoint();
};

}    // namespace LAMMPS_NS

#endif
#endif
