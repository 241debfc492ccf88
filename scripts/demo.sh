#!/usr/bin/env bash
# The main job on the built-in demo data: install what is missing, build, generate the demo
# dataset into out/demo, load and inspect every file (a summary table per category), evaluate
# calibration and cuboid fitting against the generated truth, compose one case both ways
# (§3.3: direct and view-aware) with a side-by-side picture direct | view-aware | truth and
# the evaluate-compose figures of every compose case and their medians, train the chairs'
# Bayesian network and synthesise 24 new chairs (§4: out/synthesis/contact_sheet.png,
# labelled with their probabilities, and the histograms of Fig. 13), and render the
# workbench's guided tour headlessly into out/tour (one PNG per step).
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
echo "compositing against the true composites (per case, then the medians; colour off):" >&2
"$build/workbench/viewaware" evaluate-compose "$out/demo" --per-case --pictures "$out/compose/pictures"
cp "$out/compose/pictures/chair_case_01.png" "$out/compose/case_01.side_by_side.png"
echo "direct | view-aware | truth: $out/compose/case_01.side_by_side.png" >&2
# Synthesis (§4): learn the chairs' Bayesian network, synthesise the 24 most probable new
# component sets, and lay them out on one contact sheet labelled with their probabilities.
synth="$out/synthesis"
mkdir -p "$synth"
echo >&2
"$build/workbench/viewaware" train "$out/demo/chair" --out "$synth/chair.model.json" --json \
  > "$synth/train.json"
python3 - "$synth/train.json" >&2 <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
chosen = report["chosen"]
print("learnt structure: R=%d, S=%s" % (chosen["R"], chosen["S"]))
if "ari_family" in report:
    print("against the truth (adjusted Rand index): family %.2f, style %.2f (median over types)"
          % (report["ari_family"], report["ari_style"] or 0.0))
PY
rm -rf "$synth/chair"
# The paper's threshold (1e-10, the default): the enumeration keeps the 100 000 most probable
# sets in well under a second.
"$build/workbench/viewaware" synthesize "$synth/chair.model.json" --out "$synth/chair" --count 24
labelled=()
while IFS=$'\t' read -r file label; do
  labelled+=(-label "$label" "$synth/chair/$file")
done < <(python3 - "$synth/chair/manifest.json" <<'PY'
import json, sys
for o in json.load(open(sys.argv[1]))["objects"]:
    print("%s\tp=%.2g %s" % (o["file"], o["probability"], "new" if o["new"] else "seen"))
PY
)
montage "${labelled[@]}" -tile 6x -geometry 240x180+4+4 -font DejaVu-Sans -pointsize 14 \
  "$synth/contact_sheet.png"
echo "synthesised chairs (probabilities as labels): $synth/contact_sheet.png" >&2
echo "histograms (components and source images per object): $synth/chair/histograms.png" >&2
# The tour: DISPLAY unset so it never needs a screen; EGL, else OSMesa.
env -u DISPLAY LP_NUM_THREADS=2 "$build/workbench/workbench" --headless --tour \
  --demo-dir "$out/workbench-demo" --out "$out/tour"
echo "demo dataset: $out/demo" >&2
echo "tour (one PNG per step): $out/tour" >&2
