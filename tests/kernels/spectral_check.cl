/* Test kernel: the spectral headers on the device. One gj_spectral_sample per
 * work-item i (pixel i, sample `sample_index`): lambda from the stratified u,
 * stokes = (pdf, u, reflectance of rgb[i], emission of 20 rgb[i]) at lambda. */
#include "spectral/sample.h"
#include "spectral/uplift.h"
#include "spectral/wavelength.h"

__kernel void spectral_check(__global const float *wl_table, __global const float *uplift,
                             __global const float *d65, __global const float *rgb,
                             unsigned int sample_index, __global gj_spectral_sample *out, int n)
{
    int i = get_global_id(0);
    if (i >= n) return;
    float u = gj_wavelength_u((unsigned int)i, sample_index), pdf;
    float lambda = gj_sample_wavelength(wl_table, u, &pdf);
    float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    gj_spectral_sample s;
    s.pixel = (unsigned int)i;
    s.lambda = lambda;
    s.stokes[0] = pdf;
    s.stokes[1] = u;
    s.stokes[2] = gj_uplift_reflectance(uplift, r, g, b, lambda);
    s.stokes[3] = gj_uplift_emission(uplift, d65, 20.0f * r, 20.0f * g, 20.0f * b, lambda);
    out[i] = s;
}
