/* The directional albedo of the glTF base's coat reflection and its hemispherical average,
 * from the table of tools/gen_coat_albedo.c (kernels/materials/coat_albedo_table.h):
 *
 *   E(mu)  = int f_spec(wo, wi) cos_i dwi        (the coat's GGX reflection, spec_k = 1)
 *   E_avg  = 2 int_0^1 E(mu) mu dmu
 *
 * as functions of mu = cos(wo, n), the glTF roughness r = sqrt(alpha) and s = (n - 1)/(n + 1).
 * They make the layered base conserve energy by albedo scaling (Kulla & Conty 2017, "Revisiting
 * Physically Based Shading at Imageworks", s. on the multiple-scattering lobe, applied to the
 * layer under the coat): the light the coat does not reflect, 1 - spec_k E, enters the base
 * (coated_diffuse.h). Linear interpolation in each coordinate; the smooth coat (r = 0 row) is
 * the exact Fresnel average. */
#ifndef GJ_MATERIALS_COAT_ALBEDO_H
#define GJ_MATERIALS_COAT_ALBEDO_H

#include "compat.h"
#include "materials/coat_albedo_table.h"

/* Cell index and fraction of x in [0, n - 1] (clamped). */
GJ_INLINE int gj_coat_cell(float x, int n, float *f)
{
    x = fmin(fmax(x, 0.0f), (float)(n - 1));
    int i = min((int)x, n - 2);
    *f = x - (float)i;
    return i;
}

/* s = (n - 1)/(n + 1) of the coat index (n < 1: treated as 1, no reflection). */
GJ_INLINE float gj_coat_albedo_s(float ior)
{
    return fmax(ior - 1.0f, 0.0f) / (ior + 1.0f);
}

/* E(mu) of the rough coat (spec_k = 1). */
GJ_INLINE float gj_coat_albedo(float mu, float r, float s)
{
    float fi, fj, fk;
    int i = gj_coat_cell(mu * (float)(GJ_COAT_E_NMU - 1), GJ_COAT_E_NMU, &fi);
    int j = gj_coat_cell(r * (float)(GJ_COAT_E_NR - 1), GJ_COAT_E_NR, &fj);
    int k = gj_coat_cell(s * (1.0f / GJ_COAT_E_DS), GJ_COAT_E_NS, &fk);
    float e[2];
    for (int q = 0; q < 2; q++) {
        __constant const float *t = gj_coat_e_table + ((k + q) * GJ_COAT_E_NR + j) * GJ_COAT_E_NMU + i;
        float e0 = mix(t[0], t[1], fi), e1 = mix(t[GJ_COAT_E_NMU], t[GJ_COAT_E_NMU + 1], fi);
        e[q] = mix(e0, e1, fj);
    }
    return mix(e[0], e[1], fk);
}

/* E_avg of the coat (spec_k = 1); r = 0 for a smooth coat. */
GJ_INLINE float gj_coat_albedo_avg(float r, float s)
{
    float fj, fk;
    int j = gj_coat_cell(r * (float)(GJ_COAT_E_NR - 1), GJ_COAT_E_NR, &fj);
    int k = gj_coat_cell(s * (1.0f / GJ_COAT_E_DS), GJ_COAT_E_NS, &fk);
    __constant const float *t = gj_coat_e_avg_table + k * GJ_COAT_E_NR + j;
    return mix(mix(t[0], t[1], fj), mix(t[GJ_COAT_E_NR], t[GJ_COAT_E_NR + 1], fj), fk);
}

#endif
