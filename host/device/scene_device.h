/* The scene on the device: gj_scene + BVH + spectral tables flattened into
 * OpenCL buffers in the BVH's leaf order (every per-triangle array permuted by
 * prim_order), the light table for next-event estimation and the environment.
 *
 * Errors return a GJ_EXIT_* code (host/render/render.h) with a message: bad input (2),
 * OpenCL failure (3), scene too large for the device (4). */
#ifndef GJ_SCENE_GPU_H
#define GJ_SCENE_GPU_H

#include <stddef.h>

#include "cl/runtime.h"
#include "scene/scene.h"
#include "kernels/render/frame.h"

typedef struct gj_env_options {
    int type;            /* GJ_ENV_NONE: none given (white if the scene has no light) */
    float color[3];      /* GJ_ENV_UNIFORM: linear RGB radiance */
    const char *path;    /* GJ_ENV_MAP: equirectangular EXR */
} gj_env_options;

typedef struct gj_scene_gpu {
    cl_mem nodes, tris, tri_normals, tri_uvs, tri_mat, tri_light;
    cl_mem mats, textures, texels, uplift, lights, light_cdf, env_tex, env_cdf, d65, wl_table;
    cl_mem optics, media;      /* gj_gpu_optics per material, gj_medium_desc table (kernels/render/optics_gpu.h) */
    cl_mem bsdfs, metal_nk;    /* gj_gpu_bsdf per material (host/device/bsdfs.h), the metal n,k tables */
    size_t num_tris, num_nodes, num_lights, num_emissive_tris, num_punctual;
    size_t device_bytes;       /* all buffers above */
    double bvh_ms, bvh_bytes_per_tri;
    int bvh_depth;
    int env_light;             /* index of the environment in the light table, -1: none */
    int env_type, env_width, env_height;
    float env_coef[4];
    int default_env;           /* the scene had no light: uniform white was added */
    float center[3], radius;
    int optics_flags;          /* GJ_SCENE_HAS_* (kernels/render/optics_gpu.h) */
    size_t num_media;
} gj_scene_gpu;

int gj_scene_gpu_upload(gj_cl *cl, const gj_scene *scene, const gj_env_options *env,
                        gj_scene_gpu *g, char *err, size_t errlen);
void gj_scene_gpu_release(gj_scene_gpu *g);

/* Checks that buffers of `total` bytes, the largest `largest`, fit the device;
 * returns 0, or 4 (GJ_EXIT_DEVICE_MEMORY) with a message naming `what`. */
int gj_device_memory_check(const gj_cl *cl, const char *what, size_t total, size_t largest,
                           char *err, size_t errlen);

#endif
