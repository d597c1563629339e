// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: command check_variables (doc/study.md, "Variables")
     check_variables DECK TABLE
   Checks every variable defined when it runs (at the top of a deck: those given with -var) against
   TABLE (lammps-inputs/variables.tsv): an unknown name, or a value not of its form, stops LAMMPS
   with a message naming the variable and the expected form. The checks are deck_variables.h's.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(check_variables,CheckVariables);
// clang-format on
#else

#ifndef ISOPACK_CHECK_VARIABLES_H
#define ISOPACK_CHECK_VARIABLES_H

#include "command.h"

namespace LAMMPS_NS {

class CheckVariables : public Command {
 public:
  CheckVariables(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
