#!/usr/bin/env bash
# The render's own threads under ThreadSanitizer (build/tsan/render, `make test-build`): the
# film's thread beside the device (host/render/film_feed.c), the read-back on a queue of its own
# (pass_readback.c, GJPT_READBACK=overlap), and render --devices (the devices' workers, their
# start line and the film's thread in render.c), each with a checkpoint after every pass. Any
# ThreadSanitizer report fails the test, with the report printed.
# PoCL's CPU device only: an OpenCL implementation's own threads are not instrumented, and
# Intel's CPU runtime locks memory that ThreadSanitizer never saw allocated (reports inside
# libintelocl.so, none in gjpt's code). Exit 77 (skipped) without PoCL, or where ThreadSanitizer
# cannot run (its "unexpected memory mapping" on kernels with more address randomisation than it
# knows, tried once more without randomisation first).
#   TSAN_RENDER (default $BUILD/tsan/render, BUILD default build; the Makefile builds it where the
#   compiler has ThreadSanitizer, else the test is skipped)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
[[ $build == /* ]] || build=$root/$build
render=${TSAN_RENDER:-$build/tsan/render}
if [ ! -x "$render" ]; then
  echo "threads test: skipped: no $render (make test-build makes it where \$CC has -fsanitize=thread)"
  exit 77
fi
tmp=$(mktemp -d /tmp/gjpt-threads.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
scene=$root/tests/data/render/cornell.gltf
export TSAN_OPTIONS="halt_on_error=0 exitcode=66 ${TSAN_OPTIONS:-}"

run=("$render")
if ! "${run[@]}" --version > "$tmp/probe.log" 2>&1; then
  if grep -q 'unexpected memory mapping' "$tmp/probe.log" && command -v setarch > /dev/null &&
     setarch "$(uname -m)" -R "$render" --version > /dev/null 2>&1; then
    run=(setarch "$(uname -m)" -R "$render")
  else
    echo "threads test: skipped: ThreadSanitizer cannot run here: $(head -3 "$tmp/probe.log")"
    exit 77
  fi
fi
devices=$("${run[@]}" --list-devices 2>&1)
if ! grep -q '^platform: Portable Computing Language' <<<"$devices"; then
  echo "threads test: skipped: no PoCL device"
  exit 77
fi

fails=0
check() { # name, then env assignments and render arguments
  local name=$1; shift
  local envs=()
  while [ $# -gt 0 ] && [[ $1 == *=* && $1 != -* ]]; do envs+=("$1"); shift; done
  env ${envs[@]+"${envs[@]}"} "${run[@]}" "$scene" -o "$tmp/$name.exr" --width 16 --height 16 --seed 5 --quiet \
    --slots 256 --checkpoint 0.000001 --stokes "$@" > "$tmp/$name.log" 2>&1
  local rc=$?
  if [ $rc != 0 ] || grep -q 'ThreadSanitizer' "$tmp/$name.log"; then
    echo "threads test: FAIL: $name (exit $rc):"
    cat "$tmp/$name.log"
    fails=$((fails + 1))
  else
    echo "threads test: $name: no reports"
  fi
}
check one_device_serial GJPT_READBACK=serial --device Portable --spp 64
check one_device_overlap GJPT_READBACK=overlap --device Portable --spp 64
check two_devices --devices Portable,Portable --spp 200
check device_split_in_two --devices Portable/2 --spp 200
[ $fails = 0 ] || exit 1
echo "threads test: 4 renders under ThreadSanitizer, no reports"
