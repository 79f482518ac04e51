/* Polarization-aware surface scattering: the BSDF API the integrator calls (PHYSICS.md
 * sections 2-3). Every lobe is a scalar part (microfacet D, G, Jacobians, cosines, pdfs,
 * base albedo) times a 3x3 complex Jones matrix J in the compact "interface form"
 *
 *     J = a_s s s^T + a_p p_out p_in^T          (gj_jones_iface)
 *
 * with s the unit normal of the plane of incidence (of the microfacet for rough surfaces),
 * p_in = d_in x s for the light's travel direction d_in = -wi, p_out = w_out x s. Every
 * matrix here has that form (reflection, radiance-normalised transmission, thin-film stacks,
 * the coat's exit/entry diattenuators, where p_in = p_out = p), which is exactly what
 * kernels/shade/jones_update.h gj_T_times_iface consumes (T J from T s and T p_out);
 * gj_jones_iface_matrix() builds the full cmat3 for code that wants it.
 *
 * Directions (world space, unit): wo points from the vertex toward the camera, wi toward
 * the light side. J maps the field ARRIVING along -wi to the field LEAVING along wo, so the
 * path update is T <- T * J.
 *
 * Normals: n (shading) and ng (geometric) both on the FRONT side of the surface (the side
 * the mesh's winding / the glTF normal points to; do not flip them toward wo). The BSDF
 * decides the side from sign(dot(wo, ng)): opaque materials are two-sided (seen from the
 * back they are the same material), a dielectric's back side is its inside (index ior,
 * outside index 1; inside a medium gj_bsdf_outside_index makes every index relative to the
 * medium's, bsdf_impl.h). If the shading normal is below wo's horizon the
 * geometric normal is used instead.
 *
 * Precision: written in `real`, but uses the float helpers of sampling/warp.h and
 * materials/ggx.h, so it is float-build only (the renderer's build).
 *
 * ------------------------------------------------------------------------------------
 * USAGE (one vertex, wavelength lambda):
 *
 *   gj_bsdf b = gj_bsdf_setup(&recs[mat], metal_nk, lambda, rho, film_t, u_select);
 *       rho      base-colour reflectance at lambda (texture x factor, uplifted);
 *       film_t   iridescence thickness texture value in [0, 1] (1 when untextured);
 *       u_select a uniform number: picks ONE component of the glTF mix (conductor with
 *                probability metallic, glass with (1-metallic) transmission, else the
 *                coated diffuse; then the thin film with probability irid_factor). Use the
 *                same b for NEE and for BSDF sampling at this vertex: conditioned on the
 *                choice both are unbiased for that component, so their expectation is the
 *                linear glTF mix (an incoherent mixture of the components' coherencies).
 *
 *                Then, per wo, the clearcoat's and the sheen's lobes or the base (clearcoat_layer.h),
 *                from what is left of u_select (b.u_layer).
 *
 *   Textured clearcoat / sheen: gj_bsdf_set_layers(&b, cc, cc_alpha, sheen, sheen_max, sheen_r)
 *       after the setup (clearcoat_layer.h; the setup calls it with the record's factors).
 *
 *   Textured metallic / roughness (glTF metallicRoughnessTexture):
 *   gj_bsdf b = gj_bsdf_setup_mr(&recs[mat], metal_nk, lambda, rho, film_t, metallic, alpha, u_select);
 *       the same with the per-hit conductor probability `metallic` and GGX `alpha` in place
 *       of recs[mat].metallic and .alpha (gj_bsdf_setup is this with those two).
 *
 *   KHR_materials_clearcoat clearcoatNormalTexture: gj_bsdf_set_coat_normal(&b, n_coat) after the
 *       setup: the coat's lobe (and its selection probability at wo) about n_coat, the base's lobes
 *       about the n given to eval / sample (clearcoat_layer.h).
 *
 *   KHR_materials_anisotropy: gj_bsdf_set_anisotropy(&b, strength, dir) after the setup:
 *       alpha_t = mix(alpha, 1, strength^2) along the world direction dir (projected onto the
 *       shading normal's plane), alpha_b = alpha along n x dir (materials/anisotropic_ggx.h);
 *       strength 0 leaves b isotropic (bit-identical lobes).
 *
 *   NEE:  gj_bsdf_value v = gj_bsdf_eval(&b, n, ng, wo, wi);   (v.flags == 0: nothing)
 *         contributions are per lobe (see below); MIS weights per lobe with v.pdf_jones /
 *         v.pdf_depol (each already includes the lobe-selection probability), as today.
 *         gj_bsdf_has_smooth_only(&b) says NEE is useless (all lobes delta). For a dielectric
 *         (b.kind == GJ_BSDF_DIELECTRIC) lights behind the surface count too (transmission):
 *         do not reject dot(wi, ng) < 0 there; eval rejects what the geometry forbids.
 *
 *   BSDF sampling: gj_bsdf_sampled r = gj_bsdf_sample(&b, n, ng, wo, u_lobe, u1, u2);
 *         u_lobe picks the lobe (reflect/refract, specular/diffuse), (u1, u2) the direction
 *         (the diffuse lobe uses them exactly as shade.cl's Lambert lobe does today);
 *         r.flags & GJ_BSDF_ABSORBED: the path ends (no valid direction).
 *         r.pdf is the solid-angle pdf including the lobe choice (DELTA: the discrete
 *         probability, do not MIS); r.eta = n(wi side)/n(wo side) when TRANSMISSION
 *         (the path changes medium: inside <-> outside of the dielectric), else 1.
 *
 * PATH-STATE UPDATE for a sampled lobe (T, w, stokes_sensor of PHYSICS.md section 2):
 *   Jones lobe (no DEPOLARIZING flag):  T <- T * J;  w <- w * r.weight.
 *   DEPOLARIZING lobe (coated diffuse):  the diffuse base sits between the coat's exit
 *     diattenuator J (= J_exit, transverse to wo) and its entry diattenuator J_enter
 *     (transverse to wi):
 *       1. T <- T * J_exit                 (skip when GJ_BSDF_BARE_BASE: J_exit = I)
 *       2. the depolarizing rule with w_o = wo and this T:
 *            first depolarizing vertex: stokes_sensor = Stokes(T P(wo) T^H / 2), DEPOLARIZED;
 *            later ones:                w <- w * ||T P(wo)||_F^2 / 2;
 *          (J_exit P(wo) = J_exit, so that is Stokes(T_old J_exit J_exit^H T_old^H / 2).)
 *       3. T <- J_enter                    (GJ_BSDF_BARE_BASE: T <- I, as today)
 *       4. w <- w * r.weight               (= rho cos/pdf / lobe probability / (1 - spec_k E_avg),
 *                                           coated_diffuse.h; no Fresnel in it)
 *     At the emitter later, trace(T C_e T^H) then contains J_enter's transmission
 *     |a_s|^2, |a_p|^2 of the light entering the coat (PHYSICS.md's emitter rule unchanged).
 *   NEE (v from gj_bsdf_eval, light coherency C_e along -wi, light pdf p_l):
 *     Jones lobe  (v.flags & GJ_BSDF_LOBE_JONES): T' = T * v.J, contribution
 *        v.value_jones * mis(p_l, v.pdf_jones) / p_l * [Stokes(T' C_e T'^H) before any
 *        depolarization | w trace(T' C_e T'^H) stokes_sensor after];
 *     depolarizing lobe (v.flags & GJ_BSDF_LOBE_DEPOL): anchor = the depolarizing rule
 *        applied to T * v.J_exit (steps 1-2 above, without changing the state), then
 *        contribution anchor * v.value_depol * trace(v.J_enter C_e v.J_enter^H)
 *        * mis(p_l, v.pdf_depol) / p_l (GJ_BSDF_BARE_BASE: J's are identities).
 *     For unpolarized light C_e = L P(wi)/2 and trace(J_enter C_e J_enter^H) =
 *     L (|a_s|^2 + |a_p|^2)/2 = L * v.t_enter (given).
 *
 * ESTIMATORS (why they are unbiased): at an interface the path cannot know the intensity of
 * its own field (a backward tracer carries T, not E), so reflection vs refraction is chosen
 * with the unpolarized probability P_r = (|r_s|^2 + |r_p|^2)/2 (P_t = 1 - P_r) computed from
 * wo's side, and the FULL amplitudes go into J while the weight is 1/P. The expected
 * coherency is then P_r (J_r C J_r^H / P_r) + P_t (J_t C J_t^H s / P_t) = J_r C J_r^H +
 * J_t C J_t^H s exactly, for any polarization of C: the selection only needs P > 0
 * wherever the amplitude is non-zero. Radiance transport: the transmitted radiance carries
 * s = (n_wo / n_wi)^2 (pbrt-v4's 1/eta^2 in TransportMode::Radiance: radiance grows entering
 * the denser medium); it is in the weight. An importance (light) tracer would drop it.
 * ------------------------------------------------------------------------------------ */
#ifndef GJ_MATERIALS_BSDF_H
#define GJ_MATERIALS_BSDF_H

#include "sampling/warp.h"
#include "math/cmat3.h"
#include "optics/fresnel.h"   /* gj_jones_iface */
#include "materials/bsdf_gpu.h"

/* Flags of a sampled lobe (gj_bsdf_sampled.flags). */
#define GJ_BSDF_DELTA 1u          /* Dirac lobe: pdf is a discrete probability, no MIS */
#define GJ_BSDF_TRANSMISSION 2u   /* wi is on the other side of the surface: the medium changes */
#define GJ_BSDF_DEPOLARIZING 4u   /* coated diffuse base: J = J_exit, J_enter valid, see above */
#define GJ_BSDF_BARE_BASE 8u      /* with DEPOLARIZING: no coat, J_exit = J_enter = identity */
#define GJ_BSDF_ABSORBED 16u      /* no valid direction: end the path */

/* Lobes present in gj_bsdf_value.flags. */
#define GJ_BSDF_LOBE_JONES 1u
#define GJ_BSDF_LOBE_DEPOL 2u
/* (GJ_BSDF_BARE_BASE may be set in gj_bsdf_value.flags too.) */

/* Interfaces with alpha below this are smooth (delta). glTF roughness 0 gives 1e-3. */
#define GJ_BSDF_SMOOTH_ALPHA R(2e-3)

/* The component chosen by gj_bsdf_setup. */
#define GJ_BSDF_COATED_DIFFUSE 0
#define GJ_BSDF_DIELECTRIC 1
#define GJ_BSDF_CONDUCTOR 2

/* gj_bsdf.thin */
#define GJ_DIELECTRIC_THIN 1
#define GJ_DIELECTRIC_VOLUME 2

/* One vertex's material at one wavelength (after the component choice). */
typedef struct gj_bsdf {
    int kind;        /* GJ_BSDF_COATED_DIFFUSE / DIELECTRIC / CONDUCTOR */
    int film;        /* 1: the interface is the thin-film stack (KHR_materials_iridescence) */
    real alpha;      /* GGX alpha (alpha_b of an anisotropic lobe: along the bitangent); < GJ_BSDF_SMOOTH_ALPHA: smooth */
    real alpha_t;    /* GGX alpha along the anisotropy direction aniso_t (= alpha: isotropic, aniso_t unused) */
    float3 aniso_t;  /* KHR_materials_anisotropy: the direction (world) of alpha_t, gj_bsdf_set_anisotropy */
    real lambda;     /* nm */
    real ior;        /* dielectric index (glass, coat) at lambda, outside = 1 */
    cplx n_metal;    /* conductor complex index at lambda */
    real rho;        /* diffuse base reflectance */
    real spec_k;     /* coat reflectance scale in [0, 1] (specularFactor x specularColor); a volume's
                        interface (thin GJ_DIELECTRIC_VOLUME): specularFactor */
    real spec_c;     /* a volume's interface: specularColor at lambda (scales its F0 only), else 1 */
    real film_ior, film_d; /* film index and thickness (nm) */
    /* KHR_materials_clearcoat / KHR_materials_sheen layers (clearcoat_layer.h; 0: absent) */
    real cc, cc_alpha;     /* clearcoatFactor, GGX alpha of clearcoatRoughness */
    real sheen, sheen_max, sheen_r; /* sheen colour at lambda, max(sheenColor RGB), sheenRoughness */
    real layer_norm;       /* the diffuse base's renormalization under the clearcoat */
    real u_layer;          /* the uniform left from u_select: picks coat / sheen / base at wo */
    int thin;        /* DIELECTRIC: GJ_DIELECTRIC_THIN a thin-walled sheet (materials/thin_dielectric.h), air on
                        both sides; GJ_DIELECTRIC_VOLUME the boundary of a KHR_materials_volume medium
                        (gj_bsdf_volume_boundary: indices from the medium stack, tint, specular); 0 a solid */
    int dtrans;      /* COATED_DIFFUSE: the diffuse lobe transmits (KHR_materials_diffuse_transmission; rho is
                        then diffuseTransmissionColor): the reflection's lobe mirrored through the surface */
#ifndef GJ_NO_TANGENT_SPACE
    int cc_nmap;     /* 1: the clearcoat has its own shading normal cc_n (clearcoatNormalTexture,
                        gj_bsdf_set_coat_normal); 0: the coat shares the base's */
    float3 cc_n;     /* the coat's shading normal (front side of the mesh, as n) */
#endif
} gj_bsdf;

typedef struct gj_bsdf_sampled {
    real3 wi;
    gj_jones_iface J;       /* the Jones matrix, or J_exit with GJ_BSDF_DEPOLARIZING */
    gj_jones_iface J_enter; /* GJ_BSDF_DEPOLARIZING only */
    real weight;            /* scalar part f cos / pdf (everything not in J) */
    real pdf;               /* solid angle, lobe choice included; DELTA: discrete probability */
    real eta;               /* TRANSMISSION: n(wi side) / n(wo side); else 1 */
    uint flags;             /* GJ_BSDF_* */
} gj_bsdf_sampled;

typedef struct gj_bsdf_value {
    gj_jones_iface J;       /* Jones lobe */
    gj_jones_iface J_exit, J_enter; /* depolarizing lobe */
    real value_jones;       /* scalar part of f |cos_i| of the Jones lobe (not in J) */
    real value_depol;       /* rho/pi |cos_i| of the diffuse base (coat transmission in the J's) */
    real pdf_jones, pdf_depol; /* pdf of BSDF sampling producing wi by that lobe (choice included) */
    real t_enter;           /* (|a_s|^2 + |a_p|^2)/2 of J_enter: unpolarized entry transmittance (1 bare) */
    uint flags;             /* GJ_BSDF_LOBE_*, GJ_BSDF_BARE_BASE */
} gj_bsdf_value;

/* J E for a complex field E. */
GJ_INLINE cvec3 gj_jones_iface_apply(gj_jones_iface j, cvec3 e)
{
    cplx es = cx_add(cx_add(cx_scale(e.x, j.s.x), cx_scale(e.y, j.s.y)), cx_scale(e.z, j.s.z));
    cplx ep = cx_add(cx_add(cx_scale(e.x, j.p_in.x), cx_scale(e.y, j.p_in.y)), cx_scale(e.z, j.p_in.z));
    cplx as = cx_mul(j.a_s, es), ap = cx_mul(j.a_p, ep);
    cvec3 r;
    r.x = cx_add(cx_scale(as, j.s.x), cx_scale(ap, j.p_out.x));
    r.y = cx_add(cx_scale(as, j.s.y), cx_scale(ap, j.p_out.y));
    r.z = cx_add(cx_scale(as, j.s.z), cx_scale(ap, j.p_out.z));
    return r;
}

/* ---- the API (defined in bsdf_impl.h) -------------------------------------------------
 * gj_bsdf gj_bsdf_setup(__global const gj_gpu_bsdf *rec, __global const float *metal_nk,
 *                       real lambda, real rho, real film_t, real u_select);
 * gj_bsdf gj_bsdf_setup_mr(rec, metal_nk, lambda, rho, film_t, real metallic, real alpha, u_select);
 *     metal_nk: the metal table buffer (host/spectral/metals.h gj_metal_pack, kernels/optics/metal.h);
 *     may be any valid buffer when no material uses GJ_BSDF_METAL_TABLE.
 * gj_bsdf_sampled gj_bsdf_sample(const gj_bsdf *b, real3 n, real3 ng, real3 wo,
 *                                real u_lobe, real u1, real u2);
 * gj_bsdf_value gj_bsdf_eval(const gj_bsdf *b, real3 n, real3 ng, real3 wo, real3 wi);
 * gj_bsdf_frame gj_bsdf_frame_at(const gj_bsdf *b, real3 n, real3 ng, real3 wo);   the query's frame at wo,
 * gj_bsdf_sample_framed(b, &f, ng, wo, u_lobe, u1, u2), gj_bsdf_eval_framed(b, &f, ng, wo, wi): the same
 *     in a frame set up once for several queries at one wo (NEE and the bounce of a vertex)
 * int gj_bsdf_has_smooth_only(const gj_bsdf *b);   1: every lobe is delta (skip NEE)
 * ------------------------------------------------------------------------------------ */
#include "materials/bsdf_impl.h"

#endif
