#!/usr/bin/env bash
# How well `viewaware train` recovers the demo's families and part styles (issue 11's ARI
# check), per category: the adjusted Rand indices of the learnt R and S_l against the truth,
# the chosen structure's J and the truth structure's J (`truth_structure`, EM started from
# the truth's assignment), on the built-in demo (the paper's Table 2 sizes) and on a demo of
# COUNT images per category (default 100). Usage: tests/bench/synthesis_ari.sh [BUILD_DIR] [COUNT]
# TRAIN_ARGS adds options to every train, e.g. TRAIN_ARGS="--dirichlet-ess 4 --style-pooling 0".
# SEEDS="1 2 3 4 5 6" also trains on the Table 2 demo of each seed and prints the family ARI
# per seed and category, its median per seed, how many seeds reach 0.8 and the median of the
# per-seed medians (how robust the default demo's figure is).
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
[ -n "${SEEDS:-}" ] || exit 0
echo "family ARI per demo seed (Table 2 sizes):"
for seed in $SEEDS; do
  "$bin" demo --out "$work/seed_$seed" --seed "$seed" --no-inspect > /dev/null
  for category in chair cup lamp robot toy_plane; do
    # shellcheck disable=SC2086
    "$bin" train "$work/seed_$seed/$category" --out "$work/seed.model.json" --json --no-cache ${TRAIN_ARGS:-} \
      2> /dev/null > "$work/seed_$seed.$category.json"
  done
done
python3 - "$work" $SEEDS <<'PY'
import json, statistics, sys
work, seeds = sys.argv[1], sys.argv[2:]
categories = ["chair", "cup", "lamp", "robot", "toy_plane"]
print("  %-6s %s %8s" % ("seed", " ".join("%9s" % c for c in categories), "median"))
medians = []
for seed in seeds:
    row = [json.load(open("%s/seed_%s.%s.json" % (work, seed, c)))["ari_family"] for c in categories]
    medians.append(statistics.median(row))
    print("  %-6s %s %8.2f" % (seed, " ".join("%9.2f" % x for x in row), medians[-1]))
print("  seeds with a median >= 0.8: %d of %d; median of the medians %.2f" %
      (sum(m >= 0.8 for m in medians), len(medians), statistics.median(medians)))
PY
