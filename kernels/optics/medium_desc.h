/* A medium's description as the host uploads it (shared C / OpenCL C layout: ints and
 * floats only). Two kinds:
 *  - GJ_MEDIUM_PRINCIPAL: three orthonormal principal axes a_k (world space) with a
 *    complex index n_k(lambda) + i kappa_k each (isotropic: all equal; uniaxial: two
 *    equal, the third along the optic axis; biaxial: three; linear dichroism: different
 *    kappa_k), plus natural optical activity (rotatory power rho at rot_lambda, Biot's
 *    law rho ~ 1/lambda^2) and circular dichroism;
 *  - GJ_MEDIUM_RAW: the thesis's nine complex coefficients (index-like, eq. 7), for
 *    experts, in the frame of the world axes, without dispersion.
 * Per-axis dispersion: GJ_IOR_CONSTANT (coef[0] = n), GJ_IOR_CAUCHY (A, B, C; lambda in
 * um), GJ_IOR_SELLMEIER (B1, B2, B3, C1, C2, C3; lambda in um, C in um^2),
 * GJ_IOR_ABBE (n_d, dispersion = 20/V_d as KHR_materials_dispersion).
 * Scattering (either kind; kernels/media/scatter.h): sigma_s(lambda) = scat[0] (scat[1] /
 * lambda)^scat[2] in 1/m (scat[0] = 0: none), phase function GJ_PHASE_*, scat[3] = g of
 * Henyey-Greenstein. */
#ifndef GJ_OPTICS_MEDIUM_DESC_H
#define GJ_OPTICS_MEDIUM_DESC_H

#define GJ_MEDIUM_PRINCIPAL 0
#define GJ_MEDIUM_RAW 1

#define GJ_IOR_CONSTANT 0
#define GJ_IOR_CAUCHY 1
#define GJ_IOR_SELLMEIER 2
#define GJ_IOR_ABBE 3

#define GJ_PHASE_ISOTROPIC 0
#define GJ_PHASE_RAYLEIGH 1   /* dipole: a Jones event, J = sqrt(3/(8 pi)) P(wo) */
#define GJ_PHASE_HG 2         /* Henyey-Greenstein, depolarizing */

typedef struct gj_medium_desc {
    int kind;
    int model[3];          /* dispersion model of each principal axis */
    float axes[9];         /* rows a_0, a_1, a_2 */
    float coef[3][6];      /* dispersion coefficients of each axis */
    float kappa[3];        /* absorption index of each axis (>= 0) */
    float rot_power;       /* rad per scene length unit at rot_lambda; > 0 dextrorotatory */
    float rot_lambda;      /* nm */
    float circ_dichroism;  /* Im of the chiral term (kappa_L - kappa_R)/2; 0 = none */
    float raw[18];         /* kind RAW: g, gq_xy, gu_xy, gv_xy, gq_z, gu_xz, gv_xz, gu_yz, gv_yz (re, im) */
    int phase;             /* GJ_PHASE_* (used where scat[0] > 0) */
    float scat[4];         /* sigma_s (1/m) at scat[1] nm, its exponent scat[2], HG g */
} gj_medium_desc;

#endif
