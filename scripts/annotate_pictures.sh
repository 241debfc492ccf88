#!/usr/bin/env bash
# Renders the annotate stage on a real chair photo (../shared/realdata/chairs_3dinn, a
# wooden folding chair nobody here made) headlessly into docs/annotate/: the seat outlined by
# GrabCut with two strokes over it and one beside it, then the chair annotated (back, legs,
# frame, the detected vertical lines) with the cuboids fitted. The session is
# docs/annotate/real_chair_session.json (script actions, the same calls the mouse makes).
#   bash scripts/annotate_pictures.sh      (after scripts/build.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
photo="$here/../shared/realdata/chairs_3dinn/chair_00000004.jpg"
[ -f "$photo" ] || { echo "annotate_pictures: $photo: no such file (../shared/realdata beside the checkout)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$photo" "$work/"
cp "$here/docs/annotate/real_chair_session.json" "$work/session.json"
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
"${VIEWAWARE_BUILD_DIR:-$here/build}/workbench/workbench" --headless --script "$work/session.json" \
    --out "$here/docs/annotate" 2> "$work/workbench.log" || { cat "$work/workbench.log" >&2; exit 1; }
echo "annotate_pictures: wrote $here/docs/annotate/real_chair_grabcut_strokes.png and real_chair_annotated.png" >&2
