/* Stage 3, shade: at the hit of every extension ray
 *  - a miss adds the environment (MIS-weighted against its importance sampling);
 *  - a front-face emitter adds its emission (MIS-weighted against the light
 *    sampling that could have produced it; one-sided, SCENES.md);
 *  - a back face of a one-sided material is black (the path ends);
 *  - next-event estimation prepares one shadow ray (the shadow stage tests it);
 *  - the BRDF is sampled (one lobe), the path state updated with the
 *    depolarizing rule (diffuse lobe) or the Jones rule (specular lobe),
 *    Russian roulette from rr_depth, and the extension ray stored.
 * Depth counts path segments as Mitsuba's max_depth: the camera ray is segment 1.
 *
 * Polarization (PHYSICS.md s. 2, kernels/render/jones_path.h): every radiance
 * that reaches the path here is unpolarized (emitters and environment emit
 * unpolarized light, the diffuse base depolarizes), and the specular lobe's
 * Jones matrix J = r (s s^T + p_o p_i^T) maps the transverse plane of the
 * incident light onto that of the outgoing direction times a scalar r. For such
 * light J C_e J^H = |r|^2 L P(w_o)/2, so every contribution of a vertex is a
 * scalar times the vertex anchor gj_vertex_anchor (w Stokes(T P T^H / 2), or
 * w ||T P||^2/2 stokes_sensor after depolarization). When J becomes a Fresnel
 * Jones matrix (r_s != r_p) the specular NEE term must use Stokes(T J C_e J^H T^H)
 * instead: see gj_specular_jones below, the one place that builds J. */
#include "../state.h"
#include "../render/frame.h"
#include "../render/jones_path.h"
#include "../sampling/rng.h"
#include "../sampling/warp.h"
#include "../sampling/mis.h"
#include "../materials/gltf_pbr.h"
#include "../materials/texture.h"
#include "../lights/sample_light.h"
#include "../spectral/uplift.h"

/* The specular lobe's Jones matrix for light arriving along d_in (travel
 * direction) reflected about microfacet normal m into w_o: the s/p frame of
 * PHYSICS.md s. 3 and the reflection amplitudes. Here r_s = -r, r_p = r with
 * r = sqrt(F) of the scalar (Schlick) Fresnel of the glTF model; a perfect
 * mirror is r_s = -1, r_p = +1. */
static inline void gj_specular_jones(float3 d_in, float3 m, float3 w_o, float F,
                              float3 *s, float3 *p_i, float3 *p_o, float2 *r_s, float2 *r_p)
{
    float3 c = cross(d_in, m);
    float l = length(c);
    if (l > 1e-6f) c /= l;
    else { float3 b; gj_onb(d_in, &c, &b); }
    *s = c;
    *p_i = cross(d_in, c);
    *p_o = cross(w_o, c);
    float r = sqrt(fmax(F, 0.0f));
    *r_s = (float2)(-r, 0.0f);
    *r_p = (float2)(r, 0.0f);
}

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
                       __global uint *counters)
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

    /* Emission: front face only. */
    if (front && mat->emit[3] > 0.0f) {
        float Le = gj_emission_coef(vload4(0, mat->emit), d65, lambda);
        float mis = 1.0f;
        int li = tri_light[prim];
        if (depth > 1 && li >= 0)
            mis = gj_mis_power(pdf_prev, gj_tri_light_pdf(&lights[li], org, p, -dot(ng, dir)));
        L += (Le * mis) * anchor;
    }
    if (!front && !(mflags & GJ_MAT_DOUBLE_SIDED)) {   /* one-sided: black back face */
        gj_state_store4(S, N, GJ_S_L, i, L);
        gj_finish(S, N, i, flags);
        return;
    }
    if (fr->max_depth >= 0 && depth >= fr->max_depth) {
        gj_state_store4(S, N, GJ_S_L, i, L);
        gj_finish(S, N, i, flags);
        return;
    }

    /* Shading frame on the side the ray came from. */
    if (!front) ng = -ng;
    float3 wo = -dir;
    float3 n0 = tri_normals[3 * prim].xyz, n1 = tri_normals[3 * prim + 1].xyz, n2 = tri_normals[3 * prim + 2].xyz;
    float3 ns = (1.0f - u - v) * n0 + u * n1 + v * n2;
    float nsl = length(ns);
    ns = nsl > 0.0f ? ns / nsl : ng;
    if (dot(ns, ng) < 0.0f) ns = -ns;
    if (dot(ns, wo) <= 1e-4f) ns = ng;
    float3 tt, bb;
    gj_onb(ns, &tt, &bb);
    float3 wo_l = (float3)(dot(wo, tt), dot(wo, bb), dot(wo, ns));

    gj_pbr pbr;
    if (textured) {
        float c[3];
        gj_uplift_lookup(uplift, texc.x * mat->base_rgb[0], texc.y * mat->base_rgb[1],
                         texc.z * mat->base_rgb[2], c);
        pbr.rho = gj_sigmoid_eval(c[0], c[1], c[2], lambda);
    } else {
        pbr.rho = gj_sigmoid_eval(base.x, base.y, base.z, lambda);
    }
    pbr.metallic = mat->metallic;
    pbr.alpha = mat->alpha;
    pbr.f0 = mat->spec_f0;
    pbr.f90 = mat->spec_f90;
    float q_spec = gj_pbr_spec_prob(&pbr, wo_l.z);
    float q_diff = 1.0f - q_spec;
    float3 pe = p;   /* vertex; the rays leave with tmin = ray_eps */
    /* The shadow ray leaves from here even when the path ends at this vertex. */
    gj_state_store3(S, N, GJ_S_ORG, i, pe);

    /* Next-event estimation. */
    gj_light_sample ls;
    float2 ul = gj_rng_2d(rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_POS));
    if (gj_sample_light(fr, lights, light_cdf, env_tex, env_cdf, d65, pe, lambda,
                        gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_LIGHT_PICK)), ul, &ls)
        && dot(ls.wi, ng) > 0.0f) {
        float3 wi_l = (float3)(dot(ls.wi, tt), dot(ls.wi, bb), dot(ls.wi, ns));
        if (wi_l.z > 0.0f) {
            float f_d, f_s, p_d, p_s;
            gj_pbr_eval(&pbr, wo_l, wi_l, &f_d, &f_s);
            float c;
            if (isinf(ls.pdf)) {
                c = ls.Li * (f_d + f_s) * wi_l.z;
            } else {
                p_d = gj_cosine_hemisphere_pdf(wi_l.z);
                p_s = q_spec > 0.0f ? gj_ggx_reflect_pdf(wo_l, normalize(wo_l + wi_l), pbr.alpha) : 0.0f;
                c = ls.Li * wi_l.z / ls.pdf *
                    (f_d * gj_mis_power(ls.pdf, q_diff * p_d) + f_s * gj_mis_power(ls.pdf, q_spec * p_s));
            }
            if (c > 0.0f) {
                gj_state_store4(S, N, GJ_S_SH_L, i, c * anchor);
                gj_state_store3(S, N, GJ_S_SH_DIR, i, ls.wi);
                GJ_SF(S, N, GJ_S_SH_TMAX, i) = isinf(ls.dist) ? INFINITY : ls.dist * (1.0f - 1e-4f);
                flags |= GJ_PATH_SHADOW;
            }
        }
    }

    /* BRDF sampling: one lobe. */
    float w = GJ_SF(S, N, GJ_S_W, i);
    float2 ub = gj_rng_2d(rng, gj_vertex_dim(depth, GJ_DIM_BSDF));
    float3 wi;
    int alive = 1;
    if (gj_rng_1d(rng, gj_vertex_dim(depth, GJ_DIM_LOBE)) >= q_spec) {
        /* Diffuse lobe: a depolarizing event. */
        float3 wi_l = gj_square_to_cosine_hemisphere(ub);
        float f_d, f_s;
        gj_pbr_eval(&pbr, wo_l, wi_l, &f_d, &f_s);
        float pd = gj_cosine_hemisphere_pdf(wi_l.z);
        wi = gj_to_world(wi_l, tt, bb, ns);
        alive = pd > 0.0f && q_diff > 0.0f && dot(wi, ng) > 0.0f;
        if (alive) {
            if (!(flags & GJ_PATH_DEPOLARIZED)) {
                /* First depolarizing vertex: stokes_sensor = Stokes(T P(w_o) T^H / 2). */
                gj_state_store4(S, N, GJ_S_STOKES, i, anchor / w);
                flags |= GJ_PATH_DEPOLARIZED;
            } else {
                w *= k_anchor;   /* w <- w ||T P(w_o)||^2 / 2 */
            }
            flags |= GJ_PATH_T_IDENTITY;   /* T <- I (the matrix is not read while the flag is set) */
            w *= f_d * wi_l.z / (q_diff * pd);
            GJ_SF(S, N, GJ_S_PDF, i) = q_diff * pd;
        }
    } else {
        /* Specular lobe: a Jones event, T <- T J. */
        float3 m_l = gj_ggx_sample_vn(wo_l, pbr.alpha, ub);
        float3 wi_l = 2.0f * dot(wo_l, m_l) * m_l - wo_l;
        wi = gj_to_world(wi_l, tt, bb, ns);
        alive = wi_l.z > 0.0f && dot(wi, ng) > 0.0f;
        if (alive) {
            float3 m = gj_to_world(m_l, tt, bb, ns);
            float F = gj_pbr_spec_fresnel(&pbr, dot(wo_l, m_l));
            float3 s, p_i, p_o;
            float2 r_s, r_p;
            gj_specular_jones(-wi, m, wo, F, &s, &p_i, &p_o, &r_s, &r_p);
            gj_T_times_interface(S, N, i, flags & GJ_PATH_T_IDENTITY, s, p_i, p_o, r_s, r_p);
            flags &= ~GJ_PATH_T_IDENTITY;
            /* f cos / pdf without F (it is in J): G2 / G1(wo), over the lobe choice. */
            w *= gj_ggx_g2(wo_l, wi_l, pbr.alpha) / (gj_ggx_g1(wo_l, pbr.alpha) * q_spec);
            GJ_SF(S, N, GJ_S_PDF, i) = q_spec * gj_ggx_reflect_pdf(wo_l, m_l, pbr.alpha);
        }
    }

    /* Russian roulette on an estimate of the throughput to the sensor. */
    if (alive && depth >= fr->rr_depth) {
        float est = w * ((flags & GJ_PATH_DEPOLARIZED) ? GJ_SF(S, N, GJ_S_STOKES, i) : 1.0f);
        if (!(flags & GJ_PATH_T_IDENTITY)) {
            float t2 = 0.0f;
            for (int k = 0; k < 18; k++) { float e = GJ_SF(S, N, GJ_S_T + k, i); t2 += e * e; }
            est *= 0.5f * t2;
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
