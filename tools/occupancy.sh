#!/usr/bin/env bash
# Static GPU resource usage of the render program's stages, without a GPU (`make occupancy`):
# kernels/stages/render.cl compiled by clang-15 (OpenCL C 1.2,
# -O3, -D__OPENCL_VERSION__=120 as the vendors' compilers define it)
#   - for nvptx64-nvidia-nvcl (sm_80 PTX, libclc's builtins linked), then NVIDIA's ptxas -v for
#     sm_80 and sm_90: registers and stack bytes per work-item, theoretical occupancy
#     (64K registers per SM in warps of 32, allocated in units of 256 per warp, 64 warps at most,
#     work-groups of 64);
#   - for amdgcn-amd-amdhsa gfx90a and gfx1030 with ROCm's device libraries
#     (-Rpass-analysis=kernel-resource-usage): VGPRs, scratch bytes per lane, waves per SIMD.
# The vendors' OpenCL compilers use the same back ends, so this is a close proxy.
# The program is built with the options the host gives a GPU (host/render/render.c:
# -DGJ_TARGET_GPU), or with $OCC_OPTIONS where set (OCC_OPTIONS= for the CPU variant). The
# NVIDIA rows of gj_shade and gj_shadow_walk come from ptxas with the register caps the host
# gives them on NVIDIA GPUs (each its own build with -cl-nv-maxrregcount=N, passed on to ptxas
# as --maxrregcount N; host/render/render.c): 128 and 96, or $OCC_NV_MAXRREG and
# $OCC_NV_MAXRREG_WALK where set (empty: none). A spill is in the stack bytes and is named after
# the table.
#
#   tools/occupancy.sh [KERNEL_DIR] [JSON_OUT]     (default: kernels/, no JSON)
# Needs clang-15, libclc-15, rocm-device-libs (Debian) and ptxas (PyPI nvidia-cuda-nvcc-cu12,
# looked for in .venv or $PTXAS).
set -euo pipefail
cd "$(dirname "$0")/.."
kdir=$(cd "${1:-kernels}" && pwd)
json=${2:-}
find_ptxas() { ls .venv/lib/python3*/site-packages/nvidia/cuda_nvcc/bin/ptxas 2>/dev/null | head -1 || true; }
ptxas=${PTXAS:-$(find_ptxas)}
if [ -z "${PTXAS:-}" ] && [ ! -x "$ptxas" ]; then   # NVIDIA's assembler, from PyPI, into the project's venv
    { [ -x .venv/bin/pip ] || python3 -m venv .venv; } &&
        .venv/bin/pip install --quiet --disable-pip-version-check nvidia-cuda-nvcc-cu12 >&2 || true
    ptxas=$(find_ptxas)
fi
[ -x "$ptxas" ] || { echo "occupancy: no ptxas (pip install nvidia-cuda-nvcc-cu12 into .venv, or set PTXAS)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A GPU's options: the scenes without sheets or cut-outs (most) get the plain shadow stage
# (-DGJ_SHADOW_ANY_HIT_ONLY); the others are measured as the row gj_shadow_walk.
read -r -a gpu_opts <<<"${OCC_OPTIONS--DGJ_TARGET_GPU}"
nv_cap=${OCC_NV_MAXRREG-128}
nv_cap_walk=${OCC_NV_MAXRREG_WALK-96}
common=(-x cl -cl-std=CL1.2 -D__OPENCL_VERSION__=120 -O3 -I"$kdir" "${gpu_opts[@]}")
stages="gj_generate gj_intersect gj_shade gj_shadow gj_shadow_walk gj_write_samples gj_aov"

# measure SUFFIX OPTIONS...: every kernel of the program built with OPTIONS, named kernel SUFFIX
measure() {
    local suffix=$1
    shift
    clang-15 "${common[@]}" "$@" -target nvptx64-nvidia-nvcl -march=sm_80 -Xclang -finclude-default-header \
        -Xclang -mlink-builtin-bitcode -Xclang /usr/lib/clc/nvptx64--nvidiacl.bc -S "$kdir/stages/render.cl" \
        -o "$tmp/render.ptx" 2>"$tmp/nv.log" || { cat "$tmp/nv.log"; exit 2; }
    for arch in sm_80 sm_90; do
        # cap: the gj_shade rows (the build without the walk) and gj_shadow_walk's, with the host's caps
        local cap=$nv_cap
        [ "$suffix" = _walk ] && cap=$nv_cap_walk
        for run in plain cap; do
            [ $run = cap ] && [ -z "$cap" ] && continue
            local opts=()
            [ $run = cap ] && opts=(--maxrregcount "$cap")
            "$ptxas" -arch=$arch -v "${opts[@]}" "$tmp/render.ptx" -o /dev/null 2>&1 |
                awk -v arch=$arch -v sfx="$suffix" '/Compiling entry function/ { k = $7; gsub(/[\047]/, "", k); k = k sfx }
                               /bytes stack frame/ && k != "" && !(k in stack) { stack[k] = $1; spill[k] = $5 }
                               /Used [0-9]+ registers/ && k != "" { for (i = 1; i <= NF; i++) if ($i == "Used") reg[k] = $(i + 1); k = "" }
                               END { for (k in reg) print arch, k, reg[k], stack[k], spill[k] + 0 }' >>"$tmp/nv_$run.txt"
        done
    done
    for gfx in gfx90a gfx1030; do
        clang-15 "${common[@]}" "$@" -target amdgcn-amd-amdhsa -mcpu=$gfx \
            --rocm-device-lib-path=/usr/lib/x86_64-linux-gnu/amdgcn/bitcode -Rpass-analysis=kernel-resource-usage \
            -c "$kdir/stages/render.cl" -o "$tmp/render.o" 2>&1 |
            sed -n 's/.*remark: *//p' | sed 's/ \[-Rpass.*//; s/^ *//' |
            awk -v gfx=$gfx -v sfx="$suffix" '/^Function Name:/ { k = $3 sfx } /^VGPRs:/ { v[k] = $2 } /^ScratchSize/ { s[k] = $NF }
                             /^Occupancy/ { o[k] = $NF } END { for (k in v) print gfx, k, v[k], s[k], o[k] }' >>"$tmp/amd.txt"
    done
}
# the AOV stage (--aov) is built into the first: -DGJ_AOV_STAGE only adds its kernel
measure "" -DGJ_SHADOW_ANY_HIT_ONLY -DGJ_AOV_STAGE
measure _walk

occ() {   # NVIDIA theoretical occupancy of r registers per work-item, work-groups of 64
    awk -v r="$1" 'BEGIN { if (r <= 0) { printf "?"; exit } per_warp = int((r * 32 + 255) / 256) * 256; w = int(65536 / per_warp); w -= w % 2;
                           if (w > 64) w = 64; printf "%d%%", 100 * w / 64 }'
}
printf '%-17s | %-21s | %-21s | %-16s | %-16s\n' kernel "sm_80 regs/stack/occ" "sm_90 regs/stack/occ" \
    "gfx90a VGPR/scr/w" "gfx1030 VGPR/scr/w"
[ -n "$json" ] && echo '{' >"$json"
first=1
spills=""
for k in $stages; do
    line=$(printf '%-17s' "$k")
    [ -n "$json" ] && { [ $first = 1 ] || echo ',' >>"$json"; printf '  "%s": {' "$k" >>"$json"; }
    sep=""
    for arch in sm_80 sm_90; do
        src=$tmp/nv_plain.txt
        [ "$k" = gj_shade ] && [ -n "$nv_cap" ] && src=$tmp/nv_cap.txt
        [ "$k" = gj_shadow_walk ] && [ -n "$nv_cap_walk" ] && src=$tmp/nv_cap.txt
        read -r _ _ r s sp < <(grep "^$arch $k " "$src" || echo "x x 0 0 0")
        line="$line | $(printf '%-21s' "$r / $s / $(occ "$r")")"
        [ "$sp" != 0 ] && spills="$spills $arch $k: $sp bytes of spill stores in the stack;"
        [ -n "$json" ] && printf '%s"%s": {"registers": %s, "stack_bytes": %s, "spill_store_bytes": %s, "occupancy": "%s"}' "$sep" $arch "$r" "$s" "$sp" "$(occ "$r")" >>"$json"
        sep=", "
    done
    for gfx in gfx90a gfx1030; do
        read -r _ _ v s o < <(grep "^$gfx $k " "$tmp/amd.txt" || echo "x x 0 0 0")
        line="$line | $(printf '%-16s' "$v / $s / $o")"
        [ -n "$json" ] && printf '%s"%s": {"vgprs": %s, "scratch_bytes": %s, "waves_per_simd": %s}' "$sep" $gfx "$v" "$s" "$o" >>"$json"
    done
    [ -n "$json" ] && printf '}' >>"$json"
    first=0
    echo "$line"
done
[ -n "$json" ] && printf '\n}\n' >>"$json"
echo "NVIDIA: ptxas --maxrregcount (the host's -cl-nv-maxrregcount) for gj_shade ${nv_cap:-none}, gj_shadow_walk ${nv_cap_walk:-none};${spills:- no spills}"
# every kernel program of the project, test kernels included, must compile for the GPUs
bash tools/gpu_compile_check.sh "$ptxas"
