/* A path that left the scene under the --sky environment (GJ_ENV_SKY, lights/sky.h): the
 * sky's polarized radiance (coherency C_e = L C, PHYSICS.md s. 2) and, inside its disk, the
 * sun's unpolarized radiance, each MIS-weighted (power heuristic) against its own light
 * sampling at the previous vertex: the sky by the tabulated CDF (gj_env_pdf), the sun by
 * its cone. Called by gj_shade_miss (shade/emission.h).
 *
 * GJ_SKY_NEE_ONLY (a build option for tests, GJPT_CL_OPTIONS / gj_render_options.cl_options):
 * the sky reaches a scattering vertex by next-event estimation alone (weight 1 there, 0 for
 * the BSDF rays' misses), so that a test compares the shadow stage's path with the misses'. */
#ifndef GJ_LIGHTS_SKY_EMISSION_H
#define GJ_LIGHTS_SKY_EMISSION_H

#include "lights/environment.h"
#include "lights/sky.h"
#include "sampling/mis.h"
#include "shade/shade_path.h"

GJ_INLINE void gj_shade_miss_sky(const gj_scene_data *sd, gj_shade_path *pt)
{
    __global const gj_frame *fr = sd->fr;
    __global const float4 *rec = sd->env_tex;
    float3 d = pt->dir;
    float Le = gj_sky_radiance(rec, sd->d65, d, pt->lambda);
    if (Le > 0.0f) {
        float mis = 1.0f;
        if (pt->depth > 1 && fr->env_light >= 0)
            mis = gj_mis_power(pt->pdf_prev, sd->lights[fr->env_light].pmf * gj_env_pdf(fr, sd->env_cdf, d));
#ifdef GJ_SKY_NEE_ONLY
        if (pt->depth > 1 && !isinf(pt->pdf_prev)) mis = 0.0f;
#endif
#ifndef GJ_NO_POLARIZATION
        uint f = pt->flags;
        if ((f & GJ_PATH_T_IDENTITY) && (f & GJ_PATH_DEPOLARIZED))
            pt->L += (Le * mis) * pt->anchor;   /* trace(C) = 1 */
        else
            pt->L += (Le * mis) * gj_coherency_anchor(pt->ps, f & GJ_PATH_DEPOLARIZED, gj_get_w(pt->ps),
                                                      gj_T_load(pt->ps, f), gj_sky_coherency(rec, d, pt->lambda),
                                                      vload3(0, fr->cam_right));
#else
        pt->L += (Le * mis) * pt->anchor;
#endif
    }
    if (gj_sky_in_sun(rec, d)) {
        float Ls = gj_sky_sun_radiance(rec, sd->d65, pt->lambda);
        int sun = (int)rec[1].w;
        float mis = 1.0f;
        if (pt->depth > 1 && sun >= 0) mis = gj_mis_power(pt->pdf_prev, sd->lights[sun].pmf * gj_sky_sun_pdf(rec));
        pt->L += (Ls * mis) * pt->anchor;
    }
}

#endif
