/* Device record of one surface material for the polarization BSDFs (kernels/materials/bsdf.h),
 * shared by the host (host/device/bsdfs.c fills it from a gj_material) and the kernels.
 * Plain 4-byte fields only, so the C and OpenCL C layouts agree (144 bytes).
 *
 * Per-hit inputs that come from textures (base colour, iridescence thickness) are NOT in
 * here: the integrator samples them and passes them to gj_bsdf_setup. */
#ifndef GJ_MATERIALS_BSDF_GPU_H
#define GJ_MATERIALS_BSDF_GPU_H

#include "compat.h"

/* gj_gpu_bsdf.conductor: where the metal's complex index comes from. */
#define GJ_BSDF_METAL_GULBRANDSEN 0 /* glTF metallic: base colour -> Gulbrandsen 2014 (edge tint = base colour) */
#define GJ_BSDF_METAL_TABLE 1       /* GJPT_materials_conductor by name: host/spectral/metals.h table index `metal` */
#define GJ_BSDF_METAL_CONSTANT 2    /* GJPT_materials_conductor n + ik */

/* gj_gpu_bsdf.flags */
#define GJ_BSDF_REC_THIN_WALLED 1  /* the glass component is a thin-walled sheet (KHR_materials_transmission
                                      without a volume; materials/thin_dielectric.h) */
#define GJ_BSDF_REC_SPEC_F0 2       /* KHR_materials_specular with a colour (specularColorFactor not white, or
                                      specularColorTexture): the colour scales the coat's F0 only (gj_bsdf_specular) */
#define GJ_BSDF_REC_VOLUME 4        /* the glass component bounds a KHR_materials_volume medium through the BSDF
                                      (roughness, transmissionFactor < 1, specular, iridescence or a tint:
                                      shade/volume_boundary.h; without them the medium boundary's smooth
                                      dielectric, render/medium_boundary.h) */
#define GJ_BSDF_REC_SPEC_GLASS 8    /* KHR_materials_specular on a thin-walled sheet (not the glTF defaults): the
                                      sheet's reflection scaled, its F0 tinted, the rest transmitted
                                      (materials/thin_dielectric.h) */

/* GGX alpha of a glTF roughness: roughness^2 of the roughness clamped to [0, 1], at least
 * 1e-3 (the host for roughnessFactor, the kernels for a textured roughness per hit). */
GJ_INLINE float gj_ggx_alpha(float roughness)
{
    float r = roughness > 0.0f ? (roughness < 1.0f ? roughness : 1.0f) : 0.0f;
    float a = r * r;
    return a > 1e-3f ? a : 1e-3f;
}

typedef struct gj_gpu_bsdf {
    float metallic;       /* probability of the conductor component (1 with GJPT_materials_conductor) */
    float transmission;   /* KHR_materials_transmission: probability of the glass component among the rest */
    float alpha;          /* GGX alpha = roughness^2; < GJ_BSDF_SMOOTH_ALPHA: smooth (delta) interface */
    float spec_factor;    /* KHR_materials_specular specularFactor: scales the coat reflectance (0: bare Lambert) */
    float spec_color[3];  /* sigmoid coefficients of specularColorFactor (times the coat reflectance; with
                              GJ_BSDF_REC_SPEC_F0 times its F0 only) */
    int ior_model;        /* GJ_IOR_* (kernels/optics/medium_desc.h) of the dielectric (coat and glass) */
    float ior_coef[6];    /* its coefficients: CONSTANT n; ABBE n_d, 20/V_d; CAUCHY A,B,C; SELLMEIER B1-3,C1-3 */
    int conductor;        /* GJ_BSDF_METAL_* */
    int metal;            /* table index (GJ_BSDF_METAL_TABLE), else -1 */
    float metal_n, metal_k; /* GJ_BSDF_METAL_CONSTANT */
    float irid_factor;    /* KHR_materials_iridescence factor: probability that the film is present */
    float irid_ior;       /* film index */
    float irid_thickness[2]; /* min, max (nm): d = mix(min, max, thickness texture value) */
    int flags;            /* GJ_BSDF_REC_* */
    int pad;
    float cc_factor;      /* KHR_materials_clearcoat clearcoatFactor (0: no clearcoat) */
    float cc_alpha;       /* GGX alpha of clearcoatRoughnessFactor (gj_ggx_alpha) */
    float sheen_color[3]; /* KHR_materials_sheen: sigmoid coefficients of sheenColorFactor */
    float sheen_max;      /* max(sheenColorFactor) (0: no sheen) */
    float sheen_r;        /* sheenRoughnessFactor in [0, 1] */
    int pad2;
    float dt_factor;      /* KHR_materials_diffuse_transmission diffuseTransmissionFactor: probability that the
                             coated base's diffuse lobe transmits (materials/bsdf_impl.h) */
    float dt_color[3];    /* sigmoid coefficients of diffuseTransmissionColorFactor */
} gj_gpu_bsdf;

#endif
