/* Four triangles against one ray at once: the watertight test of triangle.h
 * (gj_triangle_intersect) evaluated lane by lane with float4 arithmetic, on
 * triangles stored in structure-of-arrays groups of four (the "triangle4"
 * leaves of Embree's BVH4, here without precomputed edges: the watertight test
 * needs the vertices themselves).
 *
 * A group is GJ_BVH_TRI4_FLOAT4S float4 (160 bytes, bvh_node.h), written by
 * gj_bvh_pack_traversal (host/geometry/bvh.c):
 *   g[0..2] = x, y, z of v0 of the four lanes, g[3..5] of v1, g[6..8] of v2,
 *   g[9]    = as int4: the leaf-order triangle index of each lane, -1 for a
 *             padding lane (its vertices are all 0, a point, which never hits;
 *             the index masks it out all the same).
 *
 * Every lane performs the very operations of gj_triangle_intersect on its
 * triangle, in the same order, with the same roundings (no FMA contraction,
 * correctly rounded division on both paths since the kernels are built without
 * -cl-fast-relaxed-math), so each lane's hit/miss, t, b1 and b2 are bit for bit
 * the scalar test's (tests/test_cl_bvh.c checks it lane by lane), and the
 * watertightness argument of triangle.h holds unchanged. Comparisons keep the
 * scalar test's polarity (a lane is rejected by `P < lo`, not kept by
 * `P >= lo`), so NaN behaves as there too.
 *
 * The scalar test is called with the closest hit so far as tmax, which shrinks
 * after every accepted triangle. Here all four lanes are tested against the
 * group's incoming tmax; the caller then replays the sequential order over the
 * lanes that passed (gj_bvh_trace in bvh_traverse.h): the bound T / det < tmax is
 * evaluated as sT < tmax |det|, which is monotone in tmax, so a lane that fails
 * with the incoming tmax also fails with any smaller one, and the replay sees
 * exactly the triangles the sequential loop would accept. */
#ifndef GJ_TRIANGLE4_H
#define GJ_TRIANGLE4_H

#include "compat.h"
#include "geometry/triangle.h"

/* Per-lane results of gj_triangle4_intersect. */
typedef struct gj_tri4_hits {
    float4 t, b1, b2; /* as gj_triangle_intersect's *t, *b1, *b2 (defined where `hit` is set) */
    float4 st, adet;  /* sT and |det| of the scalar test, for the replay against a smaller tmax */
} gj_tri4_hits;

/* Top-left tie rule of gj_edge_owns_tie, per lane. */
GJ_INLINE int4 gj_edge_owns_tie4(float4 ex, float4 ey)
{
    return (ey > 0.0f) | ((ey == 0.0f) & (ex > 0.0f));
}

/* Mask (-1 per lane) of the lanes of group g that gj_triangle_intersect(r, ...,
 * tmin, tmax) would accept; fills *h for them. */
GJ_INLINE int4 gj_triangle4_intersect(const gj_ray_shear *r, __global const float4 *g, float tmin, float tmax,
                                          gj_tri4_hits *h)
{
#pragma OPENCL FP_CONTRACT OFF
    /* gj_shear_vertex on four vertices. There each sheared coordinate is the
     * sum, in axis order, of pk = p[kx] (times 1), a zero (p[ky] or p[kx] times
     * 0) and a product with rk = p[kz]; whatever the order, that sum rounds to
     * (pk + product) + zero bit for bit: the zero only settles the sign of an
     * exact zero result (-0 iff all terms are -0) and is NaN exactly when the
     * original has a NaN term. So, with qk = p[ky]:
     *   x = (pk + rk (-Sx)) + qk 0,  y = (qk + rk (-Sy)) + pk 0,
     *   z = (rk Sz + pk 0) + qk 0,
     * five products per vertex instead of nine. */
    const float msx = r->msx, msy = r->msy, sz = r->sz;
    /* the group's coordinates along kx, ky, kz, through one pointer per axis: written as
     * g[3 * v + k] the x86 back end hoisted nine per-ray address offsets out of the traversal
     * loop and spilled them, then rebuilt nine pointers at every leaf (160 kernel instructions
     * per sample more on glass_metal, bench/kernel_instructions.sh) */
    __global const float4 *gx = g + r->kx, *gy = g + r->ky, *gz = g + r->kz;
    float4 pk = gx[0] - r->okx, qk = gy[0] - r->oky, rk = gz[0] - r->okz, zp = pk * 0.0f, zq = qk * 0.0f;
    float4 Ax = (pk + rk * msx) + zq, Ay = (qk + rk * msy) + zp, Az = (rk * sz + zp) + zq;
    pk = gx[3] - r->okx; qk = gy[3] - r->oky; rk = gz[3] - r->okz; zp = pk * 0.0f; zq = qk * 0.0f;
    float4 Bx = (pk + rk * msx) + zq, By = (qk + rk * msy) + zp, Bz = (rk * sz + zp) + zq;
    pk = gx[6] - r->okx; qk = gy[6] - r->oky; rk = gz[6] - r->okz; zp = pk * 0.0f; zq = qk * 0.0f;
    float4 Cx = (pk + rk * msx) + zq, Cy = (qk + rk * msy) + zp, Cz = (rk * sz + zp) + zq;
    /* scaled barycentrics (Woop et al. 2013, eq. 5) */
    float4 U = Cx * By - Cy * Bx;
    float4 V = Ax * Cy - Ay * Cx;
    float4 W = Bx * Ay - By * Ax;
    int4 neg = (U < 0.0f) | (V < 0.0f) | (W < 0.0f), pos = (U > 0.0f) | (V > 0.0f) | (W > 0.0f);
    float4 det = U + V + W;
    int4 ok = ~(neg & pos) & (det != 0.0f) & (as_int4(g[9]) >= 0);
    int4 zero = ok & ((U == 0.0f) | (V == 0.0f) | (W == 0.0f));
    if (any(zero)) { /* an edge or a vertex met exactly: the tie rule, as in triangle.h */
        float4 s = select((float4)(-1.0f), (float4)(1.0f), det > 0.0f);
        ok &= ~(U == 0.0f) | gj_edge_owns_tie4(s * (Bx - Cx), s * (By - Cy));
        ok &= ~(V == 0.0f) | gj_edge_owns_tie4(s * (Cx - Ax), s * (Cy - Ay));
        ok &= ~(W == 0.0f) | gj_edge_owns_tie4(s * (Ax - Bx), s * (Ay - By));
    }
    float4 T = U * Az + V * Bz + W * Cz;
    float4 sT = select(T, -T, det < 0.0f);
    float4 adet = fabs(det);
    ok &= (sT > tmin * adet) & (sT < tmax * adet);
    if (!any(ok)) return ok;
    float4 inv = 1.0f / det;
    float4 th = T * inv;
    /* the ghost-hit check: the hit point inside the triangle's box widened by eps */
    float4 lo = fmin(fmin(g[0], g[3]), g[6]) - r->eps, hi = fmax(fmax(g[0], g[3]), g[6]) + r->eps;
    float4 P = r->org.x + th * r->dir.x;
    int4 out = (P < lo) | (P > hi);
    lo = fmin(fmin(g[1], g[4]), g[7]) - r->eps; hi = fmax(fmax(g[1], g[4]), g[7]) + r->eps;
    P = r->org.y + th * r->dir.y;
    out |= (P < lo) | (P > hi);
    lo = fmin(fmin(g[2], g[5]), g[8]) - r->eps; hi = fmax(fmax(g[2], g[5]), g[8]) + r->eps;
    P = r->org.z + th * r->dir.z;
    out |= (P < lo) | (P > hi);
    ok &= ~out;
    h->t = th;
    h->b1 = V * inv;
    h->b2 = W * inv;
    h->st = sT;
    h->adet = adet;
    return ok;
}

#endif
