/* The boundary of a medium mesh: a smooth dielectric between the medium the path is
 * in (index n_a, the camera side) and the one across the surface (n_b), with the
 * media's mean indices (a minimal interface of the transport; the surface BSDFs of
 * kernels/materials/ are the general ones).
 *
 * One event is sampled with the unpolarized reflectance R = (|r_s|^2 + |r_p|^2)/2:
 * reflection with probability R, refraction otherwise (total internal reflection:
 * R = 1). The Jones matrix maps the field of the light arriving along -wi to the
 * field leaving toward the camera along -dir (PHYSICS.md s. 3, kernels/optics/
 * fresnel.h): for refraction the light travels from n_b into n_a, with the
 * flux-normalized amplitudes (|r|^2 + |t'|^2 = 1) and the radiance compression
 * (n_a/n_b)^2 as an amplitude factor n_a/n_b. *weight gets 1/probability. */
#ifndef GJ_RENDER_MEDIUM_BOUNDARY_H
#define GJ_RENDER_MEDIUM_BOUNDARY_H

#include "compat.h"
#include "optics/fresnel.h"

/* dir: the path's ray (unit); n: the surface normal on the ray's side (dot(n, dir) < 0);
 * *T: the path's transfer matrix (has_T = 0: the identity, *T not read), which picks the
 * event: with
 * probability proportional to ||T J_r||^2 and ||T J_t||^2 (J_t without the radiance
 * compression), so that the weight of a polarized path does not swing by the ratio
 * of the s and p reflectances at every event (near Brewster's angle an R-based
 * choice multiplies one polarization by up to 2 per reflection: heavy tails inside
 * a glass sphere). Returns 1 for a refraction (the path crosses into n_b), 0 for a
 * reflection.
 * Forced inline: Intel's OpenCL CPU compiler (runtime 2026.2), vectorizing a kernel across
 * work-items, passed dir to an out-of-line call of this function from the wrong lanes (in
 * work-item i the callee saw floats 4i..4i+2 of the lanes' dirs packed 3 floats apart, e.g.
 * (0, -cos 1deg, sin 2deg) for (sin 1deg, 0, -cos 1deg): cos_a 0, a spurious total internal
 * reflection; tests/test_cl_nested.c failed at several angles), which PoCL,
 * CL_CONFIG_USE_VECTORIZER=False and Oclgrind (no uninitialised or out-of-bounds reads) do
 * not show; inlined, the lanes are right. */
GJ_FORCE_INLINE int gj_dielectric_boundary_iface(float3 dir, float3 n, float2 n_a, float2 n_b, float u,
                                               int has_T, const cmat3 *T, float3 *wi, gj_jones_iface *J,
                                               float *weight)
{
    float cos_a = fmin(fmax(-dot(n, dir), 0.0f), 1.0f);
    gj_fresnel fa = gj_fresnel_interface(n_a, n_b, cos_a);
    float Rr = 0.5f * (cx_abs2(fa.rs) + cx_abs2(fa.rp));
    float eta = n_a.x / n_b.x;
    float sin2_b = eta * eta * (1.0f - cos_a * cos_a);
    float3 r = dir + 2.0f * cos_a * n;
    if (sin2_b >= 1.0f) {   /* total internal reflection */
        *wi = r;
#ifndef GJ_NO_POLARIZATION
        *J = gj_interface_iface(-r, -dir, gj_fresnel_s_axis(-r, n), fa.rs, fa.rp);
#endif
        *weight = 1.0f;
        return 0;
    }
    float cos_b = sqrt(fmax(1.0f - sin2_b, 0.0f));
    float3 t = normalize(eta * dir + (eta * cos_a - cos_b) * n);
#ifndef GJ_NO_POLARIZATION
    gj_jones_iface Jr = gj_interface_iface(-r, -dir, gj_fresnel_s_axis(-r, n), fa.rs, fa.rp);
    gj_fresnel fb = gj_fresnel_interface(n_b, n_a, cos_b);
    float2 ts, tp;
    gj_fresnel_radiance_t(n_b, n_a, fb, &ts, &tp);
    gj_jones_iface Jt = gj_interface_iface(-t, -dir, gj_fresnel_s_axis(-t, n), ts, tp);
    float a_r, a_t;
    if (has_T) {
        a_r = gj_times_iface_frobenius2(T, Jr);
        a_t = gj_times_iface_frobenius2(T, Jt);
    } else {
        a_r = 2.0f * Rr;
        a_t = cx_abs2(ts) + cx_abs2(tp);
    }
    float p_r = a_r + a_t > 0.0f ? a_r / (a_r + a_t) : Rr;
    if (u < p_r) {
        *wi = r;
        *J = Jr;
        *weight = 1.0f / p_r;
        return 0;
    }
    *wi = t;
    Jt.a_s *= eta;   /* the radiance compression as an amplitude factor */
    Jt.a_p *= eta;
    *J = Jt;
    *weight = 1.0f / (1.0f - p_r);
    return 1;
#else
    if (u < Rr) {
        *wi = r;
        *weight = 1.0f;
        return 0;
    }
    *wi = t;
    *weight = eta * eta;
    return 1;
#endif
}

/* gj_dielectric_boundary_iface with J as the full matrix (render trace, the kernel tests). */
GJ_FORCE_INLINE int gj_dielectric_boundary(float3 dir, float3 n, float2 n_a, float2 n_b, float u,
                                         int has_T, const cmat3 *T, float3 *wi, cmat3 *J, float *weight)
{
    gj_jones_iface j;
    int crossed = gj_dielectric_boundary_iface(dir, n, n_a, n_b, u, has_T, T, wi, &j, weight);
#ifndef GJ_NO_POLARIZATION
    *J = gj_jones_iface_matrix(j);
#else
    (void)J;
#endif
    return crossed;
}

#endif
