// SPDX-License-Identifier: GPL-2.0-only
// pair gran/hertz/mindlin inside LAMMPS: the law step by step, conservation, LAMMPS's own
// granular styles as independent references, newton, ranks, split runs, restarts and errors.
#include "lammps_session.h"
#include "packing_data.h"

#include "contact_law.h"
#include "pair_gran_hertz_mindlin.h"
#include "fix.h"
#include "modify.h"
#include "force.h"
#include "pair.h"
#include "neighbor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <typeinfo>
#include <gtest/gtest.h>
#include <vector>

using namespace isopack_test;

namespace {

const char GLASS_COEFF[] = "pair_coeff * * 70e9 0.3 ";    // + mu zeta

std::string number(double value)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string pair_commands(double mu, double zeta, const std::string &style_options = "")
{
  return "pair_style gran/hertz/mindlin " + style_options + "\n" + GLASS_COEFF + number(mu) + " " +
      number(zeta) + "\n";
}

double relative_difference(const std::map<long, Vec3> &a, const std::map<long, Vec3> &b)
{
  return max_difference(a, b) / std::max(max_abs(a), 1e-300);
}

// Two glass beads (d = 1 mm) in a periodic cube of side `box` (m), at the given positions.
void two_bead_box(LammpsSession &session, double box, const std::string &bead_1, const std::string &bead_2)
{
  const std::string side = number(box);
  session.commands("units si\natom_style sphere\natom_modify map array\nboundary p p p\ncomm_modify vel yes\n"
                   "region box block 0 " + side + " 0 " + side + " 0 " + side + "\ncreate_box 1 box\n"
                   "create_atoms 1 single " + bead_1 + "\ncreate_atoms 1 single " + bead_2 + "\n"
                   "set type 1 diameter 1e-3\nset type 1 density 2500\n");
}

// Positions by atom ID, another per-atom vector (velocities, ...) under the negated IDs, and under 0
// the pressure and potential energy: what two runs that should be the same bits compare.
std::map<long, Vec3> end_state(LammpsSession &session, const std::string &second = "v")
{
  auto x = session.gather_vec3("x");
  for (const auto &[id, value] : session.gather_vec3(second)) x[-id] = value;
  x[0] = {session.equal("press"), session.equal("pe"), 0.0};
  return x;
}

// The set-up with `atom_style sphere 1`, whose radii a fix adapt may change.
std::string dynamic_radii(std::string setup)
{
  const std::string style = "atom_style sphere\n";
  return setup.replace(setup.find(style), style.size(), "atom_style sphere 1\n");
}

class PairGranHertzMindlin : public ::testing::Test {
 protected:
  void SetUp() override
  {
    data = temp_path("packing.data");
    write_packing_data(data, PackingSpec{});
  }
  std::string data;
};

}    // namespace

TEST(PairGranHertzMindlinTwoBeads, PrescribedMotionReproducesTheLawStepByStep)
{
  LammpsSession session;
  // bead 2 sits below-left of bead 1 with an oblique normal, both spin, bead 1 slides across.
  two_bead_box(session, 0.004, "0.002 0.002 0.002", "0.0014431934 0.0016287956 0.0012575912");
  session.commands(R"(
set atom 1 vx 0.003 vy -0.002 vz 0.001 omega 300 -100 50
set atom 2 vx 0 vy 0 vz 0 omega -200 150 400
pair_style gran/hertz/mindlin
pair_coeff * * 70e9 0.3 0.3 0.2
neighbor 1e-4 bin
timestep 1e-7
fix move all nve/noforce
)");
  const double mass = 2500.0 * M_PI * 1e-9 / 6.0;
  const auto coeff = isopack::ContactCoefficients{isopack::effective_modulus(70e9, 0.3, 70e9, 0.3),
                                                  isopack::effective_shear_modulus(70e9, 0.3, 70e9, 0.3), 0.3, 0.2};
  const isopack::Grain grain_1{{0.003, -0.002, 0.001}, {300, -100, 50}, 0.5e-3, mass};
  const isopack::Grain grain_2{{0, 0, 0}, {-200, 150, 400}, 0.5e-3, mass};
  isopack::TangentialHistory history{};
  int compared = 0, sliding_steps = 0;
  for (int step = 0; step < 60; ++step) {
    session.command("run 1");
    const auto x = session.gather_vec3("x");
    const auto f = session.gather_vec3("f");
    const auto torque = session.gather_vec3("torque");
    const isopack::Vec delta = {x.at(1)[0] - x.at(2)[0], x.at(1)[1] - x.at(2)[1], x.at(1)[2] - x.at(2)[2]};
    const double distance = isopack::norm(delta);
    if (distance >= 1e-3) {
      EXPECT_EQ(max_abs(f), 0.0);
      history = {};
      continue;
    }
    const auto state = isopack::contact_state(delta, distance, grain_1, grain_2, {0, 0, 0});
    const auto force = isopack::evaluate_contact(coeff, {}, state, 1e-7, history, true);
    const auto loads = isopack::grain_loads(state, force);
    const double scale = isopack::norm(loads.force_on_i);
    EXPECT_NEAR(f.at(1)[0], loads.force_on_i.x, 1e-10 * scale) << "step " << step;
    EXPECT_NEAR(f.at(1)[1], loads.force_on_i.y, 1e-10 * scale) << "step " << step;
    EXPECT_NEAR(f.at(1)[2], loads.force_on_i.z, 1e-10 * scale) << "step " << step;
    EXPECT_NEAR(f.at(2)[0], -loads.force_on_i.x, 1e-10 * scale);
    EXPECT_NEAR(torque.at(1)[0], loads.torque_on_i.x, 1e-10 * scale * 1e-3);
    EXPECT_NEAR(torque.at(1)[2], loads.torque_on_i.z, 1e-10 * scale * 1e-3);
    EXPECT_NEAR(torque.at(2)[1], loads.torque_on_j.y, 1e-10 * scale * 1e-3);
    ++compared;
    sliding_steps += force.sliding ? 1 : 0;
  }
  EXPECT_GT(compared, 30) << "the beads must stay in contact for most of the run";
  EXPECT_GT(sliding_steps, 0) << "the motion is chosen to reach the Coulomb limit";
  EXPECT_LT(sliding_steps, compared);
}

// The pair style walks only the pairs within a margin (skin / 8) of touching, and makes that list
// again when an atom has moved by half the margin. Here LAMMPS's list (skin 2 mm) is built once and
// holds the pair from the start, 0.3 mm apart, beyond the margin: the beads must still collide.
TEST(PairGranHertzMindlinTwoBeads, ContactBetweenNeighbourBuildsIsNotMissed)
{
  LammpsSession session;
  two_bead_box(session, 0.006, "0.00235 0.003 0.003", "0.00365 0.003 0.003");
  session.commands(R"(
set atom 1 vx 1.0
set atom 2 vx -1.0
pair_style gran/hertz/mindlin
pair_coeff * * 70e9 0.3 0.3 0.0
neighbor 2e-3 bin
neigh_modify delay 0 every 1 check yes
timestep 1e-7
fix move all nve/sphere
run 2500
)");
  // builds during the run (LAMMPS does not count the set-up one)
  EXPECT_EQ(session.lmp->neighbor->ncalls, 0) << "LAMMPS's list must not have been rebuilt";
  const auto v = session.gather_vec3("v");
  // elastic (zeta = 0), head-on: the beads swap velocities (to the integration error); had the
  // contact been missed, they would have passed through each other unchanged
  EXPECT_NEAR(v.at(1)[0], -1.0, 1e-3);
  EXPECT_NEAR(v.at(2)[0], 1.0, 1e-3);
}

TEST(PairGranHertzMindlinTwoBeads, PressureAndEnergyOfAStaticPair)
{
  LammpsSession session;
  two_bead_box(session, 0.004, "0.002 0.002 0.002", "0.003 0.002 0.002");
  session.commands(R"(
set type 1 diameter 1.00001e-3
pair_style gran/hertz/mindlin
pair_coeff * * 70e9 0.3 0.3 0.5
run 0
)");
  const double overlap = 1e-8, distance = 1e-3;
  const double normal_force = isopack::hertz_force(isopack::effective_modulus(70e9, 0.3, 70e9, 0.3),
                                                   1.00001e-3 / 4, overlap);
  const double volume = 0.004 * 0.004 * 0.004;
  // eq. (5): sigma_xx = F r / volume (one contact), compression positive
  EXPECT_NEAR(session.equal("pxx"), normal_force * distance / volume, 1e-6 * normal_force * distance / volume);
  EXPECT_NEAR(session.equal("pyy"), 0.0, 1e-9 * normal_force * distance / volume);
  EXPECT_NEAR(session.equal("pe"), 0.4 * normal_force * overlap, 1e-6 * 0.4 * normal_force * overlap);
}

TEST_F(PairGranHertzMindlin, FrictionlessElasticPackingConservesEnergyToSecondOrder)
{
  auto energy_drift = [&](double dt, int steps) {
    LammpsSession session;
    session.commands(packing_setup(data) + pair_commands(0.0, 0.0));
    session.commands("timestep " + number(dt) + "\n"
                     "compute rotation all erotate/sphere\n"
                     "fix integrate all nve/sphere\n"
                     "thermo_modify norm no\n"
                     "run 0\n");
    const double initial = session.equal("ke+c_rotation+pe");
    double worst = 0.0;
    for (int chunk = 0; chunk < 10; ++chunk) {
      session.command("run " + std::to_string(steps / 10));
      worst = std::max(worst, std::fabs(session.equal("ke+c_rotation+pe") - initial) / initial);
    }
    return worst;
  };
  const double coarse = energy_drift(4e-8, 400), fine = energy_drift(2e-8, 800);
  std::printf("[ measured ] largest |E - E0|/E0: %.3g at dt = 4e-8 s, %.3g at 2e-8 s (ratio %.2f)\n", coarse,
              fine, coarse / fine);
  EXPECT_LT(coarse, 1e-3);
  EXPECT_GT(coarse / fine, 3.0) << "coarse " << coarse << " fine " << fine;
  EXPECT_LT(coarse / fine, 5.0) << "coarse " << coarse << " fine " << fine;
}

TEST_F(PairGranHertzMindlin, EnergyBalanceClosesWithDissipation)
{
  // E(t) + dissipated(t) = E(0), the dissipation being summed independently from the contact
  // kinematics (dashpot power alpha v_n^2, sliding power -T.v_t, and the elastic energy lost as K_T
  // changes under T); the integrator makes it close to O(dt) only. Measured: 1.0016.
  for (const std::string newton : {"on", "off"}) {
    LammpsSession session;
    session.commands(packing_setup(data, newton) + pair_commands(0.3, 0.3, "dissipation yes"));
    session.commands("compute rotation all erotate/sphere\nfix integrate all nve/sphere\n"
                     "thermo_modify norm no\nrun 0\n");
    // the plugin's class is not linked into the test: read this rank's share through Pair::extract
    auto dissipated_energy = [&]() {
      int dim = -1;
      auto *local = static_cast<double *>(session.lmp->force->pair->extract("dissipated_energy", dim));
      double total = 0.0;
      MPI_Allreduce(local, &total, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
      return total;
    };
    session.command("compute lost all pair gran/hertz/mindlin");
    const double initial = session.equal("ke+c_rotation+pe");
    const double dissipated_before = dissipated_energy();
    session.command("run 500");
    const double lost = initial - session.equal("ke+c_rotation+pe");
    const double dissipated = dissipated_energy() - dissipated_before;
    EXPECT_NEAR(session.equal("c_lost[1]"), dissipated_energy(), 1e-12 * dissipated_energy());
    EXPECT_GT(lost, 0.0);
    EXPECT_NEAR(dissipated / lost, 1.0, 0.01) << "newton " << newton << ": lost " << lost << " dissipated " << dissipated;
    std::printf("[ measured ] newton %s: dissipated / energy lost = %.4f\n", newton.c_str(), dissipated / lost);
  }
}

TEST_F(PairGranHertzMindlin, FrictionAndDampingOnlyDissipate)
{
  LammpsSession session;
  session.commands(packing_setup(data) + pair_commands(0.3, 0.3));
  session.commands("compute rotation all erotate/sphere\n"
                   "fix integrate all nve/sphere\n"
                   "thermo_modify norm no\n"
                   "run 0\n");
  const double initial = session.equal("ke+c_rotation+pe");
  const double kinetic = session.equal("ke+c_rotation");
  double previous = initial;
  for (int chunk = 0; chunk < 20; ++chunk) {
    session.command("run 25");
    const double energy = session.equal("ke+c_rotation+pe");
    EXPECT_LE(energy, previous + 1e-6 * initial) << "chunk " << chunk;
    previous = energy;
  }
  EXPECT_GT(initial - previous, 0.3 * kinetic) << "damping and friction must dissipate the agitation";
}

TEST_F(PairGranHertzMindlin, StaticNormalForcesEqualPairGranularHertzMaterial)
{
  auto static_forces = [&](const std::string &pair) {
    LammpsSession session;
    session.commands(packing_setup(data) + pair + "velocity all set 0 0 0\nset group all omega 0 0 0\nrun 0\n");
    return session.gather_vec3("f");
  };
  const auto ours = static_forces(pair_commands(0.3, 0.5));
  const auto reference = static_forces("pair_style granular\n"
                                       "pair_coeff * * hertz/material 70e9 0.0 0.3 tangential linear_nohistory 0 0\n");
  EXPECT_GT(max_abs(ours), 1e-3);
  EXPECT_LT(relative_difference(ours, reference), 1e-12);
}

TEST_F(PairGranHertzMindlin, ShortRunStaysCloseToPairGranularMindlinRescaleForce)
{
  // Same elastic law; the differences are the lever arms in v_rel (R - h/2 here, R there) and the
  // order of the objectivity operations, both O(h/a) per step.
  auto forces_after_run = [&](const std::string &pair) {
    LammpsSession session;
    session.commands(packing_setup(data) + pair + "fix integrate all nve/sphere\nrun 300\n");
    return session.gather_vec3("f");
  };
  const auto ours = forces_after_run(pair_commands(0.3, 0.0));
  const auto reference = forces_after_run(
      "pair_style granular\n"
      "pair_coeff * * hertz/material 70e9 0.0 0.3 tangential mindlin_rescale/force NULL 0.0 0.3\n");
  const double difference = relative_difference(ours, reference);
  RecordProperty("relative_force_difference", std::to_string(difference));
  std::printf("[ measured ] |f - f_granular| / max|f| after 300 steps: %.3g\n", difference);
  EXPECT_LT(difference, 2e-3);
  EXPECT_GT(difference, 0.0);
}

TEST_F(PairGranHertzMindlin, NewtonOnEqualsNewtonOff)
{
  auto forces = [&](const std::string &newton) {
    LammpsSession session;
    session.commands(packing_setup(data, newton) + pair_commands(0.3, 0.5) +
                     "fix integrate all nve/sphere\nrun 200\n");
    auto f = session.gather_vec3("f");
    const double pressure = session.equal("press");
    f[-1] = {pressure, session.equal("pe"), 0.0};    // global checks ride along under a reserved key
    return f;
  };
  const auto on = forces("on"), off = forces("off");
  EXPECT_LT(relative_difference(on, off), 1e-9);
  EXPECT_NEAR(on.at(-1)[0] / off.at(-1)[0], 1.0, 1e-9);
  EXPECT_NEAR(on.at(-1)[1] / off.at(-1)[1], 1.0, 1e-9);
}

// With newton on the style sums the global virial over its contacts, in lanes (ContactVirial), where
// LAMMPS would take F.r over the atoms; with newton off LAMMPS tallies it pair by pair. The same
// pressure tensor to round-off, from the set-up evaluation (the scalar loop) and after 300 steps (the
// batched loop) of the same state.
TEST_F(PairGranHertzMindlin, ContactVirialIsThePairwiseVirial)
{
  auto pressure_tensor = [&](const std::string &newton) {
    LammpsSession session;
    session.commands(packing_setup(data, newton) + pair_commands(0.3, 0.5) + "run 0\n");
    std::vector<double> tensor;
    for (const char *component : {"pxx", "pyy", "pzz", "pxy", "pxz", "pyz"}) tensor.push_back(session.equal(component));
    session.commands("fix integrate all nve/sphere\nrun 300\n");
    for (const char *component : {"pxx", "pyy", "pzz", "pxy", "pxz", "pyz"}) tensor.push_back(session.equal(component));
    return tensor;
  };
  const auto on = pressure_tensor("on"), off = pressure_tensor("off");
  const double scale = std::fabs(on[0]);
  ASSERT_GT(scale, 0.0);
  for (int k = 0; k < 6; k++) EXPECT_NEAR(on[k], off[k], 1e-13 * scale) << "component " << k << " at set-up";
  for (int k = 6; k < 12; k++) EXPECT_NEAR(on[k], off[k], 1e-9 * scale) << "component " << k - 6 << " after 300 steps";
}

// The scalar loop and the batched one sum the virial alike: a run whose every step records its
// contacts (the scalar loop) and one that records only at set-up and at its end (the batched loop
// between), under the cell fix, have the same pressure tensor to the last bit at the steps between
// (fix vector keeps it; the cell would not carry a last bit of the pressure into the positions).
TEST_F(PairGranHertzMindlin, ContactVirialHasTheBitsOfBothLoops)
{
  auto state = [&](const std::string &sampling) {
    LammpsSession session;
    session.commands(packing_setup(data) + pair_commands(0.3, 0.5) + "compute p all packing\n" + sampling +
                     "fix integrate all nve/sphere\nrun 0\n");
    session.commands("fix cell all press/quasistatic iso " + number(0.98 * session.equal("press")) +
                     "\nfix pressures all vector 100 c_thermo_press[1] c_thermo_press[4] c_thermo_press[6]\n"
                     "run 500\n");
    auto x = end_state(session);
    for (int row = 1; row <= 5; row++)
      x[-100000 - row] = {session.equal("f_pressures[" + std::to_string(row) + "][1]"),
                          session.equal("f_pressures[" + std::to_string(row) + "][2]"),
                          session.equal("f_pressures[" + std::to_string(row) + "][3]")};
    return x;
  };
  const auto every_step = state("fix sample all ave/time 1 1 1 c_p[2]\n"), batched = state("");
  EXPECT_NE(every_step.at(0)[0], 0.0);
  EXPECT_EQ(max_difference(every_step, batched), 0.0);
}

// The near-pair walk (default) against LAMMPS's whole list (near no): the same bits. A skin of half a
// diameter puts the second neighbours of the FCC packing in LAMMPS's list but not among the near
// pairs; fast grains (about 2 m/s) open and close contacts and make the near pairs be made again by
// their displacement check several times, with the margin growing; then a run with another skin.
TEST_F(PairGranHertzMindlin, NearPairsChangeNothing)
{
  auto state = [&](const std::string &near) {
    LammpsSession session;
    session.commands(packing_setup(data) + "neighbor 5e-4 bin\npair_style gran/hertz/mindlin near " + near + "\n" +
                     GLASS_COEFF + "0.3 0.5\nchange_box all x scale 1.15 y scale 1.15 z scale 1.15 remap\n"
                     "velocity all create 1e18 4928 dist gaussian\n"
                     "fix integrate all nve/sphere\nrun 4000\nneighbor 3e-5 bin\nrun 1000\n");
    return end_state(session);
  };
  const auto near = state("yes"), whole = state("no");
  EXPECT_GT(near.at(0)[1], 0.0) << "contacts at the end";
  EXPECT_EQ(max_difference(near, whole), 0.0);
}

// A fix adapt may change radii between two builds of LAMMPS's list, which the near pairs' margin and
// the batched loop's uniform grains (one radius and one mass for every atom, taken as constants)
// assume fixed: with one defined, the walk covers the whole list and reads every radius and mass.
// Diameters grown by 15 % over a run, through gaps wider than the near pairs' first margin: near yes
// gives the bits of near no.
TEST_F(PairGranHertzMindlin, NearPairsFollowTheRadiiOfAFixAdapt)
{
  auto state = [&](const std::string &near) {
    LammpsSession session;
    session.commands(dynamic_radii(packing_setup(data)) + "neighbor 5e-4 bin\npair_style gran/hertz/mindlin near " +
                     near + "\n" + GLASS_COEFF + "0.3 0.5\nchange_box all x scale 1.1 y scale 1.1 z scale 1.1 remap\n"
                     "variable diameter equal 1e-3*(1+0.15*step/3000)\n"
                     "fix grow all adapt 1 atom diameter v_diameter reset no\n"
                     "fix integrate all nve/sphere\nrun 3000\n");
    return end_state(session);
  };
  const auto near = state("yes"), whole = state("no");
  EXPECT_GT(near.at(0)[1], 0.0) << "contacts at the end";
  EXPECT_EQ(max_difference(near, whole), 0.0);
}

// Every grain of one radius and one mass (the paper's beads, this packing): the batched loop takes them
// as constants and gathers no radii and masses; a fix adapt that changes nothing makes it read them
// grain by grain, with the same bits.
TEST_F(PairGranHertzMindlin, UniformGrainsTakeTheGeneralBits)
{
  auto state = [&](const std::string &adapt, bool expect_uniform) {
    LammpsSession session;
    session.commands(dynamic_radii(packing_setup(data)) + pair_commands(0.3, 0.5) + "variable diameter equal 1e-3\n" +
                     adapt +
                     "velocity all create 1e16 4928 dist gaussian\nfix integrate all nve/sphere\nrun 2000\n");
    int dim = 0;
    const bool *uniform = static_cast<bool *>(session.lmp->force->pair->extract("uniform_grains", dim));
    EXPECT_NE(uniform, nullptr);
    if (uniform) EXPECT_EQ(*uniform, expect_uniform) << adapt;
    return end_state(session, "omega");
  };
  const auto uniform = state("", true);
  const auto general = state("fix same all adapt 1 atom diameter v_diameter\n", false);
  EXPECT_GT(uniform.at(0)[1], 0.0) << "contacts at the end";
  EXPECT_EQ(max_difference(uniform, general), 0.0);
}

TEST_F(PairGranHertzMindlin, OneRankEqualsTwoRanks)
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs < 2) GTEST_SKIP() << "needs mpirun -np 2";
  auto forces = [&](LammpsSession &session) {
    session.commands(packing_setup(data) + pair_commands(0.3, 0.5) + "fix integrate all nve/sphere\nrun 200\n");
    return session.gather_vec3("f");
  };
  std::map<long, Vec3> two_ranks;
  {
    LammpsSession parallel;    // one live instance at a time gets the plugin's styles
    two_ranks = forces(parallel);
  }
  on_rank_zero_alone([&](LammpsSession &alone) {
    EXPECT_LT(relative_difference(two_ranks, forces(alone)), 1e-9);
  });
}

TEST_F(PairGranHertzMindlin, SplitRunEqualsContinuousRun)
{
  auto forces = [&](const std::string &runs) {
    LammpsSession session;
    session.commands(packing_setup(data) + pair_commands(0.3, 0.0) + "fix integrate all nve/sphere\n" + runs);
    return session.gather_vec3("f");
  };
  const auto continuous = forces("run 200\n");
  const auto split = forces("run 100\nrun 100\n");
  // equal up to the summation order of the neighbour list rebuilt at the second run's set-up
  EXPECT_LT(relative_difference(continuous, split), 1e-10);
}

TEST_F(PairGranHertzMindlin, RestartContinuesWithHistoryAndCutoff)
{
  const std::string restart = temp_path("state.restart");
  std::map<long, Vec3> continued;
  double cutoff_before = 0.0;
  {
    LammpsSession session;
    session.commands(packing_setup(data) + pair_commands(0.3, 0.5) + "fix integrate all nve/sphere\nrun 100\n");
    // the safe form (doc/lammps-facts.md: write_restart right after run wipes tangential history)
    session.commands("run 0 post no\nwrite_restart " + restart + " noinit\nrun 100\n");
    continued = session.gather_vec3("f");
    cutoff_before = session.lmp->neighbor->cutneighmax;
  }
  LammpsSession session;
  session.commands("read_restart " + restart + "\n"
                   "neighbor 1e-5 bin\nneigh_modify delay 0 every 1 check yes\ncomm_modify vel yes\n"
                   "fix integrate all nve/sphere\nrun 100\n");
  EXPECT_DOUBLE_EQ(session.lmp->neighbor->cutneighmax, cutoff_before);
  EXPECT_LT(relative_difference(session.gather_vec3("f"), continued), 1e-12);
}

TEST_F(PairGranHertzMindlin, NewPairCoeffKeepsContactHistory)
{
  auto forces = [&](const std::string &between) {
    LammpsSession session;
    session.commands(packing_setup(data) + pair_commands(0.3, 0.0) + "fix integrate all nve/sphere\nrun 100\n" +
                     between + "run 100\n");
    return session.gather_vec3("f");
  };
  const auto untouched = forces("");
  const auto reissued = forces(pair_commands(0.3, 0.0).substr(pair_commands(0.3, 0.0).find('\n') + 1));
  EXPECT_LT(relative_difference(untouched, reissued), 1e-13);
  // a real change of mu changes the forces (the check above is not vacuous)
  const auto frictionless = forces(std::string(GLASS_COEFF) + "0.0 0.0\n");
  EXPECT_GT(relative_difference(untouched, frictionless), 1e-4);
}

TEST_F(PairGranHertzMindlin, BadInputIsRefusedWithMessage)
{
  LammpsSession session;
  session.commands(packing_setup(data));
  session.command("pair_style gran/hertz/mindlin");
  EXPECT_NE(session.error_of("pair_coeff * * 70e9 0.3 0.3").find("takes 6 arguments, got 5"), std::string::npos);
  EXPECT_NE(session.error_of("pair_coeff * * -1 0.3 0.3 0.5").find("Young's modulus E = -1 must be > 0"),
            std::string::npos);
  EXPECT_NE(session.error_of("pair_coeff * * 70e9 0.6 0.3 0.5").find("Poisson ratio nu = 0.6"), std::string::npos);
  EXPECT_NE(session.error_of("pair_coeff * * 70e9 -1 0.3 0.5").find("nu = -1 must be a number in (-1, 0.5]"),
            std::string::npos);
  EXPECT_EQ(session.error_of("pair_coeff * * 70e9 0.5 0.3 0.5"), "");    // incompressible: allowed
  EXPECT_EQ(session.error_of("pair_coeff * * 70e9 -0.2 0.3 0.5"), "");   // auxetic: allowed
  EXPECT_NE(session.error_of("pair_coeff * * 70e9 0.3 -0.1 0.5").find("friction coefficient mu = -0.1"),
            std::string::npos);
  EXPECT_NE(session.error_of("pair_coeff * * 70e9 0.3 0.3 -2").find("damping ratio zeta = -2"), std::string::npos);
  EXPECT_NE(session.error_of("pair_coeff * * 70e9 abc 0.3 0.5").find("abc"), std::string::npos);
  EXPECT_NE(session.error_of("pair_style gran/hertz/mindlin rescale maybe").find("maybe"), std::string::npos);
  EXPECT_NE(session.error_of("pair_style gran/hertz/mindlin near often").find("often"), std::string::npos);
  EXPECT_NE(session.error_of("pair_style gran/hertz/mindlin near").find("keyword 'near' needs a value"),
            std::string::npos);
  EXPECT_NE(session.error_of("pair_style gran/hertz/mindlin coulomb viscous").find("expected elastic or total"),
            std::string::npos);
  EXPECT_NE(session.error_of("pair_style gran/hertz/mindlin spin yes").find("Unknown pair_style gran/hertz/mindlin keyword 'spin'"),
            std::string::npos);
  EXPECT_NE(session.error_of("pair_style hybrid gran/hertz/mindlin gran/hertz/mindlin").find("can be used only once"),
            std::string::npos);
  session.commands("pair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.5\ncomm_modify vel no\n");
  EXPECT_NE(session.error_of("run 0").find("comm_modify vel yes"), std::string::npos);
}

// Two grains at the same position have no contact normal: the law divided by their distance and
// every force became NaN, without an error.
TEST(PairGranHertzMindlinTwoBeads, CoincidentGrainsAreAnError)
{
  LammpsSession session;
  two_bead_box(session, 0.004, "0.001 0.001 0.001", "0.003 0.003 0.003");
  session.commands("create_atoms 1 single 0.001 0.001 0.001\nset type 1 diameter 1e-3\nset type 1 density 2500\n" +
                   pair_commands(0.3, 0.5) + "timestep 1e-7\nfix move all nve/sphere\n");
  const std::string message = session.error_of("run 10");
  EXPECT_NE(message.find("grains 1 and 3 are at the same position at step 0"), std::string::npos) << message;
}

// LAMMPS calls settings() again on the same instance when the pair style is given again: keywords
// left out must take their defaults, not those of the previous pair_style command.
TEST_F(PairGranHertzMindlin, ReissuedPairStyleStartsFromTheDefaults)
{
  auto forces = [&](const std::string &styles) {
    LammpsSession session;
    session.commands(packing_setup(data) + styles + GLASS_COEFF + "0.3 0.5\n" +
                     "change_box all x scale 1.0002 y scale 1.0002 z scale 1.0002 remap\n"
                     "fix integrate all nve/sphere\nrun 300\n");
    int dim = 0;
    const auto *dissipated = static_cast<double *>(session.lmp->force->pair->extract("dissipated_energy", dim));
    EXPECT_EQ(*dissipated, 0.0) << styles << ": dissipation tallied";    // dissipation no, the default
    return session.gather_vec3("f");
  };
  const auto fresh = forces("pair_style gran/hertz/mindlin\n");
  const auto reissued = forces("pair_style gran/hertz/mindlin rescale no dissipation yes coulomb total affine no\n"
                               "pair_style gran/hertz/mindlin\n");
  EXPECT_LT(relative_difference(fresh, reissued), 1e-13);
}

// Issue 16, item 5: "run 500 then a plain write_restart f, read it and continue" was reported to lose
// most tangential history (the LAMMPS trap of doc/lammps-facts.md, upstream #3022). Not reproduced with
// this LAMMPS and plugin, at 1 and 2 ranks, in any of the forms a user writes (doc/pair_gran_hertz_mindlin.md,
// "Restart"): each is checked here against the uninterrupted run, in memory and from the file, read
// as it is, with pair_style and pair_coeff given again, and after `clear` in the same instance.
// tests/python/test_restart_history.py runs the reported recipe itself in new LAMMPS processes.
namespace {

struct RestartForm {
  std::string name;
  std::string uninterrupted;    // the commands after the start, without writing
  std::string written;          // the same, writing the restart file FILE
  std::string file_suffix;      // what LAMMPS appends to FILE (the restart command adds the step)
};

std::string replace_all(std::string text, const std::string &from, const std::string &to)
{
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// A frictional packing with every contact loaded tangentially, drifting (without a change of its
// contacts) so that grains cross the periodic and rank boundaries: write_restart's re-init wraps
// them and makes the ghosts again in another order.
std::string agitated_start(const std::string &data, const std::string &cell_fix)
{
  return packing_setup(data) + pair_commands(0.3, 0.0) + "velocity all set 5 3 1 sum yes\n" +
      "fix integrate all nve/sphere\n" + cell_fix + "run 230\n";
}

// The forces at the end of `commands`, run in a session of their own.
std::map<long, Vec3> forces_after(const std::string &commands)
{
  LammpsSession session;
  session.commands(commands);
  return session.gather_vec3("f");
}

const char RESTARTED_SETUP[] = "neighbor 1e-5 bin\nneigh_modify delay 0 every 1 check yes\ncomm_modify vel yes\n"
                               "fix integrate all nve/sphere\n";

}    // namespace

TEST_F(PairGranHertzMindlin, EveryRestartFormKeepsTheHistory)
{
  const std::vector<RestartForm> forms = {
      {"plain write_restart after a run", "run 200\n", "run 200\nwrite_restart FILE\n", ""},
      {"write_restart after run N post no", "run 200 post no\n", "run 200 post no\nwrite_restart FILE\n", ""},
      {"safe form", "run 200\n", "run 200\nrun 0 post no\nwrite_restart FILE noinit\n", ""},
      {"restart command", "run 200\n", "restart 430 FILE\nrun 200\nrestart 0\n", ".430"},
      {"write_restart after a minimize", "run 200\nmin_modify dmax 1e-7\nminimize 0 0 20 20\n",
       "run 200\nmin_modify dmax 1e-7\nminimize 0 0 20 20\nwrite_restart FILE\n", ""},
  };
  const std::string start = agitated_start(data, "");
  const std::string reissued = pair_commands(0.3, 0.0);
  for (const auto &form : forms) {
    const std::string restart = temp_path("form.restart");
    std::map<long, Vec3> uninterrupted, in_memory, as_read, pair_given_again, after_clear;
    {
      LammpsSession session;
      session.commands(start + form.uninterrupted + "run 200\n");
      uninterrupted = session.gather_vec3("f");
    }
    {
      LammpsSession session;
      session.commands(start + replace_all(form.written, "FILE", restart) + "run 200\n");
      in_memory = session.gather_vec3("f");
    }
    const std::string read = "read_restart " + restart + form.file_suffix + "\n";
    {
      LammpsSession session;
      session.commands(read + RESTARTED_SETUP + "run 200\n");
      as_read = session.gather_vec3("f");
    }
    {
      LammpsSession session;
      session.commands(read + reissued + RESTARTED_SETUP + "run 200\n");
      pair_given_again = session.gather_vec3("f");
    }
    {
      LammpsSession session;
      session.commands(start + replace_all(form.written, "FILE", restart) + "clear\n");
      session.load_plugin();
      session.commands(read + RESTARTED_SETUP + "run 200\n");
      after_clear = session.gather_vec3("f");
    }
    EXPECT_LT(relative_difference(uninterrupted, in_memory), 1e-10) << form.name << ": in memory";
    EXPECT_LT(relative_difference(uninterrupted, as_read), 1e-10) << form.name << ": from the file";
    EXPECT_LT(relative_difference(uninterrupted, pair_given_again), 1e-10)
        << form.name << ": from the file, pair_style and pair_coeff given again";
    EXPECT_LT(relative_difference(uninterrupted, after_clear), 1e-10) << form.name << ": after clear";
  }
  // the comparison sees a lost history: a data file keeps none
  const std::string state = temp_path("state.data");
  const auto uninterrupted = forces_after(start + "run 200\nrun 200\n");
  forces_after(start + "run 200\nwrite_data " + state + "\n");
  const auto without_history =
      forces_after("units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\nread_data " + state +
                   "\n" + reissued + "timestep 2e-8\n" + RESTARTED_SETUP + "run 200\n");
  EXPECT_GT(relative_difference(uninterrupted, without_history), 1e-3) << "a lost history must show";
}

// The same under fix press/quasistatic, whose cell state is in the restart file too.
TEST_F(PairGranHertzMindlin, PlainRestartUnderTheCellFixKeepsTheHistory)
{
  const std::string cell = "fix cell all press/quasistatic iso 1e5\n";
  const std::string start = agitated_start(data, cell);
  const std::string restart = temp_path("cell.restart");
  std::map<long, Vec3> uninterrupted, restarted;
  {
    LammpsSession session;
    session.commands(start + "run 200\nrun 200\n");
    uninterrupted = session.gather_vec3("f");
  }
  {
    LammpsSession session;
    session.commands(start + "run 200\nwrite_restart " + restart + "\n");
  }
  LammpsSession session;
  session.commands("read_restart " + restart + "\n" + RESTARTED_SETUP + cell + "run 200\n");
  restarted = session.gather_vec3("f");
  EXPECT_LT(relative_difference(uninterrupted, restarted), 1e-10);
}

// `near` is a setting of the style like the others: a restart file keeps it (it was read back as
// yes before), and the run continued from the file is the uninterrupted one.
TEST_F(PairGranHertzMindlin, RestartKeepsNear)
{
  for (const std::string near : {"no", "yes"}) {
    const std::string start = packing_setup(data) + pair_commands(0.3, 0.0, "near " + near) +
        "velocity all set 5 3 1 sum yes\nfix integrate all nve/sphere\nrun 100\n";
    const std::string restart = temp_path("near.restart");
    const auto uninterrupted = forces_after(start + "run 100\n");
    forces_after(start + "run 0 post no\nwrite_restart " + restart + " noinit\n");
    LammpsSession session;
    session.commands("read_restart " + restart + "\n");
    int dim = 0;
    const bool *walks_near_pairs = static_cast<bool *>(session.lmp->force->pair->extract("near", dim));
    ASSERT_NE(walks_near_pairs, nullptr);
    EXPECT_EQ(*walks_near_pairs, near == "yes") << "near " << near << " after read_restart";
    session.commands(std::string(RESTARTED_SETUP) + "run 100\n");
    EXPECT_LT(relative_difference(uninterrupted, session.gather_vec3("f")), 1e-10) << "near " << near;
  }
}

// The history fix is IsoPack's subclass (the near pairs hand their history back through its
// pre_exchange), but reports LAMMPS's style NEIGH_HISTORY, by which a restart file's per-atom history
// is matched to it: restart files written before the subclass, or by LAMMPS's own fix, still read.
TEST_F(PairGranHertzMindlin, HistoryFixIsTheSubclassUnderNeighHistorysStyle)
{
  LammpsSession session;
  session.commands(packing_setup(data) + pair_commands(0.3, 0.0, "") + "run 0 post no\n");
  const LAMMPS_NS::Fix *history = session.lmp->modify->get_fix_by_id("ISOPACK_HERTZ_MINDLIN_HISTORY");
  ASSERT_NE(history, nullptr);
  EXPECT_STREQ(history->style, "NEIGH_HISTORY");
  // its dynamic type, by name: the test binary does not link the plugin's classes
  EXPECT_NE(std::string(typeid(*history).name()).find("FixNeighHistoryGranHertzMindlin"), std::string::npos)
      << typeid(*history).name();
}

// Coefficients read from a restart file are checked as pair_coeff's are: a NaN nu passed before.
TEST_F(PairGranHertzMindlin, RestartWithBadCoefficientsIsRefused)
{
  const std::string restart = temp_path("nan-nu.restart");
  const double nu = 0.2345678912345;    // a value found only once in the file
  {
    LammpsSession session;
    session.commands(packing_setup(data) + "pair_style gran/hertz/mindlin\npair_coeff * * 70e9 " + number(nu) +
                     " 0.3 0.5\nrun 0 post no\nwrite_restart " + restart + " noinit\n");
  }
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    std::FILE *file = std::fopen(restart.c_str(), "r+b");
    ASSERT_NE(file, nullptr);
    std::vector<char> bytes;
    for (int c; (c = std::fgetc(file)) != EOF;) bytes.push_back(static_cast<char>(c));
    const char *pattern = reinterpret_cast<const char *>(&nu);
    const auto found = std::search(bytes.begin(), bytes.end(), pattern, pattern + sizeof(double));
    ASSERT_NE(found, bytes.end());
    const double nan = std::nan("");
    std::fseek(file, static_cast<long>(found - bytes.begin()), SEEK_SET);
    std::fwrite(&nan, sizeof(double), 1, file);
    std::fclose(file);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  LammpsSession session;
  const std::string message = session.error_of("read_restart " + restart);
  EXPECT_NE(message.find("restart file holds bad coefficients for types 1 1: Poisson ratio nu = nan"),
            std::string::npos)
      << message;
}

TEST(PairGranHertzMindlinStyle, RequiresSphereAtomsAnd3d)
{
  {
    LammpsSession atomic;
    atomic.commands("units si\natom_style atomic\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n"
                    "mass 1 1\npair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.5\n");
    EXPECT_NE(atomic.error_of("run 0").find("requires atom style sphere"), std::string::npos);
  }
  LammpsSession flat;
  flat.commands("units si\ndimension 2\natom_style sphere\ncomm_modify vel yes\nboundary p p p\n"
                "region box block 0 1 0 1 -0.1 0.1\ncreate_box 1 box\n"
                "pair_style gran/hertz/mindlin\npair_coeff * * 70e9 0.3 0.3 0.5\n");
  EXPECT_NE(flat.error_of("run 0").find("requires a 3d simulation"), std::string::npos);
}
