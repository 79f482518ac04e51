/* Lanes: one formula evaluated on GJ_LANES independent inputs per work-item, with the
 * OpenCL vector types (`lreal` = floatN, or doubleN with -DGJ_DOUBLE=1; N = GJ_LANES, 8 or
 * 16, default 16) standing for N scalar `real`s side by side. Data-dependent choices are
 * made per lane with l_sel (OpenCL select); a side of a choice that no lane needs can be
 * skipped with a lane-uniform any() test. Used by kernels/optics/gjm_lanes.h (closed-form
 * GJM) and gjm_pade_lanes.h (its scaling-and-squaring peer); docs/gjm.md section 8.
 *
 * This file: the lane types (lreal, the lane integers and masks lint), and the inline
 * elementary functions of elementary.h on lanes, each the same operations as its scalar
 * counterpart (same constants, polynomials, contraction context), so that every lane gives
 * the scalar result; the subnormal fallbacks of ilogb / 2^n become per-lane selects, the
 * builtin fallback of cos/sin beyond 2^20 (2^30) rad is left out (see l_cos_sin).
 * OpenCL C only (the host has no vector types with these operators). */
#ifndef GJ_MATH_REAL_LANES_H
#define GJ_MATH_REAL_LANES_H

#include "math/elementary.h"

#ifndef __OPENCL_VERSION__
#error "real_lanes.h needs OpenCL C vector types"
#endif

#ifndef GJ_LANES
#define GJ_LANES 16
#endif
#if GJ_LANES != 2 && GJ_LANES != 4 && GJ_LANES != 8 && GJ_LANES != 16 && GJ_LANES != 32
#error "GJ_LANES must be 2, 4, 8, 16 (an OpenCL vector width) or 32 (two 16-lane halves)"
#endif

/* Lane functions are always inlined: PoCL's inliner left the larger ones (cos/sin, the
 * divided differences, the whole exponential) as calls, whose struct-of-vector arguments
 * go through the stack. */
#define GJL_INLINE static inline __attribute__((always_inline))

#define GJL_PASTE_(a, b) a##b
#define GJL_PASTE(a, b) GJL_PASTE_(a, b)

#if GJ_LANES == 32
/* 32 lanes: clang extended vectors of 32 components (OpenCL C has none, but PoCL's clang
 * accepts them), which the code generator splits into two 16-lane halves, operation by
 * operation. The halves are two independent dependency chains interleaved instruction by
 * instruction: the closed form's long scalar chains (Cardano, Newton, the roots' square
 * root, the divided differences) are latency-bound on 16 lanes (docs/gjm.md section 8),
 * and the second half fills the gaps. OpenCL's builtins stop at 16 components: the l_*
 * wrappers below apply them to the two halves. */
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
#define GJL_CAT(a, b)                                                                                         \
    __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, \
                            21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31)
GJL_INLINE lreal l_fma(lreal a, lreal b, lreal c) { return GJL_CAT(fma(a.lo, b.lo, c.lo), fma(a.hi, b.hi, c.hi)); }
GJL_INLINE lreal l_sqrt(lreal a) { return GJL_CAT(sqrt(a.lo), sqrt(a.hi)); }
GJL_INLINE lreal l_fabs(lreal a) { return GJL_CAT(fabs(a.lo), fabs(a.hi)); }
GJL_INLINE lreal l_rint(lreal a) { return GJL_CAT(rint(a.lo), rint(a.hi)); }
GJL_INLINE lreal l_fmin(lreal a, lreal b) { return GJL_CAT(fmin(a.lo, b.lo), fmin(a.hi, b.hi)); }
GJL_INLINE lreal l_fmax(lreal a, lreal b) { return GJL_CAT(fmax(a.lo, b.lo), fmax(a.hi, b.hi)); }
GJL_INLINE lreal l_copysign(lreal a, lreal b) { return GJL_CAT(copysign(a.lo, b.lo), copysign(a.hi, b.hi)); }
/* masks are -1 / 0 (comparisons): any lane set */
GJL_INLINE int l_any(lint m) { return any(m.lo) | any(m.hi); }
/* m ? t : f per lane (OpenCL's vector ?: selects by the mask's sign bit, as select) */
GJL_INLINE lreal l_select(lreal f, lreal t, lint m) { return GJL_CAT(select(f.lo, t.lo, m.lo), select(f.hi, t.hi, m.hi)); }
GJL_INLINE lint l_selecti(lint f, lint t, lint m) { return GJL_CAT(select(f.lo, t.lo, m.lo), select(f.hi, t.hi, m.hi)); }
#define l_to_int(x) __builtin_convertvector((x), lint)
#define l_bits(x) __builtin_astype((x), lbits)
#define l_bits_int(x) __builtin_astype((x), lint)
#define l_int_bits(x) __builtin_astype((x), lbits)
#define l_from_bits(x) __builtin_astype((x), lreal)
/* vloadN / vstoreN: two halves */
#define l_load(i, p) GJL_CAT(GJL_PASTE(vload, 16)(2 * (i), (p)), GJL_PASTE(vload, 16)(2 * (i) + 1, (p)))
#define l_store(v, i, p)                                                                                      \
    do {                                                                                                      \
        lreal l_store_v_ = (v);                                                                               \
        vstore16(l_store_v_.lo, 2 * (i), (p));                                                                \
        vstore16(l_store_v_.hi, 2 * (i) + 1, (p));                                                            \
    } while (0)
#else
#if GJ_DOUBLE
typedef GJL_PASTE(double, GJ_LANES) lreal;
typedef GJL_PASTE(long, GJ_LANES) lint;   /* lane integers and masks (comparisons give -1 / 0) */
typedef GJL_PASTE(ulong, GJ_LANES) lbits; /* bit patterns */
#define l_to_int GJL_PASTE(convert_long, GJ_LANES)
#define l_bits GJL_PASTE(as_ulong, GJ_LANES)
#define l_bits_int GJL_PASTE(as_long, GJ_LANES)
#define l_int_bits GJL_PASTE(as_ulong, GJ_LANES)
#define l_from_bits GJL_PASTE(as_double, GJ_LANES)
#else
typedef GJL_PASTE(float, GJ_LANES) lreal;
typedef GJL_PASTE(int, GJ_LANES) lint;
typedef GJL_PASTE(uint, GJ_LANES) lbits;
#define l_to_int GJL_PASTE(convert_int, GJ_LANES)
#define l_bits GJL_PASTE(as_uint, GJ_LANES)
#define l_bits_int GJL_PASTE(as_int, GJ_LANES)
#define l_int_bits GJL_PASTE(as_uint, GJ_LANES)
#define l_from_bits GJL_PASTE(as_float, GJ_LANES)
#endif
#define l_load GJL_PASTE(vload, GJ_LANES)
#define l_store GJL_PASTE(vstore, GJ_LANES)
/* the builtins, per lane (the 32-lane build splits them in halves) */
#define l_fma fma
#define l_sqrt sqrt
#define l_fabs fabs
#define l_rint rint
#define l_fmin fmin
#define l_fmax fmax
#define l_copysign copysign
#define l_any any
#define l_select select
#define l_selecti select
#endif

typedef lint lmask;

/* the smallest normal real */
#if GJ_DOUBLE
#define GJL_REAL_MIN R(2.2250738585072014e-308)
#else
#define GJL_REAL_MIN R(1.1754943508222875e-38)
#endif

typedef struct {
    lreal x, y;
} lreal2;

/* m ? t : f, per lane */
GJL_INLINE lreal l_sel(lmask m, lreal t, lreal f) { return l_select(f, t, m); }
GJL_INLINE lint l_seli(lmask m, lint t, lint f) { return l_selecti(f, t, m); }
/* a real broadcast to every lane */
GJL_INLINE lreal l_bc(real x) { return (lreal)(x); }

/* gj_cos_sin on lanes, for |theta| < GJ_EXPI_FAST_LIMIT (2^20 float, 2^30 double): the
 * scalar function's fallback to the builtins beyond that range is left out (a vector call
 * that clobbers every register, in each inlined copy); the GJM passes reduced phases
 * (|theta| <= ~pi) and atan2/3 only. Lanes outside the range (unselected lanes of a
 * branch; NaN) give NaN or garbage, never an error. */
GJL_INLINE lreal2 l_cos_sin(lreal th)
{
    lreal k = l_rint(th * GJ_2_OVER_PI);
    lreal r = l_fma(-k, l_bc(GJ_PIO2_1), th);
    r = l_fma(-k, l_bc(GJ_PIO2_2), r);
    r = l_fma(-k, l_bc(GJ_PIO2_3), r);
    lreal r2 = r * r;
    GJ_SIN_COS_POLY(lreal, r2, s, c);
    lreal sn = r - r * r2 * s;
    lreal cs = R(1.0) + r2 * c;
    lint q = l_to_int(k) & 3;
    lmask odd = (q & 1) != 0;
    lreal sq = l_sel(odd, cs, sn), cq = l_sel(odd, sn, cs);
    lreal2 v;
    v.x = l_sel((q == 1) | (q == 2), -cq, cq);
    v.y = l_sel((q & 2) != 0, -sq, sq);
    return v;
}

/* gj_atan2 on lanes */
GJL_INLINE lreal l_atan2(lreal y, lreal x)
{
    lreal ax = l_fabs(x), ay = l_fabs(y);
    lreal mx = l_fmax(ax, ay), mn = l_fmin(ax, ay);
    /* one division: t = mn/mx, or (t - 1)/(t + 1) = (mn - mx)/(mn + mx) above tan(pi/8)
     * (the test on mn > tan(pi/8) mx, not on the quotient) */
    lmask big = mn > R(0.41421356237309503) * mx;
    lreal num = l_sel(big, mn - mx, mn), den = l_sel(big, mn + mx, mx);
    lreal t = l_sel(mx > R(0.0), num / den, l_bc(R(0.0)));
    lreal t2 = t * t;
    GJ_ATAN_POLY(lreal, t2, p);
    lreal a = l_sel(big, l_bc(R(0.78539816339744831)), l_bc(R(0.0))) + t * p;
    a = l_sel(ay > ax, R(1.5707963267948966) - a, a);
    a = l_sel(x < R(0.0), R(3.1415926535897932) - a, a);
    return l_sel(y < R(0.0), -a, a);
}

/* gj_cbrt on lanes (x >= 0) */
GJL_INLINE lreal l_cbrt(lreal x)
{
#if GJ_DOUBLE
    lmask tiny = x < R(1e-280);
    lreal xs = l_sel(tiny, x * R(6.277101735386681e57), x); /* 2^192 */
    lbits b = l_bits(xs);
    lreal y = l_from_bits((((b >> 32) / 3ul + 715094163ul) << 32));
    GJ_UNROLL
    for (int k = 0; k < 4; ++k)
        y = y - (y * y * y - xs) / (R(3.0) * y * y);
    y = l_sel(tiny, y * R(5.421010862427522e-20), y); /* 2^-64 */
#else
    lmask tiny = x < R(1e-30);
    lreal xs = l_sel(tiny, x * R(79228162514264337593543950336.0), x); /* 2^96 */
    lreal y = l_from_bits(l_bits(xs) / 3u + 709921077u);
    GJ_UNROLL
    for (int k = 0; k < 3; ++k)
        y = y - (y * y * y - xs) / (R(3.0) * y * y);
    y = l_sel(tiny, y * R(2.3283064365386963e-10), y); /* 2^-32 */
#endif
    return l_sel(x > R(0.0), y, l_bc(R(0.0)));
}

/* gj_ilogb on lanes, for finite x > 0 (subnormal lanes: exponent of x * 2^64, resp.
 * 2^128 in double, less 64 resp. 128) */
GJL_INLINE lint l_ilogb(lreal x)
{
#if GJ_DOUBLE
    lint e = l_bits_int((l_bits(x) >> 52) & 0x7fful);
    lint es = l_bits_int((l_bits(x * R(3.402823669209385e38)) >> 52) & 0x7fful) - 1023 - 128;
    return l_seli(e == 0, es, e - 1023);
#else
    lint e = l_bits_int((l_bits(x) >> 23) & 0xffu);
    lint es = l_bits_int((l_bits(x * R(18446744073709551616.0)) >> 23) & 0xffu) - 127 - 64;
    return l_seli(e == 0, es, e - 127);
#endif
}

/* gj_pow2 on lanes, for n >= -149 (float) / -1074 (double): subnormal results as the exact
 * product 2^(n + 64) * 2^-64 */
GJL_INLINE lreal l_pow2(lint n)
{
#if GJ_DOUBLE
    lreal normal = l_from_bits(l_int_bits(n + 1023) << 52);
    lreal sub = l_from_bits(l_int_bits(n + 1023 + 128) << 52) * R(2.938735877055719e-39); /* 2^-128 */
    return l_sel(n < -1022, sub, normal);
#else
    lreal normal = l_from_bits(l_int_bits(n + 127) << 23);
    lreal sub = l_from_bits(l_int_bits(n + 127 + 64) << 23) * R(5.421010862427522e-20); /* 2^-64 */
    return l_sel(n < -126, sub, normal);
#endif
}

/* gj_exp on lanes */
GJL_INLINE lreal l_exp(lreal x)
{
#if GJ_DOUBLE
    lreal xc = l_fmin(l_fmax(x, l_bc(R(-745.2))), l_bc(R(709.8)));
    lreal k = l_rint(xc * R(1.4426950408889634));
    lreal r = l_fma(-k, l_bc(R(0.6931471805599453)), xc);
    r = l_fma(-k, l_bc(R(2.3190468138462996e-17)), r);
#else
    lreal xc = l_fmin(l_fmax(x, l_bc(R(-104.0))), l_bc(R(89.0)));
    lreal k = l_rint(xc * R(1.4426950408889634));
    lreal r = l_fma(-k, l_bc(R(0.6931471824645996)), xc);
    r = l_fma(-k, l_bc(R(-1.904654299957768e-09)), r);
#endif
    GJ_EXP_POLY(lreal, r, p);
    lint ki = l_to_int(k), k1 = ki / 2;
    lreal y = p * l_pow2(k1) * l_pow2(ki - k1);
#if GJ_DOUBLE
    y = l_sel(x > R(709.8), y * R(2.0), y);
    return l_sel(x < R(-745.2), l_bc(R(0.0)), l_sel(x != x, x, y));
#else
    y = l_sel(x > R(89.0), y * R(2.0), y);
    return l_sel(x < R(-104.0), l_bc(R(0.0)), l_sel(x != x, x, y));
#endif
}

#endif
