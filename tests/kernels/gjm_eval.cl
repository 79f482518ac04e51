/* Test and tool kernels for generalized Jones matrices: one work-item per case, or
 * GJ_LANES cases per work-item for the *_lanes kernels (optics/gjm_lanes.h; GJ_LANES is a
 * build option, default 16). Buffers hold `real` (float, or double with -DGJ_DOUBLE=1):
 *   coefs: 18 per case (9 complex coefficients, gjm.h order, [re, im]),
 *   mats:  18 per case (a row-major 3x3 complex matrix), l: 1 per case. */
#include "optics/gjm.h"
#include "optics/gjm_pade.h"
#include "optics/gjm_pade_lanes.h"

GJ_INLINE cmat3 load_cmat3(global const real *p)
{
    cmat3 m;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        m.m[k] = cx(p[2 * k], p[2 * k + 1]);
    return m;
}

GJ_INLINE void store_cmat3(global real *p, cmat3 m)
{
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
        p[2 * k] = m.m[k].x;
        p[2 * k + 1] = m.m[k].y;
    }
}

GJ_INLINE gjm_coefs load_coefs(global const real *p)
{
    gjm_coefs k;
    GJ_UNROLL
    for (int j = 0; j < 9; ++j)
        k.c[j] = cx(p[2 * j], p[2 * j + 1]);
    return k;
}

/* X = exp(i l Gamma(coefs)), closed form (gjm.h) */
kernel void gjm_eval_closed(global const real *coefs, global const real *l, global real *x, uint n)
{
    uint i = get_global_id(0);
    if (i < n)
        store_cmat3(x + 18 * i, gjm_eval(load_coefs(coefs + 18 * i), l[i]));
}

/* X = exp(i l Gamma(coefs)), scaling and squaring (gjm_pade.h) */
kernel void gjm_eval_pade(global const real *coefs, global const real *l, global real *x, uint n)
{
    uint i = get_global_id(0);
    if (i < n)
        store_cmat3(x + 18 * i, gjm_pade_eval(load_coefs(coefs + 18 * i), l[i]));
}

/* X = exp(i l M) for a general M (any trace), closed form */
kernel void gjm_expi_closed(global const real *m, global const real *l, global real *x, uint n)
{
    uint i = get_global_id(0);
    if (i < n)
        store_cmat3(x + 18 * i, gjm_expi(load_cmat3(m + 18 * i), l[i]));
}

/* Gamma = g I + A from the coefficients (eq. 7-8), to check the construction (l unused) */
kernel void gjm_gamma_of(global const real *coefs, global const real *l, global real *gamma, uint n)
{
    uint i = get_global_id(0);
    if (i < n)
        store_cmat3(gamma + 18 * i, gjm_gamma(load_coefs(coefs + 18 * i)));
}

/* X = exp(i l M) for a general M, scaling and squaring (the oracle for gjm_expi_closed) */
kernel void gjm_expi_pade(global const real *m, global const real *l, global real *x, uint n)
{
    uint i = get_global_id(0);
    if (i < n) {
        cmat3 a = load_cmat3(m + 18 * i);
        cplx g = cx_scale(cm3_trace(a), R(1.0) / R(3.0));
        store_cmat3(x + 18 * i, gjm_pade_exp_traceless(g, cm3_add_diag(a, cx_neg(g)), l[i]));
    }
}

/* The inline elementary functions (math/elementary.h), for their accuracy test: per item
 * in = (theta, y, x, c, e, ...), out = (cos theta, sin theta, atan2(y, x), cbrt(c), exp(e)) */
kernel void gjm_elementary(global const real *in, global const real *l, global real *out, uint n)
{
    uint i = get_global_id(0);
    if (i < n) {
        global const real *p = in + 18 * i;
        global real *q = out + 18 * i;
        real2 cs = gj_cos_sin(p[0]);
        q[0] = cs.x;
        q[1] = cs.y;
        q[2] = gj_atan2(p[1], p[2]);
        q[3] = gj_cbrt(p[3]);
        q[4] = gj_exp(p[4]);
        GJ_UNROLL
        for (int k = 5; k < 18; ++k)
            q[k] = R(0.0);
    }
    (void)l;
}

/* ---- GJ_LANES cases per work-item (lanes), the same buffers ---- */

/* Cases [base, base + GJ_LANES) of work-item get_global_id(0); lanes past n repeat the
 * last case (computed, not stored). Returns the number of lanes to store (0: none). */
GJ_INLINE uint lanes_cases(uint n, uint idx[GJ_LANES])
{
    uint base = (uint)get_global_id(0) * GJ_LANES;
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        idx[j] = min(base + (uint)j, n - 1);
    return base < n ? min(n - base, (uint)GJ_LANES) : 0u;
}

GJ_INLINE lreal lanes_load_l(global const real *l, const uint idx[GJ_LANES])
{
    real t[GJ_LANES];
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        t[j] = l[idx[j]];
    return l_load(0, t);
}

GJ_INLINE lgjm_coefs lanes_load_coefs(global const real *p, const uint idx[GJ_LANES])
{
    lcmat3 m = lcm3_load18(p, idx);
    lgjm_coefs k;
    GJ_UNROLL
    for (int j = 0; j < 9; ++j)
        k.c[j] = m.m[j];
    return k;
}

/* X = exp(i l Gamma(coefs)), closed form on lanes (gjm_lanes.h) */
kernel void gjm_eval_closed_lanes(global const real *coefs, global const real *l, global real *x, uint n)
{
    uint idx[GJ_LANES];
    uint count = lanes_cases(n, idx);
    if (count)
        lcm3_store18(x, idx, count, lgjm_eval(lanes_load_coefs(coefs, idx), lanes_load_l(l, idx)));
}

/* X = exp(i l Gamma(coefs)), scaling and squaring on lanes (gjm_pade_lanes.h) */
kernel void gjm_eval_pade_lanes(global const real *coefs, global const real *l, global real *x, uint n)
{
    uint idx[GJ_LANES];
    uint count = lanes_cases(n, idx);
    if (count)
        lcm3_store18(x, idx, count, lgjm_pade_eval(lanes_load_coefs(coefs, idx), lanes_load_l(l, idx)));
}
