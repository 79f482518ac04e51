/* 3x3 complex matrices, row-major: m[3*row + col]. Jones transfer matrices, coherency
 * matrices, media (Gamma) and their exponentials; of lanes (real.h) like cplx: on lanes a
 * cmat3 holds GJ_LANES matrices entry by entry. */
#ifndef GJ_MATH_CMAT3_H
#define GJ_MATH_CMAT3_H

#include "math/cvec3.h"

typedef struct {
    cplx m[9];
} cmat3;

/* for each of the 9 entries k */
#define GJ_CM3_EACH(k) GJ_UNROLL for (int k = 0; k < 9; ++k)

GJ_INLINE cmat3 cm3_zero(void)
{
    cmat3 r;
    GJ_CM3_EACH(k) r.m[k] = cx_zero();
    return r;
}

/* s*I */
GJ_INLINE cmat3 cm3_scalar(cplx s)
{
    cmat3 r = cm3_zero();
    r.m[0] = s;
    r.m[4] = s;
    r.m[8] = s;
    return r;
}

GJ_INLINE cmat3 cm3_identity(void) { return cm3_scalar(cx_one()); }

/* Real 3x3 (row-major) as a complex matrix. */
GJ_INLINE cmat3 cm3_from_rows(real3 r0, real3 r1, real3 r2)
{
    cmat3 r;
    r.m[0] = cx_real(r0.x); r.m[1] = cx_real(r0.y); r.m[2] = cx_real(r0.z);
    r.m[3] = cx_real(r1.x); r.m[4] = cx_real(r1.y); r.m[5] = cx_real(r1.z);
    r.m[6] = cx_real(r2.x); r.m[7] = cx_real(r2.y); r.m[8] = cx_real(r2.z);
    return r;
}

/* c ? t : f per lane (width 1: l_sel, the ternary) */
#if GJ_LANES == 1
#define cm3_sel l_sel
#else
GJ_INLINE cmat3 cm3_sel(lmask c, cmat3 t, cmat3 f) { GJ_CM3_EACH(k) t.m[k] = cx_sel(c, t.m[k], f.m[k]); return t; }
#endif
GJ_INLINE cmat3 cm3_add(cmat3 a, cmat3 b) { GJ_CM3_EACH(k) a.m[k] = cx_add(a.m[k], b.m[k]); return a; }
GJ_INLINE cmat3 cm3_sub(cmat3 a, cmat3 b) { GJ_CM3_EACH(k) a.m[k] = cx_sub(a.m[k], b.m[k]); return a; }
GJ_INLINE cmat3 cm3_scale(cmat3 a, lreal s) { GJ_CM3_EACH(k) a.m[k] = cx_scale(a.m[k], s); return a; }
GJ_INLINE cmat3 cm3_cscale(cmat3 a, cplx s) { GJ_CM3_EACH(k) a.m[k] = cx_mul(a.m[k], s); return a; }

/* a + s*I */
GJ_INLINE cmat3 cm3_add_diag(cmat3 a, cplx s)
{
    a.m[0] = cx_add(a.m[0], s);
    a.m[4] = cx_add(a.m[4], s);
    a.m[8] = cx_add(a.m[8], s);
    return a;
}

/* Entry (i, j) of a*b with separately rounded products (cx_mul, cx_madd) */
GJ_INLINE cplx cm3_mul_entry(cmat3 a, cmat3 b, int i, int j)
{
    return cx_madd(a.m[3 * i + 2], b.m[6 + j], cx_madd(a.m[3 * i + 1], b.m[3 + j], cx_mul(a.m[3 * i], b.m[j])));
}

/* The same with fused multiply-adds: each part a chain of six fma (one rounding per term
 * instead of two; the same error bound, about 10% faster on PoCL; the Pade peer's
 * products, gjm_pade.h). */
GJ_INLINE cplx cm3_mul_entry_fma(cmat3 a, cmat3 b, int i, int j)
{
    lreal re = R(0.0), im = R(0.0);
    GJ_UNROLL
    for (int k = 0; k < 3; ++k) {
        cplx x = a.m[3 * i + k], y = b.m[3 * k + j];
        re = l_fma(x.x, y.x, re);
        re = l_fma(-x.y, y.y, re);
        im = l_fma(x.x, y.y, im);
        im = l_fma(x.y, y.x, im);
    }
    return cx(re, im);
}

/* for each entry (i, j) */
#define GJ_CM3_EACH_IJ(i, j) GJ_UNROLL for (int i = 0; i < 3; ++i) GJ_UNROLL for (int j = 0; j < 3; ++j)

/* a*b */
GJ_INLINE cmat3 cm3_mul(cmat3 a, cmat3 b) { cmat3 r; GJ_CM3_EACH_IJ(i, j) r.m[3 * i + j] = cm3_mul_entry(a, b, i, j); return r; }
GJ_INLINE cmat3 cm3_mul_fma(cmat3 a, cmat3 b) { cmat3 r; GJ_CM3_EACH_IJ(i, j) r.m[3 * i + j] = cm3_mul_entry_fma(a, b, i, j); return r; }

/* a*v */
GJ_INLINE cvec3 cm3_mul_vec(cmat3 a, cvec3 v)
{
    return cv3(cx_madd(a.m[2], v.z, cx_madd(a.m[1], v.y, cx_mul(a.m[0], v.x))),
               cx_madd(a.m[5], v.z, cx_madd(a.m[4], v.y, cx_mul(a.m[3], v.x))),
               cx_madd(a.m[8], v.z, cx_madd(a.m[7], v.y, cx_mul(a.m[6], v.x))));
}

/* a^H (conjugate transpose) */
GJ_INLINE cmat3 cm3_adjoint(cmat3 a)
{
    cmat3 r;
    GJ_CM3_EACH_IJ(i, j) r.m[3 * i + j] = cx_conj(a.m[3 * j + i]);
    return r;
}

GJ_INLINE cmat3 cm3_transpose(cmat3 a)
{
    cmat3 r;
    GJ_CM3_EACH_IJ(i, j) r.m[3 * i + j] = a.m[3 * j + i];
    return r;
}

GJ_INLINE cplx cm3_trace(cmat3 a) { return cx_add(cx_add(a.m[0], a.m[4]), a.m[8]); }

/* ||a||_F^2 and ||a||_F */
GJ_INLINE lreal cm3_frobenius2(cmat3 a)
{
    lreal s = R(0.0);
    GJ_CM3_EACH(k) s += cx_abs2(a.m[k]);
    return s;
}

GJ_INLINE lreal cm3_frobenius(cmat3 a) { return l_sqrt(cm3_frobenius2(a)); }

/* ||a||_1 (max column sum of moduli; |z| as sqrt(x^2 + y^2): no hypot call, for entries
 * far from overflow) */
GJ_INLINE lreal cm3_norm1(cmat3 a)
{
    lreal best = R(0.0);
    GJ_UNROLL
    for (int j = 0; j < 3; ++j)
        best = l_fmax(best, l_sqrt(cx_abs2(a.m[j])) + l_sqrt(cx_abs2(a.m[3 + j])) + l_sqrt(cx_abs2(a.m[6 + j])));
    return best;
}

/* Outer product a b^H (e.g. the coherency matrix E E^H of a field). */
GJ_INLINE cmat3 cm3_outer(cvec3 a, cvec3 b)
{
    cmat3 r;
    cplx av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
    GJ_CM3_EACH_IJ(i, j) r.m[3 * i + j] = cx_mul(av[i], cx_conj(bv[j]));
    return r;
}

/* Real outer product a b^T. */
GJ_INLINE cmat3 cm3_outer_real(real3 a, real3 b)
{
    return cm3_from_rows(make_real3(a.x * b.x, a.x * b.y, a.x * b.z),
                         make_real3(a.y * b.x, a.y * b.y, a.y * b.z),
                         make_real3(a.z * b.x, a.z * b.y, a.z * b.z));
}

/* Projector onto the plane transverse to the unit direction w: P = I - w w^T. */
GJ_INLINE cmat3 cm3_projector(real3 w)
{
    return cm3_from_rows(make_real3(R(1.0) - w.x * w.x, -w.x * w.y, -w.x * w.z),
                         make_real3(-w.y * w.x, R(1.0) - w.y * w.y, -w.y * w.z),
                         make_real3(-w.z * w.x, -w.z * w.y, R(1.0) - w.z * w.z));
}

/* Determinant. */
GJ_INLINE cplx cm3_det(cmat3 a)
{
    cplx m0 = cx_sub(cx_mul(a.m[4], a.m[8]), cx_mul(a.m[5], a.m[7]));
    cplx m1 = cx_sub(cx_mul(a.m[3], a.m[8]), cx_mul(a.m[5], a.m[6]));
    cplx m2 = cx_sub(cx_mul(a.m[3], a.m[7]), cx_mul(a.m[4], a.m[6]));
    return cx_add(cx_sub(cx_mul(a.m[0], m0), cx_mul(a.m[1], m1)), cx_mul(a.m[2], m2));
}

/* Inverse by the adjugate (for small, well-conditioned matrices). */
GJ_INLINE cmat3 cm3_inverse(cmat3 a)
{
    cmat3 adj;
    GJ_CM3_EACH_IJ(i, j) { /* cofactor of a_ji */
        int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
        adj.m[3 * i + j] = cx_sub(cx_mul(a.m[3 * r0 + c0], a.m[3 * r1 + c1]), cx_mul(a.m[3 * r0 + c1], a.m[3 * r1 + c0]));
    }
    cplx det = cx_add(cx_add(cx_mul(a.m[0], adj.m[0]), cx_mul(a.m[1], adj.m[3])), cx_mul(a.m[2], adj.m[6]));
    return cm3_cscale(adj, cx_recip(det));
}

#endif
