/* OpenCL runtime: device discovery and choice, context and queue, program builds
 * from kernels/ with #include resolution and an on-disk binary cache (not where PoCL's own
 * serves better: gj_cl_binary_cache_applies), error names.
 *
 * Conventions: functions that can fail return 0 on success and non-zero on failure,
 * writing a one-line message (naming the file and the problem) into err[errlen]. */
#ifndef GJ_CL_RUNTIME_H
#define GJ_CL_RUNTIME_H

#include <stddef.h>
#include <stdio.h>

#include <CL/cl.h>

#include "core/settings.h"

typedef struct gj_cl {
    cl_platform_id platform;
    cl_device_id device;
    cl_context context;
    cl_command_queue queue; /* in-order, CL_QUEUE_PROFILING_ENABLE */
    cl_device_type type;
    char device_name[256];
    char platform_name[256];
    char vendor[256];
    char driver_version[128];
    char device_version[128];  /* "OpenCL 3.0 PoCL ..." */
    char c_version[128];       /* CL_DEVICE_OPENCL_C_VERSION */
    char extensions[8192];
    int has_fp64;              /* cl_khr_fp64 or CL_DEVICE_DOUBLE_FP_CONFIG != 0 */
    cl_uint compute_units;
    cl_ulong global_mem;
    cl_ulong max_alloc;
    size_t max_work_group;
    gj_settings settings;      /* as given to gj_cl_open: kernel sources, cache, build log, memory limit */
    int sub_device;            /* 1: device is a sub-device (device fission) of the listed one, released
                                  with the context */
    int part, parts;           /* sub-device part of parts (0 of 1 for a whole device) */
} gj_cl;

/* Program build statistics, process-wide (tests count compilations). */
typedef struct gj_build_stats {
    int compiled;    /* programs built from source */
    int cache_hits;  /* programs loaded from the binary cache */
} gj_build_stats;

/* "CL_INVALID_WORK_GROUP_SIZE" for -54; "CL_UNKNOWN_ERROR(-1234)" style for others
 * (returned in a static buffer for unknown codes). */
const char *gj_cl_error_name(cl_int err);

/* Prints every platform and device (type, compute units, memory, OpenCL C version,
 * fp64). Returns 0, or non-zero with a message on stderr when no platform exists. */
int gj_cl_list_devices(FILE *out);

/* Opens the device settings->device names (NULL settings: gj_settings_default): a spec of
 * digits is a global device index (as listed), anything else a case-insensitive substring of
 * "platform name / device name"; "" picks the first GPU, else the first CPU. The settings are
 * kept in cl->settings. */
int gj_cl_open(gj_cl *cl, const gj_settings *settings, char *err, size_t errlen);
/* As gj_cl_open, on sub-device `part` of `parts` that split the device equally by compute units
 * (clCreateSubDevices, CL_DEVICE_PARTITION_EQUALLY: device fission); parts 1 opens the whole
 * device. Fails with a message when the device cannot be split so. */
int gj_cl_open_part(gj_cl *cl, const gj_settings *settings, int part, int parts, char *err, size_t errlen);
void gj_cl_close(gj_cl *cl);
/* The device's name for messages, with "[part i of n]" for a sub-device (device_name is the
 * device's own, shared by its parts: the binary cache's key). Returns buf. */
const char *gj_cl_label(const gj_cl *cl, char *buf, size_t n);
/* The number of devices gj_cl_list_devices lists (0 when there is no platform). */
int gj_cl_device_count(void);

/* Builds the program in file `path` (absolute, or relative to cl->settings.kernel_dir).
 * #include "x.h" is resolved by the host: first next to the including file, then
 * in the kernel dir; the flattened source carries #line directives so build logs
 * name the original file and line. `options` are extra build options (e.g.
 * "-DGJ_DOUBLE=1"); -cl-std=CL1.2 is always added. The compiled binary is cached
 * in cl->settings.cache_dir keyed by device, platform, driver version, flattened
 * source and options (not with settings.no_cache or GJ_BUILD_NO_CACHE, nor where
 * gj_cl_binary_cache_applies says no). On a build failure the build log is written
 * to stderr and the function fails. */
int gj_cl_build_program(gj_cl *cl, const char *path, const char *options,
                        cl_program *out, char *err, size_t errlen);
/* gj_cl_build_program with flags: GJ_BUILD_NO_CACHE compiles from source (a program loaded
 * from a binary has no build log, e.g. NVIDIA's -cl-nv-verbose register counts). */
#define GJ_BUILD_NO_CACHE 1
int gj_cl_build_program_flags(gj_cl *cl, const char *path, const char *options, int flags,
                              cl_program *out, char *err, size_t errlen);

/* Non-zero where gjpt's binary cache is used for cl's device: everywhere but on PoCL with its
 * own kernel cache and its work-group specialization on (POCL_KERNEL_CACHE and
 * POCL_WORK_GROUP_SPECIALIZATION both unset or "1...", the defaults; read at each build, PoCL
 * reads them at its start: set them before gj_cl_open). There PoCL's cache serves warm builds
 * from source, and asking for the binary costs a second compilation of every kernel. */
int gj_cl_binary_cache_applies(const gj_cl *cl);

/* Process-wide build counters (for tests and --verbose). */
gj_build_stats gj_cl_build_stats(void);

/* Reads a whole file into a malloc'd NUL-terminated buffer; NULL on failure. */
char *gj_read_file(const char *path, size_t *size);

/* Formats "<what>: <CL error name>" into err and returns non-zero when st != CL_SUCCESS. */
int gj_cl_fail(cl_int st, const char *what, char *err, size_t errlen);

/* Milliseconds between CL_PROFILING_COMMAND_START and _END of an event. */
double gj_cl_event_ms(cl_event ev);

#endif
