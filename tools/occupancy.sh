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
# -DGJ_TARGET_GPU), or with $OCC_OPTIONS where set (OCC_OPTIONS= for the CPU variant). One row
# per stage of the default program (-DGJ_SHADOW_ANY_HIT_ONLY, tangent space on, the AOV stage),
# then one per build variant the host chooses by the scene's features (host/render/render.c):
# the shadow walk with media and without (-DGJ_SHADOW_NO_MEDIA), gj_shade without the tangent
# space (-DGJ_NO_TANGENT_SPACE, in the default program's -DGJ_SHADOW_ANY_HIT_ONLY), also without any
# kernel feature group (:plain_scene, -DGJ_FEATURES_OFF=15: kernels/render/kernel_features.h; the
# Cornell box's program) and with double
# refraction (-DGJ_DOUBLE_REFRACTION; :biaxial_pair with every crystal's code, biaxial crystals and
# two crystals in contact: -DGJ_BIAXIAL_REFRACTION -DGJ_CRYSTAL_PAIR). The default program's rows
# have all four targets, a variant's sm_90 and gfx90a only ("-" and no JSON key for the others):
# sm_80 and gfx1030 are the same back ends as sm_90 and gfx90a, their figures for the default
# program enough to see a difference, and a variant's sm_80 ptxas run of gj_shade with double
# refraction (thousands of bytes of spill) was the slowest of the table. A variant is read from the whole program built with its
# options, as the host builds it: the compile check (tools/gpu_compile_check.sh, run at the end)
# builds these same programs, and finds them built (tools/gpu_build.sh's build folder). Its
# kernel's PTX is the same as from its stage's file alone (gj_shade's .entry text with
# -DGJ_NO_TANGENT_SPACE, compared, differs only in its labels' numbers). ptxas runs once per
# distinct kernel PTX (tools/gpu_build.sh: gpu_ptxas), the table's and the compile check's
# runs together: a kernel whose PTX two programs share is assembled once. The NVIDIA rows of
# gj_shade and gj_shadow_walk come from ptxas with the register caps the host gives them on
# NVIDIA GPUs (each its own build with -cl-nv-maxrregcount=N, passed on to ptxas as
# --maxrregcount N; host/render/render.c): 128 and 96, or $OCC_NV_MAXRREG and
# $OCC_NV_MAXRREG_WALK where set (empty: none). A spill is in the stack bytes and is named after
# the table. The builds run in parallel ($OCC_JOBS at a time, default the CPU count; the longest
# first, below); a build that fails fails the run, its compiler's messages printed.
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
source tools/gpu_build.sh
export GPU_BUILD_DIR=$tmp/builds
mkdir -p "$GPU_BUILD_DIR"
read -r -a gpu_opts <<<"${OCC_OPTIONS--DGJ_TARGET_GPU}"
nv_cap=${OCC_NV_MAXRREG-128}
nv_cap_walk=${OCC_NV_MAXRREG_WALK-96}
# The rows: name, source (stages/NAME.cl: the whole program, render), the kernel ("" for every
# kernel of the default program), options (after $OCC_OPTIONS). Each row's options are those of
# a program that the compile check builds (its list), so that it builds none of them again.
# A GPU's default options: scenes without sheets, cut-outs or media (most) get the plain shadow
# stage (-DGJ_SHADOW_ANY_HIT_ONLY); the AOV stage (--aov) is built into the same program:
# -DGJ_AOV_STAGE only adds its kernel.
rows=(
    "default|render||-DGJ_SHADOW_ANY_HIT_ONLY -DGJ_AOV_STAGE"
    "gj_shadow_walk|render|gj_shadow|"
    "gj_shadow_walk:no_media|render|gj_shadow|-DGJ_SHADOW_NO_MEDIA"
    "gj_shade:no_tangent_space|render|gj_shade|-DGJ_SHADOW_ANY_HIT_ONLY -DGJ_NO_TANGENT_SPACE"
    "gj_shade:plain_scene|render|gj_shade|-DGJ_SHADOW_ANY_HIT_ONLY -DGJ_NO_TANGENT_SPACE -DGJ_FEATURES_OFF=15"
    "gj_shade:double_refraction|render|gj_shade|-DGJ_DOUBLE_REFRACTION"
    "gj_shade:biaxial_pair|render|gj_shade|-DGJ_DOUBLE_REFRACTION -DGJ_BIAXIAL_REFRACTION -DGJ_CRYSTAL_PAIR"
)
stages="gj_generate gj_intersect gj_shade gj_shadow gj_write_samples gj_aov"

# cap_of NAME: the ptxas register cap of row NAME (the host's, by stage)
cap_of() {
    case $1 in
    gj_shade*) echo "$nv_cap" ;;
    gj_shadow_walk*) echo "$nv_cap_walk" ;;
    *) echo "" ;;
    esac
}

# measure N ROW PART: for PART nv the NVIDIA figures of row N into $tmp/N.nv, lines
# "arch name regs stack spill"; for PART gfx90a or gfx1030 that target's AMD figures into
# $tmp/N.PART.amd, lines "gfx name vgprs scratch waves" (name: the row's, or for the default
# program each kernel's). Its builds go through tools/gpu_build.sh into $GPU_BUILD_DIR, where
# the compile check finds them. A build that fails: its log into $tmp/N.PART.failed, status 2.
measure() {
    local n=$1 name src kern opts part=$3
    IFS='|' read -r name src kern opts <<<"$2"
    local o=() key log
    read -r -a o <<<"$opts"
    local s=$kdir/stages/$src.cl
    fail_log() { { echo "occupancy: $1 failed (row $name):"; gpu_build_log "$2" | sed 's/^/      /'; } >"$tmp/$n.$part.failed"; return 2; }
    if [ "$part" != nv ]; then
        key=$(gpu_build "$part" "$s" "$kdir" "${gpu_opts[@]}" "${o[@]}") ||
            fail_log "clang-15 $part $s ${gpu_opts[*]} ${o[*]}" "$GPU_BUILD_DIR/$key.log" || return 2
        sed -n 's/.*remark: *//p' "$GPU_BUILD_DIR/$key.log" | sed 's/ \[-Rpass.*//; s/^ *//' |
            awk -v gfx="$part" -v row="$kern" -v name="$name" \
                '/^Function Name:/ { k = $3 } /^VGPRs:/ { v[k] = $2 } /^ScratchSize/ { s[k] = $NF } /^Occupancy/ { o[k] = $NF }
                 END { for (k in o) if (row == "" || k == row) print gfx, (row == "" ? k : name), v[k], s[k], o[k] }' \
            >"$tmp/$n.$part.amd"
        return 0
    fi
    key=$(gpu_build nvptx "$s" "$kdir" "${gpu_opts[@]}" "${o[@]}") ||
        fail_log "clang-15 nvptx64 $s ${gpu_opts[*]} ${o[*]}" "$GPU_BUILD_DIR/$key.log" || return 2
    # the default program for sm_80 and sm_90, a variant for sm_90 only
    local nv_archs=sm_90
    [ -z "$kern" ] && nv_archs="sm_80 sm_90"
    for arch in $nv_archs; do
        # the default program: every other kernel uncapped, gj_shade under its cap (a build of its own)
        local runs=()
        if [ -z "$kern" ]; then
            runs=("$(gpu_kernels "$key" | grep -vx gj_shade | paste -sd,)|" "gj_shade|$nv_cap")
        else
            runs=("$kern|$(cap_of "$name")")
        fi
        for r in "${runs[@]}"; do
            local e=${r%%|*} cap=${r#*|}
            log=$(gpu_ptxas "$ptxas" "$key" $arch "$cap" "$e") ||
                fail_log "ptxas -arch=$arch ${e:+-e $e} ${cap:+--maxrregcount $cap} ($s ${gpu_opts[*]} ${o[*]})" "$log" || return 2
            awk -v arch=$arch -v row="$kern" -v name="$name" \
                '/Compiling entry function/ { k = $7; gsub(/[\047]/, "", k) }
                 /bytes stack frame/ && k != "" && !(k in stack) { stack[k] = $1; spill[k] = $5 }
                 /Used [0-9]+ registers/ && k != "" { for (i = 1; i <= NF; i++) if ($i == "Used") reg[k] = $(i + 1); k = "" }
                 END { for (k in reg) print arch, (row == "" ? k : name), reg[k], stack[k], spill[k] + 0 }' "$log"
        done
    done >"$tmp/$n.nv"
}
# The jobs: each row's NVIDIA part (the PTX build and its ptxas runs) and one per AMD target
# (the default program gfx90a and gfx1030, a variant gfx90a), $OCC_JOBS at a time, about the
# longest first, so that the last to end are short and no core waits on one long build: the rows
# from the last (the variants with the most code) to the first, within a row gfx90a, the PTX
# part, gfx1030. Seconds on this project's 2-core VM: gj_shade:biaxial_pair's PTX 73 and
# its gj_shade ptxas 158, its gfx90a build 132; :double_refraction's gfx90a 55-82, PTX 27-33
# and ptxas 53; the default program's gj_shade ptxas 45 for each of sm_80 and sm_90; the other
# builds 8-45. In one job per row (its PTX, its ptxas runs, then its AMD builds), in row order, the
# table took 13.8 min with the compile check after it, and 11.1 min like this (the same builds,
# 20.4 min of CPU on 2 cores).
job_list=()
for ((n = ${#rows[@]} - 1; n >= 0; n--)); do
    job_list+=("$n gfx90a" "$n nv")
    [ -z "$(cut -d'|' -f3 <<<"${rows[$n]}")" ] && job_list+=("$n gfx1030")
done
jobs_max=${OCC_JOBS:-$(nproc 2>/dev/null || echo 2)}
fail=0
for j in "${job_list[@]}"; do
    read -r n part <<<"$j"
    while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || fail=1; done
    measure "$n" "${rows[$n]}" "$part" &
done
for p in $(jobs -p); do wait "$p" || fail=1; done
if [ $fail != 0 ] || ls "$tmp"/*.failed >/dev/null 2>&1; then
    cat "$tmp"/*.failed >&2 2>/dev/null || echo "occupancy: a build failed (no log)" >&2
    exit 2
fi
cat "$tmp"/*.nv >"$tmp/nv.txt"
cat "$tmp"/*.amd >"$tmp/amd.txt"

occ() {   # NVIDIA theoretical occupancy of r registers per work-item, work-groups of 64
    awk -v r="$1" 'BEGIN { if (r <= 0) { printf "?"; exit } per_warp = int((r * 32 + 255) / 256) * 256; w = int(65536 / per_warp); w -= w % 2;
                           if (w > 64) w = 64; printf "%d%%", 100 * w / 64 }'
}
names=$stages
for n in "${!rows[@]}"; do
    IFS='|' read -r name _ kern opts <<<"${rows[$n]}"
    [ -n "$kern" ] && names="$names $name"
done
printf '%-27s | %-21s | %-21s | %-16s | %-16s\n' kernel "sm_80 regs/stack/occ" "sm_90 regs/stack/occ" \
    "gfx90a VGPR/scr/w" "gfx1030 VGPR/scr/w"
[ -n "$json" ] && echo '{' >"$json"
first=1
spills=""
for k in $names; do
    line=$(printf '%-27s' "$k")
    opts="" variant=0
    for n in "${!rows[@]}"; do
        IFS='|' read -r name _ kern o <<<"${rows[$n]}"
        [ "$name" = "$k" ] && opts=$o variant=1
    done
    [ -n "$json" ] && { [ $first = 1 ] || echo ',' >>"$json"; printf '  "%s": {"options": "%s", ' "$k" "$opts" >>"$json"; }
    sep=""
    for arch in sm_80 sm_90; do
        # a variant row has no sm_80 (nor gfx1030) figures: "-", and no such key in the JSON
        if [ $variant = 1 ] && [ $arch = sm_80 ]; then line="$line | $(printf '%-21s' -)"; continue; fi
        read -r _ _ r s sp < <(grep "^$arch $k " "$tmp/nv.txt" || echo "x x 0 0 0")
        line="$line | $(printf '%-21s' "$r / $s / $(occ "$r")")"
        [ "$sp" != 0 ] && spills="$spills $arch $k: $sp bytes of spill stores in the stack;"
        [ -n "$json" ] && printf '%s"%s": {"registers": %s, "stack_bytes": %s, "spill_store_bytes": %s, "occupancy": "%s"}' "$sep" $arch "$r" "$s" "$sp" "$(occ "$r")" >>"$json"
        sep=", "
    done
    for gfx in gfx90a gfx1030; do
        if [ $variant = 1 ] && [ $gfx = gfx1030 ]; then line="$line | $(printf '%-16s' -)"; continue; fi
        read -r _ _ v s o < <(grep "^$gfx $k " "$tmp/amd.txt" || echo "x x 0 0 0")
        line="$line | $(printf '%-16s' "$v / $s / $o")"
        [ -n "$json" ] && printf '%s"%s": {"vgprs": %s, "scratch_bytes": %s, "waves_per_simd": %s}' "$sep" $gfx "$v" "$s" "$o" >>"$json"
    done
    [ -n "$json" ] && printf '}' >>"$json"
    first=0
    echo "$line"
done
[ -n "$json" ] && printf '\n}\n' >>"$json"
echo "default: the program of a scene without sheets, cut-outs or media ($(echo "${rows[0]}" | cut -d'|' -f4), tangent space on);"
echo "  gj_shadow_walk: sheets, cut-outs and media; :no_media -DGJ_SHADOW_NO_MEDIA; gj_shade:no_tangent_space -DGJ_NO_TANGENT_SPACE; :plain_scene also -DGJ_FEATURES_OFF=15 (no textures, layers, lights but emissive triangles, sheets); :double_refraction -DGJ_DOUBLE_REFRACTION; :biaxial_pair also -DGJ_BIAXIAL_REFRACTION -DGJ_CRYSTAL_PAIR"
echo "NVIDIA: ptxas --maxrregcount (the host's -cl-nv-maxrregcount) for gj_shade ${nv_cap:-none}, gj_shadow_walk ${nv_cap_walk:-none};${spills:- no spills}"
echo "variants: sm_90 and gfx90a only (sm_80 and gfx1030: the default program's rows; the same back ends)"
echo "occupancy: $(grep -vc '^ptxas' "$GPU_BUILD_DIR/builds.list") clang-15 builds ($(grep -c '^nvptx' "$GPU_BUILD_DIR/builds.list") PTX), $(grep -c '^ptxas' "$GPU_BUILD_DIR/builds.list") ptxas runs"
[ -n "${OCC_NO_COMPILE_CHECK:-}" ] && exit 0
# every kernel program of the project, test kernels included, must compile for the GPUs; those
# that the table's builds compiled (same program, options and target) are not built again
bash tools/gpu_compile_check.sh "$ptxas"
