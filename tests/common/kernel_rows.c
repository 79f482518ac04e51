/* Test helper: row kernels in float and double (see kernel_rows.h). */
#include "kernel_rows.h"
#include "cl_fixture.h"

#include <stdio.h>
#include <stdlib.h>

int gj_rows_open(gj_rows *r, const char *path)
{
    char err[2048], full[GJ_SETTINGS_PATH_MAX + 1024];
    r->prog[0] = r->prog[1] = NULL;
    if (gj_cl_open(&r->cl, gj_test_settings(), err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    snprintf(full, sizeof full, "%s/%s", r->cl.settings.source_dir, path);
    if (gj_cl_build_program(&r->cl, full, "", &r->prog[0], err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    if (r->cl.has_fp64 && gj_cl_build_program(&r->cl, full, "-DGJ_DOUBLE=1", &r->prog[1], err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

void gj_rows_close(gj_rows *r)
{
    for (int i = 0; i < 2; i++)
        if (r->prog[i])
            clReleaseProgram(r->prog[i]);
    gj_cl_close(&r->cl);
}

double *gj_rows_run(gj_rows *r, int dbl, const char *kernel, cl_mem extra, const double *in, int n, int nin,
                    int nout)
{
    size_t rs = dbl ? sizeof(double) : sizeof(float);
    size_t in_bytes = rs * (size_t)n * (size_t)(nin > 0 ? nin : 1);
    size_t out_bytes = rs * (size_t)n * (size_t)nout;
    char *hin = calloc(1, in_bytes);
    char *hout = malloc(out_bytes);
    double *out = malloc(sizeof(double) * (size_t)n * (size_t)nout);
    if (!hin || !hout || !out)
        abort();
    for (int i = 0; i < n * nin; i++) {
        if (dbl)
            ((double *)hin)[i] = in[i];
        else
            ((float *)hin)[i] = (float)in[i];
    }
    cl_int st;
    cl_kernel k = clCreateKernel(r->prog[dbl], kernel, &st);
    CHECK(st);
    cl_mem bin = clCreateBuffer(r->cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, in_bytes, hin, &st);
    CHECK(st);
    cl_mem bout = clCreateBuffer(r->cl.context, CL_MEM_WRITE_ONLY, out_bytes, NULL, &st);
    CHECK(st);
    cl_uint a = 0;
    if (extra)
        CHECK(clSetKernelArg(k, a++, sizeof extra, &extra));
    CHECK(clSetKernelArg(k, a++, sizeof bin, &bin));
    CHECK(clSetKernelArg(k, a++, sizeof bout, &bout));
    CHECK(clSetKernelArg(k, a++, sizeof n, &n));
    size_t g = (size_t)n;
    CHECK(clEnqueueNDRangeKernel(r->cl.queue, k, 1, NULL, &g, NULL, 0, NULL, NULL));
    CHECK(clEnqueueReadBuffer(r->cl.queue, bout, CL_TRUE, 0, out_bytes, hout, 0, NULL, NULL));
    for (int i = 0; i < n * nout; i++)
        out[i] = dbl ? ((double *)hout)[i] : (double)((float *)hout)[i];
    free(hin);
    free(hout);
    clReleaseMemObject(bin);
    clReleaseMemObject(bout);
    clReleaseKernel(k);
    return out;
}
