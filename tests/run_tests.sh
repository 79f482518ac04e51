#!/usr/bin/env bash
# Runs every test binary given on the command line; prints one closing line
# "tests: N passed, N failed" (binaries, each a cmocka group).
set -u
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
passed=0; failed=0; failed_names=()
for t in "$@"; do
  echo "=== $t"
  start=$(date +%s.%N)
  if "$t"; then passed=$((passed+1)); else failed=$((failed+1)); failed_names+=("$t"); fi
  end=$(date +%s.%N)
  awk -v t="$t" -v a="$start" -v b="$end" 'BEGIN{printf "=== %s: %.1f s\n", t, b-a}'
done
if [ $failed -gt 0 ]; then
  echo "failed: ${failed_names[*]}"
fi
echo "tests: $passed passed, $failed failed"
[ $failed -eq 0 ]
