/* Complex numbers: cplx = (x real part, y imaginary part) of lreal (real.h: real2 at width
 * 1, a pair of lane vectors on lanes).
 * The arithmetic here rounds every product on its own (GJ_NO_CONTRACT, real.h): with
 * contraction, a.x*b.x - a.y*b.y becomes fma(a.x, b.x, -(a.y*b.y)), which rounds the two
 * products differently; on the GJM reference cases that raised individual errors up to
 * 3x (repeated_diagonalizable worst ratio 0.0105 -> 0.0161), for no measurable speed. */
#ifndef GJ_MATH_COMPLEX_H
#define GJ_MATH_COMPLEX_H

#include "math/elementary.h"

typedef lreal2 cplx;

GJ_INLINE cplx cx(lreal re, lreal im) { GJ_NO_CONTRACT return make_lreal2(re, im); }
GJ_INLINE cplx cx_real(lreal re) { GJ_NO_CONTRACT return cx(re, R(0.0)); }
GJ_INLINE cplx cx_zero(void) { GJ_NO_CONTRACT return cx(R(0.0), R(0.0)); }
GJ_INLINE cplx cx_one(void) { GJ_NO_CONTRACT return cx(R(1.0), R(0.0)); }
/* m ? t : f per lane (width 1: l_sel, the ternary) */
#if GJ_LANES == 1
#define cx_sel l_sel
#else
GJ_INLINE cplx cx_sel(lmask m, cplx t, cplx f) { return cx(l_sel(m, t.x, f.x), l_sel(m, t.y, f.y)); }
#endif

GJ_INLINE cplx cx_add(cplx a, cplx b) { GJ_NO_CONTRACT return cx(a.x + b.x, a.y + b.y); }
GJ_INLINE cplx cx_sub(cplx a, cplx b) { GJ_NO_CONTRACT return cx(a.x - b.x, a.y - b.y); }
GJ_INLINE cplx cx_neg(cplx a) { GJ_NO_CONTRACT return cx(-a.x, -a.y); }
GJ_INLINE cplx cx_conj(cplx a) { GJ_NO_CONTRACT return cx(a.x, -a.y); }
GJ_INLINE cplx cx_scale(cplx a, lreal s) { GJ_NO_CONTRACT return cx(a.x * s, a.y * s); }
/* i*a */
GJ_INLINE cplx cx_mul_i(cplx a) { GJ_NO_CONTRACT return cx(-a.y, a.x); }

GJ_INLINE cplx cx_mul(cplx a, cplx b) { GJ_NO_CONTRACT return cx(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

/* a*b + c */
GJ_INLINE cplx cx_madd(cplx a, cplx b, cplx c)
{
    GJ_NO_CONTRACT
    return cx(c.x + a.x * b.x - a.y * b.y, c.y + a.x * b.y + a.y * b.x);
}

/* conj(a)*b */
GJ_INLINE cplx cx_conj_mul(cplx a, cplx b) { GJ_NO_CONTRACT return cx(a.x * b.x + a.y * b.y, a.x * b.y - a.y * b.x); }

GJ_INLINE lreal cx_abs2(cplx a) { GJ_NO_CONTRACT return a.x * a.x + a.y * a.y; }

/* a/b by Smith's method (no overflow of |b|^2 for large b): where |b.x| >= |b.y|,
 * t = b.y/b.x, d = b.x + b.y t, ((a.x + a.y t)/d, (a.y - a.x t)/d); else t = b.x/b.y,
 * d = b.y + b.x t, ((a.x t + a.y)/d, (a.y t - a.x)/d). With (p, q) = (a.x, a.y) resp.
 * (a.y, a.x) both are ((p + q t)/d, +-(q - p t)/d), bit for bit (sums commute,
 * -(u - v) = v - u exactly): the roles of the parts are chosen per lane. */
GJ_INLINE cplx cx_div(cplx a, cplx b)
{
    GJ_NO_CONTRACT
    lmask m = l_fabs(b.x) >= l_fabs(b.y);
    lreal big = l_sel(m, b.x, b.y), small = l_sel(m, b.y, b.x);
    lreal p = l_sel(m, a.x, a.y), q = l_sel(m, a.y, a.x);
    lreal t = small / big, d = big + small * t;
    lreal v = q - p * t;
    return cx((p + q * t) / d, l_sel(m, v, -v) / d);
}

GJ_INLINE cplx cx_recip(cplx b) { GJ_NO_CONTRACT return cx_div(cx_one(), b); }

/* 1/b = conj(b) / |b|^2: one real division, for |b|^2 in the normal range (the closed
 * form's divisors: phase differences >= 1, derivatives), and off the critical path where b
 * is known before the dividend (a product then replaces a division after it). Within a
 * few ulps of Smith's quotient. */
GJ_INLINE cplx cx_inv(cplx b)
{
    GJ_NO_CONTRACT
    lreal s = R(1.0) / (b.x * b.x + b.y * b.y);
    return cx(b.x * s, -b.y * s);
}

/* e^{i*theta} (elementary.h: inline, see there) */
GJ_INLINE cplx cx_expi(lreal theta) { GJ_NO_CONTRACT return gj_cos_sin(theta); }

/* e^a */
GJ_INLINE cplx cx_exp(cplx a) { GJ_NO_CONTRACT return cx_scale(cx_expi(a.y), gj_exp(a.x)); }

#if GJ_LANES == 1 /* the renderer's: builtins (hypot, atan2, cbrt) and branches */
/* |a| = sqrt(x^2 + y^2) where the squares neither overflow nor lose precision to subnormals
 * (|a| in [2^-60, 2^60]: every |a| of the optics), hypot otherwise: on PoCL hypot is an
 * out-of-line SLEEF call (5% of gj_shade on glass and gold, where cx_sqrt takes Fresnel's
 * complex cosines); sqrt of the sum is within 1 ulp of hypot's 0.5. */
GJ_INLINE real cx_abs(cplx a)
{
    GJ_NO_CONTRACT
    real n2 = a.x * a.x + a.y * a.y;
    return n2 >= R(7.52316384526264e-37) && n2 <= R(1.329227995784916e36) ? sqrt(n2) : hypot(a.x, a.y);
}
GJ_INLINE real cx_arg(cplx a) { GJ_NO_CONTRACT return atan2(a.y, a.x); }

/* Principal square root (branch cut on the negative real axis), without cancellation:
 * the larger of the two parts comes from sqrt((|a| + |re|)/2). */
GJ_INLINE cplx cx_sqrt(cplx a)
{
    GJ_NO_CONTRACT
    if (a.x == R(0.0) && a.y == R(0.0))
        return cx_zero();
    real t = sqrt((fabs(a.x) + cx_abs(a)) * R(0.5));
    if (a.x >= R(0.0))
        return cx(t, a.y / (R(2.0) * t));
    return cx(fabs(a.y) / (R(2.0) * t), copysign(t, a.y));
}

/* Principal cube root |a|^{1/3} e^{i arg(a)/3}. */
GJ_INLINE cplx cx_cbrt(cplx a)
{
    GJ_NO_CONTRACT
    if (a.x == R(0.0) && a.y == R(0.0))
        return cx_zero();
    return cx_scale(cx_expi(cx_arg(a) / R(3.0)), cbrt(cx_abs(a)));
}
#endif

#endif
