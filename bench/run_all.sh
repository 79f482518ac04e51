#!/usr/bin/env bash
# All benchmarks, one after the other (`make bench`). Each prints its own figures and
# ratios against the peer measured in the same run. Not part of the tests.
#   GJM exponentials (closed form vs scaling-and-squaring), kernel build times
#   traversal against Embree (needs embreex: pip install embreex==4.4.0.post1 numpy)
#   cornell against Mitsuba 3 (installed by ../shared/bench/install_peer.sh)
#   the cost of polarization (full Jones state vs scalar, vs the peer's polarized variants)
#   the polarizer scenes side by side with the peer
set -uo pipefail
cd "$(dirname "$0")/.."
status=0
run() { echo "==== $*"; "$@" || { echo "==== FAILED: $*"; status=1; }; }
run build/bench/bench_gjm
run bash bench/run_traversal.sh
run bash bench/bench_cornell.sh
run bash bench/bench_polarization.sh
run bash bench/bench_polarizers.sh
exit $status
