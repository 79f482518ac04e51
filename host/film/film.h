/* The film: reduces spectral samples (pixel, lambda, S0..S3) into per-pixel
 * XYZ sums and develops them into linear Rec.709 (D65) images.
 *
 * Each sample adds, for each Stokes component S_j, S_j * cmf(lambda) / (p(lambda) *
 * integral(ybar)) to the pixel's XYZ_j sum and 1 to its sample count (so one pass
 * of one sample per pixel is one spp). cmf: the TABULATED CIE 1931 2-degree
 * functions, linearly interpolated at 1 nm; p: the wavelength pdf of
 * kernels/spectral/wavelength.h (host/spectral/spectrum.h gj_wavelength_pdf). The pixel
 * value is the mean over its samples; XYZ -> RGB uses gj_xyz_to_linear_srgb.
 *
 * Pixel index = y * width + x, row 0 at the top (as EXR and PNG store images).
 * Sums are doubles. A film is not thread-safe: use one film per thread, then merge. */
#ifndef GJ_FILM_H
#define GJ_FILM_H

#include <stddef.h>
#include <stdint.h>

#include "kernels/spectral/sample.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gj_film gj_film;

/* NULL (message in err) for a bad size or no memory. */
gj_film *gj_film_create(int width, int height, char *err, size_t errlen);
void gj_film_destroy(gj_film *film);
void gj_film_clear(gj_film *film);
int gj_film_width(const gj_film *film);
int gj_film_height(const gj_film *film);

/* Adds n samples. A sample with pixel >= width*height is skipped (counted in
 * gj_film_rejected). A sample whose lambda lies outside [360, 830] or whose Stokes
 * values are not finite counts as a sample of its pixel with zero contribution
 * (counted in gj_film_nonfinite), so one bad path does not ruin an image. */
void gj_film_add_samples(gj_film *film, const gj_spectral_sample *samples, size_t n);
/* The same on up to `threads` threads (at most GJ_FILM_MAX_THREADS), each adding the samples
 * of one range of pixels: every pixel's samples are added in their order, so the sums are
 * those of gj_film_add_samples bit for bit, whatever the samples' order. Each thread reads
 * every sample's pixel and reduces its own (~2 ns a sample read against ~27 ns a sample
 * reduced on this VM), so a GPU's passes are not held up by one host core (render.c). */
#define GJ_FILM_MAX_THREADS 16
void gj_film_add_samples_threads(gj_film *film, const gj_spectral_sample *samples, size_t n, int threads);
/* dst += src; both the same size. Returns 0, non-zero on a size mismatch. */
int gj_film_merge(gj_film *dst, const gj_film *src, char *err, size_t errlen);

/* The film's exact state as 32-bit words, for checkpoints that a render resumes from and
 * partial renders that `render merge` adds up (host/film/film_state.h): per pixel
 * GJ_FILM_STATE_WORDS words, the sample count then the 12 double sums (S0..S3 x X, Y, Z) as
 * (low, high) word pairs of their IEEE-754 bits. words: npix * GJ_FILM_STATE_WORDS. */
#define GJ_FILM_SUMS 12
#define GJ_FILM_STATE_WORDS (1 + 2 * GJ_FILM_SUMS)
void gj_film_export_words(const gj_film *film, uint32_t *words);
/* Replaces the film's sums and counts with the words' (the same layout). */
void gj_film_import_words(gj_film *film, const uint32_t *words);
/* The rejected and non-finite sample counters (kept with the state). */
void gj_film_set_counters(gj_film *film, uint64_t rejected, uint64_t nonfinite);

/* Developed images, floats, pixel-major, row 0 at the top; 0 where no sample.
 * rgb, xyz: width*height*3 (S0 = intensity).
 * stokes: 4 planes of width*height*3: stokes[(j * width*height + pixel) * 3 + c]
 * is component c (R, G, B) of S_j. */
void gj_film_resolve_rgb(const gj_film *film, float *rgb);
void gj_film_resolve_xyz(const gj_film *film, float *xyz);
void gj_film_resolve_stokes(const gj_film *film, float *stokes);
/* Stokes in XYZ, same layout as gj_film_resolve_stokes. */
void gj_film_resolve_stokes_xyz(const gj_film *film, float *stokes_xyz);

/* Samples per pixel: width*height counts. */
const uint32_t *gj_film_counts(const gj_film *film);
uint32_t gj_film_min_spp(const gj_film *film);
uint32_t gj_film_max_spp(const gj_film *film);
uint64_t gj_film_total_samples(const gj_film *film);
uint64_t gj_film_rejected(const gj_film *film);
uint64_t gj_film_nonfinite(const gj_film *film);

#ifdef __cplusplus
}
#endif

#endif
