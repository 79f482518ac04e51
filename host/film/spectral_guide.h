/* The per-pixel wavelength guide (--spectral-guide; kernels/spectral/wavelength_guide.h):
 * built from a pilot render's samples (its own seed, host/render/render.c), so that it is a
 * function of the scene, the options and the seed only, never of the render's own passes:
 * resume, split renders and several devices stay bit-exact.
 *
 * Per tile of tile x tile pixels and per bin of equal p0 mass, the target mass
 *   Q_k = sum over the tile's pilot samples in bin k of |S0| ||rgbbar(lambda)|| / p0(lambda),
 * an estimate of the integral over the bin of |L(lambda)| ||rgbbar(lambda)|| (rgbbar: the
 * linear Rec.709 colour matching functions; the pdf proportional to |L| ||rgbbar|| minimises
 * the sum of the R, G, B variances of a one-wavelength estimate), mixed with p0:
 *   mass_k = alpha / K + (1 - alpha) Q_k / sum_j Q_j     (p0 alone where the sum is 0).
 *
 * Mode 1 (gj_spectral_guide_set_mode) takes |L| from the tile's mean pilot RGB instead, as a
 * smooth spectrum: L(lambda) = the RGB emitter spectrum of that colour (D65 times its
 * uplift, gj_emission_params), Q_k its integral times ||rgbbar|| over the bin: the samples'
 * noise then moves only the tile's colour, not single bins. Mode 3 (the default of `on`) is
 * mode 1 against ||rgbbar|| + ybar / 2: the pdf a mixture of the one that minimises the R, G,
 * B variances (|L| ||rgbbar||) and the one that minimises the luminance's (|L| ybar), which
 * keeps nearly all of mode 1's RGB gain without its luminance cost (bench/chroma.md). */
#ifndef GJ_FILM_SPECTRAL_GUIDE_H
#define GJ_FILM_SPECTRAL_GUIDE_H

#include <stddef.h>

#include "kernels/spectral/sample.h"

typedef struct gj_spectral_guide gj_spectral_guide;

/* NULL on bad arguments (tile >= 1, 0 < alpha <= 1) or no memory. */
gj_spectral_guide *gj_spectral_guide_create(int width, int height, int tile, float alpha);
void gj_spectral_guide_destroy(gj_spectral_guide *g);
/* 0 (default): Q_k from the samples in bin k; 1: from the tile's mean RGB, uplifted; 2: as 1
 * with ||rgbbar - Y(rgbbar) (1, 1, 1)|| (the chroma's matching functions) for ||rgbbar||; 3: as 1
 * with ||rgbbar|| + ybar / 2. */
void gj_spectral_guide_set_mode(gj_spectral_guide *g, int mode);
/* The pilot's samples (as the film takes them). */
void gj_spectral_guide_add_samples(gj_spectral_guide *g, const gj_spectral_sample *s, size_t n);
/* The kernel table (malloc'd, *count floats), or NULL (no memory). */
float *gj_spectral_guide_table(const gj_spectral_guide *g, size_t *count);
/* The bin of lambda in the interior edges of the table (0 .. K-1), as the kernel finds it. */
int gj_spectral_guide_bin(const float *table, float lambda);
/* ||rgbbar(lambda)|| (Euclidean norm of the linear Rec.709 matching functions, WSS fits). */
double gj_spectral_guide_cmf_norm(float lambda);

#endif
