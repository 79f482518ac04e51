/* Geometry on the device: the BVH (built here, host/geometry/bvh.h), its traversal copy
 * (nodes), the triangles in its leaf order (tris) and every per-triangle attribute in the
 * same order (tri_normals, tri_uvs with the two TEXCOORD sets of the triangle's material,
 * tri_tangents, tri_mat, tri_colors); the scene's extent (camera framing, ray
 * offsets, light power estimates). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/exit_codes.h"
#include "device/scene_arrays.h"
#include "geometry/bvh.h"

static void scene_extent(const gj_scene *scene, gj_scene_gpu *g)
{
    float radius = 0.0f;
    for (int k = 0; k < 3; k++) {
        g->center[k] = 0.5f * (scene->bounds_min[k] + scene->bounds_max[k]);
        float h = 0.5f * (scene->bounds_max[k] - scene->bounds_min[k]);
        radius += h * h;
    }
    g->radius = sqrtf(radius);
    if (!(g->radius > 0.0f)) g->radius = 1.0f;
}

int gj_device_geometry(const gj_scene *scene, gj_scene_arrays *a, gj_scene_gpu *g, char *err, size_t errlen)
{
    size_t nt = scene->num_triangles, nm = gj_scene_material_count(scene);
    a->num_materials = nm;
    gj_bvh bvh;
    memset(&bvh, 0, sizeof(bvh));
    float *verts = malloc(nt * 9 * sizeof(float));
    if (!verts) return gj_scene_arrays_oom(scene, err, errlen);
    for (size_t t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++)
            memcpy(verts + t * 9 + k * 3, scene->positions + 3 * (size_t)scene->indices[3 * t + k], 3 * sizeof(float));
    if (gj_bvh_build(verts, nt, NULL, &bvh, err, errlen)) {
        free(verts);
        return GJ_EXIT_INPUT;
    }
    g->bvh_ms = bvh.build_ms;
    g->bvh_extent = gj_bvh_root_extent(&bvh);
    g->bvh_depth = bvh.max_depth;
    g->num_nodes = bvh.num_nodes;
    g->num_tris = nt;

    g->bvh_float4s = gj_bvh_traversal_float4s(&bvh);
    size_t trav_bytes = g->bvh_float4s * 4 * sizeof(float);
    size_t packed_bytes = nt * 4 * GJ_BVH_TRI_FLOAT4S * sizeof(float);
    float *trav = malloc(trav_bytes), *packed = malloc(packed_bytes);
    float *nrm = malloc(nt * 12 * sizeof(float)), *uvs = malloc(nt * 12 * sizeof(float));
    int32_t *tmat = malloc(nt * sizeof(int32_t));
    /* Tangents only where a material needs them (scene->tangents, host/scene/tangents.c);
     * else one zero element, so plain scenes carry none. */
    size_t tan_bytes = scene->tangents ? nt * 12 * sizeof(float) : 4 * sizeof(float);
    float *tan = calloc(1, tan_bytes);
    gj_host_array_own(&a->tri_tangents, tan, tan_bytes);
    /* COLOR_0 per triangle corner when the scene has vertex colours, else one white element */
    size_t ncol = scene->colors ? nt * 3 : 1;
    float *cols = malloc((ncol ? ncol : 1) * 4 * sizeof(float));
    gj_host_array_own(&a->nodes, trav, trav_bytes);
    gj_host_array_own(&a->tris, packed, packed_bytes);
    gj_host_array_own(&a->tri_normals, nrm, nt * 12 * sizeof(float));
    gj_host_array_own(&a->tri_uvs, uvs, nt * 12 * sizeof(float));
    gj_host_array_own(&a->tri_mat, tmat, nt * sizeof(int32_t));
    gj_host_array_own(&a->tri_colors, cols, (ncol ? ncol : 1) * 4 * sizeof(float));
    if (!trav || !packed || !nrm || !uvs || !tmat || !tan || !cols) {
        free(verts);
        gj_bvh_free(&bvh);
        return gj_scene_arrays_oom(scene, err, errlen);
    }
    gj_bvh_pack_traversal(&bvh, verts, trav);
    gj_bvh_pack_triangles(&bvh, verts, packed);
    g->bvh_bytes_per_tri = (double)(trav_bytes + packed_bytes) / (double)nt;

    if (!scene->colors) cols[0] = cols[1] = cols[2] = cols[3] = 1.0f;
    /* the two UV slots of each triangle carry the TEXCOORD sets its material uses (gj_material_uv_sets) */
    const float *slot_uvs[2] = {scene->texcoords0, scene->texcoords1};
    int32_t slot_mat = -2;
    for (size_t i = 0; i < nt; i++) {
        uint32_t t = bvh.prim_order[i];
        int32_t mi = scene->tri_material[t];
        if (mi < 0 || (size_t)mi >= nm) mi = 0;
        tmat[i] = mi;
        if (mi != slot_mat && scene->num_texcoord_sets > 2 && (size_t)mi < scene->num_materials) {
            int sets[2];
            gj_material_uv_sets(&scene->materials[mi], sets);
            slot_uvs[0] = gj_scene_texcoords(scene, sets[0]);
            slot_uvs[1] = gj_scene_texcoords(scene, sets[1]);
            slot_mat = mi;
        }
        for (int k = 0; k < 3; k++) {
            uint32_t vi = scene->indices[3 * t + k];
            memcpy(nrm + i * 12 + k * 4, scene->normals + 3 * (size_t)vi, 3 * sizeof(float));
            nrm[i * 12 + k * 4 + 3] = 0.0f;
            memcpy(uvs + i * 12 + k * 2, slot_uvs[0] + 2 * (size_t)vi, 2 * sizeof(float));
            memcpy(uvs + i * 12 + 6 + k * 2, slot_uvs[1] + 2 * (size_t)vi, 2 * sizeof(float));
            if (scene->colors) memcpy(cols + (i * 3 + k) * 4, scene->colors + 4 * (size_t)vi, 4 * sizeof(float));
            if (scene->tangents) memcpy(tan + i * 12 + k * 4, scene->tangents + 4 * (size_t)vi, 4 * sizeof(float));
        }
    }
    free(verts);
    gj_bvh_free(&bvh);
    scene_extent(scene, g);
    return 0;
}
