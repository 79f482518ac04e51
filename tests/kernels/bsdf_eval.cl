/* Test kernels for the polarization BSDFs (kernels/materials/bsdf.h), float build.
 * Each work-item is one configuration; Monte Carlo loops run inside it with a
 * counter-based hash (fixed trip count = the row's sample count). */
#include "compat.h"
#include "materials/bsdf.h"

#define IN_STRIDE 20
#define OUT_STRIDE 12

/* PCG-style integer hash (O'Neill 2014 output permutation) -> uniform [0, 1). */
GJ_INLINE float u01(uint a, uint b)
{
    uint s = a * 747796405u + b * 2891336453u + 1442695041u;
    s = s * 747796405u + 2891336453u;
    uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    w = (w >> 22u) ^ w;
    return (float)(w >> 8) * (1.0f / 16777216.0f);
}

/* Coherency J P(d) J^H / 2 (times k), accumulated as its Stokes vector in the frame
 * (ex, ey) (S2 = 2 Re(conj Ex Ey), S3 = 2 Im(conj Ex Ey), jones_path.h). Fields J s1, J s2
 * for an orthonormal basis (s1, s2) of the plane transverse to d. */
GJ_INLINE float4 stokes_of(gj_jones_iface j, float3 d, float3 ex, float3 ey, float k)
{
    float3 s1, s2;
    gj_onb(d, &s1, &s2);
    float4 acc = (float4)(0.0f);
    for (int q = 0; q < 2; q++) {
        float3 v = q ? s2 : s1;
        cvec3 e = cv3(cx_real(v.x), cx_real(v.y), cx_real(v.z));
        cvec3 o = gj_jones_iface_apply(j, e);
        float2 x = o.x * ex.x + o.y * ex.y + o.z * ex.z, y = o.x * ey.x + o.y * ey.y + o.z * ey.z;
        float xx = dot(x, x), yy = dot(y, y);
        float2 xy = (float2)(x.x * y.x + x.y * y.y, x.x * y.y - x.y * y.x);
        acc += (float4)(xx + yy, xx - yy, 2.0f * xy.x, 2.0f * xy.y);
    }
    return 0.5f * k * acc;
}

/* Unpolarized intensity fraction ||J P(d)||^2 / 2. */
GJ_INLINE float trans_of(gj_jones_iface j, float3 d)
{
    float3 ex, ey;
    gj_onb(-d, &ex, &ey);   /* any frame: S0 only */
    return stokes_of(j, d, ex, ey, 1.0f).x;
}

/* Uniform-environment furnace. in: rec, lambda, rho, film_t, wo(3), n(3), mode, nsamp, seed,
 * env_in (radiance inside the dielectric; 1 outside), a_re, a_im, b_re, b_im (mode 2).
 * mode 0: BSDF sampling; mode 1: gj_bsdf_eval with uniform sphere sampling;
 * mode 2: polarized incident state (a, b) in each sample's (s, p_in) basis, flux average;
 * mode 3: for every sampled non-delta direction, gj_bsdf_eval there: out[0..3] = worst
 *         |pdf_eval/pdf - 1|, worst |value/pdf_eval / weight - 1|, worst J difference, count.
 * out: [0..3] Stokes (frame s(wo), p(wo)) of everything, [4..7] of the depolarizing lobe,
 * [8] S0 of transmitted samples, [9] mean of S0^2 per sample, [10] mode 0: fraction not
 * absorbed, mode 1: integral of pdf_jones + pdf_depol, [11] S0 of delta samples. */
__kernel GJ_SCALAR_WORK_ITEMS void bsdf_furnace(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                           __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    __global const gj_gpu_bsdf *rec = recs + (int)a[0];
    float3 wo = normalize((float3)(a[4], a[5], a[6]));
    float3 nn = normalize((float3)(a[7], a[8], a[9]));
    int mode = (int)a[10], ns = (int)a[11];
    uint seed = (uint)a[12];
    float env_in = a[13];
    float2 ca = (float2)(a[14], a[15]), cb = (float2)(a[16], a[17]);
    int inside = dot(wo, nn) < 0.0f;
    float3 nf = inside ? -nn : nn;
    float3 ex = gj_fresnel_s_axis(wo, nf);
    float3 ey = cross(wo, ex);
    /* Kahan-compensated sums (20000 float additions would lose 1e-4 otherwise). */
    float4 tot = (float4)(0.0f), dep = (float4)(0.0f), tot_c = (float4)(0.0f), dep_c = (float4)(0.0f);
    float tr = 0.0f, sq = 0.0f, valid = 0.0f, del = 0.0f;
    float4 mx = (float4)(0.0f);   /* mode 3: worst relative pdf / weight / J mismatch, count */
    for (int k = 0; k < ns; k++) {
        uint c = (uint)k * 8u;
        gj_bsdf b = gj_bsdf_setup(rec, metal_nk, a[1], a[2], a[3], u01(seed, c));
        float4 st = (float4)(0.0f), sd = (float4)(0.0f);
        if (mode == 1) {
            float3 wi = gj_square_to_sphere((float2)(u01(seed, c + 1), u01(seed, c + 2)));
            float inv_p = 4.0f * GJ_PI;
            gj_bsdf_value v = gj_bsdf_eval(&b, nn, nn, wo, wi);
            float L = (dot(wi, nn) < 0.0f) ? env_in : 1.0f;   /* env_in behind the surface */
            if (v.flags & GJ_BSDF_LOBE_JONES) st += stokes_of(v.J, -wi, ex, ey, v.value_jones * L * inv_p);
            if (v.flags & GJ_BSDF_LOBE_DEPOL) {
                gj_jones_iface je = v.J_exit;
                if (v.flags & GJ_BSDF_BARE_BASE) je = gj_iface_make(wo, wo, nf, cx_one(), cx_one());
                sd = stokes_of(je, wo, ex, ey, v.value_depol * v.t_enter * L * inv_p);
            }
            if ((v.flags & GJ_BSDF_LOBE_JONES) && dot(wi, nn) * dot(wo, nn) < 0.0f) tr += st.x;
            valid += (v.pdf_jones + v.pdf_depol) * inv_p;
        } else {
            gj_bsdf_sampled r = gj_bsdf_sample(&b, nn, nn, wo, u01(seed, c + 3), u01(seed, c + 1), u01(seed, c + 2));
            if (r.flags & GJ_BSDF_ABSORBED) continue;
            valid += 1.0f;
            if (mode == 3) {
                /* sample vs eval at the sampled direction (non-delta lobes) */
                if (r.flags & GJ_BSDF_DELTA) continue;
                gj_bsdf_value v = gj_bsdf_eval(&b, nn, nn, wo, r.wi);
                int dl = (r.flags & GJ_BSDF_DEPOLARIZING) != 0;
                float pe = dl ? v.pdf_depol : v.pdf_jones;
                float we = (dl ? v.value_depol : v.value_jones) / pe;
                uint need = dl ? GJ_BSDF_LOBE_DEPOL : GJ_BSDF_LOBE_JONES;
                float dj = 0.0f;
                if (!dl || !(r.flags & GJ_BSDF_BARE_BASE)) {
                    gj_jones_iface a1 = dl ? v.J_exit : v.J, a2 = r.J;
                    dj = cx_abs(cx_sub(a1.a_s, a2.a_s)) + cx_abs(cx_sub(a1.a_p, a2.a_p)) +
                         length(a1.s - a2.s) + length(a1.p_in - a2.p_in) + length(a1.p_out - a2.p_out);
                }
                if (!(v.flags & need)) { pe = 0.0f; we = 0.0f; }
                mx.x = fmax(mx.x, fabs(pe / r.pdf - 1.0f));
                mx.y = fmax(mx.y, fabs(we / r.weight - 1.0f));
                mx.z = fmax(mx.z, dj);
                mx.w += 1.0f;
                continue;
            }
            float L = (dot(r.wi, nn) < 0.0f) ? env_in : 1.0f;
            if (mode == 2) {
                /* Flux: undo the radiance compression (eta^2 = (n_wi/n_wo)^2). */
                cvec3 e;
                float3 s = r.J.s, p = r.J.p_in;
                e.x = ca * s.x + cb * p.x;
                e.y = ca * s.y + cb * p.y;
                e.z = ca * s.z + cb * p.z;
                cvec3 o = gj_jones_iface_apply(r.J, e);
                float f = r.weight * r.eta * r.eta * (cx_abs2(o.x) + cx_abs2(o.y) + cx_abs2(o.z));
                st = (float4)(f, 0.0f, 0.0f, 0.0f);
                if (r.flags & GJ_BSDF_TRANSMISSION) tr += f;
            } else if (r.flags & GJ_BSDF_DEPOLARIZING) {
                gj_jones_iface je = r.J, jn = r.J_enter;
                if (r.flags & GJ_BSDF_BARE_BASE) {
                    je = gj_iface_make(wo, wo, nf, cx_one(), cx_one());
                    jn = gj_iface_make(-r.wi, -r.wi, nf, cx_one(), cx_one());
                }
                sd = stokes_of(je, wo, ex, ey, r.weight * trans_of(jn, -r.wi) * L);
            } else {
                st = stokes_of(r.J, -r.wi, ex, ey, r.weight * L);
                if (r.flags & GJ_BSDF_TRANSMISSION) tr += st.x;
            }
            if (r.flags & GJ_BSDF_DELTA) del += st.x;
        }
        float4 y = st + sd - tot_c, t4 = tot + y;
        tot_c = (t4 - tot) - y;
        tot = t4;
        y = sd - dep_c;
        t4 = dep + y;
        dep_c = (t4 - dep) - y;
        dep = t4;
        sq += (st.x + sd.x) * (st.x + sd.x);
    }
    float inv = 1.0f / (float)ns;
    __global float *o = out + OUT_STRIDE * i;
    vstore4(tot * inv, 0, o);
    vstore4(dep * inv, 1, o);
    o[8] = tr * inv;
    o[9] = sq * inv;
    o[10] = valid * inv;
    o[11] = del * inv;
    if (mode == 3) vstore4(mx, 0, o);
}

/* One deterministic sample (u_lobe, u1, u2 given). in: rec, lambda, rho, film_t, wo(3), n(3),
 * u_lobe, u1, u2. out: a_s (re, im), a_p (re, im), weight, pdf, flags, eta, wi (3), kind. */
/* GJ_SCALAR_WORK_ITEMS: Intel's CPU work-item vectorizer mixed rows of test_thin_film (a lane got its
 * neighbour's film Fresnel; compat.h); PoCL, Oclgrind and intel_vec_len_hint(1) agree. */
__kernel GJ_SCALAR_WORK_ITEMS void bsdf_one(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                       __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    float3 wo = normalize((float3)(a[4], a[5], a[6]));
    float3 nn = normalize((float3)(a[7], a[8], a[9]));
    gj_bsdf b = gj_bsdf_setup(recs + (int)a[0], metal_nk, a[1], a[2], a[3], 0.5f);
    gj_bsdf_sampled r = gj_bsdf_sample(&b, nn, nn, wo, a[10], a[11], a[12]);
    __global float *o = out + OUT_STRIDE * i;
    o[0] = r.J.a_s.x; o[1] = r.J.a_s.y; o[2] = r.J.a_p.x; o[3] = r.J.a_p.y;
    o[4] = r.weight; o[5] = r.pdf; o[6] = (float)r.flags; o[7] = r.eta;
    o[8] = r.wi.x; o[9] = r.wi.y; o[10] = r.wi.z; o[11] = (float)b.kind;
}

/* specularFactor 0 against today's Lambert lobe of stages/shade.cl, bit for bit: the same
 * frame (ns flipped to ng's side, ng if ns is below wo's horizon; gj_onb), warp and weight
 * f_d wi.z / (q_diff pd). in: rec, seed, count. out: [0] mismatches of wi, [1] of weight,
 * [2] of pdf, [3] of the flags (must be DEPOLARIZING | BARE_BASE), [4] trials. */
__kernel GJ_SCALAR_WORK_ITEMS void lambert_bits(__global const gj_gpu_bsdf *recs, __global const float *metal_nk,
                           __global const float *in, __global float *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const float *a = in + IN_STRIDE * i;
    uint seed = (uint)a[1];
    int cnt = (int)a[2];
    float4 bad = (float4)(0.0f);
    int trials = 0;
    for (int k = 0; k < cnt; k++) {
        uint c = (uint)k * 8u;
        float3 ng = gj_square_to_sphere((float2)(u01(seed, c), u01(seed, c + 1)));
        float3 ns = normalize(ng + 0.3f * gj_square_to_sphere((float2)(u01(seed, c + 2), u01(seed, c + 3))));
        float3 wo = gj_square_to_sphere((float2)(u01(seed, c + 4), u01(seed, c + 5)));
        float2 ub = (float2)(u01(seed, c + 6), u01(seed, c + 7));
        float rho = u01(seed, c + 8);
        if (fabs(dot(wo, ng)) < 1e-3f) continue;
        trials++;
        /* shade.cl */
        float3 g = dot(wo, ng) > 0.0f ? ng : -ng;
        float3 s = ns;
        if (dot(s, g) < 0.0f) s = -s;
        if (dot(s, wo) <= 1e-4f) s = g;
        float3 tt, bb;
        gj_onb(s, &tt, &bb);
        float3 wi_l = gj_square_to_cosine_hemisphere(ub);
        float f_d = rho * GJ_INV_PI, q_diff = 1.0f;
        float pd = gj_cosine_hemisphere_pdf(wi_l.z);
        float3 wi = gj_to_world(wi_l, tt, bb, s);
        int alive = pd > 0.0f && q_diff > 0.0f && dot(wi, g) > 0.0f;
        float w = f_d * wi_l.z / (q_diff * pd);
        /* bsdf.h */
        gj_bsdf b = gj_bsdf_setup(recs + (int)a[0], metal_nk, 550.0f, rho, 1.0f, u01(seed, c + 9));
        gj_bsdf_sampled r = gj_bsdf_sample(&b, ns, ng, wo, u01(seed, c + 10), ub.x, ub.y);
        int ralive = !(r.flags & GJ_BSDF_ABSORBED);
        if (alive != ralive) { bad.w += 1.0f; continue; }
        if (!alive) continue;
        if (any(as_uint3(r.wi) != as_uint3(wi))) bad.x += 1.0f;
        if (as_uint(r.weight) != as_uint(w)) bad.y += 1.0f;
        if (as_uint(r.pdf) != as_uint(q_diff * pd)) bad.z += 1.0f;
        if (r.flags != (GJ_BSDF_DEPOLARIZING | GJ_BSDF_BARE_BASE)) bad.w += 1.0f;
    }
    __global float *o = out + OUT_STRIDE * i;
    vstore4(bad, 0, o);
    o[4] = (float)trials;
}
