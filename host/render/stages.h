/* The wavefront's stages on the host: the render program (kernels/stages/render.cl) built,
 * its five kernels created (and on CPUs the fused path loop, gj_paths, built with
 * -DGJ_FUSED_PATHS: host/render/render.c), every stage's arguments bound from one list (the
 * render's buffers, then each buffer of kernels/render/scene_buffers.h: GJ_KERNEL_ARGS of
 * kernels/stages/kernel_args.h), and the launches. */
#ifndef GJ_RENDER_STAGES_H
#define GJ_RENDER_STAGES_H

#include <stddef.h>

#include "cl/runtime.h"
#include "device/scene_device.h"
#include "render/profile.h"

enum { GJ_STAGE_GENERATE, GJ_STAGE_INTERSECT, GJ_STAGE_SHADE, GJ_STAGE_SHADOW, GJ_STAGE_WRITE, GJ_STAGE_COUNT };

typedef struct gj_stages {
    gj_cl *cl;
    cl_program prog;
    cl_program prog_stage[GJ_STAGE_COUNT]; /* the build of a stage with options of its own, else 0 */
    cl_kernel k[GJ_STAGE_COUNT];
    int profile_index[GJ_STAGE_COUNT];
    cl_kernel paths;            /* the fused stages (kernels/stages/paths.cl), CPUs; else NULL */
    int paths_profile_index;
    size_t local;               /* work-group size of every launch */
    unsigned long launches;     /* launches so far (GJPT_FAULT_INJECT counts them) */
} gj_stages;

/* Builds the program and creates the kernels. options: extra build options; stage_options
 * (NULL, or per stage NULL or empty: none): options added for one stage only, which then comes
 * from a build of its own (an option such as NVIDIA's register cap holds for a whole program;
 * a build that fails with them leaves the stage to the first, with a line on stderr); fused_paths:
 * the options build the fused path loop too (-DGJ_FUSED_PATHS), its kernel created as st->paths;
 * local_size: the wanted work-group size (0: 64), lowered to what the device and every kernel
 * allow. With a profile the kernels are registered in it (on NVIDIA with -cl-nv-verbose register
 * counts, so compiled from source). GJ_EXIT_OPENCL with a message on failure. */
int gj_stages_build(gj_stages *st, gj_cl *cl, const char *options, const char *const *stage_options,
                    int fused_paths, size_t local_size, gj_profile *prof, char *err, size_t errlen);
/* Binds the same arguments to every stage (the order of GJ_KERNEL_ARGS). */
int gj_stages_bind(gj_stages *st, cl_mem state, cl_uint slots, cl_mem frame, cl_mem counters, cl_mem out,
                   const gj_device_buffers *buf, char *err, size_t errlen);
/* Binds the pass's sample buffer `out` (GJ_RENDER_ARGS' fifth) to every stage that gj_stages_bind
 * bound, the others' arguments kept (host/render/pass_readback.h: two buffers in turn). */
int gj_stages_bind_output(gj_stages *st, cl_mem out, char *err, size_t errlen);
/* Binds GJ_KERNEL_ARGS to kernel k (named `name` in messages), as gj_stages_bind does for the
 * stages; *next_arg (may be NULL) = the index of the first argument after them. */
int gj_stages_bind_kernel(cl_kernel k, const char *name, cl_mem state, cl_uint slots, cl_mem frame,
                          cl_mem counters, cl_mem out, const gj_device_buffers *buf, cl_uint *next_arg, char *err,
                          size_t errlen);
/* A kernel of the render program outside the wavefront's loop (the AOV stage): created, its
 * work-group size (*local: the stages' lowered to what it allows) and, with a profile, its entry
 * (*profile_index; -1 without). Release *k with clReleaseKernel. */
int gj_stages_extra_kernel(gj_stages *st, const char *name, gj_profile *prof, cl_kernel *k, int *profile_index,
                           size_t *local, char *err, size_t errlen);
/* Launches kernel k over `global` work-items in groups of `local` (with a profile: waits and
 * records it under profile_index). */
int gj_stages_enqueue_kernel(gj_stages *st, cl_kernel k, const char *name, int profile_index, size_t global,
                             size_t local, gj_profile *prof, char *err, size_t errlen);
/* Launches stage `which` over `global` work-items (rounded up to the work-group size); with a
 * profile, waits for it and records its time. */
int gj_stages_enqueue(gj_stages *st, int which, size_t global, gj_profile *prof, char *err, size_t errlen);
void gj_stages_release(gj_stages *st);

#endif
