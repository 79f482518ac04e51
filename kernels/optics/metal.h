/* Complex indices of conductors.
 *  - Tabulated metals (host/spectral/metals.h): n + ik at 1 nm over 360-830 nm, uploaded as one
 *    float buffer, metal after metal (GJ_METAL_SAMPLES pairs each), linearly interpolated.
 *  - glTF metallic base colour to a complex index: Gulbrandsen 2014, "Artist Friendly
 *    Metallic Fresnel" (JCGT 3(4)), eqs. 6-7: from the normal-incidence reflectance r and
 *    an edge tint g in [0, 1),
 *        n = g (1 - r)/(1 + r) + (1 - g) (1 + sqrt r)/(1 - sqrt r)
 *        k = sqrt( (r (n + 1)^2 - (n - 1)^2) / (1 - r) ),
 *    which reproduces R(0) = ((n-1)^2 + k^2)/((n+1)^2 + k^2) = r exactly. gjpt applies it
 *    per wavelength to the uplifted base-colour spectrum. */
#ifndef GJ_OPTICS_METAL_H
#define GJ_OPTICS_METAL_H

#include "math/complex.h"

#define GJ_METAL_LAMBDA_MIN 360
#define GJ_METAL_SAMPLES 471

GJ_INLINE cplx gj_metal_ior(__global const float *nk, int metal, real lambda_nm)
{
    real x = clamp(lambda_nm - (real)GJ_METAL_LAMBDA_MIN, R(0.0), (real)(GJ_METAL_SAMPLES - 1));
    int i = min((int)x, GJ_METAL_SAMPLES - 2);
    real f = x - (real)i;
    __global const float *t = nk + 2 * (metal * GJ_METAL_SAMPLES + i);
    return cx((real)t[0] * (R(1.0) - f) + (real)t[2] * f, (real)t[1] * (R(1.0) - f) + (real)t[3] * f);
}

GJ_INLINE cplx gj_gulbrandsen_ior(real r, real g)
{
    r = clamp(r, R(0.0), R(0.9999));
    g = clamp(g, R(0.0), R(1.0));
    real sr = sqrt(r);
    real n = g * (R(1.0) - r) / (R(1.0) + r) + (R(1.0) - g) * (R(1.0) + sr) / (R(1.0) - sr);
    real k2 = (r * (n + R(1.0)) * (n + R(1.0)) - (n - R(1.0)) * (n - R(1.0))) / (R(1.0) - r);
    return cx(n, sqrt(fmax(k2, R(0.0))));
}

#endif
