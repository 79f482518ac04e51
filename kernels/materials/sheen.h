/* KHR_materials_sheen: the Charlie sheen lobe of Estevez & Kulla 2017 ("Production Friendly
 * Microfacet Sheen BRDF", SIGGRAPH course), as the glTF Sample Viewer evaluates it:
 *   f = sheen(lambda) D(h) V(wo, wi),
 *   D(h) = (2 + 1/a) sin(theta_h)^(1/a) / (2 pi),  a = sheenRoughness^2,
 *   V = 1 / ((1 + L(mu_o) + L(mu_i)) 4 mu_o mu_i), clamped to [0, 1],
 * L the fitted Smith Lambda of the paper (their (a..e) interpolated by (1 - a)^2). No Fresnel.
 * The lobe depolarizes (PHYSICS.md s. 2, like the diffuse base): it is a DEPOLARIZING lobe,
 * sampled with the cosine-weighted hemisphere (pdf cos_i / pi). Local frame: +z the normal on
 * wo's side. Its directional albedo is sheen_albedo.h (the same model, tabulated). */
#ifndef GJ_MATERIALS_SHEEN_H
#define GJ_MATERIALS_SHEEN_H

#include "compat.h"

GJ_INLINE float gj_sheen_lambda_fit(float x, float a)
{
    float t = (1.0f - a) * (1.0f - a);
    float pa = mix(21.5473f, 25.3245f, t), pb = mix(3.82987f, 3.32435f, t), pc = mix(0.19823f, 0.16801f, t);
    float pd = mix(-1.97760f, -1.27393f, t), pe = mix(-4.32054f, -4.85967f, t);
    return pa / (1.0f + pb * pow(x, pc)) + pd * x + pe;
}

/* Lambda(mu) of the sheen (Estevez & Kulla, the fit mirrored about mu = 1/2). */
GJ_INLINE float gj_sheen_lambda(float mu, float a)
{
    return mu < 0.5f ? exp(gj_sheen_lambda_fit(mu, a))
                     : exp(2.0f * gj_sheen_lambda_fit(0.5f, a) - gj_sheen_lambda_fit(1.0f - mu, a));
}

/* f / sheen colour for wo_l, wi_l (local, both above), sheenRoughness r (0: no lobe). */
GJ_INLINE float gj_sheen_brdf(float3 wo_l, float3 wi_l, float r)
{
    if (!(r > 0.0f) || !(wo_l.z > 0.0f) || !(wi_l.z > 0.0f)) return 0.0f;
    float a = fmax(r * r, 1e-4f);
    float3 h = wo_l + wi_l;
    float hl2 = dot(h, h);
    if (!(hl2 > 0.0f)) return 0.0f;
    float s2h = fmax(0.0f, (h.x * h.x + h.y * h.y) / hl2);
    float d = (2.0f + 1.0f / a) * pow(s2h, 0.5f / a) * (0.5f * GJ_INV_PI);
    float mo = fmin(wo_l.z, 1.0f), mi = fmin(wi_l.z, 1.0f);
    float v = 1.0f / ((1.0f + gj_sheen_lambda(mo, a) + gj_sheen_lambda(mi, a)) * 4.0f * mo * mi);
    return d * fmin(v, 1.0f);
}

#endif
