/* Stage 4, shadow: an any-hit test of each pending next-event ray; the
 * contribution the shade stage prepared is added when nothing blocks it. */
#include "../state.h"
#include "../render/frame.h"
#include "../geometry/bvh_traverse.h"

__kernel void gj_shadow(__global float *S, uint N, __global const gj_frame *fr,
                        __global const gj_bvh_node *nodes, __global const float4 *tris)
{
    uint i = get_global_id(0);
    if (i >= N) return;
    uint flags = GJ_SU(S, N, GJ_S_FLAGS, i);
    if (!(flags & GJ_PATH_SHADOW)) return;
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(flags & ~GJ_PATH_SHADOW);
    float3 org = gj_state_load3(S, N, GJ_S_ORG, i);
    float3 dir = gj_state_load3(S, N, GJ_S_SH_DIR, i);
    float tmax = GJ_SF(S, N, GJ_S_SH_TMAX, i);
    if (gj_bvh_any(nodes, tris, org, dir, fr->ray_eps, tmax)) return;
    float4 L = gj_state_load4(S, N, GJ_S_L, i) + gj_state_load4(S, N, GJ_S_SH_L, i);
    gj_state_store4(S, N, GJ_S_L, i, L);
}
