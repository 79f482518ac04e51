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

#include "../optics/fresnel.h"

/* dir: the path's ray (unit); n: the surface normal on the ray's side (dot(n, dir) < 0).
 * Returns 1 for a refraction (the path crosses into n_b), 0 for a reflection. */
static inline int gj_dielectric_boundary(float3 dir, float3 n, float2 n_a, float2 n_b, float u,
                                         float3 *wi, cmat3 *J, float *weight)
{
    float cos_a = fmin(fmax(-dot(n, dir), 0.0f), 1.0f);
    gj_fresnel fa = gj_fresnel_interface(n_a, n_b, cos_a);
    float Rr = 0.5f * (cx_abs2(fa.rs) + cx_abs2(fa.rp));
    float eta = n_a.x / n_b.x;
    float sin2_b = eta * eta * (1.0f - cos_a * cos_a);
    if (sin2_b >= 1.0f) Rr = 1.0f;
    if (u < Rr || Rr >= 1.0f) {
        float3 r = dir + 2.0f * cos_a * n;
        *wi = r;
#ifndef GJ_NO_POLARIZATION
        float3 s = gj_fresnel_s_axis(-r, n);
        *J = gj_interface_jones(-r, -dir, s, fa.rs, fa.rp);
        *weight = 1.0f / Rr;
#else
        *weight = 1.0f;
#endif
        return 0;
    }
    float cos_b = sqrt(fmax(1.0f - sin2_b, 0.0f));
    float3 t = normalize(eta * dir + (eta * cos_a - cos_b) * n);
    *wi = t;
#ifndef GJ_NO_POLARIZATION
    gj_fresnel fb = gj_fresnel_interface(n_b, n_a, cos_b);
    float2 ts, tp;
    gj_fresnel_radiance_t(n_b, n_a, fb, &ts, &tp);
    float3 s = gj_fresnel_s_axis(-t, n);
    *J = cm3_scale(gj_interface_jones(-t, -dir, s, ts, tp), eta);
    *weight = 1.0f / (1.0f - Rr);
#else
    *weight = eta * eta;
#endif
    return 1;
}

#endif
