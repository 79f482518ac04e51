/* Stack-based, ordered traversal of the 4-wide BVH of bvh_node.h, in the
 * traversal buffer of host/geometry/bvh.h (gj_bvh_pack_traversal): the nodes, followed
 * by the leaves' triangles in groups of four (triangle4.h); a leaf child's
 * offset is the float4 index of its first group in the buffer, its count the
 * number of groups.
 *
 * A step slab-tests the four child boxes of a node at once (float4), pushes the
 * children that are hit with their entry distances, nearest on top, and pops:
 * entries farther than the closest hit so far are skipped, leaves are
 * intersected four triangles at a time, the first interior node is expanded
 * next.
 *
 * Robust slab test (Ize 2013, "Robust BVH ray traversal", JCGT 2(2)): the exit
 * distance is scaled up by a few ulps so that rounding never culls a box the ray
 * touches. A zero direction component gives an infinite reciprocal; the near and
 * far planes are picked per ray by the sign of the reciprocal (as in pbrt), so
 * an origin exactly on a slab plane gives 0 * inf = NaN only for that one plane,
 * and the min/max over the slabs drop it: that slab then does not constrain the ray
 * (conservative). Empty child slots have inverted infinite boxes, which give
 * entry distance +inf on every axis and are never hit.
 *
 * The watertight triangle test itself rounds: in the sheared frame its vertices
 * carry errors of about 2.5 ulp of |v - org| (Woop et al. 2013, sec. 4), so it
 * may report a hit that far outside the triangle, hence outside its leaf box.
 * It accepts hits within eps = 2^-21 (max|org| + max|scene bounds|) of the
 * triangle's box (gj_bvh_ray_eps; the scene part is the caller's `extent`,
 * gj_bvh_scene_extent); traversal widens every box by 2 eps so that
 * it never culls a hit the test accepts (or a ray through an edge on a box face
 * could leak between two leaves). Folded into two shifted copies of the
 * origin, the widening costs nothing per box.
 *
 * The hits are those of the scalar loop that tested a leaf's triangles one by
 * one with gj_triangle_intersect(..., tmin, closest so far): each group's lanes
 * are the scalar test bit for bit, and the lanes that pass are replayed in
 * leaf order against the shrinking closest (triangle4.h). */
#ifndef GJ_BVH_TRAVERSE_H
#define GJ_BVH_TRAVERSE_H

#include "compat.h"
#include "geometry/bvh_node.h"
#include "geometry/triangle4.h"

typedef struct gj_hit {
    float t, u, v; /* distance; barycentrics of v1 and v2 */
    int prim;      /* leaf-order triangle index, -1 = miss */
} gj_hit;

/* 1 + 2 gamma_3 of Ize 2013 assumes correctly rounded division; OpenCL allows
 * 2.5 ulp for 1/x, so take 2^-20 (about 8 ulp). */
#define GJ_SLAB_TFAR_SCALE (1.0f + 0x1p-20f)

/* max (min) of a and the non-NaN ones of x, y, z, for a not NaN: what the
 * nested fmax (fmin) gives (up to the sign of a zero, which no comparison
 * sees), as selects that map to single maxps/minps instructions (the operand
 * order makes a NaN lose) instead of fmax's NaN fix-up sequence. */
GJ_INLINE float4 gj_slab_max(float4 a, float4 x, float4 y, float4 z)
{
    a = select(a, x, x > a);
    a = select(a, y, y > a);
    return select(a, z, z > a);
}

GJ_INLINE float4 gj_slab_min(float4 a, float4 x, float4 y, float4 z)
{
    a = select(a, x, x < a);
    a = select(a, y, y < a);
    return select(a, z, z < a);
}

/* The scene part of the hit tolerance: the largest coordinate magnitude of the
 * root's child boxes (empty slots left out). A render reads it from its frame
 * (gj_frame.bvh_extent, the same value from the host's gj_bvh_root_extent) rather
 * than from the root's eight float4 per ray; the tests compute it here. */
GJ_INLINE float gj_bvh_scene_extent(__global const gj_bvh_node *nodes)
{
    __global const float4 *nf = (__global const float4 *)nodes;
    int4 valid = as_int4(nf[7]) >= 0;
    float4 m = fmax(fmax(fabs(nf[0]), fabs(nf[3])), fmax(fmax(fabs(nf[1]), fabs(nf[4])), fmax(fabs(nf[2]), fabs(nf[5]))));
    m = select((float4)(0.0f), m, valid);
    return fmax(fmax(m.x, m.y), fmax(m.z, m.w));
}

/* Tolerance of the hit-point check of gj_triangle_intersect for a ray from org,
 * for a scene of that extent (gj_bvh_scene_extent). */
GJ_INLINE float gj_bvh_ray_eps(float extent, float3 org)
{
    float3 ao = fabs(org);
    return 0x1p-21f * (fmax(fmax(ao.x, ao.y), ao.z) + extent);
}

/* Takes lane k of group g (results h4, mask m) if the scalar loop would:
 * lanes before k may have lowered `closest` (the replay of triangle4.h). */
#define GJ_TRI4_TAKE(k)                                                                     \
    if (m.s##k && h4.st.s##k < closest * h4.adet.s##k) {                                \
        closest = h4.t.s##k;                                                                \
        hit->t = h4.t.s##k;                                                                 \
        hit->u = h4.b1.s##k;                                                                \
        hit->v = h4.b2.s##k;                                                                \
        hit->prim = prim4.s##k;                                                             \
    }

/* Shared body of the two queries; any_hit != 0 stops at the first hit. Uses
 * GJ_BVH_STACK_SIZE entries of (offset, count) and distance (12 bytes each).
 * Always inlined, so that each call site gets the code for its constant any_hit
 * (the shadow kernel's three call sites made LLVM call one shared copy, which
 * tests any_hit at run time and keeps the hit record in memory). */
GJ_FORCE_INLINE int gj_bvh_trace(__global const gj_bvh_node *nodes, float extent, float3 org, float3 dir, float tmin,
                                 float tmax, int any_hit, gj_hit *hit)
{
    __global const float4 *nf = (__global const float4 *)nodes;
    hit->t = tmax;
    hit->u = 0.0f;
    hit->v = 0.0f;
    hit->prim = -1;
    float3 inv = 1.0f / dir;
    float eps = gj_bvh_ray_eps(extent, org);
    gj_ray_shear sh = gj_ray_shear_make(org, dir, eps);
    /* Per axis: which plane of a box the ray meets first (by the sign of the
     * reciprocal, -0 counting as negative) and the origin shifted by 2 eps away
     * from that plane, so the box is widened on both sides. The near plane of
     * child boxes is at float4 nf[8 n + near_k], the far one at nf[8 n + far_k]. */
    int nx = 3 * (inv.x < 0.0f), ny = 1 + 3 * (inv.y < 0.0f), nz = 2 + 3 * (inv.z < 0.0f);
    int fx = 3 - nx, fy = 5 - ny, fz = 7 - nz;
    /* 2 eps, negated where inv < 0, by flipping the sign bit: no selects, which
     * the compiler may turn into mispredicted branches */
    float3 e2 = as_float3(as_int3((float3)(2.0f * eps)) ^ ((inv < 0.0f) & (int3)(INT_MIN)));
    float onx = org.x + e2.x, ofx = org.x - e2.x;
    float ony = org.y + e2.y, ofy = org.y - e2.y;
    float onz = org.z + e2.z, ofz = org.z - e2.z;

    int2 stack[GJ_BVH_STACK_SIZE];
    float stack_t[GJ_BVH_STACK_SIZE];
    int sp = 0;
    float closest = tmax;
    int node = 0;
    for (;;) {
        /* slab test of the four children of `node` */
        __global const float4 *n = nf + 8 * node;
        float4 tn = gj_slab_max((float4)(tmin), (n[nx] - onx) * inv.x, (n[ny] - ony) * inv.y, (n[nz] - onz) * inv.z);
        float4 tf = gj_slab_min((float4)(closest), (n[fx] - ofx) * inv.x, (n[fy] - ofy) * inv.y, (n[fz] - ofz) * inv.z);
        int4 hit4 = tn <= tf * GJ_SLAB_TFAR_SCALE;
        int4 off4 = as_int4(n[6]), cnt4 = as_int4(n[7]);
        /* push the hit children, then order the pushed ones nearest on top */
        int base = sp;
        if (any_hit) /* shadow rays: leaves first, they are the likeliest to end the search */
            tn = select(tn, (float4)(-INFINITY), cnt4 > 0);
        if (hit4.s0) { stack[sp] = (int2)(off4.s0, cnt4.s0); stack_t[sp] = tn.s0; sp++; }
        if (hit4.s1) { stack[sp] = (int2)(off4.s1, cnt4.s1); stack_t[sp] = tn.s1; sp++; }
        if (hit4.s2) { stack[sp] = (int2)(off4.s2, cnt4.s2); stack_t[sp] = tn.s2; sp++; }
        if (hit4.s3) { stack[sp] = (int2)(off4.s3, cnt4.s3); stack_t[sp] = tn.s3; sp++; }
        for (int i = base + 1; i < sp; i++) { /* insertion sort, descending t */
            int2 e = stack[i];
            float t = stack_t[i];
            int j = i - 1;
            while (j >= base && stack_t[j] < t) { stack[j + 1] = stack[j]; stack_t[j + 1] = stack_t[j]; j--; }
            stack[j + 1] = e;
            stack_t[j + 1] = t;
        }
        /* pop until an interior node to expand; leaves are intersected on the way */
        for (;;) {
            if (sp == 0) return hit->prim >= 0;
            sp--;
            if (stack_t[sp] > closest * GJ_SLAB_TFAR_SCALE) continue;
            int2 e = stack[sp];
            if (e.y == 0) { node = e.x; break; }
            for (int k = 0; k < e.y; k++) {
                __global const float4 *g = nf + e.x + GJ_BVH_TRI4_FLOAT4S * k;
                gj_tri4_hits h4;
                int4 m = gj_triangle4_intersect(&sh, g, tmin, closest, &h4);
                if (!any(m)) continue;
                if (any_hit) return 1; /* hit is not filled in */
                int4 prim4 = as_int4(g[9]);
                if (m.s0 + m.s1 + m.s2 + m.s3 == -1) {
                    /* one lane (the common case): it passed against the current
                     * closest hit, take it; its bits picked by masks, no branches */
                    int4 a = as_int4(h4.t) & m, b = as_int4(h4.b1) & m, c = as_int4(h4.b2) & m, d = prim4 & m;
                    int4 r = (int4)(a.s0, b.s0, c.s0, d.s0) | (int4)(a.s1, b.s1, c.s1, d.s1) |
                             (int4)(a.s2, b.s2, c.s2, d.s2) | (int4)(a.s3, b.s3, c.s3, d.s3);
                    closest = as_float(r.s0);
                    hit->t = closest;
                    hit->u = as_float(r.s1);
                    hit->v = as_float(r.s2);
                    hit->prim = r.s3;
                } else {
                    GJ_TRI4_TAKE(0)
                    GJ_TRI4_TAKE(1)
                    GJ_TRI4_TAKE(2)
                    GJ_TRI4_TAKE(3)
                }
            }
        }
    }
}

#undef GJ_TRI4_TAKE

#ifdef GJ_TARGET_GPU
#include "geometry/bvh_traverse_gpu.h"
#define GJ_BVH_TRACE gj_bvh_trace_gpu
#else
#define GJ_BVH_TRACE gj_bvh_trace
#endif

/* Closest hit with tmin < t < tmax; returns 1 and fills *hit, or 0 (hit->prim = -1).
 * extent: gj_bvh_scene_extent(nodes) (a render's fr->bvh_extent). */
GJ_INLINE int gj_bvh_closest(__global const gj_bvh_node *nodes, float extent, float3 org, float3 dir, float tmin,
                             float tmax, gj_hit *hit)
{
    return GJ_BVH_TRACE(nodes, extent, org, dir, tmin, tmax, 0, hit);
}

/* 1 if any triangle is hit with tmin < t < tmax (shadow rays). */
GJ_INLINE int gj_bvh_any(__global const gj_bvh_node *nodes, float extent, float3 org, float3 dir, float tmin,
                         float tmax)
{
    gj_hit h;
    return GJ_BVH_TRACE(nodes, extent, org, dir, tmin, tmax, 1, &h);
}

#endif
