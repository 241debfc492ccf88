#!/usr/bin/env bash
# Whole-process wall times of the `viewaware` CLI (issue 12, part 2), the median of 5 runs
# each (bash's EPOCHREALTIME, microseconds): `--help`; `inspect` and `fit` of one demo chair;
# `evaluate` of the default 132-image demo dataset. The dataset is generated first into a
# temporary folder (removed at the end); the medians of the evaluate table are printed last,
# to compare builds.
#
# Usage: tests/bench/startup_times.sh [VIEWAWARE] [RUNS]
#   VIEWAWARE defaults to build/workbench/viewaware, RUNS to 5.
set -euo pipefail
source "$(dirname "$0")/timing.sh"
cli=$(realpath "${1:-build/workbench/viewaware}")
runs=${2:-5}
work=$(mktemp -d /tmp/viewaware_startup_XXXXXX)
trap 'rm -rf "$work"' EXIT

"$cli" demo --out "$work/demo" --no-inspect >/dev/null 2>&1
chair="$work/demo/chair/chair_01.json"


printf '%-34s %s   (median of %d)\n' "command" "wall ms / cpu ms" "$runs"
printf '%-34s %s\n' "viewaware --help" "$(median_wall "$runs" 1000 "$cli" --help)"
printf '%-34s %s\n' "viewaware inspect chair_01.json" "$(median_wall "$runs" 1000 "$cli" inspect "$chair")"
printf '%-34s %s\n' "viewaware fit chair_01.json" "$(median_wall "$runs" 1000 "$cli" fit "$chair")"
printf '%-34s %s\n' "viewaware evaluate (132 images)" "$(median_wall "$runs" 1000 "$cli" evaluate "$work/demo")"
echo
"$cli" evaluate "$work/demo" 2>/dev/null | sed -n '/^medians/,$p'
