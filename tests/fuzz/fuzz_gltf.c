/* libFuzzer target: the whole scene load path on the host. The input's bytes are a .glb
 * (when they start with the glTF magic) or a .gltf; they go through tinygltf and the
 * project's validation of every extension (gj_scene_load_gltf, gj_scene_validate), then through
 * the building of every device array: BVH, materials, optics, BSDFs, textures, lights, the
 * light pmf and the spectral tables (gj_scene_arrays_build, no OpenCL device). Built with ASan
 * and UBSan (make fuzz); any crash, leak or UB report is a finding. */
#include <stdint.h>
#include <string.h>

#include "device/scene_arrays.h"
#include "fuzz_file.h"
#include "scene/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int glb = size >= 4 && memcmp(data, "glTF", 4) == 0;
    const char *path = gj_fuzz_write(glb ? "input.glb" : "input.gltf", data, size);
    if (!path) return 0;
    gj_scene scene;
    char err[1024];
    if (gj_scene_load_gltf(path, &scene, err, sizeof err) == 0) {
        if (gj_scene_validate(&scene, err, sizeof err) == 0) {
            gj_env_options env;
            memset(&env, 0, sizeof env);
            gj_scene_arrays arrays;
            gj_scene_gpu g;
            if (gj_scene_arrays_build(&scene, &env, &arrays, &g, err, sizeof err) == 0)
                gj_scene_arrays_free(&arrays);
        }
        gj_scene_free(&scene);
    }
    return 0;
}
