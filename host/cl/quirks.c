/* Build options per OpenCL implementation (see quirks.h). */
#include "cl/quirks.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Oclgrind 21.10, the device simulator of make check-ub: every quirk below is its. */
static int is_oclgrind(const gj_cl *cl)
{
    return strstr(cl->platform_name, "Oclgrind") != NULL;
}

void gj_cl_quirk_options(const gj_cl *cl, char *out, size_t n)
{
    out[0] = 0;
    if (is_oclgrind(cl))
        snprintf(out, n, "-cl-opt-disable -DGJ_PORTABLE_BITREVERSE=1 -DGJ_NO_FORCE_INLINE=1");
}

cl_int gj_cl_zero_buffer(gj_cl *cl, cl_mem m, size_t size)
{
    if (!is_oclgrind(cl)) {
        cl_uint zero = 0;
        cl_int st = clEnqueueFillBuffer(cl->queue, m, &zero, sizeof zero, 0, size, 0, NULL, NULL);
        return st == CL_SUCCESS ? clFinish(cl->queue) : st;
    }
    /* one write from offset 0 (gj_cl_quirk_whole_writes: not in pieces) */
    void *zeros = calloc(1, size ? size : 1);
    if (!zeros) return CL_OUT_OF_HOST_MEMORY;
    cl_int st = clEnqueueWriteBuffer(cl->queue, m, CL_TRUE, 0, size, zeros, 0, NULL, NULL);
    free(zeros);
    return st;
}

int gj_cl_quirk_whole_writes(const gj_cl *cl)
{
    return is_oclgrind(cl);
}
