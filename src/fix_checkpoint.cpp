// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix checkpoint (fix_checkpoint.h)
------------------------------------------------------------------------- */

#include "fix_checkpoint.h"

#include "rank_zero.h"
#include "whole_files.h"

#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"
#include "write_restart.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const char *const USAGE = "expected 'fix ID all checkpoint N FILE' (N: steps, an integer >= 1)";

}    // namespace

FixCheckpoint::FixCheckpoint(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), every(0), last_written(-1), written(0)
{
  if (narg != 5) error->all(FLERR, "fix checkpoint: {}, got {} argument(s) after the style", USAGE, narg - 3);
  if (std::strcmp(arg[1], "all") != 0)
    error->all(FLERR, "fix checkpoint: group '{}': a checkpoint holds the whole system; {}", arg[1], USAGE);
  char *end = nullptr;
  const long long steps = std::strtoll(arg[3], &end, 10);
  if (!*arg[3] || *end || steps < 1) error->all(FLERR, "fix checkpoint: N must be an integer >= 1, got '{}'; {}", arg[3], USAGE);
  every = static_cast<bigint>(steps);
  path = arg[4];
  if (path.find_first_of("%*") != std::string::npos)
    error->all(FLERR, "fix checkpoint: FILE '{}' may not hold '%' or '*' (one file, replaced whole); {}", path, USAGE);
  nevery = 1;
  scalar_flag = 1;
  extscalar = 0;
  vector_flag = 1;
  size_vector = 1;
  extvector = 0;
  global_freq = 1;
}

int FixCheckpoint::setmask()
{
  return END_OF_STEP;
}

void FixCheckpoint::init()
{
  check_writable();
  check_order();
}

// Before the run, not at its first checkpoint: a FILE that cannot be written stops the deck at once.
void FixCheckpoint::check_writable()
{
  std::string problem;
  if (comm->me == 0) {
    const std::string aside = path + ".tmp";
    FILE *probe = std::fopen(aside.c_str(), "ab");
    if (!probe) problem = isopack::system_error("cannot write", aside);
    else {
      std::fclose(probe);
      std::remove(aside.c_str());
    }
  }
  problem = isopack::rank_zero_text(world, problem);
  if (!problem.empty()) error->all(FLERR, "fix checkpoint: FILE '{}': {}; {}", path, problem, USAGE);
}

// The checkpoint holds each fix's state at the end of the step: a fix that changes its state there
// must have run before this one.
void FixCheckpoint::check_order()
{
  bool after = false;
  for (const auto &fix : modify->get_fix_list()) {
    if (fix == this) after = true;
    else if (after && (fix->setmask() & END_OF_STEP) && fix->restart_global)
      error->all(FLERR, "fix checkpoint: fix {} ({}) keeps a state that changes at the end of a step and is defined "
                 "after fix {}; define fix checkpoint after it", fix->id, fix->style, id);
  }
}

void FixCheckpoint::end_of_step()
{
  if (update->ntimestep % every == 0) write_checkpoint();
}

// LAMMPS's restart output forces a neighbour-list build at its step, which reorders the sums: the run
// goes on in other bits. Writing needs no build: the history fix copies the contact history from the
// lists to the atoms in its own write_restart (both versions), and read_restart wraps into the box the
// atoms that left it since the last build.
void FixCheckpoint::write_checkpoint()
{
  const std::string aside = path + ".tmp";
  WriteRestart writer(lmp);
  writer.multiproc_options(0, 0, nullptr);    // one file, written by rank 0, as Output's restart
  writer.write(aside);
  std::string problem;
  if (comm->me == 0) {
    problem = isopack::restart_problem(aside);
    if (!problem.empty()) problem = aside + " " + problem;
    if (problem.empty()) problem = isopack::sync_file(aside);
    if (problem.empty() && std::rename(aside.c_str(), path.c_str()) != 0)
      problem = isopack::system_error("cannot rename " + aside + " to", path);
    if (problem.empty()) isopack::sync_directory_of(path);
    else std::remove(aside.c_str());
  }
  problem = isopack::rank_zero_text(world, problem);
  if (!problem.empty()) error->all(FLERR, "fix checkpoint: {}; the last checkpoint is kept (is the disk full?)", problem);
  last_written = update->ntimestep;
  ++written;
}

// The step of the last checkpoint, -1 before the first.
double FixCheckpoint::compute_scalar()
{
  return static_cast<double>(last_written);
}

// 1: the checkpoints written.
double FixCheckpoint::compute_vector(int)
{
  return static_cast<double>(written);
}
