/* Test helper: build a test kernel file in float and (where the device has fp64) double,
 * and run "row" kernels: kernel(extra?, in, out, n) with n rows of nin reals in and nout
 * reals out, converting from/to double on the host. */
#ifndef GJ_TEST_KERNEL_ROWS_H
#define GJ_TEST_KERNEL_ROWS_H

#include "cl/runtime.h"

typedef struct gj_rows {
    gj_cl cl;
    cl_program prog[2]; /* [0] float, [1] double or NULL */
} gj_rows;

/* path relative to the source tree (e.g. "tests/kernels/x.cl"); 0 on success. */
int gj_rows_open(gj_rows *r, const char *path);
void gj_rows_close(gj_rows *r);

/* Returns n*nout doubles (malloc'd). `extra` (may be NULL) is passed as argument 0. */
double *gj_rows_run(gj_rows *r, int dbl, const char *kernel, cl_mem extra, const double *in, int n, int nin,
                    int nout);

#endif
