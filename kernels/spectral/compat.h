/* Lets the kernels/spectral headers compile both as OpenCL C 1.2 and as host C11,
 * so the host (film reduction, tests) evaluates the very same formulas as the
 * kernels. Only scalar float code is written in these headers. */
#ifndef GJ_SPECTRAL_COMPAT_H
#define GJ_SPECTRAL_COMPAT_H

#ifdef __OPENCL_VERSION__
/* No a*b+c -> fma contraction: the host (x86-64 without -mfma) does not fuse
 * either, so host and device pdfs agree bit for bit. */
#pragma OPENCL FP_CONTRACT OFF
#define GJ_SPEC_FN static inline
#define GJ_SQRTF(x) sqrt(x)
#define GJ_FLOORF(x) floor(x)
#define GJ_EXPF(x) exp(x)
#else
#include <math.h>
#define GJ_SPEC_FN static inline
#define GJ_SQRTF(x) sqrtf(x)
#define GJ_FLOORF(x) floorf(x)
#define GJ_EXPF(x) expf(x)
#ifndef __global
#define __global
#endif
#endif

#endif
