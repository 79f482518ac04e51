/* Textures on the device: the texture table (kernels/materials/material_gpu.h gj_gpu_texture:
 * offset, size, wrap and filter flags) and every texture's RGBA8 texels in one buffer. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "device/scene_arrays.h"
#include "kernels/materials/material_gpu.h"

/* glTF sampler enums */
#define GLTF_CLAMP_TO_EDGE 33071
#define GLTF_MIRRORED_REPEAT 33648

int gj_device_textures(const gj_scene *scene, gj_scene_arrays *a, char *err, size_t errlen)
{
    size_t ntex = scene->num_textures, ntexels = 0;
    for (size_t t = 0; t < ntex; t++) ntexels += (size_t)scene->textures[t].width * scene->textures[t].height;
    gj_gpu_texture *texs = calloc(ntex ? ntex : 1, sizeof(gj_gpu_texture));
    uint8_t *texels = calloc(ntexels ? ntexels : 1, 4);
    gj_host_array_own(&a->textures, texs, (ntex ? ntex : 1) * sizeof(gj_gpu_texture));
    gj_host_array_own(&a->texels, texels, (ntexels ? ntexels : 1) * 4);
    if (!texs || !texels) return gj_scene_arrays_oom(scene, err, errlen);
    size_t off = 0;
    for (size_t t = 0; t < ntex; t++) {
        const gj_texture *s = &scene->textures[t];
        size_t n = (size_t)s->width * s->height;
        texs[t].offset = (int)off;
        texs[t].width = s->width;
        texs[t].height = s->height;
        texs[t].flags = (s->wrap_s == GLTF_CLAMP_TO_EDGE ? 1 : 0) | (s->wrap_t == GLTF_CLAMP_TO_EDGE ? 2 : 0) |
                        (s->wrap_s == GLTF_MIRRORED_REPEAT ? 4 : 0) | (s->wrap_t == GLTF_MIRRORED_REPEAT ? 8 : 0) |
                        (s->nearest ? 16 : 0);
        memcpy(texels + off * 4, s->rgba, n * 4);
        off += n;
    }
    return 0;
}
