/* gj_material (host/scene/scene.h) -> the device record of the polarization BSDFs
 * (kernels/materials/bsdf_gpu.h, read by kernels/materials/bsdf.h). */
#ifndef GJ_MATERIAL_GPU_H_HOST
#define GJ_MATERIAL_GPU_H_HOST

#include <stddef.h>

#include "kernels/materials/bsdf_gpu.h"
#include "scene/scene.h"

/* Fills *out from *m:
 *  - metallic (glTF) is the conductor probability; GJPT_materials_conductor makes it 1 and
 *    selects the tabulated metal (index into host/spectral/metals.h, the table uploaded by
 *    gj_metal_pack) or the constant n + ik; otherwise Gulbrandsen 2014 from the base colour;
 *  - transmission (KHR_materials_transmission) is the glass probability of the rest;
 *  - alpha = gj_ggx_alpha(roughness) (kernels/materials/bsdf_gpu.h, as the kernels for a
 *    textured roughness);
 *  - the dielectric index: the interior medium's first principal axis (GJPT_materials_medium,
 *    or KHR_materials_volume/ior/dispersion mapped onto it), else KHR_materials_dispersion's
 *    Abbe form when dispersion > 0, else the constant ior;
 *  - specularFactor and the uplifted specularColorFactor scale the coat reflectance;
 *  - KHR_materials_iridescence factor, film ior, thickness range.
 * Needs the RGB uplift table (host/spectral/spectrum.h) for the specular colour; 0 on success, -1
 * with a message naming the material when the uplift is missing or a value is invalid. */
int gj_bsdf_gpu_from_material(const gj_material *m, gj_gpu_bsdf *out, char *err, size_t errlen);

#endif
