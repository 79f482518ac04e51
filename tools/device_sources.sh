#!/usr/bin/env bash
# One line: the SHA-256 of the sources the device kit's binaries and the kernels come from
# (host/, kernels/, the Makefile, bench/ C files), the same on the GPU machine's copy of the tree
# (no git there). tools/device_kit.sh stores it; tools/device_gpu.sh compares.
set -euo pipefail
cd "$(dirname "$0")/.."
find host kernels bench Makefile -type f \( -name '*.c' -o -name '*.h' -o -name '*.cl' -o -name '*.cpp' \
    -o -name '*.hpp' -o -name Makefile \) | LC_ALL=C sort | xargs sha256sum | sha256sum | cut -d' ' -f1
