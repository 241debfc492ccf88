#!/usr/bin/env bash
# How well `viewaware train` recovers the demo's families and part styles (issue 11's ARI
# check), per category: the adjusted Rand indices of the learnt R and S_l against the truth,
# the chosen structure's J and the truth structure's J (`truth_structure`, EM started from
# the truth's assignment), on the built-in demo (the paper's Table 2 sizes) and on a demo of
# COUNT images per category (default 100). Usage: tests/bench/synthesis_ari.sh [BUILD_DIR] [COUNT]
# TRAIN_ARGS adds options to every train, e.g. TRAIN_ARGS="--dirichlet-ess 4 --style-pooling 0".
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build="${1:-$here/build}"
count="${2:-100}"
bin="$build/workbench/viewaware"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for size in 0 "$count"; do
  "$bin" demo --out "$work/demo_$size" --count "$size" --no-inspect > /dev/null
  echo "demo --count $size ($([ "$size" = 0 ] && echo "Table 2 sizes" || echo "$size per category")):"
  for category in chair cup lamp robot toy_plane; do
    # shellcheck disable=SC2086
    "$bin" train "$work/demo_$size/$category" --out "$work/$category.$size.model.json" --json --no-cache ${TRAIN_ARGS:-} \
      2> /dev/null > "$work/$category.$size.json"
  done
  python3 - "$work" "$size" <<'PY'
import json, statistics, sys
work, size = sys.argv[1], sys.argv[2]
families, styles = [], []
print("  %-10s %6s %10s %-12s %-12s %9s %9s" % ("category", "images", "ari_family", "ari_style", "R chosen/true", "J chosen", "J truth"))
for category in ["chair", "cup", "lamp", "robot", "toy_plane"]:
    r = json.load(open("%s/%s.%s.json" % (work, category, size)))
    chosen = next(c for c in r["candidates"] if c["R"] == r["chosen"]["R"] and c["S"] == r["chosen"]["S"])
    truth = r.get("truth_structure") or {}
    families.append(r["ari_family"])
    styles.append(r["ari_style"] if r["ari_style"] is not None else 0.0)
    print("  %-10s %6d %10.2f %-12.2f %-12s %9.1f %9.1f" % (category, r["images"], r["ari_family"], styles[-1],
          "%d/%s" % (r["chosen"]["R"], truth.get("R", "?")), chosen["bic"], truth.get("bic", float("nan"))))
print("  median over the categories: ari_family %.2f, ari_style %.2f" % (statistics.median(families), statistics.median(styles)))
PY
done
