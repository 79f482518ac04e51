/* Test kernels: the scattering media's sampling and phase functions (kernels/media/scatter.h). */
#include "math/cmat3.h"
#include "media/scatter.h"

/* in: (u1, u2) per row; out: mu = dot(wi, dir), the returned pdf, gj_phase_eval(mu), |wi| */
__kernel void eval_phase(__global const gj_medium_desc *m, __global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    float3 dir = normalize((float3)(0.3f, -0.5f, 0.81f));
    float pdf;
    float3 wi = gj_phase_sample(m, dir, (float2)((float)in[2 * i], (float)in[2 * i + 1]), &pdf);
    float mu = dot(wi, dir);
    out[4 * i + 0] = mu;
    out[4 * i + 1] = pdf;
    out[4 * i + 2] = gj_phase_eval(m, mu);
    out[4 * i + 3] = length(wi);
}

/* in: (u, lambda); out: the free-flight distance with the medium's sigma_s(lambda), and sigma_s */
__kernel void eval_flight(__global const gj_medium_desc *m, __global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    float s = gj_medium_sigma_s(m, (float)in[2 * i + 1]);
    out[2 * i] = gj_flight_distance(s, (float)in[2 * i]);
    out[2 * i + 1] = s;
}

/* in: wo, wi (unit); out: ||J P(wi)||_F^2 / 2 with the dipole J = GJ_RAYLEIGH_AMPLITUDE P(wo),
 * and the Rayleigh phase function at mu = dot(-wi, wo) */
__kernel void eval_rayleigh_jones(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 6 * i;
    real3 wo = make_real3(a[0], a[1], a[2]), wi = make_real3(a[3], a[4], a[5]);
    cmat3 J = cm3_scale(cm3_projector(wo), (real)GJ_RAYLEIGH_AMPLITUDE);
    out[2 * i] = R(0.5) * cm3_frobenius2(cm3_mul(J, cm3_projector(wi)));
    out[2 * i + 1] = gj_phase_rayleigh((float)dot(-wi, wo));
}

/* in: a, b, c (M in the basis (s1, s2) of wo = (0, 0, 1)), u_lobe, u1, u2; out: the sample's
 * pdf and wi */
__kernel void eval_dipole(__global const real *in, __global real *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    __global const real *a = in + 6 * i;
    gj_dipole_state d;
    d.s1 = (float3)(1.0f, 0.0f, 0.0f);
    d.s2 = (float3)(0.0f, 1.0f, 0.0f);
    d.a = (float)a[0];
    d.b = (float)a[1];
    d.c = (float)a[2];
    float3 wi = gj_dipole_sample(&d, (float)a[3], (float2)((float)a[4], (float)a[5]));
    out[4 * i] = gj_dipole_pdf(&d, wi);
    out[4 * i + 1] = wi.x;
    out[4 * i + 2] = wi.y;
    out[4 * i + 3] = wi.z;
}
