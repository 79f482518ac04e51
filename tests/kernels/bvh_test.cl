/* Test kernels for kernels/geometry/bvh_traverse.h and triangle.h: BVH closest
 * and any hit, and brute force over all triangles with the same watertight test.
 * Rays: org_tmin[i] = (org, tmin), dir_tmax[i] = (dir, tmax).
 * Hits: (t, u, v, as_float(prim)), prim = -1 on a miss. */
#include "geometry/bvh_traverse.h"

__kernel void bvh_closest(__global const gj_bvh_node *nodes, __global const float4 *tris,
                          __global const float4 *org_tmin, __global const float4 *dir_tmax,
                          __global float4 *hits)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    gj_hit h;
    gj_bvh_closest(nodes, tris, o.xyz, d.xyz, o.w, d.w, &h);
    hits[i] = (float4)(h.t, h.u, h.v, as_float(h.prim));
}

__kernel void bvh_any(__global const gj_bvh_node *nodes, __global const float4 *tris,
                      __global const float4 *org_tmin, __global const float4 *dir_tmax,
                      __global int *occluded)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    occluded[i] = gj_bvh_any(nodes, tris, o.xyz, d.xyz, o.w, d.w);
}

/* Closest hit by testing every triangle (the lowest index wins exact ties),
 * and the number of triangles hit within (tmin, tmax). Only the root node is
 * read, for the tolerance of the ghost-hit check. */
__kernel void brute_closest(__global const gj_bvh_node *nodes, __global const float4 *tris, int num_tris,
                            __global const float4 *org_tmin, __global const float4 *dir_tmax,
                            __global float4 *hits, __global int *num_hits)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    gj_ray_shear sh = gj_ray_shear_make(o.xyz, d.xyz, gj_bvh_ray_eps(nodes, o.xyz));
    float best = d.w, bu = 0.0f, bv = 0.0f;
    int prim = -1, n = 0;
    for (int k = 0; k < num_tris; k++) {
        float t, u, v;
        if (gj_triangle_intersect(&sh, tris[3 * k].xyz, tris[3 * k + 1].xyz, tris[3 * k + 2].xyz,
                                  o.w, d.w, &t, &u, &v)) {
            n++;
            if (t < best) { best = t; bu = u; bv = v; prim = k; }
        }
    }
    hits[i] = (float4)(best, bu, bv, as_float(prim));
    num_hits[i] = n;
}
