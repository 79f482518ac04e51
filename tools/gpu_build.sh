# GPU builds without a GPU, shared by tools/occupancy.sh and tools/gpu_compile_check.sh (sourced,
# not run): one command line per (program, include folder, options, target), whoever asks for
# it, and a build folder that remembers what compiled, so that `make occupancy` builds each
# such combination once, its table's builds and the compile check's together.
#   - PTX: clang-15 for nvptx64-nvidia-nvcl (sm_80 PTX, libclc's builtins linked);
#   - ptxas (NVIDIA's assembler) on that PTX, for an arch, some or all of its kernels (-e), with
#     or without a register cap;
#   - AMDGPU: clang-15 for amdgcn-amd-amdhsa -mcpu=GFX (ROCm's device libraries), the object
#     and -Rpass-analysis=kernel-resource-usage's remarks (the occupancy table reads them).
# All with -x cl -cl-std=CL1.2 -D__OPENCL_VERSION__=120 -O3 (as the vendors' compilers define
# it) and the OpenCL header (clang-15's driver adds -finclude-default-header for OpenCL anyway).
# The build folder, $GPU_BUILD_DIR, holds per build KEY (a hash of target, absolute source and
# include paths and the options' words): KEY.log (the compiler's messages), KEY.ok or KEY.fail,
# the output (KEY.ptx, KEY.o); and the kernels' PTX and ptxas results (below). A file is compiled
# again only where its KEY.ok is missing; nothing outlives the caller's run (the callers make the
# folder in their mktemp -d), so the kernel sources cannot change under a key.
GPU_BUILD_COMMON=(-x cl -cl-std=CL1.2 -D__OPENCL_VERSION__=120 -O3 -Xclang -finclude-default-header)
GPU_ROCM_LIBS=/usr/lib/x86_64-linux-gnu/amdgcn/bitcode
GPU_LIBCLC_NVPTX=/usr/lib/clc/nvptx64--nvidiacl.bc

# gpu_build_key TARGET SOURCE INCLUDE_DIR OPTIONS...: the build's key (a hex string)
gpu_build_key() {
    local target=$1 src inc
    src=$(realpath "$2") inc=$(realpath "$3")
    shift 3
    printf '%s\n%s\n%s\n%s\n' "$target" "$src" "$inc" "$*" | sha1sum | cut -c1-20
}

# gpu_build TARGET SOURCE INCLUDE_DIR OPTIONS...: TARGET nvptx (PTX for sm_80) or a gfx name;
# prints the key; the build's status is the function's (0 compiled, now or before)
gpu_build() {
    local target=$1 src inc key d=$GPU_BUILD_DIR
    src=$(realpath "$2") inc=$(realpath "$3")
    shift 3
    local opts=("$@")
    key=$(gpu_build_key "$target" "$src" "$inc" "${opts[@]}")
    echo "$key"
    [ -e "$d/$key.ok" ] && return 0
    rm -f "$d/$key.fail"
    local rc=0
    case $target in
    nvptx)
        clang-15 "${GPU_BUILD_COMMON[@]}" -I"$inc" "${opts[@]}" -target nvptx64-nvidia-nvcl -march=sm_80 \
            -Xclang -mlink-builtin-bitcode -Xclang "$GPU_LIBCLC_NVPTX" -S "$src" -o "$d/$key.ptx" >"$d/$key.log" 2>&1 || rc=$? ;;
    *)
        clang-15 "${GPU_BUILD_COMMON[@]}" -I"$inc" "${opts[@]}" -target amdgcn-amd-amdhsa -mcpu="$target" \
            --rocm-device-lib-path="$GPU_ROCM_LIBS" -Rpass-analysis=kernel-resource-usage \
            -c "$src" -o "$d/$key.o" >"$d/$key.log" 2>&1 || rc=$? ;;
    esac
    if [ $rc -eq 0 ]; then : >"$d/$key.ok"; else : >"$d/$key.fail"; fi
    echo "$target $src ${opts[*]}" >>"$d/builds.list"   # every compiler run, for the work counts
    return $rc
}

# gpu_kernels KEY: the kernels (entries) of PTX build KEY, one a line
gpu_kernels() { sed -n 's/^\(\.visible \)\{0,1\}\.entry \([A-Za-z0-9_]*\).*/\2/p' "$GPU_BUILD_DIR/$1.ptx"; }

# ptxas runs once per distinct kernel PTX: a kernel's PTX is the PTX build less the other
# .entry blocks, the .func definitions and prototypes that the kernel does not call (directly
# or through other functions: the shadow walk's gj_shadow_replay_step, say) and the comment
# lines (// .globl NAME of the other kernels; ptxas reads no comment); the header's directives
# and .const tables stay. Two programs whose kernel comes out byte for byte the same (gj_shade
# and the other stages under options that only touch the shadow stage, say) share one ptxas
# run, whoever asks first: the occupancy table or the compile check. ptxas then assembles
# exactly that text, the bytes the hash was taken of.
# Under $GPU_BUILD_DIR/k/: HASH.ptx, and per (arch, cap) HASH.ARCH.CAP.log and .ok or .fail.
GPU_KERNEL_PTX_AWK='
function block_name(line,   s) {   # ".entry NAME(", ".func  (.param ...) NAME(" or "... NAME"
    s = line; sub(/[ \t]*\([ \t]*$/, "", s); sub(/^.*[ \t)]/, "", s); return s
}
{ L[NR] = $0 }
END {
    cur = ""
    for (i = 1; i <= NR; i++) {
        line = L[i]
        if (cur == "" && line ~ /^(\.visible |\.weak |\.extern )?\.(entry|func)[ \t]/) {
            cur = block_name(line); kind[cur] = (line ~ /\.entry/) ? "entry" : "func"
            owner[i] = cur; continue
        }
        if (cur == "") continue
        owner[i] = cur
        if (line ~ /^[};]/) { cur = ""; continue }   # a body ends at "}", a prototype at ";"
        m = split(line, w, /[^A-Za-z0-9_$]+/)
        for (j = 1; j <= m; j++) if (w[j] != "") uses[cur SUBSEP w[j]] = 1
    }
    need[keep] = 1
    for (more = 1; more; ) {
        more = 0
        for (f in kind) if (kind[f] == "func" && !(f in need))
            for (g in need) if ((g SUBSEP f) in uses) { need[f] = 1; more = 1; break }
    }
    for (i = 1; i <= NR; i++)
        if ((!(i in owner) || (owner[i] in need)) && L[i] !~ /^[ \t]*\/\//) print L[i]
}'

# gpu_kernel_ptx KEY KERNEL: the hash of KERNEL's PTX in build KEY (made on first use)
gpu_kernel_ptx() {
    local key=$1 kern=$2 d=$GPU_BUILD_DIR h tmpf
    if [ -s "$d/$key.$kern.khash" ]; then cat "$d/$key.$kern.khash"; return 0; fi
    mkdir -p "$d/k"
    tmpf=$d/k/$key.$kern.$BASHPID.tmp
    awk -v keep="$kern" "$GPU_KERNEL_PTX_AWK" "$d/$key.ptx" >"$tmpf" || return 1
    h=$(sha1sum <"$tmpf" | cut -c1-20)
    mv "$tmpf" "$d/k/$h.ptx"   # the same bytes, whoever writes it last
    echo "$h" >"$tmpf" && mv "$tmpf" "$d/$key.$kern.khash"
    echo "$h"
}

# gpu_kernel_assembled KEY ARCH KERNEL: true when ptxas has assembled KERNEL's PTX of build KEY
# for ARCH (under any register cap), in this build or another with the same kernel PTX
gpu_kernel_assembled() {
    local h
    h=$(gpu_kernel_ptx "$1" "$3")
    compgen -G "$GPU_BUILD_DIR/k/$h.$2.*.ok" >/dev/null
}

# gpu_ptxas PTXAS KEY ARCH CAP [KERNEL,...]: ptxas -v on each kernel's PTX (every kernel of PTX
# build KEY, or those named) for ARCH, with --maxrregcount CAP unless CAP is empty; a kernel
# PTX assembled before for this ARCH and CAP is not assembled again (its log reused). The
# kernels' messages, in order, into KEY.ARCH.<cap>.<kernels>.log (printed by the caller), the
# kernels this call assembled itself into that name's .ran.
# Prints the log's path; the status is 0 when every kernel assembled.
gpu_ptxas() {
    local ptxas=$1 key=$2 arch=$3 cap=$4 kernels=${5:-} d=$GPU_BUILD_DIR args=()
    [ -n "$cap" ] && args+=(--maxrregcount "$cap")
    local log="$d/$key.$arch.${cap:-nocap}.$(echo "${kernels:-all}" | tr ',' '+').log" rc=0 k h r
    echo "$log"
    : >"$log"; : >"$log.ran"
    for k in $(if [ -n "$kernels" ]; then echo "$kernels" | tr ',' ' '; else gpu_kernels "$key"; fi); do
        h=$(gpu_kernel_ptx "$key" "$k")
        r=$d/k/$h.$arch.${cap:-nocap}
        # one run per (PTX, arch, cap): a second asker waits for the first one's result
        (
            flock 9
            if [ ! -e "$r.ok" ] && [ ! -e "$r.fail" ]; then
                if "$ptxas" -arch="$arch" -v "${args[@]}" "$d/k/$h.ptx" -o /dev/null >"$r.log" 2>&1; then
                    : >"$r.ok"; else : >"$r.fail"; fi
                echo "ptxas $arch $k $h ${cap:+--maxrregcount $cap} ($key)" >>"$d/builds.list"
                echo "$k" >>"$log.ran"
            fi
        ) 9>"$r.lock"
        cat "$r.log" >>"$log"
        [ -e "$r.ok" ] || rc=1
    done
    return $rc
}

# gpu_build_log FILE: a build's messages for a report, without the resource-usage remarks
gpu_build_log() { grep -v 'remark: \|^ *[A-Za-z ]*: [0-9]* *\[-Rpass' "$1" | grep -v '^\s*$' || true; }
