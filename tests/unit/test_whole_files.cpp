// SPDX-License-Identifier: GPL-2.0-only
// whole_files.h: the checksum, the checks that a dump, a restart and a row are whole, the checked
// atomic write and append, a state's manifest (doc/state_files.md). No LAMMPS.
#include "whole_files.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {

class WholeFiles : public ::testing::Test {
 protected:
  void SetUp() override
  {
    char pattern[] = "/tmp/isopack-whole-XXXXXX";
    directory = mkdtemp(pattern);
  }
  void TearDown() override { std::system(("rm -rf " + directory).c_str()); }
  std::string path(const std::string &name) const { return directory + "/" + name; }
  void write(const std::string &name, const std::string &text) const { std::ofstream(path(name)) << text; }
  std::string directory;
};

const char *const DUMP = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                         "ITEM: ATOMS id x\n1 0.25\n2 0.75\n";

}    // namespace

TEST(WholeFilesCrc, IsZlibsCheckValue)
{
  // the CRC-32 check value of the standard (also zlib.crc32(b"123456789"))
  const std::string text = "123456789";
  EXPECT_EQ(isopack::crc32_update(0, reinterpret_cast<const unsigned char *>(text.data()), text.size()), 0xCBF43926u);
  // in pieces as at once
  const uint32_t first = isopack::crc32_update(0, reinterpret_cast<const unsigned char *>(text.data()), 4);
  EXPECT_EQ(isopack::crc32_update(first, reinterpret_cast<const unsigned char *>(text.data()) + 4, 5), 0xCBF43926u);
}

TEST_F(WholeFiles, DumpWholeOrTornIsTold)
{
  write("whole", DUMP);
  EXPECT_EQ(isopack::dump_problem(path("whole")), "");
  const std::string text = DUMP;
  write("cut", text.substr(0, text.size() - 1));
  EXPECT_EQ(isopack::dump_problem(path("cut")), "does not end in a newline (torn)");
  write("short", text.substr(0, text.size() - 7));
  EXPECT_EQ(isopack::dump_problem(path("short")), "holds 1 rows, its header announces 2 (torn)");
  write("ragged", text.substr(0, text.size() - 6) + "\n");
  EXPECT_EQ(isopack::dump_problem(path("ragged")), "line 11 has 1 fields, expected 2 (torn)");
  write("empty", "");
  EXPECT_EQ(isopack::dump_problem(path("empty")), "is empty");
  EXPECT_NE(isopack::dump_problem(path("absent")).find("cannot be read"), std::string::npos);
}

TEST_F(WholeFiles, RestartMagicAndRowShape)
{
  write("state.restart", std::string(isopack::restart_magic()) + "rest");
  write("other.restart", "garbage");
  EXPECT_EQ(isopack::restart_problem(path("state.restart")), "");
  EXPECT_EQ(isopack::restart_problem(path("other.restart")), "is not a LAMMPS restart file (torn)");
  write("row", "a\tb\tc\n");
  EXPECT_EQ(isopack::row_problem(path("row"), 3), "");
  EXPECT_EQ(isopack::row_problem(path("row"), 0), "");
  EXPECT_EQ(isopack::row_problem(path("row"), 4), path("row") + " has 3 fields, expected 4 (torn)");
  write("torn", "a\tb");
  EXPECT_EQ(isopack::row_problem(path("torn"), 0), path("torn") + " does not end in a newline (torn)");
  write("two", "a\nb\n");
  EXPECT_EQ(isopack::row_problem(path("two"), 0), path("two") + " holds more than one line");
}

TEST_F(WholeFiles, WriteWholeReplacesAndLeavesNothingAside)
{
  write("file", "old\n");
  EXPECT_EQ(isopack::write_whole(path("file"), "new\n"), "");
  std::string text;
  ASSERT_TRUE(isopack::read_text(path("file"), text));
  EXPECT_EQ(text, "new\n");
  EXPECT_FALSE(std::ifstream(path("file.tmp")).good());
  const std::string problem = isopack::write_whole(path("missing-folder/file"), "x");
  EXPECT_EQ(problem, "cannot open " + path("missing-folder/file.tmp") + ": No such file or directory");
}

TEST_F(WholeFiles, AppendWholeAppends)
{
  EXPECT_EQ(isopack::append_whole(path("table"), "h\n"), "");
  EXPECT_EQ(isopack::append_whole(path("table"), "r\n"), "");
  std::string text;
  ASSERT_TRUE(isopack::read_text(path("table"), text));
  EXPECT_EQ(text, "h\nr\n");
}

TEST_F(WholeFiles, ManifestCatchesAFlippedByteAndAllowsADeletedDump)
{
  const std::string stem = path("A-1-00-assemble");
  write("A-1-00-assemble.restart", std::string(isopack::restart_magic()) + std::string(5000, 'x'));
  write("A-1-00-assemble.grains", DUMP);
  write("A-1-00-assemble.contacts", DUMP);
  EXPECT_EQ(isopack::state_problem(stem), "");    // no manifest: wholeness only
  ASSERT_EQ(isopack::write_whole(stem + ".check", isopack::manifest_text(stem)), "");
  EXPECT_EQ(isopack::state_problem(stem), "");
  std::remove((stem + ".contacts").c_str());
  EXPECT_EQ(isopack::state_problem(stem), "");    // a dump deleted to save space
  write("A-1-00-assemble.restart", std::string(isopack::restart_magic()) + std::string(4999, 'x') + "y");
  EXPECT_EQ(isopack::state_problem(stem),
            stem + ".restart differs from its size and checksum in " + stem + ".check (corrupt)");
  std::remove((stem + ".restart").c_str());
  EXPECT_NE(isopack::state_problem(stem).find(stem + ".restart cannot be read"), std::string::npos);
}
