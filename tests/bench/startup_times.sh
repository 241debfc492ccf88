#!/usr/bin/env bash
# Whole-process times of the `viewaware` CLI (issue 12, part 2), the median of RUNS runs each
# (tests/bench/timing.sh: wall ms from bash's EPOCHREALTIME / CPU ms, user + system):
# `--help`; `inspect` and `fit` of one demo chair; `evaluate` of the default 132-image demo
# dataset, against the issue's targets (wall: 20 ms, 60 ms, 60 ms, 3 s). The dataset is
# generated first into a temporary folder (removed at the end). Then what start-up is made
# of: the shared libraries loaded, the dynamic loader's time (LD_DEBUG=statistics), and the
# page faults and resident size of `fit`; last the medians of the evaluate table, to compare
# builds.
#
# Usage: tests/bench/startup_times.sh [VIEWAWARE] [RUNS]
#   VIEWAWARE defaults to build/workbench/viewaware, RUNS to 5.
#   VIEWAWARE_BASELINE=OTHER/viewaware also times another build (e.g. main's), interleaved
#   run by run with this one, so that both see the same load on a shared machine.
set -euo pipefail
source "$(dirname "$0")/timing.sh"
cli=$(realpath "${1:-build/workbench/viewaware}")
runs=${2:-5}
baseline=${VIEWAWARE_BASELINE:+$(realpath "$VIEWAWARE_BASELINE")}
work=$(mktemp -d /tmp/viewaware_startup_XXXXXX)
trap 'rm -rf "$work"' EXIT

"$cli" demo --out "$work/demo" --no-inspect >/dev/null 2>&1
chair="$work/demo/chair/chair_01.json"

# row LABEL TARGET ARGS...: this build's medians (and the baseline's, run in turn with it).
row() {
  local label=$1 target=$2
  shift 2
  if [[ -z $baseline ]]; then
    printf '%-34s %-22s %s\n' "$label" "$(median_wall "$runs" 1000 "$cli" "$@")" "$target"
    return
  fi
  local walls_a=() walls_b=() cpus_a=() cpus_b=()
  for ((r = 0; r < runs; ++r)); do
    read -r wa _ ca < <(median_wall 1 1000 "$cli" "$@")
    read -r wb _ cb < <(median_wall 1 1000 "$baseline" "$@")
    walls_a+=("$wa") cpus_a+=("$ca") walls_b+=("$wb") cpus_b+=("$cb")
  done
  local median='{ t[NR] = $1 } END { print t[int((NR + 1) / 2)] }'
  m() { printf '%s\n' "$@" | sort -g | awk "$median"; }
  printf '%-34s %-22s %-22s %s\n' "$label" "$(m "${walls_a[@]}") / $(m "${cpus_a[@]}")" \
    "$(m "${walls_b[@]}") / $(m "${cpus_b[@]}")" "$target"
}

if [[ -z $baseline ]]; then
  printf '%-34s %-22s %s   (median of %d)\n' "command" "wall ms / cpu ms" "target (wall)" "$runs"
else
  printf '%-34s %-22s %-22s %s   (median of %d, interleaved)\n' "command" "wall ms / cpu ms" \
    "baseline" "target (wall)" "$runs"
fi
row "viewaware --help" "20 ms" --help
row "viewaware inspect chair_01.json" "60 ms" inspect "$chair"
row "viewaware fit chair_01.json" "60 ms" fit "$chair"
row "viewaware evaluate (132 images)" "3000 ms" evaluate "$work/demo"

echo
echo "start-up profile (viewaware --help; fit chair_01.json):"
for build in "$cli" ${baseline:+"$baseline"}; do
  libs=$(ldd "$build" | grep -c '=>' || true)
  loader=$(LD_DEBUG=statistics "$build" --help 2>&1 >/dev/null |
           awk '/total startup time in dynamic loader/ { print $(NF - 1); exit }')
  relocations=$(LD_DEBUG=statistics "$build" --help 2>&1 >/dev/null |
                awk '/number of relocations:/ { n = $NF } /relative relocations/ { r = $NF }
                     END { print n " symbol, " r " relative" }')
  faults=$(/usr/bin/time -f "%R minor page faults, max resident %M KB" "$build" fit "$chair" 2>&1 >/dev/null | tail -1)
  printf '  %s\n    %s shared libraries; dynamic loader %s cycles (%s relocations)\n    fit: %s\n' \
    "$build" "$libs" "$loader" "$relocations" "$faults"
done
echo
"$cli" evaluate "$work/demo" 2>/dev/null | sed -n '/^medians/,$p'
