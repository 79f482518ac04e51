/* 3x3 complex matrices on lanes (real_lanes.h): lcmat3 holds GJ_LANES row-major matrices
 * entry by entry (m[3*row + col] an lcplx), the operations of cmat3.h that the GJM and
 * its Pade peer use, with the same operations as the scalar ones. */
#ifndef GJ_MATH_CMAT3_LANES_H
#define GJ_MATH_CMAT3_LANES_H

#include "math/complex_lanes.h"

typedef struct {
    lcplx m[9];
} lcmat3;

GJL_INLINE lcmat3 lcm3_zero(void)
{
    lcmat3 r;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        r.m[k] = lc_zero();
    return r;
}

GJL_INLINE lcmat3 lcm3_sel(lmask c, lcmat3 t, lcmat3 f)
{
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        t.m[k] = lc_sel(c, t.m[k], f.m[k]);
    return t;
}

GJL_INLINE lcmat3 lcm3_add(lcmat3 a, lcmat3 b)
{
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        a.m[k] = lc_add(a.m[k], b.m[k]);
    return a;
}

GJL_INLINE lcmat3 lcm3_sub(lcmat3 a, lcmat3 b)
{
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        a.m[k] = lc_sub(a.m[k], b.m[k]);
    return a;
}

GJL_INLINE lcmat3 lcm3_add_diag(lcmat3 a, lcplx s)
{
    a.m[0] = lc_add(a.m[0], s);
    a.m[4] = lc_add(a.m[4], s);
    a.m[8] = lc_add(a.m[8], s);
    return a;
}

GJL_INLINE lcmat3 lcm3_scale(lcmat3 a, lreal s)
{
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        a.m[k] = lc_scale(a.m[k], s);
    return a;
}

GJL_INLINE lcmat3 lcm3_cscale(lcmat3 a, lcplx s)
{
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        a.m[k] = lc_mul(a.m[k], s);
    return a;
}

/* cm3_mul: separately rounded products */
GJL_INLINE lcmat3 lcm3_mul(lcmat3 a, lcmat3 b)
{
    lcmat3 r;
    GJ_UNROLL
    for (int i = 0; i < 3; ++i)
        GJ_UNROLL
        for (int j = 0; j < 3; ++j) {
            lcplx s = lc_mul(a.m[3 * i], b.m[j]);
            s = lc_madd(a.m[3 * i + 1], b.m[3 + j], s);
            s = lc_madd(a.m[3 * i + 2], b.m[6 + j], s);
            r.m[3 * i + j] = s;
        }
    return r;
}

/* cm3_mul_fma: each part a chain of six fma */
GJL_INLINE lcmat3 lcm3_mul_fma(lcmat3 a, lcmat3 b)
{
    lcmat3 r;
    GJ_UNROLL
    for (int i = 0; i < 3; ++i)
        GJ_UNROLL
        for (int j = 0; j < 3; ++j) {
            lreal re = l_bc(R(0.0)), im = l_bc(R(0.0));
            GJ_UNROLL
            for (int k = 0; k < 3; ++k) {
                lcplx x = a.m[3 * i + k], y = b.m[3 * k + j];
                re = l_fma(x.x, y.x, re);
                re = l_fma(-x.y, y.y, re);
                im = l_fma(x.x, y.y, im);
                im = l_fma(x.y, y.x, im);
            }
            r.m[3 * i + j] = lc(re, im);
        }
    return r;
}

/* cm3_inverse: adjugate over the determinant */
GJL_INLINE lcmat3 lcm3_inverse(lcmat3 a)
{
    lcmat3 adj;
    GJ_UNROLL
    for (int i = 0; i < 3; ++i)
        GJ_UNROLL
        for (int j = 0; j < 3; ++j) {
            int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            adj.m[3 * i + j] = lc_sub(lc_mul(a.m[3 * r0 + c0], a.m[3 * r1 + c1]),
                                      lc_mul(a.m[3 * r0 + c1], a.m[3 * r1 + c0]));
        }
    lcplx det = lc_add(lc_add(lc_mul(a.m[0], adj.m[0]), lc_mul(a.m[1], adj.m[3])), lc_mul(a.m[2], adj.m[6]));
    return lcm3_cscale(adj, lc_div(lc_one(), det));
}

/* Load / store the matrices of lanes [0, GJ_LANES) from row-major [re, im] arrays of 18
 * reals per matrix at p + 18 * idx[j] (the scalar kernels' layout), through a private
 * transpose. */
GJL_INLINE lcmat3 lcm3_load18(global const real *p, const uint *idx)
{
    real t[18][GJ_LANES];
    GJ_UNROLL
    for (int j = 0; j < GJ_LANES; ++j)
        GJ_UNROLL
        for (int c = 0; c < 18; ++c)
            t[c][j] = p[18 * idx[j] + c];
    lcmat3 m;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        m.m[k] = lc(l_load(0, t[2 * k]), l_load(0, t[2 * k + 1]));
    return m;
}

/* The same for a full group of consecutive matrices p[0 .. 18 * GJ_LANES): 18 contiguous
 * vector loads, the transpose on private copies at constant offsets (which the compiler
 * turns into register shuffles). 32 lanes: two 16-lane transposes (the 32-wide one
 * compiled to ~3x the shuffles and spills). */
#if GJ_LANES == 32
GJL_INLINE void lcm3_load18_half(global const real *p, lhalf re[9], lhalf im[9])
{
    real t[18 * 16];
    GJ_UNROLL
    for (int r = 0; r < 18; ++r)
        vstore16(vload16(r, p), r, t);
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
        real a[16], b[16];
        GJ_UNROLL
        for (int j = 0; j < 16; ++j) {
            a[j] = t[18 * j + 2 * k];
            b[j] = t[18 * j + 2 * k + 1];
        }
        re[k] = vload16(0, a);
        im[k] = vload16(0, b);
    }
}

GJL_INLINE lcmat3 lcm3_load18_block(global const real *p)
{
    lhalf re0[9], im0[9], re1[9], im1[9];
    lcm3_load18_half(p, re0, im0);
    lcm3_load18_half(p + 18 * 16, re1, im1);
    lcmat3 m;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        m.m[k] = lc(GJL_CAT(re0[k], re1[k]), GJL_CAT(im0[k], im1[k]));
    return m;
}

GJL_INLINE void lcm3_store18_half(global real *p, const lhalf re[9], const lhalf im[9])
{
    real t[18 * 16];
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
        real a[16], b[16];
        vstore16(re[k], 0, a);
        vstore16(im[k], 0, b);
        GJ_UNROLL
        for (int j = 0; j < 16; ++j) {
            t[18 * j + 2 * k] = a[j];
            t[18 * j + 2 * k + 1] = b[j];
        }
    }
    GJ_UNROLL
    for (int r = 0; r < 18; ++r)
        vstore16(vload16(r, t), r, p);
}

GJL_INLINE void lcm3_store18_block(global real *p, lcmat3 m)
{
    lhalf re0[9], im0[9], re1[9], im1[9];
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
        re0[k] = m.m[k].x.lo;
        im0[k] = m.m[k].y.lo;
        re1[k] = m.m[k].x.hi;
        im1[k] = m.m[k].y.hi;
    }
    lcm3_store18_half(p, re0, im0);
    lcm3_store18_half(p + 18 * 16, re1, im1);
}
#else
GJL_INLINE lcmat3 lcm3_load18_block(global const real *p)
{
    real t[18 * GJ_LANES];
    GJ_UNROLL
    for (int r = 0; r < 18; ++r)
        l_store(l_load(r, p), r, t);
    lcmat3 m;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
        real re[GJ_LANES], im[GJ_LANES];
        GJ_UNROLL
        for (int j = 0; j < GJ_LANES; ++j) {
            re[j] = t[18 * j + 2 * k];
            im[j] = t[18 * j + 2 * k + 1];
        }
        m.m[k] = lc(l_load(0, re), l_load(0, im));
    }
    return m;
}

GJL_INLINE void lcm3_store18_block(global real *p, lcmat3 m)
{
    real t[18 * GJ_LANES];
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
        real re[GJ_LANES], im[GJ_LANES];
        l_store(m.m[k].x, 0, re);
        l_store(m.m[k].y, 0, im);
        GJ_UNROLL
        for (int j = 0; j < GJ_LANES; ++j) {
            t[18 * j + 2 * k] = re[j];
            t[18 * j + 2 * k + 1] = im[j];
        }
    }
    GJ_UNROLL
    for (int r = 0; r < 18; ++r)
        l_store(l_load(r, t), r, p);
}
#endif

GJL_INLINE void lcm3_store18(global real *p, const uint *idx, uint count, lcmat3 m)
{
    real t[18][GJ_LANES];
    GJ_UNROLL
    for (int k = 0; k < 9; ++k) {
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

#endif
