#!/usr/bin/env bash
# Instructions the render program's kernels execute per sample on PoCL, counted by valgrind's
# callgrind (one PoCL thread): a figure that does not move with this VM's speed, which swings by
# up to 1.6x between minutes (bench/chroma.md), for comparing two kernel versions or build
# options before a timed benchmark. It counts instructions, not cycles: cache misses, branch
# mispredictions and divisions are not in it, so a timed run (bench/bench_chroma.sh,
# bench/bench_cornell.sh) still decides. The program is built first without valgrind (PoCL's
# cache then serves it), and only the kernels' own code (PoCL's cached .so files) is counted:
# not the build, the host or the film.
#
#   bench/kernel_instructions.sh SCENE [WIDTH SPP]      (default 32 16; a square image)
#
# Environment: RENDER (default build/render), BREAKDOWN=1 (the kernels built with
# -DGJ_NO_FORCE_INLINE, so that the per-slot functions stay apart, and one line per function;
# their sum is higher than the inlined build's), and every setting of the render itself
# (GJPT_CL_OPTIONS, GJPT_KERNEL_FEATURES, GJPT_PATH_LOOP, ...: docs/cli.md). Needs valgrind
# (Debian). Takes about 25 s at the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:?usage: bench/kernel_instructions.sh SCENE [WIDTH SPP]}
w=${2:-32}
spp=${3:-16}
render=${RENDER:-build/render}
command -v valgrind >/dev/null || { echo "kernel_instructions: valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
[ -x "$render" ] || { echo "kernel_instructions: $render is not built (make build/render)" >&2; exit 1; }
if [ "${BREAKDOWN:-0}" = 1 ]; then export GJPT_CL_OPTIONS="${GJPT_CL_OPTIONS:-} -DGJ_NO_FORCE_INLINE"; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=("$scene" -o "$tmp/out.exr" --width "$w" --height "$w" --spp "$spp" --device Portable --quiet)
POCL_MAX_PTHREAD_COUNT=1 "$render" "${args[@]}" >/dev/null
POCL_MAX_PTHREAD_COUNT=1 valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$render" "${args[@]}" \
    >/dev/null 2>"$tmp/valgrind.log" || { cat "$tmp/valgrind.log" >&2; exit 1; }
samples=$((w * w * spp))
callgrind_annotate --threshold=100 "$tmp/cg.out" 2>/dev/null | grep '/pocl/kcache/' >"$tmp/kernels.txt" || true
[ -s "$tmp/kernels.txt" ] || { echo "kernel_instructions: no kernel code in the profile (not PoCL?)" >&2; exit 1; }
awk -v n="$samples" -v s="$scene" '{gsub(",", "", $1); t += $1} END {printf "%s: %.0f kernel instructions per sample (%d samples)\n", s, t / n, n}' "$tmp/kernels.txt"
if [ "${BREAKDOWN:-0}" = 1 ]; then
    awk -v n="$samples" '{gsub(",", "", $1); f = $4; sub(/^\?\?\?:/, "", f); printf "  %8.0f  %s\n", $1 / n, f}' "$tmp/kernels.txt"
fi
