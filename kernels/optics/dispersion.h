/* Dispersive refractive indices n(lambda), lambda the vacuum wavelength in nm.
 *  - Sellmeier (1871): n^2 = 1 + sum_i B_i L^2 / (L^2 - C_i), L in micrometres, C_i in um^2;
 *  - Cauchy (1836): n = A + B / L^2 + C / L^4, L in micrometres;
 *  - KHR_materials_dispersion (Abbe number V_d = 20 / dispersion):
 *      n = max(n_d + (n_d - 1) / V_d * (523655 / lambda^2 - 1.5168), 1),
 *    a Cauchy fit through the d line (587.56 nm) whose F-C (486.13-656.27 nm) spread is
 *    (n_d - 1) / V_d (523655 = 1/(1/486.13^2 - 1/656.27^2), 1.5168 = 523655/587.56^2). */
#ifndef GJ_OPTICS_DISPERSION_H
#define GJ_OPTICS_DISPERSION_H

#include "math/real.h"

GJ_INLINE real gj_sellmeier(real3 b, real3 c, real lambda_nm)
{
    real l2 = lambda_nm * lambda_nm * R(1e-6);
    real n2 = R(1.0) + b.x * l2 / (l2 - c.x) + b.y * l2 / (l2 - c.y) + b.z * l2 / (l2 - c.z);
    return sqrt(fmax(n2, R(1.0)));
}

GJ_INLINE real gj_cauchy(real a, real b, real c, real lambda_nm)
{
    real il2 = R(1e6) / (lambda_nm * lambda_nm);
    return a + b * il2 + c * il2 * il2;
}

/* dispersion = 20 / V_d as KHR_materials_dispersion stores it; 0 = no dispersion. */
GJ_INLINE real gj_abbe_ior(real n_d, real dispersion, real lambda_nm)
{
    if (dispersion <= R(0.0))
        return n_d;
    real inv_v = dispersion / R(20.0);
    return fmax(n_d + (n_d - R(1.0)) * inv_v * (R(523655.0) / (lambda_nm * lambda_nm) - R(1.5168)), R(1.0));
}

#endif
