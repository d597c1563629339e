// SPDX-License-Identifier: GPL-2.0-only
// compute contact/fabric inside LAMMPS: on a jammed two-type packing the vector is the tensor summed here from
// compute contact/local's rows (with compute packing's threshold and contact count), trace 1 per class,
// 1 rank = 2 ranks; crystals squeezed by change_box give the analytic fabric; the names file of the
// vector; errors that name the problem.
#include "contact_rows.h"
#include "glass.h"
#include "lammps_session.h"
#include "outputs_file.h"
#include "packing_data.h"

#include "fabric_outputs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace isopack_test;
using namespace isopack::fabric_output;

namespace {

using namespace glass;

// the 1-based vector of compute `id`, entry 0 unused
std::vector<double> fabric_vector(LammpsSession &s, const std::string &id = "f")
{
  std::vector<double> v(COUNT + 1, 0.0);
  for (int k = 1; k <= COUNT; ++k) v[k] = s.equal("c_" + id + "[" + std::to_string(k) + "]");
  return v;
}

// The reference packing (doc: DEVELOPERS.md, "Frozen reference data"): glass and steel, jammed at
// 1 MPa, with velocities; the materials of its deck. Rank-independent atoms and IDs.
void two_type_packing(LammpsSession &s, const std::string &computes, const std::string &newton = "on")
{
  s.commands(packing_setup(source_path("tests/lammps/reference/two_type_packing.data"), newton) +
             "pair_style gran/hertz/mindlin\npair_coeff 1 1 70e9 0.3 0.3 0.5\npair_coeff 2 2 200e9 0.29 0.4 0.5\n" +
             computes + "thermo_style custom step pe\nrun 0 post no\n");
}

// The fabric of the rows, summed here: a contact counts when N > threshold; strong when N > <N>.
std::vector<double> fabric_of_rows(const std::vector<ContactRow> &rows, double threshold)
{
  double count = 0.0, force = 0.0;
  for (const auto &row : rows)
    if (row[N] > threshold) {
      count += 1.0;
      force += row[N];
    }
  const double mean = force / count;
  std::vector<double> v(COUNT + 1, 0.0);
  double in_class[3] = {0.0, 0.0, 0.0};
  for (const auto &row : rows) {
    if (!(row[N] > threshold)) continue;
    const double n[3] = {row[NX], row[NY], row[NZ]};
    const double dyad[6] = {n[0] * n[0], n[1] * n[1], n[2] * n[2], n[1] * n[2], n[0] * n[2], n[0] * n[1]};
    for (int block : {0, row[N] > mean ? 1 : 2}) {
      in_class[block] += 1.0;
      for (int k = 0; k < 6; ++k) v[XX + BLOCK * block + k] += dyad[k];
    }
  }
  for (int block = 0; block < 3; ++block) {
    double *f = &v[XX + BLOCK * block];
    for (int k = 0; k < 6; ++k) f[k] /= in_class[block];
    const double third = (f[0] + f[1] + f[2]) / 3.0;
    const double deviator_sq = (f[0] - third) * (f[0] - third) + (f[1] - third) * (f[1] - third) +
        (f[2] - third) * (f[2] - third) + 2.0 * (f[3] * f[3] + f[4] * f[4] + f[5] * f[5]);
    f[6] = std::sqrt(1.5 * deviator_sq);
  }
  v[CONTACTS] = in_class[0];
  v[STRONG_CONTACTS] = in_class[1];
  return v;
}

void expect_same(const std::vector<double> &a, const std::vector<double> &b, double tolerance)
{
  for (int k = 1; k <= COUNT; ++k) EXPECT_NEAR(a[k], b[k], tolerance) << NAMES[k - 1].name;
}

const char PACKING_COMPUTES[] = "compute f all contact/fabric\ncompute p all packing\ncompute cl all contact/local\n";

}    // namespace

// With newton off at 2 ranks, a contact across the ranks is computed on both: counted once.
class JammedPacking : public ::testing::TestWithParam<std::string> {};

TEST_P(JammedPacking, IsTheSumOverTheContactRows)
{
  LammpsSession s;
  two_type_packing(s, PACKING_COMPUTES, GetParam());
  const auto v = fabric_vector(s);
  const double threshold = s.equal("c_p[17]");
  const auto rows = contact_rows(s, "cl");
  ASSERT_GT(threshold, 0.0);
  EXPECT_EQ(v[CONTACTS], s.equal("c_p[5]")) << "compute packing's N_c";
  EXPECT_GT(v[CONTACTS], 100.0);
  EXPECT_GT(v[STRONG_CONTACTS], 0.2 * v[CONTACTS]);
  EXPECT_LT(v[STRONG_CONTACTS], 0.8 * v[CONTACTS]);
  expect_same(v, fabric_of_rows(rows, threshold), 1e-13);
  for (int block = 0; block < 3; ++block)
    EXPECT_NEAR(v[XX + BLOCK * block] + v[YY + BLOCK * block] + v[ZZ + BLOCK * block], 1.0, 1e-14) << block;
  // a jammed isotropic packing of 60 grains: a few % of anisotropy, off-diagonals small
  EXPECT_GT(v[ANISOTROPY], 0.0);
  EXPECT_LT(v[ANISOTROPY], 0.3);
}

INSTANTIATE_TEST_SUITE_P(ComputeContactFabric, JammedPacking, ::testing::Values("on", "off"),
                         [](const auto &info) { return "Newton" + info.param; });

// A group: contacts whose two grains are in it, as for compute packing.
TEST(ComputeContactFabric, GroupCountsTheContactsOfItsGrains)
{
  LammpsSession s;
  two_type_packing(s, "group glass type 1\ncompute f glass contact/fabric\ncompute p glass packing\n"
                      "compute cl glass contact/local\n");
  const auto v = fabric_vector(s);
  EXPECT_EQ(v[CONTACTS], s.equal("c_p[5]"));
  EXPECT_GT(v[CONTACTS], 10.0);
  expect_same(v, fabric_of_rows(contact_rows(s, "cl"), s.equal("c_p[17]")), 1e-13);
}

TEST(ComputeContactFabric, OneRankEqualsTwoRanks)
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  if (nprocs != 2) GTEST_SKIP() << "needs 2 ranks";
  std::vector<double> both;
  {
    LammpsSession s;
    two_type_packing(s, PACKING_COMPUTES);
    both = fabric_vector(s);
  }
  on_rank_zero_alone([&](LammpsSession &s) {
    two_type_packing(s, PACKING_COMPUTES);
    expect_same(fabric_vector(s), both, 1e-14);
  });
}

namespace {

// A simple cubic crystal of 4^3 grains, spacing 1.001 a, then squeezed by change_box: spacing
// (1 - 1e-3) a along x and (1 - 4e-3) a along z (overlaps 1e-3 a and 4e-3 a), none along y.
constexpr double SPACING = 1.001 * DIAMETER, OVERLAP_X = 1e-3 * DIAMETER, OVERLAP_Z = 4e-3 * DIAMETER;

void squeezed_simple_cubic(LammpsSession &s, const std::string &computes)
{
  s.commands("units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\nlattice sc " + num(SPACING) +
             "\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 box\nset type 1 diameter " +
             num(DIAMETER) + "\nset type 1 density " + num(DENSITY) + "\n" + material() + "change_box all x scale " +
             num((DIAMETER - OVERLAP_X) / SPACING) + " z scale " + num((DIAMETER - OVERLAP_Z) / SPACING) +
             " remap\n" + computes + "thermo_style custom step pe\nrun 0 post no\n");
}

}    // namespace

TEST(ComputeContactFabric, SqueezedSimpleCubicCrystalIsStrongAlongZWeakAlongX)
{
  LammpsSession s;
  squeezed_simple_cubic(s, "compute f all contact/fabric\n");
  const auto v = fabric_vector(s);
  // one contact along x and one along z per grain; N_z = 8 N_x > <N>
  EXPECT_EQ(v[CONTACTS], 128.0);
  EXPECT_EQ(v[STRONG_CONTACTS], 64.0);
  const std::vector<std::pair<Index, double>> expected = {
      {XX, 0.5}, {YY, 0.0}, {ZZ, 0.5}, {ANISOTROPY, 0.5},    // diag(1/2, 0, 1/2): deviator (1/6, -1/3, 1/6)
      {STRONG_ZZ, 1.0}, {STRONG_XX, 0.0}, {STRONG_ANISOTROPY, 1.0},
      {WEAK_XX, 1.0}, {WEAK_ZZ, 0.0}, {WEAK_ANISOTROPY, 1.0}};
  for (const auto &[index, value] : expected) EXPECT_NEAR(v[index], value, 1e-14) << NAMES[index - 1].name;
  for (int block = 0; block < 3; ++block)
    for (int k : {YZ, XZ, XY}) EXPECT_NEAR(v[k + BLOCK * block], 0.0, 1e-14) << NAMES[k + BLOCK * block - 1].name;
}

// Only the contacts along z carry force above the threshold between N_x and N_z: zz = 1, a = 1;
// the threshold given as a force or through the pressure keyword, and the same for compute packing.
TEST(ComputeContactFabric, ThresholdKeywordsAreComputePackings)
{
  double threshold = 0.0;
  {
    LammpsSession s;
    squeezed_simple_cubic(s, "compute cl all contact/local\n");
    double weakest = INFINITY, strongest = 0.0;
    for (const auto &row : contact_rows(s, "cl")) {
      weakest = std::min(weakest, row[N]);
      strongest = std::max(strongest, row[N]);
    }
    ASSERT_GT(strongest, 4.0 * weakest) << "N_z = 8 N_x";
    threshold = std::sqrt(weakest * strongest);
  }
  const double pressure = threshold / (1e-4 * DIAMETER * DIAMETER);
  LammpsSession s;
  squeezed_simple_cubic(s, "compute f all contact/fabric threshold " + num(threshold) + "\ncompute g all contact/fabric pressure " +
                               num(pressure) + "\ncompute p all packing pressure " + num(pressure) + "\n");
  for (const std::string id : {"f", "g"}) {
    const auto v = fabric_vector(s, id);
    EXPECT_EQ(v[CONTACTS], 64.0) << id;
    EXPECT_EQ(v[CONTACTS], s.equal("c_p[5]")) << id;
    EXPECT_NEAR(v[ZZ], 1.0, 1e-15) << id;
    EXPECT_NEAR(v[ANISOTROPY], 1.0, 1e-15) << id;
  }
  EXPECT_NEAR(s.equal("c_p[17]") / threshold, 1.0, 1e-12);
}

// FCC with nearest neighbours at 1.0001 a, the box squeezed along z by s: the 8 neighbours out of the
// xy plane overlap, along (+-1, 0, +-s) and (0, +-1, +-s); the 4 in the plane do not touch.
TEST(ComputeContactFabric, UniaxiallySqueezedFccCrystal)
{
  const double neighbour = 1.0001 * DIAMETER, overlap = 1e-3 * DIAMETER;
  // |(1, 0, s)| neighbour / sqrt(2) = a - h
  const double ratio = (DIAMETER - overlap) / neighbour, s_sq = 2.0 * ratio * ratio - 1.0;
  LammpsSession s;
  s.commands("units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\nlattice fcc " +
             num(std::sqrt(2.0) * neighbour) + "\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\n"
             "create_atoms 1 box\nset type 1 diameter " + num(DIAMETER) + "\nset type 1 density " + num(DENSITY) +
             "\n" + material() + "change_box all z scale " + num(std::sqrt(s_sq)) +
             " remap\ncompute f all contact/fabric\nthermo_style custom step pe\nrun 0 post no\n");
  const auto v = fabric_vector(s);
  EXPECT_EQ(v[CONTACTS], 108.0 * 8.0 / 2.0);
  const double in_plane = 0.5 / (1.0 + s_sq), along_z = s_sq / (1.0 + s_sq);
  EXPECT_NEAR(v[XX], in_plane, 1e-12);
  EXPECT_NEAR(v[YY], in_plane, 1e-12);
  EXPECT_NEAR(v[ZZ], along_z, 1e-12);
  for (int k : {YZ, XZ, XY}) EXPECT_NEAR(v[k], 0.0, 1e-12) << NAMES[k - 1].name;
  EXPECT_NEAR(v[ANISOTROPY], std::fabs(along_z - in_plane), 1e-12);
  EXPECT_GT(v[ANISOTROPY], 0.24) << "about 1/4 for s near 1";
}

// The decks name the vector with the variables of lammps-inputs/fabric_outputs.lmp: the same names
// and indices as fabric_outputs.h, or the expected file is printed (paste it over the old one).
TEST(ComputeContactFabric, OutputNamesFileIsTheComputes)
{
  expect_outputs_file("lammps-inputs/fabric_outputs.lmp", "fabric_", output_names(NAMES));
  LammpsSession s;
  squeezed_simple_cubic(s, "compute f all contact/fabric\ninclude " + source_path("lammps-inputs/fabric_outputs.lmp") +
                               "\nvariable strong_zz equal c_f[${fabric_strong_zz}]\n");
  EXPECT_EQ(s.equal("v_strong_zz"), 1.0);
}

TEST(ComputeContactFabric, ErrorsNameTheProblem)
{
  LammpsSession s;
  squeezed_simple_cubic(s, "");
  const std::string usage = "usage: compute ID group contact/fabric [threshold F] [pressure P|v_name]";
  auto expect_error = [&](const std::string &line, const std::string &part) {
    const std::string message = s.error_of(line);
    EXPECT_NE(message.find(part), std::string::npos) << line << ": " << message;
  };
  expect_error("compute bad all contact/fabric cutoff 2", "compute contact/fabric: unknown keyword cutoff; " + usage);
  expect_error("compute bad all contact/fabric threshold -1", "compute contact/fabric: threshold must be a force >= 0, got -1");
  expect_error("compute bad all contact/fabric threshold big", "compute contact/fabric: threshold must be a force >= 0, got big");
  expect_error("compute bad all contact/fabric pressure -2", "compute contact/fabric: pressure must be >= 0 or v_name, got -2");
  expect_error("compute bad all contact/fabric threshold 1 pressure 2", "give either threshold or pressure, not both");
  expect_error("compute bad all contact/fabric threshold", "compute contact/fabric: keyword threshold needs a value; " + usage);
  s.commands("compute p all contact/fabric pressure v_missing\nthermo_style custom step c_p[1]\n");
  expect_error("run 0", "compute contact/fabric: variable missing for keyword pressure does not exist");
}

TEST(ComputeContactFabric, RequiresTheProjectPairStyle)
{
  LammpsSession s;
  s.commands("units si\natom_style sphere\ncomm_modify vel yes\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n"
             "create_atoms 1 single 0.5 0.5 0.5\npair_style granular\npair_coeff * * hertz/material 70e9 0.5 0.3 "
             "tangential linear_nohistory 1.0 0.3 damping tsuji\ncompute f all contact/fabric\n"
             "thermo_style custom step c_f[1]\n");
  EXPECT_NE(s.error_of("run 0").find("compute contact/fabric requires pair_style gran/hertz/mindlin"), std::string::npos);
}
