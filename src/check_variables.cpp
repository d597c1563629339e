// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: command check_variables (check_variables.h)
------------------------------------------------------------------------- */

#include "check_variables.h"

#include "deck_variables.h"
#include "rank_zero.h"
#include "lammps_compat.h"

#include "comm.h"
#include "error.h"
#include "input.h"
#include "variable.h"

#include <fstream>
#include <sstream>

using namespace LAMMPS_NS;

// Rank 0 reads the table and decides; the message goes to every rank, which stop together.
void CheckVariables::command(int narg, char **arg)
{
  if (narg != 2) error->all(FLERR, "check_variables: expected 'check_variables DECK TABLE', got {} argument(s)", narg);
  const std::string deck = arg[0], path = arg[1];
  std::string message;
  if (comm->me == 0) {
    std::ifstream file(path);
    std::stringstream text;
    text << file.rdbuf();
    std::string problem;
    const auto table = file ? isopack::parse_variable_table(text.str(), problem) : std::vector<isopack::DeckVariable>();
    if (!file) message = deck + ": the table of its variables, " + path + ", cannot be read (-var deckdir?)";
    else if (!problem.empty()) message = path + ": " + problem;
    Variable *variables = input->variable;
    for (const std::string &name : isopack::lammps_compat::variable_names(*variables)) {
      if (!message.empty()) break;
      const char *retrieved = variables->retrieve(name.c_str());
      const std::string value = retrieved ? retrieved : "";
      const isopack::DeckVariable *known = nullptr;
      for (const auto &entry : table)
        if (entry.name == name && isopack::used_by(entry, deck)) known = &entry;
      message = known ? isopack::variable_message(deck, *known, value) : isopack::unknown_message(deck, name, value, table);
    }
  }
  message = isopack::rank_zero_text(world, message);
  if (!message.empty()) error->all(FLERR, message);
}
