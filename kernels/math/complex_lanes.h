/* Complex numbers on lanes (real_lanes.h): lcplx = (lreal x, lreal y), the operations of
 * complex.h with the same rounding (every product rounded on its own, GJ_NO_CONTRACT).
 * cx_div's branch on |b.x| >= |b.y| (Smith's method) becomes a per-lane choice of the
 * roles of the two parts, with the same operations as the scalar branch taken. */
#ifndef GJ_MATH_COMPLEX_LANES_H
#define GJ_MATH_COMPLEX_LANES_H

#include "math/real_lanes.h"

typedef lreal2 lcplx;

GJL_INLINE lcplx lc(lreal re, lreal im)
{
    GJ_NO_CONTRACT
    lcplx r;
    r.x = re;
    r.y = im;
    return r;
}
GJL_INLINE lcplx lc_bc(cplx a) { GJ_NO_CONTRACT return lc(l_bc(a.x), l_bc(a.y)); }
GJL_INLINE lcplx lc_real(lreal re) { GJ_NO_CONTRACT return lc(re, l_bc(R(0.0))); }
GJL_INLINE lcplx lc_zero(void) { GJ_NO_CONTRACT return lc(l_bc(R(0.0)), l_bc(R(0.0))); }
GJL_INLINE lcplx lc_one(void) { GJ_NO_CONTRACT return lc(l_bc(R(1.0)), l_bc(R(0.0))); }
GJL_INLINE lcplx lc_sel(lmask m, lcplx t, lcplx f) { GJ_NO_CONTRACT return lc(l_sel(m, t.x, f.x), l_sel(m, t.y, f.y)); }

GJL_INLINE lcplx lc_add(lcplx a, lcplx b) { GJ_NO_CONTRACT return lc(a.x + b.x, a.y + b.y); }
GJL_INLINE lcplx lc_sub(lcplx a, lcplx b) { GJ_NO_CONTRACT return lc(a.x - b.x, a.y - b.y); }
GJL_INLINE lcplx lc_neg(lcplx a) { GJ_NO_CONTRACT return lc(-a.x, -a.y); }
GJL_INLINE lcplx lc_conj(lcplx a) { GJ_NO_CONTRACT return lc(a.x, -a.y); }
GJL_INLINE lcplx lc_scale(lcplx a, lreal s) { GJ_NO_CONTRACT return lc(a.x * s, a.y * s); }
GJL_INLINE lcplx lc_mul_i(lcplx a) { GJ_NO_CONTRACT return lc(-a.y, a.x); }

GJL_INLINE lcplx lc_mul(lcplx a, lcplx b)
{
    GJ_NO_CONTRACT
    return lc(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

/* a*b + c */
GJL_INLINE lcplx lc_madd(lcplx a, lcplx b, lcplx c)
{
    GJ_NO_CONTRACT
    return lc(c.x + a.x * b.x - a.y * b.y, c.y + a.x * b.y + a.y * b.x);
}

GJL_INLINE lreal lc_abs2(lcplx a) { GJ_NO_CONTRACT return a.x * a.x + a.y * a.y; }

/* a/b by Smith's method. Scalar branches: |b.x| >= |b.y|: t = b.y/b.x, d = b.x + b.y t,
 * ((a.x + a.y t)/d, (a.y - a.x t)/d); else t = b.x/b.y, d = b.y + b.x t,
 * ((a.x t + a.y)/d, (a.y t - a.x)/d). With (p, q) = (a.x, a.y) resp. (a.y, a.x) both are
 * ((p + q t)/d, +-(q - p t)/d), bit for bit (sums commute, -(u - v) = v - u exactly). */
GJL_INLINE lcplx lc_div(lcplx a, lcplx b)
{
    GJ_NO_CONTRACT
    lmask m = l_fabs(b.x) >= l_fabs(b.y);
    lreal big = l_sel(m, b.x, b.y), small = l_sel(m, b.y, b.x);
    lreal p = l_sel(m, a.x, a.y), q = l_sel(m, a.y, a.x);
    lreal t = small / big, d = big + small * t;
    lreal v = q - p * t;
    return lc((p + q * t) / d, l_sel(m, v, -v) / d);
}

/* 1/b = conj(b) / |b|^2: one real division, for |b|^2 in the normal range (the closed
 * form's divisors: differences of scaled roots, phase differences >= 1, derivatives), and
 * off the critical path where b is known before the dividend (a product then replaces a
 * division after it). Within a few ulps of Smith's quotient. */
GJL_INLINE lcplx lc_inv(lcplx b)
{
    GJ_NO_CONTRACT
    lreal s = R(1.0) / (b.x * b.x + b.y * b.y);
    return lc(b.x * s, -b.y * s);
}

GJL_INLINE lcplx lc_expi(lreal theta) { GJ_NO_CONTRACT return l_cos_sin(theta); }
GJL_INLINE lcplx lc_exp(lcplx a) { GJ_NO_CONTRACT return lc_scale(lc_expi(a.y), l_exp(a.x)); }

#endif
