/* Vertex tangents for tangent-space materials (normal maps, KHR_materials_anisotropy):
 * kept from the glTF TANGENT attribute where the file has one, generated where it has not. */
#ifndef GJ_SCENE_TANGENTS_H
#define GJ_SCENE_TANGENTS_H

#include "scene/scene.h"

/* Whether material m of the scene needs a tangent frame: a normal texture in range,
 * KHR_materials_anisotropy with a strength > 0, or a clearcoat with a clearcoatNormalTexture in range. */
int gj_material_needs_tangents(const gj_scene *scene, const gj_material *m);

/* The tangent (dP/du) and bitangent (-dP/dv, glTF's v grows downward, so that a normal map's
 * +Y, "up" in the image, is this direction) of one triangle from its positions and UVs, not
 * normalized. Returns 0 where the UV map is degenerate (zero UV area): t, b untouched. */
int gj_triangle_tangent(const float p0[3], const float p1[3], const float p2[3], const float uv0[2],
                        const float uv1[2], const float uv2[2], double t[3], double b[3]);

/* Completes scene->tangents (4 per vertex, w = 0 where the file gave none; NULL: none given):
 * every vertex of a triangle with a tangent-space material whose w is 0 gets a generated
 * tangent (see tangents.c); when no material needs tangents the array is freed (NULL), so
 * plain scenes carry none. Returns 0, or -1 when out of memory (message in err). */
int gj_scene_tangents(gj_scene *scene, char *err, size_t errlen);

#endif
