/* The one floating-point type of the kernel math: `real` is float by default and double
 * when the program is built with -DGJ_DOUBLE=1 (only on devices with fp64). The float
 * build contains no double at all: every literal goes through R(x).
 *
 * The headers also compile as plain C11 on the host (tests, tools): there the OpenCL
 * vector types are small structs and the math builtins come from <tgmath.h>, so only
 * component access (.x .y .z .w) is used on vectors throughout the math headers. */
#ifndef GJ_MATH_REAL_H
#define GJ_MATH_REAL_H

#ifndef GJ_DOUBLE
#define GJ_DOUBLE 0
#endif

/* GJ_NO_CONTRACT, written as the first thing in a function body, turns floating-point
 * contraction (a*b + c fused into one fma) off until the end of that body: float-float
 * arithmetic (ff.h) needs each product and sum rounded on its own. The pragma may stand
 * at the start of a compound statement and then holds to its end (C99 7.12.2, OpenCL
 * 1.2 s. 6.10), so everything else (3x3 products, the renderer) keeps OpenCL's default,
 * FP_CONTRACT ON. GCC on the host: -std=c11 already means -ffp-contract=off. */
#ifdef __OPENCL_VERSION__
#define GJ_NO_CONTRACT _Pragma("OPENCL FP_CONTRACT OFF")
#elif defined(__clang__)
#define GJ_NO_CONTRACT _Pragma("STDC FP_CONTRACT OFF")
#else
#define GJ_NO_CONTRACT
#endif

/* GJ_UNROLL before a loop with a constant trip count asks for full unrolling: PoCL
 * otherwise keeps short loops over the 9 entries of a 3x3 matrix as loops, with their
 * operands in memory (measured: a 3x3 product chain ran 2.3-3x faster unrolled). */
#if defined(__OPENCL_VERSION__) || defined(__clang__)
#define GJ_UNROLL _Pragma("unroll")
#else
#define GJ_UNROLL _Pragma("GCC unroll 32")
#endif

#ifdef __OPENCL_VERSION__
#if GJ_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real;
typedef double2 real2;
typedef double3 real3;
typedef double4 real4;
#else
typedef float real;
typedef float2 real2;
typedef float3 real3;
typedef float4 real4;
/* Guard: any use of the double type in a float build after this header fails to compile. */
#define double gj_the_float_build_must_not_use_double
#endif
#define GJ_INLINE static inline
#else /* host C */
#include <tgmath.h>
#if GJ_DOUBLE
typedef double real;
#else
typedef float real;
#endif
typedef struct { real x, y; } real2;
typedef struct { real x, y, z; } real3;
typedef struct { real x, y, z, w; } real4;
#define GJ_INLINE static inline
#endif

/* Literal of type real: R(0.5) is 0.5f in the float build, 0.5 in the double build. */
#if GJ_DOUBLE
#define R(x) (x)
/* Unit roundoff of real (2^-53). */
#define GJ_EPS R(1.1102230246251565e-16)
#define GJ_REAL_MAX R(1.7976931348623157e308)
#else
#define R(x) (x##f)
#define GJ_EPS R(5.9604644775390625e-08)
#define GJ_REAL_MAX R(3.40282346638528859812e38)
#endif

GJ_INLINE real2 make_real2(real x, real y)
{
    real2 v;
    v.x = x;
    v.y = y;
    return v;
}

GJ_INLINE real3 make_real3(real x, real y, real z)
{
    real3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

GJ_INLINE real4 make_real4(real x, real y, real z, real w)
{
    real4 v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.w = w;
    return v;
}

#endif
