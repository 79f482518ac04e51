#!/usr/bin/env bash
# Noise per sample split into luminance and chroma, and time to a target RMSE, ours against
# the peer (Mitsuba 3), on the glass-and-metal Cornell boxes (bench/make_glass_metal_scenes.py):
#   glass_metal         smooth glass small box, smooth gold large box (bench_polarization.sh's)
#   rough_glass_copper  rough glass (r 0.3) and rough copper (r 0.3)
#   rough_gold_copper   rough copper (r 0.2) and rough gold (r 0.35)
# For each scene bench/noise_split.py renders ours and the peer at SPP with seeds 1 and 2 (the
# peer in two variants: llvm_ad_spectral, intensity only, and llvm_ad_spectral_polarized, the
# same polarized transport as ours and as the reference) and prints the per-sample noise
# variance of the pair difference (RGB, luminance Y, chroma = RGB minus the grey of the same
# Y; also with the 0.1% worst pixels dropped and as the median over 16x16 blocks of the block
# ratio), the RMSE at SPP against a
# reference (the peer llvm_ad_spectral_polarized at REF_SPP, seed 100), samples/s (ours: the
# render's own figure, set-up excluded; the peer: its timed second render call, JIT excluded)
# and the time to RMSE TARGET as t * (RMSE / TARGET)^2 (RMSE ~ 1/sqrt(spp)), then the same ratio
# from ROUNDS rounds of timing renders in which ours and the peer alternate (noise_split.py
# --timing-rounds: the median over the rounds, which this VM's speed swings move much less than the
# single pair of main renders). Run it on a quiet machine: the noise figures do not depend on the
# load, the times do. Results in bench/chroma.md.
#
#   bash bench/bench_chroma.sh [SPP]        (default 256)
# Environment: SHARED (default ../shared or /work/shared), RENDER (default build/render),
# RES (default 128), REF_SPP (default 1024), TARGET (default 0.05), OUT (default out/chroma),
# ROUNDS (interleaved timing rounds, default 5; 0: none), TIMING_SPP (their spp, default SPP),
# PYTHON (default .venv/bin/python, else python3), OURS_ARGS (extra arguments of our render,
# e.g. "--rr-depth 5"), SCENES (default: the three above), LABEL (default now), PEER_VARIANTS
# (default "llvm_ad_spectral llvm_ad_spectral_polarized"), OURS_DEVICES (our render on each of
# these OpenCL devices, as --device takes them; default: each CPU implementation that
# render --list-devices shows, PoCL ("Portable") and Intel's CPU runtime ("Intel"), with
# OCL_ICD_VENDORS set to build/opencl-vendors as make test does; none of them: the default device).
set -euo pipefail
cd "$(dirname "$0")/.."
SHARED=${SHARED:-$( [ -d ../shared/bench ] && echo ../shared || echo /work/shared )}
SHARED=$(cd "$SHARED" && pwd)
RENDER=${RENDER:-build/render}
SPP=${1:-256}
RES=${RES:-128}
REF_SPP=${REF_SPP:-1024}
TARGET=${TARGET:-0.05}
OUT=${OUT:-out/chroma}
LABEL=${LABEL:-now}
SCENES=${SCENES:-glass_metal rough_glass_copper rough_gold_copper}
PEER_VARIANTS=${PEER_VARIANTS:-llvm_ad_spectral llvm_ad_spectral_polarized}
PYTHON=${PYTHON:-$( [ -x .venv/bin/python ] && echo .venv/bin/python || echo python3 )}
mkdir -p "$OUT"
[ -x "$RENDER" ] || make -j2 "$RENDER"
if [ -z "${OCL_ICD_VENDORS:-}" ] && [ -d build/opencl-vendors ]; then
  export OCL_ICD_VENDORS=$PWD/build/opencl-vendors
fi
if [ -z "${OURS_DEVICES+set}" ]; then
  listed=$("$RENDER" --list-devices 2>/dev/null || true)
  OURS_DEVICES=
  grep -q '^platform: Portable Computing Language' <<<"$listed" && OURS_DEVICES="Portable"
  grep -q '^platform: Intel(R) OpenCL' <<<"$listed" && OURS_DEVICES="${OURS_DEVICES:+$OURS_DEVICES }Intel"
fi
"$PYTHON" -c 'import mitsuba, numpy, OpenEXR' 2>/dev/null || bash "$SHARED/bench/install_peer.sh"

"$PYTHON" bench/make_glass_metal_scenes.py "$SHARED/bench/scenes/cornell" "$OUT/scenes"
extra=()
for a in ${OURS_ARGS:-}; do extra+=("--ours-arg=$a"); done
for v in $PEER_VARIANTS; do extra+=("--variant=$v"); done
for d in $OURS_DEVICES; do extra+=("--ours-device=$d"); done
printf 'bench_chroma: %s spp, %sx%s, reference peer llvm_ad_spectral_polarized %s spp, target RMSE %s, ours on: %s\n' \
  "$SPP" "$RES" "$RES" "$REF_SPP" "$TARGET" "${OURS_DEVICES:-the default device}"
for scene in $SCENES; do
  # one untimed render first: the kernel build (or its cache) is not in the timed ones
  for d in ${OURS_DEVICES:-default}; do
    dev=()
    [ "$d" = default ] || dev=(--device "$d")
    "$RENDER" "$OUT/scenes/$scene.gltf" -o "$OUT/warm.exr" --spp 1 --quiet --width 64 --height 64 \
      "${dev[@]}" > /dev/null 2>&1
  done
  "$PYTHON" bench/noise_split.py --gltf "$OUT/scenes/$scene.gltf" --xml "$OUT/scenes/$scene.xml" --name "$scene" \
    --label "$LABEL" --spp "$SPP" --res "$RES" --ref-spp "$REF_SPP" --out "$OUT" --render "$RENDER" \
    --shared "$SHARED" --timing --target "$TARGET" --timing-rounds "${ROUNDS:-5}" --timing-spp "${TIMING_SPP:-$SPP}" \
    ${extra[@]+"${extra[@]}"}
done
