/* Media as differential generalized Jones matrices, and the Jones matrix of a straight
 * segment through them (PHYSICS.md section 4; thesis eqs. 7-8 and section 3.3).
 *
 * Gamma(w) = sum_k (n_k + i kappa_k) a_k a_k^T + i gamma [w x]:
 *  - the first term is the index tensor in its principal frame (uniaxial, biaxial,
 *    linear dichroism); for a field polarized along a_k travelling across it, the phase
 *    is k0 n_k l and the amplitude decays as e^{-k0 kappa_k l};
 *  - the second is natural optical activity: [w x] is the cross-product matrix, and
 *    exp(i k0 l (i gamma [w x])) = Rot_w(-k0 gamma l), a rotation by -k0 gamma l about w:
 *    with gamma = rho / k0, a dextrorotatory medium (rho > 0) turns the plane of
 *    polarization clockwise as seen by an observer facing the oncoming beam, by rho l,
 *    in either direction of travel (reciprocal, unlike the Faraday effect).
 * A segment of length l along w applies X = exp(i k0 l P Gamma P), P = I - w w^T (the part
 * of the medium a transverse field sees, first order in the anisotropy). P Gamma P has
 * the eigenvalue 0 along w; its two transverse eigenvalues are split about their mean
 * g_t = tr(P Gamma P)/2, so the closed form works on the small traceless
 * M = P Gamma P - g_t P (eigenvalues +-Delta/2 and 0) and
 *   X = e^{i k0 l g_t} P exp(i k0 l M).
 * The phase k0 l Re(g_t) is common to the whole path's field and never observable (paths
 * add incoherently), so it is dropped; the decay e^{-k0 l Im g_t} is kept.
 * Float accuracy: the anisotropy is formed from index differences (see
 * gj_medium_gamma_aniso), so the error of a retardance is ~1e-7 relative plus what the
 * indices themselves carry (a Sellmeier index evaluated in float is good to ~1e-7, i.e.
 * 1e-5 relative on quartz's birefringence 0.009). */
#ifndef GJ_OPTICS_MEDIA_H
#define GJ_OPTICS_MEDIA_H

#include "optics/dispersion.h"
#include "optics/gjm.h"
#include "optics/medium_desc.h"

#ifndef GJ_TWO_PI
#define GJ_TWO_PI R(6.283185307179586)
#endif

/* Index of principal axis k at lambda_nm. */
GJ_INLINE real gj_medium_axis_index(__global const gj_medium_desc *m, int k, real lambda_nm)
{
    __global const float *c = m->coef[k];
    switch (m->model[k]) {
    case GJ_IOR_CAUCHY:
        return gj_cauchy((real)c[0], (real)c[1], (real)c[2], lambda_nm);
    case GJ_IOR_SELLMEIER: {
        real3 b = make_real3((real)c[0], (real)c[1], (real)c[2]);
        real3 cc = make_real3((real)c[3], (real)c[4], (real)c[5]);
        return gj_sellmeier(b, cc, lambda_nm);
    }
    case GJ_IOR_ABBE:
        return gj_abbe_ior((real)c[0], (real)c[1], lambda_nm);
    default:
        return (real)c[0];
    }
}

/* Mean complex index (for Fresnel at the medium's boundary): the trace of the index tensor / 3. */
GJ_INLINE cplx gj_medium_mean_index(__global const gj_medium_desc *m, real lambda_nm)
{
    if (m->kind == GJ_MEDIUM_RAW)
        return cx((real)m->raw[0], (real)m->raw[1]);
    real n = R(0.0), k = R(0.0);
    for (int i = 0; i < 3; i++) {
        n += gj_medium_axis_index(m, i, lambda_nm);
        k += (real)m->kappa[i];
    }
    return cx(n / R(3.0), k / R(3.0));
}

/* The anisotropic part of Gamma(w) at lambda_nm: Gamma(w) = n_iso I + returned matrix,
 * with n_iso = n_0(lambda) (real) split off. The split is what keeps float accurate: the
 * differences n_k - n_0 are exact in floating point for indices within a factor 2 of
 * each other (Sterbenz), whereas forming n_k a_k a_k^T first and subtracting the mean
 * later loses ~1e-7 absolute, i.e. a phase error of 1e-7 k0 l (0.2 rad for 20 cm at
 * 589 nm). The scene length unit is the one rot_power is given in. */
GJ_INLINE cmat3 gj_medium_gamma_aniso(__global const gj_medium_desc *m, real3 w, real lambda_nm, real k0,
                                      real *n_iso)
{
    if (m->kind == GJ_MEDIUM_RAW) {
        gjm_coefs c;
        for (int i = 0; i < 9; i++)
            c.c[i] = cx((real)m->raw[2 * i], (real)m->raw[2 * i + 1]);
        *n_iso = c.c[GJM_G].x;
        return cm3_add_diag(gjm_traceless_part(c), cx(R(0.0), c.c[GJM_G].y));
    }
    real n0 = gj_medium_axis_index(m, 0, lambda_nm);
    *n_iso = n0;
    cmat3 g = cm3_zero();
    for (int k = 0; k < 3; k++) {
        real3 a = make_real3((real)m->axes[3 * k], (real)m->axes[3 * k + 1], (real)m->axes[3 * k + 2]);
        real dn = k == 0 ? R(0.0) : gj_medium_axis_index(m, k, lambda_nm) - n0;
        cplx nk = cx(dn, (real)m->kappa[k]);
        g = cm3_add(g, cm3_cscale(cm3_outer_real(a, a), nk));
    }
    if (m->rot_power != 0.0f || m->circ_dichroism != 0.0f) {
        /* gamma = rho(lambda)/k0 with Biot's law rho(lambda) = rho0 (lambda0/lambda)^2 */
        real ratio = (real)m->rot_lambda / lambda_nm;
        cplx gam = cx((real)m->rot_power * ratio * ratio / k0, (real)m->circ_dichroism);
        cplx igam = cx_mul_i(gam);
        /* [w x] = [[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]] */
        cmat3 kx = cm3_from_rows(make_real3(R(0.0), -w.z, w.y), make_real3(w.z, R(0.0), -w.x),
                                 make_real3(-w.y, w.x, R(0.0)));
        g = cm3_add(g, cm3_cscale(kx, igam));
    }
    return g;
}

/* Gamma(w) in full (n_iso I + anisotropic part). */
GJ_INLINE cmat3 gj_medium_gamma(__global const gj_medium_desc *m, real3 w, real lambda_nm, real k0)
{
    real n_iso;
    cmat3 a = gj_medium_gamma_aniso(m, w, lambda_nm, k0, &n_iso);
    return cm3_add_diag(a, cx_real(n_iso));
}

/* Jones matrix of a straight segment of length l (scene units) along unit w, at vacuum
 * wavelength lambda_nm; `k0` = 2 pi / lambda in inverse scene units. The common phase
 * e^{i k0 l (n_iso + Re g_t)} is dropped (unobservable); every decay is kept. */
GJ_INLINE cmat3 gj_medium_segment(__global const gj_medium_desc *m, real3 w, real lambda_nm, real k0, real l)
{
    real n_iso;
    cmat3 p = cm3_projector(w);
    cmat3 gam = gj_medium_gamma_aniso(m, w, lambda_nm, k0, &n_iso);
    cmat3 pgp = cm3_mul(p, cm3_mul(gam, p));
    cplx gt = cx_scale(cm3_trace(pgp), R(0.5));
    cmat3 mt = cm3_sub(pgp, cm3_cscale(p, gt));
    real kl = k0 * l;
    cmat3 x = gjm_exp_traceless(cx(R(0.0), gt.y), mt, kl);
    return cm3_mul(p, x);
}

#endif
