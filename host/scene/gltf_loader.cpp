// Core glTF 2.0 -> gj_scene, through tinygltf: the file (.gltf, .glb, data URIs), the node
// hierarchy, meshes and accessors, cameras, KHR_lights_punctual, textures and samplers,
// KHR_texture_transform, and the C entry point gj_scene_load_gltf (host/scene/scene.h).
// Materials: gltf_materials.cpp; the project's optics extensions: optics_gltf.cpp; what they
// share: gltf_internal.hpp. What is read, and what is not, is listed in docs/scenes.md.
#include "scene/gltf_internal.hpp"
#include "core/hash.h"
#include "scene/json_depth.h"
#include "scene/resource_guard.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace gj_gltf {

namespace {

std::string vstrf(const char *fmt, va_list ap)
{
    char buf[768];
    vsnprintf(buf, sizeof buf, fmt, ap);
    return buf;
}

} // namespace

void fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const std::string msg = vstrf(fmt, ap);
    va_end(ap);
    throw LoadError(msg);
}

std::string strf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const std::string s = vstrf(fmt, ap);
    va_end(ap);
    return s;
}

double num(const tinygltf::Value &obj, const char *key, double dflt)
{
    if (!obj.IsObject() || !obj.Has(key)) return dflt;
    const tinygltf::Value &v = obj.Get(key);
    if (!v.IsNumber()) return dflt;
    return v.GetNumberAsDouble();
}

int as_index(double v, int bad)
{
    if (!(v >= -2147483648.0 && v <= 2147483647.0) || v != std::floor(v)) return bad;
    return static_cast<int>(v);
}

bool num_array(const tinygltf::Value &obj, const char *key, size_t n, double *out)
{
    if (!obj.IsObject() || !obj.Has(key)) return false;
    const tinygltf::Value &v = obj.Get(key);
    if (!v.IsArray() || v.ArrayLen() < n) return false;
    for (size_t i = 0; i < n; ++i) {
        const tinygltf::Value &e = v.Get(static_cast<int>(i));
        if (!e.IsNumber()) return false;
    }
    for (size_t i = 0; i < n; ++i) out[i] = v.Get(static_cast<int>(i)).GetNumberAsDouble();
    return true;
}

const tinygltf::Value *find_ext(const tinygltf::ExtensionMap &ext, const char *name)
{
    auto it = ext.find(name);
    if (it == ext.end() || !it->second.IsObject()) return nullptr;
    return &it->second;
}

void copy_name(char *dst, size_t n, const std::string &src)
{
    snprintf(dst, n, "%s", src.c_str());
}

void face_normal(const std::vector<double> &wp, uint32_t a, uint32_t b, uint32_t c, double out[3])
{
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
        e1[k] = wp[b * 3 + k] - wp[a * 3 + k];
        e2[k] = wp[c * 3 + k] - wp[a * 3 + k];
    }
    out[0] = e1[1] * e2[2] - e1[2] * e2[1];
    out[1] = e1[2] * e2[0] - e1[0] * e2[2];
    out[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

namespace {

// Extensions whose parameters we read (or that need nothing from us).
const char *const kSupportedExtensions[] = {
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_specular",
    "KHR_materials_ior",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_dispersion",
    "KHR_materials_iridescence",
    "KHR_materials_anisotropy", // anisotropic GGX (kernels/materials/anisotropic_ggx.h)
    "KHR_texture_transform",
    "KHR_mesh_quantization", // every component type is read, normalized or not
    "KHR_materials_variants", // gltf_variants.cpp (render --variant)
    "KHR_materials_clearcoat", // kernels/materials/clearcoat_layer.h
    "KHR_materials_sheen",
    // the project's vendor extensions (docs/extensions/)
    "GJPT_materials_optical_element",
    "GJPT_materials_medium",
    "GJPT_materials_conductor",
    "GJPT_emitter_polarization",
};

} // namespace

bool is_supported_extension(const std::string &name)
{
    for (const char *s : kSupportedExtensions)
        if (name == s) return true;
    return false;
}

namespace {

Mat4 identity()
{
    Mat4 m{};
    m[0] = m[5] = m[10] = m[15] = 1.0;
    return m;
}

Mat4 mul(const Mat4 &a, const Mat4 &b)
{
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0.0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + rr] * b[c * 4 + k];
            r[c * 4 + rr] = s;
        }
    return r;
}

// Local transform of a node: its matrix, or T * R * S (glTF 2.0 spec 3.5.3).
Mat4 local_matrix(const tinygltf::Node &n, int index)
{
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) fail("node %d: matrix has %zu values, not 16", index, n.matrix.size());
        Mat4 m;
        for (int i = 0; i < 16; ++i) m[i] = n.matrix[i];
        return m;
    }
    double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
    if (!n.translation.empty()) {
        if (n.translation.size() != 3) fail("node %d: translation has %zu values, not 3", index, n.translation.size());
        for (int i = 0; i < 3; ++i) t[i] = n.translation[i];
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3) fail("node %d: scale has %zu values, not 3", index, n.scale.size());
        for (int i = 0; i < 3; ++i) s[i] = n.scale[i];
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) fail("node %d: rotation has %zu values, not 4", index, n.rotation.size());
        for (int i = 0; i < 4; ++i) q[i] = n.rotation[i];
        double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (!(len > 0.0) || !std::isfinite(len)) fail("node %d: rotation quaternion is zero or not finite", index);
        for (double &c : q) c /= len;
    }
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(t[i]) || !std::isfinite(s[i])) fail("node %d: translation or scale is not finite", index);
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    // Rotation matrix of a unit quaternion (x, y, z, w), rows r0..r2.
    const double r[3][3] = {
        {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
        {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
        {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)},
    };
    Mat4 m = identity();
    for (int c = 0; c < 3; ++c)
        for (int rr = 0; rr < 3; ++rr) m[c * 4 + rr] = r[rr][c] * s[c];
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    return m;
}

// Inverse transpose of the upper 3x3 (for normals), and its determinant's sign.
void normal_matrix(const Mat4 &m, double out[3][3], double *det_out)
{
    auto a = [&](int r, int c) { return m[c * 4 + r]; };
    double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
    double c01 = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
    double c02 = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
    double c10 = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
    double c11 = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
    double c12 = a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1);
    double c20 = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
    double c21 = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
    double c22 = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
    double det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
    *det_out = det;
    // (A^-1)^T = cofactor matrix / det. The scale does not matter (normalized
    // later) but the sign does, so divide by det itself.
    double inv = (det != 0.0) ? 1.0 / det : 1.0;
    const double cof[3][3] = {{c00, c01, c02}, {c10, c11, c12}, {c20, c21, c22}};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[r][c] = cof[r][c] * inv;
}

const char *mode_name(int mode)
{
    switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case 3: return "LINE_STRIP";
    default: return "unknown";
    }
}

template <typename T>
T *dup_array(const std::vector<T> &v)
{
    if (v.empty()) return nullptr;
    T *p = static_cast<T *>(malloc(v.size() * sizeof(T)));
    if (!p) throw std::bad_alloc();
    memcpy(p, v.data(), v.size() * sizeof(T));
    return p;
}

} // namespace

void Loader::check_extensions()
{
    for (const std::string &e : m_.extensionsRequired) {
        if (is_supported_extension(e)) continue;
        const std::string hint = compressed_hint(e);
        if (!hint.empty()) fail("required extension '%s' is not supported: %s", e.c_str(), hint.c_str());
        fail("required extension '%s' is not supported", e.c_str());
    }
    for (const std::string &e : m_.extensionsUsed) {
        if (is_supported_extension(e)) continue;
        if (!compressed_hint(e).empty())
            warnings.push_back(strf("extension '%s' is used but not supported: its uncompressed fallback is loaded",
                                    e.c_str()));
        else
            warnings.push_back(strf("extension '%s' is used but not supported (ignored)", e.c_str()));
    }
    check_compressed_buffers();
}

// KHR_texture_transform: uv' = T * R * S * (u, v, 1) with R = [cos sin; -sin cos]
// (row-major): "counter-clockwise" in glTF's v-down UV space, as the implementations
// (Khronos sample viewer, three.js, Babylon.js, Blender) and the TextureTransformTest
// sample model have it. The GLSL listing in the extension's README has the opposite
// sign (KhronosGroup/glTF issue 1563).
gj_texref Loader::texref_transform(gj_texref t, const tinygltf::Value &tt, const std::string &ctx)
{
    double off[2] = {0, 0}, sc[2] = {1, 1};
    num_array(tt, "offset", 2, off);
    num_array(tt, "scale", 2, sc);
    double rot = num(tt, "rotation", 0.0);
    if (!std::isfinite(off[0]) || !std::isfinite(off[1]) || !std::isfinite(sc[0]) || !std::isfinite(sc[1]) ||
        !std::isfinite(rot))
        fail("%s: KHR_texture_transform has a value that is not finite", ctx.c_str());
    double c = std::cos(rot), s = std::sin(rot);
    t.transform[0] = static_cast<float>(c * sc[0]);
    t.transform[1] = static_cast<float>(s * sc[1]);
    t.transform[2] = static_cast<float>(off[0]);
    t.transform[3] = static_cast<float>(-s * sc[0]);
    t.transform[4] = static_cast<float>(c * sc[1]);
    t.transform[5] = static_cast<float>(off[1]);
    if (tt.IsObject() && tt.Has("texCoord") && tt.Get("texCoord").IsNumber())
        t.texcoord = as_index(tt.Get("texCoord").GetNumberAsDouble(), -1);
    return t;
}

gj_texref Loader::texref(int index, int texcoord, const tinygltf::ExtensionMap &ext, const std::string &ctx)
{
    gj_texref t = gj_texref_none();
    if (index < 0) return t;
    if (static_cast<size_t>(index) >= m_.textures.size())
        fail("%s: texture %d out of range (%zu textures)", ctx.c_str(), index, m_.textures.size());
    t.texture = index;
    t.texcoord = texcoord;
    if (const tinygltf::Value *tt = find_ext(ext, "KHR_texture_transform")) t = texref_transform(t, *tt, ctx);
    if (t.texcoord < 0 || t.texcoord > 1) {
        warnings.push_back(strf("%s: TEXCOORD_%d is not supported, using TEXCOORD_0", ctx.c_str(), t.texcoord));
        t.texcoord = 0;
    }
    return t;
}

// A textureInfo given as JSON inside an extension object.
gj_texref Loader::texref_value(const tinygltf::Value &info, const std::string &ctx)
{
    if (!info.IsObject() || !info.Has("index")) return gj_texref_none();
    int index = as_index(num(info, "index", -1), INT32_MAX);
    int texcoord = as_index(num(info, "texCoord", 0), -1);
    tinygltf::ExtensionMap ext;
    if (info.Has("extensions") && info.Get("extensions").IsObject()) {
        const tinygltf::Value &e = info.Get("extensions");
        for (const std::string &k : e.Keys()) ext[k] = e.Get(k);
    }
    return texref(index, texcoord, ext, ctx);
}

void Loader::read_textures()
{
    for (size_t i = 0; i < m_.textures.size(); ++i) {
        const tinygltf::Texture &tex = m_.textures[i];
        TextureOut out;
        memset(&out.info, 0, sizeof out.info);
        out.info.wrap_s = TINYGLTF_TEXTURE_WRAP_REPEAT;
        out.info.wrap_t = TINYGLTF_TEXTURE_WRAP_REPEAT;
        if (tex.sampler >= 0) {
            if (static_cast<size_t>(tex.sampler) >= m_.samplers.size())
                fail("texture %zu: sampler %d out of range (%zu samplers)", i, tex.sampler, m_.samplers.size());
            const tinygltf::Sampler &s = m_.samplers[tex.sampler];
            out.info.wrap_s = s.wrapS;
            out.info.wrap_t = s.wrapT;
            out.info.nearest = (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) ? 1 : 0;
        }
        if (tex.source < 0) {
            // e.g. only an EXT_texture_webp / KHR_texture_basisu source: not decodable here.
            std::string why;
            for (const char *e : {"KHR_texture_basisu", "EXT_texture_webp"})
                if (tex.extensions.count(e)) why = strf(" (only a %s source: %s)", e, compressed_hint(e).c_str());
            warnings.push_back(strf("texture %zu: no image source we can decode%s; using white", i, why.c_str()));
            white_textures_.push_back(i);
            out.info.width = out.info.height = 1;
            out.rgba.assign(4, 255);
            copy_name(out.info.name, sizeof out.info.name, tex.name.empty() ? strf("texture%zu", i) : tex.name);
            texs_.push_back(std::move(out));
            continue;
        }
        if (static_cast<size_t>(tex.source) >= m_.images.size())
            fail("texture %zu: image %d out of range (%zu images)", i, tex.source, m_.images.size());
        const tinygltf::Image &img = m_.images[tex.source];
        std::string label = !img.uri.empty() && img.uri.compare(0, 5, "data:") != 0 ? img.uri : img.name;
        if (label.empty()) label = strf("image%d", tex.source);
        std::string name = !tex.name.empty() ? tex.name : label;
        copy_name(out.info.name, sizeof out.info.name, name);
        if (static_cast<size_t>(tex.source) < undecodable_images.size() && !undecodable_images[tex.source].empty()) {
            const std::string &kind = undecodable_images[tex.source];
            const std::string ext = kind.substr(kind.find('(') + 1, kind.find(')') - kind.find('(') - 1);
            fail("texture %zu: image %d ('%s') is %s, which gjpt cannot decode, and the texture has no PNG or JPEG "
                 "source: %s", i, tex.source, label.c_str(), kind.c_str(), compressed_hint(ext).c_str());
        }
        if (img.image.empty() || img.width <= 0 || img.height <= 0) {
            fail("texture %zu: image %d ('%s') could not be loaded (file missing, unreadable or not decodable)", i,
                 tex.source, label.c_str());
        }
        const size_t w = static_cast<size_t>(img.width), h = static_cast<size_t>(img.height);
        const int comp = img.component, bits = img.bits;
        if (comp < 1 || comp > 4 || (bits != 8 && bits != 16))
            fail("texture %zu: image %d ('%s') has %d channels of %d bits (need 1-4 channels, 8 or 16 bits)", i,
                 tex.source, label.c_str(), comp, bits);
        const size_t bpc = static_cast<size_t>(bits / 8);
        if (img.image.size() < w * h * static_cast<size_t>(comp) * bpc)
            fail("texture %zu: image %d ('%s') has too few pixel bytes", i, tex.source, label.c_str());
        out.info.width = img.width;
        out.info.height = img.height;
        out.rgba.resize(w * h * 4);
        for (size_t p = 0; p < w * h; ++p) {
            uint8_t c[4] = {0, 0, 0, 255};
            for (int k = 0; k < comp; ++k) {
                const unsigned char *src = &img.image[(p * comp + k) * bpc];
                // 16-bit stb samples are native-endian uint16; keep the high byte.
                uint8_t v;
                if (bpc == 2) {
                    uint16_t s;
                    memcpy(&s, src, 2);
                    v = static_cast<uint8_t>(s >> 8);
                } else {
                    v = src[0];
                }
                c[k] = v;
            }
            if (comp == 1) c[1] = c[2] = c[0];              // grey
            if (comp == 2) { c[3] = c[1]; c[1] = c[2] = c[0]; } // grey + alpha
            memcpy(&out.rgba[p * 4], c, 4);
        }
        texs_.push_back(std::move(out));
    }
}

// Reads an accessor as doubles (count * components), with every range checked,
// normalized integers mapped to [0,1] / [-1,1] (glTF 2.0 spec 3.11) and sparse
// substitution applied.
std::vector<double> Loader::read_accessor(int ai, int want_type, const std::string &ctx, bool check_finite) const
{
    if (ai < 0 || static_cast<size_t>(ai) >= m_.accessors.size())
        fail("%s: accessor %d out of range (%zu accessors)", ctx.c_str(), ai, m_.accessors.size());
    const tinygltf::Accessor &a = m_.accessors[ai];
    const std::string actx = strf("accessor %d (%s)", ai, ctx.c_str());
    const int ncomp = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    const int want = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(want_type));
    if (ncomp != want) fail("%s: type has %d components, expected %d", actx.c_str(), ncomp, want);
    const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    if (csize <= 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
        fail("%s: invalid componentType %d", actx.c_str(), a.componentType);
    const size_t count = a.count;
    const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(ncomp);
    if (count > (size_t(1) << 31) / elem) fail("%s: count %zu is too large", actx.c_str(), count);

    auto decode = [&](const unsigned char *p, int ctype) -> double {
        switch (ctype) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; memcpy(&f, p, 4); return f; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { double v = p[0]; return a.normalized ? v / 255.0 : v; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t s; memcpy(&s, p, 1);
            return a.normalized ? std::max(s / 127.0, -1.0) : s;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t s; memcpy(&s, p, 2);
            return a.normalized ? s / 65535.0 : s;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t s; memcpy(&s, p, 2);
            return a.normalized ? std::max(s / 32767.0, -1.0) : s;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t s; memcpy(&s, p, 4); return s; }
        case TINYGLTF_COMPONENT_TYPE_INT: { int32_t s; memcpy(&s, p, 4); return s; }
        default: return 0.0;
        }
    };

    // Bytes [offset, offset + need) of buffer view bvi, checked against the view and its buffer.
    auto view_bytes = [&](int bvi, size_t offset, size_t stride, size_t n, size_t esize,
                          const char *what) -> const unsigned char * {
        if (bvi < 0 || static_cast<size_t>(bvi) >= m_.bufferViews.size())
            fail("%s: %s bufferView %d out of range (%zu bufferViews)", actx.c_str(), what, bvi,
                 m_.bufferViews.size());
        const tinygltf::BufferView &bv = m_.bufferViews[bvi];
        if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= m_.buffers.size())
            fail("%s: bufferView %d: buffer %d out of range (%zu buffers)", actx.c_str(), bvi, bv.buffer,
                 m_.buffers.size());
        const tinygltf::Buffer &buf = m_.buffers[bv.buffer];
        if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
            fail("%s: bufferView %d (bytes %zu..%zu) does not fit buffer %d (%zu bytes): buffer too short",
                 actx.c_str(), bvi, bv.byteOffset, bv.byteOffset + bv.byteLength, bv.buffer, buf.data.size());
        if (n == 0) return buf.data.data();
        if (stride < esize) fail("%s: byteStride %zu is smaller than an element (%zu bytes)", actx.c_str(), stride, esize);
        const size_t need = offset + stride * (n - 1) + esize;
        if (offset > bv.byteLength || need > bv.byteLength)
            fail("%s: %s needs bytes %zu..%zu of bufferView %d, which has %zu: out of range", actx.c_str(), what,
                 offset, need, bvi, bv.byteLength);
        return buf.data.data() + bv.byteOffset;
    };

    // Data from a buffer view is bounded by the file's size; an accessor without one
    // (zeros, maybe sparse) is not, so keep it to a sane size.
    if (a.bufferView < 0 && count > (size_t(1) << 24))
        fail("%s: count %zu without a bufferView is too large", actx.c_str(), count);
    std::vector<double> out(count * static_cast<size_t>(ncomp), 0.0);
    if (a.bufferView >= 0) {
        const size_t stride =
            (a.bufferView < static_cast<int>(m_.bufferViews.size()) && m_.bufferViews[a.bufferView].byteStride)
                ? m_.bufferViews[a.bufferView].byteStride
                : elem;
        const unsigned char *base = view_bytes(a.bufferView, a.byteOffset, stride, count, elem, "data");
        for (size_t i = 0; i < count; ++i)
            for (int c = 0; c < ncomp; ++c)
                out[i * ncomp + c] = decode(base + a.byteOffset + i * stride + c * csize, a.componentType);
    }
    if (a.sparse.isSparse) {
        const int scount = a.sparse.count;
        if (scount < 0 || static_cast<size_t>(scount) > count)
            fail("%s: sparse count %d out of range (accessor count %zu)", actx.c_str(), scount, count);
        const int ictype = a.sparse.indices.componentType;
        int isize = 0;
        if (ictype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) isize = 1;
        else if (ictype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) isize = 2;
        else if (ictype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) isize = 4;
        else fail("%s: sparse indices componentType %d is not an unsigned integer type", actx.c_str(), ictype);
        if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
            fail("%s: negative sparse byteOffset", actx.c_str());
        const size_t ioff = static_cast<size_t>(a.sparse.indices.byteOffset);
        const size_t voff = static_cast<size_t>(a.sparse.values.byteOffset);
        const unsigned char *ib =
            view_bytes(a.sparse.indices.bufferView, ioff, static_cast<size_t>(isize), scount, isize, "sparse indices");
        const unsigned char *vb = view_bytes(a.sparse.values.bufferView, voff, elem, scount, elem, "sparse values");
        for (int s = 0; s < scount; ++s) {
            const unsigned char *ip = ib + ioff + static_cast<size_t>(s) * isize;
            uint32_t target;
            if (isize == 1) target = ip[0];
            else if (isize == 2) { uint16_t v; memcpy(&v, ip, 2); target = v; }
            else memcpy(&target, ip, 4);
            if (target >= count)
                fail("%s: sparse index %u out of range (count %zu)", actx.c_str(), target, count);
            for (int c = 0; c < ncomp; ++c)
                out[target * ncomp + c] =
                    decode(vb + voff + static_cast<size_t>(s) * elem + c * csize, a.componentType);
        }
    }
    if (check_finite) {
        for (size_t i = 0; i < out.size(); ++i) {
            if (!std::isfinite(out[i]))
                fail("%s: component %zu (element %zu) is %s", actx.c_str(), i, i / ncomp,
                     std::isnan(out[i]) ? "NaN" : "infinite");
        }
    }
    return out;
}

void Loader::add_primitive(const Mat4 &world, int mesh_i, int prim_i)
{
    const tinygltf::Mesh &mesh = m_.meshes[mesh_i];
    const tinygltf::Primitive &p = mesh.primitives[prim_i];
    const std::string where = strf("mesh '%s' primitive %d", mesh.name.empty() ? strf("%d", mesh_i).c_str()
                                                                               : mesh.name.c_str(), prim_i);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode >= 0 && mode <= 3) {
        warnings.push_back(strf("%s: mode %s skipped (only triangles are rendered)", where.c_str(), mode_name(mode)));
        return;
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
        fail("%s: invalid mode %d", where.c_str(), mode);
    if (!p.targets.empty())
        warnings.push_back(strf("%s: morph targets ignored (base shape used)", where.c_str()));
    check_compressed_primitive(p, where);

    auto attr = [&](const char *name) -> int {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    const int a_pos = attr("POSITION");
    if (a_pos < 0) {
        warnings.push_back(strf("%s: no POSITION, skipped", where.c_str()));
        return;
    }
    const std::vector<double> P = read_accessor(a_pos, TINYGLTF_TYPE_VEC3, "POSITION of " + where, true);
    const size_t n = P.size() / 3;
    std::vector<double> N, T0, T1;
    auto read_attr = [&](const char *name, int type, std::vector<double> &dst) {
        const int ai = attr(name);
        if (ai < 0) return;
        const tinygltf::Accessor *acc = (static_cast<size_t>(ai) < m_.accessors.size()) ? &m_.accessors[ai] : nullptr;
        if (acc && type == TINYGLTF_TYPE_VEC2 && !acc->normalized &&
            acc->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
            warnings.push_back(strf("%s: %s is an unnormalized integer accessor (KHR_mesh_quantization)",
                                    where.c_str(), name));
        dst = read_accessor(ai, type, std::string(name) + " of " + where, true);
        const size_t comps = (type == TINYGLTF_TYPE_VEC2) ? 2 : (type == TINYGLTF_TYPE_VEC4 ? 4 : 3);
        if (dst.size() / comps != n)
            fail("accessor %d (%s of %s): count %zu differs from POSITION count %zu", ai, name, where.c_str(),
                 dst.size() / comps, n);
    };
    read_attr("NORMAL", TINYGLTF_TYPE_VEC3, N);
    read_attr("TEXCOORD_0", TINYGLTF_TYPE_VEC2, T0);
    read_attr("TEXCOORD_1", TINYGLTF_TYPE_VEC2, T1);
    std::vector<double> TG; // TANGENT: xyz, w = bitangent sign (spec 3.7.2.1)
    read_attr("TANGENT", TINYGLTF_TYPE_VEC4, TG);

    std::vector<uint32_t> order;
    if (p.indices >= 0) {
        if (static_cast<size_t>(p.indices) < m_.accessors.size()) {
            const int ct = m_.accessors[p.indices].componentType;
            if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail("accessor %d (indices of %s): componentType %d is not an unsigned integer type", p.indices,
                     where.c_str(), ct);
            if (m_.accessors[p.indices].normalized)
                fail("accessor %d (indices of %s): indices must not be normalized", p.indices, where.c_str());
        }
        const std::vector<double> I = read_accessor(p.indices, TINYGLTF_TYPE_SCALAR, "indices of " + where, false);
        order.resize(I.size());
        for (size_t i = 0; i < I.size(); ++i) {
            if (I[i] >= static_cast<double>(n))
                fail("accessor %d (indices of %s): index %zu is %.0f, out of range (%zu vertices)", p.indices,
                     where.c_str(), i, I[i], n);
            order[i] = static_cast<uint32_t>(I[i]);
        }
    } else {
        order.resize(n);
        for (size_t i = 0; i < n; ++i) order[i] = static_cast<uint32_t>(i);
    }

    // Triangle list, glTF 2.0 spec 3.7.2.1 (strip: {v_i, v_{i+1+i%2}, v_{i+2-i%2}}; fan: {v_{i+1}, v_{i+2}, v_0}).
    std::vector<uint32_t> tris;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (order.size() % 3 != 0)
            warnings.push_back(strf("%s: %zu vertices is not a multiple of 3, last %zu ignored", where.c_str(),
                                    order.size(), order.size() % 3));
        tris.assign(order.begin(), order.begin() + (order.size() / 3) * 3);
    } else if (order.size() >= 3) {
        for (size_t i = 0; i + 2 < order.size(); ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                tris.push_back(order[i]);
                tris.push_back(order[i + 1 + i % 2]);
                tris.push_back(order[i + 2 - i % 2]);
            } else {
                tris.push_back(order[i + 1]);
                tris.push_back(order[i + 2]);
                tris.push_back(order[0]);
            }
        }
    }

    int material = variant_material(p, p.material, where);
    if (material >= static_cast<int>(mats_.size()))
        fail("%s: material %d out of range (%zu materials)", where.c_str(), material, mats_.size());
    if (material < 0) {
        if (default_material_ < 0) {
            default_material_ = static_cast<int>(mats_.size());
            mats_.push_back(gj_material_default());
            notes_.push_back({"material: approximated: primitives without a material get gjpt's default (light grey "
                              "Lambertian, roughness 1; glTF's default is white)"});
        }
        material = default_material_;
    }

    double nm[3][3], det;
    normal_matrix(world, nm, &det);
    const bool flip = det < 0.0; // mirroring transform: keep counter-clockwise = front (spec 3.7.4)

    // World-space positions and normals of this primitive's vertices.
    std::vector<double> wp(n * 3), wn(n * 3, 0.0);
    for (size_t v = 0; v < n; ++v) {
        for (int r = 0; r < 3; ++r)
            wp[v * 3 + r] = world[r] * P[v * 3] + world[4 + r] * P[v * 3 + 1] + world[8 + r] * P[v * 3 + 2] + world[12 + r];
    }
    if (flip)
        for (size_t t = 0; t + 2 < tris.size(); t += 3) std::swap(tris[t + 1], tris[t + 2]);

    // The GJPT / KHR optics of the material: per-node copies, the medium's closedness.
    material = primitive_optics(material, world, wp, tris, where);

    const size_t base = pos_.size() / 3;
    const size_t ntri = tris.size() / 3;
    if (base + (N.empty() ? ntri * 3 : n) > 0xFFFFFFF0u) fail("%s: too many vertices in the scene", where.c_str());
    // World tangents: xyz by the upper 3x3 (a direction on the surface), w negated by a
    // mirroring transform (the bitangent cross(n, t) w must stay the image of the file's).
    auto push_tangent = [&](size_t v) {
        double t[3] = {0, 0, 0}, w = 0.0;
        if (!TG.empty()) {
            for (int r = 0; r < 3; ++r)
                t[r] = world[r] * TG[v * 4] + world[4 + r] * TG[v * 4 + 1] + world[8 + r] * TG[v * 4 + 2];
            const double l = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            if (l > 0.0 && std::isfinite(l)) {
                for (int k = 0; k < 3; ++k) t[k] /= l;
                w = (TG[v * 4 + 3] < 0.0 ? -1.0 : 1.0) * (flip ? -1.0 : 1.0);
            } else {
                t[0] = t[1] = t[2] = 0.0; // unusable: generated instead (w = 0)
            }
        }
        for (int k = 0; k < 3; ++k) tan_.push_back(static_cast<float>(t[k]));
        tan_.push_back(static_cast<float>(w));
    };
    auto push_vertex = [&](size_t v, const double nrm[3]) {
        push_tangent(v);
        for (int k = 0; k < 3; ++k) pos_.push_back(static_cast<float>(wp[v * 3 + k]));
        for (int k = 0; k < 3; ++k) nrm_.push_back(static_cast<float>(nrm[k]));
        const float u0 = T0.empty() ? 0.0f : static_cast<float>(T0[v * 2]);
        const float v0 = T0.empty() ? 0.0f : static_cast<float>(T0[v * 2 + 1]);
        uv0_.push_back(u0);
        uv0_.push_back(v0);
        uv1_.push_back(T1.empty() ? u0 : static_cast<float>(T1[v * 2]));
        uv1_.push_back(T1.empty() ? v0 : static_cast<float>(T1[v * 2 + 1]));
    };
    auto normalize = [](double v[3]) -> bool {
        double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!(l > 0.0) || !std::isfinite(l)) return false;
        for (int k = 0; k < 3; ++k) v[k] /= l;
        return true;
    };

    if (N.empty()) {
        // No normals: flat shading (spec 3.7.2.1 "client implementations MUST calculate flat normals"),
        // so every triangle gets its own three vertices with the face normal.
        for (size_t t = 0; t < ntri; ++t) {
            double fn[3];
            face_normal(wp, tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2], fn);
            if (!normalize(fn)) { fn[0] = 0; fn[1] = 0; fn[2] = 1; } // zero-area triangle: any unit vector
            for (int k = 0; k < 3; ++k) {
                idx_.push_back(static_cast<uint32_t>(pos_.size() / 3));
                push_vertex(tris[t * 3 + k], fn);
            }
            tri_mat_.push_back(material);
        }
        return;
    }

    // Normals from the file, by the inverse transpose; zero ones are replaced by the
    // area-weighted mean of the adjacent faces' normals.
    std::vector<char> bad(n, 0);
    bool any_bad = false;
    for (size_t v = 0; v < n; ++v) {
        double t[3];
        for (int r = 0; r < 3; ++r) t[r] = nm[r][0] * N[v * 3] + nm[r][1] * N[v * 3 + 1] + nm[r][2] * N[v * 3 + 2];
        if (!normalize(t)) { bad[v] = 1; any_bad = true; }
        for (int k = 0; k < 3; ++k) wn[v * 3 + k] = t[k];
    }
    if (any_bad) {
        std::vector<double> acc(n * 3, 0.0);
        for (size_t t = 0; t < ntri; ++t) {
            double fn[3]; // |cross| = 2 * area: area weighting
            face_normal(wp, tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2], fn);
            for (int k = 0; k < 3; ++k)
                for (int c = 0; c < 3; ++c) acc[tris[t * 3 + k] * 3 + c] += fn[c];
        }
        size_t fixed = 0;
        for (size_t v = 0; v < n; ++v) {
            if (!bad[v]) continue;
            double g[3] = {acc[v * 3], acc[v * 3 + 1], acc[v * 3 + 2]};
            if (!normalize(g)) { g[0] = 0; g[1] = 0; g[2] = 1; }
            for (int k = 0; k < 3; ++k) wn[v * 3 + k] = g[k];
            ++fixed;
        }
        warnings.push_back(strf("%s: %zu zero-length normals replaced by area-weighted face normals", where.c_str(), fixed));
    }
    for (size_t v = 0; v < n; ++v) push_vertex(v, &wn[v * 3]);
    for (size_t t = 0; t < ntri; ++t) {
        for (int k = 0; k < 3; ++k) idx_.push_back(static_cast<uint32_t>(base + tris[t * 3 + k]));
        tri_mat_.push_back(material);
    }
}

void Loader::add_camera(const Mat4 &world, int ci, int node)
{
    if (ci < 0 || static_cast<size_t>(ci) >= m_.cameras.size())
        fail("node %d: camera %d out of range (%zu cameras)", node, ci, m_.cameras.size());
    const tinygltf::Camera &c = m_.cameras[ci];
    if (c.type != "perspective") {
        warnings.push_back(strf("camera %d ('%s'): type '%s' not supported, skipped", ci, c.name.c_str(), c.type.c_str()));
        return;
    }
    gj_camera cam;
    memset(&cam, 0, sizeof cam);
    copy_name(cam.name, sizeof cam.name, c.name.empty() ? strf("camera%d", ci) : c.name);
    for (int k = 0; k < 16; ++k) cam.to_world[k] = static_cast<float>(world[k]);
    cam.yfov = static_cast<float>(c.perspective.yfov);
    cam.aspect = static_cast<float>(c.perspective.aspectRatio);
    cam.znear = static_cast<float>(c.perspective.znear);
    cam.zfar = static_cast<float>(c.perspective.zfar);
    if (!(cam.yfov > 0.0f && cam.yfov < 3.14159265f))
        fail("camera %d ('%s'): yfov %g is not in (0, pi)", ci, c.name.c_str(), c.perspective.yfov);
    for (float v : cam.to_world)
        if (!std::isfinite(v)) fail("camera %d ('%s'): node %d transform is not finite", ci, c.name.c_str(), node);
    // A zero scale or matrix collapses every ray (a black image): refused. Relative to the
    // axes' lengths, so that a small but regular camera passes.
    const double *m = world.data();
    double det = m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
                 m[8] * (m[1] * m[6] - m[5] * m[2]);
    double len = 1.0;
    for (int k = 0; k < 3; ++k) len *= std::sqrt(m[4 * k] * m[4 * k] + m[4 * k + 1] * m[4 * k + 1] + m[4 * k + 2] * m[4 * k + 2]);
    if (!(std::fabs(det) > 1e-9 * len) || !(len > 0.0))
        fail("camera %d ('%s'): node %d transform is singular (a zero scale or matrix; determinant %g): the camera "
             "would see nothing", ci, c.name.c_str(), node, det);
    // glTF: aspectRatio > 0 when given; beyond 1e4 either way the image is a line of pixels.
    const double ar = c.perspective.aspectRatio;
    if (ar != 0.0 && !(ar >= 1e-4 && ar <= 1e4))
        fail("camera %d ('%s'): aspectRatio %g is not in [1e-4, 1e4]", ci, c.name.c_str(), ar);
    cams_.push_back(cam);
}

void Loader::add_light(const Mat4 &world, const tinygltf::Value &ext, int node)
{
    if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsNumber())
        fail("node %d: KHR_lights_punctual without a light index", node);
    const int li = as_index(ext.Get("light").GetNumberAsDouble(), -1);
    if (li < 0 || static_cast<size_t>(li) >= m_.lights.size())
        fail("node %d: light %d out of range (%zu lights)", node, li, m_.lights.size());
    const tinygltf::Light &l = m_.lights[li];
    gj_light out;
    memset(&out, 0, sizeof out);
    if (l.type == "point") out.type = GJ_LIGHT_POINT;
    else if (l.type == "spot") out.type = GJ_LIGHT_SPOT;
    else if (l.type == "directional") out.type = GJ_LIGHT_DIRECTIONAL;
    else fail("light %d: unknown type '%s'", li, l.type.c_str());
    for (int k = 0; k < 3; ++k) out.color[k] = l.color.size() >= 3 ? static_cast<float>(l.color[k]) : 1.0f;
    out.intensity = static_cast<float>(l.intensity);
    out.range = static_cast<float>(l.range);
    out.inner_cone = static_cast<float>(l.spot.innerConeAngle);
    out.outer_cone = static_cast<float>(l.spot.outerConeAngle);
    for (int k = 0; k < 3; ++k) out.position[k] = static_cast<float>(world[12 + k]);
    double d[3] = {-world[8], -world[9], -world[10]}; // local -Z
    double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 0.0) || !std::isfinite(len)) fail("light %d: node %d transform has no direction", li, node);
    for (int k = 0; k < 3; ++k) out.direction[k] = static_cast<float>(d[k] / len);
    const float check[] = {out.color[0], out.color[1], out.color[2], out.intensity, out.range,
                           out.inner_cone, out.outer_cone, out.position[0], out.position[1], out.position[2]};
    for (float v : check)
        if (!std::isfinite(v)) fail("light %d ('%s'): a parameter or the position is not finite", li, l.name.c_str());
    lights_.push_back(out);
}

void Loader::visit(int ni, const Mat4 &parent, int depth)
{
    if (ni < 0 || static_cast<size_t>(ni) >= m_.nodes.size())
        fail("node %d out of range (%zu nodes)", ni, m_.nodes.size());
    if (visited_[ni]) fail("node %d is reached twice (a cycle or a node with two parents)", ni);
    if (depth > 256) fail("node %d: hierarchy deeper than 256", ni);
    visited_[ni] = 1;
    const tinygltf::Node &node = m_.nodes[ni];
    const Mat4 world = mul(parent, local_matrix(node, ni));
    for (double v : world)
        if (!std::isfinite(v)) fail("node %d: world transform is not finite", ni);
    current_node_ = ni;
    if (node.mesh >= 0) {
        if (static_cast<size_t>(node.mesh) >= m_.meshes.size())
            fail("node %d: mesh %d out of range (%zu meshes)", ni, node.mesh, m_.meshes.size());
        if (node.skin >= 0) warnings.push_back(strf("node %d: skin ignored (mesh drawn in bind pose)", ni));
        for (size_t p = 0; p < m_.meshes[node.mesh].primitives.size(); ++p)
            add_primitive(world, node.mesh, static_cast<int>(p));
    }
    if (node.camera >= 0) add_camera(world, node.camera, ni);
    auto it = node.extensions.find("KHR_lights_punctual");
    if (it != node.extensions.end()) add_light(world, it->second, ni);
    for (int c : node.children) visit(c, world, depth + 1);
}

void Loader::run()
{
    check_extensions();
    read_textures();
    read_materials();
    read_variants();
    visited_.assign(m_.nodes.size(), 0);
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
        int s = m_.defaultScene >= 0 ? m_.defaultScene : 0;
        if (static_cast<size_t>(s) >= m_.scenes.size())
            fail("scene %d out of range (%zu scenes)", s, m_.scenes.size());
        if (m_.scenes.size() > 1)
            warnings.push_back(strf("%zu scenes in the file, loading scene %d", m_.scenes.size(), s));
        roots = m_.scenes[s].nodes;
    } else {
        // No scenes: every node that is nobody's child is a root.
        std::vector<char> child(m_.nodes.size(), 0);
        for (const tinygltf::Node &n : m_.nodes)
            for (int c : n.children)
                if (c >= 0 && static_cast<size_t>(c) < child.size()) child[c] = 1;
        for (size_t i = 0; i < m_.nodes.size(); ++i)
            if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    for (int r : roots) visit(r, identity(), 0);
    resolve_unused_optics();
}

// Moves the results into the C struct (malloc'd arrays; gj_scene_free releases them).
void Loader::to_scene(gj_scene *s) const
{
    s->num_vertices = pos_.size() / 3;
    s->positions = dup_array(pos_);
    s->normals = dup_array(nrm_);
    s->texcoords0 = dup_array(uv0_);
    s->texcoords1 = dup_array(uv1_);
    s->tangents = dup_array(tan_);
    s->num_triangles = idx_.size() / 3;
    s->indices = dup_array(idx_);
    s->tri_material = dup_array(tri_mat_);
    s->num_materials = mats_.size();
    s->materials = dup_array(mats_);
    s->num_lights = lights_.size();
    s->lights = dup_array(lights_);
    s->num_cameras = cams_.size();
    s->cameras = dup_array(cams_);
    if (!texs_.empty()) {
        s->textures = static_cast<gj_texture *>(calloc(texs_.size(), sizeof(gj_texture)));
        if (!s->textures) throw std::bad_alloc();
        s->num_textures = texs_.size();
        for (size_t i = 0; i < texs_.size(); ++i) {
            s->textures[i] = texs_[i].info;
            s->textures[i].rgba = nullptr;
            s->textures[i].rgba = dup_array(texs_[i].rgba);
        }
    }
    for (const std::string &w : warnings)
        if (gj_scene_add_warning(s, w.c_str()) != 0) throw std::bad_alloc();
    auto dup_string = [](const std::string &t) {
        char *c = static_cast<char *>(malloc(t.size() + 1));
        if (!c) throw std::bad_alloc();
        memcpy(c, t.c_str(), t.size() + 1);
        return c;
    };
    if (!mats_.empty()) {
        s->material_notes = static_cast<char **>(calloc(mats_.size(), sizeof(char *)));
        if (!s->material_notes) throw std::bad_alloc();
        for (size_t i = 0; i < mats_.size() && i < notes_.size(); ++i) {
            std::string all;
            for (const std::string &l : notes_[i]) all += (all.empty() ? "" : "\n") + l;
            s->material_notes[i] = dup_string(all);
        }
    }
    s->variant = variant_;
    if (!variant_names_.empty()) {
        s->variant_names = static_cast<char **>(calloc(variant_names_.size(), sizeof(char *)));
        if (!s->variant_names) throw std::bad_alloc();
        s->num_variants = variant_names_.size();
        for (size_t i = 0; i < variant_names_.size(); ++i) s->variant_names[i] = dup_string(variant_names_[i]);
    }
}

} // namespace gj_gltf

using gj_gltf::LoadError;
using gj_gltf::Loader;

namespace {

// Several lines of tinygltf's messages -> one line.
std::string one_line(const std::string &s)
{
    std::string out;
    for (char c : s) {
        if (c == '\n' || c == '\r') {
            if (!out.empty() && out.compare(out.size() >= 2 ? out.size() - 2 : 0, 2, "; ") != 0) out += "; ";
        } else if ((unsigned char)c < 0x20 || (unsigned char)c >= 0x7f) {
            char hex[8]; // raw bytes of a broken file (a parser quotes what it read) shown as \xNN
            snprintf(hex, sizeof hex, "\\x%02x", (unsigned char)c);
            out += hex;
        } else {
            out += c;
        }
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
    return out;
}

bool read_whole_file(const std::string &path, std::vector<unsigned char> &data, std::string &why)
{
    struct stat st;
    if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
        why = "it is a directory, not a .gltf or .glb file";
        return false;
    }
    FILE *f = fopen(path.c_str(), "rb");
    if (!f) {
        why = strerror(errno);
        return false;
    }
    unsigned char buf[65536];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0) data.insert(data.end(), buf, buf + got);
    bool bad = ferror(f);
    if (bad) why = strerror(errno);
    fclose(f);
    return !bad;
}

// tinygltf's image decoder, its failure message completed with the image's uri (tinygltf names
// only the image index and the often empty name).
bool load_image_naming_uri(tinygltf::Image *image, const int index, std::string *err, std::string *warn, int w,
                           int h, const unsigned char *bytes, int size, void *user)
{
    // A WebP or KTX2 image (EXT_texture_webp, KHR_texture_basisu) is left undecoded: a texture whose
    // extension source it is loads its PNG/JPEG fallback; one that needs it is refused (read_textures).
    if (const char *kind = gj_gltf::undecodable_image_kind(bytes, size > 0 ? static_cast<size_t>(size) : 0,
                                                           image->mimeType, image->uri)) {
        auto *undecodable = static_cast<std::vector<std::string> *>(user);
        if (index >= 0) {
            if (undecodable->size() <= static_cast<size_t>(index)) undecodable->resize(static_cast<size_t>(index) + 1);
            (*undecodable)[static_cast<size_t>(index)] = kind;
        }
        image->image.clear();
        image->width = image->height = 0;
        return true;
    }
    if (tinygltf::LoadImageData(image, index, err, warn, w, h, bytes, size, nullptr)) return true;
    if (err) {
        while (!err->empty() && (err->back() == '\n' || err->back() == ' ')) err->pop_back();
        const std::string &u = image->uri;
        *err += u.empty() ? " (embedded in a bufferView)"
                : u.compare(0, 5, "data:") == 0 ? " (an embedded data: uri)"
                                                : " (uri '" + u + "': not a PNG or JPEG we can decode)";
    }
    return false;
}

// The JSON text of a .gltf, or the JSON chunk of a .glb (NULL and n = 0 when the GLB header
// is short; tinygltf reports that).
const char *gltf_json_bytes(const std::vector<unsigned char> &data, bool glb, size_t &n)
{
    n = 0;
    if (!glb) {
        n = data.size();
        return reinterpret_cast<const char *>(data.data());
    }
    if (data.size() < 20) return nullptr;
    uint32_t len;
    memcpy(&len, data.data() + 12, 4);
    n = std::min<size_t>(len, data.size() - 20);
    return reinterpret_cast<const char *>(data.data() + 20);
}

// Refuses JSON nested deeper than GJ_JSON_MAX_DEPTH before the recursive parser sees it.
void check_json_depth(const std::vector<unsigned char> &data, bool glb)
{
    size_t n = 0, at = 0;
    const char *json = gltf_json_bytes(data, glb, n);
    if (!json) return;
    int depth = gj_json_depth(json, n, GJ_JSON_MAX_DEPTH, &at);
    if (depth > GJ_JSON_MAX_DEPTH)
        gj_gltf::fail("JSON nested %d deep (deeper than %d from byte %zu%s); refused before parsing (it would overflow "
             "the parser's stack)", depth, GJ_JSON_MAX_DEPTH, at + (glb ? 20 : 0), glb ? " of the GLB" : "");
}

} // namespace

extern "C" int gj_scene_load_gltf(const char *path, gj_scene *scene, char *err, size_t errlen)
{
    return gj_scene_load_gltf_ex(path, scene, 0, err, errlen);
}

extern "C" int gj_scene_load_gltf_ex(const char *path, gj_scene *scene, int allow_outside_paths, char *err,
                                     size_t errlen)
{
    gj_scene_load_options o = {allow_outside_paths, nullptr};
    return gj_scene_load_gltf_opts(path, scene, &o, err, errlen);
}

extern "C" int gj_scene_load_gltf_opts(const char *path, gj_scene *scene, const gj_scene_load_options *options,
                                       char *err, size_t errlen)
{
    const int allow_outside_paths = options ? options->allow_outside_paths : 0;
    if (err && errlen) err[0] = '\0';
    if (!scene) return -1;
    memset(scene, 0, sizeof *scene);
    scene->variant = -1;
    const char *shown = path ? path : "(null)";
    snprintf(scene->path, sizeof scene->path, "%s", shown);
    auto report = [&](const std::string &msg) {
        if (err && errlen) snprintf(err, errlen, "%s: %s", shown, msg.c_str());
        gj_scene_free(scene);
        snprintf(scene->path, sizeof scene->path, "%s", shown);
        return -1;
    };
    if (!path) return report("no file name given");
    try {
        std::vector<unsigned char> data;
        std::string why;
        if (!read_whole_file(path, data, why)) return report("cannot open file (" + why + ")");
        if (data.size() > 0xffffffffu) return report("file larger than 4 GiB");
        bool glb = data.size() >= 4 && memcmp(data.data(), "glTF", 4) == 0;
        size_t first = 0;
        while (first < data.size() && strchr(" \t\r\n", data[first])) first++;
        if (first + 3 <= data.size() && memcmp(data.data() + first, "\xef\xbb\xbf", 3) == 0) first += 3; // UTF-8 BOM
        if (!glb && !data.empty() && (first >= data.size() || data[first] != '{'))
            return report("not a glTF file: neither a JSON object ('{') nor a GLB ('glTF' header)");
        check_json_depth(data, glb);
        std::string base_dir = path;
        size_t slash = base_dir.find_last_of('/');
        base_dir = slash == std::string::npos ? std::string() : base_dir.substr(0, slash);
        tinygltf::Model model;
        tinygltf::TinyGLTF gltf;
        gltf.SetStoreOriginalJSONForExtrasAndExtensions(true);
        gj_gltf::ResourceGuard guard;
        gj_gltf::install_resource_guard(gltf, guard, base_dir, allow_outside_paths != 0);
        guard.hash = gj_hash_file_part(GJ_FNV1A64_INIT, data.data(), data.size());
        std::vector<std::string> undecodable_images;
        gltf.SetImageLoader(load_image_naming_uri, &undecodable_images);
        std::string terr, twarn;
        bool ok;
        if (data.empty()) ok = false, terr = "Empty file.";
        else if (glb)
            ok = gltf.LoadBinaryFromMemory(&model, &terr, &twarn, data.data(), (unsigned)data.size(), base_dir);
        else
            ok = gltf.LoadASCIIFromString(&model, &terr, &twarn, reinterpret_cast<const char *>(data.data()),
                                          (unsigned)data.size(), base_dir);
        size_t json_n = 0;
        const char *json = (!guard.refused.empty() || !ok) ? gltf_json_bytes(data, glb, json_n) : nullptr;
        if (!guard.refused.empty())
            return report("uri '" + guard.refused + "' is outside the scene's folder '" +
                          (base_dir.empty() ? std::string(".") : base_dir) +
                          "'; refused (--allow-outside-paths allows it)" +
                          gj_gltf::compressed_failure_hint(json, json_n));
        if (!ok) {
            std::string msg = one_line(terr);
            if (msg.empty()) msg = one_line(twarn);
            return report("glTF load failed: " + (msg.empty() ? std::string("unknown tinygltf error") : msg) +
                          gj_gltf::compressed_failure_hint(json, json_n));
        }
        Loader loader(model, path);
        loader.want_variant = options ? options->variant : nullptr;
        loader.undecodable_images = undecodable_images;
        if (!twarn.empty()) {
            // Image warnings are turned into errors below (a missing texture is an error);
            // keep the rest as warnings.
            std::string line;
            for (char c : twarn + "\n") {
                if (c == '\n') {
                    if (!line.empty()) loader.warnings.push_back("tinygltf: " + line);
                    line.clear();
                } else {
                    line += c;
                }
            }
        }
        loader.run();
        loader.to_scene(scene);
        scene->file_hash = guard.hash;
        gj_scene_compute_bounds(scene);
        gj_scene_update_emissive(scene);
        char verr[512];
        if (gj_scene_tangents(scene, verr, sizeof verr) != 0) return report("out of memory");
        if (gj_scene_validate(scene, verr, sizeof verr) != 0) {
            // verr already names the file.
            std::string msg = verr;
            const std::string prefix = std::string(shown) + ": ";
            if (msg.compare(0, prefix.size(), prefix) == 0) msg = msg.substr(prefix.size());
            return report(msg);
        }
        return 0;
    } catch (const gj_gltf::UnknownVariant &e) {
        report(e.what());
        return GJ_SCENE_UNKNOWN_VARIANT;
    } catch (const LoadError &e) {
        return report(e.what());
    } catch (const std::bad_alloc &) {
        return report("out of memory");
    } catch (const std::exception &e) {
        return report(std::string("glTF load failed: ") + e.what());
    } catch (...) {
        return report("glTF load failed: unknown exception");
    }
}
