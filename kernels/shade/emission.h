/* Light a path's segment reaches: the environment when it leaves the scene, and the
 * emission of the surface it hits (front face only; one-sided, SCENES.md), each
 * MIS-weighted (power heuristic) against the light sampling that could have produced it
 * at the previous scattering vertex; a polarized emitter's light has the coherency of
 * lights/emitter_polarization.h. */
#ifndef GJ_SHADE_EMISSION_H
#define GJ_SHADE_EMISSION_H

#include "lights/emitter_polarization.h"
#include "lights/sample_light.h"
#include "lights/sky_emission.h"
#include "materials/material_textures.h"
#include "render/kernel_features.h"
#include "sampling/mis.h"
#include "shade/shade_path.h"

/* The ray left the scene: the environment (MIS against its importance sampling); the path ends. */
GJ_FORCE_INLINE void gj_shade_miss(const gj_scene_data *sd, gj_shade_path *pt)
{
    __global const gj_frame *fr = sd->fr;
    if (!GJ_HAS_FEATURE(GJ_FEATURE_LIGHTS)) {   /* no environment */
    } else if (fr->env_type == GJ_ENV_SKY) gj_shade_miss_sky(sd, pt);   /* the polarized sky and the sun */
    else if (fr->env_type != GJ_ENV_NONE) {
        float Le = gj_env_radiance(fr, sd->env_tex, sd->d65, pt->dir, pt->lambda);
        float mis = 1.0f;
        if (pt->depth > 1 && fr->env_light >= 0)
            mis = gj_mis_power(pt->pdf_prev, sd->lights[fr->env_light].pmf * gj_env_pdf(fr, sd->env_cdf, pt->dir));
        pt->L += (Le * mis) * pt->anchor;
    }
    gj_shade_end(pt);
}

/* The hit surface's emission toward the previous vertex. */
GJ_FORCE_INLINE void gj_shade_emission(const gj_scene_data *sd, gj_shade_path *pt, const gj_shade_hit *h)
{
    __global const gj_gpu_material *mat = h->m;
    if (!(h->front && mat->emit[3] > 0.0f)) return;
    /* emissiveTexture: the texel times emissiveFactor * strength, uplifted here */
    float Le = GJ_HAS_FEATURE(GJ_FEATURE_TEXTURES) && mat->emit_tex >= 0 ? gj_mat_emission_textured(mat, sd->textures, sd->texels, sd->tri_uvs, sd->uplift,
                                                             sd->d65, h->prim, h->u, h->v, pt->lambda)
                                  : gj_emission_coef(vload4(0, mat->emit), sd->d65, pt->lambda);
    float mis = 1.0f;
    int li = sd->tri_light[h->prim];
    if (pt->depth > 1 && li >= 0) {
        /* From the last scattering vertex (sheets passed since do not move it). */
        float3 vtx = isinf(pt->pdf_prev) ? pt->org : gj_get_vtx(pt->ps);
        mis = gj_mis_power(pt->pdf_prev, gj_tri_light_pdf(&sd->lights[li], vtx, h->p, -dot(h->ng, pt->dir)));
    }
#ifndef GJ_NO_POLARIZATION
    if (GJ_HAS_FEATURE(GJ_FEATURE_LIGHTS) && (h->opt->flags & GJ_OPT_EMITTER_POL))
        pt->L += (Le * mis) * gj_coherency_anchor(pt->ps, pt->flags & GJ_PATH_DEPOLARIZED, gj_get_w(pt->ps),
                                                  gj_T_load(pt->ps, pt->flags), gj_emitter_coherency(h->opt, -pt->dir),
                                                  vload3(0, sd->fr->cam_right));
    else
#endif
        pt->L += (Le * mis) * pt->anchor;
}

#endif
