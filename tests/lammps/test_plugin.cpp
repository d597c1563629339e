// SPDX-License-Identifier: GPL-2.0-only
// The plugin loads into the host, registers its styles, survives `clear` and refuses a mismatched host.
// What `clear` and a new instance do with loaded plugins depends on the LAMMPS version (lammps_compat.h).
#include "lammps_session.h"

#include "host_check.h"
#include "lammps_compat.h"

#include <cstdlib>
#include <gtest/gtest.h>

using isopack::lammps_compat::plugins_are_global;
using isopack_test::LammpsSession;

namespace {

const char *const ISOPACK_STYLES[][2] = {{"pair", "gran/hertz/mindlin"},
                                         {"fix", "press/quasistatic"},
                                         {"fix", "relax/quasistatic"},
                                         {"fix", "checkpoint"},
                                         {"fix", "NEIGH_HISTORY/GRAN/HERTZ/MINDLIN"},
                                         {"compute", "packing"},
                                         {"compute", "contact/fabric"},
                                         {"compute", "contact/local"},
                                         {"compute", "structure/factor"},
                                         {"command", "check_variables"},
                                         {"command", "state_files"}};

void expect_all_styles(LammpsSession &session)
{
  for (const auto &style : ISOPACK_STYLES)
    EXPECT_TRUE(session.has_style(style[0], style[1])) << style[0] << " style " << style[1] << " missing";
}

}    // namespace

TEST(Plugin, LoadsWithPluginLoadCommand)
{
  LammpsSession session(MPI_COMM_WORLD, false);
  // where plugins are global, this instance has those that earlier ones loaded
  if (!plugins_are_global(*session.lmp)) EXPECT_FALSE(session.has_style("pair", "gran/hertz/mindlin"));
  session.load_plugin();
  expect_all_styles(session);
}

TEST(Plugin, SurvivesClearAndReload)
{
  LammpsSession session;
  expect_all_styles(session);
  session.command("clear");
  if (plugins_are_global(*session.lmp)) {
    expect_all_styles(session);    // restored by LAMMPS itself
  } else {
    EXPECT_FALSE(session.has_style("pair", "gran/hertz/mindlin")) << "clear is expected to unload plugins";
  }
  session.load_plugin();    // loading again: needed, or skipped as already loaded
  expect_all_styles(session);
  session.commands(R"(
atom_style sphere
region box block 0 1 0 1 0 1
create_box 1 box
pair_style gran/hertz/mindlin
)");
}

TEST(Plugin, AutoLoadsFromPluginPathAlsoAfterClear)
{
  setenv("LAMMPS_PLUGIN_PATH", ISOPACK_PLUGIN_DIR, 1);
  {
    LammpsSession session(MPI_COMM_WORLD, false);
    expect_all_styles(session);
    session.command("clear");
    expect_all_styles(session);
  }
  unsetenv("LAMMPS_PLUGIN_PATH");
}

TEST(Plugin, RefusesHostOfAnotherVersion)
{
  LammpsSession session(MPI_COMM_WORLD, false);
  const int loaded = lammps_plugin_count();
  const std::string message = session.error_of(std::string("plugin load ") + ISOPACK_MISMATCH_PLUGIN_FILE);
  EXPECT_NE(message.find("IsoPack plugin was built for LAMMPS '1 Jan 2001'"), std::string::npos) << message;
  EXPECT_NE(message.find("but the running host is LAMMPS '"), std::string::npos) << message;
  EXPECT_NE(message.find("IsoPack is built and tested for LAMMPS 4 Feb 2025 (ISOPACK_LAMMPS_VERSION=20250204"),
            std::string::npos) << message;
  for (const auto &tested : isopack::tested_versions())    // a tested host: the command that builds for it
    if (session.lmp->version == std::string(tested.version))
      EXPECT_NE(message.find(std::string("for this host: ISOPACK_LAMMPS_VERSION=") + tested.tag), std::string::npos)
          << message;
  EXPECT_EQ(lammps_plugin_count(), loaded) << "the refused module registered styles";
  if (!plugins_are_global(*session.lmp)) EXPECT_FALSE(session.has_style("pair", "gran/hertz/mindlin"));
}
