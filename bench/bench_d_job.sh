#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# A whole 4000-bead D job (issue 26, item 4): protocol D's assembly and its cycle to 100 MPa and back,
# at the decks' defaults, one rank, run by the study driver as a user runs it; then its steps and wall
# time per state beside the committed D-1 of validation/n4000-dt15 (the same seed and decks, made at
# commit 6aa76a5), and whether every state is the same to the digits summary.tsv keeps: the check that
# the step's changes since then changed no rounding that matters on a whole job.
#   bench/bench_d_job.sh [WORK=$ISOPACK_BUILD_DIR/bench-d-job]
# Takes 7-25 minutes on one idle core. The default WORK is made afresh each time; a WORK given is
# continued as the driver resumes a run directory (a finished job is only compared again).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
export ISOPACK_BUILD_DIR=${ISOPACK_BUILD_DIR:-$ROOT/build}
WORK=${1:-$ISOPACK_BUILD_DIR/bench-d-job}
[ -z "${1:-}" ] && rm -rf "$WORK"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$ROOT/isopack" study --n 4000 --series D --samples 1 --jobs 1 --ranks 1 --quiet --out "$WORK"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 "$HERE/step/d_job.py" "$WORK" "$ROOT/validation/n4000-dt15"
