/* Test and tool kernels for generalized Jones matrices. The program is built at one lane
 * width (math/real.h, -DGJ_LANES, host/tools/gjm/eval.c):
 *  - GJ_LANES = 1: one case per work-item, the closed form exactly as the renderer runs it
 *    (gjm_eval_closed, gjm_expi_closed), the Pade peer (gjm_eval_pade, gjm_expi_pade), the
 *    construction of Gamma and the elementary functions;
 *  - GJ_LANES = N > 1: N cases per work-item, the same headers on lanes
 *    (gjm_eval_closed_lanes, gjm_eval_pade_lanes).
 * Buffers hold `real` (float, or double with -DGJ_DOUBLE=1), the same at every width:
 *   coefs: 18 per case (9 complex coefficients, gjm.h order, [re, im]),
 *   mats:  18 per case (a row-major 3x3 complex matrix), l: 1 per case. */
#include "optics/gjm.h"
#include "optics/gjm_pade.h"

GJ_INLINE gjm_coefs coefs_of(cmat3 m)
{
    gjm_coefs k;
    GJ_CM3_EACH(j) k.c[j] = m.m[j];
    return k;
}

#if GJ_LANES == 1
GJ_INLINE cmat3 load_cmat3(global const real *p)
{
    cmat3 m;
    GJ_CM3_EACH(k) m.m[k] = cx(p[2 * k], p[2 * k + 1]);
    return m;
}

GJ_INLINE void store_cmat3(global real *p, cmat3 m)
{
    GJ_CM3_EACH(k) {
        p[2 * k] = m.m[k].x;
        p[2 * k + 1] = m.m[k].y;
    }
}

/* exp(i l M) for a general M by scaling and squaring (the oracle for gjm_expi_closed) */
GJ_INLINE cmat3 gjm_pade_expi(cmat3 a, real l)
{
    cplx g = cx_scale(cm3_trace(a), R(1.0) / R(3.0));
    return gjm_pade_exp_traceless(g, cm3_add_diag(a, cx_neg(g)), l);
}

/* One case per work-item: out[i] = F(in[i], l[i]), with p = the case's 18 inputs, li its l */
#define GJM_CASE_KERNEL(name, F)                                                                              \
    kernel void name(global const real *in, global const real *l, global real *out, uint n)                  \
    {                                                                                                         \
        uint i = get_global_id(0);                                                                            \
        if (i < n) {                                                                                          \
            cmat3 p = load_cmat3(in + 18 * i);                                                                \
            real li = l[i];                                                                                   \
            (void)li;                                                                                         \
            store_cmat3(out + 18 * i, F);                                                                     \
        }                                                                                                     \
    }

/* X = exp(i l Gamma(coefs)): closed form (gjm.h), scaling and squaring (gjm_pade.h) */
GJM_CASE_KERNEL(gjm_eval_closed, gjm_eval(coefs_of(p), li))
GJM_CASE_KERNEL(gjm_eval_pade, gjm_pade_eval(coefs_of(p), li))
/* X = exp(i l M) for a general M (any trace): closed form, scaling and squaring */
GJM_CASE_KERNEL(gjm_expi_closed, gjm_expi(p, li))
GJM_CASE_KERNEL(gjm_expi_pade, gjm_pade_expi(p, li))
/* Gamma = g I + A from the coefficients (eq. 7-8), to check the construction (l unused) */
GJM_CASE_KERNEL(gjm_gamma_of, gjm_gamma(coefs_of(p)))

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

#else /* GJ_LANES cases per work-item */

/* The matrices of lanes [0, GJ_LANES) from row-major [re, im] arrays of 18 reals per
 * matrix at p + 18 * idx[j] (the one-case kernels' layout), through a private transpose. */
GJ_INLINE cmat3 load18(global const real *p, const uint *idx)
{
    real t[18][GJ_LANES];
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        GJ_UNROLL
        for (int c = 0; c < 18; ++c)
            t[c][j] = p[18 * idx[j] + c];
    cmat3 m;
    GJ_CM3_EACH(k) m.m[k] = cx(l_load(0, t[2 * k]), l_load(0, t[2 * k + 1]));
    return m;
}

GJ_INLINE void store18(global real *p, const uint *idx, uint count, cmat3 m)
{
    real t[18][GJ_LANES];
    GJ_CM3_EACH(k) {
        l_store(m.m[k].x, 0, t[2 * k]);
        l_store(m.m[k].y, 0, t[2 * k + 1]);
    }
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        if ((uint)j < count)
            GJ_UNROLL
            for (int c = 0; c < 18; ++c)
                p[18 * idx[j] + c] = t[c][j];
}

/* The same for a full group of consecutive matrices p[0 .. 18 * GJ_LANES): 18 contiguous
 * vector loads, the transpose on private copies at constant offsets (which the compiler
 * turns into register shuffles; load + store 26 -> 6.7 ns per exponential against the
 * case-by-case loads). 32 lanes: two 16-lane transposes (the 32-wide one compiled to ~3x
 * the shuffles and spills). */
#if GJ_LANES == 32
#define GJ_BLOCK 16
typedef lhalf lblock;
#else
#define GJ_BLOCK GJ_LANES
typedef lreal lblock;
#endif
#define l_load_block GJ_PASTE(vload, GJ_BLOCK)
#define l_store_block GJ_PASTE(vstore, GJ_BLOCK)

GJ_INLINE void load18_block_part(global const real *p, lblock re[9], lblock im[9])
{
    real t[18 * GJ_BLOCK];
    GJ_UNROLL
    for (int r = 0; r < 18; ++r)
        l_store_block(l_load_block(r, p), r, t);
    GJ_CM3_EACH(k) {
        real a[GJ_BLOCK], b[GJ_BLOCK];
        GJ_UNROLL
        for (int j = 0; j < GJ_BLOCK; ++j) {
            a[j] = t[18 * j + 2 * k];
            b[j] = t[18 * j + 2 * k + 1];
        }
        re[k] = l_load_block(0, a);
        im[k] = l_load_block(0, b);
    }
}

GJ_INLINE void store18_block_part(global real *p, const lblock re[9], const lblock im[9])
{
    real t[18 * GJ_BLOCK];
    GJ_CM3_EACH(k) {
        real a[GJ_BLOCK], b[GJ_BLOCK];
        l_store_block(re[k], 0, a);
        l_store_block(im[k], 0, b);
        GJ_UNROLL
        for (int j = 0; j < GJ_BLOCK; ++j) {
            t[18 * j + 2 * k] = a[j];
            t[18 * j + 2 * k + 1] = b[j];
        }
    }
    GJ_UNROLL
    for (int r = 0; r < 18; ++r)
        l_store_block(l_load_block(r, t), r, p);
}

GJ_INLINE cmat3 load18_block(global const real *p)
{
    lblock re[9], im[9];
    load18_block_part(p, re, im);
    cmat3 m;
#if GJ_LANES == 32
    lblock re1[9], im1[9];
    load18_block_part(p + 18 * 16, re1, im1);
    GJ_CM3_EACH(k) m.m[k] = cx(GJ_CAT16(re[k], re1[k]), GJ_CAT16(im[k], im1[k]));
#else
    GJ_CM3_EACH(k) m.m[k] = cx(re[k], im[k]);
#endif
    return m;
}

GJ_INLINE void store18_block(global real *p, cmat3 m)
{
    lblock re[9], im[9];
#if GJ_LANES == 32
    lblock re1[9], im1[9];
    GJ_CM3_EACH(k) {
        re[k] = m.m[k].x.lo;
        im[k] = m.m[k].y.lo;
        re1[k] = m.m[k].x.hi;
        im1[k] = m.m[k].y.hi;
    }
    store18_block_part(p + 18 * 16, re1, im1);
#else
    GJ_CM3_EACH(k) {
        re[k] = m.m[k].x;
        im[k] = m.m[k].y;
    }
#endif
    store18_block_part(p, re, im);
}

/* The inputs of work-item get_global_id(0): cases [base, base + GJ_LANES). A full group
 * is read as 18 (resp. 1) contiguous vectors and transposed in registers (load18_block);
 * the last, partial group case by case, its lanes past n repeating case n - 1 (computed,
 * not stored). */
typedef struct {
    uint base, count;      /* first case, lanes to store */
    uint idx[GJ_LANES];    /* partial group: the case of each lane */
} lanes_group;

GJ_INLINE lanes_group lanes_group_of(uint n)
{
    lanes_group g;
    g.base = (uint)get_global_id(0) * GJ_LANES;
    g.count = g.base < n ? min(n - g.base, (uint)GJ_LANES) : 0u;
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        g.idx[j] = min(g.base + (uint)j, n - 1);
    return g;
}

GJ_INLINE void lanes_load(const lanes_group *g, global const real *coefs, global const real *l, gjm_coefs *k,
                          lreal *lv)
{
    if (g->count == GJ_LANES) {
        *k = coefs_of(load18_block(coefs + 18 * g->base));
        *lv = l_load(0, l + g->base);
    } else {
        *k = coefs_of(load18(coefs, g->idx));
        real t[GJ_LANES];
        GJ_UNROLL
        for (int j = 0; j < GJ_LANES; ++j)
            t[j] = l[g->idx[j]];
        *lv = l_load(0, t);
    }
}

GJ_INLINE void lanes_store(const lanes_group *g, global real *x, cmat3 m)
{
    if (g->count == GJ_LANES)
        store18_block(x + 18 * g->base, m);
    else
        store18(x, g->idx, g->count, m);
}

/* GJ_LANES cases per work-item: X = exp(i l Gamma(coefs)) by F, the same buffers */
#define GJM_LANES_KERNEL(name, F)                                                                             \
    kernel void name(global const real *coefs, global const real *l, global real *x, uint n)                 \
    {                                                                                                         \
        lanes_group g = lanes_group_of(n);                                                                    \
        if (g.count == 0)                                                                                     \
            return;                                                                                           \
        gjm_coefs k;                                                                                          \
        lreal lv;                                                                                             \
        lanes_load(&g, coefs, l, &k, &lv);                                                                    \
        lanes_store(&g, x, F(k, lv));                                                                         \
    }

GJM_LANES_KERNEL(gjm_eval_closed_lanes, gjm_eval)
GJM_LANES_KERNEL(gjm_eval_pade_lanes, gjm_pade_eval)
#endif
