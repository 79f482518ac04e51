/* Inline elementary functions for the GJM's scalar part: (cos, sin), atan2, cbrt, exp,
 * ilogb and 2^n written out in lane arithmetic (real.h: `lreal`, per-lane selects), without
 * calls. PoCL's builtins for these call non-inlined routines (argument reduction, SLEEF
 * kernels), which cost as much as the arithmetic around them. Accuracy is stated at each
 * function (a few ulp; the callers need no more) and checked against libm by test_cl_gjm
 * (test_elementary, width 1). */
#ifndef GJ_MATH_ELEMENTARY_H
#define GJ_MATH_ELEMENTARY_H

#include "math/real.h"

/* (cos theta, sin theta), inline for |theta| < 2^20 (float)
 * resp. 2^30 (double): theta = k pi/2 + r with k = rint(2 theta/pi) and r by Cody-Waite
 * with pi/2 in three parts and fma (each step exact but for one rounding of a number
 * <= pi/4, so |error of r| ~ 2 ulp(pi/4) for every such theta), then the Taylor series
 * of sin and cos on |r| <= pi/4 (float: through r^9 and r^10, first omitted terms
 * 1.8e-9 and 1.1e-10; double: through r^17 and r^18, < 1e-19) and the quadrant k mod 4.
 * Larger |theta| go to the builtins (their own Payne-Hanek reduction) at width 1 only:
 * on lanes the fallback (a vector call that clobbers every register, in each inlined copy)
 * is left out, and lanes outside the range (NaN, unselected lanes of a branch) give NaN or
 * garbage, never an error; the lane kernels pass only reduced phases (|theta| <= ~pi) and
 * atan2/3. PoCL's builtin sin/cos call a non-inlined reduction routine. */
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

/* The polynomial kernels of gj_cos_sin, gj_atan2 and gj_exp, on lreal T:
 *  GJ_SIN_COS_POLY: with r2 = r^2 (|r| <= pi/4), declares T s, c with
 *    sin r = r - r^3 s and cos r = 1 + r^2 c (float: through r^9 and r^10; double: r^17, r^18);
 *  GJ_ATAN_POLY: with t2 = t^2 (|t| <= tan(pi/8)), declares T p with atan t = t p
 *    (float: through t^17; double: t^37);
 *  GJ_EXP_POLY: with |r| <= ln2/2, declares T p = e^r (float: through r^7; double: r^13). */
#if GJ_DOUBLE
/* one Horner step of both: sin's coefficient 1/(2k+1)! and cos's 1/(2k+2)! side by side */
#define GJ_SIN_COS_STEP(r2, s, c, ks, kc) s = (ks) + (r2) * s, c = (kc) + (r2) * c
#define GJ_SIN_COS_POLY(T, r2, s, c)                                                               \
    T s = (T)(R(1.0) / R(1307674368000.0)) + (r2) * (R(-1.0) / R(355687428096000.0));              \
    T c = (T)(R(1.0) / R(20922789888000.0)) + (r2) * (R(-1.0) / R(6402373705728000.0));            \
    GJ_SIN_COS_STEP(r2, s, c, R(-1.0) / R(6227020800.0), R(-1.0) / R(87178291200.0));             \
    GJ_SIN_COS_STEP(r2, s, c, R(1.0) / R(39916800.0), R(1.0) / R(479001600.0));                    \
    GJ_SIN_COS_STEP(r2, s, c, R(-1.0) / R(362880.0), R(-1.0) / R(3628800.0));                      \
    GJ_SIN_COS_STEP(r2, s, c, R(1.0) / R(5040.0), R(1.0) / R(40320.0));                            \
    GJ_SIN_COS_STEP(r2, s, c, R(-1.0) / R(120.0), R(-1.0) / R(720.0));                             \
    GJ_SIN_COS_STEP(r2, s, c, R(1.0) / R(6.0), R(1.0) / R(24.0));                                  \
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

GJ_INLINE lreal2 gj_cos_sin(lreal theta)
{
#if GJ_LANES == 1
    if (!(fabs(theta) < GJ_EXPI_FAST_LIMIT))
        return make_real2(cos(theta), sin(theta));
#endif
    lreal k = l_rint(theta * GJ_2_OVER_PI);
    lreal r = l_fma(-k, GJ_PIO2_1, theta);
    r = l_fma(-k, GJ_PIO2_2, r);
    r = l_fma(-k, GJ_PIO2_3, r);
    lreal r2 = r * r;
    GJ_SIN_COS_POLY(lreal, r2, s, c);
    lreal sn = r - r * r2 * s;
    lreal cs = R(1.0) + r2 * c;
    lint q = l_to_int(k) & 3;
    lmask odd = (q & 1) != 0;
    lreal sq = l_sel(odd, cs, sn), cq = l_sel(odd, sn, cs);
    return make_lreal2(l_sel((q == 1) | (q == 2), -cq, cq), l_sel((q & 2) != 0, -sq, sq));
}

/* atan2(y, x) in (-pi, pi]: t = min(|x|,|y|)/max(|x|,|y|) in [0, 1], reduced to
 * |t| <= tan(pi/8) by atan t = pi/4 + atan((t - 1)/(t + 1)), then the Taylor series
 * t - t^3/3 + ... (float: through t^17, omitted term < tan(pi/8)^19/19 = 2.8e-9;
 * double: through t^37, < 3.2e-17); octant by symmetries. atan2(0, 0) = 0. One
 * division: (t - 1)/(t + 1) = (mn - mx)/(mn + mx), the test on mn > tan(pi/8) mx instead
 * of on the quotient. */
GJ_INLINE lreal gj_atan2(lreal y, lreal x)
{
    lreal ax = l_fabs(x), ay = l_fabs(y);
    lreal mx = l_fmax(ax, ay), mn = l_fmin(ax, ay);
    lmask big = mn > R(0.41421356237309503) * mx;
    lreal num = l_sel(big, mn - mx, mn), den = l_sel(big, mn + mx, mx);
    lreal t = l_sel(mx > R(0.0), num / den, R(0.0));
    lreal t2 = t * t;
    GJ_ATAN_POLY(lreal, t2, p);
    lreal a = l_sel(big, R(0.78539816339744831), R(0.0)) + t * p;
    a = l_sel(ay > ax, R(1.5707963267948966) - a, a);
    a = l_sel(x < R(0.0), R(3.1415926535897932) - a, a);
    return l_sel(y < R(0.0), -a, a);
}

/* Real cube root of x >= 0: the exponent divided by 3 on the bit pattern (Kahan's
 * starting value, relative error < 4%), then Newton steps y <- y - (y^3 - x)/(3 y^2)
 * (error squared each time: 3 steps in float, 4 in double, to ~1 ulp). Tiny x (where
 * the bit trick would meet subnormals) are scaled by 2^96 (float) / 2^192 (double). */
GJ_INLINE lreal gj_cbrt(lreal x)
{
#if GJ_DOUBLE
    lmask tiny = x < R(1e-280);
    lreal xs = l_sel(tiny, x * R(6.277101735386681e57), x); /* 2^192 */
    lreal y = l_from_bits((((l_bits(xs) >> 32) / 3ul + 715094163ul) << 32));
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
    return l_sel(x > R(0.0), y, R(0.0));
}

/* ilogb(x) for a finite x > 0 and 2^n, on the bit patterns (the builtins are calls in
 * PoCL): subnormal x as the exponent of x 2^64 (float) resp. x 2^128 (double), less 64
 * resp. 128; 2^n for n >= -149 (float) / -1074 (double), subnormal results as the exact
 * product 2^(n + 64) 2^-64 resp. 2^(n + 128) 2^-128. */
#if GJ_DOUBLE
#define GJ_EXP_BITS(b) ((b) >> 52 & 0x7fful)
#define GJ_BITS_OF_EXP(e) (l_int_bits(e) << 52)
#define GJ_EXP_BIAS 1023
#define GJ_SUB_SHIFT 128
#define GJ_SUB_UP R(3.402823669209385e38)    /* 2^128 */
#define GJ_SUB_DOWN R(2.938735877055719e-39) /* 2^-128 */
#else
#define GJ_EXP_BITS(b) ((b) >> 23 & 0xffu)
#define GJ_BITS_OF_EXP(e) (l_int_bits(e) << 23)
#define GJ_EXP_BIAS 127
#define GJ_SUB_SHIFT 64
#define GJ_SUB_UP R(18446744073709551616.0)  /* 2^64 */
#define GJ_SUB_DOWN R(5.421010862427522e-20) /* 2^-64 */
#endif

GJ_INLINE lint gj_ilogb(lreal x)
{
    lint e = l_bits_int(GJ_EXP_BITS(l_bits(x)));
    lint es = l_bits_int(GJ_EXP_BITS(l_bits(x * GJ_SUB_UP))) - (GJ_EXP_BIAS + GJ_SUB_SHIFT);
    return l_seli(e == 0, es, e - GJ_EXP_BIAS);
}

GJ_INLINE lreal gj_pow2(lint n)
{
    lreal normal = l_from_bits(GJ_BITS_OF_EXP(n + GJ_EXP_BIAS));
    lreal sub = l_from_bits(GJ_BITS_OF_EXP(n + (GJ_EXP_BIAS + GJ_SUB_SHIFT))) * GJ_SUB_DOWN;
    return l_sel(n < 1 - GJ_EXP_BIAS, sub, normal);
}

/* e^x: x = k ln2 + r with k = rint(x / ln2), r by Cody-Waite (ln2 in two parts, fma),
 * |r| <= ln2/2, Taylor series of e^r (float: through r^7, omitted term < 5.5e-9; double:
 * through r^13, < 4.4e-18), times 2^k in two exact factors (no overflow of the factor
 * for k down to the subnormal range). x below the underflow threshold gives 0, above
 * the overflow threshold +inf, NaN gives NaN. */
#if GJ_DOUBLE
#define GJ_EXP_LO R(-745.2)
#define GJ_EXP_HI R(709.8)
#define GJ_LN2_HI R(0.6931471805599453)
#define GJ_LN2_LO R(2.3190468138462996e-17)
#else
#define GJ_EXP_LO R(-104.0)
#define GJ_EXP_HI R(89.0)
#define GJ_LN2_HI R(0.6931471824645996)
#define GJ_LN2_LO R(-1.904654299957768e-09)
#endif

GJ_INLINE lreal gj_exp(lreal x)
{
    lreal xc = l_fmin(l_fmax(x, GJ_EXP_LO), GJ_EXP_HI);
    lreal k = l_rint(xc * R(1.4426950408889634));
    lreal r = l_fma(-k, GJ_LN2_HI, xc);
    r = l_fma(-k, GJ_LN2_LO, r);
    GJ_EXP_POLY(lreal, r, p);
    lint ki = l_to_int(k), k1 = ki / 2;
    lreal y = p * gj_pow2(k1) * gj_pow2(ki - k1);
    y = l_sel(x > GJ_EXP_HI, y * R(2.0), y);
    return l_sel(x < GJ_EXP_LO, R(0.0), l_sel(x != x, x, y));
}

#endif
