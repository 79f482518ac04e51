/* The scene as the renderer sees it: world-space triangles with per-vertex
 * attributes, materials, textures, punctual lights, cameras and the environment.
 * Loaded from glTF 2.0 by gltf_loader.cpp (tinygltf behind this C API); every
 * other part of gjpt is C and uses only this header.
 *
 * Units: metres, radians. Colours are linear Rec.709, as glTF stores them. */
#ifndef GJ_SCENE_H
#define GJ_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "scene/optics.h"

/* Room for a material's "extras" JSON (the polarizer scenes need about 260 bytes). */
#define GJ_EXTRAS_JSON_MAX 1024

enum { GJ_ALPHA_OPAQUE = 0, GJ_ALPHA_MASK = 1, GJ_ALPHA_BLEND = 2 };
enum { GJ_LIGHT_POINT = 0, GJ_LIGHT_SPOT = 1, GJ_LIGHT_DIRECTIONAL = 2 };

/* Texture reference inside a material: index into gj_scene.textures or -1,
 * the TEXCOORD set, and KHR_texture_transform as a 2x3 affine matrix applied to
 * (u, v, 1): uv' = M * (u, v, 1). Identity when the extension is absent. */
typedef struct gj_texref {
    int32_t texture;
    int32_t texcoord;
    float transform[6]; /* row-major 2x3 */
} gj_texref;

typedef struct gj_material {
    char name[64];
    float base_color[4];      /* baseColorFactor (linear RGBA) */
    float metallic, roughness;
    float emissive[3];        /* emissiveFactor * KHR_materials_emissive_strength */
    float specular;           /* KHR_materials_specular specularFactor (1 when absent) */
    float specular_color[3];  /* specularColorFactor (1,1,1 when absent) */
    float ior;                /* KHR_materials_ior (1.5 when absent) */
    float transmission;       /* KHR_materials_transmission factor (0 when absent) */
    float dispersion;         /* KHR_materials_dispersion (0 when absent) */
    float attenuation_color[3];   /* KHR_materials_volume */
    float attenuation_distance;   /* +inf when absent */
    float thickness;              /* KHR_materials_volume thicknessFactor */
    float iridescence;            /* KHR_materials_iridescence factor (0 when absent) */
    float iridescence_ior;
    float iridescence_thickness[2]; /* min, max (nm) */
    int32_t alpha_mode;
    float alpha_cutoff;
    int32_t double_sided;
    gj_texref base_color_tex;         /* sRGB-encoded RGBA */
    gj_texref metallic_roughness_tex; /* G = roughness, B = metallic */
    gj_texref emissive_tex;           /* sRGB-encoded RGB */
    gj_texref normal_tex;
    gj_texref iridescence_thickness_tex;
    char extras_json[GJ_EXTRAS_JSON_MAX]; /* the material's glTF "extras" as compact JSON, "" if none
                                             (cut at a UTF-8 boundary, with a warning, if longer) */
    /* Added by the scene loader (after the fields above): */
    float normal_scale;                   /* normalTexture.scale (1 when absent) */
    float occlusion_strength;             /* occlusionTexture.strength (1 when absent) */
    gj_texref occlusion_tex;              /* R = occlusion */
    gj_texref transmission_tex;           /* KHR_materials_transmission, R = factor */
    gj_texref specular_tex;               /* KHR_materials_specular, A = factor */
    gj_texref specular_color_tex;         /* KHR_materials_specular, RGB (sRGB-encoded) */
    gj_texref thickness_tex;              /* KHR_materials_volume, G = thickness */
    gj_texref iridescence_tex;            /* KHR_materials_iridescence, R = factor */
    float anisotropy_strength;            /* KHR_materials_anisotropy anisotropyStrength (0 when absent) */
    float anisotropy_rotation;            /* anisotropyRotation (radians, counter-clockwise from the tangent) */
    gj_texref anisotropy_tex;             /* anisotropyTexture: RG direction in [-1, 1], B strength (linear) */
    float clearcoat;                      /* KHR_materials_clearcoat clearcoatFactor (0 when absent) */
    float clearcoat_roughness;            /* clearcoatRoughnessFactor (0 when absent) */
    float clearcoat_normal_scale;         /* clearcoatNormalTexture.scale (1) */
    gj_texref clearcoat_tex;              /* R = factor */
    gj_texref clearcoat_roughness_tex;    /* G = roughness */
    gj_texref clearcoat_normal_tex;       /* tangent-space normal of the coat (recorded, not applied yet) */
    float sheen_color[3];                 /* KHR_materials_sheen sheenColorFactor (0,0,0 when absent) */
    float sheen_roughness;                /* sheenRoughnessFactor (0 when absent) */
    gj_texref sheen_color_tex;            /* RGB (sRGB-encoded) */
    gj_texref sheen_roughness_tex;        /* A = roughness */
    /* Polarization optics (host/scene/optics.h, docs/extensions/): GJPT_materials_optical_element,
     * GJPT_materials_medium (or KHR_materials_volume/ior/dispersion mapped onto a medium),
     * GJPT_materials_conductor, GJPT_emitter_polarization, and the bench scenes' polarizer /
     * retarder extras. Vectors in world space: a material with local-space axes used by nodes
     * with different transforms is copied once per distinct world result (appended after the
     * file's materials, named "<name>@node<N>"). */
    gj_material_optics optics;
} gj_material;

/* 8-bit RGBA texture, rows top to bottom as stored in the image file. */
typedef struct gj_texture {
    char name[128];
    int32_t width, height;
    uint8_t *rgba;            /* width*height*4 bytes */
    int32_t wrap_s, wrap_t;   /* glTF sampler enums (10497 repeat, 33071 clamp, 33648 mirror) */
    int32_t nearest;          /* magFilter NEAREST */
} gj_texture;

typedef struct gj_light {
    int32_t type;
    float color[3];           /* linear RGB */
    float intensity;          /* candela (point/spot) or lux (directional), per spec */
    float range;              /* 0 = infinite */
    float position[3];        /* world */
    float direction[3];       /* world, unit, the direction the light points (-Z of its node) */
    float inner_cone, outer_cone;
} gj_light;

typedef struct gj_camera {
    char name[64];
    float to_world[16];       /* column-major 4x4 (glTF order): camera looks down local -Z, +Y up */
    float yfov;               /* radians */
    float aspect;             /* 0 when the file gives none */
    float znear, zfar;        /* zfar 0 = infinite (glTF: zfar absent) */
} gj_camera;

/* Triangles are in world space, 3 vertex indices each into the vertex arrays. */
typedef struct gj_scene {
    char path[1024];
    size_t num_vertices;
    float *positions;         /* 3 per vertex */
    float *normals;           /* 3 per vertex, unit (generated where the file has none) */
    float *texcoords0;        /* 2 per vertex (zeros where missing) */
    float *texcoords1;        /* 2 per vertex (copy of set 0 where missing) */
    float *tangents;          /* 4 per vertex: unit xyz, w = bitangent sign (+-1) (glTF TANGENT, else
                                 generated by gj_scene_tangents for the vertices of tangent-space
                                 materials); w = 0 where neither; NULL when no material needs them */
    size_t num_triangles;
    uint32_t *indices;        /* 3 per triangle */
    int32_t *tri_material;    /* per triangle, index into materials; primitives without a material
                                 use gj_material_default(), appended once after the file's materials
                                 (only when some primitive needs it) */
    size_t num_materials;
    gj_material *materials;
    size_t num_textures;
    gj_texture *textures;
    size_t num_lights;
    gj_light *lights;
    size_t num_cameras;
    gj_camera *cameras;
    float bounds_min[3], bounds_max[3];
    int32_t has_emissive_triangles;
    /* Warnings collected while loading (unsupported optional extensions, ...),
     * newline-separated; NULL when none. */
    char *warnings;
    /* FNV-1a 64 chain (core/hash.h, gj_hash_file_part) over the scene file, then every buffer
     * and image file the loader read, in the order read (data: uris are in the file's bytes). */
    uint64_t file_hash;
    /* KHR_materials_variants: the file's variant names (num_variants, in the file's order; NULL when
     * none) and the index of the one applied to the primitives (-1: none, their own materials). */
    size_t num_variants;
    char **variant_names;
    int32_t variant;
    /* Per material (num_materials entries; NULL when there are none): what the loader honoured,
     * ignored or approximated of it, one "<what>: honoured|ignored|approximated[: how]" line each,
     * newline-separated (render --material-report). */
    char **material_notes;
} gj_scene;

/* Options of gj_scene_load_gltf_opts. */
typedef struct gj_scene_load_options {
    int allow_outside_paths; /* buffer and image uris may resolve outside the scene's folder */
    const char *variant;     /* KHR_materials_variants variant to apply by name; NULL: none */
} gj_scene_load_options;

/* gj_scene_load_gltf_opts's return when options->variant is not one of the file's variants (the
 * message lists them); other failures return -1. */
#define GJ_SCENE_UNKNOWN_VARIANT (-2)

/* The largest world coordinate accepted, with margin below where squared distances overflow
 * float (about 1.8e19): geometry at 1e30 was silently never hit. */
#define GJ_SCENE_MAX_COORD 1e15f

/* Loads a .gltf or .glb. Returns 0, or non-zero with a message naming the file and
 * the problem (missing file, malformed JSON, missing/short buffer, index out of
 * range, NaN/Inf vertex data, missing texture, unsupported required extension). */
int gj_scene_load_gltf(const char *path, gj_scene *scene, char *err, size_t errlen);
/* The same; allow_outside_paths = 1 lets buffer and image uris resolve outside the scene's
 * folder (gj_scene_load_gltf refuses them, naming the uri). */
int gj_scene_load_gltf_ex(const char *path, gj_scene *scene, int allow_outside_paths, char *err, size_t errlen);
/* The same with options; returns 0, GJ_SCENE_UNKNOWN_VARIANT or -1 (a message in err). */
int gj_scene_load_gltf_opts(const char *path, gj_scene *scene, const gj_scene_load_options *options, char *err,
                            size_t errlen);
void gj_scene_free(gj_scene *scene);

/* A default camera framing the scene bounds (looking down -Z). */
gj_camera gj_scene_default_camera(const gj_scene *scene, float aspect);

/* Default material (index 0 is NOT reserved; this is what a primitive without
 * a material gets): white-ish grey diffuse, glTF defaults. */
gj_material gj_material_default(void);

/* Identity texture reference (texture -1, set 0, identity transform). */
gj_texref gj_texref_none(void);

/* Helpers used by the loader (C, no tinygltf): */
/* Appends one line to scene->warnings. Returns 0, or -1 when out of memory. */
int gj_scene_add_warning(gj_scene *scene, const char *line);
/* Recomputes bounds_min/max from the positions (all zero when there are none). */
void gj_scene_compute_bounds(gj_scene *scene);
/* Sets has_emissive_triangles from tri_material and the materials' emissive. */
void gj_scene_update_emissive(gj_scene *scene);
/* Checks that indices, tri_material and every float array are in range and
 * finite. Returns 0, or -1 with a message (prefixed with scene->path). */
int gj_scene_validate(const gj_scene *scene, char *err, size_t errlen);

#endif
