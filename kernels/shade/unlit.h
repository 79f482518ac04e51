/* KHR_materials_unlit: the surface shows its base colour whatever the light (the extension's
 * "constantly shaded"). In a path tracer that is an emitter of radiance baseColor (factor x
 * texture x COLOR_0, as the d65 emitter of that RGB, so RGB 1 renders as 1 like every emitter,
 * SCENES.md) that scatters nothing: the path ends there, and the surface blocks light. It is no
 * light-table entry (not sampled by next-event estimation; its light reaches other surfaces by
 * their BSDF rays, at full weight), and it shows from both sides. */
#ifndef GJ_SHADE_UNLIT_H
#define GJ_SHADE_UNLIT_H

#include "shade/shade_path.h"
#include "spectral/uplift.h"

/* Returns 1 (the emission added, the path ended) at an unlit material. */
GJ_FORCE_INLINE int gj_shade_unlit(const gj_scene_data *sd, gj_shade_path *pt, const gj_shade_hit *h)
{
    __global const gj_gpu_material *mat = h->m;
    if (!(mat->flags & GJ_MAT_UNLIT)) return 0;
    float4 c = h->texc;   /* base-colour texel x COLOR_0 (1 without either) */
    float Le = gj_uplift_emission(sd->uplift, sd->d65, c.x * mat->base_rgb[0], c.y * mat->base_rgb[1],
                                  c.z * mat->base_rgb[2], pt->lambda);
    pt->L += Le * pt->anchor;
    gj_shade_end(pt);
    return 1;
}

#endif
