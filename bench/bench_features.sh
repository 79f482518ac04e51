#!/usr/bin/env bash
# The cost per sample of the optics features of issue 11, each against the same scene without it,
# in one run on one machine (issue 11: "the cost per sample of each new feature relative to the
# same scene without it"). Prints, per pair, our samples/s with and without the feature and the
# ratio (time per sample with / without). Not part of the tests; run on a quiet machine.
#
#   bash bench/bench_features.sh [SPP] [RES]        (defaults 64 spp, 256 x 256)
#
# The pairs (the "without" scene is the same glTF with the feature's key changed, written by
# bench/feature_variants.py into out/bench/features/):
#   uniaxial double refraction  scenes/calcite_rhomb.gltf, "double_refraction" true / false (mean index)
#   biaxial double refraction   scenes/aragonite_block.gltf, the same
#   Rayleigh scattering medium  scenes/rayleigh_beam.gltf, with / without the medium's scattering
#   Rayleigh slab (sky)         scenes/rayleigh_sky.gltf, the same
#   analytic polarized sky      scenes/sky_spheres.gltf, --sky 30,0 / a uniform environment
#   polarized transport         scenes/cornell_box.gltf, default / --no-polarization
# RENDER (default build/render) names the renderer; each render is preceded by a 1-spp warm-up so
# that the program build (cached) is not timed.
set -euo pipefail
cd "$(dirname "$0")/.."
RENDER=${RENDER:-build/render}
SPP=${1:-64}
RES=${2:-256}
OUT=out/bench/features
mkdir -p "$OUT"
[ -x "$RENDER" ] || make -j2 "$RENDER"
python3 bench/feature_variants.py "$OUT"

# seconds of rendering (the render's own "N spp in P passes, S s" line: setup and build excluded)
render_seconds() {
  local scene=$1; shift
  "$RENDER" "$scene" -o "$OUT/warm.exr" --spp 1 --width 32 --height 32 --quiet "$@" > /dev/null 2>&1
  "$RENDER" "$scene" -o "$OUT/run.exr" --spp "$SPP" --width "$RES" --height "$RES" --seed 1 --quiet \
      --checkpoint 0 --verbose "$@" 2>&1 | sed -n 's/.* spp in [0-9]* passes, \([0-9.]*\) s,.*/\1/p' | tail -1
}

printf '%-30s %12s %12s %10s\n' "feature" "with (Ms/s)" "without" "cost"
pair() {
  local name=$1 with=$2 without=$3; shift 3
  local args_with=() args_without=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do args_with+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  args_without=("$@")
  local tw tn
  tw=$(render_seconds "$with" "${args_with[@]+"${args_with[@]}"}")
  tn=$(render_seconds "$without" "${args_without[@]+"${args_without[@]}"}")
  python3 - "$name" "$tw" "$tn" "$SPP" "$RES" <<'EOF'
import sys
name, tw, tn, spp, res = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
n = spp * res * res / 1e6
print(f"{name:<30} {n / tw:12.3f} {n / tn:12.3f} {tw / tn:9.2f}x")
EOF
}

pair "uniaxial double refraction" scenes/calcite_rhomb.gltf "$OUT/calcite_rhomb_mean_index.gltf"
pair "biaxial double refraction" scenes/aragonite_block.gltf "$OUT/aragonite_block_mean_index.gltf"
pair "Rayleigh scattering (beam)" scenes/rayleigh_beam.gltf "$OUT/rayleigh_beam_no_scattering.gltf"
pair "Rayleigh scattering (slab)" scenes/rayleigh_sky.gltf "$OUT/rayleigh_sky_no_scattering.gltf"
pair "analytic polarized sky" scenes/sky_spheres.gltf scenes/sky_spheres.gltf --sky 30,0 -- --env-color 1,1,1
pair "polarized transport" scenes/cornell_box.gltf scenes/cornell_box.gltf -- --no-polarization
