#!/usr/bin/env bash
# `viewaware fit` on a dense polygon (issue 12, part 1): a demo chair whose seat polygon is
# replaced by an ellipse of N points inscribed in the seat's bounding box, for
# N = 1e3 ... 1e6, wall time of read + fit (median of 3); then the fit of the 600 000-point
# file against the same ellipse simplified beforehand to 1 000 points (the printed cuboids
# must agree).
#
# Usage: tests/bench/dense_fit.sh [VIEWAWARE]   (default build/workbench/viewaware)
set -euo pipefail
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

median_s() {
  local times=()
  for ((i = 0; i < 3; ++i)); do
    local start=$EPOCHREALTIME
    "$@" >/dev/null 2>&1 || true
    local end=$EPOCHREALTIME
    times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{ t[NR] = $1 } END { print t[int((NR + 1) / 2)] }'
}

printf '%10s %10s %12s\n' "points" "file MB" "fit wall s"
for n in 1000 10000 100000 600000 1000000; do
  dense "$n"
  file="${chair%.json}_$n.json"
  printf '%10d %10.1f %12s\n' "$n" "$(awk -v b="$(stat -c %s "$file")" 'BEGIN { print b / 1e6 }')" "$(median_s "$cli" fit "$file")"
done
echo
echo "fit of the 600 000-point seat vs the same ellipse at 1 000 points:"
"$cli" fit "${chair%.json}_600000.json" 2>/dev/null >"$work/dense.txt"
"$cli" fit "${chair%.json}_1000.json" 2>/dev/null >"$work/simple.txt"
if cmp -s "$work/dense.txt" "$work/simple.txt"; then
  echo "identical output:"
  cat "$work/dense.txt"
else
  diff "$work/dense.txt" "$work/simple.txt" || true
fi
