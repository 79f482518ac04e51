/* The scaling-and-squaring peer of gjm_pade.h on GJ_LANES lanes (math/real_lanes.h), as
 * lockstep execution has to run it: the lanes of a group share one instruction stream, so
 *  - the Pade degree is the largest any lane of the group needs (Higham's choice per lane,
 *    then the maximum; a higher degree than a lane needs is at least as accurate for it:
 *    its norm is below the smaller theta, so it stays unscaled), one evaluation for all;
 *  - each lane keeps its own scaling s (no over-scaling of the small-norm lanes), and the
 *    group runs max s squarings, a lane keeping its result once its own s is done.
 * s = ceil(log2(||M||_1 / theta_max)) is taken exactly from the exponent bits (gjm_pade.h
 * rounds log2 first; the two can differ by one for a ratio within an ulp above a power of
 * two). The same trace handling as gjm_pade.h. */
#ifndef GJ_OPTICS_GJM_PADE_LANES_H
#define GJ_OPTICS_GJM_PADE_LANES_H

#include "optics/gjm_lanes.h"
#include "optics/gjm_pade.h"

GJL_INLINE lreal lcm3_norm1(lcmat3 a)
{
    lreal best = l_bc(R(0.0));
    GJ_UNROLL
    for (int j = 0; j < 3; ++j)
        best = l_fmax(best, l_sqrt(lc_abs2(a.m[j])) + l_sqrt(lc_abs2(a.m[3 + j])) + l_sqrt(lc_abs2(a.m[6 + j])));
    return best;
}

GJL_INLINE lcmat3 lgjm_pade_comb(real c0, real c1, lcmat3 p1, real c2, lcmat3 p2, real c3, lcmat3 p3)
{
    lcmat3 r;
    GJ_UNROLL
    for (int k = 0; k < 9; ++k)
        r.m[k] = lc_add(lc_add(lc_scale(p1.m[k], l_bc(c1)), lc_scale(p2.m[k], l_bc(c2))),
                        lc_scale(p3.m[k], l_bc(c3)));
    return lcm3_add_diag(r, lc_real(l_bc(c0)));
}

GJL_INLINE lcmat3 lgjm_pade_solve(lcmat3 u, lcmat3 v)
{
    return lcm3_mul_fma(lcm3_inverse(lcm3_sub(v, u)), lcm3_add(v, u));
}

/* [m/m] for a lane-uniform m = 3, 5, 7, 9 */
GJL_INLINE lcmat3 lgjm_pade_low(lcmat3 a, int m)
{
    lcmat3 a2 = lcm3_mul_fma(a, a);
    lcmat3 a4 = m >= 5 ? lcm3_mul_fma(a2, a2) : lcm3_zero();
    lcmat3 a6 = m >= 7 ? lcm3_mul_fma(a2, a4) : lcm3_zero();
    lcmat3 a8 = m >= 9 ? lcm3_mul_fma(a4, a4) : lcm3_zero();
    lcmat3 u, v;
    if (m == 3) {
        u = lgjm_pade_comb(R(60.0), R(1.0), a2, R(0.0), a4, R(0.0), a6);
        v = lgjm_pade_comb(R(120.0), R(12.0), a2, R(0.0), a4, R(0.0), a6);
    } else if (m == 5) {
        u = lgjm_pade_comb(R(15120.0), R(420.0), a2, R(1.0), a4, R(0.0), a6);
        v = lgjm_pade_comb(R(30240.0), R(3360.0), a2, R(30.0), a4, R(0.0), a6);
    } else if (m == 7) {
        u = lgjm_pade_comb(R(8648640.0), R(277200.0), a2, R(1512.0), a4, R(1.0), a6);
        v = lgjm_pade_comb(R(17297280.0), R(1995840.0), a2, R(25200.0), a4, R(56.0), a6);
    } else {
        u = lcm3_add(lgjm_pade_comb(R(8821612800.0), R(302702400.0), a2, R(2162160.0), a4, R(3960.0), a6), a8);
        v = lcm3_add(lgjm_pade_comb(R(17643225600.0), R(2075673600.0), a2, R(30270240.0), a4, R(110880.0), a6),
                     lcm3_scale(a8, l_bc(R(90.0))));
    }
    return lgjm_pade_solve(lcm3_mul_fma(a, u), v);
}

#if GJ_DOUBLE
GJL_INLINE lcmat3 lgjm_pade_13(lcmat3 a)
{
    lcmat3 a2 = lcm3_mul_fma(a, a), a4 = lcm3_mul_fma(a2, a2), a6 = lcm3_mul_fma(a2, a4);
    lcmat3 u1 = lgjm_pade_comb(R(0.0), R(1.0), a6, R(16380.0), a4, R(40840800.0), a2);
    lcmat3 u2 = lgjm_pade_comb(R(32382376266240000.0), R(1187353796428800.0), a2, R(10559470521600.0), a4,
                               R(33522128640.0), a6);
    lcmat3 u = lcm3_mul_fma(a, lcm3_add(lcm3_mul_fma(a6, u1), u2));
    lcmat3 v1 = lgjm_pade_comb(R(0.0), R(182.0), a6, R(960960.0), a4, R(1323241920.0), a2);
    lcmat3 v2 = lgjm_pade_comb(R(64764752532480000.0), R(7771770303897600.0), a2, R(129060195264000.0), a4,
                               R(670442572800.0), a6);
    return lgjm_pade_solve(u, lcm3_add(lcm3_mul_fma(a6, v1), v2));
}
#endif

/* exp(M) on lanes: the group's degree, each lane's own scaling */
GJL_INLINE lcmat3 lgjm_pade_expm(lcmat3 m)
{
    lreal nrm = lcm3_norm1(m);
    /* s = ceil(log2(nrm / theta_max)) for nrm > theta_max: the exponent of the ratio,
     * plus one unless the ratio is a power of two */
    lreal ratio = nrm / GJM_PADE_THETA_MAX;
    lmask scaled = nrm > GJM_PADE_THETA_MAX;
    lreal r1 = l_sel(scaled, ratio, l_bc(R(1.0)));
    lint e = l_ilogb(r1);
    lint s = l_seli(scaled, e + l_seli(r1 == l_pow2(e), (lint)(0), (lint)(1)), (lint)(0));
    lcmat3 x;
#if GJ_DOUBLE
    if (!l_any(nrm > R(2.097847961257068))) {
        int deg = l_any(nrm > R(9.504178996162932e-1)) ? 9
                  : l_any(nrm > R(2.539398330063230e-1)) ? 7
                  : l_any(nrm > R(1.495585217958292e-2)) ? 5 : 3;
        return lgjm_pade_low(m, deg);
    }
    x = lgjm_pade_13(lcm3_scale(m, l_pow2(-s)));
#else
    if (!l_any(nrm > R(1.880152677804762)))
        return lgjm_pade_low(m, l_any(nrm > R(4.258730016922831e-1)) ? 5 : 3);
    x = lgjm_pade_low(lcm3_scale(m, l_pow2(-s)), 7);
#endif
    for (int k = 0; l_any(k < s); ++k)
        x = lcm3_sel(k < s, lcm3_mul_fma(x, x), x);
    return x;
}

GJL_INLINE lcmat3 lgjm_pade_exp_traceless(lcplx g, lcmat3 a, lreal l)
{
    lcmat3 m = lcm3_add_diag(lcm3_cscale(a, lc(l_bc(R(0.0)), l)), lc_real(-l * g.y));
    lcplx phase = lc_expi(lff_reduce_2pi(lff_two_prod(l, g.x)));
    return lcm3_cscale(lgjm_pade_expm(m), phase);
}

GJL_INLINE lcmat3 lgjm_pade_eval(lgjm_coefs k, lreal l)
{
    return lgjm_pade_exp_traceless(k.c[GJM_G], lgjm_traceless_part(k), l);
}

#endif
