#!/usr/bin/env bash
# The polarizer benchmark scenes (shared/bench/scenes/polarizers, SCENES.md "Scene B") side by
# side: ours (the sheets' parameters read from the files' extras) and the peer (Mitsuba 3,
# run_peer.py), same spp, printing centre/backlight ratios against the expected ones and the
# time of each. The retarder configurations use the bench's perspective camera here: Mitsuba
# scales the retardance by |cos| off axis (SCENES.md), we keep it (normal-incidence model), so
# those two rows differ by ~0.5-1% by design; test_cl_polarization checks them at normal
# incidence.
#   bash bench/bench_polarizers.sh [SPP] [PEER_VARIANT]   (defaults 256, scalar_spectral_polarized)
set -euo pipefail
cd "$(dirname "$0")/.."
SHARED=${SHARED:-$( [ -d ../shared/bench ] && echo ../shared || echo /work/shared )}
SPP=${1:-256}
VARIANT=${2:-scalar_spectral_polarized}
OUT=out/bench/polarizers
CONFIGS="d000 d030 d045 d060 d090 three_0_45_90 crossed_hwp45 crossed_qwp45"
mkdir -p "$OUT"
[ -x build/render ] || make -j2 build/render
python3 -c 'import mitsuba, numpy, OpenEXR' 2>/dev/null || bash "$SHARED/bench/install_peer.sh"
for c in $CONFIGS; do
  t0=$(date +%s.%N)
  build/render "$SHARED/bench/scenes/polarizers/$c.gltf" -o "$OUT/ours_$c.exr" --spp "$SPP" --exr-float --quiet
  t1=$(date +%s.%N)
  python3 "$SHARED/bench/run_peer.py" --scene "polarizers/$c" --spp "$SPP" --variant "$VARIANT" \
      --out "$OUT" --name "peer_$c" > "$OUT/peer_$c.json"
  peer_s=$(python3 -c "import json; print(json.load(open('$OUT/peer_$c.json'))['seconds_total'])")
  awk -v c="$c" -v a="$t0" -v b="$t1" -v p="$peer_s" 'BEGIN{printf "%s: ours %.2f s, peer %.2f s (import+load+render)\n", c, b-a, p}'
done
python3 bench/polarizers_report.py "$OUT" $CONFIGS
