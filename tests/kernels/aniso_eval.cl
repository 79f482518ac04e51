/* Test kernels for anisotropic GGX (kernels/materials/anisotropic_ggx.h), the anisotropic
 * BSDF lobes (gj_bsdf_set_anisotropy) and normal maps (kernels/materials/normal_map.h),
 * float build. Rows of IN_STRIDE floats:
 *   [0] record, [1] lambda, [2] rho, [3] strength, [4] rotation (rad: the anisotropy direction
 *   is (cos, sin, 0) in world space), [5..7] wo, [8..10] n (shading), [11..13] ng,
 *   [14] samples, [15] seed, [16] 1: n <- gj_normal_valid_reflection(n, ng, wo) first,
 *   [17..19] wi (eval kernels). */
#include "compat.h"
#include "materials/bsdf.h"
#include "materials/normal_map.h"

#define IN_STRIDE 20

GJ_INLINE float u01(uint a, uint b)
{
    uint s = a * 747796405u + b * 2891336453u + 1442695041u;
    s = s * 747796405u + 2891336453u;
    uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    w = (w >> 22u) ^ w;
    return (float)(w >> 8) * (1.0f / 16777216.0f);
}

GJ_INLINE float3 v3(__global const float *a) { return (float3)(a[0], a[1], a[2]); }

/* The vertex's BSDF of a row (rho, strength, rotation) and its normals. */
GJ_INLINE gj_bsdf row_bsdf(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                           __global const float *a, float3 *n, float3 *ng, float3 *wo)
{
    gj_bsdf b = gj_bsdf_setup(recs + (int)a[0], metal_nk, a[1], a[2], 1.0f, 0.5f);
    gj_bsdf_set_anisotropy(&b, a[3], (float3)(cos(a[4]), sin(a[4]), 0.0f));
    *wo = normalize(v3(a + 5));
    *ng = normalize(v3(a + 11));
    *n = normalize(v3(a + 8));
    if (a[16] > 0.5f) *n = gj_normal_valid_reflection(*n, *ng, *wo);
    return b;
}

/* BSDF samples: out per sample (8): wi.xyz, pdf, weight, unpolarized Fresnel |J|^2/2
 * (trace of J P J^H / 2 for a Jones lobe, 1 for the bare diffuse), flags, 0. */
__kernel GJ_SCALAR_WORK_ITEMS void aniso_sample(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                                                __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float3 nn, ng, wo;
    gj_bsdf b = row_bsdf(recs, metal_nk, a, &nn, &ng, &wo);
    int ns = (int)a[14];
    uint seed = (uint)a[15];
    for (int k = 0; k < ns; k++) {
        uint c = (uint)k * 4u;
        gj_bsdf_sampled r = gj_bsdf_sample(&b, nn, ng, wo, u01(seed, c), u01(seed, c + 1u), u01(seed, c + 2u));
        __global float *o = out + 8 * ((size_t)i * (size_t)ns + (size_t)k);
        float f = 1.0f;
        if (!(r.flags & GJ_BSDF_ABSORBED) && !(r.flags & GJ_BSDF_BARE_BASE))
            f = 0.5f * (cx_abs2(r.J.a_s) + cx_abs2(r.J.a_p));
        o[0] = r.wi.x;
        o[1] = r.wi.y;
        o[2] = r.wi.z;
        o[3] = r.pdf;
        o[4] = (r.flags & GJ_BSDF_ABSORBED) ? 0.0f : r.weight;
        o[5] = f;
        o[6] = (float)r.flags;
        o[7] = 0.0f;
    }
}

/* gj_bsdf_eval at the row's (wo, wi): out (8) value_jones, pdf_jones, |J|^2/2, flags, value_depol,
 * pdf_depol, 0, 0. */
__kernel GJ_SCALAR_WORK_ITEMS void aniso_eval(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                                              __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float3 nn, ng, wo;
    gj_bsdf b = row_bsdf(recs, metal_nk, a, &nn, &ng, &wo);
    float3 wi = normalize(v3(a + 17));
    gj_bsdf_value v = gj_bsdf_eval(&b, nn, ng, wo, wi);
    __global float *o = out + 8 * i;
    o[0] = (v.flags & GJ_BSDF_LOBE_JONES) ? v.value_jones : 0.0f;
    o[1] = (v.flags & GJ_BSDF_LOBE_JONES) ? v.pdf_jones : 0.0f;
    o[2] = (v.flags & GJ_BSDF_LOBE_JONES) ? 0.5f * (cx_abs2(v.J.a_s) + cx_abs2(v.J.a_p)) : 0.0f;
    o[3] = (float)v.flags;
    o[4] = (v.flags & GJ_BSDF_LOBE_DEPOL) ? v.value_depol : 0.0f;
    o[5] = (v.flags & GJ_BSDF_LOBE_DEPOL) ? v.pdf_depol : 0.0f;
    o[6] = 0.0f;
    o[7] = 0.0f;
}

/* The distribution's functions in the local frame. Row: [0] ax, [1] ay, [2..4] m (or w), [5..7] wi,
 * [8] u1, [9] u2. out (8): D(m), Lambda(m as w), G1, G2(m, wi), sample_vn(m as wo, u).xyz, vn_pdf. */
__kernel GJ_SCALAR_WORK_ITEMS void aggx_funcs(__global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float ax = a[0], ay = a[1];
    float3 m = v3(a + 2), wi = v3(a + 5);
    __global float *o = out + 8 * i;
    o[0] = gj_aggx_d(m, ax, ay);
    o[1] = gj_aggx_lambda(m, ax, ay);
    o[2] = gj_aggx_g1(m, ax, ay);
    o[3] = gj_aggx_g2(m, wi, ax, ay);
    float3 s = gj_aggx_sample_vn(m, ax, ay, (float2)(a[8], a[9]));
    o[4] = s.x;
    o[5] = s.y;
    o[6] = s.z;
    o[7] = gj_aggx_vn_pdf(m, s, ax, ay);
}

/* The same through the isotropic functions of ggx.h (alpha = ax): bit-identity of ax == ay. */
__kernel GJ_SCALAR_WORK_ITEMS void ggx_funcs(__global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float al = a[0];
    float3 m = v3(a + 2), wi = v3(a + 5);
    __global float *o = out + 8 * i;
    o[0] = gj_ggx_d(m, al);
    o[1] = gj_ggx_lambda(m, al);
    o[2] = gj_ggx_g1(m, al);
    o[3] = gj_ggx_g2(m, wi, al);
    float3 s = gj_ggx_sample_vn(m, al, (float2)(a[8], a[9]));
    o[4] = s.x;
    o[5] = s.y;
    o[6] = s.z;
    o[7] = gj_mf_vn_pdf(m, s, al);
}

/* Integral of D(m) cos(theta_m) over the hemisphere by the midpoint rule in (s, phi) with
 * theta = (pi/2) s^2 (points gathered near the pole, where D peaks). Row: [0] ax, [1] ay,
 * [2] s steps, [3] phi steps. out[0] the integral (Kahan-summed per phi row). */
__kernel GJ_SCALAR_WORK_ITEMS void aggx_d_integral(__global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float ax = a[0], ay = a[1];
    int ns = (int)a[2], np = (int)a[3];
    float tot = 0.0f, tc = 0.0f;
    for (int p = 0; p < np; p++) {
        float phi = 2.0f * GJ_PI * ((float)p + 0.5f) / (float)np;
        float row = 0.0f;
        for (int k = 0; k < ns; k++) {
            float s = ((float)k + 0.5f) / (float)ns;
            float th = 0.5f * GJ_PI * s * s;
            float st = sin(th), ct = cos(th);
            float3 m = (float3)(st * cos(phi), st * sin(phi), ct);
            /* dOmega = sin(th) dth dphi, dth = pi s ds */
            row += gj_aggx_d(m, ax, ay) * ct * st * GJ_PI * s;
        }
        float y = row * (1.0f / (float)ns) * (2.0f * GJ_PI / (float)np) - tc;
        float t = tot + y;
        tc = (t - tot) - y;
        tot = t;
    }
    out[8 * i] = tot;
}

/* Normal maps: row [0..2] n, [3..6] tangent (xyz, w), [7..9] texel rgb, [10] scale, [11..13] wo,
 * [14..16] ng. out (8): mapped n.xyz, valid-reflection n.xyz, ng . reflect(wo, valid n), wo . valid n. */
__kernel GJ_SCALAR_WORK_ITEMS void nmap(__global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float3 nn = v3(a), rgb = v3(a + 7), wo = normalize(v3(a + 11)), ng = normalize(v3(a + 14));
    float4 t = (float4)(a[3], a[4], a[5], a[6]);
    float3 m = gj_normal_map_apply(nn, t, rgb, a[10]);
    float3 v = gj_normal_valid_reflection(m, ng, wo);
    __global float *o = out + 8 * i;
    o[0] = m.x;
    o[1] = m.y;
    o[2] = m.z;
    o[3] = v.x;
    o[4] = v.y;
    o[5] = v.z;
    float3 r = 2.0f * dot(v, wo) * v - wo;
    o[6] = dot(ng, r) * (dot(wo, ng) < 0.0f ? -1.0f : 1.0f);
    o[7] = dot(wo, v);
}
