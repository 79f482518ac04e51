/* The traversal of bvh_traverse.h as GPUs want it (programs built with
 * -DGJ_TARGET_GPU, host/render/render.c): the same tree, the same slab test, the
 * same order of visits, hence the same hits bit for bit, with a small private
 * footprint. A GPU keeps a dynamically indexed private array in local memory
 * (NVIDIA's stack frame, AMD's scratch), and its registers decide how many
 * work-items an SM or SIMD holds; so:
 *  - the stack holds one 32-bit entry per child (node index, or leaf offset and
 *    group count packed; bvh_node.h), no distances: 384 bytes instead of 1152.
 *    Without the distance an entry farther than the closest hit is not skipped
 *    at its pop; a node's children then fail the slab test against the closest
 *    hit and a leaf's triangles the test's tmax, so nothing else changes (a
 *    compact stack as in Aila & Laine 2009, "Understanding the efficiency of ray
 *    traversal on GPUs");
 *  - the hit children are ordered in registers: each one's place is the number
 *    of hit children farther than it (ties: the earlier child lies deeper), the
 *    order the CPU's insertion sort gives; the nearest is taken next without
 *    going through the stack;
 *  - a leaf's triangles are tested one lane at a time with scalar arithmetic
 *    (triangle4_lane.h) against the shrinking closest hit, the scalar loop that
 *    the CPU's SIMD replay reproduces, so the hits are the same. */
#ifndef GJ_BVH_TRAVERSE_GPU_H
#define GJ_BVH_TRAVERSE_GPU_H

#include "compat.h"
#include "geometry/bvh_node.h"
#include "geometry/triangle4_lane.h"

/* A leaf's stack entry (bvh_node.h): INT_MIN | (offset / 2) << 5 | (groups - 1). */
#define GJ_BVH_GPU_LEAF_ENTRY(off, cnt) ((int)INT_MIN | (((off) >> 1) << 5) | ((cnt) - 1))
#define GJ_BVH_GPU_LEAF_OFFSET(e) ((((e) & INT_MAX) >> 5) << 1)
#define GJ_BVH_GPU_LEAF_GROUPS(e) (((e) & 31) + 1)

/* The place of hit child c (mask h of the hit ones, distances t, tc = t[c]) among
 * the hit children, from the bottom: the hit children that pop after it. */
GJ_FORCE_INLINE int gj_bvh_gpu_place(int4 h, float4 t, float tc, int c)
{
    int4 m = h & ((t > tc) | ((t == tc) & ((int4)(0, 1, 2, 3) < (int4)(c))));
    return -(m.s0 + m.s1 + m.s2 + m.s3);
}

GJ_FORCE_INLINE int gj_bvh_trace_gpu(__global const gj_bvh_node *nodes, float extent, float3 org, float3 dir,
                                     float tmin, float tmax, int any_hit, gj_hit *hit)
{
    __global const float4 *nf = (__global const float4 *)nodes;
    float3 inv = 1.0f / dir;
    float eps = gj_bvh_ray_eps(extent, org);
    gj_ray_shear sh = gj_ray_shear_make(org, dir, eps);
    /* near and far planes and the widened origins, as in gj_bvh_trace */
    int nx = 3 * (inv.x < 0.0f), ny = 1 + 3 * (inv.y < 0.0f), nz = 2 + 3 * (inv.z < 0.0f);
    int fx = 3 - nx, fy = 5 - ny, fz = 7 - nz;
    float3 e2 = as_float3(as_int3((float3)(2.0f * eps)) ^ ((inv < 0.0f) & (int3)(INT_MIN)));
    float onx = org.x + e2.x, ofx = org.x - e2.x;
    float ony = org.y + e2.y, ofy = org.y - e2.y;
    float onz = org.z + e2.z, ofz = org.z - e2.z;

    int stack[GJ_BVH_STACK_SIZE];
    int sp = 0;
    float closest = tmax, hu = 0.0f, hv = 0.0f;
    int prim = -1;
    int e = 0; /* the entry to visit: the root */
    for (;;) {
        if (e >= 0) { /* a node: slab test of its four children */
            int n = 8 * e; /* 32-bit float4 indices from nf, not 64-bit pointers: fewer registers */
            float4 tn = gj_slab_max((float4)(tmin), (nf[n + nx] - onx) * inv.x, (nf[n + ny] - ony) * inv.y,
                                    (nf[n + nz] - onz) * inv.z);
            float4 tf = gj_slab_min((float4)(closest), (nf[n + fx] - ofx) * inv.x, (nf[n + fy] - ofy) * inv.y,
                                    (nf[n + fz] - ofz) * inv.z);
            int4 h = tn <= tf * GJ_SLAB_TFAR_SCALE;
            int4 off4 = as_int4(nf[n + 6]), cnt4 = as_int4(nf[n + 7]);
            int4 e4 = select(off4, GJ_BVH_GPU_LEAF_ENTRY(off4, cnt4), cnt4 > 0);
            float4 t = any_hit ? select(tn, (float4)(-INFINITY), cnt4 > 0) : tn; /* shadow rays: leaves first */
            int nhit = -(h.s0 + h.s1 + h.s2 + h.s3);
            if (nhit > 0) {
                int p0 = gj_bvh_gpu_place(h, t, t.s0, 0), p1 = gj_bvh_gpu_place(h, t, t.s1, 1),
                    p2 = gj_bvh_gpu_place(h, t, t.s2, 2), p3 = gj_bvh_gpu_place(h, t, t.s3, 3);
                int top = nhit - 1; /* the nearest: visited next */
                sp += top;
                int b = sp - top;
                if (h.s0) { if (p0 == top) e = e4.s0; else stack[b + p0] = e4.s0; }
                if (h.s1) { if (p1 == top) e = e4.s1; else stack[b + p1] = e4.s1; }
                if (h.s2) { if (p2 == top) e = e4.s2; else stack[b + p2] = e4.s2; }
                if (h.s3) { if (p3 == top) e = e4.s3; else stack[b + p3] = e4.s3; }
                continue;
            }
        } else { /* a leaf: its triangles in leaf order */
            __global const float *g = (__global const float *)(nf + GJ_BVH_GPU_LEAF_OFFSET(e));
            int lanes = 4 * GJ_BVH_GPU_LEAF_GROUPS(e);
            for (int k = 0; k < lanes; k++) {
                int lane = 4 * GJ_BVH_TRI4_FLOAT4S * (k >> 2) + (k & 3); /* float index of lane k from g */
                int pk = as_int(g[36 + lane]);
                float th, u, v;
                if (pk < 0 || !gj_triangle4_lane_intersect(&sh, g, lane, tmin, closest, &th, &u, &v)) continue;
                if (any_hit) return 1; /* hit is not filled in */
                closest = th;
                hu = u;
                hv = v;
                prim = pk;
            }
        }
        if (sp == 0) break;
        e = stack[--sp];
    }
    hit->t = closest;
    hit->u = hu;
    hit->v = hv;
    hit->prim = prim;
    return prim >= 0;
}

#endif
