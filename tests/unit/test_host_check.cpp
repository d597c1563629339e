#include "host_check.h"

#include <gtest/gtest.h>

using isopack::HostBuild;
using isopack::host_mismatch;

TEST(HostCheck, AcceptsIdenticalHost)
{
  const HostBuild built{"4 Feb 2025", 8, 4, 4};
  EXPECT_EQ(host_mismatch(built, built), "");
}

TEST(HostCheck, RefusesOtherVersion)
{
  const std::string message = host_mismatch({"19 Nov 2024", 8, 4, 4}, {"4 Feb 2025", 8, 4, 4});
  EXPECT_NE(message.find("built for LAMMPS '4 Feb 2025'"), std::string::npos) << message;
  EXPECT_NE(message.find("running host is LAMMPS '19 Nov 2024'"), std::string::npos) << message;
}

TEST(HostCheck, RefusesOtherIntegerSizes)
{
  // -DLAMMPS_BIGBIG host, smallbig plugin: same version, tagint and imageint of 8 bytes.
  const std::string message = host_mismatch({"4 Feb 2025", 8, 8, 8}, {"4 Feb 2025", 8, 4, 4});
  EXPECT_NE(message.find("8/8/8 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("8/4/4 bytes"), std::string::npos) << message;
}
