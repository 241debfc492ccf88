#!/usr/bin/env bash
# Installs what is missing (scripts/install-deps.sh), configures and builds (Release) into
# build/. Used by demo.sh and test.sh; safe to run again (incremental).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/install-deps.sh"
build="${VIEWAWARE_BUILD_DIR:-$here/build}"
launcher=()
# A compiler cache, when the machine has one (not a dependency: CI builds without it).
if command -v ccache >/dev/null && [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ]; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)"
