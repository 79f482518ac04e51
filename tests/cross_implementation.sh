#!/usr/bin/env bash
# The cross-implementation render check (part of make test): every scene in scenes/ rendered
# on the first device of each of two OpenCL implementations (tests/run_tests.sh lists them),
# 96x96 pixels, 32 samples per pixel, the same seed; per scene and channel the means must agree
# within 0.5% or 4 standard errors of the difference (tools/exr_means.c prints the figures).
#   tests/cross_implementation.sh RENDER EXR_MEANS DEVICE_A DEVICE_B
# Exit 0 when every scene agrees, 1 otherwise.
set -u
render=$1 means=$2 dev_a=$3 dev_b=$4
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'bash tests/keep_exrs.sh "$out" "cross_implementation_$(basename "$out")"; rm -rf "$out"' EXIT  # keeps on request
echo "cross-implementation renders: device $dev_a against device $dev_b (96x96, 32 spp, seed 7)"
# The two implementations render at once, each its scenes in turn (a render's program build is
# one thread of its implementation's compiler: on two cores the two lists overlap); the means
# are then compared scene by scene, in the same order as before.
render_all() {   # device: every scene on it, each render's status into $out/NAME.DEVICE.rc
    local d=$1 scene name extra
    for scene in scenes/*.gltf; do
        name=$(basename "$scene" .gltf)
        extra=()
        [ "$name" = sky_spheres ] && extra=(--sky 30,90,2)   # the scene made for --sky (docs/sky.md)
        "$render" "$scene" --device "$d" --width 96 --height 96 --spp 32 --seed 7 ${extra[@]+"${extra[@]}"} \
            -o "$out/$name.$d.exr" >"$out/$name.$d.log" 2>&1
        echo $? >"$out/$name.$d.rc"
    done
}
render_all "$dev_a" &
pid_a=$!
render_all "$dev_b"
wait $pid_a
bad=0
for scene in scenes/*.gltf; do
    name=$(basename "$scene" .gltf)
    for d in "$dev_a" "$dev_b"; do
        if [ "$(cat "$out/$name.$d.rc" 2>/dev/null)" != 0 ]; then
            echo "$name: render on device $d failed:"; tail -5 "$out/$name.$d.log"; bad=1; continue 2
        fi
    done
    "$means" "$out/$name.$dev_a.exr" "$out/$name.$dev_b.exr" "$name" || bad=1
done
[ $bad -eq 0 ] && echo "cross-implementation renders: every scene agrees" || echo "cross-implementation renders: DISAGREE"
exit $bad
