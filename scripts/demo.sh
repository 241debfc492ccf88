#!/usr/bin/env bash
# The main job on the built-in demo data: install what is missing, build, generate the demo
# dataset into out/demo, load and inspect every file (a summary table per category), evaluate
# calibration and cuboid fitting against the generated truth, compose one case both ways
# (§3.3: direct and view-aware) with a side-by-side picture direct | view-aware | truth and
# the evaluate-compose medians over every compose case, and render the workbench's guided
# tour headlessly into out/tour (one PNG per step).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/build.sh"
build="${VIEWAWARE_BUILD_DIR:-$here/build}"
out="${VIEWAWARE_DEMO_OUT:-$here/out}"
"$build/workbench/viewaware" demo --out "$out/demo" --compose-cases
echo >&2
echo "calibration and cuboids against the truth (medians; the full table: viewaware evaluate $out/demo):" >&2
"$build/workbench/viewaware" evaluate "$out/demo" | sed -n '1,2p;/^medians/,$p'
# Compositing: one case both ways, then every case against its true composite.
case="$out/demo/chair/composites/case_01.spec.json"
mkdir -p "$out/compose"
"$build/workbench/viewaware" compose "$case" --out "$out/compose/case_01.direct.png" --direct
"$build/workbench/viewaware" compose "$case" --out "$out/compose/case_01.view_aware.png"
echo >&2
echo "compositing against the true composites (medians over every case, colour off):" >&2
"$build/workbench/viewaware" evaluate-compose "$out/demo" --pictures "$out/compose/pictures"
cp "$out/compose/pictures/chair_case_01.png" "$out/compose/case_01.side_by_side.png"
echo "direct | view-aware | truth: $out/compose/case_01.side_by_side.png" >&2
# The tour: DISPLAY unset so it never needs a screen; EGL, else OSMesa.
env -u DISPLAY LP_NUM_THREADS=2 "$build/workbench/workbench" --headless --tour \
  --demo-dir "$out/workbench-demo" --out "$out/tour"
echo "demo dataset: $out/demo" >&2
echo "tour (one PNG per step): $out/tour" >&2
