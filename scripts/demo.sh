#!/usr/bin/env bash
# The main job on the built-in demo data: install what is missing, build, generate the demo
# dataset into out/demo, load and inspect every file, print a summary table per category.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/build.sh"
build="${VIEWAWARE_BUILD_DIR:-$here/build}"
out="${VIEWAWARE_DEMO_OUT:-$here/out/demo}"
"$build/workbench/viewaware" demo --out "$out"
echo "demo dataset: $out" >&2
