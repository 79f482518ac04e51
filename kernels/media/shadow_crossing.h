/* The media along a shadow ray (stages/shadow.cl). The ray starts in the medium on top of the
 * path's stack (the slot's med_stack, depth d) and crosses only index-matched boundaries
 * (media/scatter.h; any other refracts and blocks it), with the path's own rule of true and
 * false interfaces (render/medium_stack.h). One medium may be entered on the ray (`pushed`)
 * beyond the path's stack; a second, or a false interface, blocks the ray (limits: nested
 * index-matched media entered from outside along one shadow ray, overlapping media). */
#ifndef GJ_MEDIA_SHADOW_CROSSING_H
#define GJ_MEDIA_SHADOW_CROSSING_H

#include "media/scatter.h"
#include "optics/media.h"
#include "render/optics_gpu.h"
#include "render/medium_stack.h"
#include "render/path_state.h"

/* The optics index of the medium the ray is in, -1 for none. */
GJ_INLINE int gj_shadow_medium(gj_slot ps, int d, int pushed)
{
    return pushed >= 0 ? pushed : (d > 0 ? gj_get_med_stack(ps, d - 1) : -1);
}

GJ_INLINE float2 gj_shadow_medium_index(__global const gj_gpu_optics *optics, __global const gj_medium_desc *media,
                                        int m, float lambda)
{
    return m >= 0 ? gj_medium_mean_index(&media[optics[m].medium], lambda) : (float2)(1.0f, 0.0f);
}

/* Whether the ray along dir meets triangle prim's front face (counter-clockwise winding). */
GJ_INLINE int gj_shadow_front(__global const float4 *tris, int prim, float3 dir)
{
    float3 v0 = tris[3 * prim].xyz, v1 = tris[3 * prim + 1].xyz, v2 = tris[3 * prim + 2].xyz;
    return dot(cross(v1 - v0, v2 - v0), dir) < 0.0f;
}

/* Crossing the boundary of medium material m (front: into it), with the path's rule
 * (render/medium_stack.h) on the path's stack down to depth d. Returns 0 where the ray is
 * blocked: a refracting true interface, a false interface of overlapping media (the stack's
 * reordering is not followed on a shadow ray), a second medium entered; else updates
 * (d, pushed). */
GJ_INLINE int gj_shadow_cross(__global const gj_gpu_optics *optics, __global const gj_medium_desc *media, gj_slot ps,
                              int m, int front, float lambda, int *d, int *pushed)
{
    int inside, across;
    if (*pushed >= 0) {   /* only leaving the medium entered on the ray */
        if (front || m != *pushed) return 0;
        inside = *pushed;
        across = gj_shadow_medium(ps, *d, -1);
    } else if (!gj_medium_interface(ps, optics, *d, m, front, &inside, &across)) {
        return 0;
    }
    if (!gj_index_matched(gj_shadow_medium_index(optics, media, inside, lambda),
                          gj_shadow_medium_index(optics, media, across, lambda)))
        return 0;
    if (*pushed >= 0) *pushed = -1;
    else if (front) *pushed = m;
    else if (gj_medium_stack_find(ps, *d, m) == *d - 1) (*d)--;   /* left the top (else: one the stack lacks) */
    return 1;
}

#endif
