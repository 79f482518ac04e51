/* The directional albedo E(mu, r) of the KHR_materials_sheen lobe (sheen colour 1), from the
 * table of tools/gen_sheen_albedo.c (kernels/materials/sheen_albedo_table.h): the layer under the
 * sheen is scaled by 1 - max(sheenColor) E (KHR_materials_sheen, "Albedo scaling"). Bilinear in
 * mu = cos(wo, n) and r = sheenRoughness. */
#ifndef GJ_MATERIALS_SHEEN_ALBEDO_H
#define GJ_MATERIALS_SHEEN_ALBEDO_H

#include "compat.h"
#include "materials/sheen_albedo_table.h"

GJ_INLINE float gj_sheen_albedo(float mu, float r)
{
    float x = fmin(fmax(mu, 0.0f), 1.0f) * (float)(GJ_SHEEN_E_NMU - 1);
    float y = fmin(fmax(r, 0.0f), 1.0f) * (float)(GJ_SHEEN_E_NR - 1);
    int i = min((int)x, GJ_SHEEN_E_NMU - 2), j = min((int)y, GJ_SHEEN_E_NR - 2);
    float fi = x - (float)i, fj = y - (float)j;
    __constant const float *t = gj_sheen_e_table + j * GJ_SHEEN_E_NMU + i;
    return mix(mix(t[0], t[1], fi), mix(t[GJ_SHEEN_E_NMU], t[GJ_SHEEN_E_NMU + 1], fi), fj);
}

#endif
