// SPDX-License-Identifier: GPL-2.0-only
// fix press/quasistatic integrate yes: the grains' positions, velocities and spins, the cell and every
// output of the fix bit for bit those of fix nve/sphere with integrate no, at this run's rank count
// (lammps_np1, lammps_np2), with the passes shared and with the fix ordering that forbids sharing
// them; and the decks it refuses.
#include "lammps_session.h"
#include "packing_data.h"

#include "press_quasistatic_outputs.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

using isopack_test::LammpsSession;
using isopack_test::num;

namespace {

// A polydisperse (so that grains' kick factors differ) frictional FCC packing with overlaps, random
// velocities and spins, driven from about 70 kPa to 100 kPa: the cell moves at every step.
std::string packing()
{
  static std::string path;
  if (!path.empty()) return path;
  isopack_test::PackingSpec spec;
  spec.polydispersity = 0.01;
  path = isopack_test::temp_path("integrate.data");
  isopack_test::write_packing_data(path, spec);
  return path;
}

struct Trajectory {
  std::map<long, isopack_test::Vec3> x, v, omega;
  std::vector<double> outputs;    // the box lengths and tilts, then the fix's scalar and vector
};

// `before` and `after` the cell fix's line; fused: integrate yes, else fix nve/sphere; `between` runs
// between two halves of the run; `control` is the cell's.
Trajectory run_packing(const std::string &before, const std::string &after, bool fused, const std::string &between = "",
                       const std::string &control = "iso v_P")
{
  LammpsSession s;
  s.commands(isopack_test::packing_setup(packing()) + "pair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.7\n" +
             "variable P equal 1e5*(1.0+1e-3*step/300)\n" + (fused ? "" : "fix nve all nve/sphere\n") + before +
             "fix cell all press/quasistatic " + control + (fused ? " integrate yes" : "") + "\n" + after);
  Trajectory r;
  auto record_outputs = [&]() {
    for (const char *box : {"lx", "ly", "lz", "xy", "xz", "yz"}) r.outputs.push_back(s.equal(box));
    r.outputs.push_back(s.equal("f_cell"));
    for (int k = 1; k <= isopack::press_output::COUNT; k++)
      r.outputs.push_back(s.equal("f_cell[" + std::to_string(k) + "]"));
  };
  if (between.empty()) {
    s.command("run 300");
  } else {
    s.command("run 150");
    s.commands(between);
    s.command("run 0 post no");    // the set-up's measurement, of the changed state
    record_outputs();
    s.command("run 150");
  }
  r.x = s.gather_vec3("x");
  r.v = s.gather_vec3("v");
  r.omega = s.gather_vec3("omega");
  record_outputs();
  return r;
}

void expect_identical(const Trajectory &nve, const Trajectory &fused)
{
  EXPECT_TRUE(nve.x == fused.x) << "positions, largest difference " << isopack_test::max_difference(nve.x, fused.x);
  EXPECT_TRUE(nve.v == fused.v) << "velocities, largest difference " << isopack_test::max_difference(nve.v, fused.v);
  EXPECT_TRUE(nve.omega == fused.omega)
      << "spins, largest difference " << isopack_test::max_difference(nve.omega, fused.omega);
  ASSERT_EQ(nve.outputs.size(), fused.outputs.size());
  for (size_t k = 0; k < nve.outputs.size(); k++) EXPECT_EQ(nve.outputs[k], fused.outputs[k]) << "output " << k;
}

}    // namespace

// Both passes shared: nothing acts between the first half step and the remap, nor between the
// second half kick and the fix's sums (fix halt after the cell reads only).
TEST(PressQuasistaticIntegrate, FusedPassesGiveNveSphereBits)
{
  const std::string halt = "variable settled equal f_cell\nfix stop all halt 1 v_settled == 1 error continue\n";
  const Trajectory nve = run_packing("", halt, false), fused = run_packing("", halt, true);
  EXPECT_GT(isopack_test::max_abs(nve.v), 0.0);
  EXPECT_NE(nve.outputs[6 + isopack::press_output::RATE1], 0.0) << "the cell moves";
  expect_identical(nve, fused);
}

// Velocities and spins changed between two runs at the step the last pass summed: the set-up sums
// them anew.
TEST(PressQuasistaticIntegrate, SplitRunWithChangedSpinsGivesNveSphereBits)
{
  const std::string spins = "set group all omega 1.0 -2.0 3.0\n";
  expect_identical(run_packing("", "", false, spins), run_packing("", "", true, spins));
}

// fix momentum changes the velocities at the end of the step, before the cell's measurement; fix
// recenter moves the atoms after the first half step: neither pass may be shared, and the fix
// falls back to separate passes.
TEST(PressQuasistaticIntegrate, FixesBetweenThePassesGiveNveSphereBits)
{
  const std::string momentum = "fix zero all momentum 1 linear 1 1 1\n", recenter = "fix centre all recenter INIT INIT INIT\n";
  expect_identical(run_packing(momentum, recenter, false), run_packing(momentum, recenter, true));
}

// A simple shear that tilts the cell past half a side: the flip in pre_exchange comes after the
// shared pass of the first half step and the remap, as after the separate passes.
TEST(PressQuasistaticIntegrate, ShearThroughAFlipGivesNveSphereBits)
{
  const std::string tilt = "change_box all triclinic\nchange_box all xy final $(0.4995*lx) remap units box\n";
  const std::string shear = "x v_P y v_P z v_P xy rate 1.0";
  const Trajectory nve = run_packing(tilt, "", false, "", shear), fused = run_packing(tilt, "", true, "", shear);
  EXPECT_GT(nve.outputs.back(), 0.0) << "the cell flipped";
  expect_identical(nve, fused);
}

TEST(PressQuasistaticIntegrate, DecksItRefuseAreClearErrors)
{
  packing();
  const std::string setup = isopack_test::packing_setup(packing()) +
      "pair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.7\ngroup half id <= 50\n";
  auto message = [&](const std::string &lines, const std::string &failing) {
    LammpsSession s;
    s.commands(setup + lines);
    return s.error_of(failing);
  };
  const std::string fix = "fix cell all press/quasistatic iso 1e5 ";
  EXPECT_NE(message("", fix + "integrate maybe").find("integrate expects 'yes' or 'no', got 'maybe'"),
            std::string::npos);
  const std::string twice = message("fix nve all nve/sphere\n" + fix + "integrate yes\n", "run 0");
  EXPECT_NE(twice.find("'integrate yes' makes fix cell the grains' integrator, and fix nve (style nve/sphere) "
                       "integrates them too"),
            std::string::npos)
      << twice;
  EXPECT_NE(twice.find("'integrate no' (the default) with fix nve/sphere"), std::string::npos);
  EXPECT_NE(message("", "fix cell half press/quasistatic iso 1e5 integrate yes").find("needs group all, got group half"),
            std::string::npos);
  EXPECT_NE(message("run_style respa 2 2\n" + fix + "integrate yes\n", "run 0").find("does not support run_style respa"),
            std::string::npos);
}
