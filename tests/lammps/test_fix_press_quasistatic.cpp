// SPDX-License-Identifier: GPL-2.0-only
// fix press/quasistatic inside LAMMPS: Hertz crystals end at their analytic spacings, the rate cap
// holds at every step, each equilibrium criterion decides alone, rattler spin, disordered packings
// at 10 kPa, split run = continuous run, restart continuity, 1 rank = 2 ranks, and bad input.
#include "lammps_session.h"
#include "outputs_file.h"

#include "press_quasistatic_outputs.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using isopack_test::LammpsSession;
using isopack_test::num;

namespace {

// glass (doc/model.md section 1)
constexpr double YOUNGS = 70e9, POISSON = 0.3, DIAMETER = 1e-3, DENSITY = 2500.0;
const double PLANE_MODULUS = YOUNGS / (1.0 - POISSON * POISSON);
const double MASS = DENSITY * M_PI * DIAMETER * DIAMETER * DIAMETER / 6.0;

// vector indices, 1-based, by name (press_quasistatic_outputs.h)
using namespace isopack::press_output;

// Hertz force of two equal beads (eq. 1): N = (E~ sqrt(a) / 3) h^{3/2}, and its inverse.
double hertz(double overlap)
{
  return PLANE_MODULUS * std::sqrt(DIAMETER) / 3.0 * std::pow(overlap, 1.5);
}
double hertz_overlap(double force)
{
  return std::pow(3.0 * force / (PLANE_MODULUS * std::sqrt(DIAMETER)), 2.0 / 3.0);
}

// Simple cubic crystal: sigma_alpha = N(a - s_alpha) / (s_beta s_gamma); solved by fixed point.
void simple_cubic_spacings(const double target[3], double spacing[3])
{
  for (int k = 0; k < 3; k++) spacing[k] = DIAMETER;
  for (int iteration = 0; iteration < 100; iteration++)
    for (int k = 0; k < 3; k++)
      spacing[k] = DIAMETER - hertz_overlap(target[k] * spacing[(k + 1) % 3] * spacing[(k + 2) % 3]);
}

// FCC crystal: P = 2 sqrt(2) N(a - d) / d^2 with d the nearest-neighbour distance.
double fcc_distance(double pressure)
{
  double d = DIAMETER;
  for (int iteration = 0; iteration < 100; iteration++)
    d = DIAMETER - hertz_overlap(pressure * d * d / (2.0 * std::sqrt(2.0)));
  return d;
}

// contact duration ~ 1.2 kappa^-1/2 tau (doc/model.md section 4)
double contact_time(double pressure)
{
  const double kappa = std::pow(PLANE_MODULUS / pressure, 2.0 / 3.0);
  return 1.2 * std::sqrt(MASS / (DIAMETER * pressure)) / std::sqrt(kappa);
}

std::string header(const std::string &newton = "on")
{
  return "units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\nnewton " + newton + "\n";
}

std::string material(double mu, double zeta = 0.7)
{
  return "pair_style gran/hertz/mindlin\npair_coeff * * " + num(YOUNGS) + " " + num(POISSON) + " " + num(mu) +
      " " + num(zeta) + "\n";
}

std::string grains(double dt)
{
  return "timestep " + num(dt) + "\nneighbor " + num(0.1 * DIAMETER) + " bin\nfix nve all nve/sphere\n";
}

// Crystal of touching beads, cells^3 cubic cells; lattice "sc" or "fcc".
void build_crystal(LammpsSession &s, const std::string &lattice, int cells, int types = 1)
{
  const double cell = lattice == "sc" ? DIAMETER : std::sqrt(2.0) * DIAMETER;
  const std::string basis = lattice == "sc" ? " basis 0 0 0"
                                            : " basis 0 0 0 basis 0.5 0.5 0 basis 0.5 0 0.5 basis 0 0.5 0.5";
  s.commands(header() + "lattice custom " + num(cell) + " a1 1 0 0 a2 0 1 0 a3 0 0 1" + basis +
             "\nregion box block 0 " + num(cells) + " 0 " + num(cells) + " 0 " + num(cells) +
             "\ncreate_box " + std::to_string(types) + " box\ncreate_atoms 1 box\nset type 1 diameter " +
             num(DIAMETER) + "\nset type 1 density " + num(DENSITY) + "\n");
}

// A run that stops at equilibrium (the fix's scalar) or after max_steps.
void run_to_equilibrium(LammpsSession &s, long max_steps, const std::string &fix = "cell")
{
  s.command("variable equilibrium equal f_" + fix);
  s.command("fix stop all halt 1 v_equilibrium == 1 error continue");
  s.command("run " + std::to_string(max_steps));
  s.command("unfix stop");
}

double entry(LammpsSession &s, int index, const std::string &fix = "cell")
{
  return s.equal("f_" + fix + "[" + std::to_string(index) + "]");
}

// Frictional Hertz grains (dt from the contact time at `pressure`) under the cell fix `commands`
// defines as ID cell, run to its equilibrium; true when it was reached.
bool equilibrate(LammpsSession &s, double pressure, const std::string &commands)
{
  s.commands(material(0.3) + grains(0.05 * contact_time(pressure)) + commands);
  run_to_equilibrium(s, 20000);
  return s.equal("f_cell") == 1.0;
}

// A granular gas written as a data file by rank 0 (same atom IDs on every rank count): n beads at
// solid fraction phi, random positions without overlap, random velocities and spins.
void write_gas(const std::string &path, int n, double phi, unsigned seed)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    const double side = std::cbrt(n * M_PI / 6.0 * std::pow(DIAMETER, 3) / phi);
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> where(0.0, side), speed(-0.05, 0.05), spin(-50.0, 50.0);
    std::vector<std::array<double, 3>> centres;
    while (static_cast<int>(centres.size()) < n) {
      const std::array<double, 3> c = {where(gen), where(gen), where(gen)};
      bool free = true;
      for (const auto &o : centres) {
        double d2 = 0.0;
        for (int k = 0; k < 3; k++) {
          double d = c[k] - o[k];
          d -= side * std::round(d / side);
          d2 += d * d;
        }
        if (d2 < DIAMETER * DIAMETER * 1.0001) {
          free = false;
          break;
        }
      }
      if (free) centres.push_back(c);
    }
    std::ofstream out(path);
    out.precision(17);
    out << "gas for fix press/quasistatic tests\n\n" << n << " atoms\n1 atom types\n\n";
    for (const char *axis : {"x", "y", "z"}) out << "0 " << side << " " << axis << "lo " << axis << "hi\n";
    out << "\nAtoms # sphere\n\n";
    for (int i = 0; i < n; i++)
      out << i + 1 << " 1 " << DIAMETER << " " << DENSITY << " " << centres[i][0] << " " << centres[i][1] << " "
          << centres[i][2] << "\n";
    out << "\nVelocities\n\n";
    for (int i = 0; i < n; i++)
      out << i + 1 << " " << speed(gen) << " " << speed(gen) << " " << speed(gen) << " " << spin(gen) << " "
          << spin(gen) << " " << spin(gen) << "\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

// The gas, compressed with the fix towards 10 kPa. imax bounds the rate while the packing is loose;
// once it jams the stiffness of the contacts sets the rate (cell_controller.h).
constexpr double GAS_PRESSURE = 1e4;
void compress_gas(LammpsSession &s, const std::string &data, double mu, double imax, const std::string &newton = "on")
{
  s.commands(header(newton) + "read_data " + data + "\n" + material(mu) + grains(0.08 * contact_time(GAS_PRESSURE)) +
             "fix cell all press/quasistatic iso " + num(GAS_PRESSURE) + " imax " + num(imax) + "\n");
}

// Per-atom positions and spins by ID, and the box, for comparisons.
struct Snapshot {
  std::map<long, isopack_test::Vec3> x, v, omega;
  double box[3];
  double stress[3];
};

Snapshot snapshot(LammpsSession &s)
{
  Snapshot snap;
  snap.x = s.gather_vec3("x");
  snap.v = s.gather_vec3("v");
  snap.omega = s.gather_vec3("omega");
  snap.box[0] = s.equal("lx");
  snap.box[1] = s.equal("ly");
  snap.box[2] = s.equal("lz");
  for (int k = 0; k < 3; k++) snap.stress[k] = entry(s, SIGMA1 + k);
  return snap;
}

void expect_same(const Snapshot &a, const Snapshot &b, double position_tol, double relative_tol)
{
  EXPECT_LT(isopack_test::max_difference(a.x, b.x), position_tol);
  const double speed = std::max(isopack_test::max_abs(a.v), 1e-30);
  EXPECT_LT(isopack_test::max_difference(a.v, b.v), relative_tol * speed);
  const double spin = std::max(isopack_test::max_abs(a.omega), 1e-30);
  EXPECT_LT(isopack_test::max_difference(a.omega, b.omega), relative_tol * spin);
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(a.box[k], b.box[k], position_tol) << "axis " << k;
    EXPECT_NEAR(a.stress[k], b.stress[k], relative_tol * std::fabs(a.stress[k])) << "axis " << k;
  }
}

}    // namespace

// ---------------------------------------------------------------- analytic crystals

TEST(PressQuasistatic, SimpleCubicCrystalEndsAtHertzSpacing)
{
  LammpsSession s;
  build_crystal(s, "sc", 3);
  const double pressure = 1e4;
  ASSERT_TRUE(equilibrate(s, pressure, "fix cell all press/quasistatic iso " + num(pressure)));
  const double target[3] = {pressure, pressure, pressure};
  double spacing[3];
  simple_cubic_spacings(target, spacing);
  EXPECT_NEAR(s.equal("lx") / 3.0, spacing[0], 1e-6 * spacing[0]);
  EXPECT_NEAR(s.equal("ly") / 3.0, spacing[1], 1e-6 * spacing[1]);
  EXPECT_NEAR(s.equal("lz") / 3.0, spacing[2], 1e-6 * spacing[2]);
  // the overlap itself, a far finer measure: 1e-4 in stress is 2/3 1e-4 in overlap, and the
  // viscous stress of the last, slow cell motion is part of the stress (eq. 5)
  EXPECT_NEAR(DIAMETER - s.equal("lx") / 3.0, DIAMETER - spacing[0], 3e-4 * (DIAMETER - spacing[0]));
  EXPECT_NEAR(entry(s, SIGMA1), pressure, 1e-4 * pressure);
  EXPECT_NEAR(entry(s, COORDINATION), 6.0, 1e-12);
  EXPECT_NEAR(entry(s, PHI), M_PI / 6.0 * std::pow(DIAMETER / spacing[0], 3), 1e-6);
}

TEST(PressQuasistatic, FccCrystalEndsAtHertzSpacing)
{
  LammpsSession s;
  build_crystal(s, "fcc", 2);
  const double pressure = 1e5;
  ASSERT_TRUE(equilibrate(s, pressure, "fix cell all press/quasistatic iso " + num(pressure)));
  const double distance = fcc_distance(pressure);
  const double cell = std::sqrt(2.0) * distance;
  for (const char *side : {"lx", "ly", "lz"}) EXPECT_NEAR(s.equal(side) / 2.0, cell, 1e-6 * cell) << side;
  EXPECT_NEAR(entry(s, COORDINATION), 12.0, 1e-12);
}

TEST(PressQuasistatic, SimpleCubicCrystalUnderThreeStresses)
{
  LammpsSession s;
  build_crystal(s, "sc", 3);
  const double target[3] = {1e4, 2e4, 4e4};
  ASSERT_TRUE(equilibrate(s, target[2], "variable sy equal " + num(target[1]) +
                                             "\nfix cell all press/quasistatic x " + num(target[0]) +
                                             " y v_sy z " + num(target[2])));
  double spacing[3];
  simple_cubic_spacings(target, spacing);
  const char *sides[3] = {"lx", "ly", "lz"};
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(s.equal(sides[k]) / 3.0, spacing[k], 1e-6 * spacing[k]) << sides[k];
    EXPECT_NEAR(DIAMETER - s.equal(sides[k]) / 3.0, DIAMETER - spacing[k], 1e-3 * (DIAMETER - spacing[k]));
    EXPECT_NEAR(entry(s, SIGMA1 + k), target[k], 1e-4 * target[k]);
  }
  // the three overlaps are distinct: each axis got its own stress
  EXPECT_GT(spacing[0] - spacing[1], 1e-3 * (DIAMETER - spacing[0]));
  EXPECT_GT(spacing[1] - spacing[2], 1e-3 * (DIAMETER - spacing[1]));
}

// ---------------------------------------------------------------- rate cap

TEST(PressQuasistatic, RateCapHoldsAtEveryStepWhenTargetChangesTenfold)
{
  LammpsSession s;
  build_crystal(s, "sc", 3);
  const double imax = 1e-3;
  ASSERT_TRUE(equilibrate(s, 1e5, "variable P equal 1e4\nfix cell all press/quasistatic iso v_P imax " + num(imax)));

  const std::string record = isopack_test::temp_path("rates.txt");
  s.command("fix record all ave/time 1 1 1 f_cell[4] f_cell[5] f_cell[6] f_cell[7] v_P file " + record +
            " format \" %.17g\"");
  for (double pressure : {1e5, 1e4}) {
    s.command("variable P equal " + num(pressure));
    run_to_equilibrium(s, 40000);
    ASSERT_EQ(s.equal("f_cell"), 1.0) << "P = " << pressure;
    double spacing[3];
    const double target[3] = {pressure, pressure, pressure};
    simple_cubic_spacings(target, spacing);
    EXPECT_NEAR(s.equal("lx") / 3.0, spacing[0], 1e-6 * spacing[0]);
  }
  s.command("unfix record");

  std::ifstream in(record);
  std::string line;
  int rows = 0, capped = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    long step;
    double rate[3], inertia, pressure;
    fields >> step >> rate[0] >> rate[1] >> rate[2] >> inertia >> pressure;
    const double cap = imax * std::sqrt(pressure * DIAMETER / MASS);
    for (double r : rate) EXPECT_LE(std::fabs(r), cap * (1.0 + 1e-12)) << "step " << step;
    EXPECT_LE(inertia, imax * (1.0 + 1e-12)) << "step " << step;
    if (inertia > imax * (1.0 - 1e-9)) capped++;
    rows++;
  }
  EXPECT_GT(rows, 100);
  EXPECT_GT(capped, 10) << "the cap never acted: the test would not test it";
}

// ---------------------------------------------------------------- the four criteria

TEST(PressQuasistatic, EachCriterionAloneKeepsScalarAtZero)
{
  LammpsSession s;
  build_crystal(s, "sc", 3);
  const double pressure = 1e4;
  // frictionless, so that an external torque on one grain stays on that grain
  s.commands(material(0.0) + grains(0.05 * contact_time(pressure)) + "variable P equal " + num(pressure) +
             "\nfix settle all press/quasistatic iso v_P tolerance stress 1e-8 force 1e-8\n");
  run_to_equilibrium(s, 20000, "settle");
  ASSERT_EQ(s.equal("f_settle"), 1.0);
  s.commands("unfix settle\ngroup one id 14\nthermo_style custom step\n");

  // the fix whose scalar is checked, with default tolerances; a run 0 measures without moving
  auto check = [&](const std::string &perturb, const std::string &undo, int failing) {
    s.commands(perturb);
    s.command("fix cell all press/quasistatic iso v_P");
    s.command("run 0 post no");
    EXPECT_EQ(s.equal("f_cell"), 0.0) << perturb;
    const double ratios[4] = {entry(s, FORCE), entry(s, MOMENT), entry(s, STRESS_ERROR), entry(s, ENERGY)};
    const double limits[4] = {1e-4, 1e-4, 1e-4, 1e-7};
    for (int c = 0; c < 4; c++) {
      if (c == failing) EXPECT_GT(ratios[c], limits[c]) << perturb << ": criterion " << c;
      else EXPECT_LT(ratios[c], 0.1 * limits[c]) << perturb << ": criterion " << c;
    }
    s.command("unfix cell");
    s.commands(undo);
    s.command("fix cell all press/quasistatic iso v_P");
    s.command("run 0 post no");
    EXPECT_EQ(s.equal("f_cell"), 1.0) << "after undoing " << perturb;
    s.command("unfix cell");
  };
  // a kicked grain: moved by 1e-10 m, about 2e-3 of its overlaps
  check("displace_atoms one move 1e-10 0 0 units box", "displace_atoms one move -1e-10 0 0 units box", 0);
  // a torque on one grain alone (Langevin drag on a slow spin, at zero temperature)
  check("set atom 14 omega 0 0 1\nfix spin one langevin 0.0 0.0 1e-6 4321 omega yes",
        "unfix spin\nset atom 14 omega 0 0 0", 1);
  // a stress off target by 3e-4
  check("variable P equal " + num(pressure * (1 + 3e-4)), "variable P equal " + num(pressure), 2);
  // kinetic energy: layers z = 0 and z = s slide along x in opposite directions: every relative
  // velocity is tangential, and frictionless contacts exert no force (a uniform translation would
  // not do: the energy is counted relative to the centre of mass)
  s.commands("region layer0 block INF INF INF INF -1e-4 5e-4 units box\ngroup layer0 region layer0\n"
             "region layer1 block INF INF INF INF 5e-4 1.5e-3 units box\ngroup layer1 region layer1\n");
  check("velocity layer0 set 3e-3 0 0 units box\nvelocity layer1 set -3e-3 0 0 units box",
        "velocity all set 0 0 0 units box", 3);
  // a uniform translation is no departure from equilibrium
  s.commands("velocity all set 3e-3 0 0 units box\nfix cell all press/quasistatic iso v_P\nrun 0 post no");
  EXPECT_EQ(s.equal("f_cell"), 1.0);
  EXPECT_LT(entry(s, ENERGY), 1e-12);
}

TEST(PressQuasistatic, RattlerSpinIsReleasedOnlyWhenItIsTheLastObstacle)
{
  for (const std::string treatment : {"keep", "release"}) {
    LammpsSession s;
    build_crystal(s, "sc", 3, 2);
    // a small spinning bead in the central cubic hole (radius 0.366 a) has no contact
    s.commands("create_atoms 2 single 1.5e-3 1.5e-3 1.5e-3 units box\n"
               "set type 2 diameter 5e-4\nset type 2 density 2500\nset type 2 omega 0 0 1000\n");
    const double pressure = 1e4;
    s.commands(material(0.3) + grains(0.05 * contact_time(pressure)) + "fix cell all press/quasistatic iso " +
               num(pressure) + " spin " + treatment);
    run_to_equilibrium(s, 4000);
    const auto omega = s.gather_vec3("omega");
    if (treatment == "keep") {
      EXPECT_EQ(s.equal("f_cell"), 0.0);
      EXPECT_GT(entry(s, ENERGY), 1e-7);
      EXPECT_NEAR(entry(s, ROTATIONAL_ENERGY), entry(s, ENERGY), 1e-3 * entry(s, ENERGY));
      EXPECT_LT(entry(s, FORCE), 1e-4);
      EXPECT_LT(entry(s, STRESS_ERROR), 1e-4);
      EXPECT_EQ(omega.at(28)[2], 1000.0);
      EXPECT_EQ(entry(s, SPIN_RELEASES), 0.0);
    } else {
      EXPECT_EQ(s.equal("f_cell"), 1.0);
      EXPECT_EQ(entry(s, SPIN_RELEASES), 1.0);
      EXPECT_EQ(omega.at(28)[2], 0.0);
      EXPECT_LT(entry(s, ENERGY), 1e-7);
    }
  }
}

// ---------------------------------------------------------------- disordered packings

TEST(PressQuasistatic, DisorderedPackingsReachEquilibriumAtTenKilopascals)
{
  // ~4e5 steps in all: the slowest test; parallel agreement is checked by OneRankEqualsTwoRanks.
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs > 1) GTEST_SKIP() << "run on 1 rank only, to keep the suite short";
  const std::string data = isopack_test::temp_path("gas.data");
  write_gas(data, 150, 0.3, 2024);
  // expected ranges (doc/model.md section 7): frictionless near random close packing (A: 0.637),
  // mu = 0.3 by direct compression loose (D: 0.592 at 1 kPa; 0.576 measured with LAMMPS's styles)
  struct Case {
    double mu, phi_low, phi_high;
  };
  for (const Case c : {Case{0.3, 0.56, 0.61}, Case{0.0, 0.62, 0.65}}) {
    LammpsSession s;
    compress_gas(s, data, c.mu, 0.1);
    run_to_equilibrium(s, 600000);
    ASSERT_EQ(s.equal("f_cell"), 1.0) << "mu = " << c.mu;
    std::printf("mu = %g: equilibrium at step %.0f, phi = %.4f, z = %.3f\n", c.mu, s.equal("step"), entry(s, PHI),
                entry(s, COORDINATION));
    EXPECT_GT(entry(s, PHI), c.phi_low) << "mu = " << c.mu;
    EXPECT_LT(entry(s, PHI), c.phi_high) << "mu = " << c.mu;
    for (int k = 0; k < 3; k++) EXPECT_NEAR(entry(s, SIGMA1 + k), GAS_PRESSURE, 1e-4 * GAS_PRESSURE);
    EXPECT_EQ(entry(s, NETWORK_LOSSES), 0.0);
  }
}

TEST(PressQuasistatic, DecompressionOfAnAgitatedPackingWarnsThatTheNetworkBroke)
{
  LammpsSession s;
  build_crystal(s, "fcc", 2);
  ASSERT_TRUE(equilibrate(s, 1e5, "variable P equal 1e5\nvariable I equal 1e-3\n"
                                  "fix cell all press/quasistatic iso v_P imax v_I\n"));
  // a quasistatic decompression keeps the network
  s.command("variable P equal 1e4");
  run_to_equilibrium(s, 40000);
  ASSERT_EQ(s.equal("f_cell"), 1.0);
  EXPECT_EQ(entry(s, NETWORK_LOSSES), 0.0);
  EXPECT_NEAR(entry(s, COORDINATION), 12.0, 1e-12);
  // grains moving at ~1 m/s carry a kinetic pressure of ~1 kPa: released to 10 Pa the cell
  // extends until the packing is a gas
  s.commands("velocity all create 3e16 4928 mom yes rot no dist gaussian\n"
             "variable P equal 10\nvariable I equal 0.5\nrun 3000");
  EXPECT_LT(entry(s, COORDINATION), 1.0);
  EXPECT_EQ(entry(s, NETWORK_LOSSES), 1.0);
}

// ---------------------------------------------------------------- continuity and MPI

namespace {

// A dense frictional packing at 10 kPa (120 beads), assembled once per process from a gas and kept
// as a data file, so that every comparison starts from the same atoms with the same IDs.
std::string dense_packing()
{
  static std::string path;
  if (!path.empty()) return path;
  const std::string gas = isopack_test::temp_path("dense-gas.data");
  write_gas(gas, 120, 0.35, 77);
  LammpsSession s;
  compress_gas(s, gas, 0.3, 0.3);
  s.command("run 40000");
  EXPECT_GT(entry(s, COORDINATION), 3.5) << "not jammed";
  const std::string dense = isopack_test::temp_path("dense.data");
  s.command("write_data " + dense);
  path = dense;
  return path;
}

// The dense packing driven to sqrt(10) times its pressure: a transient in which the cell moves.
// zeta = 0 makes every force a function of positions and history alone, so that the set-up force
// evaluation of a second run reproduces the last force evaluation of the first (see below).
constexpr double DRIVEN_PRESSURE = 3.1622776601683795e4;
std::string driven_cell()
{
  return "fix cell all press/quasistatic iso " + num(DRIVEN_PRESSURE) + "\n";
}
// (dense_packing() must have run before the session was opened: one live instance holds the styles)
void start_driven(LammpsSession &s, double zeta, const std::string &newton = "on")
{
  s.commands(header(newton) + "read_data " + dense_packing() + "\n" + material(0.3, zeta) +
             grains(0.05 * contact_time(DRIVEN_PRESSURE)) + driven_cell());
}

}    // namespace

// At the start of each run LAMMPS evaluates forces again, with full-step velocities where the
// continuous run used half-step ones: viscous forces differ there, by any fix. Without viscosity
// the forces are the same, and the fix keeps the stress it measured at the end of the last step
// for its next cell step, so the split run follows the continuous one to round-off.
constexpr double CONTINUITY_POSITION_TOL = 1e-13 * DIAMETER, CONTINUITY_RELATIVE_TOL = 1e-9;
// Other rank counts or newton settings sum forces in another order: round-off, amplified a little
// by 1000 steps of a jammed packing.
constexpr double ROUNDOFF_POSITION_TOL = 1e-10 * DIAMETER, ROUNDOFF_RELATIVE_TOL = 1e-7;

TEST(PressQuasistatic, SplitRunEqualsContinuousRun)
{
  dense_packing();
  Snapshot continuous, split;
  {
    LammpsSession s;
    start_driven(s, 0.0);
    s.command("run 1000");
    continuous = snapshot(s);
    EXPECT_GT(std::fabs(entry(s, RATE1)), 0.0);
  }
  {
    LammpsSession s;
    start_driven(s, 0.0);
    s.command("run 400");
    s.command("run 600");
    split = snapshot(s);
  }
  std::printf("split: dx %g dv %g (max |v| %g) dbox %g dstress %g\n",
              isopack_test::max_difference(continuous.x, split.x),
              isopack_test::max_difference(continuous.v, split.v), isopack_test::max_abs(continuous.v),
              continuous.box[0] - split.box[0], continuous.stress[0] - split.stress[0]);
  expect_same(continuous, split, CONTINUITY_POSITION_TOL, CONTINUITY_RELATIVE_TOL);
}

TEST(PressQuasistatic, RestartedRunContinuesTheCell)
{
  dense_packing();
  const std::string restart = isopack_test::temp_path("cell.restart");
  Snapshot continuous, restarted;
  double rates[3];
  {
    LammpsSession s;
    start_driven(s, 0.0);
    s.command("run 400");
    s.command("write_restart " + restart + " noinit");
    for (int k = 0; k < 3; k++) rates[k] = entry(s, RATE1 + k);
    s.command("run 600");
    continuous = snapshot(s);
  }
  {
    LammpsSession s;
    s.command("read_restart " + restart);
    s.commands(grains(0.05 * contact_time(DRIVEN_PRESSURE)) + driven_cell());
    s.command("run 0 post no");
    for (int k = 0; k < 3; k++) EXPECT_EQ(entry(s, RATE1 + k), rates[k]) << "rate " << k << " restored";
    s.command("run 600");
    restarted = snapshot(s);
  }
  std::printf("restart: dx %g dv %g dbox %g\n", isopack_test::max_difference(continuous.x, restarted.x),
              isopack_test::max_difference(continuous.v, restarted.v), continuous.box[0] - restarted.box[0]);
  expect_same(continuous, restarted, CONTINUITY_POSITION_TOL, CONTINUITY_RELATIVE_TOL);
}

TEST(PressQuasistatic, OneRankEqualsTwoRanks)
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs != 2) GTEST_SKIP() << "needs 2 ranks";
  dense_packing();
  Snapshot both;
  {
    LammpsSession s;
    start_driven(s, 0.7);
    s.command("run 1000");
    both = snapshot(s);
  }
  isopack_test::on_rank_zero_alone([&](LammpsSession &s) {
    start_driven(s, 0.7);
    s.command("run 1000");
    const Snapshot one = snapshot(s);
    std::printf("ranks: dx %g dv %g dbox %g\n", isopack_test::max_difference(one.x, both.x),
                isopack_test::max_difference(one.v, both.v), one.box[0] - both.box[0]);
    expect_same(both, one, ROUNDOFF_POSITION_TOL, ROUNDOFF_RELATIVE_TOL);
  });
}

TEST(PressQuasistatic, NewtonOffEqualsNewtonOn)
{
  dense_packing();
  Snapshot on, off;
  {
    LammpsSession s;
    start_driven(s, 0.7, "on");
    s.command("run 1000");
    on = snapshot(s);
  }
  {
    LammpsSession s;
    start_driven(s, 0.7, "off");
    s.command("run 1000");
    off = snapshot(s);
  }
  std::printf("newton: dx %g dv %g\n", isopack_test::max_difference(on.x, off.x),
              isopack_test::max_difference(on.v, off.v));
  expect_same(on, off, ROUNDOFF_POSITION_TOL, ROUNDOFF_RELATIVE_TOL);
}

// gran/hertz/mindlin sums the affine stiffness in its force evaluation; with any other Hertz pair
// style the fix loops over the pairs itself. Same packing, same static forces (pair granular
// hertz/material equals ours to round-off, at rest: B is fitted to the contact virial, which would
// hold viscous forces otherwise): both paths must give the same B and coordination.
TEST(PressQuasistatic, StiffnessSummedByThePairEqualsTheFixOwnLoop)
{
  dense_packing();
  auto measured = [](const std::string &pair, const std::string &newton) {
    LammpsSession s;
    s.commands(header(newton) + "read_data " + dense_packing() + "\n" + pair +
               grains(0.05 * contact_time(DRIVEN_PRESSURE)) +
               "velocity all set 0 0 0\nset group all omega 0 0 0\n" + driven_cell() + "run 0\n");
    return std::array<double, 4>{entry(s, STIFFNESS1), entry(s, STIFFNESS2), entry(s, STIFFNESS3),
                                 entry(s, COORDINATION)};
  };
  const std::string granular =
      "pair_style granular\npair_coeff * * hertz/material " + num(YOUNGS) + " 0.0 " + num(POISSON) +
      " tangential linear_nohistory 0 0\n";
  const auto ours = measured(material(0.3), "on");
  for (const auto &[label, other] : {std::pair<std::string, std::array<double, 4>>{"granular", measured(granular, "on")},
                                     {"newton off", measured(material(0.3), "off")}}) {
    for (int k = 0; k < 3; k++) {
      EXPECT_GT(ours[k], 100.0 * DRIVEN_PRESSURE) << "a jammed packing is much stiffer than its pressure";
      EXPECT_NEAR(other[k] / ours[k], 1.0, 1e-12) << label << ", axis " << k;
    }
    EXPECT_DOUBLE_EQ(other[3], ours[3]) << label;
  }
}

// z (entry 14) is that of the fix's group, as every other entry: the overlapping pairs of two grains
// of the group over the grains of the group. It was divided by all the atoms, with every pair counted.
TEST(PressQuasistatic, CoordinationIsThatOfTheGroup)
{
  const std::string packing = dense_packing();
  for (const long last_id : {60L, 120L}) {
    LammpsSession s;
    s.commands(header() + "read_data " + packing + "\n" + material(0.3) +
               grains(0.05 * contact_time(DRIVEN_PRESSURE)) + "group counted id <= " + std::to_string(last_id) +
               "\nfix cell counted press/quasistatic iso " + num(DRIVEN_PRESSURE) + "\nrun 0\n");
    const auto x = s.gather_vec3("x");
    const double side[3] = {s.equal("lx"), s.equal("ly"), s.equal("lz")};
    long contacts = 0;
    for (auto a = x.begin(); a != x.end(); ++a)
      for (auto b = std::next(a); b != x.end(); ++b) {
        if (a->first > last_id || b->first > last_id) continue;
        double distance_sq = 0.0;
        for (int k = 0; k < 3; k++) {
          double d = a->second[k] - b->second[k];
          d -= side[k] * std::round(d / side[k]);
          distance_sq += d * d;
        }
        contacts += distance_sq < DIAMETER * DIAMETER;
      }
    EXPECT_GT(contacts, last_id / 2) << "a jammed packing";    // z = 1.9 in the first half, 5.8 in all
    EXPECT_DOUBLE_EQ(entry(s, COORDINATION), 2.0 * contacts / last_id) << "group of the first " << last_id;
  }
}

// The decks name the fix's outputs with the variables of lammps-inputs/cell_outputs.lmp: the same
// names and indices as the fix's table, or the expected file is printed (paste it over the old one).
TEST(PressQuasistatic, OutputNamesFileIsTheFixs)
{
  isopack_test::expect_outputs_file("lammps-inputs/cell_outputs.lmp", "cell_", isopack_test::output_names(NAMES));
  // and the names work in a deck: f_cell[${cell_phi}] is the solid fraction
  LammpsSession s;
  build_crystal(s, "sc", 3);
  s.commands(material(0.3) + grains(1e-7) + "fix cell all press/quasistatic iso 1e4\ninclude " +
             isopack_test::source_path("lammps-inputs/cell_outputs.lmp") +
             "\nvariable phi_named equal f_cell[${cell_phi}]\nrun 0\n");
  EXPECT_GT(entry(s, PHI), 0.5);
  EXPECT_DOUBLE_EQ(s.equal("v_phi_named"), entry(s, PHI));
}

// ---------------------------------------------------------------- bad input

TEST(PressQuasistatic, BadInputIsAClearError)
{
  auto message = [](const std::string &setup, const std::string &line) {
    LammpsSession s;
    s.commands(setup);
    return s.error_of(line);
  };
  const std::string box = "region box block 0 3e-3 0 3e-3 0 3e-3\ncreate_box 1 box\n"
                          "create_atoms 1 single 1e-3 1e-3 1e-3 units box\nset type 1 diameter 1e-3\n";
  const std::string ok = header() + box + material(0.3) + grains(1e-7);
  const std::string fix = "fix cell all press/quasistatic ";

  EXPECT_NE(message(ok, fix + "iso 0").find("iso expects a number > 0"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso -5").find("got -5"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4").find("no control along z"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 imax 0").find("imax expects a number > 0"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 damping 3").find("unknown keyword 'damping'"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 tolerance speed 3").find("tolerance expects"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 spin freeze").find("'release' or 'keep'"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso").find("needs 1 value"), std::string::npos);

  const std::string walls = "units si\natom_style sphere\nboundary p p f\ncomm_modify vel yes\n" + box;
  EXPECT_NE(message(walls, fix + "iso 1e4").find("periodic in x, y and z"), std::string::npos);
  // mixed control: a shear rate needs a triclinic cell, pref exactly when no axis is stress-controlled,
  // no 'fixed' tilt, finite inertia numbers, values after 'rate' and 'stress'
  EXPECT_NE(message(ok, fix + "iso 1e4 xy rate 1e-3").find("'xy rate' needs a triclinic cell"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x rate 1e-3 y fixed z rate -1e-3").find("give 'pref P'"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y fixed z rate -1e-3 pref 1e4").find("'pref' contradicts"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 xz fixed").find("'xz fixed' is not a setting"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4 z rate nan").find("z rate expects a finite signed inertia number"),
            std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4 z rate inf").find("got inf"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4 z rate").find("'z rate' needs a value"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x stress").find("'x stress' needs a value"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 xy shear 1").find("xy expects 'rate I'"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 z rate 1e-3").find("along z is given twice"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 origin start").find("origin expects 'here' or 'restart', got 'start'"), std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 flip maybe").find("flip expects 'yes' or 'no'"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4 z rate -1e-3 integral 0.5").find("integral must be 0 (off) or a number > "
                                                                            "response"),
            std::string::npos);
  EXPECT_NE(message(ok + "variable I equal exp(1000)\n" + fix + "x 1e4 y 1e4 z rate v_I\n", "run 1")
                .find("must be a finite number"),
            std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4 z rate -1e-3 integral 2 response 3").find("> response (3"),
            std::string::npos);
  const std::string tilted = header() + "region box prism 0 3e-3 0 3e-3 0 3e-3 1e-4 0 0\ncreate_box 1 box\n";
  EXPECT_NE(message(tilted, fix + "iso 1e4 xy rate 1e-3 xy rate 2e-3").find("shear rate xy is given twice"),
            std::string::npos);

  EXPECT_NE(message(ok + fix + "iso 1e4\nfix squeeze all deform 1 x scale 0.99\n", "run 1")
                .find("multiple fixes change box"),
            std::string::npos);
  const std::string no_pair = header() + box + "timestep 1e-7\nfix nve all nve/sphere\n";
  EXPECT_NE(message(no_pair + fix + "iso 1e4\n", "run 1").find("needs a pair style"), std::string::npos);
  EXPECT_NE(message(ok + "variable P equal -1\n" + fix + "iso v_P\n", "run 1")
                .find("from variable 'P' is -1 at step 0; it must be a finite number > 0"),
            std::string::npos);
  // a value missing at the end, a target given twice, a 2d box
  EXPECT_NE(message(ok, fix + "iso 1e4 tolerance force 1e-4 stress").find("tolerance stress needs a value"),
            std::string::npos);
  EXPECT_NE(message(ok, fix + "iso 1e4 x 2e4").find("target stress along x is given twice"), std::string::npos);
  EXPECT_NE(message(ok, fix + "x 1e4 y 1e4 z 1e4 y 2e4").find("along y is given twice"), std::string::npos);
  const std::string flat = "units si\ndimension 2\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n"
                           "region box block 0 3e-3 0 3e-3 -5e-4 5e-4\ncreate_box 1 box\n";
  EXPECT_NE(message(flat, fix + "iso 1e4").find("needs a 3d simulation"), std::string::npos);
  EXPECT_NE(message(ok + fix + "iso v_nothing\n", "run 1").find("variable 'nothing' given for x does not exist"),
            std::string::npos);
}

// ---------------------------------------------------------------- broken states and time steps

namespace {

// 27 glass beads of a simple cubic crystal squeezed by 1e-4 of a diameter, IDs by position (atom map).
void squeezed_crystal(LammpsSession &s, double dt, double zeta = 0.7)
{
  s.commands(header() + "atom_modify map array\nlattice custom " + num(0.9999 * DIAMETER) +
             " a1 1 0 0 a2 0 1 0 a3 0 0 1 basis 0 0 0\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\n"
             "create_atoms 1 box\nset type 1 diameter " + num(DIAMETER) + "\nset type 1 density " + num(DENSITY) +
             "\n" + material(0.3, zeta) + grains(dt) + "fix cell all press/quasistatic iso 1e4\n");
}

// Sets a component of a per-atom vector of the atom with this ID, on the rank that owns it.
void poison(LammpsSession &s, double **array, long id, double value)
{
  const int i = s.lmp->atom->map(id);
  if (i >= 0 && i < s.lmp->atom->nlocal) array[i][0] = value;
}

}    // namespace

// A NaN velocity makes the forces of its contacts NaN at the next force evaluation: the fix used to
// read the NaN forces as 0 (std::max) and report equilibrium (f_cell = 1) with sigma = NaN.
TEST(PressQuasistatic, NonFiniteStateStopsTheRunNamingStepAndGrains)
{
  const double dt = 0.05 * contact_time(1e4);
  {
    LammpsSession s;
    squeezed_crystal(s, dt);
    s.command("velocity all set 0 0 0");
    poison(s, s.lmp->atom->v, 14, std::nan(""));
    const std::string message = s.error_of("run 10");
    EXPECT_NE(message.find("non-finite velocity"), std::string::npos) << message;
    EXPECT_NE(message.find("at step 0"), std::string::npos) << message;
    EXPECT_NE(message.find(" 14"), std::string::npos) << message;    // the grain is named
  }
  LammpsSession s;
  squeezed_crystal(s, dt);
  s.command("run 20");
  poison(s, s.lmp->atom->v, 5, std::numeric_limits<double>::infinity());
  const std::string message = s.error_of("run 10");
  EXPECT_NE(message.find("non-finite velocity"), std::string::npos) << message;
  EXPECT_NE(message.find("at step 20"), std::string::npos) << message;
}

// dt against the contacts at set-up: the contact duration at the imposed pressure, and the stability
// of the explicit step on the stiffest contact present (a large overlap, a large zeta). Each of
// these ran and blew up ("Lost atoms") before.
TEST(PressQuasistatic, TimeStepBeyondTheContactsIsAnErrorAtSetUp)
{
  const double contact = contact_time(1e4);
  auto message = [&](double dt, double overlap, double zeta) {
    LammpsSession s;
    s.commands(header() + "region box block 0 4e-3 0 4e-3 0 4e-3\ncreate_box 1 box\n"
               "create_atoms 1 single 1e-3 2e-3 2e-3 units box\ncreate_atoms 1 single " +
               num(2e-3 - overlap * DIAMETER) + " 2e-3 2e-3 units box\nset type 1 diameter " + num(DIAMETER) +
               "\nset type 1 density " + num(DENSITY) + "\n" + material(0.3, zeta) + grains(dt) +
               "fix cell all press/quasistatic iso 1e4\n");
    return s.error_of("run 10");
  };
  EXPECT_EQ(message(0.05 * contact, 1e-3, 0.7), "");
  EXPECT_EQ(message(0.05 * contact, 0.3, 0.7), "") << "30 % overlap is still stable at dtfrac 0.05";
  const std::string slow = message(0.6 * contact, 1e-3, 0.7);
  EXPECT_NE(slow.find("0.6 times the duration of a binary contact at the imposed pressure"), std::string::npos)
      << slow;
  const std::string overlap = message(0.45 * contact, 0.3, 0.7);
  EXPECT_NE(overlap.find("stability limit of the stiffest contact at set-up (grains 1 and 2, overlap 0.3"),
            std::string::npos)
      << overlap;
  const std::string damped = message(0.05 * contact, 1e-3, 50.0);
  EXPECT_NE(damped.find("zeta 50"), std::string::npos) << damped;
}

// ---------------------------------------------------------------- mixed control and shear

namespace {

// sigma_ab = (1/V) sum over contacts of (N + N_v) d n_a n_b for a Bravais crystal of equal beads whose
// neighbour vectors at zero strain are `neighbours`, deformed by F (row-major 3x3) at velocity
// gradient L, one bead per `bead_volume` (every neighbour vector counted once for each bead, so half).
struct CrystalStress {
  double diagonal[3] = {0.0, 0.0, 0.0};
  double xy = 0.0;
};
CrystalStress crystal_stress(const std::vector<std::array<double, 3>> &neighbours, const double deformation[9],
                             const double gradient[9], double bead_volume, double zeta)
{
  const double effective_modulus = PLANE_MODULUS / 2.0, effective_radius = DIAMETER / 4.0;
  CrystalStress sigma;
  for (const auto &reference : neighbours) {
    double r[3] = {0.0, 0.0, 0.0}, velocity[3] = {0.0, 0.0, 0.0};
    for (int row = 0; row < 3; row++)
      for (int col = 0; col < 3; col++) r[row] += deformation[3 * row + col] * reference[col];
    for (int row = 0; row < 3; row++)
      for (int col = 0; col < 3; col++) velocity[row] += gradient[3 * row + col] * r[col];
    const double d = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double overlap = DIAMETER - d;
    if (overlap <= 0.0) continue;
    const double normal_velocity = (r[0] * velocity[0] + r[1] * velocity[1] + r[2] * velocity[2]) / d;
    const double stiffness = 2.0 * effective_modulus * std::sqrt(effective_radius * overlap);
    const double force = 4.0 / 3.0 * effective_modulus * std::sqrt(effective_radius) * std::pow(overlap, 1.5) -
        2.0 * zeta * std::sqrt(0.5 * MASS * stiffness) * normal_velocity;
    for (int k = 0; k < 3; k++) sigma.diagonal[k] += 0.5 * force * r[k] * r[k] / d / bead_volume;
    sigma.xy += 0.5 * force * r[0] * r[1] / d / bead_volume;
  }
  return sigma;
}

// The 12 nearest neighbours of an FCC crystal of cubic cell c.
std::vector<std::array<double, 3>> fcc_neighbours(double c)
{
  std::vector<std::array<double, 3>> vectors;
  for (int a = -1; a <= 1; a += 2)
    for (int b = -1; b <= 1; b += 2) {
      vectors.push_back({a * c / 2, b * c / 2, 0.0});
      vectors.push_back({a * c / 2, 0.0, b * c / 2});
      vectors.push_back({0.0, a * c / 2, b * c / 2});
    }
  return vectors;
}

// An FCC crystal of 2^3 cells at rest at `pressure` (frictionless: an affine deformation then
// leaves every force normal), its cubic cell returned.
double fcc_at_rest(LammpsSession &s, double pressure, double zeta)
{
  build_crystal(s, "fcc", 2);
  s.commands(material(0.0, zeta) + grains(0.05 * contact_time(pressure)) + "fix cell all press/quasistatic iso " +
             num(pressure) + "\n");
  run_to_equilibrium(s, 20000);
  EXPECT_EQ(s.equal("f_cell"), 1.0);
  s.commands("unfix cell\nvelocity all set 0 0 0\n");
  return s.equal("lx") / 2.0;
}

}    // namespace

// A strain-rate axis follows I sqrt(a P_ref / m) exactly, while the stress-controlled axes reach
// their targets; then held (`fixed`), the simple cubic crystal ends at the spacings that solve
// sigma_xx = sigma_yy = P at the imposed s_z, and sigma_zz is Hertz's at those spacings.
TEST(PressQuasistaticMixed, RateAxisFollowsItsRateWhileTheOthersReachTheirStress)
{
  LammpsSession s;
  build_crystal(s, "sc", 3);
  const double pressure = 1e4, inertia = -1e-3;
  const double dt = 0.05 * contact_time(pressure);
  s.commands(material(0.3) + grains(dt) + "fix cell all press/quasistatic x " + num(pressure) + " y " +
             num(pressure) + " z rate " + num(inertia) + "\nrun 0\n");
  const double start_length = s.equal("lz");
  const double rate = inertia * std::sqrt(pressure * DIAMETER / MASS);
  for (int chunk = 1; chunk <= 4; chunk++) {
    s.command("run 2500");
    const double time = chunk * 2500 * dt;
    EXPECT_NEAR(s.equal("lz"), start_length * std::exp(rate * time), 1e-12 * start_length) << "chunk " << chunk;
    EXPECT_NEAR(entry(s, RATE3), rate, 1e-14 * std::fabs(rate));
    EXPECT_NEAR(entry(s, STRAIN3), -rate * time, 1e-9 * std::fabs(rate * time));
    EXPECT_NEAR(entry(s, PREF), pressure, 1e-9 * pressure);
  }
  // x and y hold their targets while z shortens (integral action, on by default in a driven cell)
  std::printf("[ measured ] lateral stress error while z shortens: %.3g\n", entry(s, STRESS_ERROR));
  EXPECT_LT(entry(s, STRESS_ERROR), 1e-3);
  EXPECT_GT(entry(s, SIGMA3), 5.0 * pressure);
  s.commands("unfix cell\nfix cell all press/quasistatic x " + num(pressure) + " y " + num(pressure) + " z fixed\n");
  const double held_length = s.equal("lz");
  run_to_equilibrium(s, 40000);
  ASSERT_EQ(s.equal("f_cell"), 1.0);
  EXPECT_EQ(s.equal("lz"), held_length);
  const double spacing_z = held_length / 3.0;
  double spacing = DIAMETER;
  for (int iteration = 0; iteration < 100; iteration++)
    spacing = DIAMETER - hertz_overlap(pressure * spacing * spacing_z);
  EXPECT_NEAR(s.equal("lx") / 3.0, spacing, 1e-6 * spacing);
  EXPECT_NEAR(entry(s, SIGMA3), hertz(DIAMETER - spacing_z) / (spacing * spacing), 3e-4 * entry(s, SIGMA3));
}

// Oedometric loading of an FCC crystal: x and y held, sigma_zz stress-controlled to twice P. At
// equilibrium the crystal is affine, and sigma_xx is Hertz's sum over the 12 neighbours at the
// final cell (no tangential force without friction).
TEST(PressQuasistaticMixed, OedometricFccCrystalHasTheAnalyticLateralStress)
{
  LammpsSession s;
  const double pressure = 1e5;
  const double cell = fcc_at_rest(s, pressure, 0.7);
  s.command("fix cell all press/quasistatic x fixed y fixed z " + num(2.0 * pressure));
  run_to_equilibrium(s, 40000);
  ASSERT_EQ(s.equal("f_cell"), 1.0);
  EXPECT_EQ(s.equal("lx"), 2.0 * cell);
  EXPECT_EQ(s.equal("ly"), 2.0 * cell);
  const double squeeze = s.equal("lz") / (2.0 * cell);
  EXPECT_LT(squeeze, 1.0);
  EXPECT_NEAR(entry(s, STRAIN3), -std::log(squeeze), 1e-12);
  EXPECT_NEAR(entry(s, STRESS_ERROR), std::fabs(entry(s, SIGMA3) / (2.0 * pressure) - 1.0), 1e-15);
  // the stress of the cell at rest (the viscous stress of its last slow motion is part of the
  // equilibrium's stress: eq. 5), against Hertz's sum at the same cell
  s.commands("unfix cell\nfix cell all press/quasistatic x fixed y fixed z fixed pref " + num(pressure) + "\nrun 0\n");
  const double deformation[9] = {1, 0, 0, 0, 1, 0, 0, 0, squeeze}, at_rest[9] = {};
  const CrystalStress sigma =
      crystal_stress(fcc_neighbours(cell), deformation, at_rest, cell * cell * cell * squeeze / 4.0, 0.7);
  EXPECT_NEAR(sigma.diagonal[2], 2.0 * pressure, 3e-4 * pressure);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(entry(s, SIGMA1 + k), sigma.diagonal[k], 1e-9 * pressure) << "axis " << k;
  EXPECT_GT(entry(s, SIGMA1), pressure);    // K0 > 1/2 here: a crystal is no soil
}

// Simple shear of an affine FCC crystal: the tilt grows at L_xy ly, gamma is L_xy t, and the stress,
// off-diagonal part included, is Hertz's elastic sum plus the viscous force of the normal velocity
// n . (L r) -- the pair style's affine relative velocity, which is exactly the cell's: the grains
// themselves move affinely (no fluctuation), so nothing else can move the contacts.
TEST(PressQuasistaticMixed, ShearedAffineCrystalHasTheAnalyticStress)
{
  LammpsSession s;
  const double pressure = 1e5, zeta = 0.7, inertia = 2e-3;
  const double cell = fcc_at_rest(s, pressure, zeta);
  s.commands("change_box all triclinic\nfix cell all press/quasistatic x fixed y fixed z fixed xy rate " +
             num(inertia) + " pref " + num(pressure) + "\n");
  const double dt = 0.05 * contact_time(pressure);
  const double shear_rate = inertia * std::sqrt(pressure * DIAMETER / MASS);
  s.command("run 3000");
  const double gamma = shear_rate * 3000 * dt;
  EXPECT_NEAR(entry(s, GAMMA_XY), gamma, 1e-12 * gamma);
  EXPECT_NEAR(s.equal("xy"), gamma * 2.0 * cell, 1e-12 * cell);
  EXPECT_NEAR(entry(s, RATE_XY), shear_rate, 1e-14 * shear_rate);
  // the crystal moves affinely: fluctuations are round-off, against an affine velocity of 2e-4 m/s
  EXPECT_LT(isopack_test::max_abs(s.gather_vec3("v")), 1e-10);
  const double deformation[9] = {1, gamma, 0, 0, 1, 0, 0, 0, 1};
  const double gradient[9] = {0, shear_rate, 0, 0, 0, 0, 0, 0, 0};
  const double bead_volume = cell * cell * cell / 4.0;
  const CrystalStress sigma = crystal_stress(fcc_neighbours(cell), deformation, gradient, bead_volume, zeta);
  const CrystalStress elastic = crystal_stress(fcc_neighbours(cell), deformation, gradient, bead_volume, 0.0);
  EXPECT_GT(std::fabs(sigma.xy - elastic.xy), 1e-3 * pressure);    // the viscous part is there to be tested
  EXPECT_NEAR(entry(s, SIGMA_XY), sigma.xy, 1e-9 * pressure);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(entry(s, SIGMA1 + k), sigma.diagonal[k], 1e-9 * pressure) << "axis " << k;
  EXPECT_NEAR(entry(s, SIGMA_XZ), 0.0, 1e-9 * pressure);
  EXPECT_NEAR(entry(s, SIGMA_YZ), 0.0, 1e-9 * pressure);
}

namespace {

// A frictional granular gas in a cell tilted by just under half a side (made once per process, a
// data file so that every rank count starts from the same atom IDs), and a simple shear that tilts
// it past half a side within 300 steps: LAMMPS's flip then redescribes the cell.
std::string tilted_gas()
{
  static std::string path;
  if (!path.empty()) return path;
  const double side = 8e-3;
  LammpsSession s;
  s.commands(header() + "region box prism 0 " + num(side) + " 0 " + num(side) + " 0 " + num(side) + " " +
             num(0.4985 * side) + " 0 0\ncreate_box 1 box\ncreate_atoms 1 random 150 4321 NULL overlap " +
             num(1.02 * DIAMETER) + " maxtry 200\nset type 1 diameter " + num(DIAMETER) + "\nset type 1 density " +
             num(DENSITY) + "\nvelocity all create 8e13 1234 loop geom\nset group all omega 20 -10 5\n");
  path = isopack_test::temp_path("tilted-gas.data");
  s.command("write_data " + path);
  return path;
}

constexpr double SHEAR_PRESSURE = 1e4;
// (tilted_gas() must have run before the session was opened)
void start_shear(LammpsSession &s, const std::string &flip)
{
  s.commands(header() + "read_data " + tilted_gas() + "\n" + material(0.3) +
             grains(0.05 * contact_time(SHEAR_PRESSURE)) +
             "fix cell all press/quasistatic x fixed y fixed z fixed xy rate 1.0 pref " + num(SHEAR_PRESSURE) +
             " flip " + flip + "\nthermo_modify lost error\n");
}

// Every output of the fix but the flip count, and the pair energy, every 20 steps of 300.
std::vector<double> shear_outputs(LammpsSession &s)
{
  std::vector<double> values;
  for (int chunk = 0; chunk < 15; chunk++) {
    s.command("run 20");
    for (int index = 1; index <= COUNT; index++)
      if (index != FLIPS) values.push_back(entry(s, index));
    values.push_back(s.equal("pe"));
  }
  return values;
}

void expect_same_outputs(const std::vector<double> &a, const std::vector<double> &b, double relative)
{
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); k++)
    EXPECT_NEAR(a[k], b[k], relative * std::max(std::fabs(a[k]), 1e-300)) << "value " << k;
}

}    // namespace

// The flip changes the description of the cell, not the packing: with and without it the outputs,
// velocities and spins are the same.
TEST(PressQuasistaticMixed, TiltFlipChangesNoOutput)
{
  tilted_gas();
  std::vector<double> flipped, unflipped;
  std::map<long, isopack_test::Vec3> flipped_v, unflipped_v, flipped_spin, unflipped_spin;
  {
    LammpsSession s;
    start_shear(s, "yes");
    flipped = shear_outputs(s);
    EXPECT_EQ(entry(s, FLIPS), 1.0);
    EXPECT_LT(s.equal("xy"), 0.0);    // the flipped description: B - A
    flipped_v = s.gather_vec3("v");
    flipped_spin = s.gather_vec3("omega");
  }
  {
    LammpsSession s;
    start_shear(s, "no");
    unflipped = shear_outputs(s);
    EXPECT_EQ(entry(s, FLIPS), 0.0);
    EXPECT_GT(s.equal("xy"), 0.5 * s.equal("lx"));
    unflipped_v = s.gather_vec3("v");
    unflipped_spin = s.gather_vec3("omega");
  }
  expect_same_outputs(flipped, unflipped, 1e-9);
  EXPECT_LT(isopack_test::max_difference(flipped_v, unflipped_v), 1e-9 * isopack_test::max_abs(flipped_v));
  EXPECT_LT(isopack_test::max_difference(flipped_spin, unflipped_spin), 1e-9 * isopack_test::max_abs(flipped_spin));
}

TEST(PressQuasistaticMixed, ShearThroughAFlipOneRankEqualsTwoRanks)
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs != 2) GTEST_SKIP() << "needs 2 ranks";
  tilted_gas();
  std::vector<double> both;
  std::map<long, isopack_test::Vec3> both_v;
  {
    LammpsSession s;
    start_shear(s, "yes");
    both = shear_outputs(s);
    both_v = s.gather_vec3("v");
  }
  isopack_test::on_rank_zero_alone([&](LammpsSession &s) {
    start_shear(s, "yes");
    expect_same_outputs(shear_outputs(s), both, 1e-9);
    EXPECT_EQ(entry(s, FLIPS), 1.0);
    EXPECT_LT(isopack_test::max_difference(s.gather_vec3("v"), both_v), 1e-9 * isopack_test::max_abs(both_v));
  });
}

// A triaxial path (lateral stresses held, the axial strain at a rate) stopped, written and read back
// continues as if it had not been stopped, its strain counted from the same origin.
TEST(PressQuasistaticMixed, RestartInTheMiddleOfATriaxialPathResumesIt)
{
  dense_packing();
  const std::string triaxial = "fix cell all press/quasistatic x " + num(DRIVEN_PRESSURE) + " y " +
      num(DRIVEN_PRESSURE) + " z rate -2e-3\n";
  const std::string restart = isopack_test::temp_path("triaxial.restart");
  auto start = [&](LammpsSession &s) {
    s.commands(header() + "read_data " + dense_packing() + "\n" + material(0.3, 0.0) +
               grains(0.05 * contact_time(DRIVEN_PRESSURE)) + triaxial);
  };
  Snapshot continuous, restarted;
  double strain_continuous = 0.0;
  {
    LammpsSession s;
    start(s);
    s.command("run 400");
    s.command("write_restart " + restart + " noinit");
    s.command("run 600");
    continuous = snapshot(s);
    strain_continuous = entry(s, STRAIN3);
  }
  {
    LammpsSession s;
    s.command("read_restart " + restart);
    s.commands(grains(0.05 * contact_time(DRIVEN_PRESSURE)) + triaxial);
    s.command("run 600");
    restarted = snapshot(s);
    EXPECT_NEAR(entry(s, STRAIN3), strain_continuous, 1e-12 * std::fabs(strain_continuous));
  }
  EXPECT_GT(strain_continuous, 0.0);
  expect_same(continuous, restarted, CONTINUITY_POSITION_TOL, CONTINUITY_RELATIVE_TOL);
  {
    // origin here: the strains count from the cell read, not from the origin in the file
    LammpsSession s;
    s.command("read_restart " + restart);
    s.commands(grains(0.05 * contact_time(DRIVEN_PRESSURE)) + "fix cell all press/quasistatic x " +
               num(DRIVEN_PRESSURE) + " y " + num(DRIVEN_PRESSURE) + " z rate -2e-3 origin here\nrun 0 post no\n");
    EXPECT_EQ(entry(s, STRAIN3), 0.0);
    EXPECT_EQ(entry(s, VOLUMETRIC_STRAIN), 0.0);
  }
}
