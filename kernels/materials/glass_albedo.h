/* The directional albedo E(mu) of a rough dielectric interface, reflection plus refraction in flux
 * units, from the table of tools/gen_glass_albedo.c (kernels/materials/glass_albedo_table.h), per lobe as
 * its efficiency (the lobe's albedo over its Fresnel share of the light), as a function of mu = cos(wo, n), the glTF roughness r = sqrt(alpha) and the relative index eta = n_x / n_o
 * across the interface (s = (e - 1)/(e + 1) of e = eta or 1 / eta, clamped to the table's 0.4: eta
 * 2.33). Single scattering on the GGX microsurface loses 1 - E (3% at normal incidence for roughness 0.7
 * and ior 1.5, 19% from inside at mu 0.6); a volume's interface divides each lobe by its efficiency at
 * mu_o (whatever share KHR_materials_specular gives it), the albedo scaling of Kulla & Conty 2017 ("Revisiting Physically Based Shading at Imageworks"), so that it
 * conserves energy as the multiply scattered light of the microsurface would, at the price of exact
 * reciprocity (the scaling depends on mu_o only). Linear interpolation in each coordinate; the
 * smooth row (r = 0) is 1. */
#ifndef GJ_MATERIALS_GLASS_ALBEDO_H
#define GJ_MATERIALS_GLASS_ALBEDO_H

#include "compat.h"
#include "materials/coat_albedo.h"
#include "materials/glass_albedo_table.h"

/* The loss 1 - E at roughness node j, linear in mu (cell i, fraction fi) and s (k, fk); the table
 * holds it in half precision (vload_half). */
GJ_INLINE float gj_glass_loss_node(int lobe, int side, int k, float fk, int j, int i, float fi)
{
    __constant const half *t = (__constant const half *)gj_glass_loss_table +
                               (((lobe * 2 + side) * GJ_GLASS_E_NS + k) * GJ_GLASS_E_NR + j) * GJ_GLASS_E_NMU + i;
    __constant const half *u = t + GJ_GLASS_E_NR * GJ_GLASS_E_NMU;
    return mix(mix(vload_half(0, t), vload_half(1, t), fi), mix(vload_half(0, u), vload_half(1, u), fi), fk);
}

/* The efficiency of the reflection (lobe 0) or the refraction (lobe 1) at mu, r, eta. */
GJ_INLINE float gj_glass_albedo(int lobe, float mu, float r, float eta)
{
    int side = eta < 1.0f;
    float e = side ? 1.0f / eta : eta;
    float s = (e - 1.0f) / (e + 1.0f);
    float fi, fj, fk;
    int i = gj_coat_cell(mu * (float)(GJ_GLASS_E_NMU - 1), GJ_GLASS_E_NMU, &fi);
    int j = gj_coat_cell(r * (float)(GJ_GLASS_E_NR - 1), GJ_GLASS_E_NR, &fj);
    int k = gj_coat_cell(s * (1.0f / GJ_GLASS_E_DS), GJ_GLASS_E_NS, &fk);
    float l0 = gj_glass_loss_node(lobe, side, k, fk, j, i, fi);
    float l1 = gj_glass_loss_node(lobe, side, k, fk, j + 1, i, fi);
    /* the loss grows as a power of r (1 - E about r^4.4 for ior 1.5 between r 0.2 and 0.4, where a linear
       interpolation is 0.25% off): interpolated as a power between nodes, as r^4 below the first */
    if (j == 0) return 1.0f - l1 * (fj * fj) * (fj * fj);
    if (!(l0 > 1e-6f && l1 > 1e-6f)) return 1.0f - mix(l0, l1, fj);
    /* l0 (l1 / l0)^t, t = log(x / j) / log((j + 1) / j) at x = j + fj: as exp2(t log2(l1 / l0)), the
       divisor's reciprocal from the table (pow and the two log were ~8% of gj_shade on a rough glass
       scene, PoCL) */
    float t = log2(((float)j + fj) / (float)j) * gj_glass_e_inv_log2_step[j];
    return 1.0f - l0 * exp2(t * log2(l1 / l0));
}

#endif
