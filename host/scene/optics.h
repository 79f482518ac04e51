/* Polarization optics of a material, as the project's vendor glTF extensions describe it
 * (docs/extensions/GJPT_*.md): thin optical elements (polarizer / retarder / circular
 * polarizer sheets), interior media (isotropic, uniaxial, biaxial, dichroic, optically
 * active, raw thesis coefficients; or KHR_materials_volume/ior/dispersion mapped onto
 * one), conductors (tabulated metals by name or a constant n + ik) and the polarization
 * of emitted light.
 *
 * The loader (optics_gltf.cpp) parses the JSON and fills these structs through the plain-C
 * helpers below (defaults, unit conversions, checks, local -> world). Every vector here
 * is in WORLD space, unit length; every length unit is the scene's (metres).
 *
 * Conventions (PHYSICS.md section 1, kernels/optics/stokes.h): field frame (s, p, w) with
 * p = w x s right-handed; S3 > 0 for the field (s + i p)/sqrt2, which turns counter-
 * clockwise seen looking into the beam ("left-handed" in Born & Wolf's naming). */
#ifndef GJ_SCENE_OPTICS_H
#define GJ_SCENE_OPTICS_H

#include <stddef.h>
#include <stdint.h>

#include "kernels/optics/medium_desc.h"

/* Which parts of gj_material_optics are present (flags). */
#define GJ_OPTICS_ELEMENT (1u << 0)         /* element: a pass-through sheet (null surface) */
#define GJ_OPTICS_MEDIUM (1u << 1)          /* medium: the interior of the closed mesh */
#define GJ_OPTICS_CONDUCTOR (1u << 2)       /* conductor: the surface is a metal */
#define GJ_OPTICS_EMITTER (1u << 3)         /* emitter: polarization of the emission */
#define GJ_OPTICS_MEDIUM_FROM_KHR (1u << 4) /* medium came from KHR_materials_volume (+ior, +dispersion) */
#define GJ_OPTICS_ELEMENT_FROM_EXTRAS (1u << 5) /* element came from the bench scenes' extras */

/* ---- GJPT_materials_optical_element ------------------------------------------------- */
enum {
    GJ_ELEMENT_NONE = 0,
    GJ_ELEMENT_LINEAR_POLARIZER = 1,
    GJ_ELEMENT_RETARDER = 2,
    GJ_ELEMENT_CIRCULAR_POLARIZER = 3,
};

typedef struct gj_optical_element {
    int32_t type;          /* GJ_ELEMENT_* */
    float axis[3];         /* polarizers: transmission (pass) axis; retarder: fast axis (world, unit) */
    float qwp_fast_axis[3];/* circular polarizer: fast axis of its quarter-wave plate (world, unit) */
    float normal[3];       /* circular polarizer: front normal the QWP axis was built about (world,
                              unit; the mean geometric normal of the primitive); zero otherwise */
    float t_pass, t_block; /* amplitude transmittances of the pass / blocking axis (polarizers):
                              t_pass = sqrt(transmittance), t_block = t_pass / sqrt(extinction_ratio) */
    float retardance;      /* radians (retarder; circular polarizer: its QWP), at design_lambda */
    float design_lambda;   /* nm; > 0: delta(lambda) = retardance * design_lambda / lambda
                              (zero-order plate); 0: achromatic, delta = retardance */
    int32_t off_axis;      /* retarder: GJ_OFF_AXIS_* (how the retardance varies off axis) */
} gj_optical_element;

/* A retarder's retardance for a ray at angle theta_i to the sheet's normal ("off_axis"). */
enum {
    GJ_OFF_AXIS_NONE = 0,    /* delta at every angle (the axes projected, Korger et al. 2013) */
    GJ_OFF_AXIS_MITSUBA = 1, /* delta |cos theta_i| (Mitsuba 3's retarder plugin) */
};

/* ---- GJPT_materials_medium ---------------------------------------------------------- */
enum {
    GJ_MEDIUM_TYPE_ISOTROPIC = 0,
    GJ_MEDIUM_TYPE_UNIAXIAL = 1, /* desc.axes row 2 = optic axis (n_e); rows 0, 1 carry n_o */
    GJ_MEDIUM_TYPE_BIAXIAL = 2,
    GJ_MEDIUM_TYPE_RAW = 3,
};

/* ---- GJPT_materials_conductor ------------------------------------------------------- */
enum {
    GJ_CONDUCTOR_NONE = 0,     /* not given: glTF metallic uses base colour -> Gulbrandsen 2014 */
    GJ_CONDUCTOR_TABULATED = 1,/* metal = index into gj_metal_table (host/spectral/metals.h) */
    GJ_CONDUCTOR_CONSTANT = 2, /* n + ik at every wavelength */
};

typedef struct gj_conductor {
    int32_t kind;  /* GJ_CONDUCTOR_* */
    int32_t metal; /* tabulated: gj_metal_find() index; -1 otherwise */
    float n, k;    /* constant: n > 0, k >= 0 */
} gj_conductor;

/* ---- GJPT_emitter_polarization ------------------------------------------------------ */
enum {
    GJ_EMITTER_UNPOLARIZED = 0,
    GJ_EMITTER_LINEAR = 1,
    GJ_EMITTER_CIRCULAR = 2,
    GJ_EMITTER_ELLIPTICAL = 3,
};

/* Emitted light of radiance L (the material's emission spectrum) leaving along w has the
 * Stokes vector L * stokes in the frame s_w = normalize(P(w) reference_axis), p_w = w x s_w,
 * i.e. the coherency C = L/2 [(S0+S1) s s^T + (S0-S1) p p^T + (S2 - i S3) s p^T + (S2 + i S3) p s^T]
 * (C_ij = <E_i conj(E_j)>). stokes[0] = 1. */
typedef struct gj_emitter_polarization {
    int32_t type;             /* GJ_EMITTER_* */
    float stokes[4];          /* (1, S1, S2, S3), S1^2 + S2^2 + S3^2 = degree^2 */
    float reference_axis[3];  /* world, unit */
} gj_emitter_polarization;

typedef struct gj_material_optics {
    uint32_t flags;           /* GJ_OPTICS_* */
    int32_t medium_type;      /* GJ_MEDIUM_TYPE_* when GJ_OPTICS_MEDIUM */
    gj_optical_element element;
    gj_medium_desc medium;    /* exactly what the kernels read (kernels/optics/medium_desc.h) */
    int32_t double_refraction;/* uniaxial medium: double refraction at its boundary ("double_refraction") */
    int32_t medium_priority;  /* nesting priority of the medium (GJPT_materials_medium.priority, or
                                 extras.gjpt_medium_priority; 0 by default): where media overlap, the
                                 higher one fills the overlap (kernels/render/medium_stack.h) */
    gj_conductor conductor;
    gj_emitter_polarization emitter;
} gj_material_optics;

/* Nothing present: flags 0, identity axes, conductor -1, unpolarized emitter along +X. */
gj_material_optics gj_material_optics_none(void);

/* ---- helpers for the loader (plain C, no JSON) ------------------------------------- */

/* Dispersion model of one index, as parsed from JSON (model = GJ_IOR_*, coef as in
 * medium_desc.h; ABBE: coef[0] = n_d, coef[1] = 20 / V_d). Checks that n(lambda) is finite
 * and > 0 over 360-830 nm (sampled every nm: catches Sellmeier poles in the range).
 * Returns 0, or -1 with a message ("sellmeier: n^2 <= 0 at 400 nm", ...). */
int gj_ior_check(int model, const float coef[6], char *err, size_t errlen);
/* n(lambda) of such a model (double precision, the kernels' formulas). */
double gj_ior_eval(int model, const float coef[6], double lambda_nm);

/* Absorption index from an intensity attenuation coefficient alpha (1/m) at lambda_nm:
 * alpha = 4 pi kappa / lambda (the field decays as exp(-k0 kappa l)), so
 * kappa = alpha * lambda / (4 pi). */
double gj_kappa_from_attenuation(double alpha_per_m, double lambda_nm);

/* Unit vector of v (3 doubles); -1 when its length is zero or not finite. */
int gj_optics_normalize(double v[3]);

/* Orthonormalizes three axes in place by Gram-Schmidt in the given order (a0 kept, a1 made
 * orthogonal to it, a2 = the remaining direction with the sign of the given a2).
 * Returns -1 when they are degenerate (zero, or not independent: |det| < 1e-6 after
 * normalizing). */
int gj_optics_orthonormalize(double axes[3][3]);

/* Two unit vectors completing unit `a` to an orthonormal basis (b0, b1, a). */
void gj_optics_complete_basis(const double a[3], double b0[3], double b1[3]);

/* Stokes vector (S0 = 1) of the emission parameters: degree in [0, 1], azimuth psi and
 * ellipticity chi in radians: S = (1, d cos2chi cos2psi, d cos2chi sin2psi, d sin2chi). */
void gj_stokes_from_ellipse(double degree, double psi, double chi, float out[4]);

/* The raw coefficients' traceless part A (thesis eq. 8) rotated into another frame:
 * A' = R A R^T, R the 3x3 rotation (row-major) taking the local frame to the world.
 * raw = 18 floats (re, im) * 9 in the order of medium_desc.h; g is invariant. */
void gj_raw_coefficients_rotate(float raw[18], const double rot[3][3]);

/* Resolves a material's optics, parsed with vectors in the node's local space where
 * `local_mask` says so (bits GJ_OPTICS_ELEMENT / _MEDIUM / _EMITTER), for an instance
 * whose world matrix has linear part `lin` (row-major 3x3) and whose primitive has mean
 * geometric normal `normal` (world; zero if unknown). Directions go through `lin`
 * (tangent vectors) and are normalized; medium axes are re-orthonormalized (in the order
 * optic axis first for uniaxial); raw coefficients are rotated by the rotation part of lin.
 * The circular polarizer's QWP axis, when the file gives none (`default_qwp`), is the pass
 * axis (made perpendicular to the normal) turned +45 degrees about the normal.
 * Returns 0, or -1 with a message (an axis that vanishes in the transform, a circular
 * polarizer whose pass axis is along its normal, ...). */
int gj_optics_resolve(const gj_material_optics *local, uint32_t local_mask, int default_qwp,
                      const double lin[3][3], const double normal[3], gj_material_optics *out,
                      char *err, size_t errlen);

/* Passivity of raw coefficients: the absorbing (anti-Hermitian) part of Gamma = g I + A,
 * K = (Gamma - Gamma^H) / (2i), must be positive semi-definite (no polarization gains energy).
 * Returns 0, or -1 with a message giving K's smallest principal minor. */
int gj_raw_coefficients_check(const float raw[18], char *err, size_t errlen);

/* Consistency of a resolved optics record (what gj_scene_validate checks for every material):
 * finite values, unit axes, known enum values, kappa >= 0, a known metal. Returns 0, or -1
 * with a message. */
int gj_material_optics_check(const gj_material_optics *o, char *err, size_t errlen);

/* Names of the enum values (for messages and the docs). */
const char *gj_element_type_name(int type);
const char *gj_medium_type_name(int type);

#endif
