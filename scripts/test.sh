#!/usr/bin/env bash
# Install what is missing, build, run every test through ctest (unit, snapshot and window
# labels).
#   scripts/test.sh              Release build in build/, the whole suite
#   scripts/test.sh --sanitize   ASan + UBSan build in build-sanitize/ (-O1 -g1, no
#                                benchmarks), the unit, snapshot and window tests; any
#                                sanitizer report fails the run (halt_on_error=1). Only
#                                findings inside third-party libraries are suppressed:
#                                tests/sanitizers/*.supp, each entry says why.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
if [ "${1:-}" != "--sanitize" ]; then
  "$here/scripts/build.sh"
  build="${VIEWAWARE_BUILD_DIR:-$here/build}"
  ctest --test-dir "$build" --output-on-failure -j 2
  exit 0
fi

"$here/scripts/install-deps.sh"
build="${VIEWAWARE_SANITIZE_BUILD_DIR:-$here/build-sanitize}"
# -O1 -g1: half the compile time of -O2 -g, line numbers in the reports; NDEBUG as in Release.
flags="-O1 -g1 -DNDEBUG"
launcher=()
# A compiler cache, when the machine has one (not a dependency: CI builds without it).
if command -v ccache >/dev/null && [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ]; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
start=$SECONDS
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVIEWAWARE_SANITIZE=ON \
  -DVIEWAWARE_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)"
echo "test.sh --sanitize: build took $((SECONDS - start)) s" >&2
supp="$here/tests/sanitizers"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
start=$SECONDS
status=0
ctest --test-dir "$build" --output-on-failure -j 2 -L 'unit|snapshot|window' || status=$?
echo "test.sh --sanitize: tests took $((SECONDS - start)) s" >&2
exit $status
