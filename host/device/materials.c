/* Materials on the device: one gj_gpu_material per material (kernels/materials/material_gpu.h):
 * base colour and emission as sigmoid coefficients, flags, alpha cut-off, and the textures
 * sampled per hit with their TEXCOORD sets and KHR_texture_transform. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "device/scene_arrays.h"
#include "kernels/materials/material_gpu.h"
#include "kernels/render/optics_gpu.h"
#include "scene/tangents.h"
#include "spectral/spectrum.h"

_Static_assert(sizeof(gj_gpu_material) == 428, "gj_gpu_material: host and kernel layouts must agree");

/* A material's texture reference: its index (-1 when there is none or it is out of range),
 * TEXCOORD set (0 or 1) and transform. */
static void texture_slot(const gj_scene *scene, const gj_texref *t, int *tex, int *texcoord, float xf[6])
{
    *tex = (t->texture >= 0 && (size_t)t->texture < scene->num_textures) ? t->texture : -1;
    *texcoord = t->texcoord == 1 ? 1 : 0;
    memcpy(xf, t->transform, 6 * sizeof(float));
}

int gj_device_materials(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, char *err, size_t errlen)
{
    size_t nm = a->num_materials;
    gj_gpu_material *mats = calloc(nm, sizeof(gj_gpu_material));
    if (!mats) return gj_scene_arrays_oom(scene, err, errlen);
    gj_host_array_own(&a->mats, mats, nm * sizeof(gj_gpu_material));
    for (size_t m = 0; m < nm; m++) {
        gj_material src = gj_scene_material(scene, m);
        gj_gpu_material *d = &mats[m];
        float c[3];
        gj_rgb_to_sigmoid(src.base_color, c);
        d->base[0] = c[0]; d->base[1] = c[1]; d->base[2] = c[2]; d->base[3] = src.base_color[3];
        memcpy(d->base_rgb, src.base_color, sizeof(d->base_rgb));
        float f = 0.0f;
        if (src.emissive[0] > 0.0f || src.emissive[1] > 0.0f || src.emissive[2] > 0.0f) {
            gj_emission_params(src.emissive, &f, c);
            d->emit[0] = c[0]; d->emit[1] = c[1]; d->emit[2] = c[2]; d->emit[3] = f;
            d->flags |= GJ_MAT_EMISSIVE;
        }
        float rough = fminf(fmaxf(src.roughness, 0.0f), 1.0f);
        if (src.double_sided) d->flags |= GJ_MAT_DOUBLE_SIDED;
        if (src.alpha_mode == GJ_ALPHA_MASK) {
            d->flags |= GJ_MAT_ALPHA_MASK;
            g->optics_flags |= GJ_SCENE_HAS_CUTOUTS; /* shadow rays then test alpha */
        }
        d->alpha_cutoff = src.alpha_cutoff;
        texture_slot(scene, &src.base_color_tex, &d->base_tex, &d->base_texcoord, d->tex_xf);
        /* metallicRoughnessTexture and emissiveTexture (kernels/materials/material_textures.h) */
        d->roughness = rough;
        texture_slot(scene, &src.metallic_roughness_tex, &d->mr_tex, &d->mr_texcoord, d->mr_xf);
        texture_slot(scene, &src.iridescence_thickness_tex, &d->irid_tex, &d->irid_texcoord, d->irid_xf);
        texture_slot(scene, &src.emissive_tex, &d->emit_tex, &d->emit_texcoord, d->emit_xf);
        if (!(d->emit[3] > 0.0f)) d->emit_tex = -1;
        /* KHR_materials_clearcoat / sheen textures (kernels/materials/material_textures.h gj_mat_layers) */
        texture_slot(scene, &src.clearcoat_tex, &d->cc_tex, &d->cc_texcoord, d->cc_xf);
        texture_slot(scene, &src.clearcoat_roughness_tex, &d->ccr_tex, &d->ccr_texcoord, d->ccr_xf);
        texture_slot(scene, &src.sheen_color_tex, &d->sheen_tex, &d->sheen_texcoord, d->sheen_xf);
        texture_slot(scene, &src.sheen_roughness_tex, &d->sheenr_tex, &d->sheenr_texcoord, d->sheenr_xf);
        for (int k = 0; k < 3; k++) d->sheen_rgb[k] = fminf(fmaxf(src.sheen_color[k], 0.0f), 1.0f);
        d->cc_roughness = fminf(fmaxf(src.clearcoat_roughness, 0.0f), 1.0f);
        if (!(src.clearcoat > 0.0f)) d->cc_tex = d->ccr_tex = -1;   /* no coat: nothing to texture */
        if (!(d->sheen_rgb[0] > 0.0f || d->sheen_rgb[1] > 0.0f || d->sheen_rgb[2] > 0.0f))
            d->sheen_tex = d->sheenr_tex = -1;
        if (d->cc_tex >= 0 || d->ccr_tex >= 0 || d->sheen_tex >= 0 || d->sheenr_tex >= 0)
            d->flags |= GJ_MAT_LAYER_TEX;
        memcpy(d->emit_rgb, src.emissive, 3 * sizeof(float));
        /* Tangent space (kernels/shade/tangent_frame.h): normal map, KHR_materials_anisotropy. */
        texture_slot(scene, &src.normal_tex, &d->normal_tex, &d->normal_texcoord, d->normal_xf);
        d->normal_scale = src.normal_scale;
        d->aniso_strength = fminf(fmaxf(src.anisotropy_strength, 0.0f), 1.0f);
        d->aniso_rot[0] = cosf(src.anisotropy_rotation);
        d->aniso_rot[1] = sinf(src.anisotropy_rotation);
        texture_slot(scene, &src.anisotropy_tex, &d->aniso_tex, &d->aniso_texcoord, d->aniso_xf);
        if (scene->tangents && gj_material_needs_tangents(scene, &src)) {
            d->flags |= GJ_MAT_TANGENT_SPACE;
            g->optics_flags |= GJ_SCENE_HAS_TANGENT_SPACE;
        } else {
            d->normal_tex = -1;
            d->aniso_tex = -1;
            d->aniso_strength = 0.0f;
        }
    }
    return 0;
}
