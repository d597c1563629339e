// SPDX-License-Identifier: GPL-2.0-only
#include "lammps_session.h"

#include "comm.h"
#include "force.h"
#include "pair.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <sstream>

using namespace LAMMPS_NS;

namespace isopack_test {

LammpsSession::LammpsSession(MPI_Comm comm, bool load) : comm_(comm)
{
  const char *args[] = {"isopack_test", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
  lmp = new LAMMPS(8, const_cast<char **>(args), comm);
  if (load) load_plugin();
}

LammpsSession::~LammpsSession()
{
  delete lmp;
}

void LammpsSession::load_plugin()
{
  command(std::string("plugin load ") + ISOPACK_PLUGIN_FILE);
}

void LammpsSession::command(const std::string &line)
{
  lmp->input->one(line);
}

void LammpsSession::commands(const std::string &block)
{
  std::istringstream lines(block);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    command(line);
  }
}

std::string LammpsSession::error_of(const std::string &line)
{
  try {
    command(line);
  } catch (LAMMPSException &e) {
    return e.what();
  }
  return "";
}

double LammpsSession::equal(const std::string &expression)
{
  command("variable isopack_test_probe equal " + expression);
  const int index = lmp->input->variable->find("isopack_test_probe");
  return lmp->input->variable->compute_equal(index);
}

bool LammpsSession::has_style(const std::string &category, const std::string &name)
{
  return lammps_has_style(lmp, category.c_str(), name.c_str()) != 0;
}

int LammpsSession::nprocs() const
{
  int n = 0;
  MPI_Comm_size(comm_, &n);
  return n;
}

namespace {

double *const *per_atom_array(Atom *atom, const std::string &name)
{
  if (name == "x") return atom->x;
  if (name == "v") return atom->v;
  if (name == "f") return atom->f;
  if (name == "omega") return atom->omega;
  if (name == "torque") return atom->torque;
  throw std::invalid_argument("unknown per-atom vector " + name);
}

std::vector<double> allgather(MPI_Comm comm, const std::vector<double> &mine)
{
  int nprocs = 0;
  MPI_Comm_size(comm, &nprocs);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int p = 1; p < nprocs; ++p) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<double> all(offsets[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 comm);
  return all;
}

}    // namespace

std::map<long, Vec3> LammpsSession::gather_vec3(const std::string &name)
{
  Atom *atom = lmp->atom;
  double *const *values = per_atom_array(atom, name);
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; ++i) {
    mine.push_back(static_cast<double>(atom->tag[i]));
    for (int k = 0; k < 3; ++k) mine.push_back(values[i][k]);
  }
  std::map<long, Vec3> result;
  const auto all = allgather(comm_, mine);
  for (size_t n = 0; n + 3 < all.size(); n += 4)
    result[static_cast<long>(all[n])] = {all[n + 1], all[n + 2], all[n + 3]};
  return result;
}

std::map<long, double> LammpsSession::gather_scalar(const std::string &name)
{
  Atom *atom = lmp->atom;
  const double *values = nullptr;
  if (name == "radius") values = atom->radius;
  else if (name == "rmass") values = atom->rmass;
  else throw std::invalid_argument("unknown per-atom scalar " + name);
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; ++i) {
    mine.push_back(static_cast<double>(atom->tag[i]));
    mine.push_back(values[i]);
  }
  std::map<long, double> result;
  const auto all = allgather(comm_, mine);
  for (size_t n = 0; n + 1 < all.size(); n += 2) result[static_cast<long>(all[n])] = all[n + 1];
  return result;
}

double max_difference(const std::map<long, Vec3> &a, const std::map<long, Vec3> &b)
{
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (const auto &[tag, value] : a) {
    auto other = b.find(tag);
    if (other == b.end()) return std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(value[k] - other->second[k]));
  }
  return worst;
}

double max_abs(const std::map<long, Vec3> &a)
{
  double worst = 0.0;
  for (const auto &entry : a)
    for (double component : entry.second) worst = std::max(worst, std::fabs(component));
  return worst;
}

void on_rank_zero_alone(const std::function<void(LammpsSession &)> &body)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  if (rank == 0) {
    try {
      LammpsSession session(alone);
      body(session);
    } catch (std::exception &e) {
      ADD_FAILURE() << "single-rank run failed: " << e.what();
    }
    MPI_Comm_free(&alone);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

std::string num(double x)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

std::string source_path(const std::string &relative)
{
  return std::string(ISOPACK_SOURCE_DIR) + "/" + relative;
}

std::string temp_path(const std::string &name)
{
  const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  std::string dir = std::string(ISOPACK_TEST_TMPDIR);
  return dir + "/" + info->test_suite_name() + "." + info->name() + ".np" + std::to_string(nprocs) + "." +
      name;
}

}    // namespace isopack_test
