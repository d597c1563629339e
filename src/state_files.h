// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: command state_files (doc/state_files.md)
     state_files commit STEM ROW [fields N] [append TABLE HEADER]
     state_files check STEM VARIABLE [fields N] [files yes|no]
     state_files verify FILE
     state_files field FILE NAME VARIABLE columns HEADER [missing VALUE]
     state_files resume STEM VARIABLE
     state_files discard STEM
   commit: after record_files.lmp, checks that STEM.restart, .grains and .contacts are whole, writes
   their manifest STEM.check and then the row STEM.row, each whole or not at all, and appends the row
   to TABLE (its header first if TABLE is new). check: sets the equal-style VARIABLE to 1 if the state
   is complete (its row whole and, unless files no, its restart and the dumps present whole and as
   the manifest lists), else 0; a row whose state is not whole is moved to STEM.row.torn with a
   warning, so that the state is recomputed. verify:
   stops with an error if FILE (a restart to read) is not whole or differs from its manifest. field:
   sets the string VARIABLE to the field NAME (one of the tab-separated HEADER) of the row of the
   state FILE (its .row or .restart); VALUE (default NONE) if there is none. resume: sets the equal-style
   VARIABLE to the step of STEM.checkpoint (fix checkpoint), the checkpoint a stage resumes from, if
   it is whole, else -1 (one that is not is moved aside with a warning). discard: removes it.
   The checks are whole_files.h's; rank 0 decides, every rank takes its decision.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(state_files,StateFiles);
// clang-format on
#else

#ifndef ISOPACK_STATE_FILES_H
#define ISOPACK_STATE_FILES_H

#include "command.h"

#include <string>

namespace LAMMPS_NS {

class StateFiles : public Command {
 public:
  StateFiles(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  std::string commit(int narg, char **arg);
  std::string check(int narg, char **arg, bool &complete);
  std::string verify(int narg, char **arg);
  std::string field(int narg, char **arg, std::string &value);
  std::string resume(const std::string &stem, std::string &value);
  std::string discard(const std::string &stem);
  std::string shared(const std::string &message);
  std::string substituted(const std::string &text);
};

}    // namespace LAMMPS_NS

#endif
#endif
