// SPDX-License-Identifier: GPL-2.0-only
// whole_files.h: the checksum, the checks that a dump, a restart and a row are whole, the checked
// atomic write and append, a state's manifest (doc/state_files.md). No LAMMPS.
#include "whole_files.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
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
  void write(const std::string &name, const std::string &text) const
  {
    std::ofstream(path(name), std::ios::binary) << text;
  }
  std::string directory;
};

// A restart file as write_restart.cpp lays it out: the magic string with its NUL, the endian flag, the
// format revision, the header records VERSION, four sizes, UNITS and NTIMESTEP, the rest, the magic
// string again.
std::string fake_restart(long long step, const std::string &rest = "rest")
{
  const std::string magic(isopack::restart_magic(), std::strlen(isopack::restart_magic()) + 1);
  std::string text = magic;
  auto put_int = [&](int value) { text.append(reinterpret_cast<const char *>(&value), sizeof value); };
  auto put_string = [&](int flag, const std::string &value) {
    put_int(flag);
    put_int(static_cast<int>(value.size()) + 1);
    text.append(value.c_str(), value.size() + 1);
  };
  put_int(1);
  put_int(3);
  put_string(0, "4 Feb 2025");
  for (int flag = 1; flag <= 4; ++flag) {
    put_int(flag);
    put_int(8);
  }
  put_string(5, "si");
  put_int(6);
  const int64_t step64 = step;
  text.append(reinterpret_cast<const char *>(&step64), sizeof step64);
  return text + rest + magic;
}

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
  write("state.restart", fake_restart(7));
  write("other.restart", "garbage");
  EXPECT_EQ(isopack::restart_problem(path("state.restart")), "");
  EXPECT_EQ(isopack::restart_problem(path("other.restart")), "is not a LAMMPS restart file (torn)");
  const std::string whole = fake_restart(7);
  write("cut.restart", whole.substr(0, whole.size() - 1));
  EXPECT_EQ(isopack::restart_problem(path("cut.restart")), "does not end in LAMMPS's restart magic string (torn)");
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
  write("A-1-00-assemble.restart", fake_restart(0, std::string(5000, 'x')));
  write("A-1-00-assemble.grains", DUMP);
  write("A-1-00-assemble.contacts", DUMP);
  EXPECT_EQ(isopack::state_problem(stem), "");    // no manifest: wholeness only
  ASSERT_EQ(isopack::write_whole(stem + ".check", isopack::manifest_text(stem)), "");
  EXPECT_EQ(isopack::state_problem(stem), "");
  std::remove((stem + ".contacts").c_str());
  EXPECT_EQ(isopack::state_problem(stem), "");    // a dump deleted to save space
  write("A-1-00-assemble.restart", fake_restart(0, std::string(4999, 'x') + "y"));
  EXPECT_EQ(isopack::state_problem(stem),
            stem + ".restart differs from its size and checksum in " + stem + ".check (corrupt)");
  std::remove((stem + ".restart").c_str());
  EXPECT_NE(isopack::state_problem(stem).find(stem + ".restart cannot be read"), std::string::npos);
}

TEST_F(WholeFiles, ACheckpointTellsItsStepOrWhatIsWrong)
{
  const std::string stem = path("A-1-00-assemble");
  std::string problem = "unset";
  EXPECT_EQ(isopack::checkpoint_step(stem, problem), -1);    // none: nothing wrong, nothing to resume
  EXPECT_EQ(problem, "");
  write("A-1-00-assemble.checkpoint", fake_restart(1234567890123LL));
  EXPECT_EQ(isopack::restart_timestep(fake_restart(1234567890123LL)), 1234567890123LL);
  EXPECT_EQ(isopack::checkpoint_step(stem, problem), 1234567890123LL);
  EXPECT_EQ(problem, "");
  const std::string whole = fake_restart(42);
  write("A-1-00-assemble.checkpoint", whole.substr(0, whole.size() / 2));
  EXPECT_EQ(isopack::checkpoint_step(stem, problem), -1);
  EXPECT_EQ(problem, stem + ".checkpoint does not end in LAMMPS's restart magic string (torn)");
  // a header cut inside its records reads as no step at all
  EXPECT_EQ(isopack::restart_timestep(whole.substr(0, 40)), -1);
}
