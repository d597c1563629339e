// Pure check that a LAMMPS host matches what the plugin was compiled against.
// LAMMPS itself only logs a version mismatch, and a size mismatch silently breaks memory layouts
// (lammps-notes.md), so the plugin refuses to register its styles instead.
#ifndef ISOPACK_HOST_CHECK_H
#define ISOPACK_HOST_CHECK_H

#include <string>

namespace isopack {

struct HostBuild {
  std::string version;    // LAMMPS_VERSION string, e.g. "4 Feb 2025"
  int bigint_bytes;
  int tagint_bytes;
  int imageint_bytes;
};

inline std::string describe(const HostBuild &b)
{
  return "LAMMPS '" + b.version + "' with bigint/tagint/imageint of " + std::to_string(b.bigint_bytes) +
      "/" + std::to_string(b.tagint_bytes) + "/" + std::to_string(b.imageint_bytes) + " bytes";
}

// Empty when the host can run the plugin; otherwise the reason, ready for an error message.
inline std::string host_mismatch(const HostBuild &host, const HostBuild &built)
{
  const bool same_version = host.version == built.version;
  const bool same_sizes = host.bigint_bytes == built.bigint_bytes &&
      host.tagint_bytes == built.tagint_bytes && host.imageint_bytes == built.imageint_bytes;
  if (same_version && same_sizes) return {};
  return "IsoPack plugin was built for " + describe(built) + " but the running host is " + describe(host) +
      "; rebuild the plugin against the host's own source tree (./isopack build, or "
      "ISOPACK_LAMMPS_SRC/ISOPACK_LAMMPS_BIN, see README)";
}

}    // namespace isopack

#endif
