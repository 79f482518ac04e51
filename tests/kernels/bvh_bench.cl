/* Traversal benchmark kernels (bench/bench_traversal.c): one work-item per ray,
 * rays in the traversal kit's GJRAYS01 record layout, two float4 per ray
 * (bvh: the traversal buffer of gj_bvh_pack_traversal):
 * rays[2i] = (org, tmin), rays[2i+1] = (dir, tmax); extent: gj_bvh_root_extent, as a
 * render's frame passes it. */
#include "geometry/bvh_traverse.h"

/* hits[i] = (t, leaf-order triangle index as float bits); (tmax, -1) on a miss. */
__kernel void trace_closest(__global const gj_bvh_node *bvh, float extent, __global const float4 *rays,
                            __global float2 *hits)
{
    size_t i = get_global_id(0);
    float4 o = rays[2 * i], d = rays[2 * i + 1];
    gj_hit h;
    gj_bvh_closest(bvh, extent, o.xyz, d.xyz, o.w, d.w, &h);
    hits[i] = (float2)(h.t, as_float(h.prim));
}

__kernel void trace_any(__global const gj_bvh_node *bvh, float extent, __global const float4 *rays,
                        __global uchar *occluded)
{
    size_t i = get_global_id(0);
    float4 o = rays[2 * i], d = rays[2 * i + 1];
    occluded[i] = (uchar)gj_bvh_any(bvh, extent, o.xyz, d.xyz, o.w, d.w);
}
