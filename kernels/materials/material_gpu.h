/* Device form of one glTF metallic-roughness material, shared by the host
 * (host/device/scene_device.c fills it) and the kernels. Plain 4-byte fields only, so the
 * C and OpenCL C layouts agree (648 bytes).
 *
 * Spectra are Jakob-Hanika sigmoid coefficients (c0, c1, c2), lambda in nm
 * (kernels/spectral/uplift.h). Emission is Mitsuba's `d65` emitter:
 * scale * s(lambda) * D65n(lambda), with the coefficients of rgb / scale and
 * scale = 2 max(rgb) (SCENES.md). A base-colour texture is sampled per hit and
 * uplifted there (gj_uplift_lookup), times base_rgb. The metallic-roughness
 * texture (linear; B = metallic, G = roughness) scales metallic and roughness per
 * hit; the emissive texture (sRGB) scales emit_rgb per hit, and that RGB is then
 * uplifted the same way as emit (kernels/materials/material_textures.h). */
#ifndef GJ_MATERIAL_GPU_H
#define GJ_MATERIAL_GPU_H

#define GJ_MAT_DOUBLE_SIDED 1
#define GJ_MAT_ALPHA_MASK   2
#define GJ_MAT_EMISSIVE     4
#define GJ_MAT_TANGENT_SPACE 0x100 /* a normal map or anisotropy: the mesh's tangents are on the device */
#define GJ_MAT_LAYER_TEX    0x200 /* a clearcoat or sheen texture (gj_mat_layers) */
#define GJ_MAT_VERTEX_COLOR 8   /* COLOR_0 (tri_colors) multiplies baseColor, alpha included */
#define GJ_MAT_ALPHA_BLEND  16  /* alphaMode BLEND: stochastic transparency (materials/material_textures.h) */
#define GJ_MAT_UNLIT        32  /* KHR_materials_unlit: emits its base colour, scatters nothing (shade/unlit.h) */

typedef struct gj_gpu_material {
    float base[4];        /* sigmoid c0, c1, c2 of baseColorFactor; [3] = baseColor alpha */
    float emit[4];        /* sigmoid c0, c1, c2 of emissive / scale; [3] = scale (0: none) */
    float base_rgb[4];    /* baseColorFactor (for textured colours) */
    float tex_xf[6];      /* KHR_texture_transform of the base-colour texture (2x3) */
    int base_tex;         /* index into the texture table, -1: none */
    int base_texcoord;    /* UV slot (0 or 1) of tri_uvs: the material's TEXCOORD set (host/device/geometry.c) */
    int flags;            /* GJ_MAT_* */
    float alpha_cutoff;
    float roughness;      /* roughnessFactor clamped to [0, 1], times the texture's G per hit (the
                              factors of an untextured material are in its gj_gpu_bsdf) */
    int mr_tex;           /* metallicRoughnessTexture: texture index, -1: none */
    int mr_texcoord;      /* its TEXCOORD set (0 or 1) */
    float mr_xf[6];       /* its KHR_texture_transform (2x3) */
    int emit_tex;         /* emissiveTexture: texture index, -1: none */
    int emit_texcoord;    /* its TEXCOORD set */
    float emit_xf[6];     /* its KHR_texture_transform */
    float emit_rgb[4];    /* emissiveFactor * KHR_materials_emissive_strength ([3] unused) */
    int irid_tex;         /* KHR_materials_iridescence iridescenceThicknessTexture, -1: none */
    int irid_texcoord;    /* its TEXCOORD set */
    float irid_xf[6];     /* its KHR_texture_transform */
    /* Tangent space (GJ_MAT_TANGENT_SPACE; kernels/shade/tangent_frame.h): */
    int normal_tex;       /* normalTexture, -1: none (materials/normal_map.h) */
    int normal_texcoord;  /* its TEXCOORD set */
    float normal_xf[6];   /* its KHR_texture_transform */
    float normal_scale;   /* normalTexture.scale */
    float aniso_strength; /* KHR_materials_anisotropy anisotropyStrength in [0, 1] (0: isotropic) */
    float aniso_rot[2];   /* cos, sin of anisotropyRotation (counter-clockwise from the tangent) */
    int aniso_tex;        /* anisotropyTexture (RG direction, B strength), -1: none */
    int aniso_texcoord;   /* its TEXCOORD set */
    float aniso_xf[6];    /* its KHR_texture_transform */
    /* KHR_materials_clearcoat / KHR_materials_sheen textures (material_textures.h gj_mat_layers; the
       factors are in the gj_gpu_bsdf); GJ_MAT_LAYER_TEX when any of them is there */
    int cc_tex, cc_texcoord;       /* clearcoatTexture (R x clearcoatFactor), -1: none */
    float cc_xf[6];
    int ccr_tex, ccr_texcoord;     /* clearcoatRoughnessTexture (G x clearcoatRoughnessFactor) */
    float ccr_xf[6];
    int sheen_tex, sheen_texcoord; /* sheenColorTexture (sRGB RGB x sheenColorFactor) */
    float sheen_xf[6];
    int sheenr_tex, sheenr_texcoord; /* sheenRoughnessTexture (A x sheenRoughnessFactor) */
    float sheenr_xf[6];
    float sheen_rgb[3];            /* sheenColorFactor (clamped to [0, 1]) */
    float cc_roughness;            /* clearcoatRoughnessFactor (clamped to [0, 1]) */
    int trans_tex;        /* KHR_materials_transmission transmissionTexture (R, linear), -1: none */
    int trans_texcoord;   /* its UV slot */
    float trans_xf[6];    /* its KHR_texture_transform */
    int spec_tex;         /* KHR_materials_specular specularTexture (A, linear), -1: none */
    int spec_texcoord;
    float spec_xf[6];
    int spec_color_tex;   /* specularColorTexture (RGB, sRGB), -1: none */
    int spec_color_texcoord;
    float spec_color_xf[6];
    float spec_color_rgb[3]; /* specularColorFactor (for the textured colour) */
    /* KHR_materials_clearcoat clearcoatNormalTexture (GJ_MAT_TANGENT_SPACE; shade/tangent_frame.h): the
       coat's own normal map, -1: none (the coat shares the base's shading normal) */
    int ccn_tex, ccn_texcoord;
    float ccn_xf[6];
    float ccn_scale;      /* clearcoatNormalTexture.scale */
    /* KHR_materials_diffuse_transmission textures (material_textures.h gj_mat_diffuse_transmission; the
       factors are in the gj_gpu_bsdf), -1: none */
    int dt_tex, dt_texcoord;       /* diffuseTransmissionTexture (A, linear, x diffuseTransmissionFactor) */
    float dt_xf[6];
    int dtc_tex, dtc_texcoord;     /* diffuseTransmissionColorTexture (RGB, sRGB, x the colour factor) */
    float dtc_xf[6];
    float dt_color_rgb[3];         /* diffuseTransmissionColorFactor (for the textured colour) */
} gj_gpu_material;

/* One texture in the shared RGBA8 texel buffer. */
typedef struct gj_gpu_texture {
    int offset;           /* first texel (uchar4 units) */
    int width, height;
    int flags;            /* bit 0: wrap s clamp, bit 1: wrap t clamp, bit 2: mirror s, bit 3: mirror t, bit 4: nearest */
} gj_gpu_texture;

#endif
