/* The kernel feature groups a scene uses (kernels/render/kernel_features.h), from the arrays
 * uploaded for it: a group is left out of the render program only where no record could take its
 * code at run time. Every test is the run-time test's own condition, or wider. */
#include "device/scene_arrays.h"
#include "kernels/lights/light_gpu.h"
#include "kernels/materials/bsdf_gpu.h"
#include "kernels/materials/material_gpu.h"
#include "kernels/render/frame.h"
#include "kernels/render/kernel_features.h"
#include "kernels/render/optics_gpu.h"

/* Whether material d samples a texture per hit, or has COLOR_0 (shade/surface.h,
 * shade/bsdf_bounce.h, shade/emission.h, materials/material_textures.h). */
static int material_textured(const gj_gpu_material *d)
{
    const int tex[] = { d->base_tex, d->mr_tex, d->emit_tex, d->irid_tex, d->normal_tex, d->aniso_tex,
                        d->cc_tex, d->ccr_tex, d->sheen_tex, d->sheenr_tex, d->trans_tex, d->spec_tex,
                        d->spec_color_tex, d->ccn_tex, d->dt_tex, d->dtc_tex };
    for (size_t i = 0; i < sizeof tex / sizeof tex[0]; i++)
        if (tex[i] >= 0) return 1;
    return (d->flags & (GJ_MAT_VERTEX_COLOR | GJ_MAT_LAYER_TEX)) != 0;
}

/* Whether record r has a layer or a variant of materials/bsdf_impl.h's setup beyond the glTF base
 * mix (written as !(x == 0) so that a NaN factor counts as present). */
static int bsdf_layered(const gj_gpu_bsdf *r)
{
    return !(r->irid_factor == 0.0f) || !(r->cc_factor == 0.0f) || !(r->sheen_max == 0.0f) ||
           !(r->dt_factor == 0.0f) || (r->flags & GJ_BSDF_REC_THIN_WALLED);
}

int gj_device_kernel_features(const gj_scene_arrays *a, const gj_scene_gpu *g)
{
    int used = 0;
    const gj_gpu_material *mats = a->mats.data;
    const gj_gpu_bsdf *bsdfs = a->bsdfs.data;
    for (size_t m = 0; m < a->num_materials; m++) {
        if (material_textured(&mats[m])) used |= GJ_FEATURE_TEXTURES;
        if (bsdf_layered(&bsdfs[m])) used |= GJ_FEATURE_LAYERS;
    }
    const gj_gpu_light *lights = a->lights.data;
    size_t nl = a->lights.bytes / sizeof(gj_gpu_light);
    for (size_t i = 0; i < nl; i++)
        if (lights[i].type != GJ_LIGHT_TRI) used |= GJ_FEATURE_LIGHTS;
    if (g->env_type != GJ_ENV_NONE || (g->optics_flags & GJ_SCENE_HAS_POL_EMITTERS)) used |= GJ_FEATURE_LIGHTS;
    if (g->optics_flags & GJ_SCENE_HAS_SHEETS) used |= GJ_FEATURE_SHEETS;
    return used;
}
