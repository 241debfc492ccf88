#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan + libFuzzer) into build-fuzz/: the
# solver sources and tests/fuzz only (no GUI, no tests, no benchmarks). Incremental.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
"$here/scripts/install-deps.sh"
build="${VIEWAWARE_FUZZ_BUILD_DIR:-$here/build-fuzz}"
CC="${FUZZ_CC:-clang-14}" CXX="${FUZZ_CXX:-clang++-14}" \
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVIEWAWARE_BUILD_FUZZERS=ON \
  -DVIEWAWARE_BUILD_GUI=OFF -DVIEWAWARE_BUILD_TESTS=OFF -DVIEWAWARE_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target fuzzers -j "$(nproc)"
