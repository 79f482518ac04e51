#!/usr/bin/env bash
# Our BVH traversal (build/bench/bench_traversal, PoCL) against Embree 4 (the kit's
# embree_rays.py) on the same triangles and ray files, in one run, then our hits
# checked against Embree's with the kit's check_hits.py. Prints a Markdown table;
# the JSON lines and the check reports stay in build/traversal/.
#
#   bash bench/run_traversal.sh                 # both scenes, both ray kinds, 1M rays
#   SCENES=cornell_bumpy KINDS=incoherent N=1000000 REPEAT=5 bash bench/run_traversal.sh
#
# Needs: python3 with numpy and embreex (pip install embreex==4.4.0.post1 numpy, or
# bash shared/bench/install_peer.sh); the kit in $KIT (default ../shared/bench/traversal).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
KIT=${KIT:-$ROOT/../shared/bench/traversal}
OUT=${OUT:-$ROOT/build/traversal}
SCENES=${SCENES:-"cornell cornell_bumpy"}
KINDS=${KINDS:-"primary incoherent"}
N=${N:-1000000}
REPEAT=${REPEAT:-5}
LOCAL=${LOCAL:-256}
PY=${PYTHON:-python3}

[ -f "$KIT/embree_rays.py" ] || { echo "run_traversal: traversal kit not found in $KIT (set KIT=)" >&2; exit 1; }
$PY -c 'import numpy, embreex' 2>/dev/null || {
  echo "run_traversal: python3 lacks numpy/embreex: pip install embreex==4.4.0.post1 numpy" >&2; exit 1; }
mkdir -p "$OUT"
make -C "$ROOT" -s build/bench/bench_traversal
BENCH=$ROOT/build/bench/bench_traversal
RES=$OUT/results.jsonl
: > "$RES"

scene_gltf() {
  case $1 in
    cornell) echo "$KIT/../scenes/cornell/cornell.gltf" ;;
    *) echo "$OUT/$1.gltf" ;;
  esac
}

for s in $SCENES; do
  if [ "$s" != cornell ] && [ ! -f "$OUT/$s.gltf" ]; then
    $PY "$KIT/make_scene.py" --out "$OUT" --name "$s" >/dev/null
  fi
  g=$(scene_gltf "$s")
  [ -f "$OUT/$s.tris" ] || $PY "$ROOT/bench/traversal_triangles.py" --kit "$KIT" --scene "$g" --out "$OUT/$s.tris" >/dev/null
done
# the rays depend only on the camera and the bounding box, which both scenes share
ray_scene=$(scene_gltf "$(echo $SCENES | awk '{print $NF}')")
for k in $KINDS; do
  [ -f "$OUT/rays_${k}_$N.bin" ] || $PY "$KIT/make_rays.py" --scene "$ray_scene" --kind "$k" --n "$N" --seed 1 \
      --out "$OUT/rays_${k}_$N.bin" >/dev/null
done

for s in $SCENES; do
  g=$(scene_gltf "$s")
  for k in $KINDS; do
    rays=$OUT/rays_${k}_$N.bin
    cell="$s $k"
    echo "== $cell" >&2
    for q in closest any; do
      for th in 1 2; do
        hits=()
        [ $q = closest ] && [ $th = 1 ] && hits=(--out-hits "$OUT/embree_${s}_${k}.bin")
        $PY "$KIT/embree_rays.py" --scene "$g" --rays "$rays" --query $q --threads $th --repeat "$REPEAT" "${hits[@]}" \
          | sed "s/^{/{\"side\": \"embree\", \"cell\": \"$cell\", /" >> "$RES"
      done
    done
    for th in 1 2; do
      env_th=()
      [ $th = 1 ] && env_th=(POCL_MAX_PTHREAD_COUNT=1)
      hits=()
      [ $th = 1 ] && hits=(--hits "$OUT/ours_${s}_${k}.bin")
      env "${env_th[@]}" "$BENCH" --tris "$OUT/$s.tris" --rays "$rays" --repeat "$REPEAT" --local "$LOCAL" \
        --label "$cell" "${hits[@]}" | sed "s/^{/{\"side\": \"gjpt\", \"cell\": \"$cell\", \"nthreads\": $th, /" >> "$RES"
    done
    $PY "$KIT/check_hits.py" --scene "$g" --rays "$rays" --hits "$OUT/ours_${s}_${k}.bin" \
        --ref "$OUT/embree_${s}_${k}.bin" > "$OUT/check_${s}_${k}.json" || true
  done
done

$PY - "$RES" "$OUT" <<'EOF'
import json, sys, os
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
out = sys.argv[2]
def get(side, cell, q, th):
    for r in rows:
        if r['side'] == side and r['cell'] == cell and r['query'] == q and \
           int(r.get('nthreads', r.get('threads'))) == th:
            return r
cells = []
for r in rows:
    if r['cell'] not in cells: cells.append(r['cell'])
print('| scene | rays | query | Embree 1T | ours 1T | ratio | Embree 2T | ours 2T | ratio | hit fraction (ours/Embree) |')
print('|---|---|---|---|---|---|---|---|---|---|')
for c in cells:
    for q in ('closest', 'any'):
        e1, o1, e2, o2 = get('embree', c, q, 1), get('gjpt', c, q, 1), get('embree', c, q, 2), get('gjpt', c, q, 2)
        f = lambda r: r['mrays_per_s_median'] if r else float('nan')
        print(f"| {c.split()[0]} | {c.split()[1]} | {q} | {f(e1):.2f} | {f(o1):.2f} | {f(o1)/f(e1):.2f} | "
              f"{f(e2):.2f} | {f(o2):.2f} | {f(o2)/f(e2):.2f} | {o1['hit_fraction']:.4f} / {e1['hit_fraction']:.4f} |")
print()
print('| scene | rays | our build (s) | bytes/tri | Embree build (s) | hits vs Embree: agree / tie / near-edge / BAD | max rel t diff (same tri) |')
print('|---|---|---|---|---|---|---|')
for c in cells:
    s, k = c.split()
    o, e = get('gjpt', c, 'closest', 1), get('embree', c, 'closest', 1)
    try:
        ch = json.load(open(os.path.join(out, f'check_{s}_{k}.json')))
        v = ch['vs_ref']
        bad = v['bad_t_mismatch_same_triangle'] + v['bad_other'] + v['hit_vs_miss']
        chk = f"{v['agree']} / {v['tolerated_tie']} / {v['tolerated_near_edge']} / {bad}" + ('' if ch['ok'] else ' (FAIL)')
        rel = f"{v['same_triangle_rel_t_max']:.1e}"
    except Exception as ex:
        chk, rel = f'check failed: {ex}', '-'
    print(f"| {s} | {k} | {o['build_s']:.2f} | {o['bytes_per_triangle']:.1f} | {e['build_s']:.2f} | {chk} | {rel} |")
load = [r.get('loadavg_before') for r in rows]
print(f"\nloadavg before the runs: first {load[0]}, last {load[-1]}")
EOF
