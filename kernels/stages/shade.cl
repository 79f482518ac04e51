/* Stage 3, shade: at the end of every extension ray's segment, in named steps
 * (kernels/shade/):
 *  1. gj_shade_medium_segment  the segment inside a medium: T <- T exp(i k0 l Gamma);
 *     gj_shade_medium_scatter  a scattering medium's free flight ended first: a scattering
 *                              vertex there (next-event estimation, phase sampling, roulette);
 *  2. gj_shade_miss            a miss adds the environment, and the path ends;
 *  3. gj_shade_cut_out         an alpha-MASK cut-out or a BLEND pass lets the ray go on (no vertex);
 *     gj_shade_medium_false_interface  so does a false interface of nested media;
 *     gj_shade_sheet           a sheet (thin optical element) lets it go on with its Jones matrix;
 *  4. gj_shade_unlit           KHR_materials_unlit: its base colour as emission, the path ends;
 *     gj_shade_emission        a front-face emitter adds its emission (MIS-weighted);
 *  5. gj_shade_scatters        max_depth ends the path (every face scatters: doubleSided, surface.h);
 *  6. gj_shade_medium_boundary a medium's boundary: smooth dielectric, medium stack (a KHR_materials_volume
 *                              one with roughness, transmissionFactor < 1, specular, a film or a tint
 *                              goes through the BSDF instead: shade/volume_boundary.h);
 *     or gj_shade_next_event   next-event estimation, prepared for the shadow stage,
 *     and gj_shade_bsdf_bounce one BSDF lobe sampled, the path state updated;
 *  7. gj_shade_roulette        Russian roulette;
 * and the extension ray stored. Depth counts path segments as Mitsuba's max_depth: the
 * camera ray is segment 1. GJ_NO_POLARIZATION builds the scalar transport (intensity only:
 * Fresnel as the unpolarized average, sheets as neutral filters), for measuring the cost. */
#include "stages/kernel_args.h"
#include "render/path_state.h"
#include "shade/shade_path.h"
#include "shade/surface.h"
#include "shade/emission.h"
#include "shade/unlit.h"
#include "shade/medium.h"
#include "shade/next_event.h"
#include "shade/bsdf_bounce.h"
#include "shade/tangent_frame.h"
#include "shade/roulette.h"
#include "shade/scatter_vertex.h"
#include "shade/volume_boundary.h"

/* On AMD with double refraction (the crystal's event inlined: 256 VGPRs and AGPRs beyond them,
 * 1 wave on gfx90a) the compiler is asked for 2 waves per SIMD (make occupancy, docs/gpu.md). */
#if defined(GJ_TARGET_GPU) && defined(__AMDGCN__) && defined(GJ_DOUBLE_REFRACTION)
#define GJ_SHADE_WAVES __attribute__((amdgpu_waves_per_eu(2)))
#else
#define GJ_SHADE_WAVES
#endif

/* The end of slot ps's segment, whose flags say GJ_PATH_EXTEND. */
GJ_FORCE_INLINE void gj_shade_slot(GJ_KERNEL_ARGS, gj_slot ps, uint flags)
{
    GJ_SCENE_DATA(sd);
    gj_shade_path pt;
    pt.ps = ps;
    pt.flags = flags;
    pt.flags &= ~(GJ_PATH_EXTEND | GJ_PATH_CAMERA);
    pt.depth = gj_get_depth(pt.ps) + 1;   /* segments traced, this one included */
    gj_set_depth(pt.ps, pt.depth);
    pt.dir = gj_get_dir(pt.ps);
    pt.org = gj_get_org(pt.ps);
    pt.lambda = gj_get_lambda(pt.ps);
    pt.pdf_prev = gj_get_pdf(pt.ps);
    pt.L = gj_get_L(pt.ps);
    pt.rng = gj_rng_key(gj_get_pixel(pt.ps), gj_get_sample(pt.ps) / GJ_LAMBDA_GROUP, fr->seed);
    int prim = gj_get_hit_prim(pt.ps);
    pt.med_depth = (fr->optics_flags & GJ_SCENE_HAS_MEDIA) ? gj_get_med_depth(pt.ps) : 0;

    float t_scatter = gj_shade_medium_segment(&sd, &pt, prim);
    /* The anchor for light leaving the hit point toward the previous vertex, where a step reads
     * it (gj_shade_set_anchor) */
    if (t_scatter >= 0.0f || prim < 0) gj_shade_set_anchor(&sd, &pt);
    if (t_scatter >= 0.0f) {
        gj_shade_medium_scatter(&sd, &pt, t_scatter);
        return;
    }
    if (prim < 0) {
        gj_shade_miss(&sd, &pt);
        return;
    }

    gj_shade_hit h;
    gj_shade_hit_setup(&sd, &pt, prim, &h);
    if (gj_shade_cut_out(&pt, &h)) return;
    if ((h.opt->flags & GJ_OPT_MEDIUM) && gj_shade_medium_false_interface(&sd, &pt, &h)) return;
    if (GJ_HAS_FEATURE(GJ_FEATURE_SHEETS) && (h.opt->flags & GJ_OPT_SHEET)) {
        gj_shade_sheet(&sd, &pt, &h);
        return;
    }
    int emits = gj_shade_hit_emits(&h);
    if (emits) gj_shade_set_anchor(&sd, &pt);
    if (gj_shade_unlit(&sd, &pt, &h)) return;
    gj_shade_emission(&sd, &pt, &h);
    /* The sample is final here (the steps below add nothing to it: next-event estimation goes to
     * the shadow stage): stored now, not held in registers across them. */
    gj_set_L(pt.ps, pt.L);
    if (!gj_shade_scatters(&sd, &pt, &h)) {
        gj_shade_finish(pt.ps, pt.flags);
        return;
    }

    gj_shade_scatter sc;   /* sc.w read where a step first needs it, not held across next-event estimation */
    sc.alive = 1;
    sc.diffuse_vertex = 0;
    float3 ng_side = h.front ? h.ng : -h.ng;   /* the geometric normal on the side the ray came from */
    gj_set_org(pt.ps, h.p);   /* rays leave with tmin = ray_eps; the shadow ray leaves from here even
                                 when the path ends at this vertex */
    float2 n_fb;   /* a volume boundary through the BSDF: the indices on its two sides (shade/volume_boundary.h) */
    int vol = gj_shade_volume_bsdf(&sd, &pt, &h, &n_fb);
    if ((h.opt->flags & GJ_OPT_MEDIUM) && !vol) {
        /* no vtx: a refraction stores an infinite pdf, an index-matched crossing keeps the
         * last scattering vertex for MIS as a sheet does */
        sc.w = gj_get_w(pt.ps);
        gj_shade_medium_boundary(&sd, &pt, &h, ng_side, &sc);
    } else {
        gj_set_vtx(pt.ps, h.p);
        /* normals on the front side of the mesh; the BSDF decides the side from wo */
        float3 ngf = h.ng;
        float3 ns = gj_shade_normal(&sd, &h, ngf);
        gj_bsdf bsdf = gj_shade_bsdf_setup(&sd, &pt, &h);
        if (vol) gj_shade_volume_indices(&sd, &pt, &bsdf, n_fb);
#ifndef GJ_NO_TANGENT_SPACE
        if (h.m->flags & GJ_MAT_TANGENT_SPACE) gj_shade_tangent_space(&sd, &pt, &h, ngf, &ns, &bsdf);
#endif
#ifdef GJ_NO_POLARIZATION
        if (!emits) gj_shade_set_anchor(&sd, &pt);   /* next-event estimation reads it */
#else
        if (!emits && gj_bsdf_may_depolarize(&bsdf)) gj_shade_set_anchor(&sd, &pt);
#endif
        gj_bsdf_frame bf = gj_bsdf_frame_at(&bsdf, ns, ngf, -pt.dir);   /* once for NEE and the bounce */
        int nee = !vol || GJ_VOLUME_NEE ? gj_shade_next_event(&sd, &pt, &bsdf, &bf, h.p, ngf, ng_side) : 0;
        if (vol) gj_shade_volume_shadow_stack(&sd, &pt, &h, ng_side);   /* before the bounce crosses the stack */
        sc.w = gj_get_w(pt.ps);
        gj_shade_bsdf_bounce(&sd, &pt, &bsdf, &bf, ngf, nee, &sc);
        if (vol) gj_shade_volume_cross(&sd, &pt, &h, ns, ngf, ng_side, &sc);
    }
    gj_shade_roulette(&sd, &pt, &sc);

    if (!sc.alive || !(sc.w > 0.0f)) {
        gj_shade_finish(pt.ps, pt.flags);
        return;
    }
    gj_set_w(pt.ps, sc.w);
    gj_set_dir(pt.ps, sc.wi);
    gj_set_flags(pt.ps, pt.flags | GJ_PATH_EXTEND);
}

__kernel GJ_SCALAR_WORK_ITEMS GJ_SHADE_WAVES void gj_shade(GJ_KERNEL_ARGS)
{
    uint i = get_global_id(0);
    if (i >= N) return;
    gj_slot ps = gj_slot_at(S, i);
    uint flags = gj_get_flags(ps);
    if (flags & GJ_PATH_EXTEND) gj_shade_slot(GJ_KERNEL_ARG_NAMES, ps, flags);
}
