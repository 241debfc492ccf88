#!/usr/bin/env bash
# Install what is missing, build, run every test through ctest (unit and snapshot labels).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/build.sh"
build="${VIEWAWARE_BUILD_DIR:-$here/build}"
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
ctest --test-dir "$build" --output-on-failure -j 2
