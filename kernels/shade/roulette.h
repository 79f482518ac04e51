/* Russian roulette on an estimate of the throughput to the sensor: from rr_depth after a
 * diffuse scattering, from max(rr_depth, GJ_RR_DEPTH_GLOSSY) after any other. The direct
 * light of a vertex comes from its next-event estimate and, MIS-weighted, from the emitter
 * the BSDF-sampled ray hits next: the estimate takes nearly all of it at a diffuse vertex,
 * the BSDF sample most of it at a glossy one (and all at a delta one), so only a diffuse
 * vertex can end the path at once for little variance (measured in docs/rendering.md). */
#ifndef GJ_SHADE_ROULETTE_H
#define GJ_SHADE_ROULETTE_H

#include "optics/media.h"
#include "shade/medium.h"

/* Russian roulette after a non-diffuse scattering starts no earlier than this depth. */
#ifndef GJ_RR_DEPTH_GLOSSY
#define GJ_RR_DEPTH_GLOSSY 5
#endif

/* The policy (bench/chroma.md, "Russian roulette policies"): 0 survival min(est, 0.95) from
 * rr_depth after a diffuse vertex, from max(rr_depth, GJ_RR_DEPTH_GLOSSY) after others;
 * 1 survival min(est, 1) from rr_depth after any vertex, no roulette while est >= 1
 * (pbrt-v4's rule; est already has the eta^2 correction below); 2 the depths of 0 with the
 * survival of 1; 3 survival min(sqrt(est), 1) from rr_depth after any vertex (Cycles). */
#ifndef GJ_RR_POLICY
#define GJ_RR_POLICY 0
#endif

GJ_FORCE_INLINE void gj_shade_roulette(const gj_scene_data *sd, gj_shade_path *pt, gj_shade_scatter *sc)
{
    int rr_depth = sd->fr->rr_depth;
#if GJ_RR_POLICY == 1 || GJ_RR_POLICY == 3
    if (!(sc->alive && pt->depth >= rr_depth)) return;
#else
    if (!(sc->alive && pt->depth >= (sc->diffuse_vertex ? rr_depth : max(rr_depth, GJ_RR_DEPTH_GLOSSY)))) return;
#endif
    float est = sc->w * ((pt->flags & GJ_PATH_DEPOLARIZED) ? gj_get_stokes(pt->ps).x : 1.0f);
    if (!(pt->flags & GJ_PATH_T_IDENTITY)) {
        cmat3 T = gj_get_T(pt->ps);
        float t2 = 0.0f;
        for (int k = 0; k < 9; k++) {
            float e = T.m[k].x;
            t2 += e * e;
            e = T.m[k].y;
            t2 += e * e;
        }
        est *= 0.5f * t2;
    }
    if (pt->med_depth > 0) {
        /* Without the radiance compression (n_outside / n_inside)^2 of entering the
         * medium (pbrt-v4's etaScale): it is undone on the way out, and a throughput
         * estimate that counts it kills most paths inside glass at depth >= rr_depth. */
        float n_in = gj_shade_medium_index(sd, gj_get_med_stack(pt->ps, pt->med_depth - 1), pt->lambda).x;
        est *= n_in * n_in;
    }
#if GJ_RR_POLICY == 0
    float q = fmin(est, 0.95f);
#else
#if GJ_RR_POLICY == 3
    est = sqrt(est);
#endif
    if (!(est < 1.0f)) return;   /* no roulette while the throughput is >= 1 */
    float q = est;
#endif
    /* the path's first roulette takes the camera net's number (sampling/rng.h) */
    int joint = GJ_DIM_JOINT != 0u && !(pt->flags & GJ_PATH_JOINT_RR_USED);
    float u = joint ? gj_rng_joint_rr(pt->rng, gj_get_net(pt->ps)) : gj_rng_1d(pt->rng, gj_vertex_dim(pt->depth, GJ_DIM_RR));
    if (joint) pt->flags |= GJ_PATH_JOINT_RR_USED;
    if (u >= q) sc->alive = 0;
    else sc->w /= q;
}

#endif
