/* Stage 2, intersect: the closest hit of every extension ray (BVH traversal only,
 * so that this kernel keeps the low register count of traversal). */
#include "state.h"
#include "render/frame.h"
#include "geometry/bvh_traverse.h"

__kernel void gj_intersect(__global float *S, uint N, __global const gj_frame *fr,
                           __global const gj_bvh_node *nodes)
{
    uint i = get_global_id(0);
    if (i >= N) return;
    uint flags = GJ_SU(S, N, GJ_S_FLAGS, i);
    if (!(flags & GJ_PATH_EXTEND)) return;
    float3 org = gj_state_load3(S, N, GJ_S_ORG, i);
    float3 dir = gj_state_load3(S, N, GJ_S_DIR, i);
    /* Rays leaving a surface skip ray_eps (self-intersection); camera rays start at the lens. */
    float tmin = (flags & GJ_PATH_CAMERA) ? 0.0f : fr->ray_eps;
    gj_hit hit;
    int found = gj_bvh_closest(nodes, org, dir, tmin, INFINITY, &hit);
    GJ_SF(S, N, GJ_S_HIT_T, i) = found ? hit.t : INFINITY;
    GJ_SF(S, N, GJ_S_HIT_U, i) = hit.u;
    GJ_SF(S, N, GJ_S_HIT_V, i) = hit.v;
    GJ_SF(S, N, GJ_S_HIT_PRIM, i) = as_float(found ? hit.prim : -1);
}
