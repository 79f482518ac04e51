#!/usr/bin/env bash
# Every OpenCL program of the project compiled for GPUs without a GPU (part of `make occupancy`,
# which CI runs): the render program and every test kernel, in each configuration the host
# builds, by clang-15 for nvptx64-nvidia-nvcl (sm_80 PTX with libclc's builtins, then NVIDIA's
# ptxas for sm_90) and for amdgcn-amd-amdhsa gfx90a and gfx1030 (ROCm's device libraries), with
# -D__OPENCL_VERSION__=120 as the vendors' compilers define it. A kernel that a GPU compiler
# refuses fails here, not on a user's GPU.
#   tools/gpu_compile_check.sh PTXAS     exit 0 when everything compiles, 1 otherwise
# What is compiled (each build costs 10-60 s of CPU; two run at a time):
#   - every configuration below (the -D variants that change code paths) for sm_90 and gfx90a;
#   - gfx1030 too for the first configuration of each program of kernels/ (the render program,
#     the trace kernel): gfx1030 is the same AMDGPU back end as gfx90a (wave32 instead of
#     wave64), so a variant or a test kernel (tests/kernels: small wrappers of the kernels/
#     headers that the render program compiles for gfx1030 as well) that it alone refused would be
#     a back-end bug, not our code;
#   - no build that another already contains: -DGJ_AOV_STAGE only appends the AOV kernel to the
#     render program (kernels/stages/render.cl), every other kernel the same code, so
#     "-DGJ_TARGET_GPU -DGJ_SHADOW_ANY_HIT_ONLY" is inside "... -DGJ_AOV_STAGE" and the CPU
#     variant "" inside "-DGJ_AOV_STAGE".
#   - no build that the occupancy table (tools/occupancy.sh, which runs this script after its
#     table) compiled already: it builds through tools/gpu_build.sh into $GPU_BUILD_DIR, and a
#     (program, options, target) whose build there compiled is counted here without a second
#     build (a failed one fails occupancy.sh first). Its rows are the render programs below
#     (the first for sm_90, gfx90a and gfx1030 there too, the others for sm_90 and gfx90a);
#   - no ptxas run on a kernel whose PTX ptxas has assembled for sm_90 already
#     (tools/gpu_build.sh: a kernel's PTX is its .entry with the PTX file's header, tables and
#     the functions it calls; one ptxas run per distinct such text): the table's runs (gj_shade and the walk
#     under the host's register caps, the default program's every kernel), or another program's
#     here with that kernel byte for byte the same (gj_shade under options that only touch the
#     shadow stage, the unchanged stages of every variant). Every program is still compiled by
#     clang-15 for each of its targets, and every distinct kernel PTX assembled by ptxas.
# 62 builds (87 before these rules); with the occupancy table's run, 13 of them built there.
set -uo pipefail
cd "$(dirname "$0")/.."
ptxas=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# program | build options, as the host passes them on a GPU (gjm eval's lane programs, width 16,
# are built on CPU devices only: host/tools/gjm/eval.h). The first line of a program of
# kernels/ is built for gfx1030 too.
configs=$(cat <<'LIST'
kernels/stages/render.cl|-DGJ_TARGET_GPU -DGJ_SHADOW_ANY_HIT_ONLY -DGJ_AOV_STAGE
kernels/stages/render.cl|-DGJ_TARGET_GPU
kernels/stages/render.cl|-DGJ_TARGET_GPU -DGJ_SHADOW_NO_MEDIA
kernels/stages/render.cl|-DGJ_TARGET_GPU -DGJ_SHADOW_ANY_HIT_ONLY -DGJ_NO_TANGENT_SPACE
kernels/stages/render.cl|-DGJ_TARGET_GPU -DGJ_DOUBLE_REFRACTION
kernels/stages/render.cl|-DGJ_TARGET_GPU -DGJ_DOUBLE_REFRACTION -DGJ_BIAXIAL_REFRACTION -DGJ_CRYSTAL_PAIR
kernels/stages/render.cl|-DGJ_AOV_STAGE
kernels/stages/trace.cl|-DGJ_TARGET_GPU
kernels/stages/trace.cl|-DGJ_TARGET_GPU -DGJ_DOUBLE_REFRACTION
kernels/stages/trace.cl|
tests/kernels/aniso_eval.cl|
tests/kernels/biaxial_eval.cl|
tests/kernels/bsdf_eval.cl|
tests/kernels/bsdf_layers.cl|
tests/kernels/bvh_bench.cl|
tests/kernels/bvh_test.cl|
tests/kernels/bvh_test.cl|-DGJ_TARGET_GPU
tests/kernels/fresnel_eval.cl|
tests/kernels/gjm_eval.cl|-DGJ_LANES=1
tests/kernels/gjm_eval.cl|-DGJ_LANES=1 -DGJ_DOUBLE=1
tests/kernels/gjv_eval.cl|
tests/kernels/gjv_eval.cl|-DGJ_DOUBLE=1
tests/kernels/nested_eval.cl|
tests/kernels/optics_eval.cl|
tests/kernels/sampling_check.cl|
tests/kernels/sampling_check.cl|-DGJ_PORTABLE_BITREVERSE=1
tests/kernels/scatter_eval.cl|
tests/kernels/spectral_check.cl|
tests/kernels/uniaxial_eval.cl|
tests/kernels/volume_eval.cl|
LIST
)
missing=$(for f in tests/kernels/*.cl; do grep -q "^$f|" <<<"$configs" || echo "$f"; done)
[ -z "$missing" ] || { echo "gpu compile check: add to tools/gpu_compile_check.sh: $missing" >&2; exit 1; }
source tools/gpu_build.sh
export GPU_BUILD_DIR=${GPU_BUILD_DIR:-$tmp/builds}
mkdir -p "$GPU_BUILD_DIR"
built_before=$(cat "$GPU_BUILD_DIR/builds.list" 2>/dev/null | wc -l)
compile() {   # index program options target
    local i=$1 prog=$2 opts=$3 target=$4 o=() key log rc how=""
    read -r -a o <<<"$opts"
    local arch=$target build=$target
    [ "$target" = sm_90 ] && build=nvptx
    # built already (by the occupancy table's run: same program, options and target) and compiled
    [ -e "$GPU_BUILD_DIR/$(gpu_build_key $build "$prog" kernels "${o[@]}").ok" ] && how=" (built by the occupancy table's run)"
    key=$(gpu_build $build "$prog" kernels "${o[@]}"); rc=$?
    log=$GPU_BUILD_DIR/$key.log
    if [ $rc -eq 0 ] && [ $build = nvptx ]; then
        # ptxas for sm_90 on every kernel of the PTX whose PTX (tools/gpu_build.sh:
        # gpu_kernel_ptx) ptxas has not assembled for sm_90 already: in the table's runs (under
        # the host's register caps), or for another program here with that kernel byte for
        # byte the same (gpu_ptxas: one run per distinct PTX, whoever comes first)
        local all rest ran=""
        all=$(gpu_kernels "$key" | paste -sd,)
        rest=$(for k in ${all//,/ }; do gpu_kernel_assembled "$key" $arch "$k" || echo "$k"; done | paste -sd,)
        [ -n "$rest" ] && { log=$(gpu_ptxas "$ptxas" "$key" $arch "" "$rest"); rc=$?; }
        [ -n "$rest" ] && ran=$(paste -sd, "$log.ran" 2>/dev/null)
        # the kernels not assembled here: their PTX assembled already (counted for the summary)
        comm -23 <(tr ',' '\n' <<<"$all" | sort) <(tr ',' '\n' <<<"${ran:-}" | sort) | grep -c . >"$tmp/$i.$target.skipped"
        if [ -z "${ran:-}" ]; then [ -n "$how" ] || how=" (every kernel's PTX assembled already)"
        elif [ "$ran" != "$all" ]; then
            local note="ptxas here of $ran only, the other kernels' PTX assembled already"
            if [ -n "$how" ]; then how="${how%)}; $note)"; else how=" ($note)"; fi
        fi
    fi
    if [ $rc -eq 0 ]; then echo "ok    $target $prog $opts$how"
    else echo "FAIL  $target $prog $opts"; { echo "FAIL  $target $prog $opts:"; gpu_build_log "$log" | sed 's/^/      /' | head -40; } >"$tmp/$i.$target.fail"; fi
}
export -f compile
export tmp ptxas
seen=" " i=0
while IFS='|' read -r prog opts; do
    [ -n "$prog" ] || continue
    targets="sm_90 gfx90a"
    case "$seen" in *" $prog "*) ;; *) seen="$seen$prog "; case $prog in kernels/*) targets="sm_90 gfx90a gfx1030" ;; esac ;; esac
    for target in $targets; do echo "$i|$prog|$opts|$target"; done
    i=$((i + 1))
done <<<"$configs" >"$tmp/jobs"
xargs -P 2 -I{} bash -c 'source tools/gpu_build.sh; IFS="|" read -r i p o t <<<"{}"; compile "$i" "$p" "$o" "$t"' \
    <"$tmp/jobs" >"$tmp/report"
sort -k3,3 -k2,2 "$tmp/report"
cat "$tmp"/*.fail 2>/dev/null   # the failed builds' messages, after the sorted list
fails=$(grep -c '^FAIL' "$tmp/report")
total=$(grep -c '^\(ok\|FAIL\)' "$tmp/report")
reused=$(grep -c "^ok.*(built by the occupancy table's run)" "$tmp/report")
work=$(tail -n +$((built_before + 1)) "$GPU_BUILD_DIR/builds.list")
echo "gpu compile check: $((total - fails)) of $total program builds compile for sm_90, gfx90a and gfx1030" \
    "($reused of them built by the occupancy table's run; here $(grep -vc '^ptxas' <<<"$work") clang-15 builds," \
    "$(grep -c '^ptxas' <<<"$work") ptxas runs; $(cat "$tmp"/*.skipped 2>/dev/null | awk '{ n += $1 } END { print n + 0 }') kernels'" \
    "PTX assembled already, by the table or for another program: $(ls "$GPU_BUILD_DIR"/k/*.ptx 2>/dev/null | wc -l) distinct kernel PTX in all)"
[ "$fails" -eq 0 ]
