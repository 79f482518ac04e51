/* A scattering event inside a medium (the free flight of gj_shade_medium_segment ended at
 * distance t before the hit): next-event estimation from the point (gj_shade_next_event_medium),
 * then the phase function sampled for the next ray, PHYSICS.md s. 2:
 *  - Rayleigh (dipole) is a Jones event: T <- T J with J = sqrt(3/(8 pi)) (I - wo wo^T) in
 *    world space (non-depolarizing, no frame: the field a dipole driven by E_in radiates
 *    toward wo is P(wo) E_in), and w <- w / pdf(wi) with the Rayleigh phase function as the
 *    pdf: E[T J / pdf] is the event's operator, and for unpolarized light
 *    ||J P(wi)||^2 / 2 = pdf (the weight stays 1);
 *  - isotropic and Henyey-Greenstein depolarize like a bare Lambertian base (the first such
 *    vertex stores the sensor Stokes vector of T P(wo)/2, later ones scale w by
 *    ||T P(wo)||^2/2; T <- I), sampled exactly (weight 1).
 * The distance pdf sigma_s exp(-sigma_s t) cancels the event's sigma_s (media/scatter.h).
 * The stored pdf is the phase pdf (MIS at the next light hit); the point is the new vtx. */
#ifndef GJ_SHADE_SCATTER_VERTEX_H
#define GJ_SHADE_SCATTER_VERTEX_H

#include "shade/medium.h"
#include "shade/next_event.h"
#include "shade/roulette.h"

GJ_FORCE_INLINE void gj_shade_medium_scatter(const gj_scene_data *sd, gj_shade_path *pt, float t)
{
    gj_slot ps = pt->ps;
    if (sd->fr->max_depth >= 0 && pt->depth >= sd->fr->max_depth) {
        gj_shade_end(pt);
        return;
    }
    __global const gj_medium_desc *md = &sd->media[sd->optics[gj_shade_medium_top(pt)].medium];
    float3 p = pt->org + t * pt->dir;
    gj_set_org(ps, p);
    gj_set_vtx(ps, p);
    gj_shade_next_event_medium(sd, pt, md, p);
    gj_shade_scatter sc;
    float pdf;
    sc.wi = gj_phase_sample(md, pt->dir, gj_rng_2d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_BSDF)), &pdf);
    sc.alive = pdf > 0.0f;
    float w = gj_get_w(ps);
    int jones = 0;
#ifndef GJ_NO_POLARIZATION
    jones = md->phase == GJ_PHASE_RAYLEIGH;
    if (jones) {
        gj_T_mul(ps, pt->flags, cm3_scale(cm3_projector(-pt->dir), GJ_RAYLEIGH_AMPLITUDE / pdf));
        pt->flags &= ~GJ_PATH_T_IDENTITY;
    }
#endif
    if (!jones) {   /* depolarizing (the scalar build: every model; Rayleigh's weight is 1 there) */
        if (!(pt->flags & GJ_PATH_DEPOLARIZED)) {
#ifndef GJ_NO_POLARIZATION
            gj_set_stokes(ps, pt->anchor / w);
#else
            gj_set_stokes(ps, (float4)(1.0f, 0.0f, 0.0f, 0.0f));
#endif
            pt->flags |= GJ_PATH_DEPOLARIZED;
        } else {
#ifndef GJ_NO_POLARIZATION
            w *= pt->k_anchor;   /* w <- w ||T P(w_o)||^2 / 2 */
#endif
        }
        pt->flags |= GJ_PATH_T_IDENTITY;
    }
    sc.w = w;
    sc.diffuse_vertex = !jones;
    gj_set_pdf(ps, pdf);
    gj_shade_roulette(sd, pt, &sc);
    gj_set_L(ps, pt->L);
    if (!sc.alive || !(sc.w > 0.0f)) {
        gj_shade_finish(ps, pt->flags);
        return;
    }
    gj_set_w(ps, sc.w);
    gj_set_dir(ps, sc.wi);
    gj_set_flags(ps, pt->flags | GJ_PATH_EXTEND);
}

#endif
