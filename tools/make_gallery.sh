#!/usr/bin/env bash
# Renders docs/gallery.md: every scene in scenes/ at 320 pixels wide, its PNG (and for the
# polarization scenes the AoLP and DoLP pictures) in docs/gallery/, with the command line and
# the wall time of each render on this machine. Run it alone (the times are wall clock).
#   tools/make_gallery.sh [SPP (default 256)]
set -euo pipefail
cd "$(dirname "$0")/.."
spp=${1:-256}
render=${RENDER:-build/render}
out=docs/gallery
mkdir -p "$out"
tmp=$(mktemp -d /tmp/gjpt-gallery.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
device=$("$render" --list-devices | awk '/^  \[0\]/ { sub(/^  \[0\] /, ""); print; exit }')
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
{
echo "# Gallery"
echo
echo "Every scene in \`scenes/\` as \`render\` draws it: $spp samples per pixel, 320 pixels wide,"
echo "on device 0 of this machine ($device; $cpu, $(nproc) cores),"
echo "written by \`tools/make_gallery.sh\`. The times are the whole command's wall time (scene"
echo "load, program from the cache, render, outputs). The polarization scenes also show the angle"
echo "(AoLP: hue over (-90, 90] degrees, dark where unpolarized) and degree (DoLP: dark 0, bright 1)"
echo "of linear polarization of the luminance (\`--aolp\`, \`--dolp\`; conventions in README.md)."
echo "What each scene shows is in \`scenes/README.md\`."
echo
} > "$tmp/gallery.md"
"$render" scenes/cornell_box.gltf -o "$tmp/warm.exr" --width 16 --height 16 --spp 1 --quiet
for scene in scenes/*.gltf; do
    name=$(basename "$scene" .gltf)
    polar=0
    grep -q 'GJPT_\|KHR_materials_iridescence\|KHR_materials_transmission' "$scene" && polar=1
    args=(--width 320 --spp "$spp" --quiet --png "$out/$name.png")
    [ "$name" = sky_spheres ] && args+=(--sky 30,90,2 --exposure -1)   # made for the sky (docs/sky.md)
    [ $polar = 1 ] && args+=(--aolp "$out/${name}_aolp.png" --dolp "$out/${name}_dolp.png")
    t0=$(date +%s.%N)
    "$render" "$scene" -o "$tmp/$name.exr" "${args[@]}"
    t1=$(date +%s.%N)
    secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
    desc=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d.get('asset',{}).get('extras',{}).get('description',''))" "$scene")
    {
    echo "## $name"
    echo
    [ -n "$desc" ] && { echo "$desc"; echo; }
    if [ $polar = 1 ]; then
        echo "| image | AoLP | DoLP |"
        echo "|---|---|---|"
        echo "| ![$name](gallery/$name.png) | ![AoLP](gallery/${name}_aolp.png) | ![DoLP](gallery/${name}_dolp.png) |"
    else
        echo "![$name](gallery/$name.png)"
    fi
    echo
    echo "    build/render $scene -o $name.exr ${args[*]//$out\//}"
    echo
    echo "$secs s."
    echo
    } >> "$tmp/gallery.md"
    echo "gallery: $name $secs s"
done
mv "$tmp/gallery.md" docs/gallery.md
