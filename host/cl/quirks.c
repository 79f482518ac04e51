/* Build options per OpenCL implementation (see quirks.h). */
#include "cl/quirks.h"

#include <stdio.h>
#include <string.h>

void gj_cl_quirk_options(const gj_cl *cl, char *out, size_t n)
{
    out[0] = 0;
    if (strstr(cl->platform_name, "Oclgrind"))
        snprintf(out, n, "-cl-opt-disable -DGJ_PORTABLE_BITREVERSE=1 -DGJ_NO_FORCE_INLINE=1");
}

cl_int gj_cl_zero_buffer(gj_cl *cl, cl_mem m, size_t size)
{
    if (!strstr(cl->platform_name, "Oclgrind")) {
        cl_uint zero = 0;
        cl_int st = clEnqueueFillBuffer(cl->queue, m, &zero, sizeof zero, 0, size, 0, NULL, NULL);
        return st == CL_SUCCESS ? clFinish(cl->queue) : st;
    }
    static const unsigned char zeros[1 << 16];
    for (size_t at = 0; at < size; at += sizeof zeros) {
        size_t n = size - at < sizeof zeros ? size - at : sizeof zeros;
        cl_int st = clEnqueueWriteBuffer(cl->queue, m, CL_TRUE, at, n, zeros, 0, NULL, NULL);
        if (st != CL_SUCCESS) return st;
    }
    return CL_SUCCESS;
}
