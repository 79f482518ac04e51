/* The scene's buffers on the host, before they go to the device: one gj_host_array per
 * buffer of kernels/render/scene_buffers.h (gj_scene_arrays), and the function of
 * host/device/ that fills each concept's arrays. They run in the order of
 * gj_scene_gpu_upload (scene_device.c): geometry, materials, optics, BSDFs, textures, lights
 * and the environment, spectral tables. Each returns 0, or a GJ_EXIT_* code with a message. */
#ifndef GJ_DEVICE_SCENE_ARRAYS_H
#define GJ_DEVICE_SCENE_ARRAYS_H

#include <stddef.h>

#include "device/scene_device.h"
#include "kernels/lights/light_gpu.h"

typedef struct gj_host_array {
    const void *data;
    size_t bytes;
    void *owned;          /* freed with the arrays (data itself, or NULL for a borrowed table) */
} gj_host_array;

typedef struct gj_scene_arrays {
#define GJ_HOST_ARRAY_FIELD(name, type, what) gj_host_array name;
    GJ_SCENE_BUFFERS(GJ_HOST_ARRAY_FIELD)
#undef GJ_HOST_ARRAY_FIELD
    size_t num_materials;     /* records in mats, optics, bsdfs (the scene's, or 1 default) */
} gj_scene_arrays;

/* Every concept's arrays of the scene, in gj_scene_gpu_upload's order, on the host only (no
 * device: the fuzz targets and tests call it directly); the figures and flags in g.
 * Returns 0 (free the arrays with gj_scene_arrays_free), or a GJ_EXIT_* code with a message
 * (nothing left to free). */
int gj_scene_arrays_build(const gj_scene *scene, const gj_env_options *env, gj_scene_arrays *a, gj_scene_gpu *g,
                          char *err, size_t errlen);

/* Takes ownership of p (malloc'd, bytes long). */
void gj_host_array_own(gj_host_array *a, void *p, size_t bytes);
/* A table that outlives the arrays. */
void gj_host_array_borrow(gj_host_array *a, const void *p, size_t bytes);
void gj_scene_arrays_free(gj_scene_arrays *a);
/* "<scene>: out of host memory while preparing N triangles" (GJ_EXIT_INPUT). */
int gj_scene_arrays_oom(const gj_scene *scene, char *err, size_t errlen);

/* The materials of the scene (its own, or the default material when it has none). */
size_t gj_scene_material_count(const gj_scene *scene);
gj_material gj_scene_material(const gj_scene *scene, size_t m);

/* geometry.c: the BVH and the triangles in its leaf order (nodes, tris, tri_normals,
 * tri_uvs, tri_mat); the scene's extent and BVH figures in g. */
int gj_device_geometry(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, char *err, size_t errlen);
/* materials.c: mats (and GJ_SCENE_HAS_CUTOUTS). */
int gj_device_materials(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, char *err, size_t errlen);
/* optics.c: optics and media (and the GJ_SCENE_HAS_* of sheets, media, polarized emitters). */
int gj_device_optics(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, char *err, size_t errlen);
/* kernel_features.c: the GJ_FEATURE_* groups (kernels/render/kernel_features.h) that the scene's
 * materials, BSDF records, lights and environment use; after every array above is built. */
int gj_device_kernel_features(const gj_scene_arrays *a, const gj_scene_gpu *g);
/* bsdfs.c: bsdfs and metal_nk. */
int gj_device_bsdfs(const gj_scene *scene, gj_scene_arrays *a, char *err, size_t errlen);
/* textures.c: textures and texels. */
int gj_device_textures(const gj_scene *scene, gj_scene_arrays *a, char *err, size_t errlen);

/* The light table while it is built: entries and their power estimates (for the pmf). */
typedef struct gj_light_table {
    gj_gpu_light *lights;
    double *power;
    size_t count;
} gj_light_table;
/* lights.c: emissive triangles (tri_light) and punctual lights into lt; needs geometry and
 * materials. */
int gj_device_lights(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, gj_light_table *lt, char *err,
                     size_t errlen);
/* environment.c: env_tex and env_cdf; a map becomes a light table entry. */
int gj_device_environment(const gj_scene *scene, const gj_env_options *env, gj_scene_arrays *a, gj_scene_gpu *g,
                          gj_light_table *lt, char *err, size_t errlen);
/* lights.c: the pmf of every entry and the light CDF; lights and light_cdf (lt is freed). */
int gj_device_light_cdf(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, gj_light_table *lt, char *err,
                        size_t errlen);
/* spectral_tables.c: uplift, d65 and wl_table (borrowed, process-wide tables). */
int gj_device_spectral_tables(gj_scene_arrays *a, char *err, size_t errlen);

/* Luminance of linear Rec.709 RGB (light power estimates). */
float gj_rgb_luminance(const float rgb[3]);

#endif
