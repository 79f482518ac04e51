/* What a straight stretch inside a medium does to the light (PHYSICS.md s. 4), for the path's
 * segments (shade/medium.h) and the shadow rays (stages/shadow.cl) alike:
 *  - the medium's Jones matrix X = gj_medium_segment(desc, w, lambda, k0, l) (absorption,
 *    birefringence, optical activity; w the direction of light travel);
 *  - KHR_materials_volume attenuation, intensity c(lambda)^(l/d), as an amplitude factor;
 *  - with `scattering`: the extinction by scattering exp(-sigma_s l) in intensity. A path's
 *    segment leaves it out (its free flight is sampled with that pdf, media/scatter.h); a
 *    shadow ray, which cannot scatter, applies it.
 * Where the phase of a path is concerned only ratios matter (media.h drops the common one). */
#ifndef GJ_MEDIA_TRANSFER_H
#define GJ_MEDIA_TRANSFER_H

#include "media/scatter.h"
#include "optics/media.h"
#include "render/optics_gpu.h"
#include "spectral/uplift.h"

#define GJ_K0_PER_METRE_F(lambda_nm) (6.283185307f / ((lambda_nm) * 1e-9f))

/* Amplitude factor of KHR attenuation and (scattering != 0) scattering extinction over len. */
GJ_INLINE float gj_medium_amplitude(__global const gj_gpu_optics *mo, __global const gj_medium_desc *md, float lambda,
                                    float len, int scattering)
{
    float log_a = 0.0f;
    if (mo->att[3] > 0.0f) {   /* KHR_materials_volume: intensity decays as c(lambda)^(l/d) */
        float c = fmax(gj_sigmoid_eval(mo->att[0], mo->att[1], mo->att[2], lambda), 1e-6f);
        log_a = 0.5f * log(c) * len / mo->att[3];
    }
    if (scattering) log_a -= 0.5f * gj_medium_sigma_s(md, lambda) * len;
    return log_a != 0.0f ? exp(log_a) : 1.0f;
}

#ifndef GJ_NO_POLARIZATION
/* The Jones matrix of len inside the medium of material mo, light travelling along w. */
GJ_INLINE cmat3 gj_medium_transfer(__global const gj_gpu_optics *mo, __global const gj_medium_desc *media, float3 w,
                                   float lambda, float len, int scattering)
{
    __global const gj_medium_desc *md = &media[mo->medium];
    cmat3 X = gj_medium_segment(md, w, lambda, GJ_K0_PER_METRE_F(lambda), len);
    float a = gj_medium_amplitude(mo, md, lambda, len, scattering);
    return a != 1.0f ? cm3_scale(X, a) : X;
}
#endif

/* The unpolarized intensity transmittance of the same stretch (GJ_NO_POLARIZATION). */
GJ_INLINE float gj_medium_transfer_scalar(__global const gj_gpu_optics *mo, __global const gj_medium_desc *media,
                                          float lambda, float len, int scattering)
{
    __global const gj_medium_desc *md = &media[mo->medium];
    float a = gj_medium_amplitude(mo, md, lambda, len, scattering);
    float2 nm = gj_medium_mean_index(md, lambda);
    return a * a * exp(-2.0f * GJ_K0_PER_METRE_F(lambda) * nm.y * len);
}

#endif
