/* Stage 3, shade: at the hit of every extension ray
 *  - a miss adds the environment (MIS-weighted against its importance sampling);
 *  - a front-face emitter adds its emission (MIS-weighted against the light
 *    sampling that could have produced it; one-sided, SCENES.md);
 *  - a back face of a one-sided material is black (the path ends);
 *  - next-event estimation prepares one shadow ray (the shadow stage tests it);
 *  - the BRDF is sampled (one lobe), the path state updated with the
 *    depolarizing rule (diffuse lobe) or the Jones rule (specular lobe),
 *    Russian roulette (from rr_depth after a diffuse lobe, else from 5 at least),
 *    and the extension ray stored.
 * Depth counts path segments as Mitsuba's max_depth: the camera ray is segment 1.
 *
 * Optics (kernels/render/optics_gpu.h):
 *  - a segment inside a medium applies T <- T gj_medium_segment(medium, -dir, ...)
 *    (the light travels along -dir) before anything else at its end;
 *  - a sheet is a pass-through vertex: T <- T J_sheet(-dir), the ray goes on
 *    straight from the hit (the last scattering vertex VTX and the BSDF pdf are
 *    kept for MIS), no BSDF sampling, no next-event estimation; it counts as a
 *    path vertex (Mitsuba's null BSDFs do);
 *  - a medium mesh's surface is a smooth dielectric (medium_boundary.h) between
 *    the medium the path is in and the one across; a refraction pushes (front face)
 *    or pops (back face) the path's medium stack. No next-event estimation from
 *    inside a medium (the boundary blocks shadow rays, as a refracting one does);
 *  - a polarized emitter's light has the coherency of emitter_polarization.h.
 * The next-event estimate is split for the shadow stage: SH_L (the parts whose
 * polarization no longer matters: the diffuse lobe depolarizes, so only the
 * intensity the shadow ray brings through its sheets counts) and the Jones term
 * SH_K, SH_M = T J_spec (Stokes(M J_sh C_e J_sh^H M^H) there). Scenes without
 * sheets and polarized emitters fold the specular part into SH_L (below).
 * GJ_NO_POLARIZATION builds the scalar transport (intensity only: Fresnel as the
 * unpolarized average, sheets as neutral filters), for measuring the cost. 
 *
 * Surfaces: the polarization BSDFs of kernels/materials/bsdf.h (glTF coated
 * diffuse with J_exit / J_enter around the depolarizing base, smooth and rough
 * dielectric and conductor, thin films), used as its usage notes say: a Jones lobe
 * is T <- T J; the diffuse base is the depolarizing rule of PHYSICS.md s. 2
 * applied to T J_exit, then T <- J_enter. Next-event estimation: the diffuse part
 * is anchor(T J_exit) times the unpolarized entry transmittance; the Jones part
 * is Stokes(T J C_e J^H T^H), computed here for unpolarized light with no sheets,
 * else deferred to the shadow stage (SH_M = T J). */
#define GJ_K0_PER_METRE(lambda_nm) (6.283185307f / ((lambda_nm) * 1e-9f))
/* Russian roulette after a non-diffuse scattering starts no earlier than this depth. */
#define GJ_RR_DEPTH_GLOSSY 5
#include "state.h"
#include "render/frame.h"
#include "render/jones_path.h"
#include "sampling/rng.h"
#include "sampling/warp.h"
#include "sampling/mis.h"
#include "materials/bsdf.h"
#include "materials/texture.h"
#include "materials/material_textures.h"
#include "lights/sample_light.h"
#include "spectral/uplift.h"
#include "render/optics_gpu.h"
#include "render/sheet.h"
#include "render/medium_boundary.h"
#include "lights/emitter_polarization.h"
#include "optics/media.h"

static inline void gj_finish(__global float *S, uint N, uint i, uint flags)
{
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float((flags | GJ_PATH_DONE) & ~GJ_PATH_EXTEND);
}

__kernel void gj_shade(__global float *S, uint N, __global const gj_frame *fr,
                       __global const float4 *tris, __global const float4 *tri_normals,
                       __global const float2 *tri_uvs, __global const int *tri_mat,
                       __global const int *tri_light, __global const gj_gpu_material *mats,
                       __global const gj_gpu_texture *textures, __global const uchar4 *texels,
                       __global const float *uplift, __global const gj_gpu_light *lights,
                       __global const float *light_cdf, __global const float4 *env_tex,
                       __global const float *env_cdf, __global const float *d65,
                       __global uint *counters, __global const gj_gpu_optics *optics,
                       __global const gj_medium_desc *media, __global const gj_gpu_bsdf *bsdfs,
                       __global const float *metal_nk)
{
    uint i = get_global_id(0);
    if (i >= N) return;
    uint flags = GJ_SU(S, N, GJ_S_FLAGS, i);
    if (!(flags & GJ_PATH_EXTEND)) return;
    flags &= ~(GJ_PATH_EXTEND | GJ_PATH_CAMERA);

    int depth = GJ_SI(S, N, GJ_S_DEPTH, i) + 1;   /* segments traced, this one included */
    GJ_SF(S, N, GJ_S_DEPTH, i) = as_float(depth);
    float3 dir = gj_state_load3(S, N, GJ_S_DIR, i);
    float3 org = gj_state_load3(S, N, GJ_S_ORG, i);
    float lambda = GJ_SF(S, N, GJ_S_LAMBDA, i);
    float pdf_prev = GJ_SF(S, N, GJ_S_PDF, i);
    float4 L = gj_state_load4(S, N, GJ_S_L, i);
    gj_rng rng = gj_rng_key(GJ_SU(S, N, GJ_S_PIXEL, i), GJ_SU(S, N, GJ_S_SAMPLE, i), fr->seed);
    int prim = GJ_SI(S, N, GJ_S_HIT_PRIM, i);

    /* The segment just traced crossed the medium on top of the stack. */
    int med_depth = (fr->optics_flags & GJ_SCENE_HAS_MEDIA) ? GJ_SI(S, N, GJ_S_MED, i) : 0;
    if (med_depth > 0 && prim >= 0) {
        __global const gj_gpu_optics *mo = &optics[GJ_SI(S, N, GJ_S_MED_STACK + med_depth - 1, i)];
        float len = GJ_SF(S, N, GJ_S_HIT_T, i);
        float att = 1.0f;
        if (mo->att[3] > 0.0f) {   /* KHR_materials_volume: intensity decays as c(lambda)^(l/d) */
            float c = fmax(gj_sigmoid_eval(mo->att[0], mo->att[1], mo->att[2], lambda), 1e-6f);
            att = exp(0.5f * log(c) * len / mo->att[3]);
        }
#ifndef GJ_NO_POLARIZATION
        cmat3 X = gj_medium_segment(&media[mo->medium], -dir, lambda, GJ_K0_PER_METRE(lambda), len);
        if (att != 1.0f) X = cm3_scale(X, att);
        gj_T_mul(S, N, i, flags, X);
        flags &= ~GJ_PATH_T_IDENTITY;
#else
        float2 nm = gj_medium_mean_index(&media[mo->medium], lambda);
        GJ_SF(S, N, GJ_S_W, i) *= att * att * exp(-2.0f * GJ_K0_PER_METRE(lambda) * nm.y * len);
#endif
    }

    float k_anchor;
    /* The anchor for light leaving the hit point toward the previous vertex
     * (d = the ray direction: P(d) = P(-d)). */
    float4 anchor = gj_vertex_anchor(S, N, i, flags, dir, vload3(0, fr->cam_right), &k_anchor);

    if (prim < 0) {
        if (fr->env_type != GJ_ENV_NONE) {
            float Le = gj_env_radiance(fr, env_tex, d65, dir, lambda);
            float mis = 1.0f;
            if (depth > 1 && fr->env_light >= 0)
                mis = gj_mis_power(pdf_prev, lights[fr->env_light].pmf * gj_env_pdf(fr, env_cdf, dir));
            L += (Le * mis) * anchor;
        }
        gj_state_store4(S, N, GJ_S_L, i, L);
        gj_finish(S, N, i, flags);
        return;
    }

    /* Hit geometry. */
    float u = GJ_SF(S, N, GJ_S_HIT_U, i), v = GJ_SF(S, N, GJ_S_HIT_V, i);
    float3 v0 = tris[3 * prim].xyz, v1 = tris[3 * prim + 1].xyz, v2 = tris[3 * prim + 2].xyz;
    float3 p = (1.0f - u - v) * v0 + u * v1 + v * v2;
    float3 ng = normalize(cross(v1 - v0, v2 - v0));
    int front = dot(ng, dir) < 0.0f;
    __global const gj_gpu_material *mat = &mats[tri_mat[prim]];
    int mflags = mat->flags;

    /* Base colour (texture sampled and uplifted per hit) and alpha. */
    float4 base = vload4(0, mat->base);
    float alpha_tex = 1.0f;
    int textured = mat->base_tex >= 0;
    float4 texc = (float4)(1.0f);
    if (textured) {
        float2 t0 = tri_uvs[6 * prim + mat->base_texcoord * 3 + 0];
        float2 t1 = tri_uvs[6 * prim + mat->base_texcoord * 3 + 1];
        float2 t2 = tri_uvs[6 * prim + mat->base_texcoord * 3 + 2];
        float2 uv = (1.0f - u - v) * t0 + u * t1 + v * t2;
        float2 uvx = (float2)(mat->tex_xf[0] * uv.x + mat->tex_xf[1] * uv.y + mat->tex_xf[2],
                              mat->tex_xf[3] * uv.x + mat->tex_xf[4] * uv.y + mat->tex_xf[5]);
        texc = gj_tex_sample_srgb(texels, textures[mat->base_tex], uvx);
        alpha_tex = texc.w;
    }
    if ((mflags & GJ_MAT_ALPHA_MASK) && base.w * alpha_tex < mat->alpha_cutoff) {
        /* Cut out: the ray goes on unchanged (not a path vertex). */
        gj_state_store3(S, N, GJ_S_ORG, i, p);
        GJ_SF(S, N, GJ_S_DEPTH, i) = as_float(depth - 1);
        GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(flags | GJ_PATH_EXTEND);
        return;
    }

    __global const gj_gpu_optics *opt = &optics[tri_mat[prim]];
    int oflags = opt->flags;
    if (oflags & GJ_OPT_SHEET) {
        /* A sheet: T <- T J(-dir), straight on; a path vertex without scattering. */
        if (fr->max_depth >= 0 && depth >= fr->max_depth) {
            gj_finish(S, N, i, flags);
            return;
        }
#ifndef GJ_NO_POLARIZATION
        gj_T_mul(S, N, i, flags, gj_sheet_jones(opt, -dir, ng, lambda));
        flags &= ~GJ_PATH_T_IDENTITY;
#else
        GJ_SF(S, N, GJ_S_W, i) *= gj_sheet_unpolarized(opt);
#endif
        gj_state_store3(S, N, GJ_S_ORG, i, p);
        GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(flags | GJ_PATH_EXTEND);
        return;
    }

    /* Emission: front face only. */
    if (front && mat->emit[3] > 0.0f) {
        /* emissiveTexture: the texel times emissiveFactor * strength, uplifted here */
        float Le = mat->emit_tex >= 0
                       ? gj_mat_emission_textured(mat, textures, texels, tri_uvs, uplift, d65, prim, u, v, lambda)
                       : gj_emission_coef(vload4(0, mat->emit), d65, lambda);
        float mis = 1.0f;
        int li = tri_light[prim];
        if (depth > 1 && li >= 0) {
            /* From the last scattering vertex (sheets passed since do not move it). */
            float3 vtx = isinf(pdf_prev) ? org : gj_state_load3(S, N, GJ_S_VTX, i);
            mis = gj_mis_power(pdf_prev, gj_tri_light_pdf(&lights[li], vtx, p, -dot(ng, dir)));
        }
#ifndef GJ_NO_POLARIZATION
        if (oflags & GJ_OPT_EMITTER_POL)
            L += (Le * mis) * gj_coherency_anchor(S, N, i, flags & GJ_PATH_DEPOLARIZED, GJ_SF(S, N, GJ_S_W, i),
                                                  gj_T_load(S, N, i, flags), gj_emitter_coherency(opt, -dir),
                                                  vload3(0, fr->cam_right));
        else
#endif
            L += (Le * mis) * anchor;
    }
    int boundary = oflags & GJ_OPT_MEDIUM;
    if (!front && !boundary && !(mflags & GJ_MAT_DOUBLE_SIDED) && !(bsdfs[tri_mat[prim]].transmission > 0.0f)) {
        /* one-sided: black back face (glass: the back face is its inside) */
        gj_state_store4(S, N, GJ_S_L, i, L);
        gj_finish(S, N, i, flags);
        return;
    }
    if (fr->max_depth >= 0 && depth >= fr->max_depth) {
        gj_state_store4(S, N, GJ_S_L, i, L);
        gj_finish(S, N, i, flags);
        return;
    }

    float w = GJ_SF(S, N, GJ_S_W, i);
    float3 wi;
    int alive = 1;
    int diffuse_vertex = 0;   /* the scattering here sampled the diffuse (depolarizing) lobe */
    if (!front) ng = -ng;   /* the geometric normal on the side the ray came from */
    gj_state_store3(S, N, GJ_S_ORG, i, p);
    gj_state_store3(S, N, GJ_S_VTX, i, p);
    if (boundary) {
        /* A medium's boundary: smooth dielectric between the medium the path is in
         * (n_a) and the one across the surface (n_b). */
        int here = tri_mat[prim];
        int top = med_depth > 0 ? GJ_SI(S, N, GJ_S_MED_STACK + med_depth - 1, i) : -1;
        int across = front ? here : (top == here ? (med_depth > 1 ? GJ_SI(S, N, GJ_S_MED_STACK + med_depth - 2, i) : -1) : top);
        int inside = front ? top : here;
        float2 n_a = inside >= 0 ? gj_medium_mean_index(&media[optics[inside].medium], lambda) : (float2)(1.0f, 0.0f);
        float2 n_b = across >= 0 ? gj_medium_mean_index(&media[optics[across].medium], lambda) : (float2)(1.0f, 0.0f);
        float3 n0 = tri_normals[3 * prim].xyz, n1 = tri_normals[3 * prim + 1].xyz, n2 = tri_normals[3 * prim + 2].xyz;
        float3 nb = (1.0f - u - v) * n0 + u * n1 + v * n2;
        float nbl = length(nb);
        nb = nbl > 0.0f ? nb / nbl : ng;
        if (dot(nb, ng) < 0.0f) nb = -nb;
        if (dot(nb, dir) >= -1e-4f) nb = ng;
        cmat3 J, Tcur;
        float wt;
#ifndef GJ_NO_POLARIZATION
        int t_id = flags & GJ_PATH_T_IDENTITY;
        if (!t_id) Tcur = gj_T_load(S, N, i, flags);
#else
        int t_id = 1;
#endif
        int crossed = gj_dielectric_boundary(dir, nb, n_a, n_b, gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_LOBE)),
                                             t_id ? 0 : &Tcur, &wi, &J, &wt);
        alive = crossed ? dot(wi, ng) < 0.0f : dot(wi, ng) > 0.0f;
        if (alive) {
#ifndef GJ_NO_POLARIZATION
            gj_mat_store(S, N, i, GJ_S_T, t_id ? J : cm3_mul(Tcur, J));
            flags &= ~GJ_PATH_T_IDENTITY;
#endif
            w *= wt;
            if (crossed) {
                if (front && med_depth < GJ_MEDIUM_STACK) {
                    GJ_SF(S, N, GJ_S_MED_STACK + med_depth, i) = as_float(here);
                    med_depth++;
                } else if (!front && top == here) {
                    med_depth--;
                }
                GJ_SF(S, N, GJ_S_MED, i) = as_float(med_depth);
            }
            GJ_SF(S, N, GJ_S_PDF, i) = INFINITY;
        }
    } else {
    /* The surface BSDF (kernels/materials/bsdf.h; normals on the front side of the
     * mesh, the BSDF decides the side from wo). */
    float3 wo = -dir;
    float3 ngf = front ? ng : -ng;   /* front-side geometric normal */
    float3 n0 = tri_normals[3 * prim].xyz, n1 = tri_normals[3 * prim + 1].xyz, n2 = tri_normals[3 * prim + 2].xyz;
    float3 ns = (1.0f - u - v) * n0 + u * n1 + v * n2;
    float nsl = length(ns);
    ns = nsl > 0.0f ? ns / nsl : ngf;
    if (dot(ns, ngf) < 0.0f) ns = -ns;
    float rho;
    if (textured) {
        float c[3];
        gj_uplift_lookup(uplift, texc.x * mat->base_rgb[0], texc.y * mat->base_rgb[1],
                         texc.z * mat->base_rgb[2], c);
        rho = gj_sigmoid_eval(c[0], c[1], c[2], lambda);
    } else {
        rho = gj_sigmoid_eval(base.x, base.y, base.z, lambda);
    }
    gj_bsdf bsdf;
    float film_t = gj_mat_film_t(mat, textures, texels, tri_uvs, prim, u, v);
    if (mat->mr_tex >= 0) {
        /* metallicRoughnessTexture: B scales metallic, G roughness (the same b for NEE and sampling) */
        float2 mr = gj_mat_mr_texel(mat, textures, texels, tri_uvs, prim, u, v);
        __global const gj_gpu_bsdf *rec = &bsdfs[tri_mat[prim]];
        bsdf = gj_bsdf_setup_mr(rec, metal_nk, lambda, rho, film_t, rec->metallic * mr.x,
                                gj_mat_alpha(mat->roughness * mr.y),
                                gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_ALPHA)));
    } else {
        bsdf = gj_bsdf_setup(&bsdfs[tri_mat[prim]], metal_nk, lambda, rho, film_t,
                             gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_ALPHA)));
    }
    float3 pe = p;   /* vertex; the rays leave with tmin = ray_eps (ORG, VTX stored above:
                        the shadow ray leaves from here even when the path ends at this vertex) */
    float3 cam_right = vload3(0, fr->cam_right);
    float3 ng_side = ng;   /* the geometric normal on wo's side */

    /* Next-event estimation (not from inside a medium, not at a delta-only surface). */
    gj_light_sample ls;
    float2 ul = gj_rng_2d(rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_POS));
    if (med_depth == 0 && !gj_bsdf_has_smooth_only(&bsdf) &&
        gj_sample_light(fr, lights, light_cdf, env_tex, env_cdf, d65, pe, lambda,
                        gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_PICK)), ul, &ls)
        && (bsdf.kind == GJ_BSDF_DIELECTRIC || dot(ls.wi, ng_side) > 0.0f)) {
        if (ls.prim >= 0 && mats[tri_mat[ls.prim]].emit_tex >= 0)   /* textured emitter: Li at the sampled point */
            ls.Li = gj_mat_emission_textured(&mats[tri_mat[ls.prim]], textures, texels, tri_uvs, uplift, d65,
                                             ls.prim, ls.bary.x, ls.bary.y, lambda);
        gj_bsdf_value bv = gj_bsdf_eval(&bsdf, ns, ngf, wo, ls.wi);
        int delta_light = isinf(ls.pdf);
        float c_d = 0.0f, c_s = 0.0f;
        if (bv.flags & GJ_BSDF_LOBE_DEPOL)
            c_d = ls.Li * bv.value_depol * (delta_light ? 1.0f : gj_mis_power(ls.pdf, bv.pdf_depol) / ls.pdf);
        if (bv.flags & GJ_BSDF_LOBE_JONES)
            c_s = ls.Li * bv.value_jones * (delta_light ? 1.0f : gj_mis_power(ls.pdf, bv.pdf_jones) / ls.pdf);
        int emat = ls.prim >= 0 ? tri_mat[ls.prim] : -1;
        if (emat >= 0 && !(optics[emat].flags & GJ_OPT_EMITTER_POL)) emat = -1;
        float4 shl = (float4)(0.0f);
        float k_s = 0.0f;
        float wcur = GJ_SF(S, N, GJ_S_W, i);
#ifndef GJ_NO_POLARIZATION
        int polarized_light = emat >= 0 || (fr->optics_flags & GJ_SCENE_HAS_SHEETS);
        if (c_d > 0.0f) {
            /* Diffuse base: the depolarizing rule through the coat's exit (J_exit),
             * times the unpolarized entry transmittance (exact for unpolarized light;
             * light polarized by sheets on the shadow ray sees the entry coat's average). */
            float4 anc = (bv.flags & GJ_BSDF_BARE_BASE) ? anchor
                : gj_coherency_anchor(S, N, i, flags & GJ_PATH_DEPOLARIZED, wcur,
                                      cm3_mul(gj_T_load(S, N, i, flags), gj_jones_iface_matrix(bv.J_exit)),
                                      cm3_scale(cm3_projector(wo), 0.5f), cam_right);
            shl += (c_d * bv.t_enter) * anc;
        }
        if (c_s > 0.0f) {
            cmat3 M = cm3_mul(gj_T_load(S, N, i, flags), gj_jones_iface_matrix(bv.J));
            if (polarized_light) {
                gj_mat_store(S, N, i, GJ_S_SH_M, M);
                k_s = c_s * wcur;
            } else {
                shl += c_s * gj_coherency_anchor(S, N, i, flags & GJ_PATH_DEPOLARIZED, wcur, M,
                                                 cm3_scale(cm3_projector(ls.wi), 0.5f), cam_right);
            }
        }
#else
        /* bv.J_exit and bv.J are set only for the lobes present (c_d, c_s > 0) */
        float t_exit = (bv.flags & GJ_BSDF_BARE_BASE) || !(c_d > 0.0f) ? 1.0f : 0.5f * (cx_abs2(bv.J_exit.a_s) + cx_abs2(bv.J_exit.a_p));
        float t_jones = c_s > 0.0f ? 0.5f * (cx_abs2(bv.J.a_s) + cx_abs2(bv.J.a_p)) : 0.0f;
        shl = (c_d * bv.t_enter * t_exit + c_s * t_jones) * anchor;
#endif
        if (k_s > 0.0f || shl.x > 0.0f) {
            gj_state_store4(S, N, GJ_S_SH_L, i, shl);
            GJ_SF(S, N, GJ_S_SH_K, i) = k_s;
            GJ_SF(S, N, GJ_S_SH_EMAT, i) = as_float(emat);
            GJ_SF(S, N, GJ_S_SH_DEPTH, i) = as_float(depth);
            gj_state_store3(S, N, GJ_S_SH_DIR, i, ls.wi);
            GJ_SF(S, N, GJ_S_SH_TMAX, i) = isinf(ls.dist) ? INFINITY : ls.dist * (1.0f - 1e-4f);
            flags |= GJ_PATH_SHADOW;
            flags = (flags & GJ_PATH_DEPOLARIZED) ? (flags | GJ_PATH_SH_DEPOL) : (flags & ~GJ_PATH_SH_DEPOL);
        }
    }

    /* BSDF sampling: one lobe. */
    float2 ub = gj_rng_2d(rng, gj_vertex_dim(depth, GJ_DIM_BSDF));
    gj_bsdf_sampled r = gj_bsdf_sample(&bsdf, ns, ngf, wo, gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_LOBE)), ub.x, ub.y);
    wi = r.wi;
    alive = !(r.flags & GJ_BSDF_ABSORBED) && r.weight > 0.0f;
    if (alive) {
#ifndef GJ_NO_POLARIZATION
        if (r.flags & GJ_BSDF_DEPOLARIZING) {
            /* Diffuse base under the coat: T J_exit, the depolarizing rule, T <- J_enter. */
            int bare = r.flags & GJ_BSDF_BARE_BASE;
            if (bare) {
                if (!(flags & GJ_PATH_DEPOLARIZED)) {
                    gj_state_store4(S, N, GJ_S_STOKES, i, anchor / w);
                    flags |= GJ_PATH_DEPOLARIZED;
                } else {
                    w *= k_anchor;   /* w <- w ||T P(w_o)||^2 / 2 */
                }
                flags |= GJ_PATH_T_IDENTITY;
            } else {
                cmat3 Te = cm3_mul(gj_T_load(S, N, i, flags), gj_jones_iface_matrix(r.J));
                float4 a = gj_coherency_anchor(S, N, i, flags & GJ_PATH_DEPOLARIZED, 1.0f, Te,
                                               cm3_scale(cm3_projector(wo), 0.5f), cam_right);
                if (!(flags & GJ_PATH_DEPOLARIZED)) {
                    gj_state_store4(S, N, GJ_S_STOKES, i, a);
                    flags |= GJ_PATH_DEPOLARIZED;
                } else {
                    w *= 0.5f * cm3_frobenius2(cm3_mul(Te, cm3_projector(wo)));   /* ||T J_exit P(wo)||^2 / 2 */
                }
                gj_mat_store(S, N, i, GJ_S_T, gj_jones_iface_matrix(r.J_enter));
                flags &= ~GJ_PATH_T_IDENTITY;
            }
        } else {
            gj_T_times_interface(S, N, i, flags & GJ_PATH_T_IDENTITY, r.J.s, r.J.p_in, r.J.p_out, r.J.a_s, r.J.a_p);
            flags &= ~GJ_PATH_T_IDENTITY;
        }
#else
        if (r.flags & GJ_BSDF_DEPOLARIZING) {
            if (!(r.flags & GJ_BSDF_BARE_BASE))
                w *= 0.25f * (cx_abs2(r.J.a_s) + cx_abs2(r.J.a_p)) * (cx_abs2(r.J_enter.a_s) + cx_abs2(r.J_enter.a_p));
            if (!(flags & GJ_PATH_DEPOLARIZED)) {
                gj_state_store4(S, N, GJ_S_STOKES, i, (float4)(1.0f, 0.0f, 0.0f, 0.0f));
                flags |= GJ_PATH_DEPOLARIZED;
            }
        } else {
            w *= 0.5f * (cx_abs2(r.J.a_s) + cx_abs2(r.J.a_p));
        }
#endif
        w *= r.weight;
        GJ_SF(S, N, GJ_S_PDF, i) = (r.flags & GJ_BSDF_DELTA) ? INFINITY : r.pdf;
        diffuse_vertex = (r.flags & GJ_BSDF_DEPOLARIZING) != 0;
    }
    } /* not a medium boundary */

    /* Russian roulette on an estimate of the throughput to the sensor: from rr_depth
     * after a diffuse scattering, from max(rr_depth, GJ_RR_DEPTH_GLOSSY) after any
     * other. The direct light of a vertex comes from its next-event estimate and,
     * MIS-weighted, from the emitter the BSDF-sampled ray hits next: the estimate
     * takes nearly all of it at a diffuse vertex, the BSDF sample most of it at a
     * glossy one (and all at a delta one), so only a diffuse vertex can end the
     * path at once for little variance (measured in docs/rendering.md). */
    if (alive && depth >= (diffuse_vertex ? fr->rr_depth : max(fr->rr_depth, GJ_RR_DEPTH_GLOSSY))) {
        float est = w * ((flags & GJ_PATH_DEPOLARIZED) ? GJ_SF(S, N, GJ_S_STOKES, i) : 1.0f);
        if (!(flags & GJ_PATH_T_IDENTITY)) {
            float t2 = 0.0f;
            for (int k = 0; k < 18; k++) { float e = GJ_SF(S, N, GJ_S_T + k, i); t2 += e * e; }
            est *= 0.5f * t2;
        }
        if (med_depth > 0) {
            /* Without the radiance compression (n_outside / n_inside)^2 of entering the
             * medium (pbrt-v4's etaScale): it is undone on the way out, and a throughput
             * estimate that counts it kills most paths inside glass at depth >= rr_depth. */
            float n_in = gj_medium_mean_index(&media[optics[GJ_SI(S, N, GJ_S_MED_STACK + med_depth - 1, i)].medium], lambda).x;
            est *= n_in * n_in;
        }
        float q = fmin(est, 0.95f);
        if (gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_RR)) >= q) alive = 0;
        else w /= q;
    }

    gj_state_store4(S, N, GJ_S_L, i, L);
    if (!alive || !(w > 0.0f)) {
        gj_finish(S, N, i, flags);
        return;
    }
    GJ_SF(S, N, GJ_S_W, i) = w;
    gj_state_store3(S, N, GJ_S_DIR, i, wi);
    GJ_SF(S, N, GJ_S_FLAGS, i) = as_float(flags | GJ_PATH_EXTEND);
}
