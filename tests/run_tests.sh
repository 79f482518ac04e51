#!/usr/bin/env bash
# Runs every test binary given on the command line; prints one closing line
# "tests: N passed, N failed" (runs of binaries, each a cmocka group).
# The kernel tests (test_cl_*) run once on every OpenCL implementation the ICD loader shows
# (the first device of each platform in `render --list-devices`, picked by GJPT_DEVICE);
# GJPT_DEVICE set by the caller runs them on that device only. RENDER names the render
# binary (default: build/render next to the tests). The client tests (tests/clients/test_*.py:
# real Python clients reading gjpt's output) run through tests/clients/client_test.sh; one that
# exits 77 is counted as skipped, with its reason printed. Shell tests (tests/*_test.sh, e.g.
# tests/install_test.sh: make install, the installed render with the source tree hidden) run
# with bash, 77 likewise skipped.
# With GJPT_TEST_EXR_DIR set (make test: build/test-exr) every test keeps the EXRs gjpt wrote there
# (tests/keep_exrs.sh), and tests/clients/test_every_exr_opens.py, run last, opens each in oiiotool.
# GJPT_TEST_JOBS=2 (CI: .ci/run) runs the kernel tests' runs (one per implementation) and the
# host tests two at a time from a pool (below), each into its own log, the logs then printed
# whole, in the pool's order, with their own times: a program build is one thread of one
# implementation (PoCL's and Intel's compilers), most of a cold kernel test's time, so two runs
# overlap on two cores. Default 1: one run at a time, in the order given.
# Each run's closing line "=== NAME: T s" says how many programs it built (the binaries it
# added to gjpt's program cache, $GJPT_CACHE_DIR or ~/.cache/gjpt; runs that the cache served
# built none, and a test that gives its renders a cache of its own is not counted): the work
# of a cold run, for comparing suites on a shared machine where the times say little (the
# pool's runs share the cache side by side: their count is on the pool's closing line).
# PoCL builds each kernel once, for any work-group size (POCL_WORK_GROUP_SPECIALIZATION=0, unless
# the caller sets it): by default it compiles a kernel again for every work-group size a launch
# gets (a test kernel launched on 10 row counts, 10 builds: the program binaries gjpt caches
# hold the any-size one, built besides) and once more for the render stages' 64. The kernels'
# code and results are the same, the work-group's loop over its items compiled with its size a
# parameter rather than a constant; a cold test_cl_bsdf took 66 s of CPU with the
# specialized builds (18 kernel builds), 17 s without (3), all 17 tests passing in both; the
# cornell box at 96x96, 32 spp (tests/cross_implementation.sh's size) 41 s cold instead of 25 s,
# its EXR byte for byte the same, the warm render no slower (0.68 s of CPU against 0.52 s).
export POCL_WORK_GROUP_SPECIALIZATION=${POCL_WORK_GROUP_SPECIALIZATION:-0}
# The renders of the tests build the render program with every kernel feature group
# (GJPT_KERNEL_FEATURES=all, unless the caller sets it; docs/rendering.md, "Kernel feature
# groups"): the suite's scenes use nearly every combination of groups, and a program per
# combination made a warm-cache make test take 38 min instead of about 25 (test_cl_gltf_surface
# alone built 9 programs, 250 s). The scene's program gives the same image bit for bit:
# tests/test_cl_path_loop.c checks that on five scenes whatever this says (it sets the variable
# per render), and GJPT_KERNEL_FEATURES=scene make test runs the whole suite with the scenes'
# programs.
export GJPT_KERNEL_FEATURES=${GJPT_KERNEL_FEATURES:-all}
set -u
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
render=${RENDER:-build/render}
devices=() device_names=()
if [ -n "${GJPT_DEVICE:-}" ]; then
    devices=("$GJPT_DEVICE"); device_names=("GJPT_DEVICE=$GJPT_DEVICE")
elif [ -x "$render" ]; then
    # "platform: NAME (...)" then "  [N] device" lines: the first index under each platform
    while IFS=$'\t' read -r idx name; do
        devices+=("$idx"); device_names+=("$name")
    done < <("$render" --list-devices 2>/dev/null | awk '
        /^platform: / { p = substr($0, 11); sub(/ \(.*$/, "", p); first = 1; next }
        first && /^  \[[0-9]+\]/ { i = $1; gsub(/[\[\]]/, "", i); d = $0; sub(/^  \[[0-9]+\] /, "", d);
                                   printf "%s\t%s / %s\n", i, p, d; first = 0 }')
fi
[ ${#devices[@]} -gt 0 ] || { devices=(""); device_names=("default device"); }
echo "OpenCL implementations for the kernel tests: ${#devices[@]}"
for k in "${!devices[@]}"; do echo "  [${devices[$k]}] ${device_names[$k]}"; done
jobs=${GJPT_TEST_JOBS:-1}
[ "$jobs" -gt 1 ] && echo "  the kernel and host tests $jobs at a time (GJPT_TEST_JOBS; the times overlap)"
passed=0; failed=0; skipped=0; failed_names=()
cache_dir=${GJPT_CACHE_DIR:-${XDG_CACHE_HOME:+$XDG_CACHE_HOME/gjpt}}
cache_dir=${cache_dir:-${HOME:+$HOME/.cache/gjpt}}
cached() { ls "$cache_dir" 2>/dev/null | grep -c '\.clbin$'; }   # the program binaries cached so far
builds_since() {   # N: ", K programs built" since the count was N (the cache only grows in a run)
    [ -n "$cache_dir" ] || return 0
    local k=$(( $(cached) - $1 ))
    [ $k -gt 0 ] && printf ', %d program%s built' $k "$([ $k -gt 1 ] && echo s)"
}
run_one() {   # binary, label, then the environment's GJPT_DEVICE
    local t=$1 label=$2
    echo "=== $label"
    local start end rc c0
    start=$(date +%s.%N) c0=$(cached)
    case "$t" in
    *.py) RENDER=$render bash "$(dirname "$0")/clients/client_test.sh" "$t" ;;
    *.sh) RENDER=$render bash "$t" ;;
    *) "$t" ;;
    esac
    rc=$?
    tally $rc "$label"
    end=$(date +%s.%N)
    awk -v t="$label" -v a="$start" -v b="$end" -v n="$(builds_since "$c0")" 'BEGIN{printf "=== %s: %.1f s%s\n", t, b-a, n}'
}
tally() {   # rc, label
    if [ "$1" -eq 0 ]; then passed=$((passed+1))
    elif [ "$1" -eq 77 ]; then skipped=$((skipped+1))
    else failed=$((failed+1)); failed_names+=("$2"); fi
}
# The kernel tests that stop a child render after a delay (a signal at 2.5 s, a time limit) run
# on one implementation at a time even so: the other's run beside it would slow the child's
# start towards its delay.
alone=" test_cl_cli test_cl_split_and_resume "
logdir=$(mktemp -d)
trap 'rm -rf "$logdir"' EXIT
# GJPT_TEST_JOBS=N above 1: a pool of N slots runs the kernel tests (each on every
# implementation: one job per run) and the host tests (plain and under the sanitizers) until
# all are done, a new job starting whenever one ends, so that no core waits for the slower
# implementation's run of a test; the longest kernel tests first (their PoCL times in CI, s:
# polarization 111, gltf_surface 97, volume_transmission 63, gjm 60, bvh 54-59, aov 52), so
# that the pool ends on short jobs. Each job's log is printed whole, in the pool's order (a log
# waits for those before it), then the pool's closing line with the programs built by all its
# runs together (runs side by side share one cache: no count per run).
longest_first="test_cl_polarization test_cl_gltf_surface test_cl_volume_transmission test_cl_gjm test_cl_bvh test_cl_aov"
pool=()   # jobs: "binary<TAB>device index, or - for none<TAB>label"
pool_add() { pool+=("$1"$'\t'"$2"$'\t'"$3"); }
pool_start() {   # job index
    local t dev label
    IFS=$'\t' read -r t dev label <<<"${pool[$1]}"
    ( start=$(date +%s.%N)
      if [ "$dev" = - ]; then "$t" >"$logdir/$1.log" 2>&1; else GJPT_DEVICE=$dev "$t" >"$logdir/$1.log" 2>&1; fi
      rc=$?
      awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}' >"$logdir/$1.time"
      echo $rc >"$logdir/$1.rc" ) &
}
pool_show() {   # job index: its log, whole, and its closing line
    local t dev label
    IFS=$'\t' read -r t dev label <<<"${pool[$1]}"
    echo "=== $label"
    cat "$logdir/$1.log" 2>/dev/null
    tally "$(cat "$logdir/$1.rc" 2>/dev/null || echo 1)" "$label"
    echo "=== $label: $(cat "$logdir/$1.time" 2>/dev/null || echo '?') s"
}
pool_run() {
    local n=${#pool[@]} next=0 shown=0 start c0
    [ "$n" -gt 0 ] || return 0
    start=$(date +%s.%N) c0=$(cached)
    while [ $shown -lt "$n" ]; do
        while [ $next -lt "$n" ] && [ "$(jobs -rp | wc -l)" -lt "$jobs" ]; do pool_start $next; next=$((next + 1)); done
        if [ "$(jobs -rp | wc -l)" -gt 0 ]; then wait -n; fi
        # every finished job in order; with none running, the next is shown even without its
        # status (a job that died: counted failed)
        while [ $shown -lt "$n" ] && { [ -e "$logdir/$shown.rc" ] ||
                { [ $shown -lt $next ] && [ "$(jobs -rp | wc -l)" -eq 0 ]; }; }; do
            pool_show $shown; shown=$((shown + 1))
        done
    done
    wait
    awk -v n="$n" -v j="$jobs" -v a="$start" -v b="$(date +%s.%N)" -v k="$(builds_since "$c0")" \
        'BEGIN{printf "=== the pool: %d runs, %d at a time: %.1f s%s\n", n, j, b-a, k}'
}
# The check of every EXR the suite kept (tests/clients/test_every_exr_opens.py) runs last, after
# the cross-implementation renders too, whatever its place on the command line.
last=() rest=()
for t in "$@"; do
    case "$(basename "$t")" in
    test_every_exr_opens.py) last+=("$t") ;;
    test_cl_*)
        if [ "$jobs" -gt 1 ] && [[ "$alone" != *" $(basename "$t") "* ]]; then
            continue   # into the pool, below
        fi
        rest+=("$t") ;;
    test_host_*) [ "$jobs" -gt 1 ] || rest+=("$t") ;;
    *) rest+=("$t") ;;
    esac
done
if [ "$jobs" -gt 1 ]; then
    for first in $longest_first ""; do   # "": the other kernel tests, in the given order
        for t in "$@"; do
            b=$(basename "$t")
            [[ "$b" == test_cl_* ]] && [[ "$alone" != *" $b "* ]] || continue
            if [ -n "$first" ]; then [ "$b" = "$first" ] || continue
            else [[ " $longest_first " != *" $b "* ]] || continue; fi
            for k in "${!devices[@]}"; do pool_add "$t" "${devices[$k]:--}" "$t on ${device_names[$k]}"; done
        done
    done
    for t in "$@"; do [[ "$(basename "$t")" == test_host_* ]] && pool_add "$t" - "$t"; done
    pool_run
fi
for t in ${rest[@]+"${rest[@]}"}; do
    case "$(basename "$t")" in
    test_cl_*)
        for k in "${!devices[@]}"; do
            GJPT_DEVICE=${devices[$k]} run_one "$t" "$t on ${device_names[$k]}"
        done ;;
    *) run_one "$t" "$t" ;;
    esac
done
# The same scenes on two implementations (EXR_MEANS: tools/exr_means, built by make test).
if [ ${#devices[@]} -ge 2 ] && [ -n "${EXR_MEANS:-}" ]; then
    label="tests/cross_implementation.sh on ${device_names[0]} and ${device_names[1]}"
    echo "=== $label"
    start=$(date +%s.%N) c0=$(cached)
    if bash "$(dirname "$0")/cross_implementation.sh" "$render" "$EXR_MEANS" "${devices[0]}" "${devices[1]}"; then
        passed=$((passed+1)); else failed=$((failed+1)); failed_names+=("$label"); fi
    awk -v t="$label" -v a="$start" -v b="$(date +%s.%N)" -v n="$(builds_since "$c0")" 'BEGIN{printf "=== %s: %.1f s%s\n", t, b-a, n}'
elif [ -n "${EXR_MEANS:-}" ]; then
    echo "=== tests/cross_implementation.sh: skipped, one OpenCL implementation (docs/opencl.md adds another)"
fi
for t in ${last[@]+"${last[@]}"}; do run_one "$t" "$t"; done
if [ $failed -gt 0 ]; then
    printf 'failed:\n'; printf '  %s\n' "${failed_names[@]}"
fi
if [ $skipped -gt 0 ]; then echo "tests: $passed passed, $failed failed, $skipped skipped"
else echo "tests: $passed passed, $failed failed"; fi
[ $failed -eq 0 ]
