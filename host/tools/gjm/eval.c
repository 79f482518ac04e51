/* Host side of tests/kernels/gjm_eval.cl. */
#include "tools/gjm/eval.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char *gjm_eval_kernel_path(const gj_cl *cl)
{
    static char path[GJ_SETTINGS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/tests/kernels/gjm_eval.cl", cl->settings.source_dir);
    return path;
}

int gjm_eval_build(gj_cl *cl, int is_double, cl_program *out, char *err, size_t errlen)
{
    return gjm_eval_build_lanes(cl, is_double, GJM_EVAL_LANES, out, err, errlen);
}

int gjm_eval_build_lanes(gj_cl *cl, int is_double, int lanes, cl_program *out, char *err, size_t errlen)
{
    return gjm_eval_build_options(cl, is_double, lanes, cl->settings.gjm_extra_options, out, err, errlen);
}

int gjm_eval_build_scalar(gj_cl *cl, int is_double, cl_program *out, char *err, size_t errlen)
{
    return gjm_eval_build_options(cl, is_double, 1, NULL, out, err, errlen);
}

int gjm_eval_build_options(gj_cl *cl, int is_double, int lanes, const char *extra, cl_program *out, char *err,
                           size_t errlen)
{
    if (is_double && !cl->has_fp64) {
        snprintf(err, errlen, "device \"%s\" has no double precision (cl_khr_fp64): cannot use --double",
                 cl->device_name);
        return 1;
    }
    char opts[512];
    snprintf(opts, sizeof opts, "-DGJ_LANES=%d%s %s", lanes, is_double ? " -DGJ_DOUBLE=1" : "", extra ? extra : "");
    return gj_cl_build_program(cl, gjm_eval_kernel_path(cl), opts, out, err, errlen);
}

/* doubles -> device reals */
static void *pack(const double *v, size_t count, int is_double)
{
    if (is_double) {
        double *p = malloc(count * sizeof *p);
        if (p)
            memcpy(p, v, count * sizeof *p);
        return p;
    }
    float *p = malloc(count * sizeof *p);
    if (p)
        for (size_t k = 0; k < count; ++k)
            p[k] = (float)v[k];
    return p;
}

static double process_cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
}

int gjm_eval_run(gj_cl *cl, cl_program prog, int is_double, const char *kernel, const double *in,
                 const double *l, double *out, size_t n, double *ms, char *err, size_t errlen)
{
    return gjm_eval_run_cpu(cl, prog, is_double, kernel, in, l, out, n, ms, NULL, err, errlen);
}

int gjm_eval_run_cpu(gj_cl *cl, cl_program prog, int is_double, const char *kernel, const double *in,
                     const double *l, double *out, size_t n, double *ms, double *cpu_ms, char *err,
                     size_t errlen)
{
    return gjm_eval_run_lanes(cl, prog, is_double, kernel, 1, in, l, out, n, ms, cpu_ms, err, errlen);
}

int gjm_eval_run_lanes(gj_cl *cl, cl_program prog, int is_double, const char *kernel, int lanes,
                       const double *in, const double *l, double *out, size_t n, double *ms, double *cpu_ms,
                       char *err, size_t errlen)
{
    if (n == 0)
        return 0;
    size_t rs = is_double ? sizeof(double) : sizeof(float);
    int rc = 1;
    cl_int st;
    cl_kernel k = NULL;
    cl_mem bin = NULL, bl = NULL, bout = NULL;
    cl_event ev = NULL;
    void *hin = pack(in, 18 * n, is_double), *hl = pack(l, n, is_double), *hout = malloc(18 * n * rs);
    if (!hin || !hl || !hout) {
        snprintf(err, errlen, "%s: out of memory for %zu items", kernel, n);
        goto done;
    }
    k = clCreateKernel(prog, kernel, &st);
    if (gj_cl_fail(st, kernel, err, errlen))
        goto done;
    bin = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, 18 * n * rs, hin, &st);
    if (gj_cl_fail(st, "clCreateBuffer", err, errlen))
        goto done;
    bl = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n * rs, hl, &st);
    if (gj_cl_fail(st, "clCreateBuffer", err, errlen))
        goto done;
    bout = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, 18 * n * rs, NULL, &st);
    if (gj_cl_fail(st, "clCreateBuffer", err, errlen))
        goto done;
    /* Timed runs: write the output buffer once before the timed kernel. A fresh buffer's
     * pages are mapped by the kernel's first stores (page faults inside the timing);
     * glibc serves allocations above its mmap threshold (at most 32 MiB) with fresh pages
     * every time, so the double programs' 38 MB outputs at 2^18 items paid ~10-20 ms of
     * page faults per run while the float ones (19 MB, reused heap pages) did not. */
    if (ms || cpu_ms) {
        cl_uchar zero = 0;
        st = clEnqueueFillBuffer(cl->queue, bout, &zero, 1, 0, 18 * n * rs, 0, NULL, NULL);
        st |= clFinish(cl->queue);
        if (gj_cl_fail(st, "clEnqueueFillBuffer", err, errlen))
            goto done;
    }
    cl_uint cn = (cl_uint)n;
    st = clSetKernelArg(k, 0, sizeof bin, &bin);
    st |= clSetKernelArg(k, 1, sizeof bl, &bl);
    st |= clSetKernelArg(k, 2, sizeof bout, &bout);
    st |= clSetKernelArg(k, 3, sizeof cn, &cn);
    if (gj_cl_fail(st, "clSetKernelArg", err, errlen))
        goto done;
    /* An explicit small work-group: left to itself PoCL may pick thousands of work-items
     * per group, and their private 3x3 matrices overflow the worker thread's stack.
     * Lane kernels: `lanes` cases per work-item, 64 cases per group as well. */
    size_t per = lanes > 1 ? (size_t)lanes : 1, items = (n + per - 1) / per;
    size_t local = 64 / per > 0 ? 64 / per : 1;
    if (local > cl->max_work_group)
        local = cl->max_work_group;
    size_t global = (items + local - 1) / local * local;
    double cpu0 = process_cpu_ms();
    st = clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &global, &local, 0, NULL, &ev);
    if (gj_cl_fail(st, kernel, err, errlen))
        goto done;
    st = clWaitForEvents(1, &ev);
    if (gj_cl_fail(st, kernel, err, errlen))
        goto done;
    if (cpu_ms)
        *cpu_ms = process_cpu_ms() - cpu0;
    st = clEnqueueReadBuffer(cl->queue, bout, CL_TRUE, 0, 18 * n * rs, hout, 0, NULL, NULL);
    if (gj_cl_fail(st, "clEnqueueReadBuffer", err, errlen))
        goto done;
    if (ms)
        *ms = gj_cl_event_ms(ev);
    for (size_t j = 0; j < 18 * n; ++j)
        out[j] = is_double ? ((double *)hout)[j] : (double)((float *)hout)[j];
    rc = 0;
done:
    if (ev)
        clReleaseEvent(ev);
    if (bout)
        clReleaseMemObject(bout);
    if (bl)
        clReleaseMemObject(bl);
    if (bin)
        clReleaseMemObject(bin);
    if (k)
        clReleaseKernel(k);
    free(hin);
    free(hl);
    free(hout);
    return rc;
}
