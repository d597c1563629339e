// SPDX-License-Identifier: GPL-2.0-only
// fix relax/quasistatic inside LAMMPS: `paper` is bit for bit the run without the fix; drag decays
// free grains exactly as exp(-c t / t_c); no scheme changes the forces the equilibrium test reads
// (they are the contact forces of the positions); every scheme leaves a static equilibrium as it is;
// FIRE's own time step is restored after the run; 1 rank = 2 ranks; bad arguments are clear errors.
#include "glass.h"
#include "lammps_session.h"
#include "packing_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using isopack_test::LammpsSession;
using isopack_test::num;

namespace {

using namespace isopack_test::glass;

// contact duration ~ 1.2 kappa^-1/2 tau (doc/model.md section 4)
double contact_time(double pressure)
{
  const double kappa = std::pow(PLANE_MODULUS / pressure, 2.0 / 3.0);
  return 1.2 * std::sqrt(MASS / (DIAMETER * pressure)) / std::sqrt(kappa);
}

constexpr double PRESSURE = 3e4;

// The schemes as the decks write them (rate and coefficient of the measured defaults)
const std::vector<std::string> SCHEMES = {"drag 0.1 contact " + num(contact_time(PRESSURE)), "fire",
                                          "fire dtmax 3", "cundall 0.3"};

std::string pair(double mu, double zeta)
{
  return "pair_style gran/hertz/mindlin\npair_coeff * * " + num(YOUNGS) + " " + num(POISSON) + " " + num(mu) + " " +
      num(zeta) + "\n";
}

// A jittered FCC packing of 108 beads with random velocities and spins, squeezed (its overlaps
// carry about 7e4 Pa) and driven by the cell to PRESSURE: a transient in which everything moves.
std::string packing()
{
  static std::string path;
  if (path.empty()) {
    path = isopack_test::temp_path("relax-packing.data");
    isopack_test::write_packing_data(path, isopack_test::PackingSpec{});
  }
  return path;
}

void start(LammpsSession &s, double zeta, const std::string &relax)
{
  s.commands(isopack_test::packing_setup(packing()) + pair(0.3, zeta) + "timestep " +
             num(0.05 * contact_time(PRESSURE)) + "\nneighbor 1e-4 bin\nfix nve all nve/sphere\n" +
             "fix cell all press/quasistatic iso " + num(PRESSURE) + "\n" +
             (relax.empty() ? "" : "fix relax all relax/quasistatic " + relax + "\n"));
}

struct Snapshot {
  std::map<long, isopack_test::Vec3> x, v, omega, f, torque;
  double box = 0.0;
};

Snapshot snapshot(LammpsSession &s)
{
  return {s.gather_vec3("x"), s.gather_vec3("v"), s.gather_vec3("omega"), s.gather_vec3("f"),
          s.gather_vec3("torque"), s.equal("lx")};
}

double largest_difference(const Snapshot &a, const Snapshot &b)
{
  return std::max({isopack_test::max_difference(a.x, b.x), isopack_test::max_difference(a.v, b.v),
                   isopack_test::max_difference(a.omega, b.omega), isopack_test::max_difference(a.f, b.f),
                   isopack_test::max_difference(a.torque, b.torque), std::fabs(a.box - b.box)});
}

// The driven packing after `steps` steps with the fix commands `relax` ("" : no fix relax), in a
// session of its own.
Snapshot run(const std::string &relax, int steps)
{
  LammpsSession s;
  start(s, 0.7, "");
  if (!relax.empty()) s.commands(relax + "\n");
  s.command("run " + std::to_string(steps));
  return snapshot(s);
}

}    // namespace

TEST(RelaxQuasistatic, PaperIsBitForBitTheRunWithoutTheFix)
{
  const Snapshot without = run("", 600);
  EXPECT_GT(isopack_test::max_abs(without.v), 0.0);
  EXPECT_EQ(largest_difference(without, run("fix relax all relax/quasistatic paper", 600)), 0.0);
  // and every other scheme does change the run
  for (const std::string &scheme : SCHEMES)
    EXPECT_GT(isopack_test::max_difference(without.v, run("fix relax all relax/quasistatic " + scheme, 600).v), 0.0)
        << scheme;
}

// Grains without contacts (far apart, no cell fix) and drag: v(t) = v0 exp(-c t / t_c), spins as well.
TEST(RelaxQuasistatic, DragDecaysFreeGrainsExactlyExponentially)
{
  LammpsSession s;
  const double tc = 2e-6, c = 0.5, dt = 1e-7;
  s.commands("units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n"
             "region box block 0 0.02 0 0.02 0 0.02\ncreate_box 1 box\n"
             "create_atoms 1 single 0.005 0.005 0.005 units box\ncreate_atoms 1 single 0.015 0.015 0.015 units box\n"
             "set type 1 diameter 1e-3\nset type 1 density 2500\n"
             "velocity all set 1e-3 -2e-3 3e-3\nset group all omega 5 -7 11\n" +
             pair(0.3, 0.7) + "timestep " + num(dt) + "\nfix nve all nve/sphere\n"
             "fix relax all relax/quasistatic drag " + num(c) + " contact " + num(tc) + "\nrun 1000\n");
  const double decay = std::exp(-c * 1000 * dt / tc);
  for (const auto &[id, v] : s.gather_vec3("v")) {
    EXPECT_NEAR(v[0], 1e-3 * decay, 1e-12 * 1e-3) << id;
    EXPECT_NEAR(v[1], -2e-3 * decay, 1e-12 * 2e-3) << id;
    EXPECT_NEAR(v[2], 3e-3 * decay, 1e-12 * 3e-3) << id;
  }
  for (const auto &[id, w] : s.gather_vec3("omega")) {
    EXPECT_NEAR(w[0], 5.0 * decay, 1e-12 * 5.0) << id;
    EXPECT_NEAR(w[2], 11.0 * decay, 1e-12 * 11.0) << id;
  }
}

// The equilibrium test reads atom->f and atom->torque: they must be the contact forces of the
// positions, not damped ones (as LAMMPS's fix damping/cundall would leave there). With zeta = 0
// the forces are those of positions and contact history alone, and the set-up force evaluation of a
// `run 0` (which advances no history) gives them again.
TEST(RelaxQuasistatic, ForcesSeenByTheEquilibriumTestAreTheContactForces)
{
  for (const std::string &scheme : SCHEMES) {
    LammpsSession s;
    start(s, 0.0, scheme);
    s.command("run 300");
    const auto f = s.gather_vec3("f"), torque = s.gather_vec3("torque");
    const double force_ratio = s.equal("f_cell[8]");
    s.command("run 0 post no");
    // round-off of sums of contact forces of order P a^2 (the net forces are much smaller); a damped
    // force would differ by a fraction of the net force itself
    const double unit = PRESSURE * DIAMETER * DIAMETER;
    ASSERT_GT(isopack_test::max_abs(f), 1e-9 * unit);
    EXPECT_LT(isopack_test::max_difference(f, s.gather_vec3("f")), 1e-12 * unit) << scheme;
    EXPECT_LT(isopack_test::max_difference(torque, s.gather_vec3("torque")), 1e-12 * unit * DIAMETER) << scheme;
    EXPECT_NEAR(s.equal("f_cell[8]"), force_ratio, 1e-12) << scheme;    // in P a^2
  }
}

// An FCC crystal at the Hertz spacing of its pressure, at rest: every force vanishes by symmetry and
// the stress is the target. No scheme may move it, and the test sees an equilibrium at every step.
TEST(RelaxQuasistatic, EverySchemeLeavesAStaticEquilibriumAsItIs)
{
  const double pressure = 1e5;
  double distance = DIAMETER;    // P = 2 sqrt(2) N / d^2, N = (E~ sqrt(a) / 3) h^{3/2}
  for (int k = 0; k < 100; k++)
    distance = DIAMETER - std::pow(3.0 * pressure * distance * distance / (2.0 * std::sqrt(2.0)) /
                                       (PLANE_MODULUS * std::sqrt(DIAMETER)), 2.0 / 3.0);
  const double cell = std::sqrt(2.0) * distance;
  for (const std::string &scheme : SCHEMES) {
    LammpsSession s;
    s.commands("units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n"
               "lattice custom " + num(cell) + " a1 1 0 0 a2 0 1 0 a3 0 0 1 basis 0 0 0 basis 0.5 0.5 0 "
               "basis 0.5 0 0.5 basis 0 0.5 0.5\nregion box block 0 2 0 2 0 2\ncreate_box 1 box\n"
               "create_atoms 1 box\nset type 1 diameter 1e-3\nset type 1 density 2500\n" +
               pair(0.3, 0.7) + "timestep " + num(0.05 * contact_time(pressure)) +
               "\nneighbor 1e-4 bin\nfix nve all nve/sphere\nfix cell all press/quasistatic iso " + num(pressure) +
               "\nfix relax all relax/quasistatic " + scheme + "\nrun 0\n");
    ASSERT_EQ(s.equal("f_cell"), 1.0) << scheme;
    const auto x0 = s.gather_vec3("x");
    const double side = s.equal("lx");
    s.command("variable out equal f_cell");
    s.command("fix watch all halt 1 v_out == 0 error continue");
    s.command("run 500");
    EXPECT_EQ(s.equal("step"), 500.0) << scheme << ": the equilibrium was left";
    EXPECT_EQ(s.equal("f_cell"), 1.0) << scheme;
    EXPECT_LT(isopack_test::max_difference(x0, s.gather_vec3("x")), 1e-12 * DIAMETER) << scheme;
    EXPECT_NEAR(s.equal("lx"), side, 1e-12 * side) << scheme;
  }
}

// FIRE with its own time step changes dt during the run, never beyond dtmax, and gives the deck's
// back at the end of the run.
TEST(RelaxQuasistatic, FireTimeStepIsRestoredAfterTheRun)
{
  LammpsSession s;
  start(s, 0.7, "fire dtmax 3");
  const double dt = s.equal("dt");
  // (fix relax is defined before the halts: its end_of_step sets the next step's dt first)
  s.commands("variable grown equal f_relax[2]>" + num(1.5 * dt) + "\nvariable beyond equal f_relax[2]>" +
             num(3.0 * dt * (1.0 + 1e-12)) + "\nfix grew all halt 1 v_grown > 0 error continue\n"
             "fix cap all halt 1 v_beyond > 0 error continue\nrun 3000\n");
  EXPECT_LT(s.equal("step"), 3000.0) << "FIRE's time step never grew by 1.5";
  EXPECT_EQ(s.equal("dt"), dt) << "restored after the run";
  s.command("unfix grew");
  s.command("run 3000");
  EXPECT_EQ(s.equal("step"), s.equal("f_relax[4]"));    // every step applied, none beyond dtmax
  EXPECT_EQ(s.equal("dt"), dt);
  EXPECT_GT(s.equal("f_relax[3]"), 0.0);    // some P <= 0 stops
  EXPECT_LE(s.equal("f_relax[1]"), 0.25);
}

// The gate: the scheme acts only on steps where the variable is nonzero.
TEST(RelaxQuasistatic, ClosedGateIsThePaperDynamics)
{
  const Snapshot paper = run("", 300);
  for (const std::string &scheme : SCHEMES) {
    const Snapshot gated = run("variable shut equal 0\nfix relax all relax/quasistatic " + scheme + " gate v_shut", 300);
    EXPECT_EQ(largest_difference(paper, gated), 0.0) << scheme;
  }
  LammpsSession s;
  start(s, 0.7, "fire gate v_shut");
  s.commands("variable shut equal 0\nrun 100\n");
  EXPECT_EQ(s.equal("f_relax[4]"), 0.0) << "no step applied";
  EXPECT_EQ(s.equal("f_relax[5]"), 0.0) << "the gate's value";
  s.commands("variable shut equal step>150\nrun 100\n");
  EXPECT_EQ(s.equal("f_relax[4]"), 50.0) << "applied once open";
}

TEST(RelaxQuasistatic, OneRankEqualsTwoRanks)
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs != 2) GTEST_SKIP() << "needs 2 ranks";
  packing();
  for (const std::string &scheme : SCHEMES) {
    const Snapshot both = run("fix relax all relax/quasistatic " + scheme, 600);
    isopack_test::on_rank_zero_alone([&](LammpsSession &s) {
      start(s, 0.7, scheme);
      s.command("run 600");
      const Snapshot one = snapshot(s);
      const double dx = isopack_test::max_difference(one.x, both.x);
      std::printf("%s ranks: dx %g dv %g\n", scheme.c_str(), dx, isopack_test::max_difference(one.v, both.v));
      EXPECT_LT(dx, 1e-10 * DIAMETER) << scheme;
      // (FIRE's velocities are discontinuous: a power test within round-off of zero may stop the
      // grains at one rank count and not at the other; against the start's velocity scale)
      EXPECT_LT(isopack_test::max_difference(one.v, both.v), 1e-7 * isopack_test::PackingSpec{}.speed) << scheme;
      EXPECT_NEAR(one.box, both.box, 1e-10 * DIAMETER) << scheme;
    });
  }
}

TEST(RelaxQuasistatic, BadArgumentsAreClearErrors)
{
  auto message = [](const std::string &line) {
    LammpsSession s;
    s.commands("units si\natom_style sphere\nboundary p p p\nregion box block 0 3e-3 0 3e-3 0 3e-3\n"
               "create_box 1 box\ncreate_atoms 1 single 1e-3 1e-3 1e-3 units box\n" +
               pair(0.3, 0.7) + "timestep 1e-7\nfix nve all nve/sphere\n");
    return s.error_of(line);
  };
  const std::string fix = "fix relax all relax/quasistatic";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {fix, "no scheme given"},
      {fix + " viscous", "unknown scheme 'viscous'; the scheme is one of paper, drag, fire, cundall"},
      {fix + " drag", "drag needs its rate (a number > 0, in 1 / contact time)"},
      {fix + " drag -1 contact 1e-6", "drag expects its rate (a number > 0, in 1 / contact time), got '-1'"},
      {fix + " drag abc contact 1e-6", "got 'abc'"},
      {fix + " drag 0.1", "drag needs the binary contact duration"},
      {fix + " drag 0.1 contact 0", "contact expects a time > 0 or v_name, got '0'"},
      {fix + " drag 0.1 contact", "keyword 'contact' needs a value"},
      {fix + " cundall 1.5", "cundall expects its coefficient (a number in (0, 1)), got '1.5'"},
      {fix + " fire dtmax 0.5", "dtmax expects a number >= 1"},
      {fix + " fire alpha 2", "alpha expects a number in (0, 1), got '2'"},
      {fix + " fire delay -3", "delay expects an integer >= 0, got '-3'"},
      {fix + " fire delay 99999999999999999999", "delay expects an integer >= 0, got '99999999999999999999'"},
      {fix + " drag 0.1 contact 1e-6 dtmax 3", "keyword 'dtmax' is a parameter of the scheme fire, not of drag"},
      {fix + " fire gate 1", "gate expects v_name (an equal-style variable), got '1'"},
      {fix + " fire speed 3", "unknown keyword 'speed'"},
  };
  for (const auto &[line, expected] : cases) {
    const std::string got = message(line);
    EXPECT_NE(got.find(expected), std::string::npos) << line << "\n  gave: " << got;
    EXPECT_NE(got.find("fix relax/quasistatic"), std::string::npos) << line;
  }
  // variables are checked when the run starts
  auto at_run = [](const std::string &setup) {
    LammpsSession s;
    s.commands("units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n"
               "region box block 0 3e-3 0 3e-3 0 3e-3\ncreate_box 1 box\n"
               "create_atoms 1 single 1e-3 1e-3 1e-3 units box\nset type 1 diameter 1e-3\nset type 1 density 2500\n" +
               pair(0.3, 0.7) + "timestep 1e-7\nfix nve all nve/sphere\n" + setup);
    return s.error_of("run 1");
  };

  EXPECT_NE(at_run("fix relax all relax/quasistatic fire gate v_nothing\n")
                .find("variable 'nothing' given for gate does not exist"),
            std::string::npos);
  EXPECT_NE(at_run("variable tc equal -1\nfix relax all relax/quasistatic drag 0.1 contact v_tc\n")
                .find("contact from variable 'tc' is -1 at step 0; it must be a time > 0"),
            std::string::npos);
  EXPECT_NE(at_run("variable tc atom 1\nfix relax all relax/quasistatic drag 0.1 contact v_tc\n")
                .find("variable 'tc' given for contact must be equal-style"),
            std::string::npos);
}
