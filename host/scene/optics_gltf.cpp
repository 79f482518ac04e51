// The project's glTF extensions for polarization optics (docs/extensions/GJPT_*.md) and the
// bench scenes' polarizer / retarder extras -> gj_material_optics (host/scene/optics.h, whose
// plain-C side, optics.c, holds the conversions and checks), the mapping of
// KHR_materials_volume (+ior, +dispersion) onto an isotropic medium, and the resolution of
// node-local axes per drawing node.
//
// Every member is checked for its JSON type and range; a problem is one error line
// "material 2 'calcite': GJPT_materials_medium.optic_axis: expected 3 numbers", an unknown
// member a warning.
#include "scene/gltf_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

extern "C" {
#include "spectral/metals.h"
#include "scene/optics.h"
#include "scene/optics_schema.h"
}

namespace gj_gltf {

namespace {

const double kPi = 3.14159265358979323846;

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
    // o[key], which must be there.
    const tinygltf::Value &required(const tinygltf::Value &o, const std::string &path, const char *key) const
    {
        if (!o.Has(key)) error(path, std::string("missing required member '") + key + "'");
        return o.Get(key);
    }
    double required_number(const tinygltf::Value &o, const std::string &path, const char *key) const
    {
        return number(required(o, path, key), path + "." + key);
    }
    // o[key] as a string; dflt when absent, required when dflt is null.
    std::string string(const tinygltf::Value &o, const std::string &path, const char *key, const char *dflt) const
    {
        if (!o.Has(key) && dflt) return dflt;
        const tinygltf::Value &v = required(o, path, key);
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
    // A medium's nesting priority: an integer in [-1000000, 1000000].
    int32_t priority(const tinygltf::Value &v, const std::string &path) const
    {
        const double d = number(v, path);
        if (d != std::floor(d) || std::fabs(d) > 1e6) error(path, strf("expected an integer in [-1000000, 1000000], got %g", d));
        return static_cast<int32_t>(d);
    }
    // A direction: 3 numbers, not all zero.
    void axis(const tinygltf::Value &v, const std::string &path, float out[3]) const
    {
        double d[3];
        numbers(v, path, 3, d);
        if (gj_optics_normalize(d) != 0) error(path, "axis has zero length");
        for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(d[k]);
    }
    void required_axis(const tinygltf::Value &o, const std::string &path, const char *key, float out[3]) const
    {
        axis(required(o, path, key), path + "." + key, out);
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
                const tinygltf::Value &bv = required(m, sub, "B"), &cv = required(m, sub, "C");
                double b[3], c[3];
                numbers(bv, sub + ".B", 3, b);
                numbers(cv, sub + ".C", 3, c);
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

    // "scattering": sigma_s (1/m, constant or a power law from a wavelength) and the phase model.
    void scattering(const tinygltf::Value &ext, gj_medium_desc &m) const;
    // kappa per principal axis from "absorption" (kappa) or "attenuation" (1/m at a wavelength).
    void absorption(const tinygltf::Value &ext, int mtype, float kappa[3]) const;
    // "transmittance": the intensity transmittance in (0, 1], 1 when absent.
    double transmittance(const tinygltf::Value &o, const std::string &path) const
    {
        const double t = number(o, path, "transmittance", 1.0);
        if (!(t > 0.0 && t <= 1.0)) error(path + ".transmittance", strf("%g is not in (0, 1]", t));
        return t;
    }
    // A polarizer's amplitude transmittances from "transmittance" and "extinction_ratio".
    void polarizer_strength(const tinygltf::Value &o, const std::string &path, gj_optical_element &e) const
    {
        const double t = transmittance(o, path);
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
        required_axis(ext, path, "transmission_axis", e.axis);
        polarizer_strength(ext, path, e);
    } else if (type == "retarder") {
        e.type = GJ_ELEMENT_RETARDER;
        members(ext, path, {"type", "space", "fast_axis", "transmittance", "retardance_deg", "retardance_waves",
                            "design_wavelength_nm", "off_axis"});
        required_axis(ext, path, "fast_axis", e.axis);
        retardance(true, 0.0);
        const std::string off = string(ext, path, "off_axis", "none");
        if (off == "mitsuba") e.off_axis = GJ_OFF_AXIS_MITSUBA;
        else if (off != "none") error(path + ".off_axis", "unknown value '" + off + "' (expected \"none\" or \"mitsuba\")");
        e.t_pass = e.t_block = static_cast<float>(std::sqrt(transmittance(ext, path)));
    } else if (type == "circular_polarizer") {
        e.type = GJ_ELEMENT_CIRCULAR_POLARIZER;
        out.needs_normal = true;
        members(ext, path, {"type", "space", "transmission_axis", "fast_axis", "transmittance", "extinction_ratio",
                            "retardance_deg", "retardance_waves", "design_wavelength_nm"});
        required_axis(ext, path, "transmission_axis", e.axis);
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
        e.t_pass = e.t_block = static_cast<float>(std::sqrt(transmittance(r, path)));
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
        per_axis(required(a, p, "per_m"), p + ".per_m", v);
        double lam = required_number(a, p, "wavelength_nm");
        if (!(lam > 0.0)) error(p + ".wavelength_nm", "must be > 0");
        for (double &x : v) x = gj_kappa_from_attenuation(x, lam);
    }
    for (int k = 0; k < 3; ++k) kappa[k] = static_cast<float>(v[k]);
}

void OpticsParser::scattering(const tinygltf::Value &ext, gj_medium_desc &m) const
{
    if (!ext.Has("scattering")) return;
    const std::string p = std::string(kMediumExt) + ".scattering";
    const tinygltf::Value &sc = object(ext.Get("scattering"), p);
    members(sc, p, {"per_m", "wavelength_nm", "exponent", "phase", "g"});
    const double sigma = required_number(sc, p, "per_m");
    if (!(sigma >= 0.0)) error(p + ".per_m", strf("%g is not >= 0 (the scattering coefficient, 1/m)", sigma));
    const bool has_lam = sc.Has("wavelength_nm"), has_exp = sc.Has("exponent");
    if (has_lam != has_exp)
        error(p, has_exp ? "exponent needs wavelength_nm (sigma_s = per_m (wavelength_nm / lambda)^exponent)"
                         : "wavelength_nm without exponent (a constant needs neither; 4 is Rayleigh's 1/lambda^4)");
    double lam = 550.0, ex = 0.0;
    if (has_exp) {
        lam = number(sc.Get("wavelength_nm"), p + ".wavelength_nm");
        if (!(lam > 0.0)) error(p + ".wavelength_nm", "must be > 0");
        ex = number(sc.Get("exponent"), p + ".exponent");
        if (!(std::fabs(ex) <= 10.0)) error(p + ".exponent", strf("%g is not in [-10, 10]", ex));
    }
    const std::string phase = string(sc, p, "phase", nullptr);
    double g = 0.0;
    if (phase == "rayleigh") {
        m.phase = GJ_PHASE_RAYLEIGH;
    } else if (phase == "isotropic") {
        m.phase = GJ_PHASE_ISOTROPIC;
    } else if (phase == "henyey_greenstein") {
        m.phase = GJ_PHASE_HG;
        g = required_number(sc, p, "g");
        if (!(g > -1.0 && g < 1.0)) error(p + ".g", strf("%g is not in (-1, 1) (the mean cosine of the scattering angle)", g));
    } else {
        error(p + ".phase", "unknown phase '" + phase + "' (expected \"rayleigh\", \"isotropic\" or \"henyey_greenstein\")");
    }
    if (m.phase != GJ_PHASE_HG && sc.Has("g")) warn(p + ".g", "ignored (only henyey_greenstein has g)");
    m.scat[0] = static_cast<float>(sigma);
    m.scat[1] = static_cast<float>(lam);
    m.scat[2] = static_cast<float>(ex);
    m.scat[3] = static_cast<float>(g);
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
        members(ext, path, {"kind", "space", "priority", "ior", "absorption", "attenuation", "rotatory_power",
                            "circular_dichroism", "scattering"});
        ior(need("ior"), path + ".ior", &m.model[0], m.coef[0]);
        for (int k = 1; k < 3; ++k) {
            m.model[k] = m.model[0];
            std::memcpy(m.coef[k], m.coef[0], sizeof m.coef[0]);
        }
    } else if (kind == "uniaxial") {
        out.o.medium_type = GJ_MEDIUM_TYPE_UNIAXIAL;
        members(ext, path, {"kind", "space", "priority", "double_refraction", "n_o", "n_e", "optic_axis", "absorption", "attenuation",
                            "rotatory_power", "circular_dichroism", "scattering"});
        ior(need("n_o"), path + ".n_o", &m.model[0], m.coef[0]);
        ior(need("n_e"), path + ".n_e", &m.model[2], m.coef[2]);
        m.model[1] = m.model[0];
        std::memcpy(m.coef[1], m.coef[0], sizeof m.coef[0]);
        axis(need("optic_axis"), path + ".optic_axis", &m.axes[6]); // row 2 = optic axis
        if (ext.Has("double_refraction")) {
            const tinygltf::Value &b = ext.Get("double_refraction");
            if (!b.IsBool()) error(path + ".double_refraction", std::string("expected true or false, got ") + json_type_name(b));
            out.o.double_refraction = b.Get<bool>() ? 1 : 0;
        }
        double c[3] = {m.axes[6], m.axes[7], m.axes[8]}, b0[3], b1[3];
        gj_optics_complete_basis(c, b0, b1);
        for (int k = 0; k < 3; ++k) {
            m.axes[k] = static_cast<float>(b0[k]);
            m.axes[3 + k] = static_cast<float>(b1[k]);
        }
    } else if (kind == "biaxial") {
        out.o.medium_type = GJ_MEDIUM_TYPE_BIAXIAL;
        members(ext, path, {"kind", "space", "priority", "double_refraction", "indices", "axes", "absorption", "attenuation",
                            "rotatory_power", "circular_dichroism", "scattering"});
        if (ext.Has("double_refraction")) {
            const tinygltf::Value &b = ext.Get("double_refraction");
            if (!b.IsBool()) error(path + ".double_refraction", std::string("expected true or false, got ") + json_type_name(b));
            out.o.double_refraction = b.Get<bool>() ? 1 : 0;
        }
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
        members(ext, path, {"kind", "space", "priority", "coefficients", "scattering"});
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
    scattering(ext, m);
    if (ext.Has("priority")) out.o.medium_priority = priority(ext.Get("priority"), path + ".priority");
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

} // namespace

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

    // Then the extension objects against their JSON Schemas (docs/extensions/, embedded): the
    // structure the checks above do not look at (optics_schema.h).
    if (element || medium || conductor || emitter) {
        char e[512];
        if (gj_optics_schema_check(src.extensions_json_string.c_str(), e, sizeof e) != 0)
            fail("%s: %s", mctx.c_str(), e);
    }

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
    // A medium's nesting priority from the material's extras (for KHR_materials_volume media,
    // which have no field for it; GJPT_materials_medium.priority wins).
    if ((ol.o.flags & GJ_OPTICS_MEDIUM) && src.extras.IsObject() && src.extras.Has("gjpt_medium_priority")) {
        if (medium && medium->Has("priority"))
            parse.warn("extras.gjpt_medium_priority", std::string("ignored (") + kMediumExt + ".priority given)");
        else
            ol.o.medium_priority = parse.priority(src.extras.Get("gjpt_medium_priority"), "extras.gjpt_medium_priority");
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

// The material slot for a primitive of file material `material` (or the default material)
// drawn with world matrix `world`, its world positions wp and triangles tris: materials with
// node-local optics get one slot per distinct world result, and a GJPT medium on a primitive
// that is not closed is a warning.
int Loader::primitive_optics(int material, const Mat4 &world, const std::vector<double> &wp,
                             const std::vector<uint32_t> &tris, const std::string &where)
{
    // Optics with node-local axes: one material slot per distinct world result.
    const int file_material = material < static_cast<int>(optics_local_.size()) ? material : -1;
    if (file_material >= 0 && optics_local_[material].per_instance()) {
        double mean[3] = {0, 0, 0}, total = 0.0;
        for (size_t t = 0; t + 2 < tris.size(); t += 3) {
            double fn[3]; // |cross| = 2 * area: area weighting
            face_normal(wp, tris[t], tris[t + 1], tris[t + 2], fn);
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
    return material;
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
    notes_.push_back(notes_[mat]);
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

} // namespace gj_gltf
