/* Settings that come from the environment: gj_settings_from_env is the one place where gjpt
 * reads environment variables. `render`, `gjm`, the benchmarks and the test fixtures fill a
 * gj_settings with it and pass it down: gj_cl_open keeps a copy in gj_cl (device choice,
 * kernel sources, binary cache, build log, memory limit), and `render` copies the rendering
 * ones into gj_render_options. Library code never calls getenv. The variables and their
 * defaults are listed in docs/cli.md ("Environment"). */
#ifndef GJ_CORE_SETTINGS_H
#define GJ_CORE_SETTINGS_H

#include <stddef.h>

#define GJ_SETTINGS_PATH_MAX 4096

/* How the render's kernels follow the paths (host/render/render.c). */
enum { GJ_PATH_LOOP_AUTO, GJ_PATH_LOOP_WAVEFRONT, GJ_PATH_LOOP_FUSED };
/* How a pass's samples come back from the device (host/render/pass_readback.h). */
enum { GJ_READBACK_AUTO, GJ_READBACK_SERIAL, GJ_READBACK_OVERLAP };

typedef struct gj_settings {
    char device[256];                       /* GJPT_DEVICE: default device (index or name substring);
                                               "": the first GPU, else the first CPU */
    char device_origin[32];                 /* where device came from, for messages ("GJPT_DEVICE",
                                               "--device") */
    char source_dir[GJ_SETTINGS_PATH_MAX];  /* GJPT_SOURCE_DIR: the source tree, or an installed share/gjpt
                                               laid out as its subset (kernels/, data/, tests/kernels/);
                                               default: <the binary's folder>/../share/gjpt when it holds
                                               kernels/, else the tree it was built in when that exists
                                               (an install build has none), else "" */
    char kernel_dir[GJ_SETTINGS_PATH_MAX];  /* GJPT_KERNEL_DIR: kernel sources; default <source_dir>/kernels */
    char kernel_origin[48];                 /* where kernel_dir came from, for --verbose and messages:
                                               "GJPT_KERNEL_DIR", "GJPT_SOURCE_DIR", "next to the binary",
                                               "the source tree compiled in", "" (none found) */
    char searched[2 * GJ_SETTINGS_PATH_MAX + 128]; /* the default places looked in, for messages */
    char cache_dir[GJ_SETTINGS_PATH_MAX];   /* GJPT_CACHE_DIR: compiled program binaries; default
                                               $XDG_CACHE_HOME/gjpt, else $HOME/.cache/gjpt ("": none) */
    int no_cache;                           /* GJPT_NO_CACHE=1: always compile from source */
    int build_log;                          /* GJPT_BUILD_LOG=1: print the log of every successful build */
    char cl_options[1024];                  /* GJPT_CL_OPTIONS: extra build options of the render program */
    int local_size;                         /* GJPT_LOCAL_SIZE: work-group size of the stages (0: 64) */
    int path_loop;                          /* GJPT_PATH_LOOP: GJ_PATH_LOOP_WAVEFRONT ("wavefront") or
                                               GJ_PATH_LOOP_FUSED ("fused") on every device; 0 (unset):
                                               fused on CPUs, the wavefront on GPUs and accelerators */
    int readback;                           /* GJPT_READBACK: GJ_READBACK_OVERLAP ("overlap": read beside
                                               the next pass) or GJ_READBACK_SERIAL ("serial": on the
                                               render's queue after the pass) on every device; 0
                                               (unset): overlap on GPUs and accelerators, serial on CPUs */
    int all_kernel_features;                /* GJPT_KERNEL_FEATURES=all: the render program with every
                                               kernel feature group, whatever the scene uses
                                               (kernels/render/kernel_features.h); unset or "scene": the
                                               scene's groups only */
    unsigned long long device_mem_limit;    /* GJPT_DEVICE_MEM_LIMIT: bytes the device is taken to have
                                               (0: its own size; tests reach the out-of-memory path) */
    int no_polarization;                    /* GJPT_NO_POLARIZATION=1: as --no-polarization */
    float fixed_lambda;                     /* GJPT_FIXED_LAMBDA: every path at this wavelength, nm
                                               (360..830, tests of dispersion; 0: sampled) */
    char rgb2spec[GJ_SETTINGS_PATH_MAX];    /* GJPT_RGB2SPEC: the RGB uplift table; default
                                               <source_dir>/data/rgb2spec_srgb.bin */
    char gjm_extra_options[1024];           /* GJM_EXTRA_OPTS: extra build options of the gjm tool's kernels */
    /* GJPT_FAULT_INJECT (tests of the device-fault retry): "launch:N[:K]" makes kernel launches
       N..N+K-1 of a render (from 1; K default 1) fail with CL_OUT_OF_RESOURCES, "alloc:K" the
       first K path-state allocations with CL_MEM_OBJECT_ALLOCATION_FAILURE, "read:N" the Nth
       pass read beside the next pass (host/render/pass_readback.h) with CL_OUT_OF_RESOURCES. */
    unsigned long fault_launch, fault_launch_count, fault_alloc_count, fault_read;
} gj_settings;

/* The defaults: the installed tree next to the binary, else the compiled-in source tree; no
 * environment read. */
void gj_settings_default(gj_settings *s);
/* The defaults, then every variable set in the environment. */
void gj_settings_from_env(gj_settings *s);
/* 0 when kernel_dir is a folder; else 1 with a message naming where the kernels were looked
 * for (the programs exit with GJ_EXIT_OPENCL). */
int gj_settings_check_kernels(const gj_settings *s, char *err, size_t errlen);
/* A device named on a command line (--device) over the environment's; NULL leaves it. */
void gj_settings_set_device(gj_settings *s, const char *device);

#endif
