/* Test and tool kernels for generalized Jones matrices: one work-item per case, or
 * GJ_LANES cases per work-item for the *_lanes kernels (optics/gjm_lanes.h; GJ_LANES is a
 * build option, default 16). Buffers hold `real` (float, or double with -DGJ_DOUBLE=1):
 *   coefs: 18 per case (9 complex coefficients, gjm.h order, [re, im]),
 *   mats:  18 per case (a row-major 3x3 complex matrix), l: 1 per case. */
#include "optics/gjm.h"
#include "optics/gjm_pade.h"
#ifndef GJM_EVAL_SCALAR_ONLY /* -DGJM_EVAL_SCALAR_ONLY: the one-case kernels alone (devices whose
                              * compiler refuses the lane code, gjm_eval_build_scalar) */
#include "optics/gjm_pade_lanes.h"
#endif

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

#ifndef GJM_EVAL_SCALAR_ONLY
/* ---- GJ_LANES cases per work-item (lanes), the same buffers ---- */

/* The inputs of work-item get_global_id(0): cases [base, base + GJ_LANES). A full group
 * is read as 18 (resp. 1) contiguous vectors and transposed in registers
 * (lcm3_load18_block); the last, partial group case by case, its lanes past n repeating
 * case n - 1 (computed, not stored). */
typedef struct {
    uint base, count;      /* first case, lanes to store */
    uint idx[GJ_LANES];    /* partial group: the case of each lane */
} lanes_group;

GJL_INLINE lanes_group lanes_group_of(uint n)
{
    lanes_group g;
    g.base = (uint)get_global_id(0) * GJ_LANES;
    g.count = g.base < n ? min(n - g.base, (uint)GJ_LANES) : 0u;
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        g.idx[j] = min(g.base + (uint)j, n - 1);
    return g;
}

GJL_INLINE void lanes_load(const lanes_group *g, global const real *coefs, global const real *l, lgjm_coefs *k,
                          lreal *lv)
{
    lcmat3 m;
    if (g->count == GJ_LANES) {
        m = lcm3_load18_block(coefs + 18 * g->base);
        *lv = l_load(0, l + g->base);
    } else {
        m = lcm3_load18(coefs, g->idx);
        real t[GJ_LANES];
        GJ_UNROLL
        for (int j = 0; j < GJ_LANES; ++j)
            t[j] = l[g->idx[j]];
        *lv = l_load(0, t);
    }
    GJ_UNROLL
    for (int j = 0; j < 9; ++j)
        k->c[j] = m.m[j];
}

GJL_INLINE void lanes_store(const lanes_group *g, global real *x, lcmat3 m)
{
    if (g->count == GJ_LANES)
        lcm3_store18_block(x + 18 * g->base, m);
    else
        lcm3_store18(x, g->idx, g->count, m);
}

/* X = exp(i l Gamma(coefs)), closed form on lanes (gjm_lanes.h) */
kernel void gjm_eval_closed_lanes(global const real *coefs, global const real *l, global real *x, uint n)
{
    lanes_group g = lanes_group_of(n);
    if (g.count == 0)
        return;
    lgjm_coefs k;
    lreal lv;
    lanes_load(&g, coefs, l, &k, &lv);
    lanes_store(&g, x, lgjm_eval(k, lv));
}

/* X = exp(i l Gamma(coefs)), scaling and squaring on lanes (gjm_pade_lanes.h) */
kernel void gjm_eval_pade_lanes(global const real *coefs, global const real *l, global real *x, uint n)
{
    lanes_group g = lanes_group_of(n);
    if (g.count == 0)
        return;
    lgjm_coefs k;
    lreal lv;
    lanes_load(&g, coefs, l, &k, &lv);
    lanes_store(&g, x, lgjm_pade_eval(k, lv));
}
#endif /* GJM_EVAL_SCALAR_ONLY */
