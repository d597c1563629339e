// SPDX-License-Identifier: GPL-2.0-only
// compute packing inside LAMMPS: an FCC crystal under pressure, the same with a rattler, hand-built
// contacts with known forces, the identities of paper II on a disordered packing, 1 rank = 2 ranks
// and newton on = off.
#include "glass.h"
#include "lammps_session.h"
#include "outputs_file.h"
#include "packing_outputs.h"

#include "comm.h"
#include "compute.h"
#include "exceptions.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using isopack_test::LammpsSession;
using isopack_test::num;

namespace {

using namespace isopack_test::glass;
const double REDUCED_MODULUS = PLANE_MODULUS;

// vector indices (1-based, c_ID[i]) of compute packing's own entries (packing_metrics.h, packing_outputs.h)
using isopack::PackingMetrics;
using isopack::packing_output::at;
constexpr int PHI = at(PackingMetrics::solid_fraction), Z = at(PackingMetrics::coordination),
              ZSTAR = at(PackingMetrics::backbone_coordination), X0 = at(PackingMetrics::rattler_fraction),
              NC = at(PackingMetrics::carrying_contacts), MEAN_N = at(PackingMetrics::mean_normal_force),
              Z2 = at(PackingMetrics::z2), Z53 = at(PackingMetrics::z53), Z53T = at(PackingMetrics::z53_tilde),
              M1 = at(PackingMetrics::m1), M2 = at(PackingMetrics::m2), SLIDING = at(PackingMetrics::sliding_fraction),
              W = at(PackingMetrics::energy_per_grain), WTILDE = at(PackingMetrics::reduced_energy),
              P_EQ7 = at(PackingMetrics::pressure_eq7), P_MEASURED = at(PackingMetrics::pressure),
              THRESHOLD = at(PackingMetrics::threshold), KAPPA = at(PackingMetrics::kappa),
              GRAINS = at(PackingMetrics::grains), RATTLERS = at(PackingMetrics::rattlers),
              H32 = at(PackingMetrics::overlap_32), W_EQ12 = at(PackingMetrics::eq12_energy),
              NVALUES = PackingMetrics::size;

// Hertz force of two equal beads of diameter a: N = (4/3) E* sqrt(a/4) h^3/2 (eq. 1)
double hertz(double overlap)
{
  return (4.0 / 3.0) * E_STAR * std::sqrt(DIAMETER / 4.0) * std::pow(overlap, 1.5);
}

// FCC 3x3x3 cells with nearest neighbours overlapping by `overlap`; type 2 exists for a rattler.
void build_fcc(LammpsSession &s, double overlap, const std::string &newton = "on")
{
  const double lattice = std::sqrt(2.0) * (DIAMETER - overlap);
  s.commands(setup(newton) + "lattice fcc " + num(lattice) +
             "\nregion box block 0 3 0 3 0 3\ncreate_box 2 box\ncreate_atoms 1 box\n"
             "set type 1 diameter " + num(DIAMETER) + "\nset type 1 density " +
             num(DENSITY) + "\n" + material());
}

std::vector<double> packing_vector(LammpsSession &s, const std::string &id = "p")
{
  std::vector<double> v(NVALUES + 1, 0.0);
  for (int k = 1; k <= NVALUES; ++k) v[k] = s.equal("c_" + id + "[" + num(k) + "]");
  return v;
}

// thermo output makes the compute current at the end of run 0
void run0_with(LammpsSession &s, const std::string &id = "p")
{
  s.command("thermo_style custom step press pe c_" + id + "[1]");
  s.command("run 0 post no");
}

}    // namespace

TEST(ComputePacking, FccCrystalUnderPressure)
{
  LammpsSession s;
  const double h = 1e-3 * DIAMETER;
  build_fcc(s, h);
  s.command("compute p all packing");
  run0_with(s);
  const auto v = packing_vector(s);
  const double lattice = std::sqrt(2.0) * (DIAMETER - h);
  const double volume = std::pow(3.0 * lattice, 3);
  const double n = hertz(h);
  EXPECT_NEAR(v[PHI], 4.0 * (M_PI / 6.0) * std::pow(DIAMETER / lattice, 3), 1e-12);
  EXPECT_DOUBLE_EQ(v[GRAINS], 108.0);
  EXPECT_DOUBLE_EQ(v[NC], 648.0);
  EXPECT_NEAR(v[Z], 12.0, 1e-12);
  EXPECT_NEAR(v[ZSTAR], 12.0, 1e-12);
  EXPECT_EQ(v[X0], 0.0);
  EXPECT_NEAR(v[MEAN_N] / n, 1.0, 1e-9);
  EXPECT_NEAR(v[Z2], 1.0, 1e-12);
  EXPECT_NEAR(v[Z53], 1.0, 1e-12);
  EXPECT_NEAR(v[Z53T], 1.0, 1e-12);
  EXPECT_EQ(v[M1], 0.0);
  EXPECT_EQ(v[M2], 0.0);
  EXPECT_EQ(v[SLIDING], 0.0);
  EXPECT_NEAR(v[W] / (6.0 * 0.4 * n * h), 1.0, 1e-9);
  EXPECT_NEAR(v[WTILDE] / (v[W] / (REDUCED_MODULUS * std::pow(DIAMETER, 3))), 1.0, 1e-12);
  const double pressure = 648.0 * n * (DIAMETER - h) / (3.0 * volume);
  EXPECT_NEAR(v[P_MEASURED] / pressure, 1.0, 1e-9);
  EXPECT_NEAR(v[P_MEASURED] / s.equal("press"), 1.0, 1e-9);
  EXPECT_NEAR(v[P_EQ7] / pressure, DIAMETER / (DIAMETER - h), 1e-9);    // eq. (7) is exact for d = a
  EXPECT_NEAR(v[THRESHOLD] / (1e-4 * pressure * DIAMETER * DIAMETER), 1.0, 1e-9);
  EXPECT_NEAR(v[H32], std::pow(h / DIAMETER, 1.5), 1e-12);
  // pair style energy = sum of contact energies
  EXPECT_NEAR(v[W] * 108.0 / s.equal("pe"), 1.0, 1e-9);
}

TEST(ComputePacking, RattlerInOctahedralHole)
{
  LammpsSession s;
  const double h = 1e-3 * DIAMETER;
  build_fcc(s, h);
  const double lattice = std::sqrt(2.0) * (DIAMETER - h);
  // body centre of the first cubic cell: an octahedral hole, of radius lattice/2 - a/2 = 0.207 a
  const double centre = 0.5 * lattice;
  s.commands("create_atoms 2 single " + num(centre) + " " + num(centre) + " " +
             num(centre) + " units box\nset type 2 diameter " + num(0.4 * DIAMETER) +
             "\nset type 2 density " + num(DENSITY) + "\n");
  s.commands("compute p all packing\ncompute per all packing\n"
             "compute sums all reduce sum c_per[1] c_per[2]\n"
             "variable small atom (type==2)*c_per[2]\ncompute rattler_flag all reduce sum v_small\n"
             "thermo_style custom step c_p[1] c_sums[1] c_sums[2] c_rattler_flag\nrun 0 post no");
  const auto v = packing_vector(s);
  EXPECT_DOUBLE_EQ(v[GRAINS], 109.0);
  EXPECT_DOUBLE_EQ(v[RATTLERS], 1.0);
  EXPECT_NEAR(v[X0], 1.0 / 109.0, 1e-15);
  EXPECT_NEAR(v[ZSTAR], 12.0, 1e-12);
  EXPECT_NEAR(v[Z], 12.0 * 108.0 / 109.0, 1e-12);
  EXPECT_NEAR(v[Z], (1.0 - v[X0]) * v[ZSTAR], 1e-12);
  const double volume = std::pow(3.0 * lattice, 3);
  EXPECT_NEAR(v[PHI], (108.0 + 0.4 * 0.4 * 0.4) * (M_PI / 6.0) * std::pow(DIAMETER, 3) / volume, 1e-12);
  // per-atom: 2 x 648 contact ends, one rattler, and it is the small bead
  EXPECT_DOUBLE_EQ(s.equal("c_sums[1]"), 1296.0);
  EXPECT_DOUBLE_EQ(s.equal("c_sums[2]"), 1.0);
  EXPECT_DOUBLE_EQ(s.equal("c_rattler_flag"), 1.0);
}

// Three isolated pairs along x with overlaps h_k; bead i of pair k moves at u_k along y, nothing
// integrates, so after `run 1` each contact holds its first increment T = -K_T u_k dt (doc/model.md
// section 3, stage 3) capped at mu N: normal and tangential forces are known exactly.
struct HandBuilt {
  static constexpr int pairs = 3;
  double overlap[pairs] = {1e-3 * DIAMETER, 2e-3 * DIAMETER, 4e-3 * DIAMETER};
  double speed[pairs] = {0.5, 1.0, 20.0};
  double dt = 1e-7;
  double box = 12.0 * DIAMETER;

  void build(LammpsSession &s, const std::string &newton = "on") const
  {
    s.commands(setup(newton) + "region box block 0 " + num(box) + " 0 " + num(box) +
               " 0 " + num(box) + " units box\ncreate_box 1 box\n");
    for (int k = 0; k < pairs; ++k) {
      // pairs straddle the periodic boundary in x for k = 0, so ghosts carry a contact
      const double xi = k == 0 ? 0.4 * DIAMETER : 3.0 * DIAMETER;
      const double xj = xi - (DIAMETER - overlap[k]);
      const double y = (1.5 + 4.0 * k) * DIAMETER, z = (2.0 + 3.0 * k) * DIAMETER;
      s.command("create_atoms 1 single " + num(xi) + " " + num(y) + " " +
                num(z) + " units box");
      s.command("create_atoms 1 single " + num(xj < 0 ? xj + box : xj) + " " + num(y) + " " +
                num(z) + " units box");
    }
    s.commands("set type 1 diameter " + num(DIAMETER) + "\nset type 1 density " + num(DENSITY) +
               "\n" + material() + "timestep " + num(dt) + "\n");
    for (int k = 0; k < pairs; ++k) s.command("set atom " + num(2 * k + 1) + " vy " + num(speed[k]));
  }
  double normal_force(int k) const { return hertz(overlap[k]); }
  double tangential(int k) const
  {
    const double stiffness = 8.0 * G_STAR * std::sqrt(DIAMETER / 4.0 * overlap[k]);
    return std::min(stiffness * speed[k] * dt, FRICTION * normal_force(k));
  }
  bool sliding(int k) const { return tangential(k) == FRICTION * normal_force(k); }
};

TEST(ComputePacking, HandBuiltContactsGiveExactMomentsAndMobilisation)
{
  LammpsSession s;
  HandBuilt hb;
  hb.build(s);
  s.command("compute p all packing threshold 0");
  s.command("thermo_style custom step c_p[1]");
  s.command("run 1 post no");
  const auto v = packing_vector(s);

  double sum_n = 0.0, sum_n2 = 0.0, sum_n53 = 0.0, sum_tilde = 0.0;
  for (int k = 0; k < hb.pairs; ++k) {
    const double n = hb.normal_force(k), r = hb.tangential(k) / n;
    sum_n += n;
    sum_n2 += n * n;
    sum_n53 += std::pow(n, 5.0 / 3.0);
    sum_tilde += std::pow(n, 5.0 / 3.0) * (1.0 + 5.0 * r * r / (6.0 * ALPHA_T));
  }
  const double mean_n = sum_n / 3.0;
  ASSERT_TRUE(hb.normal_force(2) > mean_n && hb.normal_force(1) < mean_n);
  ASSERT_TRUE(hb.sliding(2) && !hb.sliding(0) && !hb.sliding(1));
  EXPECT_DOUBLE_EQ(v[NC], 3.0);
  EXPECT_NEAR(v[MEAN_N] / mean_n, 1.0, 1e-9);
  EXPECT_NEAR(v[Z2] / ((sum_n2 / 3.0) / (mean_n * mean_n)), 1.0, 1e-9);
  EXPECT_NEAR(v[Z53] / ((sum_n53 / 3.0) / std::pow(mean_n, 5.0 / 3.0)), 1.0, 1e-9);
  EXPECT_NEAR(v[Z53T] / ((sum_tilde / 3.0) / std::pow(mean_n, 5.0 / 3.0)), 1.0, 1e-9);
  EXPECT_NEAR(v[M1], FRICTION, 1e-9);    // the strongest contact slides
  const double m2 = (hb.tangential(0) / hb.normal_force(0) + hb.tangential(1) / hb.normal_force(1)) / 2.0;
  EXPECT_NEAR(v[M2] / m2, 1.0, 1e-6);
  EXPECT_NEAR(v[SLIDING], 1.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(v[X0], 0.0);
  EXPECT_NEAR(v[Z], 1.0, 1e-15);
  // energy: (2/5) N h + |T|^2 / (2 K_T), summed and divided by the 6 grains
  double energy = 0.0;
  for (int k = 0; k < hb.pairs; ++k) {
    const double stiffness = 8.0 * G_STAR * std::sqrt(DIAMETER / 4.0 * hb.overlap[k]);
    energy += 0.4 * hb.normal_force(k) * hb.overlap[k] + std::pow(hb.tangential(k), 2) / (2.0 * stiffness);
  }
  EXPECT_NEAR(v[W] / (energy / 6.0), 1.0, 1e-6);
}

namespace {

// A disordered packing, relaxed at fixed volume from random overlapping positions written to a data
// file (same atoms and IDs for every rank count).
void write_random_data(LammpsSession &s, const std::string &path, int n, double phi, unsigned seed)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const double box = std::cbrt(n * M_PI / 6.0 / phi) * DIAMETER;
  if (rank == 0) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> u(0.0, box);
    FILE *f = std::fopen(path.c_str(), "w");
    std::fprintf(f, "random packing\n\n%d atoms\n1 atom types\n\n0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n\n"
                 "Atoms # sphere\n\n", n, box, box, box);
    const double mass_density = DENSITY;
    for (int i = 1; i <= n; ++i) {
      const double x = u(random), y = u(random), z = u(random);
      std::fprintf(f, "%d 1 %.17g %.17g %.17g %.17g %.17g 0 0 0\n", i, DIAMETER, mass_density, x, y, z);
    }
    std::fclose(f);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

void relax_disordered(LammpsSession &s, const std::string &data, const std::string &newton, int steps)
{
  s.commands(setup(newton) + "read_data " + data + "\n" + material() +
             "fix 1 all nve/sphere\nfix 2 all viscous 0.05\ntimestep 3e-8\n"
             "compute p all packing\ncompute per all packing\n"
             "thermo_style custom step ke pe press c_p[1]\nthermo 1000\nrun " + num(steps) + " post no");
}

}    // namespace

TEST(ComputePacking, DisorderedPackingIdentities)
{
  LammpsSession s;
  const std::string data = isopack_test::temp_path("random.data");
  write_random_data(s, data, 150, 0.595, 2024);
  relax_disordered(s, data, "on", 8000);
  // equilibrated: kinetic energy per grain below 1e-7 P a^3 (doc/model.md section 5)
  const double pressure = s.equal("press");
  ASSERT_LT(s.equal("ke") / 150.0, 1e-7 * pressure * std::pow(DIAMETER, 3));
  s.command("compute f all reduce max fx fy fz");
  s.command("run 0 post no");
  const auto v = packing_vector(s);
  EXPECT_GT(v[X0], 0.0) << "the packing is expected to hold a rattler";
  EXPECT_GT(v[M1], 0.0);
  EXPECT_NEAR(v[Z], (1.0 - v[X0]) * v[ZSTAR], 1e-12);
  EXPECT_NEAR(v[P_MEASURED] / pressure, 1.0, 1e-6);
  // eq. (7) assumes d = a: it overestimates P by about <h N>/(a <N>); bound it by the mean overlap
  // through <h^3/2>^(2/3) / a (h N ~ h^5/2: 3 <h> covers the spread of overlaps)
  const double typical_overlap = std::pow(v[H32], 2.0 / 3.0);
  EXPECT_GT(v[P_EQ7], pressure);
  EXPECT_LT(v[P_EQ7] / pressure - 1.0, 3.0 * typical_overlap);
  // w~ against eq. (12): exact up to the same O(h/a) (kappa from the measured P)
  EXPECT_NEAR(v[W_EQ12] / v[WTILDE], 1.0, 6.0 * typical_overlap);
  // w~ against the pair style's energy
  EXPECT_NEAR(v[WTILDE] * 150.0 * REDUCED_MODULUS * std::pow(DIAMETER, 3) / s.equal("pe"), 1.0, 1e-9);
  // <h^3/2>/a^3/2 = 3 pi / (z Phi kappa^3/2) to O(h/a)
  EXPECT_NEAR(v[H32] * v[Z] * v[PHI] * std::pow(v[KAPPA], 1.5) / (3.0 * M_PI), 1.0, 3.0 * typical_overlap);
  if (s.lmp->comm->me == 0)
    std::printf("[ disordered ] P = %.4g Pa, Phi = %.4f, z* = %.4f, x0 = %.4f, Z2 = %.4f, M1 = %.4f, M2 = %.4f, "
              "P_eq7/P - 1 = %.4g, w_eq12/w - 1 = %.4g, <h^3/2>^(2/3)/a = %.4g\n",
              pressure, v[PHI], v[ZSTAR], v[X0], v[Z2], v[M1], v[M2], v[P_EQ7] / pressure - 1.0,
              v[W_EQ12] / v[WTILDE] - 1.0, typical_overlap);
}

namespace {

struct Snapshot {
  std::vector<double> vector;
  std::map<long, std::array<double, 2>> per_atom;
};

Snapshot snapshot(LammpsSession &s)
{
  Snapshot out;
  out.vector = packing_vector(s);
  auto *compute = s.lmp->modify->get_compute_by_id("per");
  compute->compute_peratom();
  std::vector<double> mine;
  for (int i = 0; i < s.lmp->atom->nlocal; ++i) {
    mine.push_back(static_cast<double>(s.lmp->atom->tag[i]));
    mine.push_back(compute->array_atom[i][0]);
    mine.push_back(compute->array_atom[i][1]);
  }
  int nprocs = s.nprocs(), count = static_cast<int>(mine.size());
  MPI_Comm comm = s.lmp->world;
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int p = 1; p < nprocs; ++p) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<double> all(offsets[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, comm);
  for (size_t k = 0; k + 2 < all.size(); k += 3) out.per_atom[static_cast<long>(all[k])] = {all[k + 1], all[k + 2]};
  return out;
}

void expect_same(const Snapshot &a, const Snapshot &b, double tolerance)
{
  for (int k = 1; k <= NVALUES; ++k)
    EXPECT_NEAR(a.vector[k], b.vector[k], tolerance * std::fabs(a.vector[k]) + 1e-300) << "entry " << k;
  EXPECT_EQ(a.per_atom, b.per_atom);
}

constexpr int COMPARE_STEPS = 1500;

}    // namespace

TEST(ComputePacking, NewtonOnEqualsOff)
{
  const std::string data = isopack_test::temp_path("random.data");
  Snapshot on, off;
  {
    LammpsSession s;
    write_random_data(s, data, 100, 0.63, 99);
    relax_disordered(s, data, "on", COMPARE_STEPS);
    on = snapshot(s);
  }
  {
    LammpsSession s;
    relax_disordered(s, data, "off", COMPARE_STEPS);
    off = snapshot(s);
  }
  ASSERT_GT(on.vector[NC], 100.0);
  expect_same(on, off, 1e-9);
}

TEST(ComputePacking, OneRankEqualsTwoRanks)
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs != 2) GTEST_SKIP() << "needs 2 ranks";
  const std::string data = isopack_test::temp_path("random.data");
  Snapshot both;
  {
    LammpsSession s;
    write_random_data(s, data, 100, 0.63, 7);
    relax_disordered(s, data, "on", COMPARE_STEPS);
    both = snapshot(s);
  }
  isopack_test::on_rank_zero_alone([&](LammpsSession &s) {
    relax_disordered(s, data, "on", COMPARE_STEPS);
    expect_same(both, snapshot(s), 1e-9);
  });
}

// The pair style records contacts, with the scalar law, only at the steps a compute is due (and
// set-up and the last step); the steps between run its batched loop. Sampled at every step or only
// by thermo, the run must be the same bit for bit, and so must the measurements at its end: with one
// material (the batched loop then takes the coefficients as scalars) and with two (per contact).
void expect_recording_changes_nothing(const std::string &materials, const std::string &types)
{
  const std::string data = isopack_test::temp_path("random.data");
  auto run = [&](const std::string &sampling, std::map<long, std::array<double, 3>> &positions) {
    LammpsSession s;
    write_random_data(s, data, 100, 0.63, 11);
    s.commands(setup("on") + "read_data " + data + types + "\n" + materials +
               "fix 1 all nve/sphere\nfix 2 all viscous 0.05\ntimestep 3e-8\n"
               "compute p all packing\ncompute per all packing\n" + sampling +
               "thermo_style custom step pe c_p[1]\nthermo 100\nrun 300 post no");
    positions = s.gather_vec3("x");
    return snapshot(s);
  };
  std::map<long, std::array<double, 3>> every_step_x, thermo_only_x;
  const Snapshot every_step = run("fix sample all ave/time 1 1 1 c_p[2] c_p[3]\n", every_step_x);
  const Snapshot thermo_only = run("", thermo_only_x);
  EXPECT_EQ(every_step_x, thermo_only_x);
  expect_same(every_step, thermo_only, 0.0);
}

TEST(ComputePacking, RecordingOnlyAtScheduledStepsChangesNothing)
{
  expect_recording_changes_nothing(material(), "");
}

TEST(ComputePacking, RecordingOnlyAtScheduledStepsChangesNothingWithTwoMaterials)
{
  // type 2 softer and more frictional; I J mixed (E*, G*, geometric mu and zeta)
  const std::string two = "pair_style gran/hertz/mindlin\npair_coeff 1 1 " + num(YOUNGS) + " " + num(POISSON) +
      " " + num(FRICTION) + " 0.5\npair_coeff 2 2 " + num(0.5 * YOUNGS) + " 0.25 0.5 0.3\n";
  expect_recording_changes_nothing(two, " extra/atom/types 1\nset atom 1*40 type 2");
}

// The decks name the vector with the variables of lammps-inputs/packing_outputs.lmp: the same names
// and indices as packing_outputs.h, or the expected file is printed (paste it over the old one).
TEST(ComputePacking, OutputNamesFileIsTheComputes)
{
  isopack_test::expect_outputs_file("lammps-inputs/packing_outputs.lmp", "packing_",
                                    isopack_test::output_names(isopack::packing_output::NAMES));
  LammpsSession s;
  build_fcc(s, 1e-3 * DIAMETER);
  s.commands("compute p all packing\ninclude " + isopack_test::source_path("lammps-inputs/packing_outputs.lmp") +
             "\nvariable zstar_named equal c_p[${packing_zstar}]\n");
  run0_with(s);
  EXPECT_NEAR(s.equal("v_zstar_named"), 12.0, 1e-12);
}

TEST(ComputePacking, ErrorsNameTheProblem)
{
  LammpsSession s;
  build_fcc(s, 1e-3 * DIAMETER);
  EXPECT_NE(s.error_of("compute bad all packing threshold -1").find("threshold must be a force >= 0"), std::string::npos);
  EXPECT_NE(s.error_of("compute bad all packing pressure high").find("pressure must be >= 0 or v_name, got high"),
            std::string::npos);
  EXPECT_NE(s.error_of("compute bad all packing cutoff 2").find("unknown keyword cutoff"), std::string::npos);
  EXPECT_NE(s.error_of("compute bad all packing threshold 1 pressure 2").find("not both"), std::string::npos);
  EXPECT_NE(s.error_of("compute bad all packing threshold").find("needs a value"), std::string::npos);
  s.command("compute p all packing pressure v_missing");
  EXPECT_NE(s.error_of("run 0").find("variable missing for keyword pressure does not exist"), std::string::npos);
  s.command("uncompute p");
  // stale records: the compute is asked for a step at which the pair style has not run
  s.command("compute p all packing");
  run0_with(s);
  s.command("reset_timestep 5");
  std::string message;
  try {
    s.lmp->modify->get_compute_by_id("p")->compute_vector();
  } catch (LAMMPS_NS::LAMMPSException &e) {
    message = e.what();
  }
  EXPECT_NE(message.find("last recorded at step 0, not at the current step 5"), std::string::npos) << message;
  EXPECT_NE(message.find("run 0"), std::string::npos);
}

TEST(ComputePacking, RequiresTheProjectPairStyle)
{
  LammpsSession s;
  s.commands(setup() + "region box block 0 1 0 1 0 1\ncreate_box 1 box\ncreate_atoms 1 single 0.5 0.5 0.5\n"
             "pair_style granular\npair_coeff * * hertz/material 70e9 0.5 0.3 tangential linear_nohistory 1.0 0.3 "
             "damping tsuji\ncompute p all packing\nthermo_style custom step c_p[1]\n");
  EXPECT_NE(s.error_of("run 0").find("compute packing requires pair_style gran/hertz/mindlin"), std::string::npos);
}

TEST(ComputePacking, GivenPressureSetsThreshold)
{
  LammpsSession s;
  build_fcc(s, 1e-3 * DIAMETER);
  s.commands("variable P equal 2.5e6\ncompute p all packing pressure v_P\ncompute q all packing pressure 1e5\n"
             "compute r all packing threshold 1e9\nthermo_style custom step c_p[1] c_q[1] c_r[1]\nrun 0 post no");
  EXPECT_NEAR(s.equal("c_p[17]"), 1e-4 * 2.5e6 * DIAMETER * DIAMETER, 1e-18);
  EXPECT_NEAR(s.equal("c_q[17]"), 1e-4 * 1e5 * DIAMETER * DIAMETER, 1e-18);
  // a threshold above every force: no force-carrying contact, every grain a rattler
  EXPECT_EQ(s.equal("c_r[5]"), 0.0);
  EXPECT_EQ(s.equal("c_r[4]"), 1.0);
  EXPECT_EQ(s.equal("c_r[3]"), 0.0);
}
