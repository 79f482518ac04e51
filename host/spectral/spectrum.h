/* Spectral colour on the host: CIE tables, wavelength sampling tables to upload,
 * colour matching, XYZ <-> linear Rec.709, the Jakob-Hanika RGB uplift and D65
 * emission. The kernel-side counterparts are kernels/spectral/{wavelength,
 * illuminant,uplift}.h; the host evaluates those same headers (compiled as C), so
 * host and kernel formulas are one code. See docs/colour.md.
 *
 * Conventions: wavelengths in nm, 360..830; colours linear Rec.709 with D65 white;
 * XYZ normalised so that a constant unit spectrum has Y = 1 (division by the
 * integral of the tabulated ybar, gj_cie_y_integral()). */
#ifndef GJ_SPECTRUM_H
#define GJ_SPECTRUM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GJ_CIE_FIRST_NM 360
#define GJ_CIE_LAST_NM 830
#define GJ_CIE_COUNT 471  /* 1 nm steps */
#define GJ_D65_COUNT 95   /* 5 nm steps, 360..830 */

/* Generated tables (host/spectral/cie_tables.c, tools/gen_cie_tables.py). */
extern const float gj_cie1931_xbar[GJ_CIE_COUNT];
extern const float gj_cie1931_ybar[GJ_CIE_COUNT];
extern const float gj_cie1931_zbar[GJ_CIE_COUNT];
extern const float gj_d65_5nm[GJ_D65_COUNT];
extern const double gj_xyz_to_linear_srgb[3][3];  /* derived_from_primaries_d65 */
extern const double gj_linear_srgb_to_xyz[3][3];
extern const double gj_wavelength_mix_weights[3]; /* of the WSS fits of x, y, z */
extern const double gj_wavelength_uniform_fraction;

/* ---- wavelength sampling ------------------------------------------------- */

/* The table the kernels' gj_sample_wavelength reads (kernels/spectral/wavelength.h):
 * *count = 942 floats (pdf at the 471 nodes, then the CDF). Built once, static. */
const float *gj_wavelength_table(size_t *count);
/* p(lambda) in 1/nm, exactly the kernel's value for the same lambda; 0 outside
 * [360, 830]. */
float gj_wavelength_pdf(float lambda);
/* Host twin of the kernel's sampler (same code): lambda for u in [0, 1). */
float gj_wavelength_sample(float u, float *pdf);
/* The CDF of p at lambda, in double (for tests: sample(u) -> CDF = u). */
double gj_wavelength_cdf(float lambda);
/* The unnormalised mixture of the WSS fits at lambda (what the pdf interpolates). */
double gj_wavelength_mixture(double lambda);

/* ---- colour matching ----------------------------------------------------- */

/* CIE 1931 xbar, ybar, zbar at lambda, linearly interpolated in the 1 nm table;
 * 0 outside [360, 830]. */
void gj_cmf_eval(float lambda, float xyz[3]);
/* Integral of the piecewise-linear ybar over [360, 830] (trapezoid on the 1 nm
 * table) = 106.8569... : the XYZ normalisation. */
double gj_cie_y_integral(void);
/* XYZ of a spectrum given at the 471 nodes 360..830 nm (1 nm), exact integral of
 * its linear interpolation times the interpolated CMFs, over gj_cie_y_integral(). */
void gj_spectrum_to_xyz(const double spectrum[GJ_CIE_COUNT], double xyz[3]);
void gj_xyz_to_rgb(const double xyz[3], double rgb[3]);
void gj_rgb_to_xyz(const double rgb[3], double xyz[3]);

/* ---- illuminant ----------------------------------------------------------- */

/* The D65 table the kernels' gj_d65_eval reads: 95 floats, 360..830 nm, 5 nm. */
const float *gj_d65_table(size_t *count);
/* D65 relative SPD at lambda (linear interpolation, 5 nm table). */
float gj_d65(float lambda);

/* ---- RGB uplift (Jakob & Hanika 2019) ------------------------------------ */

/* Loads the coefficient table made by tools/rgb2spec_opt.c (`render` passes
 * gj_settings.rgb2spec). path NULL: <source dir>/data/rgb2spec_srgb.bin of the
 * compiled-in source dir.
 * Returns 0, or non-zero with a message naming the file and the problem. Loading
 * again replaces the table. */
int gj_uplift_init(const char *path, char *err, size_t errlen);
/* The loaded table as the kernels' gj_uplift_lookup reads it; loads the default
 * table on first use. NULL (message on stderr) when no table can be loaded. */
const float *gj_uplift_table(size_t *count);
/* Sigmoid coefficients (c0 nm^-2, c1 nm^-1, c2) of a reflectance RGB (clamped to
 * [0, 1]). Returns 0, non-zero (coefficients 0 = grey 0.5) when no table loads. */
int gj_rgb_to_sigmoid(const float rgb[3], float c[3]);
/* s(lambda) for coefficients c (kernels/spectral/uplift.h gj_sigmoid_eval). */
float gj_sigmoid_spectrum(const float c[3], float lambda);
/* Emission of an RGB emitter, Mitsuba 3's d65 plugin: with f = 2 max(rgb),
 * L(lambda) = f s_{rgb/f}(lambda) D65(lambda) / 98.99741751876255. Returns 0 or
 * non-zero when no table loads. For a constant emitter compute f and the
 * coefficients once: gj_emission_params, then gj_emission_eval. */
int gj_emission_params(const float rgb[3], float *f, float c[3]);
float gj_emission_eval(float f, const float c[3], float lambda);

#ifdef __cplusplus
}
#endif

#endif
