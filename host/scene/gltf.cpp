// glTF 2.0 -> gj_scene, through tinygltf (Debian's libtinygltf.so, 2.7.0, built
// with its defaults: nlohmann json and stb_image; the declarations we include
// here do not depend on those macros). The only C++ file of gjpt: everything
// that leaves this file is plain C data allocated with malloc.
//
// What is read, and what is not, is listed in docs/scenes.md.
#include <tiny_gltf.h>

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
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "spectral/metals.h"
#include "scene/scene.h"
#include "scene/optics.h"
}

namespace {

struct LoadError : std::runtime_error {
    explicit LoadError(const std::string &m) : std::runtime_error(m) {}
};

[[noreturn]] __attribute__((format(printf, 1, 2))) void fail(const char *fmt, ...)
{
    char buf[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    throw LoadError(buf);
}

std::string strf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
std::string strf(const char *fmt, ...)
{
    char buf[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

// Several lines of tinygltf's messages -> one line.
std::string one_line(const std::string &s)
{
    std::string out;
    for (char c : s) {
        if (c == '\n' || c == '\r') {
            if (!out.empty() && out.compare(out.size() >= 2 ? out.size() - 2 : 0, 2, "; ") != 0) out += "; ";
        } else {
            out += c;
        }
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
    return out;
}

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
    "KHR_texture_transform",
    "KHR_mesh_quantization", // every component type is read, normalized or not
    // the project's vendor extensions (docs/extensions/)
    "GJPT_materials_optical_element",
    "GJPT_materials_medium",
    "GJPT_materials_conductor",
    "GJPT_emitter_polarization",
};

bool is_supported_extension(const std::string &name)
{
    for (const char *s : kSupportedExtensions)
        if (name == s) return true;
    return false;
}

using Mat4 = std::array<double, 16>; // column-major, as glTF stores it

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

// ---- The project's vendor extensions for polarization optics (docs/extensions/) ----------
//
// Every member is checked for its JSON type and range; a problem is one error line
// "material 2 'calcite': GJPT_materials_medium.optic_axis: expected 3 numbers", an unknown
// member a warning. The plain-C side (scene_optics.c) holds the conversions and checks.

const char kElementExt[] = "GJPT_materials_optical_element";
const char kMediumExt[] = "GJPT_materials_medium";
const char kConductorExt[] = "GJPT_materials_conductor";
const char kEmitterExt[] = "GJPT_emitter_polarization";

const double kPi = 3.14159265358979323846;

// What the loader keeps of a material's optics until the node transforms are known.
struct OpticsLocal {
    gj_material_optics o;
    uint32_t local_mask = 0; // GJ_OPTICS_ELEMENT / _MEDIUM / _EMITTER: vectors in node-local space
    int default_qwp = 0;     // circular polarizer without fast_axis: built about the primitive's normal
    bool needs_normal = false; // circular polarizer: element.normal is the primitive's normal
    bool per_instance() const { return local_mask != 0 || default_qwp || needs_normal; }
};

const char *json_type_name(const tinygltf::Value &v)
{
    if (v.IsNumber()) return "a number";
    if (v.IsString()) return "a string";
    if (v.IsBool()) return "a boolean";
    if (v.IsArray()) return "an array";
    if (v.IsObject()) return "an object";
    return "null";
}

class OpticsParser {
public:
    OpticsParser(std::string mctx, std::vector<std::string> &warnings) : mctx_(std::move(mctx)), warn_(warnings) {}

    [[noreturn]] void error(const std::string &path, const std::string &what) const
    {
        fail("%s: %s: %s", mctx_.c_str(), path.c_str(), what.c_str());
    }
    void warn(const std::string &path, const std::string &what) const
    {
        warn_.push_back(mctx_ + ": " + path + ": " + what);
    }

    // Warns about members not in `known`.
    void members(const tinygltf::Value &o, const std::string &path, std::initializer_list<const char *> known) const
    {
        for (const std::string &k : o.Keys()) {
            bool found = k == "extensions" || k == "extras"; // glTF allows them on every object
            for (const char *n : known) found = found || k == n;
            if (!found) warn(path, "unknown member '" + k + "' ignored");
        }
    }

    const tinygltf::Value &object(const tinygltf::Value &v, const std::string &path) const
    {
        if (!v.IsObject()) error(path, std::string("expected an object, got ") + json_type_name(v));
        return v;
    }

    double number(const tinygltf::Value &v, const std::string &path) const
    {
        if (!v.IsNumber()) error(path, std::string("expected a number, got ") + json_type_name(v));
        double d = v.GetNumberAsDouble();
        if (!std::isfinite(d)) error(path, "not a finite number");
        return d;
    }
    double number(const tinygltf::Value &o, const std::string &path, const char *key, double dflt) const
    {
        return o.Has(key) ? number(o.Get(key), path + "." + key) : dflt;
    }
    double required_number(const tinygltf::Value &o, const std::string &path, const char *key) const
    {
        if (!o.Has(key)) error(path, std::string("missing required member '") + key + "'");
        return number(o.Get(key), path + "." + key);
    }
    std::string string(const tinygltf::Value &o, const std::string &path, const char *key, const char *dflt) const
    {
        if (!o.Has(key)) {
            if (!dflt) error(path, std::string("missing required member '") + key + "'");
            return dflt;
        }
        const tinygltf::Value &v = o.Get(key);
        if (!v.IsString()) error(path + "." + key, std::string("expected a string, got ") + json_type_name(v));
        return v.Get<std::string>();
    }
    // n numbers (an array of exactly n).
    void numbers(const tinygltf::Value &v, const std::string &path, size_t n, double *out) const
    {
        if (!v.IsArray() || v.ArrayLen() != n) error(path, strf("expected %zu numbers", n));
        for (size_t i = 0; i < n; ++i) {
            const tinygltf::Value &e = v.Get(static_cast<int>(i));
            if (!e.IsNumber() || !std::isfinite(e.GetNumberAsDouble())) error(path, strf("expected %zu numbers", n));
            out[i] = e.GetNumberAsDouble();
        }
    }
    // A direction: 3 numbers, not all zero.
    void axis(const tinygltf::Value &v, const std::string &path, float out[3]) const
    {
        double d[3];
        numbers(v, path, 3, d);
        if (gj_optics_normalize(d) != 0) error(path, "axis has zero length");
        for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(d[k]);
    }
    // "space": "local" (default) or "world"; returns true for local.
    bool local_space(const tinygltf::Value &o, const std::string &path) const
    {
        std::string s = string(o, path, "space", "local");
        if (s == "local") return true;
        if (s == "world") return false;
        error(path + ".space", "unknown value '" + s + "' (expected \"local\" or \"world\")");
    }

    // An IOR: a number, {"cauchy": [A, B(, C)]}, {"sellmeier": {"B": [3], "C": [3]}} or
    // {"abbe": {"nd": n, "vd": V}}.
    void ior(const tinygltf::Value &v, const std::string &path, int *model, float coef[6]) const
    {
        for (int i = 0; i < 6; ++i) coef[i] = 0.0f;
        if (v.IsNumber()) {
            *model = GJ_IOR_CONSTANT;
            coef[0] = static_cast<float>(number(v, path));
        } else if (v.IsObject()) {
            const std::vector<std::string> keys = v.Keys();
            if (keys.size() != 1)
                error(path, "expected a number or an object with one of \"cauchy\", \"sellmeier\", \"abbe\"");
            const std::string &k = keys[0];
            const tinygltf::Value &m = v.Get(k);
            const std::string sub = path + "." + k;
            if (k == "cauchy") {
                *model = GJ_IOR_CAUCHY;
                if (!m.IsArray() || m.ArrayLen() < 2 || m.ArrayLen() > 3) error(sub, "expected 2 or 3 numbers [A, B, C]");
                double c[3] = {0, 0, 0};
                numbers(m, sub, m.ArrayLen(), c);
                for (int i = 0; i < 3; ++i) coef[i] = static_cast<float>(c[i]);
            } else if (k == "sellmeier") {
                *model = GJ_IOR_SELLMEIER;
                object(m, sub);
                members(m, sub, {"B", "C"});
                if (!m.Has("B")) error(sub, "missing required member 'B'");
                if (!m.Has("C")) error(sub, "missing required member 'C'");
                double b[3], c[3];
                numbers(m.Get("B"), sub + ".B", 3, b);
                numbers(m.Get("C"), sub + ".C", 3, c);
                for (int i = 0; i < 3; ++i) {
                    coef[i] = static_cast<float>(b[i]);
                    coef[3 + i] = static_cast<float>(c[i]);
                }
            } else if (k == "abbe") {
                *model = GJ_IOR_ABBE;
                object(m, sub);
                members(m, sub, {"nd", "vd"});
                double nd = required_number(m, sub, "nd"), vd = required_number(m, sub, "vd");
                if (!(vd > 0.0)) error(sub + ".vd", "Abbe number must be > 0");
                coef[0] = static_cast<float>(nd);
                coef[1] = static_cast<float>(20.0 / vd); // KHR_materials_dispersion's "dispersion"
            } else {
                error(path, "unknown dispersion model '" + k + "' (expected \"cauchy\", \"sellmeier\" or \"abbe\")");
            }
        } else {
            error(path, std::string("expected a number or a dispersion object, got ") + json_type_name(v));
        }
        char e[256];
        if (gj_ior_check(*model, coef, e, sizeof e) != 0) error(path, e);
    }

    // The bench extras' world axis, or from theta_deg alone by the bench's convention
    // (sheet in the xy plane with u along +x: axis = (cos theta, -sin theta, 0), SCENES.md).
    void extras_axis(const tinygltf::Value &o, const std::string &path, const char *key, float out[3]) const
    {
        if (o.Has(key)) {
            axis(o.Get(key), path + "." + key, out);
            return;
        }
        if (!o.Has("theta_deg")) error(path, std::string("missing required member '") + key + "' (or 'theta_deg')");
        const double th = number(o.Get("theta_deg"), path + ".theta_deg") * kPi / 180.0;
        out[0] = static_cast<float>(std::cos(th));
        out[1] = static_cast<float>(-std::sin(th));
        out[2] = 0.0f;
        warn(path, std::string("no ") + key + ": theta_deg taken in the bench scenes' frame (sheet in the xy plane, "
                   "u along +x): axis (cos theta, -sin theta, 0)");
    }

    void element(const tinygltf::Value &ext, OpticsLocal &out) const;
    void element_from_extras(const tinygltf::Value &extras, OpticsLocal &out) const;
    void medium(const tinygltf::Value &ext, OpticsLocal &out) const;
    void conductor(const tinygltf::Value &ext, OpticsLocal &out) const;
    void emitter(const tinygltf::Value &ext, bool emissive, OpticsLocal &out) const;

private:
    std::string mctx_;
    std::vector<std::string> &warn_;

    // kappa per principal axis from "absorption" (kappa) or "attenuation" (1/m at a wavelength).
    void absorption(const tinygltf::Value &ext, int mtype, float kappa[3]) const;
    void polarizer_strength(const tinygltf::Value &o, const std::string &path, gj_optical_element &e) const
    {
        double t = number(o, path, "transmittance", 1.0);
        if (!(t > 0.0 && t <= 1.0)) error(path + ".transmittance", strf("%g is not in (0, 1]", t));
        e.t_pass = static_cast<float>(std::sqrt(t));
        e.t_block = 0.0f;
        if (o.Has("extinction_ratio")) {
            double er = number(o.Get("extinction_ratio"), path + ".extinction_ratio");
            if (!(er >= 1.0)) error(path + ".extinction_ratio", strf("%g is not >= 1 (intensity ratio pass/block)", er));
            e.t_block = static_cast<float>(std::sqrt(t / er));
        }
    }
};

void OpticsParser::element(const tinygltf::Value &ext, OpticsLocal &out) const
{
    const std::string path = kElementExt;
    object(ext, path);
    gj_optical_element &e = out.o.element;
    const std::string type = string(ext, path, "type", nullptr);
    const bool local = local_space(ext, path);
    auto retardance = [&](bool required, double dflt_rad) {
        const bool deg = ext.Has("retardance_deg"), waves = ext.Has("retardance_waves");
        if (deg && waves) error(path, "give retardance_deg or retardance_waves, not both");
        double design = 0.0;
        if (ext.Has("design_wavelength_nm")) {
            design = number(ext.Get("design_wavelength_nm"), path + ".design_wavelength_nm");
            if (!(design > 0.0)) error(path + ".design_wavelength_nm", "must be > 0");
        }
        double rad = dflt_rad;
        if (deg) {
            rad = number(ext.Get("retardance_deg"), path + ".retardance_deg") * kPi / 180.0;
        } else if (waves) {
            if (design <= 0.0) error(path, "retardance_waves needs design_wavelength_nm");
            rad = number(ext.Get("retardance_waves"), path + ".retardance_waves") * 2.0 * kPi;
        } else if (required) {
            error(path, "missing required member 'retardance_deg' (or 'retardance_waves')");
        }
        e.retardance = static_cast<float>(rad);
        e.design_lambda = static_cast<float>(design);
    };
    if (type == "linear_polarizer") {
        e.type = GJ_ELEMENT_LINEAR_POLARIZER;
        members(ext, path, {"type", "space", "transmission_axis", "transmittance", "extinction_ratio"});
        if (!ext.Has("transmission_axis")) error(path, "missing required member 'transmission_axis'");
        axis(ext.Get("transmission_axis"), path + ".transmission_axis", e.axis);
        polarizer_strength(ext, path, e);
    } else if (type == "retarder") {
        e.type = GJ_ELEMENT_RETARDER;
        members(ext, path, {"type", "space", "fast_axis", "transmittance", "retardance_deg", "retardance_waves",
                            "design_wavelength_nm"});
        if (!ext.Has("fast_axis")) error(path, "missing required member 'fast_axis'");
        axis(ext.Get("fast_axis"), path + ".fast_axis", e.axis);
        retardance(true, 0.0);
        double t = number(ext, path, "transmittance", 1.0);
        if (!(t > 0.0 && t <= 1.0)) error(path + ".transmittance", strf("%g is not in (0, 1]", t));
        e.t_pass = e.t_block = static_cast<float>(std::sqrt(t));
    } else if (type == "circular_polarizer") {
        e.type = GJ_ELEMENT_CIRCULAR_POLARIZER;
        out.needs_normal = true;
        members(ext, path, {"type", "space", "transmission_axis", "fast_axis", "transmittance", "extinction_ratio",
                            "retardance_deg", "retardance_waves", "design_wavelength_nm"});
        if (!ext.Has("transmission_axis")) error(path, "missing required member 'transmission_axis'");
        axis(ext.Get("transmission_axis"), path + ".transmission_axis", e.axis);
        polarizer_strength(ext, path, e);
        retardance(false, 0.5 * kPi);
        if (ext.Has("fast_axis")) {
            axis(ext.Get("fast_axis"), path + ".fast_axis", e.qwp_fast_axis);
            out.default_qwp = 0;
        } else {
            out.default_qwp = 1;
        }
    } else {
        error(path + ".type", "unknown type '" + type +
                                  "' (expected \"linear_polarizer\", \"retarder\" or \"circular_polarizer\")");
    }
    out.o.flags |= GJ_OPTICS_ELEMENT;
    if (local) out.local_mask |= GJ_OPTICS_ELEMENT;
}

// The bench scenes' material extras (shared/bench/SCENES.md, scene B):
// {"polarizer": {"type": "ideal_linear_polarizer", "transmission_axis_world": [..], "transmittance": 1, ...}}
// {"retarder": {"type": "ideal_linear_retarder", "fast_axis_world": [..], "retardance_deg": 90, ...}}
void OpticsParser::element_from_extras(const tinygltf::Value &extras, OpticsLocal &out) const
{
    if (!extras.IsObject()) return;
    const bool pol = extras.Has("polarizer"), ret = extras.Has("retarder");
    if (!pol && !ret) return;
    if (pol && ret) error("extras", "both \"polarizer\" and \"retarder\"");
    gj_optical_element &e = out.o.element;
    if (pol) {
        const std::string path = "extras.polarizer";
        const tinygltf::Value &p = object(extras.Get("polarizer"), path);
        members(p, path, {"type", "theta_deg", "transmission_axis_world", "absorbing_axis_world", "transmittance",
                          "mitsuba_bsdf"});
        const std::string type = string(p, path, "type", "ideal_linear_polarizer");
        if (type != "ideal_linear_polarizer")
            error(path + ".type", "unknown type '" + type + "' (expected \"ideal_linear_polarizer\")");
        e.type = GJ_ELEMENT_LINEAR_POLARIZER;
        extras_axis(p, path, "transmission_axis_world", e.axis);
        polarizer_strength(p, path, e);
    } else {
        const std::string path = "extras.retarder";
        const tinygltf::Value &r = object(extras.Get("retarder"), path);
        members(r, path, {"type", "theta_deg", "retardance_deg", "fast_axis_world", "transmittance", "mitsuba_bsdf"});
        const std::string type = string(r, path, "type", "ideal_linear_retarder");
        if (type != "ideal_linear_retarder")
            error(path + ".type", "unknown type '" + type + "' (expected \"ideal_linear_retarder\")");
        e.type = GJ_ELEMENT_RETARDER;
        extras_axis(r, path, "fast_axis_world", e.axis);
        e.retardance = static_cast<float>(required_number(r, path, "retardance_deg") * kPi / 180.0);
        e.design_lambda = 0.0f;
        double t = number(r, path, "transmittance", 1.0);
        if (!(t > 0.0 && t <= 1.0)) error(path + ".transmittance", strf("%g is not in (0, 1]", t));
        e.t_pass = e.t_block = static_cast<float>(std::sqrt(t));
    }
    out.o.flags |= GJ_OPTICS_ELEMENT | GJ_OPTICS_ELEMENT_FROM_EXTRAS; // world-space axes
}

void OpticsParser::absorption(const tinygltf::Value &ext, int mtype, float kappa[3]) const
{
    const std::string path = kMediumExt;
    const bool abs = ext.Has("absorption"), att = ext.Has("attenuation");
    if (abs && att) error(path, "give absorption or attenuation, not both");
    if (!abs && !att) return;
    // One value for all axes; uniaxial: [o, e]; biaxial: one per axis of "axes".
    const size_t n = mtype == GJ_MEDIUM_TYPE_UNIAXIAL ? 2 : mtype == GJ_MEDIUM_TYPE_BIAXIAL ? 3 : 1;
    auto per_axis = [&](const tinygltf::Value &v, const std::string &p, double out[3]) {
        if (v.IsNumber()) {
            out[0] = out[1] = out[2] = number(v, p);
        } else if (n > 1 && v.IsArray()) {
            double d[3];
            numbers(v, p, n, d);
            if (n == 2) { out[0] = out[1] = d[0]; out[2] = d[1]; }
            else { out[0] = d[0]; out[1] = d[1]; out[2] = d[2]; }
        } else {
            error(p, n == 1 ? "expected a number" : strf("expected a number or %zu numbers", n));
        }
        for (int k = 0; k < 3; ++k)
            if (out[k] < 0.0) error(p, "must be >= 0");
    };
    double v[3];
    if (abs) {
        per_axis(ext.Get("absorption"), path + ".absorption", v);
    } else {
        const std::string p = path + ".attenuation";
        const tinygltf::Value &a = object(ext.Get("attenuation"), p);
        members(a, p, {"per_m", "wavelength_nm"});
        if (!a.Has("per_m")) error(p, "missing required member 'per_m'");
        per_axis(a.Get("per_m"), p + ".per_m", v);
        double lam = required_number(a, p, "wavelength_nm");
        if (!(lam > 0.0)) error(p + ".wavelength_nm", "must be > 0");
        for (double &x : v) x = gj_kappa_from_attenuation(x, lam);
    }
    for (int k = 0; k < 3; ++k) kappa[k] = static_cast<float>(v[k]);
}

void OpticsParser::medium(const tinygltf::Value &ext, OpticsLocal &out) const
{
    const std::string path = kMediumExt;
    object(ext, path);
    gj_medium_desc &m = out.o.medium;
    const std::string kind = string(ext, path, "kind", nullptr);
    const bool local = local_space(ext, path);
    std::memset(&m, 0, sizeof m);
    m.kind = GJ_MEDIUM_PRINCIPAL;
    m.axes[0] = m.axes[4] = m.axes[8] = 1.0f;
    m.rot_lambda = 589.3f;
    auto need = [&](const char *key) -> const tinygltf::Value & {
        if (!ext.Has(key)) error(path, std::string("missing required member '") + key + "' (kind " + kind + ")");
        return ext.Get(key);
    };
    if (kind == "isotropic") {
        out.o.medium_type = GJ_MEDIUM_TYPE_ISOTROPIC;
        members(ext, path, {"kind", "space", "ior", "absorption", "attenuation", "rotatory_power", "circular_dichroism"});
        ior(need("ior"), path + ".ior", &m.model[0], m.coef[0]);
        for (int k = 1; k < 3; ++k) {
            m.model[k] = m.model[0];
            std::memcpy(m.coef[k], m.coef[0], sizeof m.coef[0]);
        }
    } else if (kind == "uniaxial") {
        out.o.medium_type = GJ_MEDIUM_TYPE_UNIAXIAL;
        members(ext, path, {"kind", "space", "n_o", "n_e", "optic_axis", "absorption", "attenuation",
                            "rotatory_power", "circular_dichroism"});
        ior(need("n_o"), path + ".n_o", &m.model[0], m.coef[0]);
        ior(need("n_e"), path + ".n_e", &m.model[2], m.coef[2]);
        m.model[1] = m.model[0];
        std::memcpy(m.coef[1], m.coef[0], sizeof m.coef[0]);
        axis(need("optic_axis"), path + ".optic_axis", &m.axes[6]); // row 2 = optic axis
        double c[3] = {m.axes[6], m.axes[7], m.axes[8]}, b0[3], b1[3];
        gj_optics_complete_basis(c, b0, b1);
        for (int k = 0; k < 3; ++k) {
            m.axes[k] = static_cast<float>(b0[k]);
            m.axes[3 + k] = static_cast<float>(b1[k]);
        }
    } else if (kind == "biaxial") {
        out.o.medium_type = GJ_MEDIUM_TYPE_BIAXIAL;
        members(ext, path, {"kind", "space", "indices", "axes", "absorption", "attenuation", "rotatory_power",
                            "circular_dichroism"});
        const tinygltf::Value &ind = need("indices");
        if (!ind.IsArray() || ind.ArrayLen() != 3) error(path + ".indices", "expected 3 indices");
        for (int k = 0; k < 3; ++k) ior(ind.Get(k), path + strf(".indices[%d]", k), &m.model[k], m.coef[k]);
        const tinygltf::Value &ax = need("axes");
        if (!ax.IsArray() || ax.ArrayLen() != 3) error(path + ".axes", "expected 3 axes of 3 numbers");
        double a[3][3];
        for (int r = 0; r < 3; ++r) numbers(ax.Get(r), path + strf(".axes[%d]", r), 3, a[r]);
        if (gj_optics_orthonormalize(a) != 0) error(path + ".axes", "degenerate (an axis of zero length, or not independent)");
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) m.axes[3 * r + k] = static_cast<float>(a[r][k]);
    } else if (kind == "raw") {
        out.o.medium_type = GJ_MEDIUM_TYPE_RAW;
        m.kind = GJ_MEDIUM_RAW;
        members(ext, path, {"kind", "space", "coefficients"});
        const std::string p = path + ".coefficients";
        const tinygltf::Value &c = object(need("coefficients"), p);
        static const char *const names[9] = {"g", "gq_xy", "gu_xy", "gv_xy", "gq_z", "gu_xz", "gv_xz", "gu_yz", "gv_yz"};
        for (const std::string &k : c.Keys()) {
            bool known = false;
            for (const char *n : names) known = known || k == n;
            if (!known) warn(p, "unknown member '" + k + "' ignored");
        }
        if (!c.Has("g")) error(p, "missing required member 'g'");
        for (int i = 0; i < 9; ++i) {
            if (!c.Has(names[i])) continue;
            double z[2];
            numbers(c.Get(names[i]), p + "." + names[i], 2, z);
            m.raw[2 * i] = static_cast<float>(z[0]);
            m.raw[2 * i + 1] = static_cast<float>(z[1]);
        }
        if (!(m.raw[0] > 0.0f)) error(p + ".g", "the real part (the mean index) must be > 0");
        if (m.raw[1] < 0.0f) error(p + ".g", "the imaginary part (absorption) must be >= 0");
        char e[256];
        if (gj_raw_coefficients_check(m.raw, e, sizeof e) != 0) error(p, e);
        // mean index for the boundary: Re g in every axis slot (media.h reads raw[0..1] for RAW)
        for (int k = 0; k < 3; ++k) m.coef[k][0] = m.raw[0];
    } else {
        error(path + ".kind", "unknown kind '" + kind + "' (expected \"isotropic\", \"uniaxial\", \"biaxial\" or \"raw\")");
    }
    if (m.kind == GJ_MEDIUM_PRINCIPAL) {
        absorption(ext, out.o.medium_type, m.kappa);
        if (ext.Has("rotatory_power")) {
            const std::string p = path + ".rotatory_power";
            const tinygltf::Value &r = object(ext.Get("rotatory_power"), p);
            members(r, p, {"deg_per_mm", "wavelength_nm"});
            const double dpm = required_number(r, p, "deg_per_mm");
            const double lam = number(r, p, "wavelength_nm", 589.3);
            if (!(lam > 0.0)) error(p + ".wavelength_nm", "must be > 0");
            m.rot_power = static_cast<float>(dpm * kPi / 180.0 * 1000.0); // rad per metre
            m.rot_lambda = static_cast<float>(lam);
        }
        if (ext.Has("circular_dichroism")) {
            const std::string p = path + ".circular_dichroism";
            const tinygltf::Value &c = object(ext.Get("circular_dichroism"), p);
            members(c, p, {"delta_kappa", "delta_attenuation_per_m", "wavelength_nm"});
            const bool dk = c.Has("delta_kappa"), da = c.Has("delta_attenuation_per_m");
            if (dk == da) error(p, "give exactly one of delta_kappa, delta_attenuation_per_m");
            double delta;
            if (dk) {
                delta = number(c.Get("delta_kappa"), p + ".delta_kappa");
            } else {
                const double lam = required_number(c, p, "wavelength_nm");
                if (!(lam > 0.0)) error(p + ".wavelength_nm", "must be > 0");
                delta = gj_kappa_from_attenuation(number(c.Get("delta_attenuation_per_m"), p + ".delta_attenuation_per_m"), lam);
            }
            m.circ_dichroism = static_cast<float>(0.5 * delta); // (kappa_L - kappa_R) / 2
            const double kmin = std::min(m.kappa[0], std::min(m.kappa[1], m.kappa[2]));
            if (std::fabs(m.circ_dichroism) > kmin)
                error(p, strf("|kappa_L - kappa_R|/2 = %g exceeds the mean absorption index %g (one circular "
                              "mode would gain energy); give absorption too",
                              std::fabs(0.5 * delta), kmin));
        }
    }
    out.o.flags |= GJ_OPTICS_MEDIUM;
    if (local && out.o.medium_type != GJ_MEDIUM_TYPE_ISOTROPIC) out.local_mask |= GJ_OPTICS_MEDIUM;
}

void OpticsParser::conductor(const tinygltf::Value &ext, OpticsLocal &out) const
{
    const std::string path = kConductorExt;
    object(ext, path);
    members(ext, path, {"metal", "n", "k"});
    gj_conductor &c = out.o.conductor;
    const bool named = ext.Has("metal"), nk = ext.Has("n") || ext.Has("k");
    if (named == nk) error(path, "give exactly one of 'metal' or 'n' and 'k'");
    if (named) {
        const std::string name = string(ext, path, "metal", nullptr);
        const int id = gj_metal_find(name.c_str());
        if (id < 0) {
            std::string known;
            for (int i = 0; i < gj_metal_count; ++i) {
                if (i) known += ", ";
                known += gj_metal_table[i].name;
                for (int a = 0; gj_metal_table[i].aliases[a]; ++a)
                    known += std::string(a ? "/" : " (") + gj_metal_table[i].aliases[a];
                if (gj_metal_table[i].aliases[0]) known += ")";
            }
            error(path + ".metal", "unknown metal '" + name + "' (known: " + known + ")");
        }
        c.kind = GJ_CONDUCTOR_TABULATED;
        c.metal = id;
        float n, k;
        gj_metal_ior(id, 550.0f, &n, &k); // for inspection only; the renderer reads the table
        c.n = n;
        c.k = k;
    } else {
        const double n = required_number(ext, path, "n"), k = required_number(ext, path, "k");
        if (!(n > 0.0)) error(path + ".n", strf("%g is not > 0", n));
        if (!(k >= 0.0)) error(path + ".k", strf("%g is not >= 0", k));
        c.kind = GJ_CONDUCTOR_CONSTANT;
        c.metal = -1;
        c.n = static_cast<float>(n);
        c.k = static_cast<float>(k);
    }
    out.o.flags |= GJ_OPTICS_CONDUCTOR;
}

void OpticsParser::emitter(const tinygltf::Value &ext, bool emissive, OpticsLocal &out) const
{
    const std::string path = kEmitterExt;
    object(ext, path);
    members(ext, path, {"type", "degree", "angle_deg", "ellipticity_deg", "handedness", "reference_axis", "space"});
    gj_emitter_polarization &e = out.o.emitter;
    const std::string type = string(ext, path, "type", nullptr);
    const bool local = local_space(ext, path);
    if (!emissive) warn(path, "the material has no emission");
    e.reference_axis[0] = 1.0f;
    e.reference_axis[1] = e.reference_axis[2] = 0.0f;
    if (ext.Has("reference_axis")) axis(ext.Get("reference_axis"), path + ".reference_axis", e.reference_axis);
    double degree = number(ext, path, "degree", type == "unpolarized" ? 0.0 : 1.0);
    if (!(degree >= 0.0 && degree <= 1.0)) error(path + ".degree", strf("%g is not in [0, 1]", degree));
    const double psi = number(ext, path, "angle_deg", 0.0) * kPi / 180.0;
    auto hand = [&]() -> double { // +1: left (S3 > 0), -1: right
        const std::string h = string(ext, path, "handedness", nullptr);
        if (h == "left") return 1.0;
        if (h == "right") return -1.0;
        error(path + ".handedness", "unknown value '" + h + "' (expected \"left\" or \"right\")");
    };
    double chi = 0.0;
    if (type == "unpolarized" || type == "linear")
        for (const char *k : {"handedness", "ellipticity_deg"})
            if (ext.Has(k)) warn(path, std::string(k) + " ignored for type " + type);
    if (type == "circular" && ext.Has("ellipticity_deg")) warn(path, "ellipticity_deg ignored for type circular");
    if (type == "unpolarized") {
        e.type = GJ_EMITTER_UNPOLARIZED;
        if (ext.Has("degree") && degree != 0.0) error(path + ".degree", "must be 0 (or absent) for type unpolarized");
        degree = 0.0;
    } else if (type == "linear") {
        e.type = GJ_EMITTER_LINEAR;
    } else if (type == "circular") {
        e.type = GJ_EMITTER_CIRCULAR;
        chi = hand() * 0.25 * kPi;
    } else if (type == "elliptical") {
        e.type = GJ_EMITTER_ELLIPTICAL;
        const double ell = required_number(ext, path, "ellipticity_deg");
        if (!(ell >= 0.0 && ell <= 45.0)) error(path + ".ellipticity_deg", strf("%g is not in [0, 45]", ell));
        chi = hand() * ell * kPi / 180.0;
    } else {
        error(path + ".type",
              "unknown type '" + type + "' (expected \"unpolarized\", \"linear\", \"circular\" or \"elliptical\")");
    }
    gj_stokes_from_ellipse(degree, psi, chi, e.stokes);
    out.o.flags |= GJ_OPTICS_EMITTER;
    if (local) out.local_mask |= GJ_OPTICS_EMITTER;
}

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

private:
    const tinygltf::Model &m_;
    std::string path_;

    std::vector<float> pos_, nrm_, uv0_, uv1_;
    std::vector<uint32_t> idx_;
    std::vector<int32_t> tri_mat_;
    std::vector<gj_material> mats_;
    std::vector<TextureOut> texs_;
    std::vector<gj_light> lights_;
    std::vector<gj_camera> cams_;
    int default_material_ = -1;
    std::vector<char> visited_;
    std::vector<OpticsLocal> optics_local_;         // per file material
    std::vector<std::vector<int>> optics_instances_; // per file material: the slots resolved for it
    int current_node_ = -1;

    void read_optics(size_t i, const tinygltf::Material &src, gj_material &mat);
    int optics_instance(int mat, const Mat4 &world, const double normal[3]);
    void resolve_unused_optics();

    void check_extensions();
    void read_materials();
    void read_textures();
    void visit(int node, const Mat4 &parent, int depth);
    void add_primitive(const Mat4 &world, int mesh, int prim);
    void add_camera(const Mat4 &world, int cam, int node);
    void add_light(const Mat4 &world, const tinygltf::Value &ext, int node);

    std::vector<double> read_accessor(int acc, int want_type, const std::string &ctx, bool check_finite) const;
    gj_texref texref(int index, int texcoord, const tinygltf::ExtensionMap &ext, const std::string &ctx);
    gj_texref texref_value(const tinygltf::Value &info, const std::string &ctx);
    gj_texref texref_transform(gj_texref t, const tinygltf::Value &tt, const std::string &ctx);
};

double num(const tinygltf::Value &obj, const char *key, double dflt)
{
    if (!obj.IsObject() || !obj.Has(key)) return dflt;
    const tinygltf::Value &v = obj.Get(key);
    if (!v.IsNumber()) return dflt;
    return v.GetNumberAsDouble();
}

// A JSON number used as an index or set number: an int, or `bad` when it is not a
// whole number in int range (the cast itself would be undefined behaviour).
int as_index(double v, int bad)
{
    if (!(v >= -2147483648.0 && v <= 2147483647.0) || v != std::floor(v)) return bad;
    return static_cast<int>(v);
}

// Reads an array of n numbers; returns false (leaving out unchanged) when absent.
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

void Loader::check_extensions()
{
    for (const std::string &e : m_.extensionsRequired) {
        if (!is_supported_extension(e)) fail("required extension '%s' is not supported", e.c_str());
    }
    for (const std::string &e : m_.extensionsUsed) {
        if (!is_supported_extension(e))
            warnings.push_back(strf("extension '%s' is used but not supported (ignored)", e.c_str()));
    }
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

void copy_name(char *dst, size_t n, const std::string &src)
{
    snprintf(dst, n, "%s", src.c_str());
}

// Cuts s to fit n bytes (with the NUL) without splitting a UTF-8 sequence.
bool copy_utf8_truncated(char *dst, size_t n, const std::string &s)
{
    size_t len = s.size();
    bool cut = false;
    if (len + 1 > n) {
        len = n - 1;
        while (len > 0 && (static_cast<unsigned char>(s[len]) & 0xC0) == 0x80) --len;
        cut = true;
    }
    memcpy(dst, s.data(), len);
    dst[len] = '\0';
    return cut;
}

void Loader::read_materials()
{
    for (size_t i = 0; i < m_.materials.size(); ++i) {
        const tinygltf::Material &src = m_.materials[i];
        const std::string ctx = strf("material %zu ('%s')", i, src.name.c_str());
        gj_material mat = gj_material_default();
        copy_name(mat.name, sizeof mat.name, src.name.empty() ? strf("material%zu", i) : src.name);

        const tinygltf::PbrMetallicRoughness &pbr = src.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() != 4) fail("%s: baseColorFactor needs 4 values", ctx.c_str());
        for (int k = 0; k < 4; ++k) mat.base_color[k] = static_cast<float>(pbr.baseColorFactor[k]);
        mat.metallic = static_cast<float>(pbr.metallicFactor);
        mat.roughness = static_cast<float>(pbr.roughnessFactor);
        mat.base_color_tex = texref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                    pbr.baseColorTexture.extensions, ctx + " baseColorTexture");
        mat.metallic_roughness_tex =
            texref(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                   pbr.metallicRoughnessTexture.extensions, ctx + " metallicRoughnessTexture");
        mat.normal_tex = texref(src.normalTexture.index, src.normalTexture.texCoord, src.normalTexture.extensions,
                                ctx + " normalTexture");
        mat.normal_scale = static_cast<float>(src.normalTexture.scale);
        mat.occlusion_tex = texref(src.occlusionTexture.index, src.occlusionTexture.texCoord,
                                   src.occlusionTexture.extensions, ctx + " occlusionTexture");
        mat.occlusion_strength = static_cast<float>(src.occlusionTexture.strength);
        mat.emissive_tex = texref(src.emissiveTexture.index, src.emissiveTexture.texCoord,
                                  src.emissiveTexture.extensions, ctx + " emissiveTexture");

        double emissive[3] = {0, 0, 0};
        if (!src.emissiveFactor.empty()) {
            if (src.emissiveFactor.size() != 3) fail("%s: emissiveFactor needs 3 values", ctx.c_str());
            for (int k = 0; k < 3; ++k) emissive[k] = src.emissiveFactor[k];
        }
        double strength = 1.0;
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_emissive_strength"))
            strength = num(*e, "emissiveStrength", 1.0);
        for (int k = 0; k < 3; ++k) mat.emissive[k] = static_cast<float>(emissive[k] * strength);

        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_specular")) {
            mat.specular = static_cast<float>(num(*e, "specularFactor", 1.0));
            double c[3] = {1, 1, 1};
            num_array(*e, "specularColorFactor", 3, c);
            for (int k = 0; k < 3; ++k) mat.specular_color[k] = static_cast<float>(c[k]);
            if (e->Has("specularTexture"))
                mat.specular_tex = texref_value(e->Get("specularTexture"), ctx + " specularTexture");
            if (e->Has("specularColorTexture"))
                mat.specular_color_tex = texref_value(e->Get("specularColorTexture"), ctx + " specularColorTexture");
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_ior"))
            mat.ior = static_cast<float>(num(*e, "ior", 1.5));
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_transmission")) {
            mat.transmission = static_cast<float>(num(*e, "transmissionFactor", 0.0));
            if (e->Has("transmissionTexture"))
                mat.transmission_tex = texref_value(e->Get("transmissionTexture"), ctx + " transmissionTexture");
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_volume")) {
            mat.thickness = static_cast<float>(num(*e, "thicknessFactor", 0.0));
            mat.attenuation_distance = static_cast<float>(num(*e, "attenuationDistance", INFINITY));
            double c[3] = {1, 1, 1};
            num_array(*e, "attenuationColor", 3, c);
            for (int k = 0; k < 3; ++k) mat.attenuation_color[k] = static_cast<float>(c[k]);
            if (e->Has("thicknessTexture"))
                mat.thickness_tex = texref_value(e->Get("thicknessTexture"), ctx + " thicknessTexture");
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_dispersion"))
            mat.dispersion = static_cast<float>(num(*e, "dispersion", 0.0));
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_iridescence")) {
            mat.iridescence = static_cast<float>(num(*e, "iridescenceFactor", 0.0));
            mat.iridescence_ior = static_cast<float>(num(*e, "iridescenceIor", 1.3));
            mat.iridescence_thickness[0] = static_cast<float>(num(*e, "iridescenceThicknessMinimum", 100.0));
            mat.iridescence_thickness[1] = static_cast<float>(num(*e, "iridescenceThicknessMaximum", 400.0));
            if (e->Has("iridescenceTexture"))
                mat.iridescence_tex = texref_value(e->Get("iridescenceTexture"), ctx + " iridescenceTexture");
            if (e->Has("iridescenceThicknessTexture"))
                mat.iridescence_thickness_tex =
                    texref_value(e->Get("iridescenceThicknessTexture"), ctx + " iridescenceThicknessTexture");
        }
        for (const auto &kv : src.extensions) {
            if (!is_supported_extension(kv.first))
                warnings.push_back(strf("%s: extension '%s' ignored", ctx.c_str(), kv.first.c_str()));
        }

        if (src.alphaMode == "OPAQUE") {
            mat.alpha_mode = GJ_ALPHA_OPAQUE;
        } else if (src.alphaMode == "MASK") {
            mat.alpha_mode = GJ_ALPHA_MASK;
        } else if (src.alphaMode == "BLEND") {
            mat.alpha_mode = GJ_ALPHA_BLEND;
        } else {
            fail("%s: unknown alphaMode '%s'", ctx.c_str(), src.alphaMode.c_str());
        }
        mat.alpha_cutoff = static_cast<float>(src.alphaCutoff);
        mat.double_sided = src.doubleSided ? 1 : 0;

        if (!src.extras_json_string.empty() && src.extras_json_string != "null") {
            if (copy_utf8_truncated(mat.extras_json, sizeof mat.extras_json, src.extras_json_string))
                warnings.push_back(strf("%s: extras JSON (%zu bytes) cut to %zu bytes", ctx.c_str(),
                                        src.extras_json_string.size(), strlen(mat.extras_json)));
        }

        // Every value the renderer reads must be a finite number (attenuation distance may be +inf).
        const float check[] = {mat.base_color[0], mat.base_color[1], mat.base_color[2], mat.base_color[3],
                               mat.metallic, mat.roughness, mat.emissive[0], mat.emissive[1], mat.emissive[2],
                               mat.specular, mat.specular_color[0], mat.specular_color[1],
                               mat.specular_color[2], mat.ior, mat.transmission, mat.dispersion,
                               mat.thickness, mat.iridescence, mat.iridescence_ior,
                               mat.iridescence_thickness[0], mat.iridescence_thickness[1], mat.alpha_cutoff};
        for (float v : check)
            if (!std::isfinite(v)) fail("%s: a material parameter is not finite", ctx.c_str());
        if (std::isnan(mat.attenuation_distance)) fail("%s: attenuationDistance is NaN", ctx.c_str());
        read_optics(i, src, mat);
        mats_.push_back(mat);
    }
}

// The vendor optics extensions of material i (and the bench scenes' extras), into
// optics_local_[i]; mat.optics gets the result when nothing depends on a node transform.
void Loader::read_optics(size_t i, const tinygltf::Material &src, gj_material &mat)
{
    const std::string mctx = strf("material %zu '%s'", i, src.name.c_str());
    OpticsParser parse(mctx, warnings);
    OpticsLocal ol;
    ol.o = gj_material_optics_none();
    const tinygltf::Value *element = find_ext(src.extensions, kElementExt);
    const tinygltf::Value *medium = find_ext(src.extensions, kMediumExt);
    const tinygltf::Value *conductor = find_ext(src.extensions, kConductorExt);
    const tinygltf::Value *emitter = find_ext(src.extensions, kEmitterExt);
    // tinygltf drops extension members that are not objects; the original JSON still names them.
    for (const char *name : {kElementExt, kMediumExt, kConductorExt, kEmitterExt}) {
        auto it = src.extensions.find(name);
        if ((it != src.extensions.end() && !it->second.IsObject()) ||
            (it == src.extensions.end() &&
             src.extensions_json_string.find(std::string("\"") + name + "\"") != std::string::npos))
            parse.error(name, "expected an object");
    }
    if (element) {
        parse.element(*element, ol);
        if (src.extras.IsObject() && (src.extras.Has("polarizer") || src.extras.Has("retarder")))
            parse.warn("extras", std::string("polarizer/retarder extras ignored (") + kElementExt + " given)");
    } else {
        parse.element_from_extras(src.extras, ol);
    }
    if (medium) parse.medium(*medium, ol);
    if (conductor) parse.conductor(*conductor, ol);
    const bool emissive = mat.emissive[0] > 0.0f || mat.emissive[1] > 0.0f || mat.emissive[2] > 0.0f;
    if (emitter) parse.emitter(*emitter, emissive, ol);

    const uint32_t f = ol.o.flags;
    if ((f & GJ_OPTICS_ELEMENT) && (f & GJ_OPTICS_MEDIUM))
        parse.error(kMediumExt, std::string("cannot be combined with ") +
                                    ((f & GJ_OPTICS_ELEMENT_FROM_EXTRAS) ? "a polarizer/retarder in extras" : kElementExt) +
                                    " (a sheet has no interior)");
    if ((f & GJ_OPTICS_ELEMENT) && (f & GJ_OPTICS_CONDUCTOR))
        parse.error(kConductorExt, std::string("cannot be combined with ") +
                                       ((f & GJ_OPTICS_ELEMENT_FROM_EXTRAS) ? "a polarizer/retarder in extras" : kElementExt));
    if ((f & GJ_OPTICS_MEDIUM) && (f & GJ_OPTICS_CONDUCTOR))
        parse.error(kConductorExt, std::string("cannot be combined with ") + kMediumExt + " (a metal has no interior)");

    // KHR_materials_volume (+ KHR_materials_ior, KHR_materials_dispersion) as an isotropic
    // dispersive medium; its absorption stays as attenuation_color / attenuation_distance
    // (kappa(lambda) = -ln(c(lambda)) lambda / (4 pi d), docs/extensions/GJPT_materials_medium.md).
    /* KHR_materials_volume describes the inside of a surface that transmits light: it
     * only applies together with KHR_materials_transmission (its spec), so an opaque
     * material with a volume (IridescenceSuzanne) stays opaque. */
    if (!(f & (GJ_OPTICS_MEDIUM | GJ_OPTICS_ELEMENT | GJ_OPTICS_CONDUCTOR)) &&
        find_ext(src.extensions, "KHR_materials_volume") && mat.thickness > 0.0f && mat.transmission > 0.0f) {
        gj_medium_desc &m = ol.o.medium;
        const int model = mat.dispersion > 0.0f ? GJ_IOR_ABBE : GJ_IOR_CONSTANT;
        for (int k = 0; k < 3; ++k) {
            m.model[k] = model;
            for (float &c : m.coef[k]) c = 0.0f;
            m.coef[k][0] = mat.ior;
            m.coef[k][1] = model == GJ_IOR_ABBE ? mat.dispersion : 0.0f;
            m.kappa[k] = 0.0f;
        }
        char e[256];
        if (gj_ior_check(model, m.coef[0], e, sizeof e) != 0) {
            warnings.push_back(mctx + ": KHR_materials_volume not mapped to a medium (KHR_materials_ior: " + e + ")");
        } else {
            ol.o.medium_type = GJ_MEDIUM_TYPE_ISOTROPIC;
            ol.o.flags |= GJ_OPTICS_MEDIUM | GJ_OPTICS_MEDIUM_FROM_KHR;
        }
    }

    if (!ol.per_instance()) {
        const double id[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        char e[256];
        if (gj_optics_resolve(&ol.o, 0, 0, id, nullptr, &mat.optics, e, sizeof e) != 0)
            fail("%s: %s", mctx.c_str(), e);
    }
    optics_local_.push_back(ol);
    optics_instances_.emplace_back();
}

// The material slot for file material `mat` drawn with world matrix `world` by a primitive
// whose mean geometric normal is `normal`: the first instance uses the material's own slot,
// later ones that resolve differently get a copy appended to mats_.
int Loader::optics_instance(int mat, const Mat4 &world, const double normal[3])
{
    const OpticsLocal &ol = optics_local_[mat];
    double lin[3][3];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) lin[r][c] = world[c * 4 + r];
    gj_material_optics res;
    char e[256];
    if (gj_optics_resolve(&ol.o, ol.local_mask, ol.default_qwp, lin, normal, &res, e, sizeof e) != 0)
        fail("material %d '%s': %s (node %d)", mat, m_.materials[mat].name.c_str(), e, current_node_);
    std::vector<int> &inst = optics_instances_[mat];
    for (int idx : inst)
        if (memcmp(&mats_[idx].optics, &res, sizeof res) == 0) return idx;
    if (inst.empty()) {
        mats_[mat].optics = res;
        inst.push_back(mat);
        return mat;
    }
    gj_material copy = mats_[mat];
    copy.optics = res;
    const std::string base = m_.materials[mat].name.empty() ? strf("material%d", mat) : m_.materials[mat].name;
    copy_name(copy.name, sizeof copy.name, strf("%s@node%d", base.c_str(), current_node_));
    const int idx = static_cast<int>(mats_.size());
    mats_.push_back(copy);
    inst.push_back(idx);
    return idx;
}

// File materials with node-dependent optics that no primitive uses: resolved as if drawn
// by a node with the identity transform (a circular polarizer about local +Z).
void Loader::resolve_unused_optics()
{
    const double id[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double z[3] = {0, 0, 1};
    for (size_t i = 0; i < optics_local_.size(); ++i) {
        const OpticsLocal &ol = optics_local_[i];
        if (!ol.per_instance() || !optics_instances_[i].empty()) continue;
        char e[256];
        if (gj_optics_resolve(&ol.o, ol.local_mask, ol.default_qwp, id, z, &mats_[i].optics, e, sizeof e) != 0)
            fail("material %zu '%s': %s", i, m_.materials[i].name.c_str(), e);
    }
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
            warnings.push_back(strf("texture %zu: no image source we can decode; using white", i));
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
        const size_t comps = (type == TINYGLTF_TYPE_VEC2) ? 2 : 3;
        if (dst.size() / comps != n)
            fail("accessor %d (%s of %s): count %zu differs from POSITION count %zu", ai, name, where.c_str(),
                 dst.size() / comps, n);
    };
    read_attr("NORMAL", TINYGLTF_TYPE_VEC3, N);
    read_attr("TEXCOORD_0", TINYGLTF_TYPE_VEC2, T0);
    read_attr("TEXCOORD_1", TINYGLTF_TYPE_VEC2, T1);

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

    int material = p.material;
    if (material >= static_cast<int>(mats_.size()))
        fail("%s: material %d out of range (%zu materials)", where.c_str(), material, mats_.size());
    if (material < 0) {
        if (default_material_ < 0) {
            default_material_ = static_cast<int>(mats_.size());
            mats_.push_back(gj_material_default());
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
    auto face_normal = [&](uint32_t a, uint32_t b, uint32_t c, double out[3]) {
        double e1[3], e2[3];
        for (int k = 0; k < 3; ++k) {
            e1[k] = wp[b * 3 + k] - wp[a * 3 + k];
            e2[k] = wp[c * 3 + k] - wp[a * 3 + k];
        }
        out[0] = e1[1] * e2[2] - e1[2] * e2[1];
        out[1] = e1[2] * e2[0] - e1[0] * e2[2];
        out[2] = e1[0] * e2[1] - e1[1] * e2[0];
    };
    if (flip)
        for (size_t t = 0; t + 2 < tris.size(); t += 3) std::swap(tris[t + 1], tris[t + 2]);

    // Optics with node-local axes: one material slot per distinct world result.
    const int file_material = material < static_cast<int>(optics_local_.size()) ? material : -1;
    if (file_material >= 0 && optics_local_[material].per_instance()) {
        double mean[3] = {0, 0, 0}, total = 0.0;
        for (size_t t = 0; t + 2 < tris.size(); t += 3) {
            double fn[3]; // |cross| = 2 * area: area weighting
            face_normal(tris[t], tris[t + 1], tris[t + 2], fn);
            for (int k = 0; k < 3; ++k) mean[k] += fn[k];
            total += std::sqrt(fn[0] * fn[0] + fn[1] * fn[1] + fn[2] * fn[2]);
        }
        // A sheet is (nearly) planar; a closed or strongly curved primitive has no one normal.
        if (!(std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]) >= 0.9 * total))
            mean[0] = mean[1] = mean[2] = 0.0;
        material = optics_instance(material, world, mean);
    }
    // A GJPT medium fills the inside of a closed surface: warn about open primitives
    // (edges matched by their world end points).
    if (file_material >= 0 &&
        (optics_local_[file_material].o.flags & (GJ_OPTICS_MEDIUM | GJ_OPTICS_MEDIUM_FROM_KHR)) == GJ_OPTICS_MEDIUM) {
        using Pt = std::array<float, 3>;
        auto pt = [&](uint32_t v) {
            return Pt{static_cast<float>(wp[v * 3]), static_cast<float>(wp[v * 3 + 1]), static_cast<float>(wp[v * 3 + 2])};
        };
        std::map<std::pair<Pt, Pt>, int> edges;
        for (size_t t = 0; t + 2 < tris.size(); t += 3)
            for (int k = 0; k < 3; ++k) {
                Pt a = pt(tris[t + k]), b = pt(tris[t + (k + 1) % 3]);
                if (b < a) std::swap(a, b);
                ++edges[{a, b}];
            }
        size_t open = 0;
        for (const auto &e : edges) open += e.second != 2;
        if (open)
            warnings.push_back(strf("%s: material %d '%s' has %s but the primitive is not closed (%zu edges not "
                                    "shared by exactly two triangles)",
                                    where.c_str(), material, mats_[material].name, kMediumExt, open));
    }

    const size_t base = pos_.size() / 3;
    const size_t ntri = tris.size() / 3;
    if (base + (N.empty() ? ntri * 3 : n) > 0xFFFFFFF0u) fail("%s: too many vertices in the scene", where.c_str());
    auto push_vertex = [&](size_t v, const double nrm[3]) {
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
            face_normal(tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2], fn);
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
            face_normal(tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2], fn);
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

template <typename T>
T *dup_array(const std::vector<T> &v)
{
    if (v.empty()) return nullptr;
    T *p = static_cast<T *>(malloc(v.size() * sizeof(T)));
    if (!p) throw std::bad_alloc();
    memcpy(p, v.data(), v.size() * sizeof(T));
    return p;
}

// Moves the results into the C struct (malloc'd arrays; gj_scene_free releases them).
void Loader::to_scene(gj_scene *s) const
{
    s->num_vertices = pos_.size() / 3;
    s->positions = dup_array(pos_);
    s->normals = dup_array(nrm_);
    s->texcoords0 = dup_array(uv0_);
    s->texcoords1 = dup_array(uv1_);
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
}

bool read_magic(const std::string &path, char magic[4], std::string &why)
{
    FILE *f = fopen(path.c_str(), "rb");
    if (!f) {
        why = strerror(errno);
        return false;
    }
    size_t got = fread(magic, 1, 4, f);
    fclose(f);
    if (got < 4) memset(magic + got, 0, 4 - got);
    return true;
}

} // namespace

extern "C" int gj_scene_load_gltf(const char *path, gj_scene *scene, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (!scene) return -1;
    memset(scene, 0, sizeof *scene);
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
        char magic[4];
        std::string why;
        if (!read_magic(path, magic, why)) return report("cannot open file (" + why + ")");
        tinygltf::Model model;
        tinygltf::TinyGLTF gltf;
        gltf.SetStoreOriginalJSONForExtrasAndExtensions(true);
        std::string terr, twarn;
        bool ok;
        if (memcmp(magic, "glTF", 4) == 0) ok = gltf.LoadBinaryFromFile(&model, &terr, &twarn, path);
        else ok = gltf.LoadASCIIFromFile(&model, &terr, &twarn, path);
        if (!ok) {
            std::string msg = one_line(terr);
            if (msg.empty()) msg = one_line(twarn);
            return report("glTF load failed: " + (msg.empty() ? std::string("unknown tinygltf error") : msg));
        }
        Loader loader(model, path);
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
        gj_scene_compute_bounds(scene);
        gj_scene_update_emissive(scene);
        char verr[512];
        if (gj_scene_validate(scene, verr, sizeof verr) != 0) {
            // verr already names the file.
            std::string msg = verr;
            const std::string prefix = std::string(shown) + ": ";
            if (msg.compare(0, prefix.size(), prefix) == 0) msg = msg.substr(prefix.size());
            return report(msg);
        }
        return 0;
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
