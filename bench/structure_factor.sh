#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# compute structure/factor's estimate (CIC grid + FFTW) against the direct sum over particles.
# usage: bench/structure_factor.sh [n points] [grid M]
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
OUT=${TMPDIR:-/tmp}/isopack_structure_factor_bench
g++ -O2 -std=c++17 -I"$HERE/../src" "$HERE/structure_factor_bench.cpp" -lfftw3 -o "$OUT"
"$OUT" "${1:-4000}" "${2:-64}"
