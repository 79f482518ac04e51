/* The scene's upload: each concept's arrays (host/device/scene_arrays.h), then one device
 * buffer per entry of kernels/render/scene_buffers.h (see scene_device.h). */
#include "device/scene_device.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"
#include "device/memory.h"
#include "device/scene_arrays.h"

void gj_host_array_own(gj_host_array *a, void *p, size_t bytes)
{
    free(a->owned);
    a->data = p;
    a->owned = p;
    a->bytes = bytes;
}

void gj_host_array_borrow(gj_host_array *a, const void *p, size_t bytes)
{
    free(a->owned);
    a->data = p;
    a->owned = NULL;
    a->bytes = bytes;
}

void gj_scene_arrays_free(gj_scene_arrays *a)
{
#define GJ_HOST_ARRAY_FREE(name, type, what) free(a->name.owned);
    GJ_SCENE_BUFFERS(GJ_HOST_ARRAY_FREE)
#undef GJ_HOST_ARRAY_FREE
    memset(a, 0, sizeof *a);
}

int gj_scene_arrays_oom(const gj_scene *scene, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: out of host memory while preparing %zu triangles", scene->path, scene->num_triangles);
    return GJ_EXIT_INPUT;
}

size_t gj_scene_material_count(const gj_scene *scene)
{
    return scene->num_materials ? scene->num_materials : 1;
}

gj_material gj_scene_material(const gj_scene *scene, size_t m)
{
    return scene->num_materials ? scene->materials[m] : gj_material_default();
}

float gj_rgb_luminance(const float rgb[3])
{
    return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}

/* One device buffer per array, after checking that they fit. */
static int upload_arrays(gj_cl *cl, const gj_scene *scene, const gj_scene_arrays *a, gj_scene_gpu *g, char *err,
                         size_t errlen)
{
    size_t total = 0, largest = 0;
#define GJ_HOST_ARRAY_SIZE(name, type, what)                                                         \
    total += a->name.bytes;                                                                          \
    if (a->name.bytes > largest) largest = a->name.bytes;
    GJ_SCENE_BUFFERS(GJ_HOST_ARRAY_SIZE)
#undef GJ_HOST_ARRAY_SIZE
    int rc = gj_device_memory_check(cl, scene->path, total, largest, err, errlen);
    if (rc) return rc;
    cl_int st = CL_SUCCESS;
    const char *failed = NULL;
    size_t failed_bytes = 0;
#define GJ_HOST_ARRAY_UPLOAD(name, type, what)                                                       \
    if (st == CL_SUCCESS) {                                                                          \
        g->buf.name = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, a->name.bytes, \
                                     (void *)a->name.data, &st);                                     \
        if (st != CL_SUCCESS) { failed = what; failed_bytes = a->name.bytes; g->buf.name = NULL; }  \
    }
    GJ_SCENE_BUFFERS(GJ_HOST_ARRAY_UPLOAD)
#undef GJ_HOST_ARRAY_UPLOAD
    if (st != CL_SUCCESS) {
        snprintf(err, errlen, "%s: cannot create the %s buffer (%.1f MiB): %s", scene->path, failed,
                 failed_bytes / 1048576.0, gj_cl_error_name(st));
        return (st == CL_MEM_OBJECT_ALLOCATION_FAILURE || st == CL_OUT_OF_RESOURCES || st == CL_OUT_OF_HOST_MEMORY)
                   ? GJ_EXIT_DEVICE_MEMORY : GJ_EXIT_OPENCL;
    }
    g->device_bytes = total;
    return 0;
}

int gj_scene_arrays_build(const gj_scene *scene, const gj_env_options *env, gj_scene_arrays *a, gj_scene_gpu *g,
                          char *err, size_t errlen)
{
    memset(g, 0, sizeof(*g));
    memset(a, 0, sizeof *a);
    g->env_light = -1;
    if (scene->num_triangles == 0) {
        snprintf(err, errlen, "%s: the scene has no triangles", scene->path);
        return GJ_EXIT_INPUT;
    }
    gj_light_table lt;
    memset(&lt, 0, sizeof lt);
    int rc = gj_device_geometry(scene, a, g, err, errlen);
    if (!rc) rc = gj_device_materials(scene, a, g, err, errlen);
    if (!rc) rc = gj_device_optics(scene, a, g, err, errlen);
    if (!rc) rc = gj_device_bsdfs(scene, a, err, errlen);
    if (!rc) rc = gj_device_textures(scene, a, err, errlen);
    if (!rc) rc = gj_device_lights(scene, a, g, &lt, err, errlen);
    if (!rc) rc = gj_device_environment(scene, env, a, g, &lt, err, errlen);
    if (!rc) rc = gj_device_light_cdf(scene, a, g, &lt, err, errlen);
    if (!rc) rc = gj_device_spectral_tables(a, err, errlen);
    if (!rc) g->kernel_features = gj_device_kernel_features(a, g);
    free(lt.lights);
    free(lt.power);
    if (rc) gj_scene_arrays_free(a);
    return rc;
}

int gj_scene_gpu_upload(gj_cl *cl, const gj_scene *scene, const gj_env_options *env,
                        gj_scene_gpu *g, char *err, size_t errlen)
{
    gj_scene_arrays a;
    int rc = gj_scene_arrays_build(scene, env, &a, g, err, errlen);
    if (rc) return rc;
    rc = upload_arrays(cl, scene, &a, g, err, errlen);
    gj_scene_arrays_free(&a);
    if (rc) gj_scene_gpu_release(g);
    return rc;
}

void gj_scene_gpu_release(gj_scene_gpu *g)
{
#define GJ_DEVICE_BUFFER_RELEASE(name, type, what)                                                   \
    if (g->buf.name) {                                                                               \
        clReleaseMemObject(g->buf.name);                                                             \
        g->buf.name = NULL;                                                                          \
    }
    GJ_SCENE_BUFFERS(GJ_DEVICE_BUFFER_RELEASE)
#undef GJ_DEVICE_BUFFER_RELEASE
}
