/* exp(i l Gamma) by scaling and squaring with diagonal Pade approximants, the standard
 * algorithm of Higham, "The scaling and squaring method for the matrix exponential
 * revisited", SIAM J. Matrix Anal. Appl. 26 (2005) 1179-1193 (Algorithm 2.3; MATLAB's
 * expm): the generic method, kept as the benchmark peer and a test oracle for the
 * closed form of gjm.h.
 *
 * Degree m and scaling s from the 1-norm: the smallest m in the list with
 * ||M||_1 <= theta_m is used unscaled; otherwise the largest m with s = ceil(log2(
 * ||M||_1 / theta_max)) and s squarings. theta_m is the largest norm at which the [m/m]
 * approximant's backward error is <= the unit roundoff u (Higham 2005, section 2):
 *   double (u = 2^-53): m = 3, 5, 7, 9, 13, theta = 1.50e-2, 2.54e-1, 9.50e-1, 2.10, 5.37;
 *   float  (u = 2^-24): m = 3, 5, 7,        theta = 4.26e-1, 1.88, 3.93
 * (MATLAB's expm uses the same float values for single input). r_m = (V - U)^-1 (V + U)
 * with U the odd and V the even part of the numerator (m <= 9: A^2, A^4, ... then one
 * product for U; m = 13: Higham's 6-product scheme).
 *
 * Same trace handling as gjm.h for a fair comparison: Gamma = g I + A, the attenuation
 * l Im(g) goes into the matrix (so exp stays in range), the phase l Re(g) is applied as
 * a scalar with its mod-2pi reduction in float-float.
 *
 * On lanes (math/real.h) as lockstep execution has to run it: the lanes of a group share
 * one instruction stream, so
 *  - the Pade degree is the largest any lane of the group needs (Higham's choice per lane,
 *    then the maximum; a higher degree than a lane needs is at least as accurate for it:
 *    its norm is below the smaller theta, so it stays unscaled), one evaluation for all;
 *  - each lane keeps its own scaling s (no over-scaling of the small-norm lanes), and the
 *    group runs max s squarings, a lane keeping its result once its own s is done.
 * At width 1 that is Higham's choice for the one case. s = ceil(log2(||M||_1 / theta_max))
 * is taken exactly from the exponent bits. */
#ifndef GJ_OPTICS_GJM_PADE_H
#define GJ_OPTICS_GJM_PADE_H

#include "optics/gjm.h"

/* c0 I + c1 P1 + c2 P2 + c3 P3 (real coefficients) */
GJ_INLINE cmat3 gjm_pade_comb(real c0, real c1, cmat3 p1, real c2, cmat3 p2, real c3, cmat3 p3)
{
    cmat3 r;
    GJ_CM3_EACH(k) r.m[k] = cx_add(cx_add(cx_scale(p1.m[k], c1), cx_scale(p2.m[k], c2)), cx_scale(p3.m[k], c3));
    return cm3_add_diag(r, cx_real(c0));
}

/* r_m(M) = (V - U)^-1 (V + U) */
GJ_INLINE cmat3 gjm_pade_solve(cmat3 u, cmat3 v)
{
    return cm3_mul_fma(cm3_inverse(cm3_sub(v, u)), cm3_add(v, u));
}

/* [m/m] Pade approximant for a lane-uniform m = 3, 5, 7, 9 (Higham's b_k, b_m = 1) */
GJ_INLINE cmat3 gjm_pade_low(cmat3 a, int m)
{
    cmat3 a2 = cm3_mul_fma(a, a);
    cmat3 a4 = m >= 5 ? cm3_mul_fma(a2, a2) : cm3_zero();
    cmat3 a6 = m >= 7 ? cm3_mul_fma(a2, a4) : cm3_zero();
    cmat3 a8 = m >= 9 ? cm3_mul_fma(a4, a4) : cm3_zero();
    cmat3 u, v;
    if (m == 3) {
        u = gjm_pade_comb(R(60.0), R(1.0), a2, R(0.0), a4, R(0.0), a6);
        v = gjm_pade_comb(R(120.0), R(12.0), a2, R(0.0), a4, R(0.0), a6);
    } else if (m == 5) {
        u = gjm_pade_comb(R(15120.0), R(420.0), a2, R(1.0), a4, R(0.0), a6);
        v = gjm_pade_comb(R(30240.0), R(3360.0), a2, R(30.0), a4, R(0.0), a6);
    } else if (m == 7) {
        u = gjm_pade_comb(R(8648640.0), R(277200.0), a2, R(1512.0), a4, R(1.0), a6);
        v = gjm_pade_comb(R(17297280.0), R(1995840.0), a2, R(25200.0), a4, R(56.0), a6);
    } else {
        u = cm3_add(gjm_pade_comb(R(8821612800.0), R(302702400.0), a2, R(2162160.0), a4, R(3960.0), a6), a8);
        v = cm3_add(gjm_pade_comb(R(17643225600.0), R(2075673600.0), a2, R(30270240.0), a4, R(110880.0), a6),
                    cm3_scale(a8, R(90.0)));
    }
    return gjm_pade_solve(cm3_mul_fma(a, u), v);
}

#if GJ_DOUBLE
/* [13/13] with 6 products (Higham 2005, eq. 2.6 ff.) */
GJ_INLINE cmat3 gjm_pade_13(cmat3 a)
{
    cmat3 a2 = cm3_mul_fma(a, a), a4 = cm3_mul_fma(a2, a2), a6 = cm3_mul_fma(a2, a4);
    cmat3 u1 = gjm_pade_comb(R(0.0), R(1.0), a6, R(16380.0), a4, R(40840800.0), a2);
    cmat3 u2 = gjm_pade_comb(R(32382376266240000.0), R(1187353796428800.0), a2, R(10559470521600.0), a4,
                             R(33522128640.0), a6);
    cmat3 u = cm3_mul_fma(a, cm3_add(cm3_mul_fma(a6, u1), u2));
    cmat3 v1 = gjm_pade_comb(R(0.0), R(182.0), a6, R(960960.0), a4, R(1323241920.0), a2);
    cmat3 v2 = gjm_pade_comb(R(64764752532480000.0), R(7771770303897600.0), a2, R(129060195264000.0), a4,
                             R(670442572800.0), a6);
    return gjm_pade_solve(u, cm3_add(cm3_mul_fma(a6, v1), v2));
}
#define GJM_PADE_THETA_MAX R(5.371920351148152)
#else
#define GJM_PADE_THETA_MAX R(3.925724783138660)
#endif

/* exp(M) for any M (Higham 2005, Algorithm 2.3): the group's degree, each lane's own
 * scaling */
GJ_INLINE cmat3 gjm_pade_expm(cmat3 m)
{
    lreal nrm = cm3_norm1(m);
#if GJ_DOUBLE
    if (!l_any(nrm > R(2.097847961257068))) {
        int deg = l_any(nrm > R(9.504178996162932e-1))   ? 9
                  : l_any(nrm > R(2.539398330063230e-1)) ? 7
                  : l_any(nrm > R(1.495585217958292e-2)) ? 5
                                                         : 3;
        return gjm_pade_low(m, deg);
    }
#else
    if (!l_any(nrm > R(1.880152677804762)))
        return gjm_pade_low(m, l_any(nrm > R(4.258730016922831e-1)) ? 5 : 3);
#endif
    /* s = ceil(log2(nrm / theta_max)) for nrm > theta_max: the exponent of the ratio,
     * plus one unless the ratio is a power of two */
    lmask scaled = nrm > GJM_PADE_THETA_MAX;
    lreal r1 = l_sel(scaled, nrm / GJM_PADE_THETA_MAX, R(1.0));
    lint e = gj_ilogb(r1);
    lint s = l_seli(scaled, e + l_seli(r1 == gj_pow2(e), 0, 1), 0);
    m = cm3_scale(m, gj_pow2(-s));
#if GJ_DOUBLE
    cmat3 x = gjm_pade_13(m);
#else
    cmat3 x = gjm_pade_low(m, 7);
#endif
    for (int k = 0; l_any(k < s); ++k)
        x = cm3_sel(k < s, cm3_mul_fma(x, x), x);
    return x;
}

/* exp(i l (g I + A)) for a traceless A. */
GJ_INLINE cmat3 gjm_pade_exp_traceless(cplx g, cmat3 a, lreal l)
{
    /* i l (A + i Im(g) I) = i l A - l Im(g) I */
    cmat3 m = cm3_add_diag(cm3_cscale(a, cx(R(0.0), l)), cx_real(-l * g.y));
    cplx phase = cx_expi(ff_reduce_2pi(ff_two_prod(l, g.x)));
    return cm3_cscale(gjm_pade_expm(m), phase);
}

GJ_INLINE cmat3 gjm_pade_eval(gjm_coefs k, lreal l)
{
    return gjm_pade_exp_traceless(k.c[GJM_G], gjm_traceless_part(k), l);
}

#endif
