// SPDX-License-Identifier: GPL-2.0-only
// The single registration file of the IsoPack plugin. Each style registers here, once.
#include "lammpsplugin.h"

#include "error.h"
#include "lammps.h"
#include "library.h"
#include "lmptype.h"
#include "version.h"

#include "host_check.h"
#include "check_variables.h"
#include "compute_contact_local.h"
#include "compute_contact_fabric.h"
#include "compute_packing.h"
#include "compute_structure_factor.h"
#include "fix_checkpoint.h"
#include "fix_neigh_history_gran_hertz_mindlin.h"
#include "fix_press_quasistatic.h"
#include "fix_relax_quasistatic.h"
#include "pair_gran_hertz_mindlin.h"
#include "state_files.h"

#include <vector>

using namespace LAMMPS_NS;

#ifndef ISOPACK_PRETEND_BUILT_VERSION
#define ISOPACK_BUILT_VERSION LAMMPS_VERSION
#else
#define ISOPACK_BUILT_VERSION ISOPACK_PRETEND_BUILT_VERSION    // test-only module, see CMakeLists.txt
#endif

namespace {

struct StyleEntry {
  const char *style;
  const char *name;
  const char *info;
  void *creator;
};

template <typename Base, typename Style> Base *create_style(LAMMPS *lmp, int narg, char **arg)
{
  return new Style(lmp, narg, arg);
}

template <typename Base, typename Style> Base *create_pair(LAMMPS *lmp)
{
  return new Style(lmp);
}

template <typename Style> Command *create_command(LAMMPS *lmp)
{
  return new Style(lmp);
}

std::vector<StyleEntry> isopack_styles()
{
  return {
      {"pair", "gran/hertz/mindlin", "Hertz-Mindlin contact law of Agnolin & Roux",
       (void *) &create_pair<Pair, PairGranHertzMindlin>},
      {"compute", "packing", "coordination, force moments, friction mobilisation, energy of a packing",
       (void *) &create_style<Compute, ComputePacking>},
      {"compute", "contact/fabric", "fabric tensor of the force-carrying contacts: all, strong and weak",
       (void *) &create_style<Compute, ComputeContactFabric>},
      {"compute", "contact/local", "one row per contact of gran/hertz/mindlin",
       (void *) &create_style<Compute, ComputeContactLocal>},
      {"compute", "structure/factor", "spherically averaged S(k) of the grain centres (FFTW)",
       (void *) &create_style<Compute, ComputeStructureFactor>},
      {"fix", "press/quasistatic", "stress-controlled periodic cell with the equilibrium test of Agnolin & Roux",
       (void *) &create_style<Fix, FixPressQuasistatic>},
      {"fix", "relax/quasistatic", "relaxation schemes for the grains' motion relative to the cell: paper, drag, fire, cundall",
       (void *) &create_style<Fix, FixRelaxQuasistatic>},
      {"fix", "checkpoint", "a restart file every N steps, replaced whole, at a neighbour-list build (the same bits as without it)",
       (void *) &create_style<Fix, FixCheckpoint>},
      {"fix", FixNeighHistoryGranHertzMindlin::STYLE, "internal: the contact history of gran/hertz/mindlin, held by the pair style between builds",
       (void *) &create_style<Fix, FixNeighHistoryGranHertzMindlin>},
      {"command", "check_variables", "checks the -var variables of a deck against lammps-inputs/variables.tsv",
       (void *) &create_command<CheckVariables>},
      {"command", "state_files", "writes a state's manifest and row whole, and checks a state before it is resumed",
       (void *) &create_command<StateFiles>},
  };
}

isopack::HostBuild running_host(void *lmp)
{
  return {static_cast<LAMMPS *>(lmp)->version, lammps_extract_setting(lmp, "bigint"),
          lammps_extract_setting(lmp, "tagint"), lammps_extract_setting(lmp, "imageint")};
}

isopack::HostBuild built_for()
{
  return {ISOPACK_BUILT_VERSION, static_cast<int>(sizeof(bigint)), static_cast<int>(sizeof(tagint)),
          static_cast<int>(sizeof(imageint))};
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  const std::string mismatch = isopack::host_mismatch(running_host(lmp), built_for());
  // Every rank loads the plugin, so every rank reaches this error together.
  if (!mismatch.empty()) static_cast<LAMMPS *>(lmp)->error->all(FLERR, mismatch);

  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  for (const auto &entry : isopack_styles()) {
    lammpsplugin_t plugin;
    plugin.version = LAMMPS_VERSION;
    plugin.style = entry.style;
    plugin.name = entry.name;
    plugin.info = entry.info;
    plugin.author = "IsoPack developers";
    plugin.creator.v1 = (lammpsplugin_factory1 *) entry.creator;
    plugin.handle = handle;
    (*register_plugin)(&plugin, lmp);
  }
}
