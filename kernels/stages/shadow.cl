/* Stage 4, shadow: the pending next-event ray of every path. Without sheets in the
 * scene it is an any-hit test. With sheets it walks the successive hits along the
 * ray: a sheet multiplies the shadow ray's Jones matrix (J_sh <- J_sh J_sheet: the
 * first sheet met from the vertex is the last the light crosses, as on a path) and
 * counts as a path vertex (a contribution past Mitsuba's max_depth is dropped, so
 * that the means agree with BSDF sampling through the sheets); a surface cut out by
 * its alpha MASK is passed (not a vertex, as for extension rays), an alphaMode BLEND
 * surface passes 1 - alpha of the light (the expectation of the extension rays'
 * stochastic transparency); any other surface blocks, except a medium boundary the
 * path would cross straight (kernels/media/shadow_crossing.h: an index-matched true
 * interface, a false interface of nested or overlapping media), which is passed like a
 * sheet (a vertex for max_depth where the path's crossing is one: not at a false
 * interface). The media along the ray attenuate it: each stretch inside a medium is a
 * Jones matrix in J_sh (absorption, birefringence, KHR attenuation and the scattering
 * extinction exp(-sigma_s l): kernels/media/transfer.h), from the stretch nearest the
 * vertex (the path's medium) on.
 * The contribution the shade stage prepared (shade.cl) is then
 *   SH_L trace(J_sh C_e J_sh^H) + SH_K Stokes(M J_sh C_e J_sh^H M^H)
 * with C_e the emitter's normalized coherency (trace 1) for light travelling along
 * -dir (kernels/lights/emitter_polarization.h). */
#include "stages/kernel_args.h"
#include "stages/group_count.h"
#include "render/path_state.h"
#include "render/jones_path.h"
#include "render/optics_gpu.h"
#include "render/sheet.h"
#include "lights/emitter_polarization.h"
#include "lights/light_gpu.h"
#include "lights/sky.h"
#include "geometry/bvh_traverse.h"
#include "materials/material_textures.h"
#include "media/shadow_crossing.h"
#include "media/transfer.h"

#define GJ_SHADOW_MAX_SHEETS 16

#ifndef GJ_NO_POLARIZATION
/* Out-of-line calls on GPUs, where they were measured to hold the stage's registers down (make
 * occupancy, docs/gpu.md): on NVIDIA the whole step of the replay (its state in memory, not
 * spilled around the stretch's matrix: sm_90 under the cap of 96, 664 -> 480 bytes of stack),
 * on AMD only the stretch's matrix (gfx90a: 1 -> 2 waves, no VGPR spill). On CPUs both are
 * forced inline (Intel's CPU compiler once mixed lanes in out-of-line calls): the same code as one
 * loop. */
#if defined(GJ_TARGET_GPU) && (defined(__NVPTX__) || defined(__NV_CL_C_VERSION))
#define GJ_SHADOW_STEP_CALL __attribute__((noinline)) static
#else
#define GJ_SHADOW_STEP_CALL GJ_FORCE_INLINE
#endif
#if defined(GJ_TARGET_GPU) && (defined(__AMDGCN__) || defined(__AMD__))
#define GJ_SHADOW_STRETCH_OUT_OF_LINE 1
#endif

/* The replay's state (stages/shadow.cl): the product so far, the ray, the medium stack. */
typedef struct gj_shadow_replay {
    cmat3 J;
    float3 org, dir;
    float lambda, tmax, t_prev;
    gj_shadow_stack stk;
    int med_d;
} gj_shadow_replay;

#ifdef GJ_SHADOW_STRETCH_OUT_OF_LINE
/* The stretch's matrix X out of line on AMD, returned as a vector, entry k (re, im) in lane k:
 * the AMDGPU calling convention returns a vector in VGPRs but a struct of more than 16
 * registers (a cmat3 is 18) through scratch. J stays with the caller, in VGPRs. (J by address,
 * J <- J X in the call, kept the replay's whole state in scratch: gfx90a 544 bytes; now 400,
 * the traversal stack's 388 and the call's stack alignment, 250 VGPRs, 2 waves.) */
__attribute__((noinline)) static ulong16 gj_shadow_stretch_matrix(__global const gj_gpu_optics *mo,
                                                                  __global const gj_medium_desc *media, float3 w,
                                                                  float lambda, float len)
{
    cmat3 X = gj_medium_transfer(mo, media, w, lambda, len, 1);
    return (ulong16)(as_ulong(X.m[0]), as_ulong(X.m[1]), as_ulong(X.m[2]), as_ulong(X.m[3]), as_ulong(X.m[4]),
                     as_ulong(X.m[5]), as_ulong(X.m[6]), as_ulong(X.m[7]), as_ulong(X.m[8]), 0, 0, 0, 0, 0, 0, 0);
}
#endif

/* J <- J X, X the Jones matrix of len inside the medium of material mo (media/transfer.h). The
 * same product on every device. */
GJ_FORCE_INLINE void gj_shadow_stretch(cmat3 *J, __global const gj_gpu_optics *mo,
                                       __global const gj_medium_desc *media, float3 w, float lambda, float len)
{
#ifdef GJ_SHADOW_STRETCH_OUT_OF_LINE
    ulong16 x = gj_shadow_stretch_matrix(mo, media, w, lambda, len);
    cmat3 X;
    X.m[0] = as_float2(x.s0); X.m[1] = as_float2(x.s1); X.m[2] = as_float2(x.s2);
    X.m[3] = as_float2(x.s3); X.m[4] = as_float2(x.s4); X.m[5] = as_float2(x.s5);
    X.m[6] = as_float2(x.s6); X.m[7] = as_float2(x.s7); X.m[8] = as_float2(x.s8);
    *J = cm3_mul(*J, X);
#else
    *J = cm3_mul(*J, gj_medium_transfer(mo, media, w, lambda, len, 1));
#endif
}

/* One step of the replay: the stretch in the medium up to crossing prim (last: up to tmax, where
 * finite), then the crossing, a sheet's matrix or the medium stack updated. Returns 0 after the
 * last stretch. */
GJ_SHADOW_STEP_CALL int gj_shadow_replay_step(gj_shadow_replay *r, int prim, int last, int has_media,
                                              __global const gj_gpu_optics *optics,
                                              __global const gj_medium_desc *media, __global const float4 *tris,
                                              __global const int *tri_mat)
{
    float3 ng = (float3)(0.0f);
    float t = r->tmax;
    float3 dir = r->dir;
    if (!last) {   /* the crossing's distance from its plane */
        float3 v0 = tris[3 * prim].xyz, v1 = tris[3 * prim + 1].xyz, v2 = tris[3 * prim + 2].xyz;
        ng = cross(v1 - v0, v2 - v0);
        t = dot(v0 - r->org, ng) / dot(dir, ng);
    }
    int cur = gj_shadow_medium(r->stk, r->med_d);
    if (has_media && cur >= 0 && (!last || isfinite(t)))
        gj_shadow_stretch(&r->J, &optics[cur], media, -dir, r->lambda, t - r->t_prev);
    if (last) return 0;
    r->t_prev = t;
    __global const gj_gpu_optics *o = &optics[tri_mat[prim]];
    if (o->flags & GJ_OPT_SHEET) r->J = cm3_mul(r->J, gj_sheet_jones(o, -dir, ng, r->lambda));
    else if (has_media)
        gj_shadow_cross(optics, media, &r->stk, &r->med_d, tri_mat[prim], dot(ng, dir) < 0.0f, r->lambda);
    return 1;
}
#endif

#ifndef GJ_NO_POLARIZATION
/* The emitter's normalized coherency for light arriving along -dir (formed after the walk's
 * replay, so that it is not live across it). */
/* 1: the shadow ray's emitter sends unpolarized light (gj_emitter_coherency's P(w)/2: not the
 * --sky, no GJPT_emitter_polarization). */
GJ_INLINE int gj_shadow_emitter_unpolarized(gj_slot ps, __global const gj_gpu_optics *optics)
{
    int emat = gj_get_sh_emat(ps);
    return emat != GJ_LIGHT_PRIM_SKY && !(emat >= 0 && (optics[emat].flags & GJ_OPT_EMITTER_POL));
}

GJ_INLINE cmat3 gj_shadow_emitter_coherency(gj_slot ps, __global const gj_gpu_optics *optics,
                                            __global const float4 *env_tex, float3 dir)
{
    int emat = gj_get_sh_emat(ps);
    return emat == GJ_LIGHT_PRIM_SKY ? gj_sky_coherency(env_tex, dir, gj_get_lambda(ps))   /* --sky */
                                     : gj_emitter_coherency(emat >= 0 ? &optics[emat] : 0, -dir);
}
#endif

/* The pending next-event ray of slot ps, whose flags say GJ_PATH_SHADOW. */
GJ_FORCE_INLINE void gj_shadow_slot(GJ_KERNEL_ARGS, gj_slot ps, uint flags)
{
    gj_set_flags(ps, flags & ~(GJ_PATH_SHADOW | GJ_PATH_SH_TMIN0));
    float tmin = (flags & GJ_PATH_SH_TMIN0) ? 0.0f : fr->ray_eps;   /* 0 from a medium scattering point */
    /* Each field is read where it is needed, so that no more than the ray is live across a
     * traversal (GPU registers). */
    float3 org = gj_get_org(ps);
    float3 dir = gj_get_sh_dir(ps);
    float tmax = gj_get_sh_tmax(ps);
    int opt_flags = fr->optics_flags;
#ifdef GJ_SHADOW_ANY_HIT_ONLY
    /* built so for scenes with neither sheets nor cut-outs (host/render/render.c): without the
     * walk's code the kernel needs the registers of one any-hit traversal only */
    const int walk = 0;
#else
    const int walk = opt_flags & (GJ_SCENE_HAS_SHEETS | GJ_SCENE_HAS_CUTOUTS | GJ_SCENE_HAS_MEDIA);
#endif
    int n_sheets = 0;   /* sheets and medium boundaries crossed */
    int n_false = 0;    /* of which false interfaces (no path vertex, render/medium_stack.h) */
    float vis = 1.0f;   /* the product of the BLEND surfaces' 1 - alpha along the ray */
#if defined(GJ_SHADOW_ANY_HIT_ONLY) || defined(GJ_SHADOW_NO_MEDIA)
    /* built so for scenes without media (host/render/render.c): no medium code, the registers
     * of the walk through sheets and cut-outs alone */
    const int has_media = 0;
#else
    const int has_media = opt_flags & GJ_SCENE_HAS_MEDIA;
#endif
    int med_d0 = has_media ? gj_shadow_stack_depth(ps, flags) : 0;
    /* the shadow ray's medium stack packed, loaded once: the walk's copy starts from it, and so does the replay's */
    gj_shadow_stack stk0 = has_media ? gj_shadow_stack_start(ps, flags, med_d0) : 0;
#ifndef GJ_NO_POLARIZATION
    /* the triangles of the sheets met, in order: their Jones matrices are multiplied after
     * the walk (the same products in the same order), not kept live across its traversals */
    int sheet_prim[GJ_SHADOW_MAX_SHEETS];
#else
    float tsh = 1.0f;
    float t_prev = 0.0f;
#endif
    if (!walk) {
        if (gj_bvh_any(nodes, fr->bvh_extent, org, dir, tmin, tmax)) return;
        if (!(opt_flags & GJ_SCENE_HAS_POL_EMITTERS)) {
            /* Unpolarized light, nothing between: the prepared contribution as it is. */
            gj_set_L(ps, gj_get_L(ps) + gj_get_sh_L(ps));
            return;
        }
    } else {
        int med_d = med_d0;
        gj_shadow_stack stk = stk0;
        for (;;) {
            gj_hit hit;
            if (!gj_bvh_closest(nodes, fr->bvh_extent, org, dir, tmin, tmax, &hit)) break;
            int m = tri_mat[hit.prim];
            float pass = gj_mat_pass_fraction(&mats[m], textures, texels, tri_uvs, tri_colors, hit.prim, hit.u, hit.v);
            if (pass > 0.0f) {   /* MASK cut out (1) or BLEND (1 - alpha of the light goes on) */
                vis *= pass;
                tmin = hit.t + fr->ray_eps;
                continue;
            }
            __global const gj_gpu_optics *o = &optics[m];
            if (!(o->flags & (GJ_OPT_SHEET | (has_media ? GJ_OPT_MEDIUM : 0)))) return;   /* opaque: blocked */
            if (n_sheets == GJ_SHADOW_MAX_SHEETS) return;
#ifdef GJ_NO_POLARIZATION
            int cur = gj_shadow_medium(stk, med_d);
#endif
            int crossed = 1;   /* 1: a sheet or an index-matched boundary (a vertex), 2: a false interface */
            if (has_media && (o->flags & GJ_OPT_MEDIUM)) {
                crossed = gj_shadow_cross(optics, media, &stk, &med_d, m, gj_shadow_front(tris, hit.prim, dir),
                                          gj_get_lambda(ps));
                if (!crossed) return;   /* a refracting boundary */
            }
            n_false += crossed == 2;
            if (crossed == 1 && fr->max_depth >= 0 && gj_get_sh_depth(ps) + n_sheets - n_false + 1 >= fr->max_depth)
                return;
#ifndef GJ_NO_POLARIZATION
            sheet_prim[n_sheets] = hit.prim;
#else
            if (has_media && cur >= 0)
                tsh *= gj_medium_transfer_scalar(&optics[cur], media, gj_get_lambda(ps), hit.t - t_prev, 1);
            t_prev = hit.t;
            if (o->flags & GJ_OPT_SHEET) tsh *= gj_sheet_unpolarized(o);
#endif
            n_sheets++;
            tmin = hit.t + fr->ray_eps;
        }
#ifdef GJ_NO_POLARIZATION
        int cur = gj_shadow_medium(stk, med_d);
        if (has_media && cur >= 0 && isfinite(tmax))
            tsh *= gj_medium_transfer_scalar(&optics[cur], media, gj_get_lambda(ps), tmax - t_prev, 1);
#endif
    }
    if (vis < 1.0f && !(vis > 0.0f)) return;   /* a BLEND surface of alpha 1 */
#ifndef GJ_NO_POLARIZATION
    cmat3 C = cm3_zero();   /* read only where the emitter is polarized or the ray crossed something */
    int unpolarized = 0;
    if (n_sheets || med_d0 > 0) {
        /* The walk replayed: a stretch inside a medium before each crossing (its distance from
         * the crossing's plane) and after the last (to tmax), the sheet's matrix at a sheet,
         * the medium stack updated at a boundary (already checked to pass). One place computes
         * a stretch's matrix (its code, the largest of the stage's, inlined once). */
        gj_shadow_replay r;
        r.J = cm3_identity();
        r.org = org;
        r.dir = dir;
        r.lambda = gj_get_lambda(ps);
        r.tmax = tmax;
        r.t_prev = 0.0f;
        r.med_d = med_d0;
        r.stk = stk0;
        int k = 0;
        while (gj_shadow_replay_step(&r, k < n_sheets ? sheet_prim[k] : 0, k == n_sheets, has_media, optics, media,
                                     tris, tri_mat))
            k++;
        cmat3 Jsh = r.J;
        C = gj_shadow_emitter_coherency(ps, optics, env_tex, dir);
        C = cm3_mul(Jsh, cm3_mul(C, cm3_adjoint(Jsh)));
    } else if (!(unpolarized = gj_shadow_emitter_unpolarized(ps, optics))) {
        C = gj_shadow_emitter_coherency(ps, optics, env_tex, dir);
    }
    /* unpolarized: C = P(-dir)/2, trace 1, the anchor from sh_M s1 and sh_M s2 (no 3x3 product) */
    float4 L = gj_get_L(ps);
    float4 shl = gj_get_sh_L(ps);
    if (vis < 1.0f) shl *= vis;   /* (1 exactly without BLEND surfaces: the same sums as before) */
    L += (unpolarized ? 1.0f : cm3_trace(C).x) * shl;
    float ks = gj_get_sh_k(ps) * vis;
    float k_light;
    if (ks > 0.0f)
        L += unpolarized ? gj_projector_anchor(ps, flags & GJ_PATH_SH_DEPOL, ks, gj_get_sh_M(ps), -dir,
                                               vload3(0, fr->cam_right), &k_light)
                         : gj_coherency_anchor(ps, flags & GJ_PATH_SH_DEPOL, ks, gj_get_sh_M(ps), C,
                                               vload3(0, fr->cam_right));
#else
    float4 L = gj_get_L(ps);
    float4 shl = gj_get_sh_L(ps);
    if (vis < 1.0f) shl *= vis;
    L += tsh * shl;
#endif
    gj_set_L(ps, L);
}

__kernel GJ_SCALAR_WORK_ITEMS void gj_shadow(GJ_KERNEL_ARGS)
{
    /* counters[3] += shadow rays traced (for --profile). */
    __local uint n_rays;
    uint i = get_global_id(0);
    gj_slot ps = gj_slot_at(S, i);
    uint flags = i < N ? gj_get_flags(ps) : 0u;
    gj_group_count(&n_rays, (flags & GJ_PATH_SHADOW) != 0, &counters[3]);
    if (flags & GJ_PATH_SHADOW) gj_shadow_slot(GJ_KERNEL_ARG_NAMES, ps, flags);
}
