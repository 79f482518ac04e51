/* What every kernel header may rely on, in OpenCL C 1.2 and in host C11 alike (the
 * spectral, optics and math headers also compile on the host, so that the host and the
 * tests evaluate the very same formulas as the kernels):
 *  - GJ_INLINE: how kernel functions are declared (static inline; forced on lanes, below);
 *    GJ_FORCE_INLINE where a compiler's inliner was measured to leave a large function as a
 *    call (its struct arguments then go through the stack);
 *  - GJ_NO_CONTRACT: written as the first thing in a function body, turns floating-point
 *    contraction (a*b + c fused into one fma) off until the end of that body (C99 7.12.2,
 *    OpenCL 1.2 s. 6.10: the pragma at the start of a compound statement holds to its
 *    end). Only there: a file-scope pragma would hold for whatever a program includes
 *    after the header, so the rounding of unrelated code would depend on include order.
 *    Everything else keeps OpenCL's default, FP_CONTRACT ON (float-float arithmetic, ff.h,
 *    needs each product and sum rounded on its own). GCC on the host: -std=c11 already means
 *    -ffp-contract=off;
 *  - on the host: __global as nothing, and the float functions the headers use. */
#ifndef GJ_COMPAT_H
#define GJ_COMPAT_H

#ifdef GJ_NO_FORCE_INLINE
#define GJ_FORCE_INLINE static inline
#else
#define GJ_FORCE_INLINE static inline __attribute__((always_inline))
#endif
/* Programs built with lanes (-DGJ_LANES=N > 1, math/real.h) force every function inline:
 * PoCL's inliner left the larger lane functions (cos/sin, the divided differences, the whole
 * exponential) as calls whose struct-of-vector arguments went through the stack (forced: the
 * double lane kernels ~30% faster). So do programs built for GPUs (-DGJ_TARGET_GPU): NVPTX
 * left cm3_mul, the Fresnel interfaces, the BVH queries... as calls, whose arguments and
 * locals went through the stack frame (local memory; measured with make occupancy: gj_shade
 * 752 -> 72 bytes of stack on sm_90). At width 1 on CPUs the compiler decides (measured: no
 * gain from forcing it for the scalar kernels). */
#if (defined(GJ_LANES) && GJ_LANES > 1) || defined(GJ_TARGET_GPU)
#define GJ_INLINE GJ_FORCE_INLINE
#else
#define GJ_INLINE static inline
#endif

/* GJ_SCALAR_WORK_ITEMS, before a kernel's name: asks Intel's OpenCL CPU compiler not to
 * vectorize that kernel across work-items (its intel_vec_len_hint extension; other compilers
 * do not have the attribute, and the macro is empty there). For the test kernels that run
 * thousands of BSDF samples in a loop per work-item: Intel's work-item vectorizer (runtime
 * 2026.2) returned garbage sample directions in the vector lanes of those kernels, which
 * -cl-opt-disable, CL_CONFIG_USE_VECTORIZER=False and PoCL do not show, and which Oclgrind
 * finds no uninitialised or out-of-bounds access behind (docs/device.md). The render stages and
 * the trace kernel are declared so too: after the clearcoat, nested-media, sky and scattering
 * work the same vectorizer handed a called function the directions of the neighbouring lanes
 * (test_cl_nested's glass of water, test_cl_polarization's sheet scenes failed on Intel only;
 * CL_CONFIG_USE_VECTORIZER=False passes them). Correctness first: Intel's CPU runtime runs the
 * stages one work-item per lane. */
#if defined(__OPENCL_VERSION__) && defined(__has_attribute)
#if __has_attribute(intel_vec_len_hint)
#define GJ_SCALAR_WORK_ITEMS __attribute__((intel_vec_len_hint(1)))
#endif
#endif
#ifndef GJ_SCALAR_WORK_ITEMS
#define GJ_SCALAR_WORK_ITEMS
#endif

#ifdef __OPENCL_VERSION__
#define GJ_NO_CONTRACT _Pragma("OPENCL FP_CONTRACT OFF")
#define GJ_SQRTF(x) sqrt(x)
#define GJ_FLOORF(x) floor(x)
#define GJ_EXPF(x) exp(x)
#else
#if defined(__clang__)
#define GJ_NO_CONTRACT _Pragma("STDC FP_CONTRACT OFF")
#else
#define GJ_NO_CONTRACT
#endif
#include <math.h>
#define GJ_SQRTF(x) sqrtf(x)
#define GJ_FLOORF(x) floorf(x)
#define GJ_EXPF(x) expf(x)
#ifndef __global
#define __global
#endif
#endif

#endif
