#!/usr/bin/env bash
# Renders every scene of scenes/ and of the test data (tests/data/render, tests/data/scenes/
# external) at a small size with two builds and compares the images bit for bit: the
# refactoring check (behaviour unchanged means every image identical).
#
#   tools/check_images.sh [BASE_REV]     BASE_REV (default HEAD) against the working tree
#
# BASE_REV is built in a temporary git worktree; the working tree is built with `make all`.
# Each scene is rendered at 32x32, 4 spp, seed 1, float EXR with the XYZ and Stokes layers
# (so every polarization channel is compared too); a few scenes again with --no-polarization (no Stokes),
# --analyzer and an environment colour. Identical files print `same`; others print the
# largest absolute difference over all channels (build/tools/exr_diff). Exit 0 when every
# image is identical, 1 when any differs, 2 on a build or render failure.
# CHECK_IMAGES_KEEP=DIR keeps the images (DIR/base, DIR/work). CHECK_IMAGES_WORK_OPTIONS=OPTS builds
# the working tree's render program with OPTS too (GJPT_CL_OPTIONS): e.g. -DGJ_TARGET_GPU, the
# GPU variants of the kernels, against the CPU's on the same device.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
base_rev=${1:-HEAD}
tmp=$(mktemp -d /tmp/gjpt_check_images.XXXXXX)
keep=${CHECK_IMAGES_KEEP:-}
cleanup() {
    git -C "$root" worktree remove --force "$tmp/base_tree" >/dev/null 2>&1
    rm -rf "$tmp"
}
trap cleanup EXIT

echo "check_images: building the working tree"
make -s all build/tools/exr_diff >"$tmp/build_work.log" 2>&1 || { cat "$tmp/build_work.log"; exit 2; }
echo "check_images: building $base_rev ($(git rev-parse --short "$base_rev")) in a worktree"
git worktree add --detach "$tmp/base_tree" "$base_rev" >/dev/null 2>&1 || { echo "cannot check out $base_rev"; exit 2; }
# the uplift table is data built by make (about 10 s): reuse the working tree's when present
[ -f data/rgb2spec_srgb.bin ] && mkdir -p "$tmp/base_tree/data" && cp data/rgb2spec_srgb.bin "$tmp/base_tree/data/"
make -s -C "$tmp/base_tree" all >"$tmp/build_base.log" 2>&1 || { cat "$tmp/build_base.log"; exit 2; }

scenes=(scenes/*.gltf tests/data/render/*.gltf tests/data/render/polarizers/*.gltf
        tests/data/render/textures/*.gltf tests/data/scenes/external/*/glTF*/*.gl*)
# --stokes on every run but the scalar one (render refuses Stokes layers with --no-polarization)
common=(--width 32 --height 32 --spp 4 --seed 1 --exr-float --xyz --quiet --checkpoint 0)
# name | scene | extra options
runs=()
for s in "${scenes[@]}"; do
    n=${s//\//_}; runs+=("${n%.*}|$s|--stokes")
done
runs+=("cornell_nopol|scenes/cornell_box.gltf|--no-polarization")
runs+=("polarizers_analyzer|scenes/polarizers.gltf|--stokes --analyzer 30")
runs+=("metal_env|scenes/metal_spheres.gltf|--stokes --env-color 0.2,0.3,0.5")
runs+=("wedge_depth3|scenes/birefringent_wedge.gltf|--stokes --max-depth 3 --rr-depth 2")

mkdir -p "$tmp/base" "$tmp/work"
same=0; diff=0; fail=0
for r in "${runs[@]}"; do
    IFS='|' read -r name scene extra <<<"$r"
    # shellcheck disable=SC2086
    if ! "$tmp/base_tree/build/render" "$root/$scene" -o "$tmp/base/$name.exr" "${common[@]}" $extra \
            >"$tmp/base/$name.log" 2>&1; then
        echo "FAIL   $name: the base build failed:"; tail -3 "$tmp/base/$name.log"; fail=$((fail + 1)); continue
    fi
    # shellcheck disable=SC2086
    if ! GJPT_CL_OPTIONS="${CHECK_IMAGES_WORK_OPTIONS:-${GJPT_CL_OPTIONS:-}}" \
            "$root/build/render" "$root/$scene" -o "$tmp/work/$name.exr" "${common[@]}" $extra \
            >"$tmp/work/$name.log" 2>&1; then
        echo "FAIL   $name: the working tree's build failed:"; tail -3 "$tmp/work/$name.log"; fail=$((fail + 1)); continue
    fi
    if cmp -s "$tmp/base/$name.exr" "$tmp/work/$name.exr"; then
        printf 'same   %s\n' "$name"; same=$((same + 1))
    else
        printf 'DIFF   %s: %s\n' "$name" "$("$root/build/tools/exr_diff" "$tmp/base/$name.exr" "$tmp/work/$name.exr")"
        diff=$((diff + 1))
    fi
done
if [ -n "$keep" ]; then mkdir -p "$keep" && cp -r "$tmp/base" "$tmp/work" "$keep/"; fi
echo "check_images: $same same, $diff different, $fail failed (of ${#runs[@]})"
[ $fail -gt 0 ] && exit 2
[ $diff -gt 0 ] && exit 1
exit 0
