/* A single thin film between an ambient medium and a substrate, as an Airy amplitude
 * model (Born & Wolf section 7.6.1; Heavens 1955; KHR_materials_iridescence):
 *
 *   r = (r01 + r12 e^{2i beta}) / (1 + r01 r12 e^{2i beta})
 *   t = t01 t12 e^{i beta}      / (1 + r01 r12 e^{2i beta})
 *   beta = k0 d n1 cos(theta1) = (2 pi / lambda) d kz1
 *
 * for s and p separately, with the interface coefficients of fresnel.h. The result is
 * complex r_s, r_p, t_s, t_p: an amplitude model that plugs into the Jones path state
 * like a bare interface. The substrate may be absorbing (metal); the film may be
 * absorbing too (kz1 complex). */
#ifndef GJ_OPTICS_THINFILM_H
#define GJ_OPTICS_THINFILM_H

#include "optics/fresnel.h"

#ifndef GJ_PI
#define GJ_PI R(3.14159265358979323846)
#endif

/* Airy combination of two interfaces for one polarization. */
GJ_INLINE void gj_airy(cplx r01, cplx t01, cplx r12, cplx t12, cplx phase1, cplx phase2, cplx *r,
                       cplx *t)
{
    /* phase1 = e^{i beta}, phase2 = e^{2 i beta} */
    cplx num_r = cx_add(r01, cx_mul(r12, phase2));
    cplx den = cx_add(cx_one(), cx_mul(cx_mul(r01, r12), phase2));
    *r = cx_div(num_r, den);
    *t = cx_div(cx_mul(cx_mul(t01, t12), phase1), den);
}

/* Film of index n1 and thickness d_nm between ambient n0 and substrate n2, at vacuum
 * wavelength lambda_nm and incidence cos0 in the ambient. Returns the stack's r and t
 * (kz_i = kz of the ambient, kz_t = kz of the substrate, for power fractions). */
GJ_INLINE gj_fresnel gj_thin_film(cplx n0, cplx n1, cplx n2, real d_nm, real lambda_nm, real cos0)
{
    real sin2 = fmax(R(0.0), (R(1.0) - cos0) * (R(1.0) + cos0));
    cplx nsin2 = cx_scale(cx_mul(n0, n0), sin2);
    cplx kz0 = cx_scale(n0, cos0);
    cplx kz1 = gj_kz(n1, nsin2);
    cplx kz2 = gj_kz(n2, nsin2);
    gj_fresnel f01 = gj_fresnel_kz(n0, n1, kz0, kz1);
    gj_fresnel f12 = gj_fresnel_kz(n1, n2, kz1, kz2);
    /* i beta, with beta complex for an absorbing film: e^{i beta} = e^{-Im beta} e^{i Re beta} */
    real k0d = R(2.0) * GJ_PI * d_nm / lambda_nm;
    cplx ibeta = cx_mul_i(cx_scale(kz1, k0d));
    cplx phase1 = cx_exp(ibeta);
    cplx phase2 = cx_mul(phase1, phase1);
    gj_fresnel f;
    gj_airy(f01.rs, f01.ts, f12.rs, f12.ts, phase1, phase2, &f.rs, &f.ts);
    gj_airy(f01.rp, f01.tp, f12.rp, f12.tp, phase1, phase2, &f.rp, &f.tp);
    f.kz_i = kz0;
    f.kz_t = kz2;
    return f;
}

#endif
