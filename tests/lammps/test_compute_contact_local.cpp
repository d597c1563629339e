// SPDX-License-Identifier: GPL-2.0-only
// compute contact/local: one row per contact, each contact once over all ranks, columns as in
// doc/data-formats.md, values checked against contacts whose forces are known exactly.
#include "contact_rows.h"
#include "glass.h"
#include "lammps_session.h"
#include "outputs_file.h"

#include "comm.h"
#include "compute.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

using isopack_test::LammpsSession;
using namespace isopack_test;    // contact_rows and its columns

namespace {

using namespace glass;

// Three isolated pairs along x (one across the periodic boundary); the first bead of pair k moves
// along y at speed[k] and nothing integrates, so after `run 1` T = -K_T v_t dt, capped at mu N.
struct Pairs {
  double overlap[3] = {1e-3 * DIAMETER, 2e-3 * DIAMETER, 4e-3 * DIAMETER};
  double speed[3] = {0.5, 1.0, 20.0};
  double dt = 1e-7, box = 12.0 * DIAMETER;

  void build(LammpsSession &s, const std::string &newton) const
  {
    s.commands(setup(newton) + "region box block 0 " + num(box) + " 0 " + num(box) + " 0 " + num(box) +
               " units box\ncreate_box 1 box\n");
    for (int k = 0; k < 3; ++k) {
      const double xi = k == 0 ? 0.4 * DIAMETER : 3.0 * DIAMETER;
      double xj = xi - (DIAMETER - overlap[k]);
      if (xj < 0) xj += box;
      const double y = (1.5 + 4.0 * k) * DIAMETER, z = (2.0 + 3.0 * k) * DIAMETER;
      s.command("create_atoms 1 single " + num(xi) + " " + num(y) + " " + num(z) + " units box");
      s.command("create_atoms 1 single " + num(xj) + " " + num(y) + " " + num(z) + " units box");
    }
    s.commands("set type 1 diameter " + num(DIAMETER) + "\nset type 1 density " + num(DENSITY) + "\n" + material() +
               "timestep " + num(dt) + "\n");
    for (int k = 0; k < 3; ++k) s.command("set atom " + num(2 * k + 1) + " vy " + num(speed[k]));
  }
  double normal_force(int k) const
  {
    return (4.0 / 3.0) * E_STAR * std::sqrt(DIAMETER / 4.0) * std::pow(overlap[k], 1.5);
  }
  double tangential(int k) const
  {
    return std::min(8.0 * G_STAR * std::sqrt(DIAMETER / 4.0 * overlap[k]) * speed[k] * dt,
                    FRICTION * normal_force(k));
  }
};

void check_pairs(const std::string &newton)
{
  LammpsSession s;
  Pairs pairs;
  pairs.build(s, newton);
  s.commands("compute cl all contact/local\nrun 1 post no");
  const auto rows = contact_rows(s, "cl");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto &row : rows) {
    const int first = static_cast<int>(std::min(row[ID1], row[ID2]));
    ASSERT_EQ(first % 2, 1);
    ASSERT_EQ(std::max(row[ID1], row[ID2]), first + 1.0);
    const int k = (first - 1) / 2;
    // id1 moving (odd ID): n = +x from id2 to id1 and T = -K_T u dt y; swapped, both flip
    const double sign = static_cast<int>(row[ID1]) == first ? 1.0 : -1.0;
    EXPECT_NEAR(row[N] / pairs.normal_force(k), 1.0, 1e-9) << "pair " << k;
    EXPECT_NEAR(row[NV], 0.0, 1e-12 * pairs.normal_force(k));
    EXPECT_NEAR(row[TX], 0.0, 1e-12);
    EXPECT_NEAR(row[TY] / (-sign * pairs.tangential(k)), 1.0, 1e-6) << "pair " << k;
    EXPECT_NEAR(row[TZ], 0.0, 1e-12);
    EXPECT_NEAR(row[RATIO] / (pairs.tangential(k) / pairs.normal_force(k)), 1.0, 1e-6);
    EXPECT_NEAR(row[H] / pairs.overlap[k], 1.0, 1e-9);
    EXPECT_NEAR(row[NX], sign, 1e-12);
    EXPECT_NEAR(row[NY], 0.0, 1e-12);
    EXPECT_NEAR(row[NZ], 0.0, 1e-12);
    EXPECT_EQ(row[SLIDING], k == 2 ? 1.0 : 0.0) << "pair " << k;
  }
}

void build_fcc(LammpsSession &s, const std::string &newton)
{
  const double lattice = std::sqrt(2.0) * (DIAMETER - 1e-3 * DIAMETER);
  s.commands(setup(newton) + "lattice fcc " + num(lattice) + "\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\n" +
             "create_atoms 1 box\nset type 1 diameter " + num(DIAMETER) + "\nset type 1 density " + num(DENSITY) +
             "\n" + material());
}

}    // namespace

TEST(ComputeContactLocal, KnownContactsNewtonOn) { check_pairs("on"); }

TEST(ComputeContactLocal, KnownContactsNewtonOff) { check_pairs("off"); }

TEST(ComputeContactLocal, EachFccContactOnce)
{
  for (const std::string newton : {"on", "off"}) {
    LammpsSession s;
    build_fcc(s, newton);
    s.commands("compute cl all contact/local\nrun 0 post no");
    const auto rows = contact_rows(s, "cl");
    std::set<std::pair<long, long>> seen;
    for (const auto &row : rows) {
      const long a = static_cast<long>(row[ID1]), b = static_cast<long>(row[ID2]);
      seen.insert({std::min(a, b), std::max(a, b)});
    }
    EXPECT_EQ(rows.size(), 648u) << "newton " << newton;
    EXPECT_EQ(seen.size(), 648u) << "newton " << newton;
  }
}

TEST(ComputeContactLocal, DumpLocalWritesEveryContact)
{
  LammpsSession s;
  build_fcc(s, "on");
  const std::string path = isopack_test::temp_path("contacts.dump");
  s.commands("compute cl all contact/local\n"
             "dump d all local 1 " + path + " c_cl[1] c_cl[2] c_cl[3] c_cl[4] c_cl[5] c_cl[6] c_cl[7] c_cl[8] "
             "c_cl[9] c_cl[10] c_cl[11] c_cl[12] c_cl[13]\n"
             "dump_modify d colname 1 batom1 colname 2 batom2 colname 3 N colname 4 Nv colname 5 Tx colname 6 Ty "
             "colname 7 Tz colname 8 ratio colname 9 h colname 10 nx colname 11 ny colname 12 nz colname 13 sliding\n"
             "run 0 post no\nundump d");
  if (s.lmp->comm->me != 0) return;
  std::ifstream file(path);
  std::string line, header;
  int entries = 0;
  bool in_entries = false;
  while (std::getline(file, line)) {
    if (line.rfind("ITEM: ENTRIES", 0) == 0) {
      header = line;
      in_entries = true;
    } else if (in_entries) {
      ++entries;
    }
  }
  EXPECT_EQ(header, "ITEM: ENTRIES batom1 batom2 N Nv Tx Ty Tz ratio h nx ny nz sliding");
  EXPECT_EQ(entries, 648);
}

TEST(ComputeContactLocal, Errors)
{
  LammpsSession s;
  EXPECT_NE(s.error_of("compute cl all contact/local extra").find("takes no arguments"), std::string::npos);
  build_fcc(s, "on");
  s.command("compute cl all contact/local");
  s.command("run 0 post no");
  s.command("reset_timestep 3");
  std::string message;
  try {
    s.lmp->modify->get_compute_by_id("cl")->compute_local();
  } catch (LAMMPS_NS::LAMMPSException &e) {
    message = e.what();
  }
  EXPECT_NE(message.find("last recorded at step 0, not at the current step 3"), std::string::npos) << message;
}

// The decks name the columns with the variables of lammps-inputs/contact_outputs.lmp (record_files.lmp's
// contact dumps): the same names and indices as contact_outputs.h, or the expected file is printed.
TEST(ComputeContactLocal, OutputNamesFileIsTheComputes)
{
  expect_outputs_file("lammps-inputs/contact_outputs.lmp", "contact_", output_names(column::NAMES));
}
