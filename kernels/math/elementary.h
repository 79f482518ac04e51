/* Inline elementary functions for the GJM's scalar part: (cos, sin), atan2, cbrt, exp,
 * ilogb and 2^n written out in `real` arithmetic, without calls (the builtins only as
 * fallbacks for arguments outside the inline ranges). PoCL's builtins for these call
 * non-inlined routines (argument reduction, SLEEF kernels), which cost as much as the
 * arithmetic around them. Accuracy is stated at each function (a few ulp; the callers
 * need no more) and checked against libm by test_cl_gjm (test_elementary). */
#ifndef GJ_MATH_ELEMENTARY_H
#define GJ_MATH_ELEMENTARY_H

#include "math/real.h"
#ifndef __OPENCL_VERSION__
#include <string.h>
#endif

/* (cos theta, sin theta), inline for |theta| < 2^20 (float)
 * resp. 2^30 (double): theta = k pi/2 + r with k = rint(2 theta/pi) and r by Cody-Waite
 * with pi/2 in three parts and fma (each step exact but for one rounding of a number
 * <= pi/4, so |error of r| ~ 2 ulp(pi/4) for every such theta), then the Taylor series
 * of sin and cos on |r| <= pi/4 (float: through r^9 and r^10, first omitted terms
 * 1.8e-9 and 1.1e-10; double: through r^17 and r^18, < 1e-19) and the quadrant k mod 4.
 * Larger |theta| go to the builtins (their own Payne-Hanek reduction). PoCL's builtin
 * sin/cos call a non-inlined reduction routine, which also stops vectorization. */
#if GJ_DOUBLE
#define GJ_EXPI_FAST_LIMIT R(1073741824.0)
#define GJ_PIO2_1 R(1.5707963267948966)
#define GJ_PIO2_2 R(6.123233995736766e-17)
#define GJ_PIO2_3 R(-1.4973849048591698e-33)
#define GJ_2_OVER_PI R(0.6366197723675814)
#else
#define GJ_EXPI_FAST_LIMIT R(1048576.0)
#define GJ_PIO2_1 R(1.5707963705062866)
#define GJ_PIO2_2 R(-4.371138828673793e-08)
#define GJ_PIO2_3 R(-1.7151245100058819e-15)
#define GJ_2_OVER_PI R(0.6366197466850281)
#endif

/* The polynomial kernels of gj_cos_sin, gj_atan2 and gj_exp, for any real type T (real,
 * or the lane vectors of real_lanes.h, which use the same coefficients and operations):
 *  GJ_SIN_COS_POLY: with r2 = r^2 (|r| <= pi/4), declares T s, c with
 *    sin r = r - r^3 s and cos r = 1 + r^2 c (float: through r^9 and r^10; double: r^17, r^18);
 *  GJ_ATAN_POLY: with t2 = t^2 (|t| <= tan(pi/8)), declares T p with atan t = t p
 *    (float: through t^17; double: t^37);
 *  GJ_EXP_POLY: with |r| <= ln2/2, declares T p = e^r (float: through r^7; double: r^13). */
#if GJ_DOUBLE
#define GJ_SIN_COS_POLY(T, r2, s, c)                                                               \
    T s = (T)(R(1.0) / R(1307674368000.0)) + (r2) * (R(-1.0) / R(355687428096000.0));              \
    s = R(-1.0) / R(6227020800.0) + (r2) * s;                                                      \
    s = R(1.0) / R(39916800.0) + (r2) * s;                                                         \
    s = R(-1.0) / R(362880.0) + (r2) * s;                                                          \
    s = R(1.0) / R(5040.0) + (r2) * s;                                                             \
    s = R(-1.0) / R(120.0) + (r2) * s;                                                             \
    s = R(1.0) / R(6.0) + (r2) * s;                                                                \
    T c = (T)(R(1.0) / R(20922789888000.0)) + (r2) * (R(-1.0) / R(6402373705728000.0));            \
    c = R(-1.0) / R(87178291200.0) + (r2) * c;                                                     \
    c = R(1.0) / R(479001600.0) + (r2) * c;                                                        \
    c = R(-1.0) / R(3628800.0) + (r2) * c;                                                         \
    c = R(1.0) / R(40320.0) + (r2) * c;                                                            \
    c = R(-1.0) / R(720.0) + (r2) * c;                                                             \
    c = R(1.0) / R(24.0) + (r2) * c;                                                               \
    c = R(-0.5) + (r2) * c
#define GJ_ATAN_POLY(T, t2, p)                                                                     \
    T p = (T)(R(1.0) / R(37.0));                                                                   \
    GJ_UNROLL                                                                                      \
    for (int k_ = 17; k_ >= 0; --k_)                                                               \
        p = ((k_ & 1) ? R(-1.0) : R(1.0)) / (real)(2 * k_ + 1) + (t2) * p
#define GJ_EXP_POLY(T, r, p)                                                                       \
    T p = (T)(R(1.0) / R(6227020800.0));                                                           \
    p = R(1.0) / R(479001600.0) + (r) * p;                                                         \
    p = R(1.0) / R(39916800.0) + (r) * p;                                                          \
    p = R(1.0) / R(3628800.0) + (r) * p;                                                           \
    p = R(1.0) / R(362880.0) + (r) * p;                                                            \
    p = R(1.0) / R(40320.0) + (r) * p;                                                             \
    p = R(1.0) / R(5040.0) + (r) * p;                                                              \
    GJ_EXP_POLY_LOW(r, p)
#else
#define GJ_SIN_COS_POLY(T, r2, s, c)                                                               \
    T s = (T)(R(1.0) / R(120.0)) + (r2) * (R(-1.0) / R(5040.0) + (r2) * (R(1.0) / R(362880.0)));   \
    s = R(1.0) / R(6.0) - (r2) * s;                                                                \
    T c = (T)(R(1.0) / R(24.0)) + (r2) * (R(-1.0) / R(720.0) + (r2) * (R(1.0) / R(40320.0) +       \
                                                                       (r2) * (R(-1.0) / R(3628800.0)))); \
    c = R(-0.5) + (r2) * c
#define GJ_ATAN_POLY(T, t2, p)                                                                     \
    T p = (T)(R(1.0) / R(17.0));                                                                   \
    p = R(-1.0) / R(15.0) + (t2) * p;                                                              \
    p = R(1.0) / R(13.0) + (t2) * p;                                                               \
    p = R(-1.0) / R(11.0) + (t2) * p;                                                              \
    p = R(1.0) / R(9.0) + (t2) * p;                                                                \
    p = R(-1.0) / R(7.0) + (t2) * p;                                                               \
    p = R(1.0) / R(5.0) + (t2) * p;                                                                \
    p = R(-1.0) / R(3.0) + (t2) * p;                                                               \
    p = R(1.0) + (t2) * p
#define GJ_EXP_POLY(T, r, p)                                                                       \
    T p = (T)(R(1.0) / R(5040.0));                                                                 \
    GJ_EXP_POLY_LOW(r, p)
#endif
/* the terms through r^6 / 6!, common to both precisions */
#define GJ_EXP_POLY_LOW(r, p)                                                                      \
    p = R(1.0) / R(720.0) + (r) * p;                                                               \
    p = R(1.0) / R(120.0) + (r) * p;                                                               \
    p = R(1.0) / R(24.0) + (r) * p;                                                                \
    p = R(1.0) / R(6.0) + (r) * p;                                                                 \
    p = R(0.5) + (r) * p;                                                                          \
    p = R(1.0) + (r) * p;                                                                          \
    p = R(1.0) + (r) * p

GJ_INLINE real2 gj_cos_sin(real theta)
{
    if (!(fabs(theta) < GJ_EXPI_FAST_LIMIT))
        return make_real2(cos(theta), sin(theta));
    real k = rint(theta * GJ_2_OVER_PI);
    real r = fma(-k, GJ_PIO2_1, theta);
    r = fma(-k, GJ_PIO2_2, r);
    r = fma(-k, GJ_PIO2_3, r);
    real r2 = r * r;
    GJ_SIN_COS_POLY(real, r2, s, c);
    real sn = r - r * r2 * s;
    real cs = R(1.0) + r2 * c;
    int q = (int)k & 3;
    real sq = (q & 1) ? cs : sn, cq = (q & 1) ? sn : cs;
    return make_real2((q == 1 || q == 2) ? -cq : cq, (q & 2) ? -sq : sq);
}

/* atan2(y, x) in (-pi, pi]: t = min(|x|,|y|)/max(|x|,|y|) in [0, 1], reduced to
 * |t| <= tan(pi/8) by atan t = pi/4 + atan((t - 1)/(t + 1)), then the Taylor series
 * t - t^3/3 + ... (float: through t^17, omitted term < tan(pi/8)^19/19 = 2.8e-9;
 * double: through t^37, < 3.2e-17); octant by symmetries. atan2(0, 0) = 0. One
 * division, as l_atan2: (t - 1)/(t + 1) = (mn - mx)/(mn + mx), the test on
 * mn > tan(pi/8) mx instead of on the quotient. */
GJ_INLINE real gj_atan2(real y, real x)
{
    real ax = fabs(x), ay = fabs(y);
    real mx = fmax(ax, ay), mn = fmin(ax, ay);
    int big = mn > R(0.41421356237309503) * mx;
    real num = big ? mn - mx : mn, den = big ? mn + mx : mx;
    real t = mx > R(0.0) ? num / den : R(0.0);
    real t2 = t * t;
    GJ_ATAN_POLY(real, t2, p);
    real a = (big ? R(0.78539816339744831) : R(0.0)) + t * p;
    a = ay > ax ? R(1.5707963267948966) - a : a;
    a = x < R(0.0) ? R(3.1415926535897932) - a : a;
    return y < R(0.0) ? -a : a;
}

/* Real cube root of x >= 0: the exponent divided by 3 on the bit pattern (Kahan's
 * starting value, relative error < 4%), then Newton steps y <- y - (y^3 - x)/(3 y^2)
 * (error squared each time: 3 steps in float, 4 in double, to ~1 ulp). Tiny x (where
 * the bit trick would meet subnormals) are scaled by 2^96 (float) / 2^192 (double). */
GJ_INLINE real gj_cbrt(real x)
{
#if GJ_DOUBLE
    int tiny = x < R(1e-280);
    real xs = tiny ? x * R(6.277101735386681e57) : x; /* 2^192 */
#ifdef __OPENCL_VERSION__
    ulong b = as_ulong(xs);
    real y = as_double((((b >> 32) / 3 + 715094163ul) << 32));
#else
    unsigned long long b;
    memcpy(&b, &xs, sizeof b);
    b = ((b >> 32) / 3 + 715094163ull) << 32;
    real y;
    memcpy(&y, &b, sizeof y);
#endif
    GJ_UNROLL
    for (int k = 0; k < 4; ++k)
        y = y - (y * y * y - xs) / (R(3.0) * y * y);
    y = tiny ? y * R(5.421010862427522e-20) : y; /* 2^-64 */
#else
    int tiny = x < R(1e-30);
    real xs = tiny ? x * R(79228162514264337593543950336.0) : x; /* 2^96 */
#ifdef __OPENCL_VERSION__
    real y = as_float(as_uint(xs) / 3u + 709921077u);
#else
    unsigned int b;
    memcpy(&b, &xs, sizeof b);
    b = b / 3u + 709921077u;
    real y;
    memcpy(&y, &b, sizeof y);
#endif
    GJ_UNROLL
    for (int k = 0; k < 3; ++k)
        y = y - (y * y * y - xs) / (R(3.0) * y * y);
    y = tiny ? y * R(2.3283064365386963e-10) : y; /* 2^-32 */
#endif
    return x > R(0.0) ? y : R(0.0);
}

/* ilogb(x) for a finite x != 0 and 2^n, on the bit patterns (the builtins are calls in
 * PoCL); subnormal x and 2^n go to the builtins. */
GJ_INLINE int gj_ilogb(real x)
{
#if GJ_DOUBLE
#ifdef __OPENCL_VERSION__
    int e = (int)((as_ulong(x) >> 52) & 0x7ff);
#else
    unsigned long long b;
    memcpy(&b, &x, sizeof b);
    int e = (int)((b >> 52) & 0x7ff);
#endif
    return e == 0 ? ilogb(x) : e - 1023;
#else
#ifdef __OPENCL_VERSION__
    int e = (int)((as_uint(x) >> 23) & 0xff);
#else
    unsigned int b;
    memcpy(&b, &x, sizeof b);
    int e = (int)((b >> 23) & 0xff);
#endif
    return e == 0 ? ilogb(x) : e - 127;
#endif
}

GJ_INLINE real gj_pow2(int n)
{
#if GJ_DOUBLE
    if (n < -1022)
        return ldexp(R(1.0), n);
#ifdef __OPENCL_VERSION__
    return as_double((ulong)(n + 1023) << 52);
#else
    unsigned long long b = (unsigned long long)(n + 1023) << 52;
    real r;
    memcpy(&r, &b, sizeof r);
    return r;
#endif
#else
    if (n < -126)
        return ldexp(R(1.0), n);
#ifdef __OPENCL_VERSION__
    return as_float((uint)(n + 127) << 23);
#else
    unsigned int b = (unsigned int)(n + 127) << 23;
    real r;
    memcpy(&r, &b, sizeof r);
    return r;
#endif
#endif
}

/* e^x: x = k ln2 + r with k = rint(x / ln2), r by Cody-Waite (ln2 in two parts, fma),
 * |r| <= ln2/2, Taylor series of e^r (float: through r^7, omitted term < 5.5e-9; double:
 * through r^13, < 4.4e-18), times 2^k in two exact factors (no overflow of the factor
 * for k down to the subnormal range). x below the underflow threshold gives 0, above
 * the overflow threshold +inf, NaN gives NaN. */
GJ_INLINE real gj_exp(real x)
{
#if GJ_DOUBLE
    real xc = fmin(fmax(x, R(-745.2)), R(709.8));
    real k = rint(xc * R(1.4426950408889634));
    real r = fma(-k, R(0.6931471805599453), xc);
    r = fma(-k, R(2.3190468138462996e-17), r);
#else
    real xc = fmin(fmax(x, R(-104.0)), R(89.0));
    real k = rint(xc * R(1.4426950408889634));
    real r = fma(-k, R(0.6931471824645996), xc);
    r = fma(-k, R(-1.904654299957768e-09), r);
#endif
    GJ_EXP_POLY(real, r, p);
    int ki = (int)k, k1 = ki / 2;
    real y = p * gj_pow2(k1) * gj_pow2(ki - k1);
#if GJ_DOUBLE
    y = x > R(709.8) ? y * R(2.0) : y;
    return x < R(-745.2) ? R(0.0) : (x != x ? x : y);
#else
    y = x > R(89.0) ? y * R(2.0) : y;
    return x < R(-104.0) ? R(0.0) : (x != x ? x : y);
#endif
}

#endif
