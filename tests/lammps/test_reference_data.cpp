// SPDX-License-Identifier: GPL-2.0-only
// Frozen reference data (issue 15), in the shape of LAMMPS's force-style tests: a small two-type
// frictional packing (tests/lammps/reference/two_type_packing.data) run for some tens of steps,
// its pair energy, pair stress, per-atom forces and torques at the start and the end of the run
// (and the outputs of fix press/quasistatic when it drives the cell) compared against the YAML
// files of tests/lammps/reference/. ISOPACK_REGENERATE_REFERENCE=1 rewrites them instead
// (DEVELOPERS.md, "Frozen reference data").
#include "lammps_session.h"
#include "packing_data.h"
#include "reference_file.h"

#include "press_quasistatic_outputs.h"

#include <cstdlib>
#include <gtest/gtest.h>
#include <string>

using namespace isopack_test;

namespace {

// Every number agrees to 1e-10 of itself, or of 1e-3 of its quantity's largest magnitude for
// components nearly zero by cancellation (1e-13 of the scale). What legitimately changes the
// numbers is the order of summation: of a grain's contact forces (the neighbour-list order, other
// at 2 ranks and possibly in another LAMMPS version), of the energy and stress over ranks. That is
// 1e-16 per operation, amplified by the 50 steps of a jammed packing: measured between 1 and 2 ranks,
// at most 9e-14 in these units (the "[ measured ]" line). 1e-10 leaves three orders of magnitude
// above that, and a change of the law is far outside: mu of glass changed by 1e-6 of itself moves
// forces by some 1e-7 and torques by up to 1e-4 in these units (tried once).
constexpr Tolerance TOLERANCE{1e-10, 1e-3};
constexpr int STEPS = 50;
constexpr double LEAST_FRICTION = 0.3;    // glass; steel 0.4, glass-steel their geometric mean

const char REGENERATE[] = "ISOPACK_REGENERATE_REFERENCE";

std::string reference_path(const std::string &file)
{
  return source_path("tests/lammps/reference/" + file);
}

// Glass (type 1, 1 mm) and steel (type 2, 1.4 mm), damped at half of critical; unlike pairs mix.
std::string deck(const std::string &cell_fix)
{
  return packing_setup(reference_path("two_type_packing.data")) +
         "pair_style gran/hertz/mindlin\n"
         "pair_coeff 1 1 70e9 0.3 0.3 0.5\n"
         "pair_coeff 2 2 200e9 0.29 0.4 0.5\n"
         "timestep 5e-8\n"
         "fix integrate all nve/sphere\n" + cell_fix +
         "compute pair_energy all pair gran/hertz/mindlin\n"
         "compute pair_stress all pressure NULL pair\n"
         "compute contacts all contact/local\n"
         "compute sliding all reduce sum c_contacts[13] inputs local\n"
         "compute sliding_fraction all reduce ave c_contacts[13] inputs local\n"
         "compute least_ratio all reduce min c_contacts[8] inputs local\n";
}

void add(ReferenceData &data, const std::string &name, std::vector<double> values)
{
  data.quantities.push_back({name, std::move(values), {}});
}

// The quantities of one stage ("init" after `run 0`, "run" after the run), as the harness's.
void record(LammpsSession &s, const std::string &stage, bool with_cell, ReferenceData &data)
{
  add(data, stage + "_energy", {s.equal("c_pair_energy")});
  std::vector<double> stress;
  for (int k = 1; k <= 6; ++k) stress.push_back(s.equal("c_pair_stress[" + std::to_string(k) + "]"));
  add(data, stage + "_stress", stress);    // xx yy zz xy xz yz
  data.quantities.push_back({stage + "_forces", {}, s.gather_vec3("f")});
  data.quantities.push_back({stage + "_torques", {}, s.gather_vec3("torque")});
  if (!with_cell) return;
  add(data, stage + "_box", {s.equal("lx"), s.equal("ly"), s.equal("lz")});
  add(data, stage + "_cell_equilibrium", {s.equal("f_cell")});
  for (const auto &output : isopack::press_output::NAMES)
    add(data, stage + "_cell_" + output.name, {s.equal("f_cell[" + std::to_string(output.index) + "]")});
}

int world_size()
{
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  return nprocs;
}

bool on_rank_zero()
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}

// The tangential history must matter: at the end some contacts slide and some stick.
void expect_sliding_and_sticking(LammpsSession &s)
{
  const double sliding = s.equal("c_sliding"), fraction = s.equal("c_sliding_fraction");
  const double least_ratio = s.equal("c_least_ratio");
  if (on_rank_zero())
    std::printf("[ measured ] after %d steps: %.0f of %.0f contacts sliding, least |T|/N %.3g\n", STEPS, sliding,
                fraction > 0 ? sliding / fraction : 0.0, least_ratio);
  EXPECT_GT(sliding, 0.0) << "no contact reaches the Coulomb limit";
  EXPECT_LT(least_ratio, 0.99 * LEAST_FRICTION) << "no contact sticks";
}

ReferenceData measure(LammpsSession &s, const std::string &cell_fix)
{
  ReferenceData data{s.lmp->version, {}};
  s.commands(deck(cell_fix));
  s.command("run 0 post no");
  record(s, "init", !cell_fix.empty(), data);
  s.command("run " + std::to_string(STEPS) + " post no");
  record(s, "run", !cell_fix.empty(), data);
  expect_sliding_and_sticking(s);
  return data;
}

bool regenerating()
{
  const char *flag = std::getenv(REGENERATE);
  return flag && *flag && std::string(flag) != "0";
}

std::string file_comment(const std::string &what)
{
  return "Frozen reference data of tests/lammps/test_reference_data.cpp: " + what + ",\n"
         "two_type_packing.data, " + std::to_string(STEPS) + " steps; init = after `run 0`, run = after the run.\n"
         "Regenerate only when the contact law or the cell law is meant to change, and review the diff:\n"
         "  " + REGENERATE + "=1 ./isopack_lammps_tests --gtest_filter='ReferenceData.*' (1 rank)\n"
         "stress: the pair virial (compute pressure NULL pair), xx yy zz xy xz yz; per-atom rows: ID x y z.";
}

std::string joined(const std::vector<std::string> &lines)
{
  std::string text;
  for (const auto &line : lines) text += "\n  " + line;
  return text;
}

void check_against_reference(const std::string &file, const std::string &what, const std::string &cell_fix)
{
  const std::string path = reference_path(file);
  if (regenerating() && world_size() > 1) GTEST_SKIP() << REGENERATE << " writes the reference at 1 rank only";
  LammpsSession s;
  const ReferenceData measured = measure(s, cell_fix);
  if (regenerating()) {
    write_reference(path, measured, file_comment(what));
    std::printf("[ rewrote  ] %s: review the diff before committing it\n", path.c_str());
    return;
  }
  const ReferenceData reference = read_reference(path);
  const Comparison comparison = compare(reference, measured, TOLERANCE);
  if (on_rank_zero())
    std::printf("[ measured ] %s at %d rank(s): largest difference %.3g relative, at %s\n", file.c_str(),
                world_size(), comparison.worst, comparison.worst_at.c_str());
  EXPECT_TRUE(comparison.failures.empty())
      << file << " (made with LAMMPS " << reference.lammps_version << ", this is " << measured.lammps_version
      << "): out of tolerance (relative " << TOLERANCE.relative << ", floor " << TOLERANCE.floor
      << " of each quantity's largest magnitude):" << joined(comparison.failures)
      << "\nif the law was meant to change: " << REGENERATE << "=1 (DEVELOPERS.md, \"Frozen reference data\")";
}

}    // namespace

TEST(ReferenceData, FixedCellUnderNveSphere)
{
  check_against_reference("two_type_nve.yaml", "fixed cell, fix nve/sphere", "");
}

TEST(ReferenceData, CellDrivenByPressQuasistatic)
{
  check_against_reference("two_type_press.yaml", "fix nve/sphere and fix press/quasistatic iso 1.5e6",
                          "fix cell all press/quasistatic iso 1.5e6 imax 0.1\n");
}
