/* Small glTF files written by tests: quads (two triangles each, UV 0..1 over the quad) with a
 * material index each, in one .bin next to the .gltf; the caller gives the JSON of the materials
 * and any other top-level members (textures, images, extensions, ...). */
#ifndef GJ_TEST_GLTF_WRITER_H
#define GJ_TEST_GLTF_WRITER_H

#include <stddef.h>
#include <stdint.h>

typedef struct gj_test_quad {
    float p[4][3]; /* corners in order (counter-clockwise seen from the front) */
    int material;  /* -1: none */
} gj_test_quad;

/* Writes dir/name.gltf and dir/name.bin: one mesh with a primitive per quad. materials_json is the
 * materials array ("[...]"), extra_json more top-level members ("\"textures\":[...],..." or "");
 * prim_ext_json, when not NULL, is the "extensions" object of every primitive. Returns the .gltf path
 * (static buffer). */
const char *gj_test_write_quads(const char *dir, const char *name, const gj_test_quad *quads, size_t n,
                                const char *materials_json, const char *extra_json, const char *prim_ext_json);

/* One vertex attribute of gj_test_write_quad_attrs: name ("COLOR_0", "TEXCOORD_2"), accessor type
 * ("VEC2", "VEC3", "VEC4"), componentType (5126 float, 5121 unsigned byte, 5123 unsigned short), normalized,
 * and the values at the quad's 4 corners (integers already scaled: 255 is 1 as a normalized byte). */
typedef struct gj_test_attr {
    const char *name;
    const char *type;
    int component_type;
    int normalized;
    double v[4][4];
} gj_test_attr;

/* Writes dir/name.gltf and dir/name.bin: one quad (corners p, counter-clockwise seen from the front,
 * indices 0 1 2, 0 2 3) with POSITION and the given attributes, material 0 of materials_json; extra_json
 * as in gj_test_write_quads. Returns the .gltf path (static buffer). */
const char *gj_test_write_quad_attrs(const char *dir, const char *name, const float p[4][3], const gj_test_attr *attrs,
                                     size_t na, const char *materials_json, const char *extra_json);

/* The six faces of the box [lo, hi], facing out, all with material m. */
void gj_test_box_quads(const float lo[3], const float hi[3], int m, gj_test_quad out[6]);

/* Writes an RGB8 PNG dir/name of w x h texels, black except `lit` texels at (x, y) pairs set to
 * (v, v, v). */
void gj_test_write_png(const char *dir, const char *name, int w, int h, const int *xy, int lit, uint8_t v);

/* A temporary folder (mkdtemp) for a test's files; returns its path (static buffer). */
const char *gj_test_temp_dir(const char *tag);

#endif
