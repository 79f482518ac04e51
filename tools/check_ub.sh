#!/usr/bin/env bash
# `make check-ub`: the kernels run under Oclgrind (Debian `oclgrind`, an OpenCL device simulator)
# with its out-of-bounds, uninitialised-value (--uninitialized) and data-race (--data-races)
# checks, at a tiny size (docs/opencl.md):
#   - every render stage: each scene in scenes/ at 8x8 pixels, 1 spp, 64 path slots, and three of
#     them again with the GPU variant of the stages (-DGJ_TARGET_GPU);
#   - the fused path loop of CPUs (GJPT_PATH_LOOP=fused, kernels/stages/paths.cl) on three scenes;
#   - the AOV stage (--aov all, 2 spp) on two scenes, CPU and GPU variants;
#   - `gjm eval`'s kernels: the first 16 reference cases, closed form and Pade, float and double.
# The host builds the kernels for Oclgrind with host/cl/quirks.c's options. Prints one line per
# run with its count of reports; exit 0 when there are none, 1 otherwise.
#   tools/check_ub.sh [BUILD_DIR]
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
command -v oclgrind >/dev/null || { echo "check-ub: oclgrind missing (apt-get install oclgrind)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export GJPT_CACHE_DIR="$tmp/cache"
checks=(--uninitialized --data-races --max-errors 1000)
total=0
report() {   # name log rc
    local n
    n=$(grep '^[A-Z]' "$2" | grep -vc '^Oclgrind: ')   # each diagnostic starts a line
    printf '  %-34s %s\n' "$1" "$([ "$3" -eq 0 ] && echo "$n reports" || echo "FAILED (exit $3), $n reports")"
    if [ "$n" -gt 0 ] || [ "$3" -ne 0 ]; then sed -n '1,40p' "$2" | sed 's/^/      /'; total=$((total + n + 1)); fi
}
echo "check-ub: render stages under Oclgrind (8x8, 1 spp, 64 slots)"
for scene in scenes/*.gltf; do
    name=$(basename "$scene" .gltf)
    oclgrind "${checks[@]}" --log "$tmp/$name.log" "$build/render" "$scene" --width 8 --height 8 --spp 1 \
        --slots 64 -o "$tmp/$name.exr" >"$tmp/$name.out" 2>&1
    rc=$?
    [ $rc -eq 0 ] || cat "$tmp/$name.out" >>"$tmp/$name.log"
    report "$name" "$tmp/$name.log" $rc
done
# with the GPUs' read-back too (GJPT_READBACK=overlap: the kernels write two sample buffers in
# turn; Oclgrind's device is every type at once, CPU included, so the host picks serial there by
# default): 2 spp, two passes of one at 64 slots
echo "check-ub: the GPU variant of the stages (-DGJ_TARGET_GPU: the GPU traversal and shadow; the read-back beside the next pass)"
for scene in scenes/cornell_box.gltf scenes/polarizers.gltf scenes/metal_spheres.gltf; do
    name="$(basename "$scene" .gltf) (GPU variant)"
    GJPT_CL_OPTIONS=-DGJ_TARGET_GPU GJPT_READBACK=overlap oclgrind "${checks[@]}" --log "$tmp/gpu.log" "$build/render" \
        "$scene" --width 8 --height 8 --spp 2 --slots 64 -o "$tmp/gpu.exr" >"$tmp/gpu.out" 2>&1
    rc=$?
    [ $rc -eq 0 ] || cat "$tmp/gpu.out" >>"$tmp/gpu.log"
    report "$name" "$tmp/gpu.log" $rc
done
echo "check-ub: the fused path loop of CPUs (GJPT_PATH_LOOP=fused: stages/paths.cl; Oclgrind is a GPU)"
for scene in scenes/cornell_box.gltf scenes/polarizers.gltf scenes/rayleigh_beam.gltf; do
    name="$(basename "$scene" .gltf) (fused)"
    GJPT_PATH_LOOP=fused oclgrind "${checks[@]}" --log "$tmp/fused.log" "$build/render" "$scene" \
        --width 8 --height 8 --spp 1 --slots 64 -o "$tmp/fused.exr" >"$tmp/fused.out" 2>&1
    rc=$?
    [ $rc -eq 0 ] || cat "$tmp/fused.out" >>"$tmp/fused.log"
    report "$name" "$tmp/fused.log" $rc
done
echo "check-ub: the AOV stage (--aov all; stages/aov.cl), CPU and GPU variants"
for scene in scenes/cornell_box.gltf scenes/metal_spheres.gltf; do
    for variant in "" -DGJ_TARGET_GPU; do
        name="$(basename "$scene" .gltf) --aov all${variant:+ (GPU variant)}"
        GJPT_CL_OPTIONS=$variant oclgrind "${checks[@]}" --log "$tmp/aov.log" "$build/render" "$scene" --width 8 \
            --height 8 --spp 2 --slots 64 --aov all -o "$tmp/aov.exr" >"$tmp/aov.out" 2>&1
        rc=$?
        [ $rc -eq 0 ] || cat "$tmp/aov.out" >>"$tmp/aov.log"
        report "$name" "$tmp/aov.log" $rc
    done
done
echo "check-ub: gjm eval kernels under Oclgrind (16 reference cases)"
python3 - "$tmp/cases.json" <<'PY'
import json, sys
d = json.load(open("tests/data/gjm/cases.json"))
d["cases"] = d["cases"][:16]
d["n_cases"] = len(d["cases"])
json.dump(d, open(sys.argv[1], "w"))
PY
for mode in "" "--pade" "--double" "--double --pade"; do
    name="gjm eval ${mode:-closed form}"
    oclgrind "${checks[@]}" --log "$tmp/gjm.log" "$build/gjm" eval "$tmp/cases.json" -o "$tmp/out.json" $mode \
        >"$tmp/gjm.out" 2>&1
    rc=$?
    [ $rc -eq 0 ] || cat "$tmp/gjm.out" >>"$tmp/gjm.log"
    report "$name" "$tmp/gjm.log" $rc
done
if [ $total -eq 0 ]; then echo "check-ub: no reports"; else echo "check-ub: REPORTS (above)"; fi
[ $total -eq 0 ]
