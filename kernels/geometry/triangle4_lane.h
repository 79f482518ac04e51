/* One lane of a triangle4 group (triangle4.h) against one ray, with scalar
 * arithmetic: for GPUs, whose work-items are scalar, so that the float4 test of
 * triangle4.h would cost four times its registers for nothing.
 *
 * The operations are those of gj_triangle4_intersect on that lane, in the same
 * order, with the same roundings (the permuted shear of five products per
 * vertex, no FMA contraction), hence those of gj_triangle_intersect bit for
 * bit (triangle4.h explains why; tests/test_cl_bvh.c checks it lane by lane).
 * Called with the closest hit so far as tmax, as the scalar loop was, so no
 * replay is needed. The vertices are read from global memory where they are
 * used: the three coordinates of each vertex on the ray's axes first, the
 * others only for the ghost-hit check of a hit. */
#ifndef GJ_TRIANGLE4_LANE_H
#define GJ_TRIANGLE4_LANE_H

#include "compat.h"
#include "geometry/triangle.h"

/* 1 and *t, *b1, *b2 if lane `lane` of the group at gf (GJ_BVH_TRI4_FLOAT4S
 * float4, read as floats: coordinate a of vertex j at gf[4 (3 j + a) + lane];
 * lane may also count on into the following groups, 40 floats per group)
 * is hit with tmin < t < tmax. The caller skips padding lanes. */
GJ_FORCE_INLINE int gj_triangle4_lane_intersect(const gj_ray_shear *r, __global const float *gf, int lane, float tmin,
                                                float tmax, float *t, float *b1, float *b2)
{
#pragma OPENCL FP_CONTRACT OFF
    __global const float *p = gf;
    /* 32-bit indices from gf, not 64-bit pointers: fewer registers on GPUs */
    const int kx = 4 * r->kx + lane, ky = 4 * r->ky + lane, kz = 4 * r->kz + lane;
    const float msx = r->msx, msy = r->msy, sz = r->sz;
    float pk = p[kx] - r->okx, qk = p[ky] - r->oky, rk = p[kz] - r->okz, zp = pk * 0.0f, zq = qk * 0.0f;
    float Ax = (pk + rk * msx) + zq, Ay = (qk + rk * msy) + zp, Az = (rk * sz + zp) + zq;
    pk = p[12 + kx] - r->okx; qk = p[12 + ky] - r->oky; rk = p[12 + kz] - r->okz; zp = pk * 0.0f; zq = qk * 0.0f;
    float Bx = (pk + rk * msx) + zq, By = (qk + rk * msy) + zp, Bz = (rk * sz + zp) + zq;
    pk = p[24 + kx] - r->okx; qk = p[24 + ky] - r->oky; rk = p[24 + kz] - r->okz; zp = pk * 0.0f; zq = qk * 0.0f;
    float Cx = (pk + rk * msx) + zq, Cy = (qk + rk * msy) + zp, Cz = (rk * sz + zp) + zq;
    /* scaled barycentrics (Woop et al. 2013, eq. 5) */
    float U = Cx * By - Cy * Bx;
    float V = Ax * Cy - Ay * Cx;
    float W = Bx * Ay - By * Ax;
    if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f)) return 0;
    float det = U + V + W;
    if (det == 0.0f) return 0;
    if (U == 0.0f || V == 0.0f || W == 0.0f) { /* an edge or a vertex met exactly: the tie rule */
        float s = det > 0.0f ? 1.0f : -1.0f;
        if (U == 0.0f && !gj_edge_owns_tie(s * (Bx - Cx), s * (By - Cy))) return 0;
        if (V == 0.0f && !gj_edge_owns_tie(s * (Cx - Ax), s * (Cy - Ay))) return 0;
        if (W == 0.0f && !gj_edge_owns_tie(s * (Ax - Bx), s * (Ay - By))) return 0;
    }
    float T = U * Az + V * Bz + W * Cz;
    float sT = det < 0.0f ? -T : T;
    float adet = fabs(det);
    if (!(sT > tmin * adet) || !(sT < tmax * adet)) return 0;
    float inv = 1.0f / det;
    float th = T * inv;
    /* the ghost-hit check: the hit point inside the triangle's box widened by eps */
    float P = r->org.x + th * r->dir.x;
    if (P < fmin(fmin(p[0 + lane], p[12 + lane]), p[24 + lane]) - r->eps || P > fmax(fmax(p[0 + lane], p[12 + lane]), p[24 + lane]) + r->eps) return 0;
    P = r->org.y + th * r->dir.y;
    if (P < fmin(fmin(p[4 + lane], p[16 + lane]), p[28 + lane]) - r->eps || P > fmax(fmax(p[4 + lane], p[16 + lane]), p[28 + lane]) + r->eps) return 0;
    P = r->org.z + th * r->dir.z;
    if (P < fmin(fmin(p[8 + lane], p[20 + lane]), p[32 + lane]) - r->eps || P > fmax(fmax(p[8 + lane], p[20 + lane]), p[32 + lane]) + r->eps) return 0;
    *t = th;
    *b1 = V * inv;
    *b2 = W * inv;
    return 1;
}

#endif
