// SPDX-License-Identifier: GPL-2.0-only
#include "host_check.h"

#include <gtest/gtest.h>

using isopack::HostBuild;
using isopack::host_mismatch;

TEST(HostCheck, AcceptsIdenticalHost)
{
  const HostBuild built{"4 Feb 2025", 8, 4, 4};
  EXPECT_EQ(host_mismatch(built, built), "");
}

TEST(HostCheck, AcceptsEachTestedVersionItWasBuiltFor)
{
  ASSERT_GE(isopack::tested_versions().size(), 2u);
  for (const auto &tested : isopack::tested_versions()) {
    const HostBuild build{tested.version, 8, 4, 4};
    EXPECT_EQ(host_mismatch(build, build), "") << tested.version;
  }
}

TEST(HostCheck, RefusesOtherVersion)
{
  const std::string message = host_mismatch({"19 Nov 2024", 8, 4, 4}, {"4 Feb 2025", 8, 4, 4});
  EXPECT_NE(message.find("built for LAMMPS '4 Feb 2025'"), std::string::npos) << message;
  EXPECT_NE(message.find("running host is LAMMPS '19 Nov 2024'"), std::string::npos) << message;
  // names every version IsoPack builds for, and how to build for the host's
  for (const auto &tested : isopack::tested_versions()) {
    EXPECT_NE(message.find(std::string(tested.version) + " (ISOPACK_LAMMPS_VERSION=" + tested.tag +
                           " ./isopack build)"), std::string::npos) << message;
  }
  EXPECT_NE(message.find("ISOPACK_LAMMPS_SRC=<source tree> ISOPACK_LAMMPS_BIN=<folder of its lmp> ./isopack build"),
            std::string::npos) << message;
}

TEST(HostCheck, RefusesTheOtherTestedVersionAndNamesItsBuild)
{
  // a plugin of 4 Feb 2025 loaded into 4 Jul 2026, and the other way round
  const std::string newer = host_mismatch({"4 Jul 2026", 8, 4, 4}, {"4 Feb 2025", 8, 4, 4});
  EXPECT_NE(newer.find("for this host: ISOPACK_LAMMPS_VERSION=20260704 ./isopack build"), std::string::npos) << newer;
  const std::string older = host_mismatch({"4 Feb 2025", 8, 4, 4}, {"4 Jul 2026", 8, 4, 4});
  EXPECT_NE(older.find("built for LAMMPS '4 Jul 2026'"), std::string::npos) << older;
  EXPECT_NE(older.find("for this host: ISOPACK_LAMMPS_VERSION=20250204 ./isopack build"), std::string::npos) << older;
}

TEST(HostCheck, RefusesOtherIntegerSizes)
{
  // -DLAMMPS_BIGBIG host, smallbig plugin: same version, tagint and imageint of 8 bytes.
  const std::string message = host_mismatch({"4 Feb 2025", 8, 8, 8}, {"4 Feb 2025", 8, 4, 4});
  EXPECT_NE(message.find("8/8/8 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("8/4/4 bytes"), std::string::npos) << message;
  // the cached builds are smallbig: a bigbig host builds from its own tree
  EXPECT_NE(message.find("ISOPACK_LAMMPS_SRC=<source tree>"), std::string::npos) << message;
}
