/* Stokes parameters of a field or of a 3x3 coherency matrix in a transverse frame (s, p)
 * (unit, orthogonal, both transverse to the travel direction w; right-handed: p = w x s).
 * With Ex = s.E and Ey = p.E (exactly the reference's `stokes_canonical`):
 *   S0 = |Ex|^2 + |Ey|^2,  S1 = |Ex|^2 - |Ey|^2,
 *   S2 = 2 Re(conj(Ex) Ey),  S3 = 2 Im(conj(Ex) Ey).
 * Signs: S1 > 0 for light polarized along s; S2 > 0 for linear polarization at +45 deg
 * (from s toward p); S3 > 0 for E = (s + i p)/sqrt2, the real field (cos wt, sin wt)
 * under exp(-i w t), which turns from s toward p: counter-clockwise seen looking into the
 * beam ("left-handed" in Born & Wolf's naming, positive helicity). The canonical Jones
 * vector E0(chi, psi) of gjv.h has S = (1, cos2chi cos2psi, cos2chi sin2psi, -sin2chi). */
#ifndef GJ_OPTICS_STOKES_H
#define GJ_OPTICS_STOKES_H

#include "math/cmat3.h"

GJ_INLINE real4 stokes_of_field(cvec3 e, real3 s, real3 p)
{
    cplx ex = cv3_dot_real(s, e), ey = cv3_dot_real(p, e);
    real ix = cx_abs2(ex), iy = cx_abs2(ey);
    cplx c = cx_conj_mul(ex, ey);
    return make_real4(ix + iy, ix - iy, R(2.0) * c.x, R(2.0) * c.y);
}

/* a^T C b for real vectors a, b */
GJ_INLINE cplx stokes_bilinear(real3 a, cmat3 c, real3 b)
{
    real av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
    cplx s = cx_zero();
    GJ_UNROLL
    for (int i = 0; i < 3; ++i)
        GJ_UNROLL
        for (int j = 0; j < 3; ++j)
            s = cx_add(s, cx_scale(c.m[3 * i + j], av[i] * bv[j]));
    return s;
}

/* Of a coherency matrix C = <E E^H> (C_ij = <E_i conj(E_j)>): <|Ex|^2> = s^T C s,
 * <|Ey|^2> = p^T C p, <conj(Ex) Ey> = p^T C s. */
GJ_INLINE real4 stokes_of_coherency(cmat3 c, real3 s, real3 p)
{
    real ix = stokes_bilinear(s, c, s).x, iy = stokes_bilinear(p, c, p).x;
    cplx xy = stokes_bilinear(p, c, s);
    return make_real4(ix + iy, ix - iy, R(2.0) * xy.x, R(2.0) * xy.y);
}

#endif
