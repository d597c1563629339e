// SPDX-License-Identifier: GPL-2.0-only
// fix checkpoint (doc/fix_checkpoint.md): a run with checkpoints is the same bits as one without; the
// checkpoint is a whole restart file of the state at the step it names, contact history included, read
// back by state_files resume and read_restart; a torn one is set aside; bad input stops every rank.
#include "contact_rows.h"
#include "lammps_session.h"
#include "packing_data.h"

#include <gtest/gtest.h>

#include <mpi.h>

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

using isopack_test::LammpsSession;

namespace {

// 108 glass beads of an FCC packing moving at about 2 m/s against each other, with a neighbour skin of
// 5e-4 diameters and no damping: the lists are rebuilt every few tens of steps, the contacts come and go.
std::string moving_packing()
{
  static std::string path;
  if (!path.empty()) return path;
  path = isopack_test::temp_path("checkpoint-packing.data");
  isopack_test::PackingSpec spec;
  spec.speed = 2.0;
  isopack_test::write_packing_data(path, spec);
  return path;
}

std::string system_lines()
{
  return isopack_test::packing_setup(moving_packing()) + "neighbor 5e-7 bin\n"
         "pair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.0\n"
         "fix nve all nve/sphere\nfix cell all press/quasistatic iso 1e5\n";
}

std::string fresh_path(const std::string &name)
{
  const std::string path = isopack_test::temp_path(name);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    std::remove(path.c_str());
    std::remove((path + ".torn").c_str());
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return path;
}

struct Trajectory {
  std::map<long, isopack_test::Vec3> x, v, omega;
  double lx = 0.0;
};

Trajectory trajectory(LammpsSession &s)
{
  return {s.gather_vec3("x"), s.gather_vec3("v"), s.gather_vec3("omega"), s.equal("lx")};
}

void expect_same_bits(const Trajectory &a, const Trajectory &b)
{
  EXPECT_EQ(isopack_test::max_difference(a.x, b.x), 0.0);
  EXPECT_EQ(isopack_test::max_difference(a.v, b.v), 0.0);
  EXPECT_EQ(isopack_test::max_difference(a.omega, b.omega), 0.0);
  EXPECT_EQ(a.lx, b.lx);
}

std::string text_of(const std::string &path)
{
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return file ? text.str() : "(missing)";
}

}    // namespace

TEST(FixCheckpoint, ARunWithCheckpointsIsTheSameBitsAsOneWithout)
{
  moving_packing();
  const std::string stem = fresh_path("same-bits");
  Trajectory without, with;
  double checkpoint_step = 0.0;
  {
    LammpsSession s;
    s.commands(system_lines());
    s.command("fix ck all checkpoint 500 " + stem + ".checkpoint");
    s.command("run 3000");
    with = trajectory(s);
    EXPECT_EQ(s.equal("f_ck[1]"), 6.0);
    checkpoint_step = s.equal("f_ck");
    EXPECT_EQ(checkpoint_step, 3000.0);
    // what a deck resuming the stage is told: the checkpoint's own step
    s.command("state_files resume " + stem + " resume_step");
    EXPECT_EQ(s.equal("v_resume_step"), checkpoint_step);
  }
  {
    LammpsSession s;
    s.commands(system_lines());
    s.command("run 3000");
    without = trajectory(s);
  }
  expect_same_bits(without, with);
  // LAMMPS's own restart output forces a build at each restart step: other bits from there on, which
  // this comparison sees
  {
    LammpsSession s;
    s.commands(system_lines());
    s.command("restart 500 " + stem + ".a " + stem + ".b");
    s.command("run 3000");
    EXPECT_GT(isopack_test::max_difference(without.x, s.gather_vec3("x")), 0.0);
  }
  // the checkpoint holds the state of its step (read_restart wraps into the box the atoms that left it
  // since the last build: their positions are compared modulo the box)
  LammpsSession s;
  s.command("read_restart " + stem + ".checkpoint");
  EXPECT_EQ(s.equal("step"), checkpoint_step);
  Trajectory read_back = trajectory(s);
  EXPECT_EQ(read_back.lx, with.lx);
  for (auto &[id, position] : read_back.x)
    for (int k = 0; k < 3; ++k) {
      const double shift = std::round((with.x[id][k] - position[k]) / with.lx);
      position[k] += shift * with.lx;
    }
  EXPECT_LT(isopack_test::max_difference(read_back.x, with.x), 1e-15 * with.lx);
  EXPECT_EQ(isopack_test::max_difference(read_back.v, with.v), 0.0);
  EXPECT_EQ(isopack_test::max_difference(read_back.omega, with.omega), 0.0);
}

// The contact forces by pair, as the pair style last evaluated them (a swapped pair: the force on the
// other atom).
std::map<std::pair<long, long>, isopack_test::Vec3> tangential_forces(LammpsSession &s)
{
  std::map<std::pair<long, long>, isopack_test::Vec3> forces;
  for (const auto &row : isopack_test::contact_rows(s, "cl")) {
    const long first = std::lround(row[isopack_test::ID1]), second = std::lround(row[isopack_test::ID2]);
    const double sign = first < second ? 1.0 : -1.0;
    forces[{std::min(first, second), std::max(first, second)}] = {
        sign * row[isopack_test::TX], sign * row[isopack_test::TY], sign * row[isopack_test::TZ]};
  }
  return forces;
}

// The force evaluation at the set-up of a run from the checkpoint advances no history: it gives the
// tangential forces of the checkpoint's step only if the history written is that step's (the history
// fix copies it from the lists to the atoms in its write_restart; a history of the last build, one step
// or more behind, would fail here).
TEST(FixCheckpoint, TheCheckpointHoldsTheContactHistoryOfItsStep)
{
  moving_packing();
  const std::string stem = fresh_path("history");
  std::map<std::pair<long, long>, isopack_test::Vec3> at_step, read_back;
  {
    LammpsSession s;
    s.commands(system_lines());
    s.command("compute cl all contact/local");
    s.command("fix ck all checkpoint 500 " + stem + ".checkpoint");
    s.command("run 1500");
    at_step = tangential_forces(s);
  }
  {
    LammpsSession s;
    s.command("read_restart " + stem + ".checkpoint");
    s.command("compute cl all contact/local");
    s.command("run 0");
    read_back = tangential_forces(s);
  }
  ASSERT_GT(at_step.size(), 50u);
  ASSERT_EQ(at_step.size(), read_back.size());
  double largest = 0.0, difference = 0.0;
  for (const auto &[pair, force] : at_step) {
    ASSERT_EQ(read_back.count(pair), 1u) << pair.first << "-" << pair.second;
    for (int k = 0; k < 3; ++k) {
      largest = std::max(largest, std::fabs(force[k]));
      difference = std::max(difference, std::fabs(force[k] - read_back[pair][k]));
    }
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(difference, 1e-12 * largest) << "largest tangential force " << largest;
}

TEST(FixCheckpoint, ATornCheckpointIsMovedAsideAndTheStageStartsAgain)
{
  moving_packing();
  const std::string stem = fresh_path("torn");
  LammpsSession s;
  s.commands(system_lines());
  s.command("fix ck all checkpoint 100 " + stem + ".checkpoint");
  s.command("run 300");
  const std::string whole = text_of(stem + ".checkpoint");
  MPI_Barrier(MPI_COMM_WORLD);    // every rank has read it whole before rank 0 cuts it
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) std::ofstream(stem + ".checkpoint", std::ios::binary) << whole.substr(0, whole.size() / 2);
  MPI_Barrier(MPI_COMM_WORLD);
  s.command("state_files resume " + stem + " resume_step");
  EXPECT_EQ(s.equal("v_resume_step"), -1.0);
  EXPECT_EQ(text_of(stem + ".checkpoint"), "(missing)");
  EXPECT_EQ(text_of(stem + ".checkpoint.torn").size(), whole.size() / 2);
  s.command("run 200");    // the next checkpoint is whole again, and discard removes it
  s.command("state_files resume " + stem + " resume_step");
  EXPECT_GE(s.equal("v_resume_step"), 400.0);
  s.command("state_files discard " + stem);
  EXPECT_EQ(text_of(stem + ".checkpoint"), "(missing)");
  s.command("state_files resume " + stem + " resume_step");
  EXPECT_EQ(s.equal("v_resume_step"), -1.0);
}

TEST(FixCheckpoint, BadInputStopsWithTheExpectedForm)
{
  moving_packing();
  LammpsSession s;
  s.commands(system_lines());
  const std::string form = "expected 'fix ID all checkpoint N FILE' (N: steps, an integer >= 1)";
  EXPECT_NE(s.error_of("fix ck all checkpoint").find(form), std::string::npos);
  EXPECT_NE(s.error_of("fix ck all checkpoint 0 a.checkpoint").find("N must be an integer >= 1, got '0'"),
            std::string::npos);
  EXPECT_NE(s.error_of("fix ck all checkpoint 1e3 a.checkpoint").find("N must be an integer >= 1, got '1e3'"),
            std::string::npos);
  EXPECT_NE(s.error_of("fix ck all checkpoint 10 a.checkpoint wait 3").find(form + ", got 4 argument(s)"),
            std::string::npos);
  EXPECT_NE(s.error_of("fix ck all checkpoint 10 a.%.checkpoint").find("may not hold '%' or '*'"), std::string::npos);
  s.command("group two id 1 2");
  EXPECT_NE(s.error_of("fix ck two checkpoint 10 a.checkpoint").find("group 'two': a checkpoint holds the whole system"),
            std::string::npos);
  s.command("fix ck all checkpoint 10 " + isopack_test::temp_path("absent-dir") + "/a.checkpoint");
  EXPECT_NE(s.error_of("run 0").find("cannot write"), std::string::npos);
  s.command("unfix ck");
  // the checkpoint must follow the fixes whose end-of-step state it keeps
  s.command("unfix cell");
  s.command("fix ck all checkpoint 10 " + isopack_test::temp_path("order.checkpoint"));
  s.command("fix cell all press/quasistatic iso 1e5");
  EXPECT_NE(s.error_of("run 0").find("fix cell (press/quasistatic) keeps a state that changes at the end of a step"),
            std::string::npos);
}
