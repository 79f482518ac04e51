/* Float-float arithmetic on lanes (real_lanes.h): the error-free transformations and
 * the operations of ff.h that the GJM uses, on lreal, with the same operations in the same
 * order (every function body GJ_NO_CONTRACT, as in ff.h). */
#ifndef GJ_MATH_FF_LANES_H
#define GJ_MATH_FF_LANES_H

#include "math/complex_lanes.h"
#include "math/ff.h"

typedef struct {
    lreal hi, lo;
} lffr;

typedef struct {
    lffr re, im;
} lffc;

GJL_INLINE lffr lff_make(lreal hi, lreal lo)
{
    GJ_NO_CONTRACT
    lffr r;
    r.hi = hi;
    r.lo = lo;
    return r;
}
GJL_INLINE lffr lff_from(lreal a) { GJ_NO_CONTRACT return lff_make(a, l_bc(R(0.0))); }
GJL_INLINE lreal lff_to(lffr a) { GJ_NO_CONTRACT return a.hi + a.lo; }
GJL_INLINE lffr lff_neg(lffr a) { GJ_NO_CONTRACT return lff_make(-a.hi, -a.lo); }
GJL_INLINE lffr lff_sel(lmask m, lffr t, lffr f) { GJ_NO_CONTRACT return lff_make(l_sel(m, t.hi, f.hi), l_sel(m, t.lo, f.lo)); }

GJL_INLINE lffr lff_quick_two_sum(lreal a, lreal b)
{
    GJ_NO_CONTRACT
    lreal s = a + b;
    return lff_make(s, b - (s - a));
}

GJL_INLINE lffr lff_two_sum(lreal a, lreal b)
{
    GJ_NO_CONTRACT
    lreal s = a + b;
    lreal bb = s - a;
    return lff_make(s, (a - (s - bb)) + (b - bb));
}

GJL_INLINE lffr lff_two_prod(lreal a, lreal b)
{
    GJ_NO_CONTRACT
    lreal p = a * b;
    return lff_make(p, l_fma(a, b, -p));
}

GJL_INLINE lffr lff_add(lffr a, lffr b)
{
    GJ_NO_CONTRACT
    lffr s = lff_two_sum(a.hi, b.hi);
    s.lo += a.lo + b.lo;
    return lff_quick_two_sum(s.hi, s.lo);
}

GJL_INLINE lffr lff_sub(lffr a, lffr b) { GJ_NO_CONTRACT return lff_add(a, lff_neg(b)); }

GJL_INLINE lffr lff_add_r(lffr a, lreal b)
{
    GJ_NO_CONTRACT
    lffr s = lff_two_sum(a.hi, b);
    s.lo += a.lo;
    return lff_quick_two_sum(s.hi, s.lo);
}

GJL_INLINE lffr lff_mul(lffr a, lffr b)
{
    GJ_NO_CONTRACT
    lffr p = lff_two_prod(a.hi, b.hi);
    p.lo += a.hi * b.lo + a.lo * b.hi;
    return lff_quick_two_sum(p.hi, p.lo);
}

GJL_INLINE lffr lff_mul_r(lffr a, lreal b)
{
    GJ_NO_CONTRACT
    lffr p = lff_two_prod(a.hi, b);
    p.lo += a.lo * b;
    return lff_quick_two_sum(p.hi, p.lo);
}

GJL_INLINE lffr lff_ldexp(lffr a, lreal pow2) { GJ_NO_CONTRACT return lff_make(a.hi * pow2, a.lo * pow2); }

/* ff_reduce_2pi on lanes */
GJL_INLINE lreal lff_reduce_2pi(lffr a)
{
    GJ_NO_CONTRACT
    lreal k = l_rint(a.hi * GJ_FF_INV_TWO_PI);
    lffr t = lff_two_prod(k, l_bc(GJ_FF_TWO_PI_HI));
    t.lo += k * GJ_FF_TWO_PI_LO;
    return lff_to(lff_sub(a, t));
}

/* Dot2 accumulator (ff_acc) on lanes */
typedef struct {
    lreal s, c;
} lff_acc;

GJL_INLINE lff_acc lff_acc_zero(void)
{
    GJ_NO_CONTRACT
    lff_acc a;
    a.s = l_bc(R(0.0));
    a.c = l_bc(R(0.0));
    return a;
}

/* an accumulator holding x*y exactly (the first term: no TwoSum with zero) */
GJL_INLINE lff_acc lff_acc_first(lreal x, lreal y)
{
    GJ_NO_CONTRACT
    lff_acc a;
    a.s = x * y;
    a.c = l_fma(x, y, -a.s);
    return a;
}

GJL_INLINE lff_acc lff_acc_prod(lff_acc a, lreal x, lreal y)
{
    GJ_NO_CONTRACT
    lreal p = x * y;
    lreal pe = l_fma(x, y, -p);
    lffr t = lff_two_sum(a.s, p);
    a.s = t.hi;
    a.c += t.lo + pe;
    return a;
}

GJL_INLINE lff_acc lff_acc_prod_ff(lff_acc a, lffr x, lreal y)
{
    GJ_NO_CONTRACT
    a = lff_acc_prod(a, x.hi, y);
    a.c += x.lo * y;
    return a;
}

GJL_INLINE lff_acc lff_acc_first_ff(lffr x, lreal y)
{
    GJ_NO_CONTRACT
    lff_acc a = lff_acc_first(x.hi, y);
    a.c += x.lo * y;
    return a;
}

GJL_INLINE lffr lff_acc_value(lff_acc a) { GJ_NO_CONTRACT return lff_quick_two_sum(a.s, a.c); }

/* ---- complex float-float ---- */

GJL_INLINE lffc lffc_make(lffr re, lffr im)
{
    GJ_NO_CONTRACT
    lffc r;
    r.re = re;
    r.im = im;
    return r;
}
GJL_INLINE lffc lffc_from(lcplx a) { GJ_NO_CONTRACT return lffc_make(lff_from(a.x), lff_from(a.y)); }
GJL_INLINE lcplx lffc_to(lffc a) { GJ_NO_CONTRACT return lc(lff_to(a.re), lff_to(a.im)); }
GJL_INLINE lffc lffc_zero(void) { GJ_NO_CONTRACT return lffc_from(lc_zero()); }
GJL_INLINE lffc lffc_sel(lmask m, lffc t, lffc f) { GJ_NO_CONTRACT return lffc_make(lff_sel(m, t.re, f.re), lff_sel(m, t.im, f.im)); }
GJL_INLINE lffc lffc_add(lffc a, lffc b) { GJ_NO_CONTRACT return lffc_make(lff_add(a.re, b.re), lff_add(a.im, b.im)); }
GJL_INLINE lffc lffc_sub(lffc a, lffc b) { GJ_NO_CONTRACT return lffc_make(lff_sub(a.re, b.re), lff_sub(a.im, b.im)); }
GJL_INLINE lffc lffc_mul_i(lffc a) { GJ_NO_CONTRACT return lffc_make(lff_neg(a.im), a.re); }
GJL_INLINE lffc lffc_add_c(lffc a, lcplx b) { GJ_NO_CONTRACT return lffc_make(lff_add_r(a.re, b.x), lff_add_r(a.im, b.y)); }
GJL_INLINE lffc lffc_mul_r(lffc a, lreal s) { GJ_NO_CONTRACT return lffc_make(lff_mul_r(a.re, s), lff_mul_r(a.im, s)); }
GJL_INLINE lffc lffc_ldexp(lffc a, lreal pow2) { GJ_NO_CONTRACT return lffc_make(lff_ldexp(a.re, pow2), lff_ldexp(a.im, pow2)); }

GJL_INLINE lffc lffc_mul(lffc a, lffc b)
{
    GJ_NO_CONTRACT
    return lffc_make(lff_sub(lff_mul(a.re, b.re), lff_mul(a.im, b.im)),
                     lff_add(lff_mul(a.re, b.im), lff_mul(a.im, b.re)));
}

GJL_INLINE lffc lffc_mul_cc(lcplx a, lcplx b)
{
    GJ_NO_CONTRACT
    return lffc_make(lff_sub(lff_two_prod(a.x, b.x), lff_two_prod(a.y, b.y)),
                     lff_add(lff_two_prod(a.x, b.y), lff_two_prod(a.y, b.x)));
}

GJL_INLINE lffc lffc_mul_c(lffc a, lcplx b)
{
    GJ_NO_CONTRACT
    return lffc_make(lff_sub(lff_mul_r(a.re, b.x), lff_mul_r(a.im, b.y)),
                     lff_add(lff_mul_r(a.re, b.y), lff_mul_r(a.im, b.x)));
}

/* e^a rounded to complex real; the phase Im(a) reduced in float-float (ffc_exp) */
GJL_INLINE lcplx lffc_exp(lffc a)
{
    GJ_NO_CONTRACT
    return lc_scale(lc_expi(lff_reduce_2pi(a.im)), l_exp(lff_to(a.re)));
}

#endif
