#!/usr/bin/env bash
# `viewaware fit` on a dense polygon (issue 12, part 1): a demo chair whose seat polygon is
# replaced by an ellipse of N points inscribed in the seat's bounding box, for
# N = 1e3 ... 1e6, wall time of read + fit (median of 3). Then the same result as the polygon
# simplified beforehand: the seat's own polygon with every side split into collinear points,
# 600 000 in all (a mask tracer's outline), must fit exactly as the original chair does.
#
# Usage: tests/bench/dense_fit.sh [VIEWAWARE]   (default build/workbench/viewaware)
set -euo pipefail
source "$(dirname "$0")/timing.sh"
cli=$(realpath "${1:-build/workbench/viewaware}")
work=$(mktemp -d /tmp/viewaware_dense_fit_XXXXXX)
trap 'rm -rf "$work"' EXIT
"$cli" demo --out "$work/demo" --category chair --count 1 --no-inspect >/dev/null 2>&1
chair="$work/demo/chair/chair_01.json"

# dense N: writes chair_N.json beside the chair (same image, same category.json).
dense() {
  python3 - "$chair" "$1" <<'PY'
import json, math, sys
path, n = sys.argv[1], int(sys.argv[2])
doc = json.load(open(path))
for shape in doc["shapes"]:
    if shape["label"] == "seat":
        xs = [p[0] for p in shape["points"]]; ys = [p[1] for p in shape["points"]]
        cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        rx, ry = (max(xs) - min(xs)) / 2, (max(ys) - min(ys)) / 2
        shape["points"] = [[round(cx + rx * math.cos(2 * math.pi * i / n), 4),
                            round(cy + ry * math.sin(2 * math.pi * i / n), 4)] for i in range(n)]
json.dump(doc, open(path.replace(".json", "_%d.json" % n), "w"))
PY
}


printf '%10s %10s   %s\n' "points" "file MB" "fit wall s / cpu s"
for n in 1000 10000 100000 600000 1000000; do
  dense "$n"
  file="${chair%.json}_$n.json"
  printf '%10d %10.1f   %s\n' "$n" "$(awk -v b="$(stat -c %s "$file")" 'BEGIN { print b / 1e6 }')" "$(median_wall 3 1 "$cli" fit "$file")"
done
python3 - "$chair" <<'PY'
import json, sys
path = sys.argv[1]
doc = json.load(open(path))
for shape in doc["shapes"]:
    if shape["label"] == "seat":
        p = shape["points"]; per_side = 600000 // len(p); dense = []
        for i, a in enumerate(p):
            b = p[(i + 1) % len(p)]
            dense += [[a[0] + (b[0] - a[0]) * k / per_side, a[1] + (b[1] - a[1]) * k / per_side]
                      for k in range(per_side)]
        shape["points"] = dense
json.dump(doc, open(path.replace(".json", "_split.json"), "w"))
PY
echo
echo "fit of the seat split into 600 000 collinear points vs the original chair:"
printf 'read + fit of the split file: %s (wall s / cpu s)\n' "$(median_wall 3 1 "$cli" fit "${chair%.json}_split.json")"
"$cli" fit "${chair%.json}_split.json" 2>/dev/null >"$work/dense.txt"
"$cli" fit "$chair" 2>/dev/null >"$work/simple.txt"
if cmp -s "$work/dense.txt" "$work/simple.txt"; then
  echo "identical output:"
  cat "$work/dense.txt"
else
  diff "$work/dense.txt" "$work/simple.txt" || true
fi
