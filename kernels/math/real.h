/* The one floating-point type of the kernel math, and the lanes it is evaluated on.
 *
 * `real` is float by default and double when the program is built with -DGJ_DOUBLE=1
 * (only on devices with fp64). The float build contains no double at all: every literal
 * goes through R(x).
 *
 * Lanes (GJ_LANES, a build option of the whole program, default 1): the math headers
 * (complex.h, cvec3.h, cmat3.h, ff.h, elementary.h, optics/gjm*.h) are written once, over
 * `lreal`, and evaluate every formula on GJ_LANES independent inputs side by side:
 *  - GJ_LANES = 1 (the renderer, the scalar tool kernels, the host): lreal is real, a mask
 *    is an int (1 / 0), l_sel(m, t, f) is m ? t : f and l_any(m) is m, so a lane-uniform
 *    skip (`if (l_any(m))`) is an ordinary branch;
 *  - GJ_LANES = 2, 4, 8, 16 (tests/kernels/gjm_eval.cl's lane kernels, bench_gjm): lreal
 *    is floatN / doubleN, masks are the comparisons' intN / longN (-1 / 0), l_sel is OpenCL's
 *    select; 32: clang extended vectors of 32 components, which the code generator splits
 *    into two 16-lane halves (the builtins, which stop at 16 components, are applied to the
 *    halves by the l_* wrappers below).
 * Masks are combined with & | and negated with ! (on OpenCL vectors ! gives -1 / 0 as the
 * comparisons do; never ~, which is truthy on a scalar 1); a data-dependent choice is a
 * select per lane, or a branch on l_any() where a side is costly and often needed by no
 * lane. Scalar literals and `real`s passed where an lreal is expected are broadcast to
 * every lane (OpenCL's implicit scalar-to-vector conversion), so R(0.5) serves both widths.
 * docs/gjm.md sections 1 and 8.
 *
 * The headers also compile as plain C11 on the host (tests, tools), at width 1: there the
 * OpenCL vector types are small structs and the math builtins come from <tgmath.h>, so
 * only component access (.x .y .z .w) is used on vectors throughout the math headers. */
#ifndef GJ_MATH_REAL_H
#define GJ_MATH_REAL_H

#include "compat.h"   /* GJ_INLINE (forced on lanes), GJ_NO_CONTRACT */

#ifndef GJ_DOUBLE
#define GJ_DOUBLE 0
#endif

#ifndef GJ_LANES
#define GJ_LANES 1
#endif
#if GJ_LANES != 1 && GJ_LANES != 2 && GJ_LANES != 4 && GJ_LANES != 8 && GJ_LANES != 16 && GJ_LANES != 32
#error "GJ_LANES must be 1, 2, 4, 8, 16 (an OpenCL vector width) or 32 (two 16-lane halves)"
#endif
#if GJ_LANES > 1 && !defined(__OPENCL_VERSION__)
#error "GJ_LANES > 1 needs OpenCL C vector types"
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
#else /* host C */
#include <tgmath.h>
#include <string.h>
#if GJ_DOUBLE
typedef double real;
#else
typedef float real;
#endif
typedef struct { real x, y; } real2;
typedef struct { real x, y, z; } real3;
typedef struct { real x, y, z, w; } real4;
#endif

/* Literal of type real: R(0.5) is 0.5f in the float build, 0.5 in the double build. */
#if GJ_DOUBLE
#define R(x) (x)
/* Unit roundoff of real (2^-53), the largest and the smallest normal real. */
#define GJ_EPS R(1.1102230246251565e-16)
#define GJ_REAL_MAX R(1.7976931348623157e308)
#define GJ_REAL_MIN R(2.2250738585072014e-308)
#else
#define R(x) (x##f)
#define GJ_EPS R(5.9604644775390625e-08)
#define GJ_REAL_MAX R(3.40282346638528859812e38)
#define GJ_REAL_MIN R(1.1754943508222875e-38)
#endif

GJ_INLINE real2 make_real2(real x, real y) { real2 v; v.x = x; v.y = y; return v; }
GJ_INLINE real3 make_real3(real x, real y, real z) { real3 v; v.x = x; v.y = y; v.z = z; return v; }
GJ_INLINE real4 make_real4(real x, real y, real z, real w) { real4 v; v.x = x; v.y = y; v.z = z; v.w = w; return v; }

/* ---- lanes: lreal, lane integers lint, masks lmask, bit patterns lbits ---- */

#if GJ_LANES == 1
typedef real lreal;
typedef int lint;
typedef int lmask;
typedef real2 lreal2;
#ifdef __OPENCL_VERSION__
#if GJ_DOUBLE
typedef ulong lbits;
#define l_bits as_ulong
#define l_from_bits as_double
#else
typedef uint lbits;
#define l_bits as_uint
#define l_from_bits as_float
#endif
#else /* host: the bit patterns through memcpy */
#if GJ_DOUBLE
typedef unsigned long long lbits;
#else
typedef unsigned int lbits;
#endif
GJ_INLINE lbits l_bits(real x) { lbits b; memcpy(&b, &x, sizeof b); return b; }
GJ_INLINE real l_from_bits(lbits b) { real x; memcpy(&x, &b, sizeof x); return x; }
#endif
#define l_to_int(x) ((lint)(x))
#define l_bits_int(x) ((lint)(x))
#define l_int_bits(x) ((lbits)(x))
/* masks are 1 / 0: any lane set */
#define l_any(m) (m)
/* m ? t : f: the C ternary, for a real and for any whole value (the selects of complex,
 * float-float and matrix values, cx_sel, ff_sel, ffc_sel, cm3_sel, are this at width 1).
 * A macro: only the chosen side is evaluated, as where the scalar code branched. As
 * functions (arguments evaluated ahead of the choice, structs selected part by part) they
 * cost the scalar closed form 8% in float (a float2 complex number taken apart and put
 * together at every select) and 8% in double (the SLP vectorizer then paired gj_cos_sin's
 * two polynomials into double2 operations with shuffles around them). The arguments are
 * pure expressions. */
#define l_sel(m, t, f) ((m) ? (t) : (f))
#define l_seli(m, t, f) ((m) ? (t) : (f))
#else /* GJ_LANES > 1 */
#define GJ_PASTE_(a, b) a##b
#define GJ_PASTE(a, b) GJ_PASTE_(a, b)
#if GJ_LANES == 32
#if GJ_DOUBLE
typedef double lreal __attribute__((ext_vector_type(32)));
typedef long lint __attribute__((ext_vector_type(32)));
typedef ulong lbits __attribute__((ext_vector_type(32)));
typedef double16 lhalf;
#else
typedef float lreal __attribute__((ext_vector_type(32)));
typedef int lint __attribute__((ext_vector_type(32)));
typedef uint lbits __attribute__((ext_vector_type(32)));
typedef float16 lhalf;
#endif
#define GJ_CAT16(a, b)                                                                                        \
    __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, \
                            21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31)
GJ_INLINE lreal l_fma(lreal a, lreal b, lreal c) { return GJ_CAT16(fma(a.lo, b.lo, c.lo), fma(a.hi, b.hi, c.hi)); }
GJ_INLINE lreal l_sqrt(lreal a) { return GJ_CAT16(sqrt(a.lo), sqrt(a.hi)); }
GJ_INLINE lreal l_fabs(lreal a) { return GJ_CAT16(fabs(a.lo), fabs(a.hi)); }
GJ_INLINE lreal l_rint(lreal a) { return GJ_CAT16(rint(a.lo), rint(a.hi)); }
GJ_INLINE lreal l_fmin(lreal a, lreal b) { return GJ_CAT16(fmin(a.lo, b.lo), fmin(a.hi, b.hi)); }
GJ_INLINE lreal l_fmax(lreal a, lreal b) { return GJ_CAT16(fmax(a.lo, b.lo), fmax(a.hi, b.hi)); }
GJ_INLINE lreal l_copysign(lreal a, lreal b) { return GJ_CAT16(copysign(a.lo, b.lo), copysign(a.hi, b.hi)); }
GJ_INLINE int l_any(lint m) { return any(m.lo) | any(m.hi); }
/* OpenCL's vector select goes by the mask's sign bit */
GJ_INLINE lreal l_sel(lint m, lreal t, lreal f) { return GJ_CAT16(select(f.lo, t.lo, m.lo), select(f.hi, t.hi, m.hi)); }
GJ_INLINE lint l_seli(lint m, lint t, lint f) { return GJ_CAT16(select(f.lo, t.lo, m.lo), select(f.hi, t.hi, m.hi)); }
#define l_to_int(x) __builtin_convertvector((x), lint)
#define l_bits(x) __builtin_astype((x), lbits)
#define l_bits_int(x) __builtin_astype((x), lint)
#define l_int_bits(x) __builtin_astype((x), lbits)
#define l_from_bits(x) __builtin_astype((x), lreal)
/* vloadN / vstoreN of 32: two halves */
#define l_load(i, p) GJ_CAT16(vload16(2 * (i), (p)), vload16(2 * (i) + 1, (p)))
#define l_store(v, i, p)                                                                                      \
    do {                                                                                                      \
        lreal l_store_v_ = (v);                                                                               \
        vstore16(l_store_v_.lo, 2 * (i), (p));                                                                \
        vstore16(l_store_v_.hi, 2 * (i) + 1, (p));                                                            \
    } while (0)
#else
#if GJ_DOUBLE
typedef GJ_PASTE(double, GJ_LANES) lreal;
typedef GJ_PASTE(long, GJ_LANES) lint;   /* lane integers and masks (comparisons give -1 / 0) */
typedef GJ_PASTE(ulong, GJ_LANES) lbits; /* bit patterns */
#define l_to_int GJ_PASTE(convert_long, GJ_LANES)
#define l_bits GJ_PASTE(as_ulong, GJ_LANES)
#define l_bits_int GJ_PASTE(as_long, GJ_LANES)
#define l_int_bits GJ_PASTE(as_ulong, GJ_LANES)
#define l_from_bits GJ_PASTE(as_double, GJ_LANES)
#else
typedef GJ_PASTE(float, GJ_LANES) lreal;
typedef GJ_PASTE(int, GJ_LANES) lint;
typedef GJ_PASTE(uint, GJ_LANES) lbits;
#define l_to_int GJ_PASTE(convert_int, GJ_LANES)
#define l_bits GJ_PASTE(as_uint, GJ_LANES)
#define l_bits_int GJ_PASTE(as_int, GJ_LANES)
#define l_int_bits GJ_PASTE(as_uint, GJ_LANES)
#define l_from_bits GJ_PASTE(as_float, GJ_LANES)
#endif
#define l_load GJ_PASTE(vload, GJ_LANES)
#define l_store GJ_PASTE(vstore, GJ_LANES)
#define l_any any
GJ_INLINE lreal l_sel(lint m, lreal t, lreal f) { return select(f, t, m); }
GJ_INLINE lint l_seli(lint m, lint t, lint f) { return select(f, t, m); }
#endif
typedef lint lmask;
typedef struct {
    lreal x, y;
} lreal2;
#endif /* GJ_LANES */

/* every lane set (at width 1: m) */
#define l_all(m) (!l_any(!(m)))

#if GJ_LANES != 32 /* the builtins, per lane (32: the wrappers above, on the halves) */
#define l_fma fma
#define l_sqrt sqrt
#define l_fabs fabs
#define l_rint rint
#define l_fmin fmin
#define l_fmax fmax
#define l_copysign copysign
#endif

GJ_INLINE lreal2 make_lreal2(lreal x, lreal y) { lreal2 v; v.x = x; v.y = y; return v; }

#endif
