#!/usr/bin/env bash
# The calibration of f's uncertainty (issue 12, part 4): the 132-image demo at --noise 1.5,
# `viewaware evaluate`: the share of images whose true f lies inside the 68 % interval
# (target 55-80 %) and inside 2 sigma (target >= 90 %), overall and per focal source.
#
# Usage: tests/bench/focal_coverage.sh [VIEWAWARE]   (default build/workbench/viewaware)
set -euo pipefail
cli=$(realpath "${1:-build/workbench/viewaware}")
work=$(mktemp -d /tmp/viewaware_focal_coverage_XXXXXX)
trap 'rm -rf "$work"' EXIT
"$cli" demo --out "$work/demo" --noise 1.5 --no-inspect >/dev/null 2>&1
"$cli" evaluate "$work/demo" 2>/dev/null | tail -1
"$cli" evaluate "$work/demo" --json 2>/dev/null >"$work/eval.json"
python3 - "$work/eval.json" <<'PY'
import json, sys
from collections import defaultdict
images = [i for i in json.load(open(sys.argv[1]))["images"] if i["ok"]]
groups = defaultdict(list)
for i in images:
    groups[i["focal_source"]].append(i)
print("%-38s %6s %8s %8s" % ("focal source", "images", "in 68 %", "in 2 sd"))
for source, rows in sorted(groups.items()):
    print("%-38s %6d %7.0f%% %7.0f%%" % (source, len(rows),
          100.0 * sum(r["focal_in_68"] for r in rows) / len(rows),
          100.0 * sum(r["focal_in_2sigma"] for r in rows) / len(rows)))
PY
