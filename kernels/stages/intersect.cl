/* Stage 2, intersect: the closest hit of every extension ray (BVH traversal only,
 * so that this kernel keeps the low register count of traversal). */
#include "stages/kernel_args.h"
#include "render/path_state.h"
#include "geometry/bvh_traverse.h"

/* The extension ray of slot ps, whose flags say GJ_PATH_EXTEND. */
GJ_FORCE_INLINE void gj_intersect_slot(GJ_KERNEL_ARGS, gj_slot ps, uint flags)
{
    float3 org = gj_get_org(ps);
    float3 dir = gj_get_dir(ps);
    /* Rays leaving a surface skip ray_eps (self-intersection); camera rays start at the lens. */
    float tmin = (flags & GJ_PATH_CAMERA) ? 0.0f : fr->ray_eps;
    gj_hit hit;
    int found = gj_bvh_closest(nodes, fr->bvh_extent, org, dir, tmin, INFINITY, &hit);
    gj_set_hit_t(ps, found ? hit.t : INFINITY);
    gj_set_hit_u(ps, hit.u);
    gj_set_hit_v(ps, hit.v);
    gj_set_hit_prim(ps, found ? hit.prim : -1);
}

__kernel GJ_SCALAR_WORK_ITEMS void gj_intersect(GJ_KERNEL_ARGS)
{
    uint i = get_global_id(0);
    if (i >= N) return;
    gj_slot ps = gj_slot_at(S, i);
    uint flags = gj_get_flags(ps);
    if (flags & GJ_PATH_EXTEND) gj_intersect_slot(GJ_KERNEL_ARG_NAMES, ps, flags);
}
