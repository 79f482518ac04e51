/* exp(i l Gamma) by scaling and squaring with a diagonal Pade approximant (Higham,
 * "The scaling and squaring method for the matrix exponential revisited", SIAM J.
 * Matrix Anal. Appl. 26 (2005)): the generic method, kept as a benchmark peer and a
 * test oracle for the closed form of gjm.h.
 *
 * Same trace handling as gjm.h for a fair comparison: Gamma = g I + A, the attenuation
 * l Im(g) goes into the matrix (so exp stays in range), the phase l Re(g) is applied as
 * a scalar with its mod-2pi reduction in float-float. M = i l (A + i Im(g) I) is scaled by
 * 2^-s to ||M||_1 <= 1, then [m/m] Pade (m = 4 in float: truncation 3.9e-8 at norm 1;
 * m = 8 in double: 2.2e-19), then squared s times. */
#ifndef GJ_OPTICS_GJM_PADE_H
#define GJ_OPTICS_GJM_PADE_H

#include "optics/gjm.h"

#if GJ_DOUBLE
#define GJM_PADE_DEGREE 8
#else
#define GJM_PADE_DEGREE 4
#endif

GJ_INLINE real cm3_norm1(cmat3 a)
{
    real best = R(0.0);
    for (int j = 0; j < 3; ++j)
        best = fmax(best, cx_abs(a.m[j]) + cx_abs(a.m[3 + j]) + cx_abs(a.m[6 + j]));
    return best;
}

/* exp(M) for any M (scaling and squaring, Pade). */
GJ_INLINE cmat3 gjm_pade_expm(cmat3 m)
{
    real nrm = cm3_norm1(m);
    int s = 0;
    if (nrm > R(1.0))
        s = (int)ceil(log2(nrm));
    m = cm3_scale(m, exp2((real)-s));
    /* c_k = (2m-k)! m! / ((2m)! k! (m-k)!), c_0 = 1, c_k = c_{k-1} (m-k+1) / ((2m-k+1) k) */
    cmat3 num = cm3_identity(), den = cm3_identity(), pw = cm3_identity();
    real ck = R(1.0);
    for (int k = 1; k <= GJM_PADE_DEGREE; ++k) {
        ck *= (real)(GJM_PADE_DEGREE - k + 1) / (real)((2 * GJM_PADE_DEGREE - k + 1) * k);
        pw = cm3_mul(pw, m);
        cmat3 t = cm3_scale(pw, ck);
        num = cm3_add(num, t);
        den = (k & 1) ? cm3_sub(den, t) : cm3_add(den, t);
    }
    cmat3 x = cm3_mul(cm3_inverse(den), num);
    for (int k = 0; k < s; ++k)
        x = cm3_mul(x, x);
    return x;
}

/* exp(i l (g I + A)) for a traceless A. */
GJ_INLINE cmat3 gjm_pade_exp_traceless(cplx g, cmat3 a, real l)
{
    /* i l (A + i Im(g) I) = i l A - l Im(g) I */
    cmat3 m = cm3_add_diag(cm3_cscale(a, cx(R(0.0), l)), cx_real(-l * g.y));
    cplx phase = cx_expi(ff_reduce_2pi(ff_two_prod(l, g.x)));
    return cm3_cscale(gjm_pade_expm(m), phase);
}

GJ_INLINE cmat3 gjm_pade_eval(gjm_coefs k, real l)
{
    return gjm_pade_exp_traceless(k.c[GJM_G], gjm_traceless_part(k), l);
}

#endif
