/* The C side of the scene: freeing, defaults (material, camera) and the checks
 * every loaded scene passes. The glTF reader itself is gltf_loader.cpp (gltf_internal.hpp). */
#include "scene/scene.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Every texture reference of material *m, as an initializer of an array of pointers
 * (gj_material_default sets them, gj_scene_validate checks them). */
#define GJ_MATERIAL_TEXREFS(m)                                                                \
    {&(m)->base_color_tex, &(m)->metallic_roughness_tex, &(m)->emissive_tex, &(m)->normal_tex,  \
     &(m)->iridescence_thickness_tex, &(m)->occlusion_tex, &(m)->transmission_tex,            \
     &(m)->specular_tex, &(m)->specular_color_tex, &(m)->thickness_tex, &(m)->iridescence_tex,        \
     &(m)->anisotropy_tex, &(m)->clearcoat_tex, &(m)->clearcoat_roughness_tex,                        \
     &(m)->clearcoat_normal_tex, &(m)->sheen_color_tex, &(m)->sheen_roughness_tex}

void gj_scene_free(gj_scene *scene)
{
    if (!scene) return;
    free(scene->positions);
    free(scene->normals);
    free(scene->texcoords0);
    free(scene->texcoords1);
    free(scene->tangents);
    free(scene->indices);
    free(scene->tri_material);
    free(scene->materials);
    if (scene->textures) {
        for (size_t i = 0; i < scene->num_textures; ++i) free(scene->textures[i].rgba);
    }
    free(scene->textures);
    free(scene->lights);
    free(scene->cameras);
    free(scene->warnings);
    for (size_t i = 0; scene->variant_names && i < scene->num_variants; ++i) free(scene->variant_names[i]);
    free(scene->variant_names);
    for (size_t i = 0; scene->material_notes && i < scene->num_materials; ++i) free(scene->material_notes[i]);
    free(scene->material_notes);
    memset(scene, 0, sizeof *scene);
    scene->variant = -1;
}

gj_texref gj_texref_none(void)
{
    gj_texref t;
    t.texture = -1;
    t.texcoord = 0;
    /* uv' = [1 0 0; 0 1 0] (u, v, 1) */
    t.transform[0] = 1.0f; t.transform[1] = 0.0f; t.transform[2] = 0.0f;
    t.transform[3] = 0.0f; t.transform[4] = 1.0f; t.transform[5] = 0.0f;
    return t;
}

/* glTF 2.0 defaults (spec section 5.19 and the extensions' defaults). */
gj_material gj_material_default(void)
{
    gj_material m;
    memset(&m, 0, sizeof m);
    snprintf(m.name, sizeof m.name, "%s", "default");
    /* The spec's default base colour is white; a primitive without material is
     * drawn as a light grey diffuse so that it does not reflect everything. */
    m.base_color[0] = m.base_color[1] = m.base_color[2] = 0.8f;
    m.base_color[3] = 1.0f;
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.specular = 1.0f;
    m.specular_color[0] = m.specular_color[1] = m.specular_color[2] = 1.0f;
    m.ior = 1.5f;
    m.transmission = 0.0f;
    m.dispersion = 0.0f;
    m.attenuation_color[0] = m.attenuation_color[1] = m.attenuation_color[2] = 1.0f;
    m.attenuation_distance = INFINITY;
    m.thickness = 0.0f;
    m.iridescence = 0.0f;
    m.iridescence_ior = 1.3f;
    m.iridescence_thickness[0] = 100.0f;
    m.iridescence_thickness[1] = 400.0f;
    m.alpha_mode = GJ_ALPHA_OPAQUE;
    m.alpha_cutoff = 0.5f;
    m.double_sided = 0;
    gj_texref *const refs[] = GJ_MATERIAL_TEXREFS(&m);
    for (size_t r = 0; r < sizeof refs / sizeof refs[0]; ++r) *refs[r] = gj_texref_none();
    m.extras_json[0] = '\0';
    m.normal_scale = 1.0f;
    m.occlusion_strength = 1.0f;
    m.anisotropy_strength = 0.0f;
    m.anisotropy_rotation = 0.0f;
    m.clearcoat_normal_scale = 1.0f;
    m.optics = gj_material_optics_none();
    return m;
}

/* Frames the bounding sphere of the scene: the camera sits on +Z of the centre
 * at the distance where the sphere fits the vertical (and horizontal) field. */
gj_camera gj_scene_default_camera(const gj_scene *scene, float aspect)
{
    gj_camera c;
    memset(&c, 0, sizeof c);
    snprintf(c.name, sizeof c.name, "%s", "default");
    c.yfov = 0.6860478f; /* 39.3077 degrees, the Cornell box camera's */
    c.aspect = aspect > 0.0f ? aspect : 1.0f;
    float centre[3] = {0.0f, 0.0f, 0.0f};
    float radius = 1.0f;
    if (scene && scene->num_vertices > 0) {
        float r2 = 0.0f;
        for (int k = 0; k < 3; ++k) {
            centre[k] = 0.5f * (scene->bounds_min[k] + scene->bounds_max[k]);
            float h = 0.5f * (scene->bounds_max[k] - scene->bounds_min[k]);
            r2 += h * h;
        }
        radius = sqrtf(r2);
        if (!(radius > 0.0f)) radius = 1.0f;
    }
    float half = 0.5f * c.yfov;
    float half_x = atanf(tanf(half) * c.aspect);
    float narrow = half < half_x ? half : half_x;
    float dist = radius / sinf(narrow);
    for (int k = 0; k < 16; ++k) c.to_world[k] = (k % 5 == 0) ? 1.0f : 0.0f;
    c.to_world[12] = centre[0];
    c.to_world[13] = centre[1];
    c.to_world[14] = centre[2] + dist;
    c.znear = dist - radius > 0.0f ? 0.01f * (dist - radius) : 1e-3f;
    c.zfar = 0.0f;
    return c;
}

int gj_scene_add_warning(gj_scene *scene, const char *line)
{
    size_t old = scene->warnings ? strlen(scene->warnings) : 0;
    size_t add = strlen(line);
    char *w = realloc(scene->warnings, old + add + 2);
    if (!w) return -1;
    if (old > 0) w[old++] = '\n';
    memcpy(w + old, line, add + 1);
    scene->warnings = w;
    return 0;
}

void gj_scene_compute_bounds(gj_scene *scene)
{
    if (scene->num_vertices == 0) {
        for (int k = 0; k < 3; ++k) scene->bounds_min[k] = scene->bounds_max[k] = 0.0f;
        return;
    }
    for (int k = 0; k < 3; ++k) scene->bounds_min[k] = scene->bounds_max[k] = scene->positions[k];
    for (size_t i = 1; i < scene->num_vertices; ++i) {
        for (int k = 0; k < 3; ++k) {
            float p = scene->positions[3 * i + k];
            if (p < scene->bounds_min[k]) scene->bounds_min[k] = p;
            if (p > scene->bounds_max[k]) scene->bounds_max[k] = p;
        }
    }
}

void gj_scene_update_emissive(gj_scene *scene)
{
    scene->has_emissive_triangles = 0;
    for (size_t t = 0; t < scene->num_triangles; ++t) {
        int32_t m = scene->tri_material[t];
        if (m < 0 || (size_t)m >= scene->num_materials) continue;
        const float *e = scene->materials[m].emissive;
        if (e[0] > 0.0f || e[1] > 0.0f || e[2] > 0.0f) {
            scene->has_emissive_triangles = 1;
            return;
        }
    }
}

static int fail(const gj_scene *scene, char *err, size_t errlen, const char *fmt, ...)
{
    if (err && errlen > 0) {
        char msg[512];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
        snprintf(err, errlen, "%s: %s", scene->path, msg);
    }
    return -1;
}

static int check_finite(const gj_scene *scene, const float *a, size_t n, const char *what,
                        char *err, size_t errlen)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(a[i])) {
            return fail(scene, err, errlen, "%s value %zu is %s", what, i,
                        isnan(a[i]) ? "NaN" : "infinite");
        }
    }
    return 0;
}

int gj_scene_validate(const gj_scene *scene, char *err, size_t errlen)
{
    if (scene->num_vertices > 0 &&
        (!scene->positions || !scene->normals || !scene->texcoords0 || !scene->texcoords1)) {
        return fail(scene, err, errlen, "vertex arrays missing");
    }
    if (scene->num_triangles > 0 && (!scene->indices || !scene->tri_material)) {
        return fail(scene, err, errlen, "triangle arrays missing");
    }
    if (check_finite(scene, scene->positions, 3 * scene->num_vertices, "world position", err, errlen) ||
        check_finite(scene, scene->normals, 3 * scene->num_vertices, "world normal", err, errlen) ||
        check_finite(scene, scene->texcoords0, 2 * scene->num_vertices, "TEXCOORD_0", err, errlen) ||
        check_finite(scene, scene->texcoords1, 2 * scene->num_vertices, "TEXCOORD_1", err, errlen) ||
        (scene->tangents && check_finite(scene, scene->tangents, 4 * scene->num_vertices, "TANGENT", err, errlen))) {
        return -1;
    }
    for (size_t i = 0; i < 3 * scene->num_vertices; ++i)
        if (fabsf(scene->positions[i]) > GJ_SCENE_MAX_COORD)
            return fail(scene, err, errlen,
                        "world position of vertex %zu is %g, beyond +-%g, the range of the tracer's float ray "
                        "arithmetic (such geometry would silently disappear)", i / 3, (double)scene->positions[i],
                        (double)GJ_SCENE_MAX_COORD);
    for (size_t t = 0; t < scene->num_triangles; ++t) {
        for (int k = 0; k < 3; ++k) {
            if (scene->indices[3 * t + k] >= scene->num_vertices) {
                return fail(scene, err, errlen, "triangle %zu: vertex index %u out of range (%zu vertices)",
                            t, scene->indices[3 * t + k], scene->num_vertices);
            }
        }
        int32_t m = scene->tri_material[t];
        if (m < 0 || (size_t)m >= scene->num_materials) {
            return fail(scene, err, errlen, "triangle %zu: material %d out of range (%zu materials)",
                        t, m, scene->num_materials);
        }
    }
    for (size_t m = 0; m < scene->num_materials; ++m) {
        const gj_material *mat = &scene->materials[m];
        const gj_texref *const refs[] = GJ_MATERIAL_TEXREFS(mat);
        char oerr[256];
        if (gj_material_optics_check(&mat->optics, oerr, sizeof oerr) != 0)
            return fail(scene, err, errlen, "material %zu ('%s'): %s", m, mat->name, oerr);
        for (size_t r = 0; r < sizeof refs / sizeof refs[0]; ++r) {
            int32_t tex = refs[r]->texture;
            if (tex < -1 || (tex >= 0 && (size_t)tex >= scene->num_textures)) {
                return fail(scene, err, errlen, "material %zu ('%s'): texture %d out of range (%zu textures)",
                            m, mat->name, tex, scene->num_textures);
            }
        }
    }
    return 0;
}
