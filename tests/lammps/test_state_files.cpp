// SPDX-License-Identifier: GPL-2.0-only
// The command state_files inside LAMMPS (doc/state_files.md): a state's manifest and row written whole
// after its files are checked, a torn state found and moved aside, bad input stopping every rank with
// the expected form.
#include "lammps_session.h"

#include <gtest/gtest.h>

#include <mpi.h>

#include <cstdio>
#include <fstream>
#include <sstream>

using isopack_test::LammpsSession;

namespace {

std::string text_of(const std::string &path)
{
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return file ? text.str() : "(missing)";
}

// Rank 0 writes, the others wait: the files of a state are rank 0's.
void write_file(const std::string &path, const std::string &text)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) std::ofstream(path) << text;
  MPI_Barrier(MPI_COMM_WORLD);
}

// A state's three files as record_files.lmp leaves them: a restart, an atom dump, a local dump.
std::string written_state(LammpsSession &session, const std::string &name)
{
  const std::string stem = isopack_test::temp_path(name);
  for (const char *suffix : {".row", ".row.torn", ".check", ".table"}) write_file(stem + suffix, "");
  for (const char *suffix : {".row", ".row.torn", ".check", ".table"}) std::remove((stem + suffix).c_str());
  MPI_Barrier(MPI_COMM_WORLD);
  session.commands("region box block 0 1 0 1 0 1\ncreate_box 1 box\nmass 1 1.0\n"
                   "create_atoms 1 single 0.5 0.5 0.5\ncreate_atoms 1 single 0.25 0.5 0.5\n");
  session.command("write_restart " + stem + ".restart");
  session.command("write_dump all atom " + stem + ".grains");
  session.command("write_dump all custom " + stem + ".contacts id x");
  return stem;
}

}    // namespace

TEST(StateFiles, CommitWritesTheManifestThenTheRowAndTheTable)
{
  LammpsSession session;
  const std::string stem = written_state(session, "commit");
  const std::string table = stem + ".table";
  session.command("variable P equal 2.5");
  session.command("state_files commit " + stem + " \"A\t$(v_P:%.3f)\" append " + table + " \"name\tP\"");
  EXPECT_EQ(text_of(stem + ".row"), "A\t2.500\n");
  EXPECT_EQ(text_of(table), "name\tP\nA\t2.500\n");
  const std::string manifest = text_of(stem + ".check");
  EXPECT_EQ(manifest.rfind("restart ", 0), 0u) << manifest;
  EXPECT_NE(manifest.find("\ngrains "), std::string::npos);
  EXPECT_NE(manifest.find("\ncontacts "), std::string::npos);
  session.command("state_files check " + stem + " complete fields 2");
  EXPECT_EQ(session.equal("v_complete"), 1.0);
  session.command("state_files field " + stem + ".restart P value columns \"name\tP\"");
  session.command("variable same equal ${value}==2.5");
  EXPECT_EQ(session.equal("v_same"), 1.0);
  session.command("state_files verify " + stem + ".restart");
}

TEST(StateFiles, ATornStateIsNotRecordedAndATornRowIsMovedAside)
{
  LammpsSession session;
  const std::string stem = written_state(session, "torn");
  const std::string grains = text_of(stem + ".grains");
  write_file(stem + ".grains", grains.substr(0, grains.size() - 3));
  EXPECT_NE(session.error_of("state_files commit " + stem + " \"A\tB\"")
                .find(stem + ".grains does not end in a newline (torn); the state is not recorded"),
            std::string::npos);
  EXPECT_EQ(text_of(stem + ".row"), "(missing)");
  write_file(stem + ".grains", grains);
  session.command("state_files commit " + stem + " \"A\tB\"");
  session.command("state_files check " + stem + " complete fields 3");    // a row of two fields
  EXPECT_EQ(session.equal("v_complete"), 0.0);
  EXPECT_EQ(text_of(stem + ".row"), "(missing)");
  EXPECT_EQ(text_of(stem + ".row.torn"), "A\tB\n");
}

TEST(StateFiles, BadInputStopsWithTheExpectedForm)
{
  LammpsSession session;
  EXPECT_NE(session.error_of("state_files").find("expected 'state_files commit STEM ROW"), std::string::npos);
  EXPECT_NE(session.error_of("state_files commmit a b").find("got 'commmit' with 2 argument(s)"), std::string::npos);
  EXPECT_NE(session.error_of("state_files check a v fields many").find("fields: expected a count >= 0 (0: any), got "
                                                                      "'many'"),
            std::string::npos);
  EXPECT_NE(session.error_of("state_files check a v files maybe").find("files: expected yes or no, got 'maybe'"),
            std::string::npos);
  EXPECT_NE(session.error_of("state_files verify a.data").find("expected a restart file STEM.restart, got 'a.data'"),
            std::string::npos);
  EXPECT_NE(session.error_of("state_files field a.row x v columns \"a\tb\"").find("'x' is not one of the columns"),
            std::string::npos);
  EXPECT_NE(session.error_of("state_files verify " + isopack_test::temp_path("absent") + ".restart")
                .find("cannot be read"),
            std::string::npos);
}
