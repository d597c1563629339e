// SPDX-License-Identifier: GPL-2.0-only
// The one place where IsoPack meets the differences between the LAMMPS versions it builds for
// (tools/setup.sh, ISOPACK_LAMMPS_VERSIONS: 4 Feb 2025 and 4 Jul 2026). Each difference is told apart by
// what LAMMPS's own headers declare (the member that exists), not by a version number, so that a
// LAMMPS of another date with either form also compiles. A new difference gets a function here, with
// the two forms and the versions that have them; the styles call only the function.
#ifndef ISOPACK_LAMMPS_COMPAT_H
#define ISOPACK_LAMMPS_COMPAT_H

#include "lammps.h"
#include "variable.h"

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace isopack::lammps_compat {

namespace detail {
template <typename V, typename = void> struct has_get_nvar : std::false_type {};
template <typename V>
struct has_get_nvar<V, std::void_t<decltype(std::declval<const V &>().get_nvar())>> : std::true_type {};
}    // namespace detail

// The names of the variables defined, in LAMMPS's order.
//   4 Feb 2025: public members `nvar` and `names` (a deleted variable is compacted away).
//   4 Jul 2026: those are private; `get_nvar()` and `get_name(i)`, which is nullptr for the slot a
//               deleted variable left (reused by the next one defined).
template <typename V = LAMMPS_NS::Variable> std::vector<std::string> variable_names(const V &variables)
{
  std::vector<std::string> names;
  if constexpr (detail::has_get_nvar<V>::value) {
    for (int i = 0; i < variables.get_nvar(); ++i)
      if (const char *name = variables.get_name(i)) names.emplace_back(name);
  } else {
    for (int i = 0; i < variables.nvar; ++i) names.emplace_back(variables.names[i]);
  }
  return names;
}

// Whether the plugins a process loaded stay loaded through `clear` and pass on to every LAMMPS
// instance created after them (a behaviour, not a declaration: told by the host's version number).
//   4 Feb 2025: no. `clear` unloads every plugin (load again, or let LAMMPS_PLUGIN_PATH do it) and
//               an instance has only the plugins it loaded itself.
//   4 Jul 2026: yes. Plugins are global to the executable since LAMMPS 12 Jun 2025, which restores
//               them at `clear` and in every new instance (`plugin restore`); loading again is skipped.
constexpr int PLUGINS_GLOBAL_SINCE = 20250612;
inline bool plugins_are_global(const LAMMPS_NS::LAMMPS &lmp)
{
  return lmp.num_ver >= PLUGINS_GLOBAL_SINCE;
}

}    // namespace isopack::lammps_compat

#endif
