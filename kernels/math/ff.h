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
 * phase l*Re(g)); 3x3 matrix work stays in `real`. Of lanes (real.h) like cplx. */
#ifndef GJ_MATH_FF_H
#define GJ_MATH_FF_H

#include "math/complex.h"

typedef struct {
    lreal hi, lo;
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

GJ_INLINE ffr ff_make(lreal hi, lreal lo) { GJ_NO_CONTRACT ffr r; r.hi = hi; r.lo = lo; return r; }
GJ_INLINE ffr ff_from(lreal a) { GJ_NO_CONTRACT return ff_make(a, R(0.0)); }
GJ_INLINE lreal ff_to(ffr a) { GJ_NO_CONTRACT return a.hi + a.lo; }
GJ_INLINE ffr ff_neg(ffr a) { GJ_NO_CONTRACT return ff_make(-a.hi, -a.lo); }
#if GJ_LANES == 1 /* m ? t : f per lane (width 1: l_sel, the ternary) */
#define ff_sel l_sel
#define ffc_sel l_sel
#else
GJ_INLINE ffr ff_sel(lmask m, ffr t, ffr f) { return ff_make(l_sel(m, t.hi, f.hi), l_sel(m, t.lo, f.lo)); }
#endif

/* s + e = a + b exactly, for |a| >= |b| (Dekker's Fast2Sum). */
GJ_INLINE ffr ff_quick_two_sum(lreal a, lreal b)
{
    GJ_NO_CONTRACT
    lreal s = a + b;
    return ff_make(s, b - (s - a));
}

/* s + e = a + b exactly (Knuth's TwoSum). */
GJ_INLINE ffr ff_two_sum(lreal a, lreal b)
{
    GJ_NO_CONTRACT
    lreal s = a + b;
    lreal bb = s - a;
    return ff_make(s, (a - (s - bb)) + (b - bb));
}

/* p + e = a*b exactly. */
GJ_INLINE ffr ff_two_prod(lreal a, lreal b)
{
    GJ_NO_CONTRACT
    lreal p = a * b;
    return ff_make(p, l_fma(a, b, -p));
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

GJ_INLINE ffr ff_add_r(ffr a, lreal b)
{
    GJ_NO_CONTRACT
    ffr s = ff_two_sum(a.hi, b);
    s.lo += a.lo;
    return ff_quick_two_sum(s.hi, s.lo);
}

GJ_INLINE ffr ff_mul_r(ffr a, lreal b)
{
    GJ_NO_CONTRACT
    ffr p = ff_two_prod(a.hi, b);
    p.lo += a.lo * b;
    return ff_quick_two_sum(p.hi, p.lo);
}

/* Multiplication by a power of two is exact. */
GJ_INLINE ffr ff_ldexp(ffr a, lreal pow2) { GJ_NO_CONTRACT return ff_make(a.hi * pow2, a.lo * pow2); }

/* a - 2*pi*k reduced to about [-pi, pi], rounded to real. The reduction is done in
 * float-float with 2*pi as a float-float constant, so a phase of 1e6 rad keeps ~1e-9
 * rad absolute accuracy (float build) instead of the 0.06 rad a float holds. */
GJ_INLINE lreal ff_reduce_2pi(ffr a)
{
    GJ_NO_CONTRACT
    lreal k = l_rint(a.hi * GJ_FF_INV_TWO_PI);
    ffr t = ff_two_prod(k, GJ_FF_TWO_PI_HI);
    t.lo += k * GJ_FF_TWO_PI_LO;
    return ff_to(ff_sub(a, t));
}

/* Accumulator for sums of products in twice the working precision (Ogita, Rump, Oishi,
 * "Accurate sum and dot product", SIAM J. Sci. Comput. 26 (2005), algorithm Dot2):
 * the running sum s plus an uncompensated real c collecting every rounding error. */
typedef struct {
    lreal s, c;
} ff_acc;

/* The accumulator holding the one exact product x*y (the first term: no TwoSum with 0). */
GJ_INLINE ff_acc ff_acc_first(lreal x, lreal y)
{
    GJ_NO_CONTRACT
    ff_acc a;
    a.s = x * y;
    a.c = l_fma(x, y, -a.s);
    return a;
}

/* acc + x*y */
GJ_INLINE ff_acc ff_acc_prod(ff_acc a, lreal x, lreal y)
{
    GJ_NO_CONTRACT
    lreal p = x * y;
    lreal pe = l_fma(x, y, -p);
    ffr t = ff_two_sum(a.s, p);
    a.s = t.hi;
    a.c += t.lo + pe;
    return a;
}

/* acc + x*y for a float-float x: the low part's product is accumulated uncompensated. */
GJ_INLINE ff_acc ff_acc_prod_ff(ff_acc a, ffr x, lreal y)
{
    GJ_NO_CONTRACT
    a = ff_acc_prod(a, x.hi, y);
    a.c += x.lo * y;
    return a;
}

/* ff_acc_first for a float-float x */
GJ_INLINE ff_acc ff_acc_first_ff(ffr x, lreal y)
{
    GJ_NO_CONTRACT
    ff_acc a = ff_acc_first(x.hi, y);
    a.c += x.lo * y;
    return a;
}

GJ_INLINE ffr ff_acc_value(ff_acc a) { GJ_NO_CONTRACT return ff_quick_two_sum(a.s, a.c); }

/* ---- complex float-float ---- */

GJ_INLINE ffc ffc_make(ffr re, ffr im) { GJ_NO_CONTRACT ffc r; r.re = re; r.im = im; return r; }
GJ_INLINE ffc ffc_from(cplx a) { GJ_NO_CONTRACT return ffc_make(ff_from(a.x), ff_from(a.y)); }
GJ_INLINE cplx ffc_to(ffc a) { GJ_NO_CONTRACT return cx(ff_to(a.re), ff_to(a.im)); }
GJ_INLINE ffc ffc_zero(void) { GJ_NO_CONTRACT return ffc_from(cx_zero()); }
#if GJ_LANES > 1
GJ_INLINE ffc ffc_sel(lmask m, ffc t, ffc f) { return ffc_make(ff_sel(m, t.re, f.re), ff_sel(m, t.im, f.im)); }
#endif
GJ_INLINE ffc ffc_add(ffc a, ffc b) { GJ_NO_CONTRACT return ffc_make(ff_add(a.re, b.re), ff_add(a.im, b.im)); }
GJ_INLINE ffc ffc_sub(ffc a, ffc b) { GJ_NO_CONTRACT return ffc_make(ff_sub(a.re, b.re), ff_sub(a.im, b.im)); }
GJ_INLINE ffc ffc_neg(ffc a) { GJ_NO_CONTRACT return ffc_make(ff_neg(a.re), ff_neg(a.im)); }
GJ_INLINE ffc ffc_mul_i(ffc a) { GJ_NO_CONTRACT return ffc_make(ff_neg(a.im), a.re); }
GJ_INLINE ffc ffc_add_c(ffc a, cplx b) { GJ_NO_CONTRACT return ffc_make(ff_add_r(a.re, b.x), ff_add_r(a.im, b.y)); }
GJ_INLINE ffc ffc_mul_r(ffc a, lreal s) { GJ_NO_CONTRACT return ffc_make(ff_mul_r(a.re, s), ff_mul_r(a.im, s)); }
GJ_INLINE ffc ffc_ldexp(ffc a, lreal pow2) { GJ_NO_CONTRACT return ffc_make(ff_ldexp(a.re, pow2), ff_ldexp(a.im, pow2)); }

/* Exact float-float product of two complex reals. */
GJ_INLINE ffc ffc_mul_cc(cplx a, cplx b)
{
    GJ_NO_CONTRACT
    return ffc_make(ff_sub(ff_two_prod(a.x, b.x), ff_two_prod(a.y, b.y)),
                    ff_add(ff_two_prod(a.x, b.y), ff_two_prod(a.y, b.x)));
}

/* a*b for a complex real b */
GJ_INLINE ffc ffc_mul_c(ffc a, cplx b)
{
    GJ_NO_CONTRACT
    return ffc_make(ff_sub(ff_mul_r(a.re, b.x), ff_mul_r(a.im, b.y)), ff_add(ff_mul_r(a.re, b.y), ff_mul_r(a.im, b.x)));
}

/* e^a rounded to complex real; the phase Im(a) is reduced in float-float. */
GJ_INLINE cplx ffc_exp(ffc a)
{
    GJ_NO_CONTRACT
    return cx_scale(cx_expi(ff_reduce_2pi(a.im)), gj_exp(ff_to(a.re)));
}

#endif
