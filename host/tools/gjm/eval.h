/* Running the GJM kernels (tests/kernels/gjm_eval.cl) on an OpenCL device, for the
 * `gjm` tool, the tests and the benchmark. All host data are doubles; the float
 * program receives them rounded to float (exact for reference inputs). */
#ifndef GJ_GJM_EVAL_H
#define GJ_GJM_EVAL_H

#include <stddef.h>

#include "cl/runtime.h"

/* Absolute path of the kernel file. */
const char *gjm_eval_kernel_path(const gj_cl *cl);

/* The program is built at one lane width (-DGJ_LANES, kernels/math/real.h): width 1 has
 * the one-case kernels (gjm_eval_closed, gjm_eval_pade, gjm_expi_closed, gjm_expi_pade,
 * gjm_gamma_of, gjm_elementary), width N > 1 the lane kernels (gjm_eval_closed_lanes,
 * gjm_eval_pade_lanes: N cases per work-item), the same headers instantiated on lanes.
 * GJM_EVAL_LANES: the width of the lane programs gjm_eval_build makes. `gjm eval` uses them on
 * CPU devices only (they fill a CPU's SIMD registers; a GPU's work-items are its SIMD lanes
 * already, and AMD's compiler took over 10 minutes on the 16-lane double program, so GPUs
 * get the one-case kernels). */
#define GJM_EVAL_LANES 16

/* Builds gjm_eval.cl with the lane kernels on GJM_EVAL_LANES lanes, in float, or in double
 * (-DGJ_DOUBLE=1; fails with a clear message when the device has no fp64). */
int gjm_eval_build(gj_cl *cl, int is_double, cl_program *out, char *err, size_t errlen);
/* The same at width `lanes` (2, 4, 8, 16 or 32; 1: the one-case kernels), with the extra
 * options of the environment variable GJM_EXTRA_OPTS appended (for experiments). */
int gjm_eval_build_lanes(gj_cl *cl, int is_double, int lanes, cl_program *out, char *err, size_t errlen);
/* The one-case kernels (width 1, no extra options): the renderer's scalar closed form, the
 * Pade peer, and the closed form where a compiler refuses the lane code (wide vectors). */
int gjm_eval_build_scalar(gj_cl *cl, int is_double, cl_program *out, char *err, size_t errlen);
/* The program at width `lanes` with extra build options appended (`extra` may be NULL). */
int gjm_eval_build_options(gj_cl *cl, int is_double, int lanes, const char *extra, cl_program *out, char *err,
                           size_t errlen);

/* Runs `kernel` (a one-case kernel of a width-1 program) on n items: in has 18 doubles per item, l one per item, out receives 18 per item.
 * *ms (optional) is the kernel's device time. */
int gjm_eval_run(gj_cl *cl, cl_program prog, int is_double, const char *kernel, const double *in,
                 const double *l, double *out, size_t n, double *ms, char *err, size_t errlen);

/* The same, also giving *cpu_ms (optional): the process CPU time (all threads) from the
 * kernel's enqueue to its completion; on a CPU device shared with other work this is a
 * steadier cost measure than the device's wall-clock time. */
int gjm_eval_run_cpu(gj_cl *cl, cl_program prog, int is_double, const char *kernel, const double *in,
                     const double *l, double *out, size_t n, double *ms, double *cpu_ms, char *err,
                     size_t errlen);

/* The same for any kernel with `lanes` cases per work-item (1 for the one-case kernels; the
 * width the program was built with for the *_lanes kernels). */
int gjm_eval_run_lanes(gj_cl *cl, cl_program prog, int is_double, const char *kernel, int lanes,
                       const double *in, const double *l, double *out, size_t n, double *ms, double *cpu_ms,
                       char *err, size_t errlen);

#endif
