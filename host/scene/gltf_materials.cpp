// glTF materials -> gj_material: pbrMetallicRoughness, the normal, occlusion and emissive
// textures, alpha mode, extras, and the KHR_materials_* extensions (emissive_strength,
// specular, ior, transmission, volume, dispersion, iridescence, anisotropy, clearcoat, sheen, unlit,
// diffuse_transmission). The project's optics
// extensions of a material are read by optics_gltf.cpp (read_optics, called last).
#include "scene/gltf_internal.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace gj_gltf {

namespace {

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

// What gjpt does with a material extension (render --material-report): honoured, ignored or
// approximated, and how. The renderer's side of each is in host/device/ and docs/materials.md.
std::string extension_note(const std::string &e, const gj_material &mat)
{
    if (e == "KHR_materials_emissive_strength") return e + ": honoured (multiplies emissiveFactor)";
    if (e == "KHR_materials_ior") return e + ": honoured (the coat's and the glass's index)";
    const bool volume_glass = mat.transmission > 0.0f && (mat.optics.flags & GJ_OPTICS_MEDIUM_FROM_KHR);
    if (e == "KHR_materials_specular" && volume_glass)
        return e + ": honoured (on the coated base as without transmission; on the volume's interface "
                   "specularFactor x specularTexture A scales its reflectance and specularColorFactor x "
                   "specularColorTexture its F0 (glTF's Schlick curve, rising to 1 at grazing untinted), the "
                   "transmission taking the rest at each wavelength (kernels/materials/dielectric.h))";
    if (e == "KHR_materials_specular")
        return e + (mat.transmission > 0.0f && !(mat.thickness > 0.0f)
                        ? ": honoured (the coated base's coat and the thin-walled sheet's reflection: specularFactor x "
                          "specularTexture A scales them, the sheet's remainder transmitted; specularColorFactor x "
                          "specularColorTexture scales their F0 only)"
                    : mat.transmission > 0.0f
                        ? ": approximated: honoured on the coated base (specularFactor x specularTexture A scales the "
                          "coat, specularColorFactor x specularColorTexture its F0 only); the glass (transmission) "
                          "component with a volume ignores it"
                        : ": honoured (specularFactor x specularTexture A scales the coat's reflectance; "
                          "specularColorFactor x specularColorTexture scales its F0 only: the coat takes the index "
                          "of that F0, so the Fresnel still rises to 1 at grazing, untinted; F0 0 reflects nothing)");
    if (e == "KHR_materials_transmission") {
        if (!(mat.thickness > 0.0f) && mat.iridescence > 0.0f)
            return e + ": approximated: thin-walled (no volume) with a thin film: rendered as the one filmed "
                       "interface between its two sides (exact for ior 1, a soap film)";
        if (!(mat.thickness > 0.0f))
            return e + ": honoured (thin-walled, no volume: a sheet of index ior crossed without bending, its "
                       "internal reflections summed per polarization, the transmitted light tinted by the base colour "
                       "(kernels/materials/thin_dielectric.h))";
        if (volume_glass)
            return e + ": honoured (with KHR_materials_volume: the boundary of the volume's medium, a GGX dielectric "
                       "of the material's roughness between the media on its two sides; transmissionFactor x "
                       "transmissionTexture R the probability of it, the rest the opaque coated base; iridescence and "
                       "specular on the interface; the transmitted light tinted by the base colour at each crossing "
                       "(kernels/shade/volume_boundary.h))";
        return e + ": approximated: with a volume, transmissionFactor mixes in a refracting glass lobe (or the medium "
                   "boundary); the base colour does not tint it";
    }
    if (e == "KHR_materials_volume")
        return e + (mat.thickness > 0.0f && mat.transmission > 0.0f
                        ? ": approximated: attenuationColor / attenuationDistance become the interior medium's "
                          "absorption (ray-traced, not thicknessFactor); thicknessTexture is not used"
                        : (mat.transmission > 0.0f
                               ? ": honoured: thicknessFactor 0 is thin-walled (KHR_materials_transmission's sheet)"
                               : ": ignored: no transmission (KHR_materials_volume needs KHR_materials_transmission)"));
    if (e == "KHR_materials_dispersion") return e + ": honoured (the glass's index by the Abbe number about ior)";
    if (e == "KHR_materials_iridescence")
        return e + ": honoured (a thin film of iridescenceIor, iridescenceFactor as its weight, thickness from "
                   "min/max and iridescenceThicknessTexture); iridescenceTexture is not used";
    if (e == kElementExt || e == kMediumExt || e == kConductorExt || e == kEmitterExt)
        return e + ": honoured (docs/extensions/" + e + ".schema.json)";
    if (e == "KHR_materials_clearcoat")
        return e + ": honoured (a second dielectric interface, ior 1.5, GGX of clearcoatRoughness, over the whole "
                   "base; clearcoatTexture, clearcoatRoughnessTexture and clearcoatNormalTexture per hit)";
    if (e == "KHR_materials_sheen")
        return e + ": honoured (Charlie sheen, Estevez-Kulla visibility, the layer below albedo-scaled by "
                   "1 - max(sheenColor) E; sheenColorTexture and sheenRoughnessTexture per hit)";
    if (e == "KHR_materials_anisotropy")
        return e + (mat.anisotropy_strength > 0.0f
                        ? ": honoured (anisotropic GGX, alpha_t = mix(alpha, 1, strength^2) along the rotated "
                          "tangent; anisotropyTexture RG direction, B strength)"
                        : ": ignored: anisotropyStrength 0");
    if (e == "KHR_materials_unlit")
        return e + ": honoured (the base colour, texture and COLOR_0 included, is the surface's emitted radiance; it "
                   "scatters nothing, is not sampled as a light, and ignores emissiveFactor)";
    if (e == "KHR_materials_diffuse_transmission")
        return e + ": honoured (diffuseTransmissionFactor and ColorFactor: the coated base's Lambertian lobe "
                   "transmits with that probability, in that colour, under the same coat; diffuseTransmissionTexture A and "
                   "diffuseTransmissionColorTexture RGB scale them per hit)";
    if (e == "KHR_materials_pbrSpecularGlossiness")
        return e + ": ignored: the material's pbrMetallicRoughness is used";
    return e + ": ignored: its parameters are not read";
}

} // namespace

// One --material-report line for a texture slot of the material: which texture, its TEXCOORD set,
// KHR_texture_transform, and `use` (honoured, or ignored and why).
void Loader::note_texture(std::vector<std::string> &notes, const char *slot, const gj_texref &t, const char *use) const
{
    if (t.texture < 0) return;
    const float *m = t.transform;
    const bool xf = !(m[0] == 1.0f && m[1] == 0.0f && m[2] == 0.0f && m[3] == 0.0f && m[4] == 1.0f && m[5] == 0.0f);
    std::string name = static_cast<size_t>(t.texture) < texs_.size() ? texs_[t.texture].info.name : "";
    bool white = false;
    for (size_t w : white_textures_) white = white || w == static_cast<size_t>(t.texture);
    notes.push_back(strf("%s (texture %d '%s', TEXCOORD_%d%s): %s%s", slot, t.texture, name.c_str(), t.texcoord,
                         xf ? ", KHR_texture_transform" : "", use,
                         white ? " (but the texture has no decodable image: 1x1 white)" : ""));
}

void Loader::read_materials()
{
    for (size_t i = 0; i < m_.materials.size(); ++i) {
        const tinygltf::Material &src = m_.materials[i];
        const std::string ctx = strf("material %zu ('%s')", i, src.name.c_str());
        gj_material mat = gj_material_default();
        copy_name(mat.name, sizeof mat.name, src.name.empty() ? strf("material%zu", i) : src.name);
        // A textureInfo of the material (pbr, normal, occlusion, emissive).
        auto tex = [&](const auto &info, const char *name) {
            return texref(info.index, info.texCoord, info.extensions, ctx + " " + name);
        };
        // A textureInfo inside an extension object, when present.
        auto ext_tex = [&](const tinygltf::Value &ext, const char *key, gj_texref &out) {
            if (ext.Has(key)) out = texref_value(ext.Get(key), ctx + " " + key);
        };
        // An RGB factor of an extension, (1, 1, 1) when absent.
        auto ext_rgb = [](const tinygltf::Value &ext, const char *key, float out[3]) {
            double c[3] = {1, 1, 1};
            num_array(ext, key, 3, c);
            for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(c[k]);
        };

        const tinygltf::PbrMetallicRoughness &pbr = src.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() != 4) fail("%s: baseColorFactor needs 4 values", ctx.c_str());
        for (int k = 0; k < 4; ++k) mat.base_color[k] = static_cast<float>(pbr.baseColorFactor[k]);
        mat.metallic = static_cast<float>(pbr.metallicFactor);
        mat.roughness = static_cast<float>(pbr.roughnessFactor);
        mat.base_color_tex = tex(pbr.baseColorTexture, "baseColorTexture");
        mat.metallic_roughness_tex = tex(pbr.metallicRoughnessTexture, "metallicRoughnessTexture");
        mat.normal_tex = tex(src.normalTexture, "normalTexture");
        mat.normal_scale = static_cast<float>(src.normalTexture.scale);
        mat.occlusion_tex = tex(src.occlusionTexture, "occlusionTexture");
        mat.occlusion_strength = static_cast<float>(src.occlusionTexture.strength);
        mat.emissive_tex = tex(src.emissiveTexture, "emissiveTexture");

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
            ext_rgb(*e, "specularColorFactor", mat.specular_color);
            ext_tex(*e, "specularTexture", mat.specular_tex);
            ext_tex(*e, "specularColorTexture", mat.specular_color_tex);
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_ior"))
            mat.ior = static_cast<float>(num(*e, "ior", 1.5));
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_transmission")) {
            mat.transmission = static_cast<float>(num(*e, "transmissionFactor", 0.0));
            ext_tex(*e, "transmissionTexture", mat.transmission_tex);
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_volume")) {
            mat.thickness = static_cast<float>(num(*e, "thicknessFactor", 0.0));
            mat.attenuation_distance = static_cast<float>(num(*e, "attenuationDistance", INFINITY));
            ext_rgb(*e, "attenuationColor", mat.attenuation_color);
            ext_tex(*e, "thicknessTexture", mat.thickness_tex);
        }
        if (find_ext(src.extensions, "KHR_materials_unlit")) mat.unlit = 1;
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_diffuse_transmission")) {
            mat.diffuse_transmission = static_cast<float>(num(*e, "diffuseTransmissionFactor", 0.0));
            ext_rgb(*e, "diffuseTransmissionColorFactor", mat.diffuse_transmission_color);
            ext_tex(*e, "diffuseTransmissionTexture", mat.diffuse_transmission_tex);
            ext_tex(*e, "diffuseTransmissionColorTexture", mat.diffuse_transmission_color_tex);
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_dispersion"))
            mat.dispersion = static_cast<float>(num(*e, "dispersion", 0.0));
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_iridescence")) {
            mat.iridescence = static_cast<float>(num(*e, "iridescenceFactor", 0.0));
            mat.iridescence_ior = static_cast<float>(num(*e, "iridescenceIor", 1.3));
            mat.iridescence_thickness[0] = static_cast<float>(num(*e, "iridescenceThicknessMinimum", 100.0));
            mat.iridescence_thickness[1] = static_cast<float>(num(*e, "iridescenceThicknessMaximum", 400.0));
            ext_tex(*e, "iridescenceTexture", mat.iridescence_tex);
            ext_tex(*e, "iridescenceThicknessTexture", mat.iridescence_thickness_tex);
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_anisotropy")) {
            mat.anisotropy_strength = static_cast<float>(num(*e, "anisotropyStrength", 0.0));
            mat.anisotropy_rotation = static_cast<float>(num(*e, "anisotropyRotation", 0.0));
            ext_tex(*e, "anisotropyTexture", mat.anisotropy_tex);
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_clearcoat")) {
            mat.clearcoat = static_cast<float>(num(*e, "clearcoatFactor", 0.0));
            mat.clearcoat_roughness = static_cast<float>(num(*e, "clearcoatRoughnessFactor", 0.0));
            ext_tex(*e, "clearcoatTexture", mat.clearcoat_tex);
            ext_tex(*e, "clearcoatRoughnessTexture", mat.clearcoat_roughness_tex);
            ext_tex(*e, "clearcoatNormalTexture", mat.clearcoat_normal_tex);
            if (e->Has("clearcoatNormalTexture"))
                mat.clearcoat_normal_scale = static_cast<float>(num(e->Get("clearcoatNormalTexture"), "scale", 1.0));
        }
        if (const tinygltf::Value *e = find_ext(src.extensions, "KHR_materials_sheen")) {
            double c[3] = {0, 0, 0};
            num_array(*e, "sheenColorFactor", 3, c);
            for (int k = 0; k < 3; ++k) mat.sheen_color[k] = static_cast<float>(c[k]);
            mat.sheen_roughness = static_cast<float>(num(*e, "sheenRoughnessFactor", 0.0));
            ext_tex(*e, "sheenColorTexture", mat.sheen_color_tex);
            ext_tex(*e, "sheenRoughnessTexture", mat.sheen_roughness_tex);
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
                               mat.thickness, mat.iridescence, mat.iridescence_ior, mat.diffuse_transmission,
                               mat.diffuse_transmission_color[0], mat.diffuse_transmission_color[1],
                               mat.diffuse_transmission_color[2],
                               mat.iridescence_thickness[0], mat.iridescence_thickness[1], mat.alpha_cutoff,
                               mat.normal_scale, mat.anisotropy_strength, mat.anisotropy_rotation,
                               mat.clearcoat, mat.clearcoat_roughness, mat.clearcoat_normal_scale,
                               mat.sheen_color[0], mat.sheen_color[1], mat.sheen_color[2], mat.sheen_roughness};
        for (float v : check)
            if (!std::isfinite(v)) fail("%s: a material parameter is not finite", ctx.c_str());
        if (std::isnan(mat.attenuation_distance)) fail("%s: attenuationDistance is NaN", ctx.c_str());
        read_optics(i, src, mat);

        // What was honoured, ignored or approximated (render --material-report).
        std::vector<std::string> notes = {
            "pbrMetallicRoughness (baseColorFactor, metallicFactor, roughnessFactor): honoured"};
        for (const auto &kv : src.extensions) notes.push_back(extension_note(kv.first, mat));
        const bool emits = mat.emissive[0] > 0.0f || mat.emissive[1] > 0.0f || mat.emissive[2] > 0.0f;
        const char *unused = "ignored: read, not used by the renderer";
        note_texture(notes, "baseColorTexture", mat.base_color_tex, "honoured");
        note_texture(notes, "metallicRoughnessTexture", mat.metallic_roughness_tex, "honoured");
        note_texture(notes, "normalTexture", mat.normal_tex,
                     "honoured (tangent space: TANGENT, else generated; the normal bent toward the geometric one "
                     "where the mirror direction would go below the surface)");
        note_texture(notes, "anisotropyTexture", mat.anisotropy_tex,
                     mat.anisotropy_strength > 0.0f ? "honoured" : "ignored: anisotropyStrength 0");
        note_texture(notes, "occlusionTexture", mat.occlusion_tex,
                     "ignored on purpose: a path tracer computes occlusion itself (baked ambient occlusion would "
                     "darken it twice)");
        note_texture(notes, "emissiveTexture", mat.emissive_tex,
                     emits ? "honoured" : "ignored: emissiveFactor is 0");
        note_texture(notes, "transmissionTexture", mat.transmission_tex,
                     mat.transmission > 0.0f ? "honoured (R scales transmissionFactor per hit)"
                                             : "ignored: transmissionFactor is 0");
        note_texture(notes, "specularTexture", mat.specular_tex,
                     mat.specular > 0.0f ? "honoured (A scales specularFactor per hit)" : "ignored: specularFactor is 0");
        note_texture(notes, "specularColorTexture", mat.specular_color_tex,
                     mat.specular > 0.0f ? "honoured (RGB, sRGB, scales specularColorFactor per hit)"
                                         : "ignored: specularFactor is 0");
        note_texture(notes, "thicknessTexture", mat.thickness_tex,
                     "ignored on purpose: the path tracer measures the thickness by tracing the volume");
        note_texture(notes, "diffuseTransmissionTexture", mat.diffuse_transmission_tex,
                     mat.diffuse_transmission > 0.0f ? "honoured (A scales diffuseTransmissionFactor per hit)"
                                                     : "ignored: diffuseTransmissionFactor is 0");
        note_texture(notes, "diffuseTransmissionColorTexture", mat.diffuse_transmission_color_tex,
                     mat.diffuse_transmission > 0.0f
                         ? "honoured (RGB, sRGB, scales diffuseTransmissionColorFactor per hit)"
                         : "ignored: diffuseTransmissionFactor is 0");
        note_texture(notes, "iridescenceTexture", mat.iridescence_tex, unused);
        note_texture(notes, "iridescenceThicknessTexture", mat.iridescence_thickness_tex, "honoured");
        note_texture(notes, "clearcoatTexture", mat.clearcoat_tex, "honoured");
        note_texture(notes, "clearcoatRoughnessTexture", mat.clearcoat_roughness_tex, "honoured");
        note_texture(notes, "clearcoatNormalTexture", mat.clearcoat_normal_tex,
                     mat.clearcoat > 0.0f ? "honoured (the coat's own shading normal, tangent space as normalTexture; "
                                            "the base keeps its normalTexture)"
                                          : "ignored: clearcoatFactor is 0");
        note_texture(notes, "sheenColorTexture", mat.sheen_color_tex, "honoured");
        note_texture(notes, "sheenRoughnessTexture", mat.sheen_roughness_tex, "honoured");
        int uv_sets[2];
        if (int nsets = gj_material_uv_sets(&mat, uv_sets); nsets > 2)
            notes.push_back(strf("TEXCOORD sets: approximated: its textures use %d distinct sets; the renderer carries "
                                 "two per material (TEXCOORD_%d, TEXCOORD_%d) and reads the others as TEXCOORD_%d",
                                 nsets, uv_sets[0], uv_sets[1], uv_sets[0]));
        if (mat.alpha_mode == GJ_ALPHA_BLEND)
            notes.push_back("alphaMode BLEND: honoured (stochastic transparency: the surface is there with probability "
                            "alpha, camera and extension rays pass it otherwise; shadow rays pass 1 - alpha of the light)");
        else if (mat.alpha_mode == GJ_ALPHA_MASK)
            notes.push_back(strf("alphaMode MASK: honoured (cut-out below alphaCutoff %g)", mat.alpha_cutoff));
        if (mat.optics.flags & GJ_OPTICS_ELEMENT_FROM_EXTRAS)
            notes.push_back("extras: honoured (the benchmark scenes' polarizer / retarder parameters)");
        mats_.push_back(mat);
        notes_.push_back(std::move(notes));
    }
}

} // namespace gj_gltf
