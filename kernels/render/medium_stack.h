/* Nested media: the path's stack of the media it is inside, with priorities (Schmidt &
 * Budge 2002, "Simple nested dielectrics in ray traced images", J. Graphics Tools 7(2)).
 *
 * The stack (path state med_stack, med_depth; GJ_MEDIUM_STACK entries of optics indices)
 * holds every medium the path has entered and not left, sorted by priority (gj_gpu_optics
 * .priority), the highest on top; among equal priorities the one entered last is on top.
 * The top is the medium the path is in: where media overlap (water modelled slightly into
 * the glass wall that holds it), the one of higher priority, or the one entered later,
 * fills the overlap. A surface of a medium is then either
 *  - a true interface: entering a medium that becomes the top, or leaving the top; the
 *    smooth dielectric between the medium on the ray's side and the one across (the new
 *    top after the crossing) applies, with both media's indices;
 *  - a false interface: entering a medium below a higher-priority one, or leaving one that
 *    is not the top; nothing optical happens there, the ray goes on straight and only the
 *    stack changes (the boundary of a lower-priority medium inside a higher one is not
 *    there at all, as an index-matched boundary would not be).
 * With the default priority 0 everywhere a glass of water modelled with the water's
 * surface slightly inside the glass wall gives glass -> water at the wall's inner side in
 * both directions (the later entered medium wins the overlap), and strictly nested media
 * behave as a plain stack.
 *
 * A material may be on the stack more than once (two meshes of one material, nested or
 * overlapping: the stack counts them); a surface between two entries of one material is a
 * false interface. A medium left that is not on the stack (the path started inside, or the
 * stack was full when it was entered) is a true interface from it into the top. Coincident faces
 * (water's surface exactly on the glass wall) are not resolved: a ray leaving a surface
 * skips ray_eps, so the second of two coincident faces is never hit; model overlaps. */
#ifndef GJ_RENDER_MEDIUM_STACK_H
#define GJ_RENDER_MEDIUM_STACK_H

#include "compat.h"
#include "render/optics_gpu.h"
#include "render/path_state.h"

/* The topmost entry of medium m in the stack (depth entries), -1 where absent. */
GJ_INLINE int gj_medium_stack_find(gj_slot ps, int depth, int m)
{
    int k = -1;
    for (int i = 0; i < depth; i++)
        if (gj_get_med_stack(ps, i) == m) k = i;
    return k;
}

/* A path at the surface of medium `here` (front: the ray enters it), inside the stack of
 * `depth` entries. Returns 1 for a true interface, 0 for a false one (also where the media
 * on both sides are one material). *inside gets the medium on the ray's side and *across
 * the one beyond (optics indices, -1: vacuum), for a true interface (*across is the top
 * after the crossing). */
GJ_INLINE int gj_medium_interface(gj_slot ps, __global const gj_gpu_optics *optics, int depth, int here, int front,
                                  int *inside, int *across)
{
    int top = depth > 0 ? gj_get_med_stack(ps, depth - 1) : -1;
    int k = gj_medium_stack_find(ps, depth, here);
    *inside = top;
    *across = here;
    if (front) return top < 0 || (top != here && optics[here].priority >= optics[top].priority);
    if (k < 0) {   /* leaving a medium the stack does not hold */
        *inside = here;
        *across = top;
        return 1;
    }
    if (k < depth - 1) return 0;   /* leaving a medium that is not the top */
    *across = depth > 1 ? gj_get_med_stack(ps, depth - 2) : -1;
    return *across != here;
}

/* The stack after the path crossed the surface of `here` (a refraction through a true
 * interface, or a false one): entering inserts it above the entries of lower or equal
 * priority, leaving removes its topmost entry wherever it is. Returns the new depth (a
 * full stack is left as it is; an unknown medium left changes nothing). */
GJ_INLINE int gj_medium_stack_cross(gj_slot ps, __global const gj_gpu_optics *optics, int depth, int here, int front)
{
    if (front) {
        if (depth >= GJ_MEDIUM_STACK) return depth;
        int p = optics[here].priority;
        int i = depth;
        while (i > 0) {
            int m = gj_get_med_stack(ps, i - 1);
            if (optics[m].priority <= p) break;
            gj_set_med_stack(ps, i, m);
            i--;
        }
        gj_set_med_stack(ps, i, here);
        return depth + 1;
    }
    int k = gj_medium_stack_find(ps, depth, here);
    if (k < 0) return depth;
    for (int i = k; i < depth - 1; i++) gj_set_med_stack(ps, i, gj_get_med_stack(ps, i + 1));
    return depth - 1;
}

#endif
