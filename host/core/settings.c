/* Settings from the environment (see settings.h): the one place that calls getenv. */
#include "core/settings.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The source tree the binary was built in; "" in an install build (make install), which then
 * knows only its own installed tree. */
#ifndef GJPT_SOURCE_DIR
#define GJPT_SOURCE_DIR ""
#endif

/* dir/name into dst (n bytes); "" when it does not fit. */
static void path_join(char *dst, size_t n, const char *dir, const char *name)
{
    if (snprintf(dst, n, "%s/%s", dir, name) >= (int)n) dst[0] = 0;
}

static void set_paths_below(gj_settings *s)
{
    s->kernel_dir[0] = s->rgb2spec[0] = 0;
    if (!s->source_dir[0]) return;
    path_join(s->kernel_dir, sizeof s->kernel_dir, s->source_dir, "kernels");
    path_join(s->rgb2spec, sizeof s->rgb2spec, s->source_dir, "data/rgb2spec_srgb.bin");
}

static int is_dir(const char *path)
{
    struct stat st;
    return path[0] && stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* <the running binary's folder>/../share/gjpt ("" when /proc/self/exe cannot be read). */
static void installed_tree(char *dst, size_t n)
{
    char exe[GJ_SETTINGS_PATH_MAX];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    dst[0] = 0;
    if (len <= 0) return;
    exe[len] = 0;
    for (int up = 0; up < 2; up++) { /* drop the binary's name, then its folder (bin) */
        char *slash = strrchr(exe, '/');
        if (!slash) return;
        *slash = 0;
    }
    path_join(dst, n, exe, "share/gjpt"); /* "/bin/render" -> "/share/gjpt" */
}

/* The default source_dir: the installed tree next to the binary, else the compiled-in tree. */
static void find_tree(gj_settings *s)
{
    char installed[GJ_SETTINGS_PATH_MAX], kernels[GJ_SETTINGS_PATH_MAX + 16];
    installed_tree(installed, sizeof installed);
    snprintf(s->searched, sizeof s->searched, "%s/kernels (next to the binary)", installed[0] ? installed : "?");
    snprintf(kernels, sizeof kernels, "%s/kernels", installed);
    if (installed[0] && is_dir(kernels)) {
        snprintf(s->source_dir, sizeof s->source_dir, "%s", installed);
        snprintf(s->kernel_origin, sizeof s->kernel_origin, "next to the binary");
        return;
    }
    if (GJPT_SOURCE_DIR[0]) {
        size_t k = strlen(s->searched);
        snprintf(s->searched + k, sizeof s->searched - k, ", %s/kernels (the source tree compiled in)",
                 GJPT_SOURCE_DIR);
        snprintf(kernels, sizeof kernels, "%s/kernels", GJPT_SOURCE_DIR);
        if (is_dir(kernels)) {
            snprintf(s->source_dir, sizeof s->source_dir, "%s", GJPT_SOURCE_DIR);
            snprintf(s->kernel_origin, sizeof s->kernel_origin, "the source tree compiled in");
        }
    }
}

void gj_settings_default(gj_settings *s)
{
    memset(s, 0, sizeof *s);
    find_tree(s);
    snprintf(s->device_origin, sizeof s->device_origin, "device");
    set_paths_below(s);
}

int gj_settings_check_kernels(const gj_settings *s, char *err, size_t errlen)
{
    if (is_dir(s->kernel_dir)) return 0;
    if (!strcmp(s->kernel_origin, "GJPT_KERNEL_DIR") || !strcmp(s->kernel_origin, "GJPT_SOURCE_DIR"))
        snprintf(err, errlen, "kernel sources not found: %s (from %s) is not a folder", s->kernel_dir,
                 s->kernel_origin);
    else
        snprintf(err, errlen, "kernel sources not found; looked in %s (set GJPT_KERNEL_DIR or GJPT_SOURCE_DIR, "
                 "or run `make install`)", s->searched);
    return 1;
}

/* The variable's value, NULL when it is unset or empty. */
static const char *env(const char *name)
{
    const char *v = getenv(name);
    return v && *v ? v : NULL;
}

static void env_string(const char *name, char *dst, size_t n)
{
    const char *v = env(name);
    if (v) snprintf(dst, n, "%s", v);
}

/* A flag: set, and not "0". */
static int env_flag(const char *name)
{
    const char *v = env(name);
    return v && strcmp(v, "0") != 0;
}

void gj_settings_from_env(gj_settings *s)
{
    gj_settings_default(s);
    if (env("GJPT_SOURCE_DIR")) {
        env_string("GJPT_SOURCE_DIR", s->source_dir, sizeof s->source_dir);
        snprintf(s->kernel_origin, sizeof s->kernel_origin, "GJPT_SOURCE_DIR");
        set_paths_below(s);
    }
    if (env("GJPT_KERNEL_DIR")) {
        env_string("GJPT_KERNEL_DIR", s->kernel_dir, sizeof s->kernel_dir);
        snprintf(s->kernel_origin, sizeof s->kernel_origin, "GJPT_KERNEL_DIR");
    }
    env_string("GJPT_RGB2SPEC", s->rgb2spec, sizeof s->rgb2spec);
    env_string("GJPT_DEVICE", s->device, sizeof s->device);
    if (*s->device) snprintf(s->device_origin, sizeof s->device_origin, "GJPT_DEVICE");
    const char *xdg = env("XDG_CACHE_HOME"), *home = env("HOME");
    if (xdg) path_join(s->cache_dir, sizeof s->cache_dir, xdg, "gjpt");
    else if (home) path_join(s->cache_dir, sizeof s->cache_dir, home, ".cache/gjpt");
    env_string("GJPT_CACHE_DIR", s->cache_dir, sizeof s->cache_dir);
    s->no_cache = env_flag("GJPT_NO_CACHE");
    s->build_log = env("GJPT_BUILD_LOG") != NULL;
    env_string("GJPT_CL_OPTIONS", s->cl_options, sizeof s->cl_options);
    const char *v;
    if ((v = env("GJPT_LOCAL_SIZE")) && atoi(v) > 0) s->local_size = atoi(v);
    if ((v = env("GJPT_PATH_LOOP")))
        s->path_loop = !strcmp(v, "wavefront") ? GJ_PATH_LOOP_WAVEFRONT : !strcmp(v, "fused") ? GJ_PATH_LOOP_FUSED : 0;
    if ((v = env("GJPT_READBACK")))
        s->readback = !strcmp(v, "overlap") ? GJ_READBACK_OVERLAP : !strcmp(v, "serial") ? GJ_READBACK_SERIAL : 0;
    if ((v = env("GJPT_KERNEL_FEATURES"))) s->all_kernel_features = !strcmp(v, "all");
    if ((v = env("GJPT_DEVICE_MEM_LIMIT"))) s->device_mem_limit = strtoull(v, NULL, 10);
    if ((v = env("GJPT_NO_POLARIZATION")) && atoi(v) > 0) s->no_polarization = 1;
    if ((v = env("GJPT_FIXED_LAMBDA")) && atof(v) >= 360.0 && atof(v) <= 830.0) s->fixed_lambda = (float)atof(v);
    env_string("GJM_EXTRA_OPTS", s->gjm_extra_options, sizeof s->gjm_extra_options);
    if ((v = env("GJPT_FAULT_INJECT"))) {
        unsigned long a = 0, b = 1;
        if (sscanf(v, "launch:%lu:%lu", &a, &b) >= 1 && a > 0) {
            s->fault_launch = a;
            s->fault_launch_count = b;
        } else if (sscanf(v, "alloc:%lu", &a) == 1) {
            s->fault_alloc_count = a;
        } else if (sscanf(v, "read:%lu", &a) == 1) {
            s->fault_read = a;
        }
    }
}

void gj_settings_set_device(gj_settings *s, const char *device)
{
    if (!device) return;
    snprintf(s->device, sizeof s->device, "%s", device);
    snprintf(s->device_origin, sizeof s->device_origin, "--device");
}
