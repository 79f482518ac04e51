/* One spectral sample as the kernels write it and the host film reduces it:
 * the pixel it belongs to (y * width + x, row 0 at the top), its wavelength in
 * nm, and the Stokes vector S0..S3 of the radiance carried at that wavelength
 * (NOT divided by the wavelength pdf: the film applies cmf(lambda)/p(lambda)).
 * 24 bytes, no padding; identical in OpenCL C and host C. */
#ifndef GJ_SPECTRAL_SAMPLE_H
#define GJ_SPECTRAL_SAMPLE_H

typedef struct gj_spectral_sample {
    unsigned int pixel;
    float lambda;
    float stokes[4];
} gj_spectral_sample;

#if !defined(__OPENCL_VERSION__) && !defined(__cplusplus)
_Static_assert(sizeof(gj_spectral_sample) == 24, "gj_spectral_sample must be 24 bytes");
#endif

#endif
