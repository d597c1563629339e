// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: command state_files (state_files.h)
------------------------------------------------------------------------- */

#include "state_files.h"

#include "rank_zero.h"
#include "whole_files.h"

#include "comm.h"
#include "error.h"
#include "input.h"
#include "memory.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <vector>

using namespace LAMMPS_NS;

namespace {

const char *const USAGE = "expected 'state_files commit STEM ROW [fields N] [append TABLE HEADER]', "
                          "'state_files check STEM VARIABLE [fields N] [files yes|no]', 'state_files verify FILE', "
                          "'state_files field FILE NAME VARIABLE columns HEADER [missing VALUE]', "
                          "'state_files resume STEM VARIABLE' or 'state_files discard STEM'";

// The optional keywords after the fixed arguments; a message naming the bad one, or empty.
std::string optional_keywords(int narg, char **arg, int first, bool may_append, size_t &fields, std::string &table,
                              std::string &header, bool *files = nullptr)
{
  for (int i = first; i < narg;) {
    const std::string keyword = arg[i];
    if (keyword == "files" && files && i + 1 < narg) {
      const std::string value = arg[i + 1];
      if (value != "yes" && value != "no") return "files: expected yes or no, got '" + value + "'";
      *files = value == "yes";
      i += 2;
    } else if (keyword == "fields" && i + 1 < narg) {
      char *end = nullptr;
      const long value = std::strtol(arg[i + 1], &end, 10);
      if (*end || value < 0) return std::string("fields: expected a count >= 0 (0: any), got '") + arg[i + 1] + "'";
      fields = static_cast<size_t>(value);
      i += 2;
    } else if (keyword == "append" && may_append && i + 2 < narg) {
      table = arg[i + 1];
      header = arg[i + 2];
      i += 3;
    } else {
      return "unknown or incomplete keyword '" + keyword + "'; " + USAGE;
    }
  }
  return "";
}

// The path without its `suffix`, or empty if it does not end in it.
std::string without_suffix(const std::string &path, const std::string &suffix)
{
  const bool ends = path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return ends ? path.substr(0, path.size() - suffix.size()) : "";
}

}    // namespace

void StateFiles::command(int narg, char **arg)
{
  const std::string action = narg > 0 ? arg[0] : "";
  std::string message;
  bool complete = false;
  std::string value;
  if (action == "commit" && narg >= 3) message = commit(narg, arg);
  else if (action == "check" && narg >= 3) message = check(narg, arg, complete);
  else if (action == "verify" && narg == 2) message = verify(narg, arg);
  else if (action == "field" && (narg == 6 || (narg == 8 && std::string(arg[6]) == "missing")) &&
           std::string(arg[4]) == "columns")
    message = field(narg, arg, value);
  else if (action == "resume" && narg == 3) message = resume(arg[1], value);
  else if (action == "discard" && narg == 2) message = discard(arg[1]);
  else message = std::string("state_files: ") + USAGE + (narg ? std::string(", got '") + arg[0] + "' with " +
                   std::to_string(narg - 1) + " argument(s)" : std::string(", got nothing"));
  message = shared(message);
  if (!message.empty()) error->all(FLERR, message);
  if (action == "check") {
    int flag = complete ? 1 : 0;
    MPI_Bcast(&flag, 1, MPI_INT, 0, world);
    input->one(std::string("variable ") + arg[2] + " equal " + std::to_string(flag));
  }
  if (action == "field") input->one(std::string("variable ") + arg[3] + " string " + shared(value));
  if (action == "resume") input->one(std::string("variable ") + arg[2] + " equal " + shared(value));
}

// Rank 0's message, on every rank.
std::string StateFiles::shared(const std::string &message)
{
  return isopack::rank_zero_text(world, message);
}

// The text with its variables substituted, as print does (a quoted argument reaches a command as
// written); on every rank, since an immediate variable may invoke a compute.
std::string StateFiles::substituted(const std::string &text)
{
  int copy_size = static_cast<int>(text.size()) + 1, work_size = copy_size;
  auto copy = static_cast<char *>(memory->smalloc(copy_size, "state_files:copy"));
  auto work = static_cast<char *>(memory->smalloc(work_size, "state_files:work"));
  std::strcpy(copy, text.c_str());
  input->substitute(copy, work, copy_size, work_size, 0);
  std::string result(copy);
  memory->sfree(copy);
  memory->sfree(work);
  return result;
}

std::string StateFiles::commit(int narg, char **arg)
{
  const std::string stem = arg[1], row = substituted(arg[2]) + "\n";
  size_t fields = 0;
  std::string table, header;
  const std::string bad = optional_keywords(narg, arg, 3, true, fields, table, header);
  if (!bad.empty()) return "state_files commit: " + bad;
  header = substituted(header);
  if (comm->me != 0) return "";
  const size_t found = static_cast<size_t>(std::count(row.begin(), row.end(), '\t')) + 1;
  if (fields && found != fields)
    return "state_files commit: the row of " + stem + " has " + std::to_string(found) + " fields, expected " +
        std::to_string(fields);
  for (const auto &suffix : isopack::state_file_suffixes()) {
    const std::string problem = isopack::state_file_problem(stem, suffix);
    if (!problem.empty()) return "state_files commit: " + problem + "; the state is not recorded (is the disk full?)";
  }
  std::string problem = isopack::write_whole(stem + ".check", isopack::manifest_text(stem));
  if (problem.empty()) problem = isopack::write_whole(stem + ".row", row);
  if (problem.empty() && !table.empty()) {
    struct stat existing {};
    const bool fresh = stat(table.c_str(), &existing) != 0 || existing.st_size == 0;
    problem = isopack::append_whole(table, (fresh ? header + "\n" : std::string()) + row);
    if (!problem.empty()) problem += " (the state is complete: its row is " + stem + ".row)";
  }
  return problem.empty() ? "" : "state_files commit: " + problem;
}

std::string StateFiles::check(int narg, char **arg, bool &complete)
{
  const std::string stem = arg[1];
  size_t fields = 0;
  std::string table, header;
  bool files = true;
  const std::string bad = optional_keywords(narg, arg, 3, false, fields, table, header, &files);
  if (!bad.empty()) return "state_files check: " + bad;
  if (comm->me != 0) return "";
  const std::string row = stem + ".row";
  struct stat existing {};
  if (stat(row.c_str(), &existing) != 0) return "";
  std::string problem = isopack::row_problem(row, fields);
  if (problem.empty() && files) problem = isopack::state_problem(stem);
  complete = problem.empty();
  if (complete) return "";
  if (std::rename(row.c_str(), (row + ".torn").c_str()) != 0)
    return "state_files check: " + problem + "; and " + isopack::system_error("cannot move aside", row);
  error->warning(FLERR, "state_files: {}; the state is recomputed (its row is kept as {}.torn)", problem, row);
  return "";
}

std::string StateFiles::verify(int, char **arg)
{
  if (comm->me != 0) return "";
  const std::string stem = without_suffix(arg[1], ".restart");
  if (stem.empty()) return std::string("state_files verify: expected a restart file STEM.restart, got '") + arg[1] + "'";
  std::string problem = isopack::state_file_problem(stem, "restart");
  if (problem.empty()) problem = isopack::manifest_problem(stem, "restart");
  return problem.empty() ? "" : "state_files verify: " + problem + "; recompute that state (move its .row aside) or restore the file";
}

// The field NAME (a column of HEADER) of a state's row: FILE is the row or the state's restart; NONE
// (or the value after `missing`) if the state has no row or the row no such field.
std::string StateFiles::field(int narg, char **arg, std::string &value)
{
  const std::vector<std::string> columns = isopack::split_fields(substituted(arg[5]));
  const auto column = std::find(columns.begin(), columns.end(), std::string(arg[2]));
  if (column == columns.end())
    return std::string("state_files field: '") + arg[2] + "' is not one of the columns given after 'columns'";
  value = narg == 8 ? arg[7] : "NONE";
  if (comm->me != 0) return "";
  const std::string stem = without_suffix(arg[1], ".restart");
  const std::string row = stem.empty() ? std::string(arg[1]) : stem + ".row";
  std::string text;
  if (!isopack::read_text(row, text) || !isopack::row_problem(row, 0).empty()) return "";
  const auto fields = isopack::split_fields(text.substr(0, text.size() - 1));
  const size_t index = static_cast<size_t>(column - columns.begin());
  if (index < fields.size() && !fields[index].empty()) value = fields[index];
  return "";
}

// Whether a stage resumes from its checkpoint STEM.checkpoint (value: the checkpoint's step if it is
// whole, else -1). One that is not whole is named in a warning and moved aside to STEM.checkpoint.torn.
std::string StateFiles::resume(const std::string &stem, std::string &value)
{
  value = "-1";
  if (comm->me != 0) return "";
  std::string problem;
  const long long step = isopack::checkpoint_step(stem, problem);
  const std::string path = stem + ".checkpoint";
  if (problem.empty()) {
    value = std::to_string(step);
    return "";
  }
  if (std::rename(path.c_str(), (path + ".torn").c_str()) != 0)
    return "state_files resume: " + problem + "; and " + isopack::system_error("cannot move aside", path);
  error->warning(FLERR, "state_files resume: {}; the stage starts again (the file is kept as {}.torn)", problem, path);
  return "";
}

// Removes the checkpoint of a stage whose state is recorded.
std::string StateFiles::discard(const std::string &stem)
{
  if (comm->me != 0) return "";
  const std::string path = stem + ".checkpoint";
  if (std::remove(path.c_str()) != 0 && errno != ENOENT)
    return "state_files discard: " + isopack::system_error("cannot remove", path);
  return "";
}
