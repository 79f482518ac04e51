/* Scattering inside a medium (GJPT_materials_medium "scattering"): the coefficient, the
 * free-flight distance, the phase functions and the Jones matrix of a dipole (Rayleigh)
 * event. Conventions of PHYSICS.md s. 2 (backward tracing): at a scattering point the path
 * arrives along `dir` (camera -> point), wo = -dir points toward the camera side, the path
 * leaves along wi and the light travels along -wi, so the scattering angle theta of the
 * light is cos theta = dot(-wi, wo) = dot(wi, dir).
 *
 * Distance sampling: pdf sigma_s exp(-sigma_s t) (the scattering coefficient alone). The
 * extinction by scattering, exp(-sigma_s l) in intensity, is then exactly the probability
 * of flying past l, and the scattering event's sigma_s cancels the pdf: the weight of
 * both outcomes is 1. The absorption (the medium's kappa, KHR attenuation) stays where it
 * was, in the segment's Jones matrix exp(i k0 l P Gamma P) (media.h), so a dichroic or
 * optically active scattering medium is still exact, and sigma_t = sigma_a + sigma_s with
 * sigma_a = 2 k0 kappa is the extinction the path sees (Beer-Lambert). */
#ifndef GJ_MEDIA_SCATTER_H
#define GJ_MEDIA_SCATTER_H

#include "compat.h"
#include "optics/medium_desc.h"
#include "sampling/warp.h"

/* Random-number dimension of a segment's free-flight distance: outside the per-vertex
 * blocks of sampling/rng.h (which a scattering vertex reuses for its light sample, its
 * phase sample and its roulette), so no other scene's random numbers move. */
#define GJ_DIM_FLIGHT(vertex) (0x40000000u + (uint)(vertex))

/* sigma_s(lambda) in 1/m: scat[0] (scat[1] / lambda)^scat[2] (scat[2] = 0: constant). */
GJ_INLINE float gj_medium_sigma_s(__global const gj_medium_desc *m, float lambda_nm)
{
    float s = m->scat[0];
    if (!(s > 0.0f)) return 0.0f;
    return m->scat[2] != 0.0f ? s * pow(m->scat[1] / lambda_nm, m->scat[2]) : s;
}

/* Free-flight distance for uniform u in [0, 1): pdf sigma exp(-sigma t). */
GJ_INLINE float gj_flight_distance(float sigma, float u)
{
    return -log(1.0f - u) / sigma;
}

/* Phase functions (normalized over the sphere) of the scattering angle's cosine mu. */
GJ_INLINE float gj_phase_rayleigh(float mu) { return (3.0f / (16.0f * GJ_PI)) * (1.0f + mu * mu); }

GJ_INLINE float gj_phase_hg(float g, float mu)
{
    float d = 1.0f + g * g - 2.0f * g * mu;
    return (1.0f - g * g) / (4.0f * GJ_PI * d * sqrt(d));
}

/* The phase function of a medium (GJ_PHASE_*) at mu. */
GJ_INLINE float gj_phase_eval(__global const gj_medium_desc *m, float mu)
{
    if (m->phase == GJ_PHASE_RAYLEIGH) return gj_phase_rayleigh(mu);
    if (m->phase == GJ_PHASE_HG) return gj_phase_hg(m->scat[3], mu);
    return 1.0f / (4.0f * GJ_PI);
}

/* mu with density 3/8 (1 + mu^2) on [-1, 1]: the root of mu^3 + 3 mu = 8u - 4 (Cardano:
 * mu = A - 1/A, A = cbrt(s + sqrt(s^2 + 1)), s = 4u - 2), formed for |s| and signed so
 * that s + sqrt(s^2 + 1) does not cancel. */
GJ_INLINE float gj_rayleigh_sample_mu(float u)
{
    float s = 4.0f * u - 2.0f;
    float a = cbrt(fabs(s) + sqrt(s * s + 1.0f));
    float mu = a - 1.0f / a;
    return fmin(copysign(mu, s), 1.0f);
}

/* Henyey-Greenstein mu (pbrt-v4's inversion; |g| < 1e-3: uniform). */
GJ_INLINE float gj_hg_sample_mu(float g, float u)
{
    if (fabs(g) < 1e-3f) return 1.0f - 2.0f * u;
    float q = (1.0f - g * g) / (1.0f - g + 2.0f * g * u);
    return fmin(fmax((1.0f + g * g - q * q) / (2.0f * g), -1.0f), 1.0f);
}

/* A direction wi with dot(wi, dir) = mu, azimuth 2 pi u. */
GJ_INLINE float3 gj_phase_direction(float3 dir, float mu, float u)
{
    float3 t, b;
    gj_onb(dir, &t, &b);
    float r = sqrt(fmax(0.0f, 1.0f - mu * mu));
    float phi = 2.0f * GJ_PI * u;
    return normalize(r * cos(phi) * t + r * sin(phi) * b + mu * dir);
}

/* Samples the path's next direction from the medium's phase function; *pdf its
 * solid-angle density (= the phase function: weight 1 for the depolarizing models). */
GJ_INLINE float3 gj_phase_sample(__global const gj_medium_desc *m, float3 dir, float2 u, float *pdf)
{
    float mu;
    if (m->phase == GJ_PHASE_RAYLEIGH) mu = gj_rayleigh_sample_mu(u.x);
    else if (m->phase == GJ_PHASE_HG) mu = gj_hg_sample_mu(m->scat[3], u.x);
    else mu = 1.0f - 2.0f * u.x;
    *pdf = gj_phase_eval(m, mu);
    return gj_phase_direction(dir, mu, u.y);
}

/* Amplitude of the dipole's Jones matrix J = sqrt(3 / (8 pi)) (I - wo wo^T): the field
 * that a dipole driven by E_in radiates toward wo is P(wo) E_in, and for unpolarized
 * light ||J P(wi)||_F^2 / 2 = 3/(16 pi) (1 + mu^2), the Rayleigh phase function. */
#define GJ_RAYLEIGH_AMPLITUDE 0.345494149471f

/* The dipole's pattern for the path's polarization state (Rayleigh events, polarized build).
 * With A = T P(wo) (T the path's transfer matrix) the intensity an event sends toward the
 * camera from light arriving along -wi is
 *   ||T J P(wi)||_F^2 = 3/(8 pi) (tr M - wi^T M wi),  M = Re(A^H A),
 * and M in the transverse basis (s1, s2) of wo is [[a, b], [b, c]]: a = ||T s1||^2,
 * c = ||T s2||^2, b = Re <T s1, T s2>. Sampling wi with that density (its integral is
 * (8 pi / 3) tr M) makes ||T J P(wi)||^2 / pdf = ||T P(wo)||^2 for every wi: the norm a
 * polarized path carries no longer changes by up to 2 per event, which in a thick medium
 * compounds into weights of 2^n (measured: a Rayleigh furnace of optical depth 3 averaged
 * 2e17 with the unpolarized phase function as the pdf). For T = I (unpolarized) it is the
 * Rayleigh phase function. */
typedef struct gj_dipole_state {
    float3 s1, s2;   /* transverse basis of wo */
    float a, b, c;   /* M in that basis */
} gj_dipole_state;

GJ_INLINE float gj_dipole_pdf(const gj_dipole_state *d, float3 wi)
{
    float x = dot(wi, d->s1), y = dot(wi, d->s2);
    float tr = d->a + d->c;
    float f = tr - (d->a * x * x + 2.0f * d->b * x * y + d->c * y * y);
    return (3.0f / (8.0f * GJ_PI)) * fmax(f, 0.0f) / tr;
}

/* M = lp e1 e1^T + lm e2 e2^T, and tr M - wi^T M wi = lp (1 - (wi.e1)^2) + lm (1 - (wi.e2)^2):
 * one of the two dipole patterns (pick by lp : lm), cos alpha about its axis with density
 * 3/4 (1 - c^2), i.e. c^3 - 3c = 2 - 4u: c = 2 cos((2 pi - acos(1 - 2u)) / 3). */
GJ_INLINE float3 gj_dipole_sample(const gj_dipole_state *d, float u_lobe, float2 u)
{
    float h = 0.5f * (d->a - d->c), r = sqrt(h * h + d->b * d->b);
    float lp = 0.5f * (d->a + d->c) + r;
    float th = 0.5f * atan2(2.0f * d->b, d->a - d->c);
    float ct = cos(th), st = sin(th);
    float3 e1 = ct * d->s1 + st * d->s2, e2 = ct * d->s2 - st * d->s1;
    float3 ax = u_lobe * (d->a + d->c) < lp ? e1 : e2;
    float ca = fmin(fmax(2.0f * cos((2.0f * GJ_PI - acos(fmin(fmax(1.0f - 2.0f * u.x, -1.0f), 1.0f))) / 3.0f), -1.0f), 1.0f);
    return gj_phase_direction(ax, ca, u.y);
}

/* Index-matched boundary (PHYSICS.md s. 3 with n_a = n_b: r = 0, t = 1): the path and the
 * shadow rays go through it unchanged. Equal real indices and absorption indices within
 * 1e-6 (the reflectance of a boundary that differs only in kappa by dk is ~(dk/2n)^2,
 * below 1e-12: a fog's kappa, ~1e-8 for 1/m at 550 nm, counts as matched). */
GJ_INLINE int gj_index_matched(float2 n_a, float2 n_b)
{
    return n_a.x == n_b.x && fabs(n_a.y - n_b.y) <= 1e-6f;
}

#endif
