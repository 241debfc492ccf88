#!/usr/bin/env bash
# Installs what is missing (scripts/install-deps.sh), configures and builds (Release) into
# build/. Used by demo.sh and test.sh; safe to run again (incremental).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/install-deps.sh"
build="${VIEWAWARE_BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
