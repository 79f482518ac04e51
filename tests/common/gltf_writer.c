/* Small glTF files written by tests (gltf_writer.h). */
#include "gltf_writer.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "image/png.h"

const char *gj_test_temp_dir(const char *tag)
{
    static char dir[256];
    snprintf(dir, sizeof dir, "/tmp/gjpt_%s_XXXXXX", tag);
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        abort();
    }
    return dir;
}

void gj_test_box_quads(const float lo[3], const float hi[3], int m, gj_test_quad out[6])
{
    const float x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0], y1 = hi[1], z1 = hi[2];
    const gj_test_quad q[6] = {
        {{{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}}, m}, /* +z */
        {{{x1, y0, z0}, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}}, m}, /* -z */
        {{{x1, y0, z1}, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}}, m}, /* +x */
        {{{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}}, m}, /* -x */
        {{{x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {x0, y1, z0}}, m}, /* +y */
        {{{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}, m}, /* -y */
    };
    memcpy(out, q, sizeof q);
}

const char *gj_test_write_quads(const char *dir, const char *name, const gj_test_quad *quads, size_t n,
                                const char *materials_json, const char *extra_json, const char *prim_ext_json)
{
    /* Per quad: 4 positions (48 bytes), 4 texcoords (32 bytes), 6 indices (uint16, 12 bytes). */
    const size_t per = 48 + 32 + 12;
    unsigned char *bin = calloc(n ? n : 1, per);
    if (!bin) abort();
    for (size_t i = 0; i < n; i++) {
        unsigned char *b = bin + i * per;
        const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
        const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
        memcpy(b, quads[i].p, 48);
        memcpy(b + 48, uv, 32);
        memcpy(b + 80, idx, 12);
    }
    char path[512];
    snprintf(path, sizeof path, "%s/%s.bin", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    fwrite(bin, 1, n * per, f);
    fclose(f);
    free(bin);

    size_t cap = 4096 + n * 700 + strlen(materials_json) + strlen(extra_json) +
                 (prim_ext_json ? n * strlen(prim_ext_json) : 0);
    char *j = malloc(cap);
    if (!j) abort();
    size_t at = 0;
#define PUT(...) (at += (size_t)snprintf(j + at, cap - at, __VA_ARGS__))
    PUT("{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],");
    PUT("\"meshes\":[{\"primitives\":[");
    for (size_t i = 0; i < n; i++) {
        PUT("%s{\"attributes\":{\"POSITION\":%zu,\"TEXCOORD_0\":%zu},\"indices\":%zu", i ? "," : "", 3 * i,
            3 * i + 1, 3 * i + 2);
        if (quads[i].material >= 0) PUT(",\"material\":%d", quads[i].material);
        if (prim_ext_json) PUT(",\"extensions\":%s", prim_ext_json);
        PUT("}");
    }
    PUT("]}],\"accessors\":[");
    for (size_t i = 0; i < n; i++) {
        float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
        for (int c = 0; c < 4; c++)
            for (int k = 0; k < 3; k++) {
                if (quads[i].p[c][k] < lo[k]) lo[k] = quads[i].p[c][k];
                if (quads[i].p[c][k] > hi[k]) hi[k] = quads[i].p[c][k];
            }
        PUT("%s{\"bufferView\":%zu,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[%.9g,%.9g,%.9g],"
            "\"max\":[%.9g,%.9g,%.9g]},", i ? "," : "", 3 * i, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
        PUT("{\"bufferView\":%zu,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},", 3 * i + 1);
        PUT("{\"bufferView\":%zu,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}", 3 * i + 2);
    }
    PUT("],\"bufferViews\":[");
    for (size_t i = 0; i < n; i++)
        PUT("%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":32},"
            "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":12}", i ? "," : "", i * per, i * per + 48, i * per + 80);
    PUT("],\"buffers\":[{\"uri\":\"%s.bin\",\"byteLength\":%zu}],\"materials\":%s%s%s}", name, n * per,
        materials_json, extra_json[0] ? "," : "", extra_json);
#undef PUT
    static char gltf[512];
    snprintf(gltf, sizeof gltf, "%s/%s.gltf", dir, name);
    f = fopen(gltf, "wb");
    if (!f) abort();
    fwrite(j, 1, at, f);
    fclose(f);
    free(j);
    return gltf;
}

static int attr_comps(const char *type) { return type[3] - '0'; }
static size_t attr_csize(int ct) { return ct == 5121 ? 1 : (ct == 5123 ? 2 : 4); }

const char *gj_test_write_quad_attrs(const char *dir, const char *name, const float p[4][3], const gj_test_attr *attrs,
                                     size_t na, const char *materials_json, const char *extra_json)
{
    /* bin: positions (48 bytes), indices (12), then each attribute, every block 4-byte aligned */
    size_t off[17], len[17], total = 60;
    if (na > 16) abort();
    for (size_t a = 0; a < na; a++) {
        off[a] = total;
        len[a] = 4 * (size_t)attr_comps(attrs[a].type) * attr_csize(attrs[a].component_type);
        total += (len[a] + 3) & ~(size_t)3;
    }
    unsigned char *bin = calloc(total, 1);
    if (!bin) abort();
    memcpy(bin, p, 48);
    const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    memcpy(bin + 48, idx, 12);
    for (size_t a = 0; a < na; a++) {
        const int nc = attr_comps(attrs[a].type);
        const size_t cs = attr_csize(attrs[a].component_type);
        for (int c = 0; c < 4; c++)
            for (int k = 0; k < nc; k++) {
                unsigned char *d = bin + off[a] + ((size_t)c * nc + k) * cs;
                double v = attrs[a].v[c][k];
                if (cs == 1) { d[0] = (unsigned char)v; }
                else if (cs == 2) { uint16_t u = (uint16_t)v; memcpy(d, &u, 2); }
                else { float f = (float)v; memcpy(d, &f, 4); }
            }
    }
    char path[512];
    snprintf(path, sizeof path, "%s/%s.bin", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    fwrite(bin, 1, total, f);
    fclose(f);
    free(bin);

    size_t cap = 4096 + na * 300 + strlen(materials_json) + strlen(extra_json);
    char *j = malloc(cap);
    if (!j) abort();
    size_t at = 0;
#define PUT(...) (at += (size_t)snprintf(j + at, cap - at, __VA_ARGS__))
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
    for (int c = 0; c < 4; c++)
        for (int k = 0; k < 3; k++) {
            if (p[c][k] < lo[k]) lo[k] = p[c][k];
            if (p[c][k] > hi[k]) hi[k] = p[c][k];
        }
    PUT("{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],");
    PUT("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0");
    for (size_t a = 0; a < na; a++) PUT(",\"%s\":%zu", attrs[a].name, a + 2);
    PUT("},\"indices\":1,\"material\":0}]}],\"accessors\":[");
    PUT("{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[%.9g,%.9g,%.9g],"
        "\"max\":[%.9g,%.9g,%.9g]},", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    PUT("{\"bufferView\":1,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}");
    for (size_t a = 0; a < na; a++)
        PUT(",{\"bufferView\":%zu,\"componentType\":%d,\"normalized\":%s,\"count\":4,\"type\":\"%s\"}", a + 2,
            attrs[a].component_type, attrs[a].normalized ? "true" : "false", attrs[a].type);
    PUT("],\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
        "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":12}");
    for (size_t a = 0; a < na; a++) PUT(",{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", off[a], len[a]);
    PUT("],\"buffers\":[{\"uri\":\"%s.bin\",\"byteLength\":%zu}],\"materials\":%s%s%s}", name, total,
        materials_json, extra_json[0] ? "," : "", extra_json);
#undef PUT
    static char gltf[512];
    snprintf(gltf, sizeof gltf, "%s/%s.gltf", dir, name);
    f = fopen(gltf, "wb");
    if (!f) abort();
    fwrite(j, 1, at, f);
    fclose(f);
    free(j);
    return gltf;
}

void gj_test_write_png(const char *dir, const char *name, int w, int h, const int *xy, int lit, uint8_t v)
{
    uint8_t *rgb = calloc((size_t)w * h * 3, 1);
    if (!rgb) abort();
    for (int i = 0; i < lit; i++)
        memset(rgb + ((size_t)xy[2 * i + 1] * w + xy[2 * i]) * 3, v, 3);
    char path[512], err[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (gj_png_write_rgb8(path, w, h, rgb, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        abort();
    }
    free(rgb);
}
