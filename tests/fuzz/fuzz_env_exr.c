/* libFuzzer target: an environment map EXR. The input is the map's file; it is read
 * (gj_exr_read through OpenEXRCore, every channel layout and pixel type it allows) and built
 * into the environment's device arrays and importance-sampling CDF for a fixed scene
 * (gj_scene_arrays_build with GJ_ENV_MAP). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "device/scene_arrays.h"
#include "fuzz_file.h"
#include "scene/scene.h"

static gj_scene g_scene;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    char err[1024];
    if (gj_scene_load_gltf(GJPT_SOURCE_DIR "/tests/data/render/cornell.gltf", &g_scene, err, sizeof err)) {
        fprintf(stderr, "fuzz_env_exr: %s\n", err);
        exit(1);
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = gj_fuzz_write("env.exr", data, size);
    if (!path) return 0;
    gj_env_options env;
    memset(&env, 0, sizeof env);
    env.type = GJ_ENV_MAP;
    env.path = path;
    gj_scene_arrays arrays;
    gj_scene_gpu g;
    char err[1024];
    if (gj_scene_arrays_build(&g_scene, &env, &arrays, &g, err, sizeof err) == 0) gj_scene_arrays_free(&arrays);
    return 0;
}
