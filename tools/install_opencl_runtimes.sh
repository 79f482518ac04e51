#!/usr/bin/env bash
# The second OpenCL implementation the kernel tests run on (docs/opencl.md): Intel's OpenCL
# CPU runtime (PyPI intel-opencl-rt, its libraries from intel-cmplr-lib-rt), installed into the
# project's virtual environment .venv (made if missing, reused if there), and
# build/opencl-vendors/: the system's ICDs (/etc/OpenCL/vendors/*.icd) plus intel-cpu.icd
# naming the venv's libintelocl.so by its absolute path. With
#   OCL_ICD_VENDORS=$PWD/build/opencl-vendors
# the ICD loader shows PoCL and Intel's runtime side by side (`render --list-devices`).
#
#   tools/install_opencl_runtimes.sh [BUILD_DIR]   install (pip; no root needed), write the folder
# Exit 0 when the folder lists the runtime; 1 (with the reason) when it could not be installed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
vendors="$build/opencl-vendors"
venv=.venv
lib="$PWD/$venv/lib/libintelocl.so"
if [ ! -e "$lib" ]; then
    if [ ! -x "$venv/bin/pip" ]; then
        python3 -m venv "$venv" || { echo "opencl runtimes: cannot make $venv (python3-venv missing?)" >&2; exit 1; }
    fi
    echo "opencl runtimes: installing intel-opencl-rt into $venv (pip)" >&2
    "$venv/bin/pip" install --quiet --disable-pip-version-check intel-opencl-rt intel-cmplr-lib-rt ||
        { echo "opencl runtimes: pip could not install intel-opencl-rt" >&2; exit 1; }
fi
[ -e "$lib" ] || { echo "opencl runtimes: $lib missing after the install" >&2; exit 1; }
mkdir -p "$vendors"
rm -f "$vendors"/*.icd
for f in /etc/OpenCL/vendors/*.icd; do
    [ -e "$f" ] && cp "$f" "$vendors/"
done
echo "$lib" >"$vendors/intel-cpu.icd"
exit 0
