#!/usr/bin/env bash
# Cornell box benchmark: ours (build/render) against the peer (Mitsuba 3,
# llvm_ad_spectral_polarized) in the same run, several spp each, both against a
# high-spp reference. Prints samples/s, rays/s per stage, RMSE per spp, the
# estimated time to reach RMSE 0.05 and 0.02, and the image means against the
# SCENES.md reference means. Not part of the tests.
#
#   bash bench/bench_cornell.sh [SPP_LIST]      (default "16 64 256")
# Environment: SHARED (default ../shared or /work/shared), REF (reference EXR;
# default out/bench/ref4096.exr, rendered with the peer at 4096 spp, seed 100,
# when missing: ~90 s), RENDER (default build/render), PEER_VARIANT.
set -euo pipefail
cd "$(dirname "$0")/.."
SHARED=${SHARED:-$( [ -d ../shared/bench ] && echo ../shared || echo /work/shared )}
RENDER=${RENDER:-build/render}
VARIANT=${PEER_VARIANT:-llvm_ad_spectral_polarized}
SPPS=${1:-"16 64 256"}
OUT=out/bench
SCENE=$SHARED/bench/scenes/cornell/cornell.gltf
mkdir -p "$OUT"
[ -x "$RENDER" ] || make -j2 "$RENDER"
python3 -c 'import mitsuba, numpy, OpenEXR' 2>/dev/null || bash "$SHARED/bench/install_peer.sh"
REF=${REF:-$OUT/ref4096.exr}
if [ ! -f "$REF" ]; then
  echo "bench: making the reference $REF (peer, 4096 spp, seed 100)" >&2
  python3 "$SHARED/bench/run_peer.py" --scene cornell --spp 4096 --variant llvm_ad_spectral \
      --warmup no --seed 100 --name ref4096 --out "$OUT" > "$OUT/ref.json"
fi
# Warm the kernel binary cache so that our timings exclude the one-off build.
"$RENDER" "$SCENE" -o "$OUT/warm.exr" --spp 1 --quiet > /dev/null
# Our timings come from a run without --profile (the profile waits for every
# launch to time it: ~10% slower); one profiled run at the first spp gives the
# per-stage rays/s.
first=${SPPS%% *}
"$RENDER" "$SCENE" -o "$OUT/ours_profiled.exr" --spp "$first" --seed 1 --quiet --checkpoint 0 \
    --profile-json "$OUT/ours_profile.json" > /dev/null
for spp in $SPPS; do
  t0=$(date +%s.%N)
  frame=$("$RENDER" "$SCENE" -o "$OUT/ours_${spp}.exr" --spp "$spp" --seed 1 --exr-float --quiet \
      --checkpoint 0 --verbose 2>&1 | sed -n 's/.* spp in [0-9]* passes, \([0-9.]*\) s,.*/\1/p')
  t1=$(date +%s.%N)
  echo "{\"spp\": $spp, \"wall_s\": $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.3f", b-a}'), \"frame_s\": ${frame:-0}, \"load\": \"$(cut -d' ' -f1-3 /proc/loadavg)\"}" \
      > "$OUT/ours_${spp}_time.json"
  python3 "$SHARED/bench/run_peer.py" --scene cornell --spp "$spp" --variant "$VARIANT" --seed 1 \
      --name "peer_${spp}" --out "$OUT" > "$OUT/peer_${spp}.json"
  python3 "$SHARED/bench/compare.py" "$OUT/ours_${spp}.exr" "$OUT/peer_${spp}.exr" --ref "$REF" --json \
      > "$OUT/compare_${spp}.json"
done
python3 bench/cornell_report.py "$OUT" $SPPS
