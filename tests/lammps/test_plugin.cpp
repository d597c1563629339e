// The plugin loads into the host, registers its styles, survives `clear` and refuses a mismatched host.
#include "lammps_session.h"

#include <cstdlib>
#include <gtest/gtest.h>

using isopack_test::LammpsSession;

namespace {

const char *const ISOPACK_STYLES[][2] = {{"pair", "gran/hertz/mindlin"},
                                         {"fix", "press/quasistatic"},
                                         {"fix", "relax/quasistatic"},
                                         {"compute", "packing"},
                                         {"compute", "contact/local"},
                                         {"compute", "structure/factor"},
                                         {"command", "check_variables"}};

void expect_all_styles(LammpsSession &session)
{
  for (const auto &style : ISOPACK_STYLES)
    EXPECT_TRUE(session.has_style(style[0], style[1])) << style[0] << " style " << style[1] << " missing";
}

}    // namespace

TEST(Plugin, LoadsWithPluginLoadCommand)
{
  LammpsSession session(MPI_COMM_WORLD, false);
  EXPECT_FALSE(session.has_style("pair", "gran/hertz/mindlin"));
  session.load_plugin();
  expect_all_styles(session);
}

TEST(Plugin, SurvivesClearAndReload)
{
  LammpsSession session;
  expect_all_styles(session);
  session.command("clear");
  EXPECT_FALSE(session.has_style("pair", "gran/hertz/mindlin")) << "clear is expected to unload plugins";
  session.load_plugin();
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
  const std::string message = session.error_of(std::string("plugin load ") + ISOPACK_MISMATCH_PLUGIN_FILE);
  EXPECT_NE(message.find("IsoPack plugin was built for LAMMPS '1 Jan 2001'"), std::string::npos) << message;
  EXPECT_NE(message.find("but the running host is LAMMPS '"), std::string::npos) << message;
  EXPECT_FALSE(session.has_style("pair", "gran/hertz/mindlin"));
}
