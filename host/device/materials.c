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

_Static_assert(sizeof(gj_gpu_material) == 648, "gj_gpu_material: host and kernel layouts must agree");

/* A material's texture reference: its index (-1 when there is none or it is out of range),
 * UV slot (0 or 1: which of the material's two TEXCOORD sets, gj_material_uv_sets; the set
 * itself for a material whose textures use sets 0 and 1 only) and transform. */
static void texture_slot(const gj_scene *scene, const int sets[2], const gj_texref *t, int *tex, int *texcoord,
                         float xf[6])
{
    *tex = (t->texture >= 0 && (size_t)t->texture < scene->num_textures) ? t->texture : -1;
    *texcoord = gj_material_uv_slot(sets, t->texcoord);
    memcpy(xf, t->transform, 6 * sizeof(float));
}

/* Per material: whether a triangle of it has a vertex colour other than white (COLOR_0); one pass
 * over the triangles. NULL (none) when the scene has no colours or out of memory (then 1 is
 * returned in *oom). */
static unsigned char *materials_with_vertex_colors(const gj_scene *scene, size_t nm, int *oom)
{
    *oom = 0;
    if (!scene->colors) return NULL;
    unsigned char *vc = calloc(nm ? nm : 1, 1);
    if (!vc) { *oom = 1; return NULL; }
    for (size_t t = 0; t < scene->num_triangles; t++) {
        int32_t m = scene->tri_material[t];
        if (m < 0 || (size_t)m >= nm || vc[m]) continue;
        for (int k = 0; k < 3; k++) {
            const float *c = scene->colors + 4 * (size_t)scene->indices[3 * t + k];
            if (c[0] != 1.0f || c[1] != 1.0f || c[2] != 1.0f || c[3] != 1.0f) vc[m] = 1;
        }
    }
    return vc;
}

int gj_device_materials(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, char *err, size_t errlen)
{
    size_t nm = a->num_materials;
    gj_gpu_material *mats = calloc(nm, sizeof(gj_gpu_material));
    if (!mats) return gj_scene_arrays_oom(scene, err, errlen);
    gj_host_array_own(&a->mats, mats, nm * sizeof(gj_gpu_material));
    int oom;
    unsigned char *vcol = materials_with_vertex_colors(scene, nm, &oom);
    if (oom) return gj_scene_arrays_oom(scene, err, errlen);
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
        if (vcol && vcol[m]) d->flags |= GJ_MAT_VERTEX_COLOR; /* COLOR_0 multiplies the base colour */
        if (src.alpha_mode == GJ_ALPHA_MASK) {
            d->flags |= GJ_MAT_ALPHA_MASK;
            g->optics_flags |= GJ_SCENE_HAS_CUTOUTS; /* shadow rays then test alpha */
        } else if (src.alpha_mode == GJ_ALPHA_BLEND) {
            d->flags |= GJ_MAT_ALPHA_BLEND;          /* stochastic transparency (shade/surface.h) */
            g->optics_flags |= GJ_SCENE_HAS_CUTOUTS; /* shadow rays pass 1 - alpha (stages/shadow.cl) */
        }
        if (src.unlit) d->flags |= GJ_MAT_UNLIT;     /* shade/unlit.h */
        d->alpha_cutoff = src.alpha_cutoff;
        int sets[2];
        gj_material_uv_sets(&src, sets);
        texture_slot(scene, sets, &src.base_color_tex, &d->base_tex, &d->base_texcoord, d->tex_xf);
        /* metallicRoughnessTexture and emissiveTexture (kernels/materials/material_textures.h) */
        d->roughness = rough;
        texture_slot(scene, sets, &src.metallic_roughness_tex, &d->mr_tex, &d->mr_texcoord, d->mr_xf);
        texture_slot(scene, sets, &src.iridescence_thickness_tex, &d->irid_tex, &d->irid_texcoord, d->irid_xf);
        texture_slot(scene, sets, &src.emissive_tex, &d->emit_tex, &d->emit_texcoord, d->emit_xf);
        texture_slot(scene, sets, &src.transmission_tex, &d->trans_tex, &d->trans_texcoord, d->trans_xf);
        if (!(src.transmission > 0.0f)) d->trans_tex = -1;   /* the factor is 0: nothing to scale */
        /* KHR_materials_specular textures (kernels/shade/bsdf_bounce.h, materials/bsdf_impl.h gj_bsdf_specular) */
        texture_slot(scene, sets, &src.specular_tex, &d->spec_tex, &d->spec_texcoord, d->spec_xf);
        texture_slot(scene, sets, &src.specular_color_tex, &d->spec_color_tex, &d->spec_color_texcoord,
                     d->spec_color_xf);
        if (!(src.specular > 0.0f)) d->spec_tex = d->spec_color_tex = -1;   /* specularFactor 0: a bare base */
        memcpy(d->spec_color_rgb, src.specular_color, 3 * sizeof(float));
        if (!(d->emit[3] > 0.0f)) d->emit_tex = -1;
        /* KHR_materials_clearcoat / sheen textures (kernels/materials/material_textures.h gj_mat_layers) */
        texture_slot(scene, sets, &src.clearcoat_tex, &d->cc_tex, &d->cc_texcoord, d->cc_xf);
        texture_slot(scene, sets, &src.clearcoat_roughness_tex, &d->ccr_tex, &d->ccr_texcoord, d->ccr_xf);
        texture_slot(scene, sets, &src.sheen_color_tex, &d->sheen_tex, &d->sheen_texcoord, d->sheen_xf);
        texture_slot(scene, sets, &src.sheen_roughness_tex, &d->sheenr_tex, &d->sheenr_texcoord, d->sheenr_xf);
        for (int k = 0; k < 3; k++) d->sheen_rgb[k] = fminf(fmaxf(src.sheen_color[k], 0.0f), 1.0f);
        d->cc_roughness = fminf(fmaxf(src.clearcoat_roughness, 0.0f), 1.0f);
        if (!(src.clearcoat > 0.0f)) d->cc_tex = d->ccr_tex = -1;   /* no coat: nothing to texture */
        if (!(d->sheen_rgb[0] > 0.0f || d->sheen_rgb[1] > 0.0f || d->sheen_rgb[2] > 0.0f))
            d->sheen_tex = d->sheenr_tex = -1;
        if (d->cc_tex >= 0 || d->ccr_tex >= 0 || d->sheen_tex >= 0 || d->sheenr_tex >= 0)
            d->flags |= GJ_MAT_LAYER_TEX;
        memcpy(d->emit_rgb, src.emissive, 3 * sizeof(float));
        /* KHR_materials_diffuse_transmission textures (kernels/shade/bsdf_bounce.h) */
        texture_slot(scene, sets, &src.diffuse_transmission_tex, &d->dt_tex, &d->dt_texcoord, d->dt_xf);
        texture_slot(scene, sets, &src.diffuse_transmission_color_tex, &d->dtc_tex, &d->dtc_texcoord, d->dtc_xf);
        memcpy(d->dt_color_rgb, src.diffuse_transmission_color, 3 * sizeof(float));
        if (!(src.diffuse_transmission > 0.0f)) d->dt_tex = d->dtc_tex = -1;   /* factor 0: nothing transmits */
        /* Tangent space (kernels/shade/tangent_frame.h): normal map, KHR_materials_anisotropy. */
        texture_slot(scene, sets, &src.normal_tex, &d->normal_tex, &d->normal_texcoord, d->normal_xf);
        d->normal_scale = src.normal_scale;
        d->aniso_strength = fminf(fmaxf(src.anisotropy_strength, 0.0f), 1.0f);
        d->aniso_rot[0] = cosf(src.anisotropy_rotation);
        d->aniso_rot[1] = sinf(src.anisotropy_rotation);
        texture_slot(scene, sets, &src.anisotropy_tex, &d->aniso_tex, &d->aniso_texcoord, d->aniso_xf);
        texture_slot(scene, sets, &src.clearcoat_normal_tex, &d->ccn_tex, &d->ccn_texcoord, d->ccn_xf);
        d->ccn_scale = src.clearcoat_normal_scale;
        if (!(src.clearcoat > 0.0f)) d->ccn_tex = -1;   /* no coat: no coat normal */
        if (scene->tangents && gj_material_needs_tangents(scene, &src)) {
            d->flags |= GJ_MAT_TANGENT_SPACE;
            g->optics_flags |= GJ_SCENE_HAS_TANGENT_SPACE;
        } else {
            d->normal_tex = -1;
            d->ccn_tex = -1;
            d->aniso_tex = -1;
            d->aniso_strength = 0.0f;
        }
    }
    free(vcol);
    return 0;
}
