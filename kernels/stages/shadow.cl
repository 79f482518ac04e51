/* Stage 4, shadow: an any-hit test of each pending next-event ray; the
 * contribution the shade stage prepared is added when nothing blocks it. */
#include "../state.h"
#include "../render/frame.h"
#include "../geometry/bvh_traverse.h"

__kernel void gj_shadow(__global float *S, uint N, __global const gj_frame *fr,
                        __global const gj_bvh_node *nodes, __global const float4 *tris,
                        __global uint *counters)
{
    /* counters[3] += shadow rays traced (work-group reduction, for --profile). */
    __local uint n_rays;
    uint i = get_global_id(0);
    if (get_local_id(0) == 0) n_rays = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    uint flags = i < N ? GJ_SU(S, N, GJ_S_FLAGS, i) : 0u;
    if (flags & GJ_PATH_SHADOW) atomic_inc(&n_rays);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0 && n_rays) atomic_add(&counters[3], n_rays);
    if (!(flags & GJ_PATH_SHADOW)) return;
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(flags & ~GJ_PATH_SHADOW);
    float3 org = gj_state_load3(S, N, GJ_S_ORG, i);
    float3 dir = gj_state_load3(S, N, GJ_S_SH_DIR, i);
    float tmax = GJ_SF(S, N, GJ_S_SH_TMAX, i);
    if (gj_bvh_any(nodes, tris, org, dir, fr->ray_eps, tmax)) return;
    float4 L = gj_state_load4(S, N, GJ_S_L, i) + gj_state_load4(S, N, GJ_S_SH_L, i);
    gj_state_store4(S, N, GJ_S_L, i, L);
}
