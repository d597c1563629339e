# SPDX-License-Identifier: GPL-2.0-only
# Set-up helpers for ./isopack: system packages, the LAMMPS host, the plugin build.
# Sourced by ./isopack; every function is idempotent and quick when nothing is missing.

ISOPACK_CACHE=${ISOPACK_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/isopack}
# The LAMMPS versions IsoPack is built and tested against (.ci/run runs the suite on each), by
# their Debian version tag; ISOPACK_LAMMPS_VERSION picks one, the first is the default.
ISOPACK_LAMMPS_VERSIONS="20250204 20260704"
ISOPACK_LAMMPS_DEFAULT=20250204

say() { printf 'isopack: %s\n' "$*" >&2; }
die() { printf 'isopack: error: %s\n' "$*" >&2; exit 1; }

# Sets the LAMMPS_* facts of the version ISOPACK_LAMMPS_VERSION names (the tag, or Debian's whole
# version string). LAMMPS_UNPACK_INTO: the folder the tarball is unpacked into, relative to the
# cache dir ("" when the tarball holds its own top folder $LAMMPS_TREE).
select_lammps_version() {
  case "${ISOPACK_LAMMPS_VERSION:-$ISOPACK_LAMMPS_DEFAULT}" in
    20250204 | 20250204+dfsg.1-2)
      LAMMPS_VERSION_TAG=20250204
      LAMMPS_VERSION_NAME="4 Feb 2025"
      LAMMPS_DEB_VERSION=20250204+dfsg.1-2
      LAMMPS_DEB_SUITE=trixie
      LAMMPS_TARBALL=lammps_20250204+dfsg.1.orig.tar.xz
      LAMMPS_TARBALL_MB=132
      LAMMPS_SHA256=3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7
      LAMMPS_TREE=lammps-4Feb2025
      LAMMPS_UNPACK_INTO="" ;;
    20260704 | 20260704+dfsg-2)
      LAMMPS_VERSION_TAG=20260704
      LAMMPS_VERSION_NAME="4 Jul 2026"
      LAMMPS_DEB_VERSION=20260704+dfsg-2
      LAMMPS_DEB_SUITE=sid
      LAMMPS_TARBALL=lammps_20260704+dfsg.orig.tar.gz    # gzip, files at the top level
      LAMMPS_TARBALL_MB=214
      LAMMPS_SHA256=cddbc45a047416bd48a4a0b87f24a5b61b3446982b74d18cafe619c22b17eb62
      LAMMPS_TREE=lammps-4Jul2026
      LAMMPS_UNPACK_INTO=lammps-4Jul2026 ;;
    *)
      die "ISOPACK_LAMMPS_VERSION=$ISOPACK_LAMMPS_VERSION is not a version IsoPack builds (${ISOPACK_LAMMPS_VERSIONS// /, }; default $ISOPACK_LAMMPS_DEFAULT); for another LAMMPS give its source tree and build: ISOPACK_LAMMPS_SRC=... ISOPACK_LAMMPS_BIN=... (doc/install.md)" ;;
  esac
}
select_lammps_version
# Parallel jobs of the LAMMPS and plugin builds (default: every core).
ISOPACK_JOBS=${ISOPACK_JOBS:-$(nproc)}
[[ "$ISOPACK_JOBS" =~ ^[1-9][0-9]*$ ]] || die "ISOPACK_JOBS expects a positive integer, got '$ISOPACK_JOBS'"
# The host IsoPack ships with. Changing this list changes the cache key.
LAMMPS_CMAKE_OPTIONS="-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off
 -DLAMMPS_SIZES=smallbig -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DPKG_EXTRA-FIX=on -DPKG_EXTRA-COMPUTE=on
 -DPKG_KSPACE=on -DFFT=FFTW3"
# what the analysis needs alone (./isopack analyze, analysis); analysis/pyproject.toml names the same
ANALYSIS_PACKAGES="python3-numpy python3-scipy python3-matplotlib python3-pandas"
DEBIAN_PACKAGES="build-essential cmake libopenmpi-dev openmpi-bin libfftw3-dev libgtest-dev
 $ANALYSIS_PACKAGES python3-pytest xz-utils ca-certificates"
PYTHON=${ISOPACK_PYTHON:-/usr/bin/python3}

# The Debian packages $1 (default: DEBIAN_PACKAGES) installed if missing. Without dpkg (not Debian, or
# a user's own LAMMPS on another system) nothing is checked: what is missing shows when it is used.
ensure_system_packages() {
  local missing=() pkg
  if ! command -v dpkg-query >/dev/null; then
    [ -n "${ISOPACK_NO_DPKG_NOTE:-}" ] || say "no dpkg on this machine: the Debian package check is skipped (needs: cmake, an MPI, a C++17 compiler; numpy, scipy, matplotlib, pandas)"
    export ISOPACK_NO_DPKG_NOTE=1
    return 0
  fi
  for pkg in ${1:-$DEBIAN_PACKAGES}; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then sudo="sudo -n"
    else die "missing Debian packages; install them with: sudo apt-get install ${missing[*]}"; fi
  fi
  say "installing Debian packages: ${missing[*]}"
  $sudo apt-get update -qq || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null \
    || die "apt-get install failed; install by hand: apt-get install ${missing[*]}"
}

# Fetches Debian's source tarball of LAMMPS through a private source list: the system's apt
# configuration is never touched (doc/lammps-facts.md: adding trixie to it upgrades the whole system).
fetch_lammps_tarball() {
  local dir="$ISOPACK_CACHE/src" file="$ISOPACK_CACHE/src/$LAMMPS_TARBALL"
  mkdir -p "$dir"
  if [ -f "$file" ] && echo "$LAMMPS_SHA256  $file" | sha256sum -c --status; then return 0; fi
  local mirror tmp
  mirror=$(sed -n 's/^URIs: *\(http[^ ]*debian\)\/*$/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -n1)
  [ -n "$mirror" ] || mirror=$(awk '$1=="deb" && $2 ~ /debian\/?$/ {print $2; exit}' /etc/apt/sources.list 2>/dev/null)
  [ -n "$mirror" ] || mirror=http://deb.debian.org/debian
  tmp=$(mktemp -d)
  echo "deb-src ${mirror%/} $LAMMPS_DEB_SUITE main" > "$tmp/sources.list"
  mkdir -p "$tmp/lists/partial"
  local opts=(-o "Dir::Etc::SourceList=$tmp/sources.list" -o Dir::Etc::SourceParts=/dev/null
              -o "Dir::State::Lists=$tmp/lists" -o Debug::NoLocking=1)
  say "downloading LAMMPS $LAMMPS_DEB_VERSION source ($LAMMPS_DEB_SUITE) from $mirror ($LAMMPS_TARBALL_MB MB)"
  apt-get "${opts[@]}" update >"$tmp/log" 2>&1 || true
  # The .dsc answers 404 and apt exits non-zero; the tarball arrives anyway: trust the hash, not the
  # exit code (and do not let `set -e` of the caller stop here).
  (cd "$dir" && apt-get "${opts[@]}" source --download-only "lammps=$LAMMPS_DEB_VERSION" >>"$tmp/log" 2>&1) || true
  echo "$LAMMPS_SHA256  $file" | sha256sum -c --status \
    || { cat "$tmp/log" >&2; die "LAMMPS tarball missing or sha256 mismatch: $file"; }
  rm -rf "$tmp"
}

# The plugin's build folder for the LAMMPS in use, from the base folder (ISOPACK_BUILD_DIR or build/):
# one per LAMMPS version, never shared. The default version builds in the base folder, another one in
# BASE-<tag> (build-20260704/); a LAMMPS of your own (ISOPACK_LAMMPS_SRC) in the base folder.
plugin_build_dir() {
  local base=${1%/}
  if [ -z "${ISOPACK_LAMMPS_SRC:-}" ] && [ "$LAMMPS_VERSION_TAG" != "$ISOPACK_LAMMPS_DEFAULT" ]; then
    echo "$base-$LAMMPS_VERSION_TAG"
  else
    echo "$base"
  fi
}

lammps_cache_dir() {
  local key
  key=$(echo "$LAMMPS_VERSION_TAG $LAMMPS_CMAKE_OPTIONS" | tr -s ' \n' ' ' | sha256sum | cut -c1-12)
  echo "$ISOPACK_CACHE/lammps-$LAMMPS_VERSION_TAG-$key"
}

# Sets LAMMPS_SRC (source tree) and LAMMPS_BIN (folder with lmp and liblammps.so).
# A user's own LAMMPS: ISOPACK_LAMMPS_SRC=<source tree> ISOPACK_LAMMPS_BIN=<folder with lmp, liblammps.so>.
ensure_lammps() {
  if [ -n "${ISOPACK_LAMMPS_SRC:-}" ]; then
    LAMMPS_SRC=$ISOPACK_LAMMPS_SRC
    LAMMPS_BIN=${ISOPACK_LAMMPS_BIN:?set ISOPACK_LAMMPS_BIN to the folder holding lmp and liblammps.so}
    [ -f "$LAMMPS_SRC/src/version.h" ] || die "ISOPACK_LAMMPS_SRC=$LAMMPS_SRC is not a LAMMPS source tree (no src/version.h)"
    [ -x "$LAMMPS_BIN/lmp" ] || die "ISOPACK_LAMMPS_BIN=$LAMMPS_BIN holds no executable lmp"
    return 0
  fi
  local cache
  cache=$(lammps_cache_dir)
  LAMMPS_SRC=$cache/$LAMMPS_TREE
  LAMMPS_BIN=$cache/build
  [ -f "$cache/.complete" ] && return 0
  fetch_lammps_tarball
  mkdir -p "$cache"
  if [ ! -f "$LAMMPS_SRC/src/version.h" ]; then
    say "unpacking LAMMPS source into $cache"
    rm -rf "$LAMMPS_SRC"
    mkdir -p "$cache/$LAMMPS_UNPACK_INTO"
    tar -xf "$ISOPACK_CACHE/src/$LAMMPS_TARBALL" -C "$cache/$LAMMPS_UNPACK_INTO" || die "cannot unpack $LAMMPS_TARBALL"
  fi
  say "building LAMMPS $LAMMPS_VERSION_NAME ($LAMMPS_VERSION_TAG) with $ISOPACK_JOBS jobs (about 8 minutes with 2 on 2 cores); log: $cache/build.log"
  mkdir -p "$LAMMPS_BIN"
  # shellcheck disable=SC2086
  (cd "$LAMMPS_BIN" && cmake "$LAMMPS_SRC/cmake" $LAMMPS_CMAKE_OPTIONS >"$cache/build.log" 2>&1 \
     && cmake --build . -j "$ISOPACK_JOBS" >>"$cache/build.log" 2>&1) \
    || { tail -n 30 "$cache/build.log" >&2; die "LAMMPS build failed; see $cache/build.log"; }
  echo "$LAMMPS_CMAKE_OPTIONS" > "$cache/.complete"
}
