#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz (built by tests/fuzz/build.sh into build-fuzz/).
#   tests/fuzz/run.sh [--runs N] [TARGET...]   each target for N executions (default
#                                              1 000 000), from its seed corpus
#   tests/fuzz/run.sh --ci                     CI: replays each seed corpus, then 20 000
#                                              executions per target (seconds)
# Inputs libFuzzer finds are kept in build-fuzz/corpus/<target>/ (the seeds in
# tests/fuzz/corpus/<target>/ are only read); crashes, leaks, timeouts and UB reports land in
# build-fuzz/artifacts/<target>/. Prints one line per target, "TARGET: N executions in S s,
# K findings", and exits 1 when any target has a finding.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build="${VIEWAWARE_FUZZ_BUILD_DIR:-$here/build-fuzz}"
runs=1000000
ci=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --ci) ci=1; runs=20000 ;;
    --runs) runs="$2"; shift ;;
    *) targets+=("$1") ;;
  esac
  shift
done
[ ${#targets[@]} -gt 0 ] || targets=(labelme category trace compose model import)
"$here/tests/fuzz/build.sh" >/dev/null

# Any sanitizer report is a finding: stop at the first one, with a stack.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
status=0
for target in "${targets[@]}"; do
  binary="$build/tests/fuzz/fuzz_$target"
  seeds="$here/tests/fuzz/corpus/$target"
  work="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  mkdir -p "$work" "$artifacts"
  log="$build/fuzz_$target.log"
  flags=(-max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
         "-artifact_prefix=$artifacts/")
  rc=0
  if [ $ci -eq 1 ]; then
    # Every seed once (a regression test of the fixed findings), then a short run.
    "$binary" "${flags[@]}" "$seeds"/* > "$log" 2>&1 || rc=$?
    [ $rc -ne 0 ] || "$binary" "${flags[@]}" -runs="$runs" "$work" "$seeds" >> "$log" 2>&1 || rc=$?
  else
    "$binary" "${flags[@]}" -runs="$runs" "$work" "$seeds" > "$log" 2>&1 || rc=$?
  fi
  executions=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  seconds=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 | grep -o 'in [0-9]*' | grep -o '[0-9]*' || true)
  findings=$(find "$artifacts" -type f | wc -l)
  echo "$target: ${executions:-0} executions in ${seconds:-?} s, $findings findings (log: $log)"
  if [ $rc -ne 0 ] || [ "$findings" -ne 0 ]; then
    status=1
    grep -E 'ERROR|runtime error|SUMMARY|property violated' "$log" | head -5 >&2 || true
  fi
done
exit $status
