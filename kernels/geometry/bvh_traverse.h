/* Stack-based, ordered BVH traversal over the node layout of bvh_node.h and the
 * leaf-ordered triangles of host/bvh.h (gj_bvh_pack_triangles):
 *   tris[3 i + 0..2] = v0, v1, v2 of leaf-order triangle i (w unused).
 *
 * At an interior node both child boxes (one cache line) are slab-tested; the
 * nearer hit child is visited next and the other pushed with its entry
 * distance, which is skipped on pop when a closer hit has been found.
 *
 * Robust slab test (Ize 2013, "Robust BVH ray traversal", JCGT 2(2)): the exit
 * distance is scaled up by a few ulps so that rounding never culls a box the ray
 * touches. A zero direction component gives an infinite reciprocal; the near and
 * far planes are picked by the sign of the reciprocal (as in pbrt), so an origin
 * exactly on a slab plane gives 0 * inf = NaN only for that one plane, and
 * fmin/fmax drop it: that slab then does not constrain the ray (conservative).
 *
 * The watertight triangle test itself rounds: in the sheared frame its vertices
 * carry errors of about 2.5 ulp of |v - org| (Woop et al. 2013, sec. 4), so it
 * may report a hit that far outside the triangle, hence outside its leaf box.
 * It accepts hits within eps = 2^-21 (max|org| + max|scene bounds|) of the
 * triangle's box (gj_bvh_ray_eps); traversal widens every box by 2 eps so that
 * it never culls a hit the test accepts (or a ray through an edge on a box face
 * could leak between two leaves). Folded into two shifted copies of the
 * origin, the widening costs nothing per box. */
#ifndef GJ_BVH_TRAVERSE_H
#define GJ_BVH_TRAVERSE_H

#include "bvh_node.h"
#include "triangle.h"

typedef struct gj_hit {
    float t, u, v; /* distance; barycentrics of v1 and v2 */
    int prim;      /* leaf-order triangle index, -1 = miss */
} gj_hit;

/* 1 + 2 gamma_3 of Ize 2013 assumes correctly rounded division; OpenCL allows
 * 2.5 ulp for 1/x, so take 2^-20 (about 8 ulp). */
#define GJ_SLAB_TFAR_SCALE (1.0f + 0x1p-20f)

/* Entry distance of the box [lo - e, hi + e] if the ray overlaps it within
 * [tmin, tmax]; org_lo = org + e, org_hi = org - e. */
static inline int gj_slab(float4 lo, float4 hi, float3 org_lo, float3 org_hi, float3 inv, int3 neg, float tmin,
                          float tmax, float *tentry)
{
    float3 t0 = (lo.xyz - org_lo) * inv;
    float3 t1 = (hi.xyz - org_hi) * inv;
    float3 tn = select(t0, t1, neg);
    float3 tf = select(t1, t0, neg);
    float tnear = fmax(fmax(tn.x, tn.y), fmax(tn.z, tmin));
    float tfar = fmin(fmin(tf.x, tf.y), fmin(tf.z, tmax)) * GJ_SLAB_TFAR_SCALE;
    *tentry = tnear;
    return tnear <= tfar;
}

/* Tolerance of the hit-point check of gj_triangle_intersect for a ray from org,
 * from the scene bounds in the root node. */
static inline float gj_bvh_ray_eps(__global const gj_bvh_node *nodes, float3 org)
{
    __global const float4 *nf = (__global const float4 *)nodes;
    float3 ao = fabs(org), ab = fmax(fabs(nf[0].xyz), fabs(nf[1].xyz));
    return 0x1p-21f * (fmax(fmax(ao.x, ao.y), ao.z) + fmax(fmax(ab.x, ab.y), ab.z));
}

/* Shared body of the two queries; any != 0 stops at the first hit. */
static inline int gj_bvh_trace(__global const gj_bvh_node *nodes, __global const float4 *tris,
                               float3 org, float3 dir, float tmin, float tmax, int any, gj_hit *hit)
{
    __global const float4 *nf = (__global const float4 *)nodes;
    hit->t = tmax;
    hit->u = 0.0f;
    hit->v = 0.0f;
    hit->prim = -1;
    float4 lo = nf[0], hi = nf[1];
    if (as_int(hi.w) == 0 && as_int(lo.w) == 0) return 0; /* empty scene */
    float3 inv = 1.0f / dir;
    int3 neg = inv < 0.0f; /* sign of the reciprocal: -0 counts as negative */
    float eps = gj_bvh_ray_eps(nodes, org);
    float3 org_lo = org + 2.0f * eps, org_hi = org - 2.0f * eps;
    float tent;
    if (!gj_slab(lo, hi, org_lo, org_hi, inv, neg, tmin, tmax, &tent)) return 0;
    gj_ray_shear sh = gj_ray_shear_make(org, dir, eps);

    int stack[GJ_BVH_STACK_SIZE];
    float stack_t[GJ_BVH_STACK_SIZE];
    int sp = 0;
    float closest = tmax;
    int node = 0;
    for (;;) {
        int offset = as_int(nf[2 * node].w);
        int count = as_int(nf[2 * node + 1].w);
        if (count > 0) {
            for (int i = offset; i < offset + count; i++) {
                float t, b1, b2;
                if (gj_triangle_intersect(&sh, tris[3 * i].xyz, tris[3 * i + 1].xyz, tris[3 * i + 2].xyz,
                                          tmin, closest, &t, &b1, &b2)) {
                    closest = t;
                    hit->t = t;
                    hit->u = b1;
                    hit->v = b2;
                    hit->prim = i;
                    if (any) return 1;
                }
            }
        } else {
            float4 alo = nf[2 * offset], ahi = nf[2 * offset + 1];
            float4 blo = nf[2 * offset + 2], bhi = nf[2 * offset + 3];
            float ta, tb;
            int ha = gj_slab(alo, ahi, org_lo, org_hi, inv, neg, tmin, closest, &ta);
            int hb = gj_slab(blo, bhi, org_lo, org_hi, inv, neg, tmin, closest, &tb);
            if (ha && hb) {
                int near_first = ta <= tb;
                stack[sp] = near_first ? offset + 1 : offset;
                stack_t[sp] = near_first ? tb : ta;
                sp++;
                node = near_first ? offset : offset + 1;
                continue;
            }
            if (ha) { node = offset; continue; }
            if (hb) { node = offset + 1; continue; }
        }
        /* pop the next subtree that can still hold a closer hit */
        for (;;) {
            if (sp == 0) return hit->prim >= 0;
            sp--;
            if (stack_t[sp] <= closest * GJ_SLAB_TFAR_SCALE) break;
        }
        node = stack[sp];
    }
}

/* Closest hit with tmin < t < tmax; returns 1 and fills *hit, or 0 (hit->prim = -1). */
static inline int gj_bvh_closest(__global const gj_bvh_node *nodes, __global const float4 *tris,
                                 float3 org, float3 dir, float tmin, float tmax, gj_hit *hit)
{
    return gj_bvh_trace(nodes, tris, org, dir, tmin, tmax, 0, hit);
}

/* 1 if any triangle is hit with tmin < t < tmax (shadow rays). */
static inline int gj_bvh_any(__global const gj_bvh_node *nodes, __global const float4 *tris,
                             float3 org, float3 dir, float tmin, float tmax)
{
    gj_hit h;
    return gj_bvh_trace(nodes, tris, org, dir, tmin, tmax, 1, &h);
}

#endif
