#!/usr/bin/env bash
# Load (issue 10): many renders on one machine, two at a time, give the images they give
# alone, and the kernel binary cache survives two processes that fill it at once.
# 1. Two renders start together on an empty cache folder: both compile and write the same
#    cache entry (each to its own temporary file, then rename: host/cl/program.c); both
#    succeed with the same image, no temporary file is left, and a third render loads the
#    entry and gives the same image again.
# 2. A 64-render batch (every scene in scenes/ with several options) run two at a time
#    (xargs -P 2) gives, render for render, bit for bit the images of the same renders run one
#    after the other.
#   RENDER (default build/render), EXR_DIFF (default build/tools/exr_diff)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
render=$(realpath "${RENDER:-$root/build/render}")
exr_diff=$(realpath "${EXR_DIFF:-$root/build/tools/exr_diff}")
[ -x "$exr_diff" ] || { echo "load test: no $exr_diff (make build/tools/exr_diff)"; exit 1; }
tmp=$(mktemp -d /tmp/gjpt-load.XXXXXX)
trap 'bash "$root/tests/keep_exrs.sh" "$tmp"; rm -rf "$tmp"' EXIT  # keeps its EXRs on request
fail() { echo "load test: FAIL: $*"; exit 1; }
scene=$root/tests/data/render/cornell.gltf

# 1. the cache, filled by two processes at once (POCL_KERNEL_CACHE=0: on PoCL with its own
#    kernel cache and work-group specialization both on gjpt keeps no binaries, and the caller
#    may have the specialization on: host/cl/program.c gj_cl_binary_cache_applies)
mkdir -p "$tmp/cache"
small=(--width 8 --height 8 --spp 1 --quiet --checkpoint 0)
GJPT_CACHE_DIR=$tmp/cache POCL_KERNEL_CACHE=0 "$render" "$scene" -o "$tmp/c1.exr" "${small[@]}" 2>"$tmp/c1.err" &
p1=$!
GJPT_CACHE_DIR=$tmp/cache POCL_KERNEL_CACHE=0 "$render" "$scene" -o "$tmp/c2.exr" "${small[@]}" 2>"$tmp/c2.err" &
p2=$!
wait $p1 || fail "the first of two concurrent renders failed: $(cat "$tmp/c1.err")"
wait $p2 || fail "the second of two concurrent renders failed: $(cat "$tmp/c2.err")"
entries=$(find "$tmp/cache" -type f | wc -l)
leftovers=$(find "$tmp/cache" -name '*.tmp' | wc -l)
[ "$entries" -ge 1 ] || fail "the cache folder is empty after two renders"
[ "$leftovers" = 0 ] || fail "temporary files left in the cache: $(find "$tmp/cache" -name '*.tmp')"
before=$(find "$tmp/cache" -type f -newer "$tmp/c1.exr" | wc -l)
GJPT_CACHE_DIR=$tmp/cache POCL_KERNEL_CACHE=0 "$render" "$scene" -o "$tmp/c3.exr" "${small[@]}" || fail "a render from the cache failed"
after=$(find "$tmp/cache" -type f -newer "$tmp/c1.exr" | wc -l)
[ "$before" = "$after" ] || fail "the third render rewrote the cache instead of loading it"
for k in 2 3; do
    "$exr_diff" "$tmp/c1.exr" "$tmp/c$k.exr" >/dev/null || fail "render $k differs: $("$exr_diff" "$tmp/c1.exr" "$tmp/c$k.exr")"
done
echo "load test: two renders filled an empty cache at once ($entries entries, no temporary files); a third loaded it; 3 equal images"

# 2. the batch
jobs=$tmp/jobs.txt
: > "$jobs"
n=0
variants=("" "--stokes" "--no-polarization" "--max-depth 3" "--seed 7" "--spp 3")
while [ $n -lt 64 ]; do
    for s in "$root"/scenes/*.gltf; do
        for v in "${variants[@]}"; do
            [ $n -lt 64 ] || break 2
            echo "$n $s${v:+ $v}" >> "$jobs"  # no trailing blank: xargs -L would join the next line
            n=$((n + 1))
        done
    done
done
run_job() {   # index scene [options...]; writes $OUT_DIR/<index>.exr
    local i=$1 s=$2
    shift 2
    # shellcheck disable=SC2068
    "$RENDER_BIN" "$s" -o "$OUT_DIR/$i.exr" --width 16 --height 16 --spp 2 --quiet --checkpoint 0 $@ 2>"$OUT_DIR/$i.err"
}
export -f run_job
export RENDER_BIN=$render
mkdir -p "$tmp/solo" "$tmp/pair"
t0=$(date +%s.%N)
OUT_DIR=$tmp/solo xargs -P 1 -L 1 bash -c 'run_job "$@"' _ < "$jobs" || fail "a solo render failed: $(cat "$tmp"/solo/*.err)"
t1=$(date +%s.%N)
OUT_DIR=$tmp/pair xargs -P 2 -L 1 bash -c 'run_job "$@"' _ < "$jobs" || fail "a render of the pairs failed: $(cat "$tmp"/pair/*.err)"
t2=$(date +%s.%N)
bad=0
for ((i = 0; i < n; i++)); do
    if ! "$exr_diff" "$tmp/solo/$i.exr" "$tmp/pair/$i.exr" >"$tmp/diff.txt"; then
        echo "load test: render $i ($(sed -n "$((i + 1))p" "$jobs" | cut -d' ' -f2- | sed "s|$root/||")): $(cat "$tmp/diff.txt")"
        bad=$((bad + 1))
    fi
done
awk -v n="$n" -v a="$t0" -v b="$t1" -v c="$t2" \
    'BEGIN { printf "load test: %d renders one at a time in %.1f s, two at a time in %.1f s\n", n, b - a, c - b }'
[ $bad = 0 ] || fail "$bad of $n renders run two at a time differ from their solo runs"
echo "load test: all $n images of the pairs equal their solo runs bit for bit"
