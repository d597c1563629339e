// SPDX-License-Identifier: GPL-2.0-only
// A LAMMPS instance in the test process, with the IsoPack plugin loaded, and helpers that gather
// per-atom data by atom ID over all ranks (so results compare across rank counts).
#ifndef ISOPACK_TEST_LAMMPS_SESSION_H
#define ISOPACK_TEST_LAMMPS_SESSION_H

#include "atom.h"
#include "exceptions.h"
#include "input.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "variable.h"

#include <array>
#include <functional>
#include <map>
#include <mpi.h>
#include <string>
#include <vector>

namespace isopack_test {

using Vec3 = std::array<double, 3>;

class LammpsSession {
 public:
  // comm: the ranks that run this instance (MPI_COMM_WORLD by default).
  explicit LammpsSession(MPI_Comm comm = MPI_COMM_WORLD, bool load_plugin = true);
  ~LammpsSession();
  LammpsSession(const LammpsSession &) = delete;
  LammpsSession &operator=(const LammpsSession &) = delete;

  void command(const std::string &line);
  void commands(const std::string &block);    // several lines at once
  void load_plugin();
  // Runs a command expected to fail; returns LAMMPS's error message ("" if it did not fail).
  std::string error_of(const std::string &line);

  double equal(const std::string &expression);    // value of an equal-style expression
  bool has_style(const std::string &category, const std::string &name);

  // per-atom vectors gathered by atom ID on every rank: "x", "v", "f", "omega", "torque", "radius"
  std::map<long, Vec3> gather_vec3(const std::string &name);
  std::map<long, double> gather_scalar(const std::string &name);
  int nprocs() const;

  LAMMPS_NS::LAMMPS *lmp = nullptr;

 private:
  MPI_Comm comm_;
};

// Largest absolute component difference between two gathered maps (infinity if the IDs differ).
double max_difference(const std::map<long, Vec3> &a, const std::map<long, Vec3> &b);
double max_abs(const std::map<long, Vec3> &a);

// Runs body with a LAMMPS instance on rank 0 alone while the other ranks wait: the second half of
// a "1 rank = 2 ranks" test (only one live instance per process has the plugin's styles, so the
// parallel instance must be gone first). An exception on rank 0 is a test failure, never a hang.
void on_rank_zero_alone(const std::function<void(LammpsSession &)> &body);

// exact decimal form of a number for an input line (std::to_string keeps 6 decimals only)
std::string num(double x);

std::string source_path(const std::string &relative);
std::string temp_path(const std::string &name);    // unique per test and rank count, shared by ranks

}    // namespace isopack_test

#endif
