/* A scattering event inside a medium (the free flight of gj_shade_medium_segment ended at
 * distance t before the hit): next-event estimation from the point (gj_shade_next_event_medium),
 * then the phase function sampled for the next ray, PHYSICS.md s. 2:
 *  - Rayleigh (dipole) is a Jones event: T <- T J / sqrt(pdf(wi)) with J = sqrt(3/(8 pi))
 *    (I - wo wo^T) in world space (non-depolarizing, no frame: the field a dipole driven by
 *    E_in radiates toward wo is P(wo) E_in); the sample's coherency T J C J^H T^H / pdf is
 *    the event's for any pdf (the pdf divides the intensity: w <- w / pdf with T <- T J is
 *    the same estimator, with T and w drifting apart), and wi is sampled from the dipole pattern of the path's polarization state
 *    (gj_dipole_sample: ||T J P(wi)||^2 / pdf = ||T P(wo)||^2, the Rayleigh phase function
 *    3/(16 pi)(1 + mu^2) when T is unpolarized); the scalar build scatters with the Rayleigh
 *    phase function as a depolarizing event (its weight is 1);
 *  - isotropic and Henyey-Greenstein depolarize like a bare Lambertian base (the first such
 *    vertex stores the sensor Stokes vector of T P(wo)/2, later ones scale w by
 *    ||T P(wo)||^2/2; T <- I), sampled exactly (weight 1).
 * The distance pdf sigma_s exp(-sigma_s t) cancels the event's sigma_s (media/scatter.h).
 * The stored pdf is the phase pdf (MIS at the next light hit); the point is the new vtx. The
 * rays leaving the point (extension and shadow) start at tmin = 0: no surface is there, and a
 * boundary within ray_eps would otherwise be missed (a shadow ray escaping a medium without its
 * attenuation, a path going on outside with the medium's stack). */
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
    int jones = 0;
    gj_dipole_state ds;
#ifndef GJ_NO_POLARIZATION
    jones = md->phase == GJ_PHASE_RAYLEIGH;
    if (jones) {
        /* the dipole pattern of the path's polarization state (media/scatter.h) */
        gj_onb(-pt->dir, &ds.s1, &ds.s2);
        if (pt->flags & GJ_PATH_T_IDENTITY) {
            ds.a = ds.c = 1.0f;
            ds.b = 0.0f;
        } else {
            gj_cv3f t1 = gj_T_apply(ps, ds.s1), t2 = gj_T_apply(ps, ds.s2);
            ds.a = dot(t1.x, t1.x) + dot(t1.y, t1.y) + dot(t1.z, t1.z);
            ds.c = dot(t2.x, t2.x) + dot(t2.y, t2.y) + dot(t2.z, t2.z);
            ds.b = dot(t1.x, t2.x) + dot(t1.y, t2.y) + dot(t1.z, t2.z);
        }
        jones = ds.a + ds.c > 0.0f;
    }
#endif
    gj_shade_next_event_medium(sd, pt, md, p, jones ? &ds : 0);
    if (pt->flags & GJ_PATH_SHADOW) pt->flags |= GJ_PATH_SH_TMIN0;
    gj_shade_scatter sc;
    float pdf;
    float2 ub = gj_rng_2d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_BSDF));
    if (jones) {
        sc.wi = gj_dipole_sample(&ds, gj_rng_1d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_LOBE)), ub);
        pdf = gj_dipole_pdf(&ds, sc.wi);
    } else {
        sc.wi = gj_phase_sample(md, pt->dir, ub, &pdf);
    }
    sc.alive = pdf > 0.0f;
    float w = gj_get_w(ps);
#ifndef GJ_NO_POLARIZATION
    if (jones && sc.alive) {
        /* T J C J^H T^H / pdf: the pdf divides the intensity, sqrt(pdf) each amplitude (the
         * same estimator as w <- w / pdf with T <- T J, whose T and w drift apart by ~4x per
         * event, out of float range after ~60 events) */
        gj_T_mul(ps, pt->flags, cm3_scale(cm3_projector(-pt->dir), GJ_RAYLEIGH_AMPLITUDE / sqrt(pdf)));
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
    /* tmin = 0: with ray_eps a boundary that close would be missed, and the path would go on
     * with the wrong medium */
    gj_set_flags(ps, pt->flags | GJ_PATH_EXTEND | GJ_PATH_CAMERA);
}

#endif
