/* Kernel profile of a render (--profile, --profile-json): per kernel the launch
 * count and OpenCL event times, work sizes and what the device says about the
 * compiled kernel (work-group limits, private/local memory, registers and the
 * theoretical occupancy where the vendor exposes them); per wavefront iteration
 * the fraction of path slots alive; ray counts per stage. */
#ifndef GJ_PROFILE_H
#define GJ_PROFILE_H

#include <stdint.h>
#include <stdio.h>

#include "cl/runtime.h"

#define GJ_PROFILE_MAX_KERNELS 8
#define GJ_PROFILE_MAX_ITERS 64

typedef struct gj_kernel_profile {
    char name[64];
    uint64_t launches;
    double total_ms;
    size_t global_size;          /* last launch */
    size_t local_size;
    size_t work_group_size;      /* CL_KERNEL_WORK_GROUP_SIZE */
    size_t preferred_multiple;   /* CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE */
    uint64_t private_mem;        /* CL_KERNEL_PRIVATE_MEM_SIZE, bytes per work-item */
    uint64_t local_mem;          /* CL_KERNEL_LOCAL_MEM_SIZE */
    int registers;               /* -1: unknown */
    double occupancy;            /* theoretical, 0..1; < 0: unknown */
} gj_kernel_profile;

typedef struct gj_profile {
    int num_kernels;
    gj_kernel_profile k[GJ_PROFILE_MAX_KERNELS];
    /* Live fraction of the slots per wavefront iteration of a pass (the
     * iteration index is the "bounce" of the slots' oldest paths), averaged
     * over passes. */
    int num_iters;
    double live_sum[GJ_PROFILE_MAX_ITERS];
    uint64_t live_count[GJ_PROFILE_MAX_ITERS];
    uint64_t camera_rays, extension_rays, shadow_rays;
    double frame_seconds;        /* wall time of the passes */
    uint64_t slots;
    char device[256];
    char register_source[64];    /* where registers came from, or "" */
} gj_profile;

/* Registers a kernel (queries the static attributes); returns its index. */
int gj_profile_add_kernel(gj_profile *p, const gj_cl *cl, cl_kernel k, const char *name,
                          const char *build_log);
void gj_profile_launch(gj_profile *p, int idx, size_t global, size_t local, cl_event ev);
void gj_profile_live(gj_profile *p, int iter, double fraction);
void gj_profile_print(const gj_profile *p, FILE *out);
int gj_profile_write_json(const gj_profile *p, const char *path, char *err, size_t errlen);

/* The register count of `kernel` in an NVIDIA -cl-nv-verbose build log
 * ("ptxas info    : Used 40 registers" after "Compiling entry function 'name'"); -1. */
int gj_profile_nv_registers(const char *build_log, const char *kernel);
/* Theoretical occupancy (0..1) of an NVIDIA SM for `regs` registers per
 * work-item and work-groups of local_size; < 0 when the device does not tell. */
double gj_profile_nv_occupancy(const gj_cl *cl, int regs, size_t local_size);

#endif
