/* The wavefront's stages on the host (see stages.h). */
#include "render/stages.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"
#include "kernels/render/scene_buffers.h"

static const char *const stage_names[GJ_STAGE_COUNT] = { "gj_generate", "gj_intersect", "gj_shade", "gj_shadow",
                                                         "gj_write_samples" };

/* The build log of a program (profiles read NVIDIA's register counts from it); NULL if none. */
static char *build_log(const gj_cl *cl, cl_program prog)
{
    size_t n = 0;
    clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &n);
    char *log = calloc(n + 1, 1);
    if (log) clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, n, log, NULL);
    return log;
}

int gj_stages_build(gj_stages *st, gj_cl *cl, const char *options, const char *const *stage_options,
                    int fused_paths, size_t local_size, gj_profile *prof, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    st->cl = cl;
    /* On NVIDIA a profile asks the compiler for register counts; a cached binary has no build log. */
    int nv = strstr(cl->extensions, "cl_nv_device_attribute_query") != NULL;
    int flags = (prof && nv) ? GJ_BUILD_NO_CACHE : 0;
    char opts[1536];
    snprintf(opts, sizeof(opts), "%s %s", (prof && nv) ? "-cl-nv-verbose" : "", options ? options : "");
    if (gj_cl_build_program_flags(cl, "stages/render.cl", opts, flags, &st->prog, err, errlen)) return GJ_EXIT_OPENCL;
    for (int i = 0; stage_options && i < GJ_STAGE_COUNT; i++) {
        if (!stage_options[i] || !stage_options[i][0]) continue;
        char sopts[1664];
        snprintf(sopts, sizeof(sopts), "%s %s", opts, stage_options[i]);
        /* The source built above: only the added options can fail here (a driver that refuses
         * them); the stage then comes from the first build. */
        if (gj_cl_build_program_flags(cl, "stages/render.cl", sopts, flags, &st->prog_stage[i], err, errlen)) {
            fprintf(stderr, "gjpt: %s; %s taken from the build without %s\n", err, stage_names[i], stage_options[i]);
            err[0] = 0;
            st->prog_stage[i] = NULL;
        }
    }
    st->local = local_size > 0 ? local_size : 64;
    if (st->local > cl->max_work_group) st->local = cl->max_work_group;
    for (int i = 0; i < GJ_STAGE_COUNT; i++) {
        cl_int s;
        cl_program prog = st->prog_stage[i] ? st->prog_stage[i] : st->prog;
        st->k[i] = clCreateKernel(prog, stage_names[i], &s);
        if (s != CL_SUCCESS) {
            snprintf(err, errlen, "stages/render.cl: no kernel %s: %s", stage_names[i], gj_cl_error_name(s));
            return GJ_EXIT_OPENCL;
        }
        size_t wg = 0;
        clGetKernelWorkGroupInfo(st->k[i], cl->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof(wg), &wg, NULL);
        if (wg > 0 && st->local > wg) st->local = wg;
        if (prof) {
            char *log = build_log(cl, prog);
            st->profile_index[i] = gj_profile_add_kernel(prof, cl, st->k[i], stage_names[i], log);
            free(log);
        }
    }
    if (fused_paths) {
        int rc = gj_stages_extra_kernel(st, "gj_paths", prof, &st->paths, &st->paths_profile_index, &st->local, err,
                                        errlen);
        if (rc) return rc;
    }
    if (prof)
        for (int i = 0; i < prof->num_kernels; i++)
            prof->k[i].occupancy = gj_profile_nv_occupancy(cl, prof->k[i].registers, st->local);
    return 0;
}

int gj_stages_bind_kernel(cl_kernel k, const char *name, cl_mem state, cl_uint slots, cl_mem frame,
                          cl_mem counters, cl_mem out, const gj_device_buffers *buf, cl_uint *next_arg, char *err,
                          size_t errlen)
{
    cl_int s = CL_SUCCESS;
    int bad_arg = -1, a = 0;
    /* The first failure is reported with its argument index and error name. */
#define BIND(size, ptr)                                                                              \
    do {                                                                                             \
        cl_int s_ = clSetKernelArg(k, (cl_uint)a, size, ptr);                                        \
        if (s_ != CL_SUCCESS && s == CL_SUCCESS) { s = s_; bad_arg = a; }                            \
        a++;                                                                                         \
    } while (0)
    /* GJ_RENDER_ARGS */
    BIND(sizeof state, &state);
    BIND(sizeof slots, &slots);
    BIND(sizeof frame, &frame);
    BIND(sizeof counters, &counters);
    BIND(sizeof out, &out);
#define BIND_SCENE_BUFFER(name, type, what) BIND(sizeof buf->name, &buf->name);
    GJ_SCENE_BUFFERS(BIND_SCENE_BUFFER)
#undef BIND_SCENE_BUFFER
#undef BIND
    if (s != CL_SUCCESS) {
        snprintf(err, errlen, "clSetKernelArg(%s, argument %d): %s", name, bad_arg, gj_cl_error_name(s));
        return GJ_EXIT_OPENCL;
    }
    if (next_arg) *next_arg = (cl_uint)a;
    return 0;
}

int gj_stages_bind(gj_stages *st, cl_mem state, cl_uint slots, cl_mem frame, cl_mem counters, cl_mem out,
                   const gj_device_buffers *buf, char *err, size_t errlen)
{
    for (int which = 0; which < GJ_STAGE_COUNT; which++) {
        int rc = gj_stages_bind_kernel(st->k[which], stage_names[which], state, slots, frame, counters, out, buf,
                                       NULL, err, errlen);
        if (rc) return rc;
    }
    if (st->paths)
        return gj_stages_bind_kernel(st->paths, "gj_paths", state, slots, frame, counters, out, buf, NULL, err, errlen);
    return 0;
}

/* The index of `out` in GJ_RENDER_ARGS (kernels/stages/kernel_args.h): state, slots, frame,
 * counters, out. */
#define GJ_ARG_OUT 4

int gj_stages_bind_output(gj_stages *st, cl_mem out, char *err, size_t errlen)
{
    for (int which = 0; which <= GJ_STAGE_COUNT; which++) {
        cl_kernel k = which < GJ_STAGE_COUNT ? st->k[which] : st->paths;
        if (!k) continue;
        cl_int s = clSetKernelArg(k, GJ_ARG_OUT, sizeof out, &out);
        if (s != CL_SUCCESS) {
            snprintf(err, errlen, "clSetKernelArg(%s, argument %d): %s",
                     which < GJ_STAGE_COUNT ? stage_names[which] : "gj_paths", GJ_ARG_OUT, gj_cl_error_name(s));
            return GJ_EXIT_OPENCL;
        }
    }
    return 0;
}

int gj_stages_enqueue_kernel(gj_stages *st, cl_kernel k, const char *name, int profile_index, size_t global,
                             size_t local, gj_profile *prof, char *err, size_t errlen)
{
    cl_event ev = NULL;
    size_t g = (global + local - 1) / local * local;
    const gj_settings *set = &st->cl->settings;
    unsigned long n = ++st->launches;
    cl_int s = set->fault_launch && n >= set->fault_launch && n < set->fault_launch + set->fault_launch_count
             ? CL_OUT_OF_RESOURCES /* injected (GJPT_FAULT_INJECT) */
             : clEnqueueNDRangeKernel(st->cl->queue, k, 1, NULL, &g, &local, 0, NULL, prof ? &ev : NULL);
    if (s != CL_SUCCESS) {
        snprintf(err, errlen, "launching %s (global %zu, local %zu): %s", name, g, local, gj_cl_error_name(s));
        return s == CL_OUT_OF_RESOURCES || s == CL_MEM_OBJECT_ALLOCATION_FAILURE ? GJ_EXIT_DEVICE_MEMORY : GJ_EXIT_OPENCL;
    }
    if (prof) {
        clWaitForEvents(1, &ev);
        gj_profile_launch(prof, profile_index, g, local, ev);
        clReleaseEvent(ev);
    }
    return 0;
}

int gj_stages_enqueue(gj_stages *st, int which, size_t global, gj_profile *prof, char *err, size_t errlen)
{
    return gj_stages_enqueue_kernel(st, st->k[which], stage_names[which], st->profile_index[which], global, st->local,
                                    prof, err, errlen);
}

int gj_stages_extra_kernel(gj_stages *st, const char *name, gj_profile *prof, cl_kernel *k, int *profile_index,
                           size_t *local, char *err, size_t errlen)
{
    cl_int s;
    *k = clCreateKernel(st->prog, name, &s);
    if (s != CL_SUCCESS) {
        *k = NULL;
        snprintf(err, errlen, "stages/render.cl: no kernel %s: %s", name, gj_cl_error_name(s));
        return GJ_EXIT_OPENCL;
    }
    size_t wg = 0;
    clGetKernelWorkGroupInfo(*k, st->cl->device, CL_KERNEL_WORK_GROUP_SIZE, sizeof(wg), &wg, NULL);
    *local = wg > 0 && st->local > wg ? wg : st->local;
    *profile_index = -1;
    if (prof) {
        char *log = build_log(st->cl, st->prog);
        *profile_index = gj_profile_add_kernel(prof, st->cl, *k, name, log);
        free(log);
        if (*profile_index >= 0)
            prof->k[*profile_index].occupancy = gj_profile_nv_occupancy(st->cl, prof->k[*profile_index].registers, *local);
    }
    return 0;
}

void gj_stages_release(gj_stages *st)
{
    for (int i = 0; i < GJ_STAGE_COUNT; i++)
        if (st->k[i]) clReleaseKernel(st->k[i]);
    if (st->paths) clReleaseKernel(st->paths);
    if (st->prog) clReleaseProgram(st->prog);
    for (int i = 0; i < GJ_STAGE_COUNT; i++)
        if (st->prog_stage[i]) clReleaseProgram(st->prog_stage[i]);
    memset(st, 0, sizeof *st);
}
