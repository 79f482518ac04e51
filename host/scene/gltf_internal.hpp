// What the glTF loader's C++ files share: the error they throw, the helpers for tinygltf's
// JSON values, and the Loader class, whose members are defined by job in
//
//   gltf_loader.cpp     core glTF 2.0: the file (.gltf, .glb, data URIs), nodes, meshes and
//                       accessors, cameras, KHR_lights_punctual, textures and samplers,
//                       KHR_texture_transform, and the C entry point gj_scene_load_gltf
//   gltf_materials.cpp  pbrMetallicRoughness and the KHR_materials_* extensions
//   optics_gltf.cpp     the project's GJPT_* extensions and the bench scenes' polarizer /
//                       retarder extras -> gj_material_optics (the C side: optics.h)
//   gltf_variants.cpp   KHR_materials_variants: the file's variants, a primitive's material for one
//   gltf_compressed.cpp Draco / meshopt meshes, KTX2 / WebP images: what cannot be decoded here,
//                       and the message saying how to convert it
//
// tinygltf is Debian's libtinygltf.so (2.7.0, built with its defaults: nlohmann json and
// stb_image); the declarations included here do not depend on those macros. Everything that
// leaves the loader is plain C data allocated with malloc. What is read, and what is not, is
// listed in docs/scenes.md.
#ifndef GJ_SCENE_GLTF_INTERNAL_HPP
#define GJ_SCENE_GLTF_INTERNAL_HPP

#include <tiny_gltf.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "scene/scene.h"
#include "scene/tangents.h"
}

namespace gj_gltf {

// A problem with the file: gj_scene_load_gltf reports what() after the file name.
struct LoadError : std::runtime_error {
    explicit LoadError(const std::string &m) : std::runtime_error(m) {}
};

// Throws LoadError with the formatted message (at most 767 bytes).
[[noreturn]] void fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
// The formatted string (at most 767 bytes).
std::string strf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

// ---- tinygltf::Value helpers (JSON inside extensions) -------------------------------------

// obj[key] as a number, or dflt when obj is not an object, has no key or it is not a number.
double num(const tinygltf::Value &obj, const char *key, double dflt);
// Reads an array of n numbers; returns false (leaving out unchanged) when absent.
bool num_array(const tinygltf::Value &obj, const char *key, size_t n, double *out);
// A JSON number used as an index or set number: an int, or `bad` when it is not a
// whole number in int range (the cast itself would be undefined behaviour).
int as_index(double v, int bad);
// The extension `name` when it is present and an object, else nullptr.
const tinygltf::Value *find_ext(const tinygltf::ExtensionMap &ext, const char *name);

// Extensions whose parameters the loader reads (or that need nothing from it).
bool is_supported_extension(const std::string &name);

// gltf_compressed.cpp: for an extension of compressed data that gjpt cannot decode (Draco, meshopt,
// KTX2, WebP), what it is and how to convert the file (docs/scenes.md); "" for any other name.
std::string compressed_hint(const std::string &extension);
// When tinygltf itself fails on a file that uses one of those extensions (a meshopt fallback buffer
// without a uri, ...): " (the file uses X: how to convert it)", else "". json: the file's JSON text.
std::string compressed_failure_hint(const char *json, size_t n);
// The image format of encoded bytes that stb_image cannot decode but a glTF extension allows
// ("WebP (EXT_texture_webp)", "KTX2 (KHR_texture_basisu)"), or nullptr.
const char *undecodable_image_kind(const unsigned char *bytes, size_t n, const std::string &mime, const std::string &uri);

// The problem "--variant NAME is not in the file": gj_scene_load_gltf_opts returns
// GJ_SCENE_UNKNOWN_VARIANT with its message.
struct UnknownVariant : LoadError {
    explicit UnknownVariant(const std::string &m) : LoadError(m) {}
};

// The project's vendor extensions for polarization optics (docs/extensions/).
inline constexpr char kElementExt[] = "GJPT_materials_optical_element";
inline constexpr char kMediumExt[] = "GJPT_materials_medium";
inline constexpr char kConductorExt[] = "GJPT_materials_conductor";
inline constexpr char kEmitterExt[] = "GJPT_emitter_polarization";

// src into a fixed-size C name (cut to fit).
void copy_name(char *dst, size_t n, const std::string &src);

using Mat4 = std::array<double, 16>; // column-major, as glTF stores it

// Cross product of the edges (b - a, c - a) of the triangle a, b, c of the world positions wp
// (3 per vertex): the face normal, of length twice the area.
void face_normal(const std::vector<double> &wp, uint32_t a, uint32_t b, uint32_t c, double out[3]);

// What the loader keeps of a material's optics until the node transforms are known.
struct OpticsLocal {
    gj_material_optics o;
    uint32_t local_mask = 0; // GJ_OPTICS_ELEMENT / _MEDIUM / _EMITTER: vectors in node-local space
    int default_qwp = 0;     // circular polarizer without fast_axis: built about the primitive's normal
    bool needs_normal = false; // circular polarizer: element.normal is the primitive's normal
    bool per_instance() const { return local_mask != 0 || default_qwp || needs_normal; }
};

struct TextureOut {
    gj_texture info;
    std::vector<uint8_t> rgba;
};

class Loader {
public:
    Loader(const tinygltf::Model &model, const std::string &path) : m_(model), path_(path) {}

    void run();
    void to_scene(gj_scene *scene) const;

    std::vector<std::string> warnings;
    const char *want_variant = nullptr;      // KHR_materials_variants name to apply (set before run)
    std::vector<std::string> undecodable_images; // per image: the undecodable format's name, or ""

private:
    const tinygltf::Model &m_;
    std::string path_;

    std::vector<float> pos_, nrm_, uv0_, uv1_;
    std::vector<float> tan_; // 4 per vertex: world TANGENT xyz, w; w = 0 where the primitive has none
    std::vector<uint32_t> idx_;
    std::vector<int32_t> tri_mat_;
    std::vector<gj_material> mats_;
    std::vector<std::vector<std::string>> notes_; // per entry of mats_: the --material-report lines
    std::vector<std::string> variant_names_;      // KHR_materials_variants, in the file's order
    int variant_ = -1;                            // the one applied, -1 none
    std::vector<TextureOut> texs_;
    std::vector<gj_light> lights_;
    std::vector<gj_camera> cams_;
    int default_material_ = -1;
    std::vector<char> visited_;
    std::vector<OpticsLocal> optics_local_;         // per file material
    std::vector<std::vector<int>> optics_instances_; // per file material: the slots resolved for it
    int current_node_ = -1;

    // gltf_loader.cpp
    void check_extensions();
    void read_textures();
    void visit(int node, const Mat4 &parent, int depth);
    void add_primitive(const Mat4 &world, int mesh, int prim);
    void add_camera(const Mat4 &world, int cam, int node);
    void add_light(const Mat4 &world, const tinygltf::Value &ext, int node);
    std::vector<double> read_accessor(int acc, int want_type, const std::string &ctx, bool check_finite) const;
    gj_texref texref(int index, int texcoord, const tinygltf::ExtensionMap &ext, const std::string &ctx);
    gj_texref texref_value(const tinygltf::Value &info, const std::string &ctx);
    gj_texref texref_transform(gj_texref t, const tinygltf::Value &tt, const std::string &ctx);

    // gltf_materials.cpp
    void read_materials();
    void note_texture(std::vector<std::string> &notes, const char *slot, const gj_texref &t, const char *use) const;

    // gltf_variants.cpp
    void read_variants();
    int variant_material(const tinygltf::Primitive &p, int material, const std::string &where) const;

    // gltf_compressed.cpp
    void check_compressed_primitive(const tinygltf::Primitive &p, const std::string &where) const;
    void check_compressed_buffers() const;
    std::vector<size_t> white_textures_; // textures with no decodable source (1x1 white)

    // optics_gltf.cpp
    void read_optics(size_t i, const tinygltf::Material &src, gj_material &mat);
    int primitive_optics(int material, const Mat4 &world, const std::vector<double> &wp,
                         const std::vector<uint32_t> &tris, const std::string &where);
    int optics_instance(int mat, const Mat4 &world, const double normal[3]);
    void resolve_unused_optics();
};

} // namespace gj_gltf

#endif
