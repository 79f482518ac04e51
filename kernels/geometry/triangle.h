/* Watertight ray-triangle intersection (Woop, Benthin & Wald 2013, "Watertight
 * Ray/Triangle Intersection", JCGT 2(1)), float only.
 *
 * The ray is turned into a shear/scale transform once (gj_ray_shear_make) that
 * maps it to the +z axis from the origin; each vertex is transformed on its own
 * and the 2D edge functions U, V, W are evaluated on the transformed vertices.
 * A vertex shared by two triangles is transformed to the same floats in both, and
 * an edge's function is exactly negated in the neighbour, so a ray can never
 * pass between triangles that share an edge.
 *
 * Ties (an edge function exactly 0: the ray meets an edge or a vertex) follow a
 * top-left fill rule instead of the paper's double-precision fallback: the zero
 * counts as inside iff the inside-on-the-left edge direction (ex, ey) has
 * ey > 0, or ey == 0 and ex > 0. That is the sign a symbolic perturbation of the
 * ray by (-1, eta) in the sheared plane gives, so a ray through a shared edge or
 * vertex of a closed mesh hits exactly one of the triangles around it.
 *
 * Ghost hits: for a nearly degenerate triangle (a sliver, or three nearly
 * collinear points) U, V, W are all rounding noise wherever the ray passes
 * close to the triangle's supporting line, so they can agree in sign and report
 * a "hit" far from the triangle. An accepted hit is therefore also required to
 * lie in the triangle's bounding box widened by the ray's tolerance `eps`
 * (computed only for accepted hits, so it costs little).
 *
 * No backface culling. Valid hits have tmin < t < tmax. */
#ifndef GJ_TRIANGLE_H
#define GJ_TRIANGLE_H

#include "compat.h"

/* The products below must not be fused into FMAs: the exact negation of an
 * edge function between neighbouring triangles needs every product rounded the
 * same way. The pragma is scoped to the function bodies (C99 6.10.6 block
 * scope), so code that includes this header keeps its own contraction setting. */

typedef struct gj_ray_shear {
    float3 org;
    /* column j: how coordinate j of (vertex - org) enters the sheared (x, y, z):
     * column kx = (1,0,0), ky = (0,1,0), kz = (-Sx, -Sy, Sz) (paper, sec. 3). */
    float3 c0, c1, c2;
    float3 dir;
    float eps; /* absolute tolerance of the hit-point bounds check (world units) */
    /* the same in the permuted form of triangle4.h: the axes kx, ky, kz, the
     * origin's coordinates along them, -Sx, -Sy, Sz */
    int kx, ky, kz;
    float okx, oky, okz, msx, msy, sz;
} gj_ray_shear;

/* v[k] for k in 0..2, by bit masks: no branch, and the bits of v[k] exactly. */
GJ_INLINE float gj_pick3(float3 v, int k)
{
    int3 b = as_int3(v) & ((int3)(0, 1, 2) == (int3)(k));
    return as_float(b.x | b.y | b.z);
}

/* eps must cover the rounding of the test and of org + t dir: about 4 ulp of the
 * largest coordinate magnitude involved (gj_bvh_ray_eps in bvh_traverse.h).
 * The choices are made with integer arithmetic and bit masks rather than
 * selects, which the compiler may turn into branches that incoherent rays
 * mispredict; the results are those of the plain formulation bit for bit
 * (tests/kernels/bvh_test.cl keeps it as the reference). */
GJ_INLINE gj_ray_shear gj_ray_shear_make(float3 org, float3 dir, float eps)
{
    float3 ad = fabs(dir);
    /* kz = dimension of the largest |dir| component (the first on ties); kx, ky
     * the next ones cyclically */
    int xy = ad.x >= ad.y, xz = ad.x >= ad.z, yz = ad.y >= ad.z;
    int kz = 2 - 2 * (xy & xz) - ((xy ^ 1) & yz);
    int kx = kz + 1 - 3 * (kz == 2);
    int ky = kx + 1 - 3 * (kx == 2);
    /* keep the winding: swap kx, ky when looking down -z */
    int swap = -(gj_pick3(dir, kz) < 0.0f) & (kx ^ ky);
    kx ^= swap;
    ky ^= swap;
    float sz = gj_pick3(1.0f / dir, kz); /* = 1 / dz: both correctly rounded */
    float sx = gj_pick3(dir, kx) * sz, sy = gj_pick3(dir, ky) * sz;
    int3 ex = as_int3((float3)(1.0f, 0.0f, 0.0f)), ey = as_int3((float3)(0.0f, 1.0f, 0.0f));
    int3 ez = as_int3((float3)(-sx, -sy, sz));
    /* column j = ex if j == kx, ey if j == ky, ez if j == kz */
    gj_ray_shear r;
    r.org = org;
    r.dir = dir;
    r.eps = eps;
    r.c0 = as_float3((ex & -(int3)(kx == 0)) | (ey & -(int3)(ky == 0)) | (ez & -(int3)(kz == 0)));
    r.c1 = as_float3((ex & -(int3)(kx == 1)) | (ey & -(int3)(ky == 1)) | (ez & -(int3)(kz == 1)));
    r.c2 = as_float3((ex & -(int3)(kx == 2)) | (ey & -(int3)(ky == 2)) | (ez & -(int3)(kz == 2)));
    r.kx = kx;
    r.ky = ky;
    r.kz = kz;
    r.okx = gj_pick3(org, kx);
    r.oky = gj_pick3(org, ky);
    r.okz = gj_pick3(org, kz);
    r.msx = -sx;
    r.msy = -sy;
    r.sz = sz;
    return r;
}

/* (p[kx] - Sx p[kz], p[ky] - Sy p[kz], Sz p[kz]) for p = v - org. The products
 * with 0 and 1 are exact, so this rounds exactly like the paper's formula. */
GJ_INLINE float3 gj_shear_vertex(const gj_ray_shear *r, float3 v)
{
#pragma OPENCL FP_CONTRACT OFF
    float3 p = v - r->org;
    return p.x * r->c0 + p.y * r->c1 + p.z * r->c2;
}

/* Top-left tie rule for an edge function that is exactly 0; (ex, ey) is the edge
 * direction with the inside on its left. */
GJ_INLINE int gj_edge_owns_tie(float ex, float ey)
{
    return ey > 0.0f || (ey == 0.0f && ex > 0.0f);
}

/* Returns 1 and sets *t, *b1, *b2 (barycentrics of v1 and v2) on a hit with
 * tmin < t < tmax. */
GJ_INLINE int gj_triangle_intersect(const gj_ray_shear *r, float3 v0, float3 v1, float3 v2,
                                        float tmin, float tmax, float *t, float *b1, float *b2)
{
#pragma OPENCL FP_CONTRACT OFF
    float3 A = gj_shear_vertex(r, v0);
    float3 B = gj_shear_vertex(r, v1);
    float3 C = gj_shear_vertex(r, v2);
    /* scaled barycentrics: U for v0, V for v1, W for v2 (paper, eq. 5) */
    float U = C.x * B.y - C.y * B.x;
    float V = A.x * C.y - A.y * C.x;
    float W = B.x * A.y - B.y * A.x;
    if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f)) return 0;
    float det = U + V + W;
    if (det == 0.0f) return 0;
    if (U == 0.0f || V == 0.0f || W == 0.0f) {
        /* the ray meets an edge or a vertex exactly: inside-left edge directions
         * are C->B (U), A->C (V), B->A (W) for det > 0, reversed for det < 0 */
        float s = det > 0.0f ? 1.0f : -1.0f;
        if (U == 0.0f && !gj_edge_owns_tie(s * (B.x - C.x), s * (B.y - C.y))) return 0;
        if (V == 0.0f && !gj_edge_owns_tie(s * (C.x - A.x), s * (C.y - A.y))) return 0;
        if (W == 0.0f && !gj_edge_owns_tie(s * (A.x - B.x), s * (A.y - B.y))) return 0;
    }
    float T = U * A.z + V * B.z + W * C.z;
    /* compare T / det with (tmin, tmax) without dividing */
    float sT = det < 0.0f ? -T : T;
    float adet = fabs(det);
    if (!(sT > tmin * adet) || !(sT < tmax * adet)) return 0;
    float inv = 1.0f / det;
    float th = T * inv;
    float3 P = r->org + th * r->dir;
    float3 lo = fmin(fmin(v0, v1), v2) - r->eps, hi = fmax(fmax(v0, v1), v2) + r->eps;
    if (any(P < lo) || any(P > hi)) return 0; /* a ghost hit of a degenerate triangle */
    *t = th;
    *b1 = V * inv;
    *b2 = W * inv;
    return 1;
}

#endif
