/* Compensated "float-float" arithmetic: a value is the unevaluated sum hi + lo of two
 * reals with |lo| <= ulp(hi)/2, about twice the precision of `real` (2^-48 relative in
 * the float build, 2^-106 in the double build). Error-free transformations after
 * Dekker (1971) and Knuth (TwoSum), products with fma (Ogita, Rump, Oishi 2005);
 * algorithms as in Hida, Li, Bailey, "Library for double-double and quad-double
 * arithmetic" (2001). They need every operation rounded on its own: every function
 * here starts with GJ_NO_CONTRACT (real.h: FP_CONTRACT OFF for that body only), and the
 * build must not use -cl-fast-relaxed-math or -cl-unsafe-math-optimizations.
 *
 * Used for the scalar part of the GJM (characteristic polynomial, eigenvalues, the
 * phase l*Re(g)); 3x3 matrix work stays in `real`. */
#ifndef GJ_MATH_FF_H
#define GJ_MATH_FF_H

#include "math/complex.h"

typedef struct {
    real hi, lo;
} ffr;

typedef struct {
    ffr re, im;
} ffc;

#if GJ_DOUBLE
#define GJ_FF_TWO_PI_HI R(6.283185307179586)
#define GJ_FF_TWO_PI_LO R(2.4492935982947064e-16)
#define GJ_FF_INV_TWO_PI R(0.15915494309189535)
#define GJ_FF_SQRT3_2_HI R(0.8660254037844386)
#define GJ_FF_SQRT3_2_LO R(5.0175421109034514e-17)
#else
#define GJ_FF_TWO_PI_HI R(6.2831854820251465)
#define GJ_FF_TWO_PI_LO R(-1.748455531e-07)
#define GJ_FF_INV_TWO_PI R(0.15915493667125702)
#define GJ_FF_SQRT3_2_HI R(0.8660253882408142)
#define GJ_FF_SQRT3_2_LO R(1.554362505e-08)
#endif

GJ_INLINE ffr ff_make(real hi, real lo)
{
    GJ_NO_CONTRACT
    ffr r;
    r.hi = hi;
    r.lo = lo;
    return r;
}

GJ_INLINE ffr ff_from(real a) { GJ_NO_CONTRACT return ff_make(a, R(0.0)); }
GJ_INLINE real ff_to(ffr a) { GJ_NO_CONTRACT return a.hi + a.lo; }
GJ_INLINE ffr ff_neg(ffr a) { GJ_NO_CONTRACT return ff_make(-a.hi, -a.lo); }

/* s + e = a + b exactly, for |a| >= |b| (Dekker's Fast2Sum). */
GJ_INLINE ffr ff_quick_two_sum(real a, real b)
{
    GJ_NO_CONTRACT
    real s = a + b;
    return ff_make(s, b - (s - a));
}

/* s + e = a + b exactly (Knuth's TwoSum). */
GJ_INLINE ffr ff_two_sum(real a, real b)
{
    GJ_NO_CONTRACT
    real s = a + b;
    real bb = s - a;
    return ff_make(s, (a - (s - bb)) + (b - bb));
}

/* p + e = a*b exactly. */
GJ_INLINE ffr ff_two_prod(real a, real b)
{
    GJ_NO_CONTRACT
    real p = a * b;
    return ff_make(p, fma(a, b, -p));
}

/* Sum with error <= ~2 eps^2 (|a| + |b|) ("sloppy" addition of Hida-Li-Bailey): relative
 * to the magnitude of the terms, which is what the GJM's backward-error argument needs. */
GJ_INLINE ffr ff_add(ffr a, ffr b)
{
    GJ_NO_CONTRACT
    ffr s = ff_two_sum(a.hi, b.hi);
    s.lo += a.lo + b.lo;
    return ff_quick_two_sum(s.hi, s.lo);
}

GJ_INLINE ffr ff_sub(ffr a, ffr b) { GJ_NO_CONTRACT return ff_add(a, ff_neg(b)); }

GJ_INLINE ffr ff_add_r(ffr a, real b)
{
    GJ_NO_CONTRACT
    ffr s = ff_two_sum(a.hi, b);
    s.lo += a.lo;
    return ff_quick_two_sum(s.hi, s.lo);
}

GJ_INLINE ffr ff_mul(ffr a, ffr b)
{
    GJ_NO_CONTRACT
    ffr p = ff_two_prod(a.hi, b.hi);
    p.lo += a.hi * b.lo + a.lo * b.hi;
    return ff_quick_two_sum(p.hi, p.lo);
}

GJ_INLINE ffr ff_mul_r(ffr a, real b)
{
    GJ_NO_CONTRACT
    ffr p = ff_two_prod(a.hi, b);
    p.lo += a.lo * b;
    return ff_quick_two_sum(p.hi, p.lo);
}

/* Multiplication by a power of two is exact. */
GJ_INLINE ffr ff_ldexp(ffr a, real pow2) { GJ_NO_CONTRACT return ff_make(a.hi * pow2, a.lo * pow2); }

GJ_INLINE ffr ff_div(ffr a, ffr b)
{
    GJ_NO_CONTRACT
    real q1 = a.hi / b.hi;
    ffr r = ff_sub(a, ff_mul_r(b, q1));
    real q2 = r.hi / b.hi;
    r = ff_sub(r, ff_mul_r(b, q2));
    real q3 = r.hi / b.hi;
    ffr q = ff_quick_two_sum(q1, q2);
    return ff_add_r(q, q3);
}

GJ_INLINE ffr ff_div_r(ffr a, real b)
{
    GJ_NO_CONTRACT
    real q1 = a.hi / b;
    ffr r = ff_sub(a, ff_two_prod(q1, b));
    real q2 = (r.hi + r.lo) / b;
    return ff_quick_two_sum(q1, q2);
}

GJ_INLINE ffr ff_sqrt(ffr a)
{
    GJ_NO_CONTRACT
    if (a.hi <= R(0.0))
        return ff_from(R(0.0));
    real s = sqrt(a.hi);
    ffr r = ff_sub(a, ff_two_prod(s, s));
    return ff_quick_two_sum(s, r.hi / (R(2.0) * s));
}

/* a - 2*pi*k reduced to about [-pi, pi], rounded to real. The reduction is done in
 * float-float with 2*pi as a float-float constant, so a phase of 1e6 rad keeps ~1e-9
 * rad absolute accuracy (float build) instead of the 0.06 rad a float holds. */
GJ_INLINE real ff_reduce_2pi(ffr a)
{
    GJ_NO_CONTRACT
    real k = rint(a.hi * GJ_FF_INV_TWO_PI);
    ffr t = ff_two_prod(k, GJ_FF_TWO_PI_HI);
    t.lo += k * GJ_FF_TWO_PI_LO;
    return ff_to(ff_sub(a, t));
}

/* Accumulator for sums of products in twice the working precision (Ogita, Rump, Oishi,
 * "Accurate sum and dot product", SIAM J. Sci. Comput. 26 (2005), algorithm Dot2):
 * the running sum s plus an uncompensated real c collecting every rounding error. */
typedef struct {
    real s, c;
} ff_acc;

GJ_INLINE ff_acc ff_acc_zero(void)
{
    GJ_NO_CONTRACT
    ff_acc a;
    a.s = R(0.0);
    a.c = R(0.0);
    return a;
}

/* The accumulator holding the one exact product x*y (what ff_acc_prod gives from
 * ff_acc_zero, without the TwoSum with 0). */
GJ_INLINE ff_acc ff_acc_first(real x, real y)
{
    GJ_NO_CONTRACT
    ff_acc a;
    a.s = x * y;
    a.c = fma(x, y, -a.s);
    return a;
}

/* acc + x*y */
GJ_INLINE ff_acc ff_acc_prod(ff_acc a, real x, real y)
{
    GJ_NO_CONTRACT
    real p = x * y;
    real pe = fma(x, y, -p);
    ffr t = ff_two_sum(a.s, p);
    a.s = t.hi;
    a.c += t.lo + pe;
    return a;
}

/* acc + x*y for a float-float x: the low part's product is accumulated uncompensated. */
GJ_INLINE ff_acc ff_acc_prod_ff(ff_acc a, ffr x, real y)
{
    GJ_NO_CONTRACT
    a = ff_acc_prod(a, x.hi, y);
    a.c += x.lo * y;
    return a;
}

/* ff_acc_first for a float-float x */
GJ_INLINE ff_acc ff_acc_first_ff(ffr x, real y)
{
    GJ_NO_CONTRACT
    ff_acc a = ff_acc_first(x.hi, y);
    a.c += x.lo * y;
    return a;
}

GJ_INLINE ffr ff_acc_value(ff_acc a) { GJ_NO_CONTRACT return ff_quick_two_sum(a.s, a.c); }

/* ---- complex float-float ---- */

GJ_INLINE ffc ffc_make(ffr re, ffr im)
{
    GJ_NO_CONTRACT
    ffc r;
    r.re = re;
    r.im = im;
    return r;
}

GJ_INLINE ffc ffc_from(cplx a) { GJ_NO_CONTRACT return ffc_make(ff_from(a.x), ff_from(a.y)); }
GJ_INLINE cplx ffc_to(ffc a) { GJ_NO_CONTRACT return cx(ff_to(a.re), ff_to(a.im)); }
GJ_INLINE ffc ffc_zero(void) { GJ_NO_CONTRACT return ffc_from(cx_zero()); }
GJ_INLINE ffc ffc_add(ffc a, ffc b) { GJ_NO_CONTRACT return ffc_make(ff_add(a.re, b.re), ff_add(a.im, b.im)); }
GJ_INLINE ffc ffc_sub(ffc a, ffc b) { GJ_NO_CONTRACT return ffc_make(ff_sub(a.re, b.re), ff_sub(a.im, b.im)); }
GJ_INLINE ffc ffc_neg(ffc a) { GJ_NO_CONTRACT return ffc_make(ff_neg(a.re), ff_neg(a.im)); }
GJ_INLINE ffc ffc_mul_i(ffc a) { GJ_NO_CONTRACT return ffc_make(ff_neg(a.im), a.re); }
GJ_INLINE ffc ffc_add_c(ffc a, cplx b) { GJ_NO_CONTRACT return ffc_make(ff_add_r(a.re, b.x), ff_add_r(a.im, b.y)); }
GJ_INLINE ffc ffc_mul_r(ffc a, real s) { GJ_NO_CONTRACT return ffc_make(ff_mul_r(a.re, s), ff_mul_r(a.im, s)); }
GJ_INLINE ffc ffc_ldexp(ffc a, real pow2) { GJ_NO_CONTRACT return ffc_make(ff_ldexp(a.re, pow2), ff_ldexp(a.im, pow2)); }
GJ_INLINE ffc ffc_div_r(ffc a, real s) { GJ_NO_CONTRACT return ffc_make(ff_div_r(a.re, s), ff_div_r(a.im, s)); }

GJ_INLINE ffc ffc_mul(ffc a, ffc b)
{
    GJ_NO_CONTRACT
    return ffc_make(ff_sub(ff_mul(a.re, b.re), ff_mul(a.im, b.im)),
                    ff_add(ff_mul(a.re, b.im), ff_mul(a.im, b.re)));
}

/* Exact float-float product of two complex reals. */
GJ_INLINE ffc ffc_mul_cc(cplx a, cplx b)
{
    GJ_NO_CONTRACT
    return ffc_make(ff_sub(ff_two_prod(a.x, b.x), ff_two_prod(a.y, b.y)),
                    ff_add(ff_two_prod(a.x, b.y), ff_two_prod(a.y, b.x)));
}

GJ_INLINE ffc ffc_mul_c(ffc a, cplx b)
{
    GJ_NO_CONTRACT
    return ffc_make(ff_sub(ff_mul_r(a.re, b.x), ff_mul_r(a.im, b.y)),
                    ff_add(ff_mul_r(a.re, b.y), ff_mul_r(a.im, b.x)));
}

/* a / b: quotient q1 in real, then one correction q1 + (a - b q1)/b with the residual
 * in float-float. Operands are O(1) in the GJM (A is scaled to unit size first). */
GJ_INLINE ffc ffc_div(ffc a, ffc b)
{
    GJ_NO_CONTRACT
    cplx bc = ffc_to(b);
    cplx q1 = cx_div(ffc_to(a), bc);
    ffc res = ffc_sub(a, ffc_mul_c(b, q1));
    cplx q2 = cx_div(ffc_to(res), bc);
    return ffc_make(ff_quick_two_sum(q1.x, q2.x), ff_quick_two_sum(q1.y, q2.y));
}

/* Principal square root: real-precision start, one Newton step in float-float. */
GJ_INLINE ffc ffc_sqrt(ffc a)
{
    GJ_NO_CONTRACT
    cplx s0 = cx_sqrt(ffc_to(a));
    if (s0.x == R(0.0) && s0.y == R(0.0))
        return ffc_zero();
    ffc s = ffc_from(s0);
    return ffc_ldexp(ffc_add(s, ffc_div(a, s)), R(0.5));
}

/* Principal cube root: real-precision start, one Newton step u - (u^3 - a)/(3u^2). */
GJ_INLINE ffc ffc_cbrt(ffc a)
{
    GJ_NO_CONTRACT
    cplx u0 = cx_cbrt(ffc_to(a));
    if (u0.x == R(0.0) && u0.y == R(0.0))
        return ffc_zero();
    ffc u = ffc_from(u0);
    ffc u2 = ffc_mul_cc(u0, u0);
    ffc res = ffc_sub(ffc_mul(u2, u), a);
    return ffc_sub(u, ffc_div(res, ffc_mul_r(u2, R(3.0))));
}

/* e^a rounded to complex real; the phase Im(a) is reduced in float-float. */
GJ_INLINE cplx ffc_exp(ffc a)
{
    GJ_NO_CONTRACT
    return cx_scale(cx_expi(ff_reduce_2pi(a.im)), gj_exp(ff_to(a.re)));
}

#endif
