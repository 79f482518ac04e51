#!/usr/bin/env bash
# The cost of polarization (not a test). Two scenes:
#   cornell       the bench's Cornell box (diffuse only: the Jones state is set up
#                 but every bounce depolarizes);
#   glass_metal   the same box with the small box made of glass (smooth dielectric,
#                 n 1.5: KHR_materials_transmission + KHR_materials_volume, i.e. a
#                 medium mesh with a dielectric boundary) and the large box of gold
#                 (GJPT_materials_conductor Au, smooth); the Mitsuba twin uses
#                 `dielectric` int_ior 1.5 and `conductor` material Au.
# Each rendered by ours with the full Jones path state and with the scalar build
# (GJPT_NO_POLARIZATION=1: intensity only, Fresnel as unpolarized averages), and by
# the peer (Mitsuba 3) scalar_spectral_polarized and llvm_ad_spectral_polarized, at
# the same spp, 256x256, max_depth 8. Prints samples/s, RMSE against a reference
# (the peer llvm_ad_spectral_polarized at REF_SPP, seed 100) and the time to reach
# RMSE 0.05 (t * (RMSE / 0.05)^2: RMSE ~ 1/sqrt(spp)), and the cost of polarization
# = 1 - (samples/s full) / (samples/s scalar build).
#
#   bash bench/bench_polarization.sh [SPP]     (default 64)
# Environment: SHARED (default ../shared or /work/shared), RENDER (default
# build/render), REF_SPP (default 1024), SCALAR_SPP (peer scalar variant spp, default
# SPP/4: it is slow), OUT (default out/bench_pol).
set -euo pipefail
cd "$(dirname "$0")/.."
SHARED=${SHARED:-$( [ -d ../shared/bench ] && echo ../shared || echo /work/shared )}
SHARED=$(cd "$SHARED" && pwd)
RENDER=${RENDER:-build/render}
SPP=${1:-64}
REF_SPP=${REF_SPP:-1024}
SCALAR_SPP=${SCALAR_SPP:-$(( SPP / 4 > 0 ? SPP / 4 : 1 ))}
OUT=${OUT:-out/bench_pol}
mkdir -p "$OUT"
[ -x "$RENDER" ] || make -j2 "$RENDER"
python3 -c 'import mitsuba, numpy, OpenEXR' 2>/dev/null || bash "$SHARED/bench/install_peer.sh"

# The glass-and-metal scene, both formats, from the Cornell box files.
python3 - "$SHARED/bench/scenes/cornell" "$OUT" <<'EOF'
import json, os, shutil, sys
src, out = sys.argv[1], sys.argv[2]
g = json.load(open(os.path.join(src, 'cornell.gltf')))
for b in g['buffers']:   # the buffer next to the new file (relative uri)
    shutil.copyfile(os.path.join(src, b['uri']), os.path.join(out, os.path.basename(b['uri'])))
    b['uri'] = os.path.basename(b['uri'])
mats = g['materials']
mats.append({'name': 'glass', 'pbrMetallicRoughness': {'baseColorFactor': [1, 1, 1, 1], 'metallicFactor': 0, 'roughnessFactor': 0},
             'extensions': {'KHR_materials_transmission': {'transmissionFactor': 1},
                            'KHR_materials_ior': {'ior': 1.5},
                            'KHR_materials_volume': {'thicknessFactor': 1}}})
mats.append({'name': 'gold', 'pbrMetallicRoughness': {'baseColorFactor': [1, 0.78, 0.34, 1], 'metallicFactor': 1, 'roughnessFactor': 0},
             'extensions': {'GJPT_materials_conductor': {'metal': 'Au'}}})
for m in g['meshes']:
    if m['name'] == 'small-box': m['primitives'][0]['material'] = len(mats) - 2
    if m['name'] == 'large-box': m['primitives'][0]['material'] = len(mats) - 1
for e in ('KHR_materials_transmission', 'KHR_materials_ior', 'KHR_materials_volume', 'GJPT_materials_conductor'):
    if e not in g.setdefault('extensionsUsed', []): g['extensionsUsed'].append(e)
json.dump(g, open(os.path.join(out, 'glass_metal.gltf'), 'w'), indent=1)
x = open(os.path.join(src, 'cornell.xml')).read()
x = x.replace('value="meshes/', 'value="%s/meshes/' % src)
x = x.replace('<shape type="ply" id="small-box">\n        <string name="filename" value="%s/meshes/small-box.ply"/>\n        <boolean name="face_normals" value="true"/>\n        <ref id="white"/>' % src,
              '<shape type="ply" id="small-box">\n        <string name="filename" value="%s/meshes/small-box.ply"/>\n        <boolean name="face_normals" value="true"/>\n        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1.0"/></bsdf>' % src)
x = x.replace('<shape type="ply" id="large-box">\n        <string name="filename" value="%s/meshes/large-box.ply"/>\n        <boolean name="face_normals" value="true"/>\n        <ref id="white"/>' % src,
              '<shape type="ply" id="large-box">\n        <string name="filename" value="%s/meshes/large-box.ply"/>\n        <boolean name="face_normals" value="true"/>\n        <bsdf type="conductor"><string name="material" value="Au"/></bsdf>' % src)
assert x.count('dielectric') == 1 and x.count('conductor') == 1, 'cornell.xml layout changed'
open(os.path.join(out, 'glass_metal.xml'), 'w').write(x)
EOF

declare -A GLTF XML
GLTF[cornell]=$SHARED/bench/scenes/cornell/cornell.gltf
XML[cornell]=cornell
GLTF[glass_metal]=$OUT/glass_metal.gltf
XML[glass_metal]=$OUT/glass_metal.xml

now() { date +%s.%N; }
# Our render: prints "samples_per_s seconds" (render time from --verbose; setup excluded).
ours() { # scene spp name [env...]
  local scene=$1 spp=$2 name=$3; shift 3
  env "$@" "$RENDER" "${GLTF[$scene]}" -o "$OUT/${name}.exr" --spp "$spp" --seed 1 --exr-float --quiet \
      --checkpoint 0 --width 256 --height 256 --verbose 2>&1 | sed -n 's/.* in [0-9]* passes, \([0-9.]*\) s, \([0-9.]*\) Msamples\/s.*/\2 \1/p'
}
peer() { # scene spp variant name seed
  python3 "$SHARED/bench/run_peer.py" --scene "${XML[$1]}" --spp "$2" --variant "$3" --seed "$5" \
      --name "$4" --out "$OUT" | tail -1
}
rmse() { # image ref
  python3 - "$1" "$2" <<'EOF'
import sys, numpy as np, OpenEXR
def rd(p):
    with OpenEXR.File(p, separate_channels=True) as f:
        c = f.channels(); return np.stack([np.asarray(c[k].pixels, float) for k in 'RGB'], -1)
a, b = rd(sys.argv[1]), rd(sys.argv[2])
print('%.5f %.5f %.5f %.5f' % (np.sqrt(np.mean((a - b) ** 2)), a.mean(), b.mean(), (a.mean() - b.mean()) / b.mean()))
EOF
}

printf '\nbench_polarization: %s spp (peer scalar variant %s spp), 256x256, max_depth 8; reference: peer llvm_ad_spectral_polarized %s spp\n' "$SPP" "$SCALAR_SPP" "$REF_SPP"
for scene in cornell glass_metal; do
  ref=$OUT/ref_${scene}.exr
  if [ ! -f "$ref" ]; then
    peer "$scene" "$REF_SPP" llvm_ad_spectral_polarized "ref_${scene}" 100 > "$OUT/ref_${scene}.json"
    mv "$(ls -t "$OUT"/ref_${scene}*.exr | head -1)" "$ref" 2>/dev/null || true
  fi
  "$RENDER" "${GLTF[$scene]}" -o "$OUT/warm.exr" --spp 1 --quiet --width 64 --height 64 > /dev/null 2>&1
  GJPT_NO_POLARIZATION=1 "$RENDER" "${GLTF[$scene]}" -o "$OUT/warm.exr" --spp 1 --quiet --width 64 --height 64 > /dev/null 2>&1
  printf '\n%s\n%-34s %12s %9s %9s %10s %14s\n' "$scene" "renderer" "Msamples/s" "seconds" "RMSE" "mean bias" "t(RMSE 0.05) s"
  read -r full_rate full_s <<< "$(ours "$scene" "$SPP" "ours_full_${scene}")"
  read -r nopol_rate nopol_s <<< "$(ours "$scene" "$SPP" "ours_scalar_${scene}" GJPT_NO_POLARIZATION=1)"
  for kind in full scalar; do
    if [ $kind = full ]; then rate=$full_rate; secs=$full_s; label="ours, Jones path state"; else rate=$nopol_rate; secs=$nopol_s; label="ours, scalar build"; fi
    read -r e _ _ bias <<< "$(rmse "$OUT/ours_${kind}_${scene}.exr" "$ref")"
    printf '%-34s %12.3f %9.2f %9.4f %+9.2f%% %14.2f\n' "$label" "$rate" "$secs" "$e" "$(echo "$bias * 100" | bc -l)" \
      "$(echo "$secs * ($e / 0.05)^2" | bc -l)"
  done
  for variant in scalar_spectral_polarized llvm_ad_spectral_polarized; do
    spp_v=$SPP; [ $variant = scalar_spectral_polarized ] && spp_v=$SCALAR_SPP
    js=$(peer "$scene" "$spp_v" "$variant" "peer_${variant}_${scene}" 1)
    exr=$(echo "$js" | python3 -c 'import json,sys; print(json.load(sys.stdin)["exr"])')
    secs=$(echo "$js" | python3 -c 'import json,sys; print(json.load(sys.stdin)["seconds_render"])')
    rate=$(echo "$js" | python3 -c 'import json,sys; print(json.load(sys.stdin)["samples_per_s"] / 1e6)')
    read -r e _ _ bias <<< "$(rmse "$exr" "$ref")"
    printf '%-34s %12.3f %9.2f %9.4f %+9.2f%% %14.2f\n' "peer $variant ($spp_v spp)" "$rate" "$secs" "$e" \
      "$(echo "$bias * 100" | bc -l)" "$(echo "$secs * ($e / 0.05)^2" | bc -l)"
  done
  printf 'cost of polarization (ours): %.1f%% of throughput\n' "$(echo "(1 - $full_rate / $nopol_rate) * 100" | bc -l)"
done
