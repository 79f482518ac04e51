/* The analytic polarized sky of `--sky` (docs/sky.md): single-scattering radiance of a
 * plane-parallel atmosphere of air molecules (Rayleigh) and aerosol (Angstrom turbidity,
 * Preetham et al. 1999), its degree of polarization by the Rayleigh sky model, the sun's
 * transmittance. Scalar functions only: this header compiles as C too, so the host's table
 * of the sampler (host/device/sky.c) and the tests evaluate the same formulas as the kernels
 * (kernels/lights/sky.h adds the directions and the coherency matrix).
 *
 * Optical depths at sea level, vertical (lambda in nm):
 *   tau_R = 0.008569 l^-4 (1 + 0.0113 l^-2 + 0.00013 l^-4), l in um (Hansen & Travis 1974, eq. 2.30)
 *   tau_A = beta (l / 1 um)^-alpha, alpha = 1.3, beta = 0.04608 T - 0.04586 (Preetham 1999, app. A.2)
 * Phase functions (normalized: their mean over the sphere is 1):
 *   P_R(c) = 3 / (4 (1 + 2 g')) [(1 + 3 g') + (1 - g') c^2], g' = rho / (2 - rho), rho = 0.0279
 *            (air's depolarization factor, Young 1980; Chandrasekhar 1950 s. 18)
 *   P_A(c) = Henyey-Greenstein, g = 0.7, unpolarized (a Mie-like forward peak)
 * Single scattering, sun air mass m0, view air mass m (Kasten & Young 1989), the two
 * species mixed in the same proportion at every height (one optical-depth scale):
 *   L = E0 S(lambda) / (4 pi) * (tau_R P_R + tau_A P_A) / tau * m (exp(-tau m0) - exp(-tau m)) / (m - m0)
 * (the plane-parallel solution with 1/mu replaced by the air masses; its m -> m0 limit is
 * m tau exp(-tau m)). Degree of linear polarization, the Rayleigh sky model:
 *   DoLP(gamma) = d_max sin^2 gamma / (1 + cos^2 gamma),
 *   d_max = tau_R P_R,pol(90) / (tau_R P_R(90) + tau_A P_A(90)), P_R,pol(90) = 3 (1 - g') / (4 (1 + 2 g'))
 * i.e. d_max is the exact single-scattering DoLP of the mixture 90 degrees from the sun
 * (0.9457 for pure air: (1 - rho)/(1 + rho)). */
#ifndef GJ_LIGHTS_SKY_MODEL_H
#define GJ_LIGHTS_SKY_MODEL_H

#include "compat.h"

#ifdef __OPENCL_VERSION__
#define GJ_SKY_EXP(x) exp(x)
#define GJ_SKY_LOG(x) log(x)
#define GJ_SKY_ACOS(x) acos(x)
#define GJ_SKY_POW(x, y) pow(x, y)
#define GJ_SKY_FMAX(x, y) fmax(x, y)
#else
#include <math.h>
#define GJ_SKY_EXP(x) expf(x)
#define GJ_SKY_LOG(x) logf(x)
#define GJ_SKY_ACOS(x) acosf(x)
#define GJ_SKY_POW(x, y) powf(x, y)
#define GJ_SKY_FMAX(x, y) fmaxf(x, y)
#endif

#define GJ_SKY_RHO 0.0279f              /* depolarization factor of air (Young 1980) */
#define GJ_SKY_GPRIME (GJ_SKY_RHO / (2.0f - GJ_SKY_RHO))
#define GJ_SKY_ANGSTROM_ALPHA 1.3f      /* Angstrom exponent (Preetham 1999) */
#define GJ_SKY_AEROSOL_G 0.7f           /* Henyey-Greenstein asymmetry of the aerosol */
#define GJ_SKY_SUN_RADIUS 4.6542e-3f    /* angular radius of the sun, rad (0.2667 deg) */
#define GJ_SKY_INV_4PI 0.07957747154594767f

/* The sky's record, written by host/device/sky.c into env_tex (3 float4) when the
 * environment is GJ_ENV_SKY (its texels are not needed: the radiance is analytic):
 *   [0] sun direction (unit, toward the sun), E0 (the sun's illuminance outside the atmosphere)
 *   [1] beta (Angstrom), m0 (the sun's air mass), 1 - cos(sun radius), the sun's light index
 *   [2] the sun's solid angle 2 pi (1 - cos(sun radius)), 0, 0, 0 */
#define GJ_SKY_RECORD_FLOAT4S 3

/* Vertical Rayleigh optical depth of the standard atmosphere at sea level. */
GJ_INLINE float gj_sky_tau_rayleigh(float lambda_nm)
{
    float l = lambda_nm * 1e-3f, l2 = l * l, l4 = l2 * l2;
    return 0.008569f / l4 * (1.0f + 0.0113f / l2 + 0.00013f / l4);
}

/* Angstrom's turbidity coefficient beta of Preetham's turbidity T (T >= 1; 0 at T ~ 1). */
GJ_INLINE float gj_sky_angstrom_beta(float turbidity)
{
    return GJ_SKY_FMAX(0.04608f * turbidity - 0.04586f, 0.0f);
}

/* Vertical aerosol optical depth at lambda. */
GJ_INLINE float gj_sky_tau_aerosol(float beta, float lambda_nm)
{
    return beta * GJ_SKY_EXP(-GJ_SKY_ANGSTROM_ALPHA * GJ_SKY_LOG(lambda_nm * 1e-3f));
}

/* Relative optical air mass at cos(zenith angle) mu (Kasten & Young 1989); 0 below the horizon. */
GJ_INLINE float gj_sky_air_mass(float mu)
{
    if (!(mu >= 0.0f)) return 0.0f;
    float z = GJ_SKY_ACOS(mu > 1.0f ? 1.0f : mu) * 57.29577951308232f;
    return 1.0f / (mu + 0.50572f * GJ_SKY_POW(96.07995f - z, -1.6364f));
}

/* Rayleigh phase function with depolarization (mean 1 over the sphere), c = cos(gamma). */
GJ_INLINE float gj_sky_phase_rayleigh(float c)
{
    const float gp = GJ_SKY_GPRIME;
    return 0.75f / (1.0f + 2.0f * gp) * ((1.0f + 3.0f * gp) + (1.0f - gp) * c * c);
}

/* Henyey-Greenstein phase function (mean 1 over the sphere). */
GJ_INLINE float gj_sky_phase_aerosol(float c)
{
    const float g = GJ_SKY_AEROSOL_G;
    float q = 1.0f + g * g - 2.0f * g * c;
    return (1.0f - g * g) / (q * GJ_SQRTF(q));
}

/* (1 - exp(-x)) / x, stable near 0. */
GJ_INLINE float gj_sky_expm1_ratio(float x)
{
    if (x > -1e-3f && x < 1e-3f) return 1.0f - 0.5f * x + x * x * (1.0f / 6.0f);
    return (1.0f - GJ_SKY_EXP(-x)) / x;
}

/* The single-scattering path factor: m (exp(-tau m0) - exp(-tau m)) / (m - m0), written
 * as m tau exp(-tau m0) (1 - exp(-tau (m - m0))) / (tau (m - m0)). */
GJ_INLINE float gj_sky_path_factor(float tau, float m, float m0)
{
    return m * tau * GJ_SKY_EXP(-tau * m0) * gj_sky_expm1_ratio(tau * (m - m0));
}

/* d_max at lambda: the single-scattering DoLP of the mixture 90 degrees from the sun, for
 * vertical optical depths tau_r (molecules) and tau_a (aerosol). The quantity a transport
 * comparison uses (docs/sky.md): it does not depend on the geometry nor on the total depth. */
GJ_INLINE float gj_sky_dolp_90_depths(float tau_r, float tau_a)
{
    const float gp = GJ_SKY_GPRIME;
    float pol = 0.75f * (1.0f - gp) / (1.0f + 2.0f * gp);
    float den = tau_r * gj_sky_phase_rayleigh(0.0f) + tau_a * gj_sky_phase_aerosol(0.0f);
    return den > 0.0f ? tau_r * pol / den : 0.0f;
}

GJ_INLINE float gj_sky_dolp_max(float beta, float lambda_nm)
{
    return gj_sky_dolp_90_depths(gj_sky_tau_rayleigh(lambda_nm), gj_sky_tau_aerosol(beta, lambda_nm));
}

/* The Rayleigh sky model's DoLP at cos(gamma) = c from the sun. */
GJ_INLINE float gj_sky_dolp(float dmax, float c)
{
    float c2 = c * c;
    return dmax * (1.0f - c2) / (1.0f + c2);
}

/* Sky radiance relative to the sun's spectral irradiance outside the atmosphere
 * (E0 S(lambda) = 1), for a view at cos(zenith) mu_v > 0, the sun at air mass m0 and
 * cos(gamma) = c between them. 0 below the horizon (the ground is not part of the sky). */
GJ_INLINE float gj_sky_relative_radiance(float beta, float m0, float mu_v, float c, float lambda_nm)
{
    if (!(mu_v > 0.0f) || !(m0 > 0.0f)) return 0.0f;
    float tr = gj_sky_tau_rayleigh(lambda_nm), ta = gj_sky_tau_aerosol(beta, lambda_nm), tau = tr + ta;
    float phase = (tr * gj_sky_phase_rayleigh(c) + ta * gj_sky_phase_aerosol(c)) / tau;
    return GJ_SKY_INV_4PI * phase * gj_sky_path_factor(tau, gj_sky_air_mass(mu_v), m0);
}

/* Transmittance of the direct sun at air mass m0. */
GJ_INLINE float gj_sky_sun_transmittance(float beta, float m0, float lambda_nm)
{
    float tau = gj_sky_tau_rayleigh(lambda_nm) + gj_sky_tau_aerosol(beta, lambda_nm);
    return GJ_SKY_EXP(-tau * m0);
}

#endif
