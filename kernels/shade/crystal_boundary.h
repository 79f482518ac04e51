/* The shade stage's side of double refraction (render/birefringent_boundary.h): at a true
 * interface between a uniaxial crystal with double refraction and an isotropic (or mean-index)
 * medium, or between two such crystals in contact, the event, the path's mode (flags GJ_PATH_MODE, GJ_PATH_MODE_E) and the next ray.
 * Only in programs built with -DGJ_DOUBLE_REFRACTION (a scene with such a crystal); the pair with
 * -DGJ_CRYSTAL_PAIR too (a scene with two or more). */
#ifndef GJ_SHADE_CRYSTAL_BOUNDARY_H
#define GJ_SHADE_CRYSTAL_BOUNDARY_H

#include "render/birefringent_boundary.h"
#include "shade/shade_path.h"

/* inside, across: the media of the interface (optics indices, -1 vacuum); nb: the normal on
 * the ray's side. Returns 1 (crossed), 0 (reflected), -1 (no event: the path ends) or -2 (not
 * a crystal interface, or its optics do not apply: the mean-index boundary). */
GJ_FORCE_INLINE int gj_shade_crystal_boundary(const gj_scene_data *sd, gj_shade_path *pt, int inside, int across,
                                              float3 nb, int has_T, const cmat3 *T, float3 *wi, cmat3 *J, float *wt)
{
    int dr_in = inside >= 0 && (sd->optics[inside].flags & GJ_OPT_DOUBLE_REFRACTION);
    int dr_out = across >= 0 && (sd->optics[across].flags & GJ_OPT_DOUBLE_REFRACTION);
    if ((!dr_in && !dr_out) || (dr_in && !(pt->flags & GJ_PATH_MODE))) return -2;
    int cry = dr_in ? inside : across, iso = dr_in ? across : inside;
    float u = gj_rng_1d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_LOBE));
    int mode = (pt->flags & GJ_PATH_MODE_E) ? 1 : 0, alt = (pt->flags & GJ_PATH_MODE_ALT) ? 1 : 0;
    int r;
#ifdef GJ_CRYSTAL_PAIR
    if (dr_in && dr_out) {   /* two crystals in contact: the path stays in a mode on either side (the
                                crystals made from their media inside, render/birefringent_boundary.h) */
        r = gj_crystal_between(pt->dir, nb, &sd->media[sd->optics[inside].medium], &sd->media[sd->optics[across].medium],
                               pt->lambda, u, has_T, T, wi, J, wt, &mode, &alt);
    } else
#else
    /* programs of scenes with one crystal (no -DGJ_CRYSTAL_PAIR: the host sets it where a scene holds
     * two or more, host/device/optics.c) leave out the pair's solve (GPU registers: the
     * double-refraction shade's spill) */
    if (dr_in && dr_out) return -2;
#endif
    {
        gj_crystal x = gj_crystal_at(&sd->media[sd->optics[cry].medium], pt->lambda);
        float n1 = iso >= 0 ? gj_medium_mean_index(&sd->media[sd->optics[iso].medium], pt->lambda).x : 1.0f;
        r = dr_in ? gj_crystal_from_inside(pt->dir, nb, n1, x, u, has_T, T, wi, J, wt, &mode, &alt)
                  : gj_crystal_from_outside(pt->dir, nb, n1, x, u, has_T, T, wi, J, wt, &mode, &alt);
    }
    if (r < 0) return r;
    pt->flags &= ~(GJ_PATH_MODE | GJ_PATH_MODE_E | GJ_PATH_MODE_ALT);
    if (dr_in && dr_out ? 1 : (dr_in ? !r : r))
        pt->flags |= GJ_PATH_MODE | (mode ? GJ_PATH_MODE_E : 0u) | (alt ? GJ_PATH_MODE_ALT : 0u);
    return r;
}

#endif
