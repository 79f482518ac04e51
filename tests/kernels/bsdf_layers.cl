/* Test kernels for the clearcoat and sheen layers (kernels/materials/clearcoat_layer.h), float
 * build. Rows of IN_STRIDE floats: [0] record, [1] lambda, [2] rho, [3..5] wo, [6] mode or cell
 * count, [7] samples, [8] seed, [9] u_layer override (< 0: none), [10] r (sheen roughness),
 * [11] mu. */
#include "compat.h"
#include "materials/bsdf.h"

#define IN_STRIDE 16
#define OUT_STRIDE 8

GJ_INLINE float u01(uint a, uint b)
{
    uint s = a * 747796405u + b * 2891336453u + 1442695041u;
    s = s * 747796405u + 2891336453u;
    uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    w = (w >> 22u) ^ w;
    return (float)(w >> 8) * (1.0f / 16777216.0f);
}

GJ_INLINE gj_bsdf_value zero_value(void)
{
    gj_bsdf_value v;
    v.flags = 0;
    v.value_jones = v.value_depol = v.pdf_jones = v.pdf_depol = v.t_enter = 0.0f;
    return v;
}

GJ_INLINE float trans2(gj_jones_iface j) { return 0.5f * (cx_abs2(j.a_s) + cx_abs2(j.a_p)); }

/* The whole BSDF f(wo, wi) cos_i for unpolarized light (every component with probability 1, so no
 * selection), and the Jones matrices of its coat lobe and of the base's Jones lobe. */
GJ_INLINE float full_value(const gj_bsdf *b, float3 n, float3 wo, float3 wi, cmat3 *jc, cmat3 *jb, float2 *dep)
{
    gj_bsdf_frame f = gj_bsdf_frame_at(b, n, n, wo);
    float total = 0.0f;
    gj_bsdf_value v = zero_value();
    *jc = cm3_scale(cm3_projector(wo), 0.0f);
    *jb = *jc;
    *dep = (float2)(0.0f);
    if (b->cc > 0.0f) {
        gj_clearcoat_eval(b, f.t, f.bb, f.nf, wo, f.wo_l, wi, 1.0f, &v);
        if (v.flags & GJ_BSDF_LOBE_JONES) {
            total += v.value_jones * trans2(v.J);
            *jc = cm3_cscale(gj_jones_iface_matrix(v.J), cx_real(sqrt(v.value_jones)));
        }
    }
    gj_layer_pick c;
    c.layer = GJ_LAYER_SHEEN;
    c.p = 1.0f;
    c.sh_o = b->sheen_max * gj_sheen_albedo(f.wo_l.z, b->sheen_r);
    if (b->sheen_max > 0.0f) {
        v = zero_value();
        gj_sheen_eval(b, c, f.t, f.bb, f.nf, wo, f.wo_l, wi, &v);
        if (v.flags & GJ_BSDF_LOBE_DEPOL)
            total += v.value_depol * v.t_enter * ((v.flags & GJ_BSDF_BARE_BASE) ? 1.0f : trans2(v.J_exit));
    }
    c.layer = GJ_LAYER_BASE;
    v = zero_value();
    if (b->kind == GJ_BSDF_CONDUCTOR) gj_conductor_eval(b, f.t, f.bb, f.nf, wo, f.wo_l, wi, &v);
    else gj_coated_diffuse_eval(b, f.t, f.bb, f.nf, wo, f.wo_l, wi, &v);
    if (v.flags) gj_layer_base_value(b, c, f.nf, wo, wi, f.wo_l.z, dot(wi, f.nf), &v);
    if (v.flags & GJ_BSDF_LOBE_JONES) {
        total += v.value_jones * trans2(v.J);
        *jb = cm3_cscale(gj_jones_iface_matrix(v.J), cx_real(sqrt(v.value_jones)));
    }
    if (v.flags & GJ_BSDF_LOBE_DEPOL) {
        float te = (v.flags & GJ_BSDF_BARE_BASE) ? 1.0f : trans2(v.J_exit);
        total += v.value_depol * v.t_enter * te;
        *dep = (float2)(te, v.t_enter);
    }
    return total;
}

GJ_INLINE float cm3_diff_transposed(cmat3 a, cmat3 b)
{
    cmat3 d = cm3_sub(a, cm3_transpose(b));
    return sqrt(cm3_frobenius2(d));
}

/* mode 0: the clearcoat's Fresnel at cos = a[11]: out R_s, R_p, E_cc(mu) (factor 1, record's
 *         roughness), T_s, T_p;
 * mode 1: sheen albedo at (mu a[11], r a[10]): out Monte Carlo E (cosine sampling, a[7] samples),
 *         its mean square, the table's E;
 * mode 2: reciprocity over a[7] random pairs (wo, wi) above n = z: out worst relative difference
 *         of f cos_i / cos_i, worst |J_coat(wo,wi) - J_coat(wi,wo)^T| / |J|, the same for the
 *         base's Jones lobe, worst |T_exit(wo,wi) - T_enter(wi,wo)|, count. */
__kernel GJ_SCALAR_WORK_ITEMS void layer_values(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                                                __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    __global float *o = out + OUT_STRIDE * i;
    int mode = (int)a[6], ns = (int)a[7];
    uint seed = (uint)a[8];
    gj_bsdf b = gj_bsdf_setup(recs + (int)a[0], metal_nk, a[1], a[2], 1.0f, 0.5f);
    float3 nz = (float3)(0.0f, 0.0f, 1.0f);
    if (mode == 0) {
        gj_fresnel f = gj_clearcoat_fresnel(a[11]);
        float2 t = gj_clearcoat_t(&b, a[11]);
        o[0] = cx_abs2(f.rs);
        o[1] = cx_abs2(f.rp);
        o[2] = gj_clearcoat_albedo(&b, a[11]);
        o[3] = t.x;
        o[4] = t.y;
        o[5] = gj_clearcoat_albedo_avg(&b);
    } else if (mode == 1) {
        float mu = a[11], r = a[10];
        float3 wo_l = (float3)(sqrt(fmax(0.0f, 1.0f - mu * mu)), 0.0f, mu);
        float s = 0.0f, s2 = 0.0f;
        for (int k = 0; k < ns; k++) {
            float3 wi_l = gj_square_to_cosine_hemisphere((float2)(u01(seed, 2u * (uint)k), u01(seed, 2u * (uint)k + 1u)));
            float pd = gj_cosine_hemisphere_pdf(wi_l.z);
            if (!(pd > 0.0f)) continue;
            float x = gj_sheen_brdf(wo_l, wi_l, r) * wi_l.z / pd;
            s += x;
            s2 += x * x;
        }
        o[0] = s / (float)ns;
        o[1] = s2 / (float)ns;
        o[2] = gj_sheen_albedo(mu, r);
    } else {
        float4 worst = (float4)(0.0f);
        int cnt = 0;
        for (int k = 0; k < ns; k++) {
            uint c = (uint)k * 4u;
            float3 wo = gj_square_to_cosine_hemisphere((float2)(u01(seed, c), u01(seed, c + 1)));
            float3 wi = gj_square_to_cosine_hemisphere((float2)(u01(seed, c + 2), u01(seed, c + 3)));
            if (wo.z < 0.05f || wi.z < 0.05f) continue;
            cmat3 jc1, jb1, jc2, jb2;
            float2 d1, d2;
            float f1 = full_value(&b, nz, wo, wi, &jc1, &jb1, &d1) / wi.z;
            float f2 = full_value(&b, nz, wi, wo, &jc2, &jb2, &d2) / wo.z;
            if (!(f1 > 1e-6f)) continue;
            cnt++;
            worst.x = fmax(worst.x, fabs(f1 - f2) / f1);
            float n1 = sqrt(cm3_frobenius2(jc1)) + 1e-30f, n2 = sqrt(cm3_frobenius2(jb1)) + 1e-30f;
            /* the matrices carry sqrt(value) ~ sqrt(f cos_i): compare J / sqrt(cos_i) */
            if (n1 > 1e-6f) worst.y = fmax(worst.y, cm3_diff_transposed(cm3_scale(jc1, rsqrt(wi.z)), cm3_scale(jc2, rsqrt(wo.z))) / (n1 * rsqrt(wi.z)));
            if (n2 > 1e-6f) worst.z = fmax(worst.z, cm3_diff_transposed(cm3_scale(jb1, rsqrt(wi.z)), cm3_scale(jb2, rsqrt(wo.z))) / (n2 * rsqrt(wi.z)));
            if (d1.y > 0.0f) worst.w = fmax(worst.w, fabs(d1.x - d2.y) + fabs(d1.y - d2.x));
        }
        vstore4(worst, 0, o);
        o[4] = (float)cnt;
    }
}

/* Chi-square histogram: a[7] BSDF samples of the record at wo (the component forced by
 * u_layer = a[9]); non-delta directions binned into NT x NP cells of (cos theta in [-1, 1],
 * phi), NT = NP = a[6]. out: hist[NT NP] per row (the row's slab), then [NT NP] the delta
 * count. */
__kernel GJ_SCALAR_WORK_ITEMS void layer_hist(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                                              __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    int nc = (int)a[6], ns = (int)a[7];
    uint seed = (uint)a[8];
    __global float *h = out + (size_t)i * (size_t)(nc * nc + 1);
    for (int c = 0; c <= nc * nc; c++) h[c] = 0.0f;
    float3 wo = normalize((float3)(a[3], a[4], a[5])), nz = (float3)(0.0f, 0.0f, 1.0f);
    for (int k = 0; k < ns; k++) {
        uint c = (uint)k * 4u;
        gj_bsdf b = gj_bsdf_setup(recs + (int)a[0], metal_nk, a[1], a[2], 1.0f, 0.5f);
        if (a[9] >= 0.0f) b.u_layer = a[9];
        gj_bsdf_sampled r = gj_bsdf_sample(&b, nz, nz, wo, u01(seed, c), u01(seed, c + 1), u01(seed, c + 2));
        if (r.flags & GJ_BSDF_ABSORBED) continue;
        if (r.flags & GJ_BSDF_DELTA) { h[nc * nc] += 1.0f; continue; }
        float ct = clamp(r.wi.z, -1.0f, 1.0f);
        float ph = atan2(r.wi.y, r.wi.x);
        if (ph < 0.0f) ph += 2.0f * GJ_PI;
        int it = min((int)((ct + 1.0f) * 0.5f * (float)nc), nc - 1);
        int ip = min((int)(ph * (0.5f * GJ_INV_PI) * (float)nc), nc - 1);
        h[it * nc + ip] += 1.0f;
    }
}

/* The integrated pdf of cell (row i / (nc nc), cell i % (nc nc)): a 16 x 16 midpoint rule of
 * pdf_jones + pdf_depol (gj_bsdf_eval) over the cell, dw = dcos dphi. */
__kernel GJ_SCALAR_WORK_ITEMS void layer_cell_pdf(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                                                  __global const float *in, __global float *out, int n)
{
    int g = get_global_id(0);
    if (g >= n) return;
    int nc = (int)in[6];
    int row = g / (nc * nc), cell = g % (nc * nc);
    __global const float *a = in + IN_STRIDE * row;
    float3 wo = normalize((float3)(a[3], a[4], a[5])), nz = (float3)(0.0f, 0.0f, 1.0f);
    gj_bsdf b = gj_bsdf_setup(recs + (int)a[0], metal_nk, a[1], a[2], 1.0f, 0.5f);
    if (a[9] >= 0.0f) b.u_layer = a[9];
    int it = cell / nc, ip = cell % nc;
    const int sub = 16;
    float dct = 2.0f / (float)nc, dph = 2.0f * GJ_PI / (float)nc, s = 0.0f;
    for (int x = 0; x < sub; x++)
        for (int y = 0; y < sub; y++) {
            float ct = -1.0f + dct * ((float)it + ((float)x + 0.5f) / (float)sub);
            float ph = dph * ((float)ip + ((float)y + 0.5f) / (float)sub);
            float st = sqrt(fmax(0.0f, 1.0f - ct * ct));
            float3 wi = (float3)(st * cos(ph), st * sin(ph), ct);
            gj_bsdf_value v = gj_bsdf_eval(&b, nz, nz, wo, wi);
            s += v.pdf_jones + v.pdf_depol;
        }
    out[g] = s * dct * dph / (float)(sub * sub);
}
