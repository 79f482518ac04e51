#!/usr/bin/env bash
# Runs each fuzz target (make fuzz) for SECONDS from its seeds (tools/fuzz_corpus.py) and the
# corpus it grew before (BUILD/fuzz/corpus/TARGET, kept between runs), with the glTF
# dictionary for fuzz_gltf. Prints per target the executions, their rate and the coverage
# (libFuzzer's cov: edges, ft: features, corp: corpus entries). A crash, leak, timeout, UB
# report or out-of-memory stops the target and fails the run, with the reproducer's path
# (BUILD/fuzz/findings/).
#   tools/run_fuzz.sh BUILD SECONDS TARGET...
set -uo pipefail
build=$1 seconds=$2
shift 2
seeds="$build/fuzz/seeds"
status=0
mkdir -p "$build/fuzz/findings"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "$@"; do
    case $t in
    fuzz_gltf) s="$seeds/gltf" dict=(-dict="$seeds/gltf.dict") ;;
    fuzz_env_exr) s="$seeds/exr" dict=() ;;
    fuzz_gjm_cases) s="$seeds/gjm" dict=() ;;
    *) echo "run_fuzz: unknown target $t" >&2; exit 2 ;;
    esac
    corpus="$build/fuzz/corpus/$t"
    mkdir -p "$corpus"
    log="$build/fuzz/$t.log"
    "$build/fuzz/bin/$t" "${dict[@]}" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=262144 \
        -print_final_stats=1 -artifact_prefix="$build/fuzz/findings/$t-" "$corpus" "$s" >"$log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$')
    cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -o 'cov: [0-9]* ft: [0-9]* corp: [0-9]*')
    if [ $rc -eq 0 ]; then
        echo "fuzz $t: ${runs:-?} executions in ${seconds} s (${rate:-?}/s), ${cov:-no coverage line}, 0 findings"
    else
        echo "fuzz $t: FINDING after ${runs:-?} executions (exit $rc); log $log"
        grep -E 'ERROR|SUMMARY|runtime error|Test unit written|leak' "$log" | head -20 | sed 's/^/    /'
        status=1
    fi
done
exit $status
