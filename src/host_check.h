// SPDX-License-Identifier: GPL-2.0-only
// Pure check that a LAMMPS host matches what the plugin was compiled against.
// LAMMPS itself only logs a version mismatch, and a size mismatch silently breaks memory layouts
// (doc/lammps-facts.md), so the plugin refuses to register its styles instead.
#ifndef ISOPACK_HOST_CHECK_H
#define ISOPACK_HOST_CHECK_H

#include <string>
#include <vector>

namespace isopack {

struct HostBuild {
  std::string version;    // LAMMPS_VERSION string, e.g. "4 Feb 2025"
  int bigint_bytes;
  int tagint_bytes;
  int imageint_bytes;
};

// The LAMMPS versions IsoPack is built and tested against, with the tag that selects each in
// ./isopack (ISOPACK_LAMMPS_VERSION; tools/setup.sh lists the same, tests/python/test_entry_script.py
// checks that they agree).
struct TestedVersion {
  const char *version;    // LAMMPS_VERSION
  const char *tag;        // ISOPACK_LAMMPS_VERSION
};
inline const std::vector<TestedVersion> &tested_versions()
{
  static const std::vector<TestedVersion> versions{{"4 Feb 2025", "20250204"}, {"4 Jul 2026", "20260704"}};
  return versions;
}

inline std::string describe(const HostBuild &b)
{
  return "LAMMPS '" + b.version + "' with bigint/tagint/imageint of " + std::to_string(b.bigint_bytes) +
      "/" + std::to_string(b.tagint_bytes) + "/" + std::to_string(b.imageint_bytes) + " bytes";
}

// How to get a plugin for the host: the ./isopack command of a tested version, else a build
// against the host's own source tree.
inline std::string how_to_build_for(const HostBuild &host)
{
  std::string tested;
  const auto &versions = tested_versions();
  for (size_t k = 0; k < versions.size(); ++k) {
    if (k > 0) tested += k + 1 == versions.size() ? " and " : ", ";
    tested += std::string(versions[k].version) + " (ISOPACK_LAMMPS_VERSION=" + versions[k].tag + " ./isopack build)";
  }
  std::string advice = "IsoPack is built and tested for LAMMPS " + tested + "; ";
  for (const auto &v : tested_versions())
    if (host.version == v.version && host.bigint_bytes == 8 && host.tagint_bytes == 4 && host.imageint_bytes == 4)
      return advice + "for this host: ISOPACK_LAMMPS_VERSION=" + v.tag +
          " ./isopack build, then load that build's plugin/isopackplugin.so";
  return advice + "for another LAMMPS, build the plugin against the host's own source tree: "
                  "ISOPACK_LAMMPS_SRC=<source tree> ISOPACK_LAMMPS_BIN=<folder of its lmp> ./isopack build "
                  "(or cmake -DLAMMPS_SOURCE_DIR=... -DLAMMPS_BINARY_DIR=..., see README)";
}

// Empty when the host can run the plugin (the version and integer sizes it was compiled against);
// otherwise the reason, ready for an error message.
inline std::string host_mismatch(const HostBuild &host, const HostBuild &built)
{
  const bool same_version = host.version == built.version;
  const bool same_sizes = host.bigint_bytes == built.bigint_bytes &&
      host.tagint_bytes == built.tagint_bytes && host.imageint_bytes == built.imageint_bytes;
  if (same_version && same_sizes) return {};
  return "IsoPack plugin was built for " + describe(built) + " but the running host is " + describe(host) +
      "; a plugin loads only into the LAMMPS it was compiled against. " + how_to_build_for(host);
}

}    // namespace isopack

#endif
