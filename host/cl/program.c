/* OpenCL program builds: host-side #include flattening (with #line, so build logs
 * name the original files), and an on-disk cache of program binaries keyed by
 * device, driver, flattened source and options (not on PoCL with its own kernel cache and
 * work-group specialization: gj_cl_binary_cache_applies). */
#include "cl/runtime.h"
#include "cl/quirks.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_INCLUDE_DEPTH 32

/* Atomic: the workers of several devices (render --devices) build their programs at once. */
static atomic_int g_compiled, g_cache_hits;

gj_build_stats gj_cl_build_stats(void)
{
    gj_build_stats s = {atomic_load(&g_compiled), atomic_load(&g_cache_hits)};
    return s;
}

char *gj_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) != 0) {
        fclose(f);
        return NULL;
    }
    long n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    char *buf = malloc((size_t)n + 1);
    if (!buf) {
        fclose(f);
        return NULL;
    }
    size_t got = fread(buf, 1, (size_t)n, f);
    fclose(f);
    if (got != (size_t)n) {
        free(buf);
        return NULL;
    }
    buf[n] = 0;
    if (size)
        *size = (size_t)n;
    return buf;
}

/* ---- growable text buffer ---- */
typedef struct sbuf {
    char *p;
    size_t n, cap;
    int oom;
} sbuf;

static void sb_put(sbuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap * 2 : 65536;
        while (cap < b->n + n + 1)
            cap *= 2;
        char *p = realloc(b->p, cap);
        if (!p) {
            b->oom = 1;
            return;
        }
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = 0;
}

static void sb_printf(sbuf *b, const char *fmt, const char *s, int line)
{
    char tmp[4400];
    int k = snprintf(tmp, sizeof tmp, fmt, line, s);
    if (k > 0)
        sb_put(b, tmp, (size_t)k < sizeof tmp ? (size_t)k : sizeof tmp - 1);
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static void dir_of(const char *path, char *out, size_t n)
{
    snprintf(out, n, "%s", path);
    char *slash = strrchr(out, '/');
    if (slash)
        *slash = 0;
    else
        snprintf(out, n, ".");
}

/* Parses `#include "name"`; returns 1 and the name when the line is one. */
static int parse_include(const char *line, size_t len, char *name, size_t namelen)
{
    size_t i = 0;
    while (i < len && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (i >= len || line[i] != '#')
        return 0;
    i++;
    while (i < len && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (len - i < 7 || strncmp(line + i, "include", 7) != 0)
        return 0;
    i += 7;
    while (i < len && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (i >= len || line[i] != '"')
        return 0;
    i++;
    size_t start = i;
    while (i < len && line[i] != '"')
        i++;
    if (i >= len || i - start + 1 > namelen)
        return 0;
    memcpy(name, line + start, i - start);
    name[i - start] = 0;
    return 1;
}

static int flatten(sbuf *out, const char *path, const char *kernel_dir, int depth, char *err, size_t errlen)
{
    if (depth > MAX_INCLUDE_DEPTH) {
        snprintf(err, errlen, "%s: #include nested deeper than %d (recursive include?)", path,
                 MAX_INCLUDE_DEPTH);
        return 1;
    }
    size_t size;
    char *src = gj_read_file(path, &size);
    if (!src) {
        snprintf(err, errlen, "%s: cannot read kernel source: %s", path, strerror(errno));
        return 1;
    }
    char dir[4096];
    dir_of(path, dir, sizeof dir);
    sb_printf(out, "#line %d \"%s\"\n", path, 1);
    int line_no = 1;
    const char *p = src, *end = src + size;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        size_t len = nl ? (size_t)(nl - p) : (size_t)(end - p);
        char name[1024];
        if (parse_include(p, len, name, sizeof name)) {
            char cand[4096 + 1024 + 2];
            snprintf(cand, sizeof cand, "%s/%s", dir, name);
            if (!file_exists(cand))
                snprintf(cand, sizeof cand, "%s/%s", kernel_dir, name);
            if (!file_exists(cand)) {
                snprintf(err, errlen, "%s:%d: #include \"%s\": not found next to the file nor in %s", path,
                         line_no, name, kernel_dir);
                free(src);
                return 1;
            }
            if (flatten(out, cand, kernel_dir, depth + 1, err, errlen)) {
                free(src);
                return 1;
            }
            sb_printf(out, "#line %d \"%s\"\n", path, line_no + 1);
        } else {
            sb_put(out, p, len);
            sb_put(out, "\n", 1);
        }
        line_no++;
        p = nl ? nl + 1 : end;
    }
    free(src);
    if (out->oom) {
        snprintf(err, errlen, "%s: out of memory while reading kernel sources", path);
        return 1;
    }
    return 0;
}

/* 128-bit FNV-1a style hash (two independent 64-bit lanes), enough for a cache key. */
typedef struct key128 {
    uint64_t a, b;
} key128;

static void hash_bytes(key128 *k, const void *data, size_t n)
{
    const unsigned char *s = data;
    for (size_t i = 0; i < n; i++) {
        k->a = (k->a ^ s[i]) * 0x100000001b3ULL;
        k->b = (k->b ^ s[i]) * 0x00000100000001b3ULL + 0x9e3779b97f4a7c15ULL;
    }
    /* separator so that ("ab","c") != ("a","bc") */
    k->a = (k->a ^ 0xff) * 0x100000001b3ULL;
    k->b = (k->b ^ 0xfe) * 0x00000100000001b3ULL;
}

/* The cache directory (made if missing); non-zero when there is none. */
static int cache_dir(const char *dir, char *out, size_t n)
{
    if (!*dir) return 1;
    snprintf(out, n, "%s", dir);
    /* mkdir -p */
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s", out);
    for (char *s = tmp + 1; *s; s++) {
        if (*s == '/') {
            *s = 0;
            mkdir(tmp, 0755);
            *s = '/';
        }
    }
    mkdir(tmp, 0755);
    struct stat st;
    return !(stat(tmp, &st) == 0 && S_ISDIR(st.st_mode));
}

static void print_build_log(gj_cl *cl, cl_program prog, const char *path)
{
    size_t n = 0;
    clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &n);
    char *log = malloc(n + 1);
    if (!log)
        return;
    log[0] = 0;
    clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, n, log, NULL);
    log[n] = 0;
    fprintf(stderr, "---- OpenCL build log for %s (%s) ----\n%s\n---- end of build log ----\n", path,
            cl->device_name, log);
    free(log);
}

static cl_program load_cached(gj_cl *cl, const char *file, const char *opts)
{
    size_t size;
    unsigned char *bin = (unsigned char *)gj_read_file(file, &size);
    if (!bin || size == 0) {
        free(bin);
        return NULL;
    }
    cl_int st, bst;
    const unsigned char *bins[1] = {bin};
    cl_program prog = clCreateProgramWithBinary(cl->context, 1, &cl->device, &size, bins, &bst, &st);
    free(bin);
    if (st != CL_SUCCESS || bst != CL_SUCCESS) {
        if (prog)
            clReleaseProgram(prog);
        return NULL;
    }
    if (clBuildProgram(prog, 1, &cl->device, opts, NULL, NULL) != CL_SUCCESS) {
        clReleaseProgram(prog);
        return NULL;
    }
    return prog;
}

static void store_cached(cl_program prog, const char *file)
{
    size_t size = 0;
    if (clGetProgramInfo(prog, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, NULL) != CL_SUCCESS || !size)
        return;
    unsigned char *bin = malloc(size);
    if (!bin)
        return;
    unsigned char *bins[1] = {bin};
    if (clGetProgramInfo(prog, CL_PROGRAM_BINARIES, sizeof bins, bins, NULL) == CL_SUCCESS) {
        /* a temporary file of this writer's own (mkstemp): two processes, or the workers of
         * one render --devices, may store the same entry at once */
        char tmp[4300]; /* file (< 4200) + ".XXXXXX.tmp" */
        snprintf(tmp, sizeof tmp, "%s.XXXXXX.tmp", file);
        int fd = mkstemps(tmp, 4);
        FILE *f = fd >= 0 ? fdopen(fd, "wb") : NULL;
        if (!f && fd >= 0) {
            close(fd);
            remove(tmp);
        }
        if (f) {
            int ok = fwrite(bin, 1, size, f) == size;
            ok = (fclose(f) == 0) && ok;
            if (ok)
                rename(tmp, file); /* atomic: concurrent builders never see half a file */
            else
                remove(tmp);
        }
    }
    free(bin);
}

/* PoCL (CL_PLATFORM_NAME "Portable Computing Language", CL_DEVICE_VERSION "... PoCL ...") */
static int is_pocl(const gj_cl *cl)
{
    return strstr(cl->platform_name, "Portable Computing Language") || strstr(cl->platform_name, "PoCL") ||
           strstr(cl->device_version, "PoCL");
}

/* A PoCL boolean option as PoCL reads it (pocl_get_bool_option): unset gives the default,
 * set is on when the value starts with "1". */
static int pocl_option(const char *name, int dflt)
{
    const char *v = getenv(name);
    return v ? v[0] == '1' : dflt;
}

/* Where gjpt's binary cache costs more than it saves: on PoCL (3.1) with its own kernel cache
 * on (POCL_KERNEL_CACHE, default on: each program's bitcode and compiled work-group functions
 * under $POCL_CACHE_DIR or $XDG_CACHE_HOME/pocl, keyed by source, options and device, so a warm
 * build from source is served from it) and its work-group specialization on
 * (POCL_WORK_GROUP_SPECIALIZATION, default on: launches compile a copy for their local size).
 * There CL_PROGRAM_BINARIES makes PoCL compile an any-local-size copy of every kernel besides:
 * cornell_box 64x64 4 spp, CPU seconds (user+sys), cold 30-37 with gjpt's cache against 17-20
 * without, warm 0.31 against 0.53. With the specialization off (tests/run_tests.sh) that copy
 * is the one launches compile anyway: gjpt's cache costs no cold time there (test_cl_gltf_surface
 * 116 s with it, 122 s without) and saves warm time (10.2 s against 18.5 s, PoCL's cache alone
 * preprocesses and hashes the source of every build). docs/opencl.md, "Program caches". */
int gj_cl_binary_cache_applies(const gj_cl *cl)
{
    if (!is_pocl(cl))
        return 1;
    return !(pocl_option("POCL_KERNEL_CACHE", 1) && pocl_option("POCL_WORK_GROUP_SPECIALIZATION", 1));
}

int gj_cl_build_program(gj_cl *cl, const char *path, const char *options, cl_program *out, char *err,
                        size_t errlen)
{
    return gj_cl_build_program_flags(cl, path, options, 0, out, err, errlen);
}

int gj_cl_build_program_flags(gj_cl *cl, const char *path, const char *options, int flags, cl_program *out,
                              char *err, size_t errlen)
{
    *out = NULL;
    const char *kernel_dir = cl->settings.kernel_dir;
    char full[GJ_SETTINGS_PATH_MAX + 1024];
    if (path[0] == '/')
        snprintf(full, sizeof full, "%s", path);
    else
        snprintf(full, sizeof full, "%s/%s", kernel_dir, path);

    sbuf src = {0};
    if (flatten(&src, full, kernel_dir, 0, err, errlen)) {
        free(src.p);
        return 1;
    }
    char opts[2048], quirks[256];
    gj_cl_quirk_options(cl, quirks, sizeof quirks);
    snprintf(opts, sizeof opts, "-cl-std=CL1.2 %s%s%s", quirks, quirks[0] ? " " : "", options ? options : "");

    int use_cache = !cl->settings.no_cache && !(flags & GJ_BUILD_NO_CACHE) && gj_cl_binary_cache_applies(cl);
    char dir[4096], file[4200];
    file[0] = 0;
    if (use_cache && cache_dir(cl->settings.cache_dir, dir, sizeof dir) == 0) {
        /* the key only where the cache is used: hashing the flattened source is most of a
         * short render's host instructions (callgrind) */
        key128 key = {0xcbf29ce484222325ULL, 0x84222325cbf29ce4ULL};
        hash_bytes(&key, cl->platform_name, strlen(cl->platform_name));
        hash_bytes(&key, cl->device_name, strlen(cl->device_name));
        hash_bytes(&key, cl->driver_version, strlen(cl->driver_version));
        hash_bytes(&key, cl->device_version, strlen(cl->device_version));
        hash_bytes(&key, opts, strlen(opts));
        hash_bytes(&key, src.p, src.n);
        snprintf(file, sizeof file, "%s/%016llx%016llx.clbin", dir, (unsigned long long)key.a,
                 (unsigned long long)key.b);
        cl_program prog = load_cached(cl, file, opts);
        if (prog) {
            atomic_fetch_add(&g_cache_hits, 1);
            free(src.p);
            *out = prog;
            return 0;
        }
    }

    cl_int st;
    const char *srcs[1] = {src.p};
    size_t lens[1] = {src.n};
    cl_program prog = clCreateProgramWithSource(cl->context, 1, srcs, lens, &st);
    free(src.p);
    if (gj_cl_fail(st, "clCreateProgramWithSource", err, errlen))
        return 1;
    atomic_fetch_add(&g_compiled, 1);
    st = clBuildProgram(prog, 1, &cl->device, opts, NULL, NULL);
    if (st != CL_SUCCESS) {
        print_build_log(cl, prog, full);
        snprintf(err, errlen, "%s: kernel build failed on %s (%s); the build log is above", full,
                 cl->device_name, gj_cl_error_name(st));
        clReleaseProgram(prog);
        return 1;
    }
    if (cl->settings.build_log)
        print_build_log(cl, prog, full);
    if (file[0])
        store_cached(prog, file);
    *out = prog;
    return 0;
}
