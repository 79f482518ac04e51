#!/usr/bin/env bash
# A contact sheet of every scene in ../shared/scenes-external (the Khronos glTF samples): each rendered
# at 256 x 256 from its first camera (else the default one) with the default lighting rule, tiled four
# to a row with its name under it, into docs/materials/contact_sheet.png. The warnings `render` printed
# for each scene go to docs/materials/contact_sheet.txt (what is not yet rendered shows there).
#   tools/make_contact_sheet.sh [SPP (default 64)]
# Needs the project's Python clients (tools/install_python_clients.sh: numpy, OpenCV) in .venv or on PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
spp=${1:-64}
render=${RENDER:-build/render}
src=${SCENES_EXTERNAL:-../shared/scenes-external}
out=docs/materials
py=python3
[ -x .venv/bin/python ] && py=.venv/bin/python
mkdir -p "$out"
tmp=$(mktemp -d /tmp/gjpt-contact.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
: > "$tmp/list"
: > "$tmp/warnings.txt"
for d in "$src"/*/; do
    name=$(basename "$d")
    [ "$name" = LICENSES ] && continue
    scene=$(ls "$d"glTF/*.gltf 2>/dev/null | head -1 || true)
    [ -n "$scene" ] || scene=$(ls "$d"glTF-Binary/*.glb 2>/dev/null | head -1 || true)
    [ -n "$scene" ] || continue
    echo "contact sheet: $name"
    if "$render" "$scene" -o "$tmp/$name.png" --width 256 --height 256 --spp "$spp" --quiet --checkpoint 0 \
            2>"$tmp/$name.log"; then
        echo "$name $tmp/$name.png" >> "$tmp/list"
    else
        echo "$name -" >> "$tmp/list"
    fi
    { echo "== $name ($scene)"; grep -v '^$' "$tmp/$name.log" || true; } >> "$tmp/warnings.txt"
done
"$py" - "$tmp/list" "$out/contact_sheet.png" "$spp" <<'PY'
import sys
import cv2
import numpy as np

rows = [l.split(" ", 1) for l in open(sys.argv[1]).read().splitlines() if l.strip()]
cols, tile, label = 4, 256, 24
n_rows = (len(rows) + cols - 1) // cols
sheet = np.full((n_rows * (tile + label), cols * tile, 3), 32, np.uint8)
for i, (name, png) in enumerate(rows):
    r, c = divmod(i, cols)
    y, x = r * (tile + label), c * tile
    img = cv2.imread(png, cv2.IMREAD_COLOR) if png != "-" else None
    if img is None:
        cv2.putText(sheet, "render failed", (x + 60, y + tile // 2), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 255), 1)
    else:
        sheet[y:y + tile, x:x + tile] = cv2.resize(img, (tile, tile), interpolation=cv2.INTER_AREA)
    cv2.putText(sheet, name[:30], (x + 4, y + tile + 17), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (230, 230, 230), 1,
                cv2.LINE_AA)
cv2.imwrite(sys.argv[2], sheet)
print(f"contact sheet: {len(rows)} scenes, {sys.argv[3]} spp -> {sys.argv[2]}")
PY
cp "$tmp/warnings.txt" "$out/contact_sheet.txt"
