/* Generalized Jones vectors (thesis eqs. 2, 4, 5): a transverse field of a plane wave
 * travelling along k(theta, phi), written in the fixed lab frame.
 *   E0(chi, psi) = (cos chi cos psi + i sin chi sin psi, cos chi sin psi - i sin chi cos psi, 0)
 *     (eq. 2: ellipticity angle chi, azimuth psi, propagation along +z; chi = +pi/4,
 *      psi = 0 is (1, -i)/sqrt2, the real field (cos wt, -sin wt) under exp(-i w t):
 *      clockwise seen looking into the beam, "right-handed" in Born & Wolf's naming)
 *   C(theta, phi) = [[sin phi, cos theta cos phi, sin theta cos phi],
 *                    [-cos phi, cos theta sin phi, sin theta sin phi],
 *                    [0,       -sin theta,        cos theta]]   (eq. 4, a proper rotation)
 *   GJV = C E0 (eq. 5); the third column of C is the propagation direction. */
#ifndef GJ_OPTICS_GJV_H
#define GJ_OPTICS_GJV_H

#include "math/cmat3.h"

/* Impedance of free space zeta = mu0 * c (CODATA 2022), in ohm. The one place it lives:
 * the time-averaged irradiance of a field of amplitude E (V/m) is |E|^2 / (2 zeta).
 * (The thesis rounds it to 120 pi = 376.99 ohm, 6.9e-4 relative larger.) */
#define GJ_VACUUM_IMPEDANCE R(376.730313412)

/* E0(chi, psi), eq. 2 */
GJ_INLINE cvec3 gjv_canonical(real chi, real psi)
{
    real cc = cos(chi), sc = sin(chi), cp = cos(psi), sp = sin(psi);
    return cv3(cx(cc * cp, sc * sp), cx(cc * sp, -sc * cp), cx_zero());
}

/* C(theta, phi), eq. 4 (real, returned as a complex matrix) */
GJ_INLINE cmat3 gjv_basis(real theta, real phi)
{
    real ct = cos(theta), st = sin(theta), cp = cos(phi), sp = sin(phi);
    return cm3_from_rows(make_real3(sp, ct * cp, st * cp),
                         make_real3(-cp, ct * sp, st * sp),
                         make_real3(R(0.0), -st, ct));
}

/* Propagation direction: the third column of C(theta, phi). */
GJ_INLINE real3 gjv_direction(real theta, real phi)
{
    real st = sin(theta);
    return make_real3(st * cos(phi), st * sin(phi), cos(theta));
}

/* GJV = C(theta, phi) E0(chi, psi), eq. 5 */
GJ_INLINE cvec3 gjv_make(real theta, real phi, real chi, real psi)
{
    return cm3_mul_vec(gjv_basis(theta, phi), gjv_canonical(chi, psi));
}

/* Time-averaged irradiance |E|^2 / (2 zeta) in W/m^2 for a field in V/m. */
GJ_INLINE real gjv_irradiance(cvec3 e)
{
    return cv3_norm2(e) / (R(2.0) * GJ_VACUUM_IMPEDANCE);
}

#endif
