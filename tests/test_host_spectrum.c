/* Spectral colour: CIE tables, WSS fits, wavelength sampler, colorimetry, uplift.
 * Reference data: tests/data/cie/ (copies of shared/reference/cie and the Mitsuba
 * 3.9.1 cornell spectra; see the README there). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "film/film.h"
#include "spectral/spectrum.h"
#include "kernels/spectral/uplift.h"
#include "kernels/spectral/wavelength.h"

#define DATA GJPT_SOURCE_DIR "/tests/data/cie/"
#define CIE_DATA GJPT_SOURCE_DIR "/data/cie/"

/* Reads a numeric CSV with a header line: up to maxrows rows of ncol columns. */
static int read_csv(const char *path, int ncol, double *out, int maxrows)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    char line[1024];
    int rows = 0;
    if (!fgets(line, sizeof line, f)) rows = -1;
    while (rows >= 0 && rows < maxrows && fgets(line, sizeof line, f)) {
        char *p = line;
        for (int c = 0; c < ncol; c++) {
            char *end;
            out[rows * ncol + c] = strtod(p, &end);
            if (end == p) {
                fclose(f);
                return -1;
            }
            p = end + (*end == ',');
        }
        rows++;
    }
    fclose(f);
    return rows;
}

static double cie[GJ_CIE_COUNT * 4];

static int setup(void **state)
{
    (void)state;
    return read_csv(CIE_DATA "cie1931_2deg_cmf_1nm.csv", 4, cie, GJ_CIE_COUNT) == GJ_CIE_COUNT ? 0 : -1;
}

/* The generated C tables are the CSV's values. */
static void test_cie_tables_match_csv(void **state)
{
    (void)state;
    double sx = 0, sy = 0, sz = 0;
    for (int i = 0; i < GJ_CIE_COUNT; i++) {
        assert_int_equal((int)cie[4 * i], 360 + i);
        assert_float_equal(gj_cie1931_xbar[i], (float)cie[4 * i + 1], 0.0);
        assert_float_equal(gj_cie1931_ybar[i], (float)cie[4 * i + 2], 0.0);
        assert_float_equal(gj_cie1931_zbar[i], (float)cie[4 * i + 3], 0.0);
        sx += gj_cie1931_xbar[i];
        sy += gj_cie1931_ybar[i];
        sz += gj_cie1931_zbar[i];
    }
    /* Reference README section 4: 1 nm sums. */
    assert_float_equal(sx, 106.8655, 1e-4);
    assert_float_equal(sy, 106.8569, 1e-4);
    assert_float_equal(sz, 106.8923, 1e-4);
}

/* WSS 2013 fits (float, kernels/spectral/wavelength.h) vs the reference values. */
static void test_wss_fit(void **state)
{
    (void)state;
    static double ref[GJ_CIE_COUNT * 4];
    assert_int_equal(read_csv(DATA "wss2013_multilobe_fit_1nm.csv", 4, ref, GJ_CIE_COUNT), GJ_CIE_COUNT);
    double worst = 0;
    for (int i = 0; i < GJ_CIE_COUNT; i++) {
        float l = (float)ref[4 * i];
        double d[3] = {fabs(gj_wss_xbar(l) - ref[4 * i + 1]), fabs(gj_wss_ybar(l) - ref[4 * i + 2]),
                       fabs(gj_wss_zbar(l) - ref[4 * i + 3])};
        for (int k = 0; k < 3; k++) worst = d[k] > worst ? d[k] : worst;
    }
    printf("WSS fit: max |float - reference| = %.3g\n", worst);
    assert_true(worst < 1e-6);
}

/* A constant unit spectrum gives the XYZ of the equal-energy illuminant. */
static void test_equal_energy_exact(void **state)
{
    (void)state;
    double s[GJ_CIE_COUNT], xyz[3];
    for (int i = 0; i < GJ_CIE_COUNT; i++) s[i] = 1.0;
    gj_spectrum_to_xyz(s, xyz);
    /* 106.8655 / 106.8569 and 106.8923 / 106.8569 (README section 4); the
     * trapezoid end corrections change these by < 2e-6. */
    assert_float_equal(xyz[0], 1.0000805, 1e-5);
    assert_float_equal(xyz[1], 1.0, 1e-12);
    assert_float_equal(xyz[2], 1.0003313, 1e-5);
    assert_float_equal(gj_cie_y_integral(), 106.8569 - 0.5 * (cie[2] + cie[4 * 470 + 2]), 1e-4);
}

/* D65 (1 nm linear, 360..780, 0 beyond as in the reference fact) -> sRGB (1, 1, 1). */
static void test_d65_white(void **state)
{
    (void)state;
    double s[GJ_CIE_COUNT], xyz[3], rgb[3];
    for (int i = 0; i < GJ_CIE_COUNT; i++) s[i] = i <= 420 ? gj_d65(360.0f + i) : 0.0;
    gj_spectrum_to_xyz(s, xyz);
    double y = xyz[1];
    for (int k = 0; k < 3; k++) xyz[k] /= y;
    assert_float_equal(xyz[0], 0.95047, 2e-5);
    assert_float_equal(xyz[2], 1.08883, 2e-5);
    gj_xyz_to_rgb(xyz, rgb);
    assert_float_equal(rgb[0], 1.0000, 2e-4);
    assert_float_equal(rgb[1], 1.0001, 2e-4);
    assert_float_equal(rgb[2], 0.9998, 2e-4);
    /* The 5 nm table interpolated = the reference 1 nm linear D65. */
    static double ref[421 * 2];
    assert_int_equal(read_csv(DATA "d65_spd_1nm_linear.csv", 2, ref, 421), 421);
    for (int i = 0; i < 421; i++) assert_float_equal(gj_d65((float)ref[2 * i]), ref[2 * i + 1], 2e-4);
}

/* Normalised D65 with unit luminance, the 360..830 table: an RGB (1,1,1) emitter
 * (f = 2, s = 1/2 exactly for grey) is white. Our CIE table differs from
 * Mitsuba's by 0.1% in integral(ybar), so Y is 1 only to ~1e-3. */
static void test_d65_normalized_is_unit_white(void **state)
{
    (void)state;
    double s[GJ_CIE_COUNT], xyz[3], rgb[3];
    for (int i = 0; i < GJ_CIE_COUNT; i++) s[i] = gj_d65_normalized(gj_d65_5nm, 360.0f + i);
    gj_spectrum_to_xyz(s, xyz);
    gj_xyz_to_rgb(xyz, rgb);
    printf("D65/98.997 -> XYZ (%.5f %.5f %.5f) sRGB (%.5f %.5f %.5f)\n", xyz[0], xyz[1], xyz[2],
           rgb[0], rgb[1], rgb[2]);
    for (int k = 0; k < 3; k++) assert_float_equal(rgb[k], 1.0, 2e-3);
}

/* The pdf is a density: > 0 everywhere on [360, 830], integral 1, 0 outside. */
static void test_pdf_positive_normalised(void **state)
{
    (void)state;
    size_t n;
    const float *t = gj_wavelength_table(&n);
    assert_int_equal(n, GJ_WAVELENGTH_TABLE_SIZE);
    double integral = 0, pmin = 1e30;
    const int sub = 100;
    for (int i = 0; i < 470 * sub; i++) {
        float l = 360.0f + (i + 0.5f) / sub;
        double p = gj_wavelength_pdf(l);
        pmin = p < pmin ? p : pmin;
        integral += p / sub;
    }
    for (int i = 0; i < GJ_CIE_COUNT; i++) pmin = t[i] < pmin ? t[i] : pmin;
    printf("wavelength pdf: min %.3g /nm, integral %.9f\n", pmin, integral);
    assert_true(pmin >= 0.5 * 0.02 / 470); /* at least half the uniform part */
    assert_float_equal(integral, 1.0, 1e-6);
    assert_float_equal(gj_wavelength_pdf(359.9f), 0.0, 0.0);
    assert_float_equal(gj_wavelength_pdf(830.1f), 0.0, 0.0);
    assert_true(gj_wavelength_pdf(360.0f) > 0 && gj_wavelength_pdf(830.0f) > 0);
    /* The nodes are the normalised WSS mixture. */
    double z = 0;
    for (int i = 0; i < GJ_CIE_COUNT; i++)
        z += (i == 0 || i == 470 ? 0.5 : 1.0) * gj_wavelength_mixture(360 + i);
    for (int i = 0; i < GJ_CIE_COUNT; i += 7)
        assert_float_equal(t[i], gj_wavelength_mixture(360 + i) / z, 1e-7 * t[i]);
}

/* Inverse CDF: CDF(sample(u)) = u; monotone; the returned pdf is gj_wavelength_pdf. */
static void test_inverse_cdf_exact(void **state)
{
    (void)state;
    double worst = 0;
    float prev = 0;
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        float u = (float)i / n, pdf;
        float l = gj_wavelength_sample(u, &pdf);
        assert_true(l >= 360.0f && l <= 830.0f);
        assert_true(l >= prev);
        prev = l;
        assert_true(pdf == gj_wavelength_pdf(l)); /* bit-exact, same formula */
        double e = fabs(gj_wavelength_cdf(l) - u);
        worst = e > worst ? e : worst;
    }
    float pdf;
    float lmax = gj_wavelength_sample(0x1.fffffep-1f, &pdf);
    printf("inverse CDF: max |CDF(sample(u)) - u| = %.3g, sample(1-2^-24) = %.5f nm\n", worst, lmax);
    assert_true(worst < 1e-6);
    assert_true(lmax > 829.9f && lmax <= 830.0f);
    /* Out-of-range u stays in range with a positive pdf. */
    assert_float_equal(gj_wavelength_sample(1.0f, &pdf), 830.0, 0.0);
    assert_true(pdf > 0);
    assert_float_equal(gj_wavelength_sample(-0.5f, &pdf), 360.0, 0.0);
    assert_true(pdf > 0);
    assert_float_equal(gj_wavelength_sample(NAN, &pdf), 360.0, 0.0);
    assert_true(pdf > 0);
}

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Monte Carlo: E[cmf(l) / (p(l) integral ybar)] with l from the sampler, iid u,
 * is the equal-energy XYZ. Bound: 5 standard errors (sample variance), a false
 * failure chance of 6e-7 by the CLT at N = 2^20. */
static void test_equal_energy_monte_carlo(void **state)
{
    (void)state;
    const int n = 1 << 20;
    double s1[3] = {0}, s2[3] = {0}, ynorm = gj_cie_y_integral();
    uint64_t rng = 12345;
    for (int i = 0; i < n; i++) {
        float u = (float)(splitmix(&rng) >> 40) * 0x1p-24f, pdf, c[3];
        float l = gj_wavelength_sample(u, &pdf);
        gj_cmf_eval(l, c);
        for (int k = 0; k < 3; k++) {
            double v = c[k] / (pdf * ynorm);
            s1[k] += v;
            s2[k] += v * v;
        }
    }
    double expect[3] = {1.0000805, 1.0, 1.0003313};
    for (int k = 0; k < 3; k++) {
        double mean = s1[k] / n, var = s2[k] / n - mean * mean, se = sqrt(var / n);
        printf("MC equal energy %c: %.6f +- %.6f (relative variance per sample %.3f)\n", "XYZ"[k],
               mean, se, var / (mean * mean));
        assert_true(fabs(mean - expect[k]) < 5 * se);
    }
}

/* The mixture's design (tools/gen_cie_tables.py, choose_sampling_weights): the
 * relative variance per sample of linear Rec.709 R, G, B of D65 light is at most
 * 4.43 (R and B; G 2.48). Monte Carlo over 2^20 samples estimates it within ~1%
 * (its own standard error), so 4.6 fails only if the weights or the sampler change
 * for the worse; the weights of the XYZ design of the first version gave R 7.4. */
static void test_rgb_variance_design(void **state)
{
    (void)state;
    const int n = 1 << 20;
    double s1[3] = {0}, s2[3] = {0};
    uint64_t rng = 6789;
    for (int i = 0; i < n; i++) {
        float u = (float)(splitmix(&rng) >> 40) * 0x1p-24f, pdf, c[3];
        float l = gj_wavelength_sample(u, &pdf);
        gj_cmf_eval(l, c);
        double e = gj_d65(l) / pdf;
        for (int k = 0; k < 3; k++) {
            double v = e * (gj_xyz_to_linear_srgb[k][0] * c[0] + gj_xyz_to_linear_srgb[k][1] * c[1] +
                            gj_xyz_to_linear_srgb[k][2] * c[2]);
            s1[k] += v;
            s2[k] += v * v;
        }
    }
    for (int k = 0; k < 3; k++) {
        double mean = s1[k] / n, rv = (s2[k] / n - mean * mean) / (mean * mean);
        printf("D65 %c: relative variance per sample %.3f\n", "RGB"[k], rv);
        assert_true(rv < 4.6);
    }
}

/* Stratification: the first n u of a pixel leave no gap wider than 3/n
 * (three-gap theorem for the golden-ratio sequence: gaps < 2.62/n), and
 * different pixels are rotated differently. */
static void test_stratified_u(void **state)
{
    (void)state;
    enum { N = 64 };
    for (unsigned px = 0; px < 200; px += 13) {
        float u[N];
        for (int i = 0; i < N; i++) {
            u[i] = gj_wavelength_u(px, i);
            assert_true(u[i] >= 0.0f && u[i] < 1.0f);
        }
        /* sort */
        for (int i = 1; i < N; i++)
            for (int j = i; j > 0 && u[j - 1] > u[j]; j--) {
                float t = u[j]; u[j] = u[j - 1]; u[j - 1] = t;
            }
        float gap = u[0] + 1.0f - u[N - 1];
        for (int i = 1; i < N; i++) gap = fmaxf(gap, u[i] - u[i - 1]);
        assert_true(gap < 3.0f / N);
    }
    assert_true(gj_wavelength_u(0, 0) != gj_wavelength_u(1, 0));
}

/* Stratified wavelengths per pixel: the per-pixel error of a constant spectrum
 * at 64 spp is far below the iid standard error (sqrt(0.9/64) = 0.12). */
static void test_stratified_error(void **state)
{
    (void)state;
    double ynorm = gj_cie_y_integral(), worst = 0;
    for (unsigned px = 0; px < 1000; px++) {
        double y = 0;
        for (int i = 0; i < 64; i++) {
            float pdf, c[3];
            float l = gj_wavelength_sample(gj_wavelength_u(px, i), &pdf);
            gj_cmf_eval(l, c);
            y += c[1] / (pdf * ynorm);
        }
        worst = fmax(worst, fabs(y / 64 - 1.0));
    }
    printf("stratified 64 spp, constant spectrum: worst pixel |Y - 1| = %.4f\n", worst);
    assert_true(worst < 0.05);
}

/* ---- uplift --------------------------------------------------------------- */

static cJSON *mitsuba;

static cJSON *load_json(const char *path)
{
    size_t n = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc(n + 1);
    if (fread(buf, 1, n, f) != n) n = 0;
    buf[n] = 0;
    fclose(f);
    cJSON *j = cJSON_Parse(buf);
    free(buf);
    return j;
}

static double jnum(const cJSON *a, int i) { return cJSON_GetArrayItem(a, i)->valuedouble; }

/* Mitsuba's own coefficients through our gj_sigmoid_eval give Mitsuba's curves. */
static void test_sigmoid_eval_vs_mitsuba(void **state)
{
    (void)state;
    mitsuba = load_json(DATA "cornell_spectra_mitsuba.json");
    assert_non_null(mitsuba);
    const char *names[] = {"white", "red", "green"};
    cJSON *refl = cJSON_GetObjectItem(mitsuba, "reflectance");
    for (int m = 0; m < 3; m++) {
        cJSON *e = cJSON_GetObjectItem(refl, names[m]);
        cJSON *co = cJSON_GetObjectItem(e, "sigmoid_coeffs"), *v = cJSON_GetObjectItem(e, "values");
        float c[3] = {(float)jnum(co, 0), (float)jnum(co, 1), (float)jnum(co, 2)};
        double worst = 0;
        for (int i = 0; i < GJ_CIE_COUNT; i++)
            worst = fmax(worst, fabs(gj_sigmoid_spectrum(c, 360.0f + i) - jnum(v, i)));
        printf("sigmoid eval of Mitsuba's %s coefficients: max diff %.3g\n", names[m], worst);
        assert_true(worst < 2e-6);
    }
    /* The D65 table normalised = Mitsuba's normalised D65 (float32 evaluations
     * as stored with 7 digits: they differ by up to 1.0e-6 relative). */
    cJSON *d = cJSON_GetObjectItem(mitsuba, "cie_d65_normalized");
    for (int i = 0; i < GJ_CIE_COUNT; i++)
        assert_float_equal(gj_d65_normalized(gj_d65_5nm, 360.0f + i), jnum(d, i), 2e-6 * jnum(d, i));
    /* gj_sigmoid at extreme arguments: bounded, monotone, no NaN. */
    assert_float_equal(gj_sigmoid(0.0f), 0.5, 0.0);
    assert_float_equal(gj_sigmoid(1e30f), 1.0, 0.0);
    assert_float_equal(gj_sigmoid(-1e30f), 0.0, 1e-30);
    assert_float_equal(gj_sigmoid(-100.0f), 0.5 * (1 - 100 / sqrt(10001.0)), 1e-11);
    assert_float_equal(gj_sigmoid(1.0f), 0.5 + 0.5 / sqrt(2.0), 1e-7);
    assert_float_equal(gj_sigmoid(1.0000001f), 0.5 + 0.5 / sqrt(2.0), 1e-7);
}

/* Our own table (tools/rgb2spec_opt.c) against Mitsuba's uplift of the cornell
 * reflectances and the light: max spectral difference, and the colours they
 * integrate to. */
static void test_uplift_vs_mitsuba(void **state)
{
    (void)state;
    char err[4352];
    if (gj_uplift_init(NULL, err, sizeof err)) fail_msg("%s", err);
    const char *names[] = {"white", "red", "green"};
    cJSON *refl = cJSON_GetObjectItem(mitsuba, "reflectance");
    for (int m = 0; m < 3; m++) {
        cJSON *e = cJSON_GetObjectItem(refl, names[m]);
        cJSON *rgbj = cJSON_GetObjectItem(e, "rgb"), *v = cJSON_GetObjectItem(e, "values");
        float rgb[3] = {(float)jnum(rgbj, 0), (float)jnum(rgbj, 1), (float)jnum(rgbj, 2)}, c[3];
        assert_int_equal(gj_rgb_to_sigmoid(rgb, c), 0);
        double worst = 0, s[GJ_CIE_COUNT], xyz[3], back[3];
        for (int i = 0; i < GJ_CIE_COUNT; i++) {
            s[i] = gj_sigmoid_spectrum(c, 360.0f + i);
            worst = fmax(worst, fabs(s[i] - jnum(v, i)));
        }
        /* The reflectance under D65 integrates back to its RGB (the fit's goal). */
        for (int i = 0; i < GJ_CIE_COUNT; i++) s[i] *= gj_d65_normalized(gj_d65_5nm, 360.0f + i);
        gj_spectrum_to_xyz(s, xyz);
        gj_xyz_to_rgb(xyz, back);
        printf("uplift %s rgb (%.4f %.4f %.4f): c = (%.6g %.6g %.6g), max |ours - Mitsuba| = %.4f,"
               " round trip under D65 (%.4f %.4f %.4f)\n", names[m], rgb[0], rgb[1], rgb[2], c[0],
               c[1], c[2], worst, back[0], back[1], back[2]);
        assert_true(worst < 0.005); /* measured 0.0020 (red) */
        for (int k = 0; k < 3; k++) assert_float_equal(back[k], rgb[k], 0.01);
    }
    cJSON *light = cJSON_GetObjectItem(cJSON_GetObjectItem(mitsuba, "emission"), "light");
    cJSON *rgbj = cJSON_GetObjectItem(light, "rgb"), *v = cJSON_GetObjectItem(light, "values");
    float rgb[3] = {(float)jnum(rgbj, 0), (float)jnum(rgbj, 1), (float)jnum(rgbj, 2)}, f, c[3];
    assert_int_equal(gj_emission_params(rgb, &f, c), 0);
    assert_float_equal(f, cJSON_GetObjectItem(light, "factor_f")->valuedouble, 1e-4);
    double worst = 0, rel = 0;
    for (int i = 0; i < GJ_CIE_COUNT; i++) {
        double ours = gj_emission_eval(f, c, 360.0f + i), ref = jnum(v, i);
        worst = fmax(worst, fabs(ours - ref));
        rel = fmax(rel, fabs(ours - ref) / ref);
        /* The kernel path (lookup inside) gives the same. */
        assert_float_equal(gj_uplift_emission(gj_uplift_table(NULL), gj_d65_5nm, rgb[0], rgb[1],
                                              rgb[2], 360.0f + i), ours, 1e-5 * ours);
    }
    printf("uplift light emission: max |ours - Mitsuba| = %.4f (max relative %.4f)\n", worst, rel);
    assert_true(rel < 0.002); /* measured 0.0008 */
    /* White (1,1,1) emission -> sRGB (1,1,1) (to the CIE-table difference). */
    cJSON *w = cJSON_GetObjectItem(cJSON_GetObjectItem(mitsuba, "emission"), "white_1.0");
    v = cJSON_GetObjectItem(w, "values");
    float one[3] = {1, 1, 1};
    assert_int_equal(gj_emission_params(one, &f, c), 0);
    double s[GJ_CIE_COUNT], xyz[3], out[3];
    worst = 0;
    for (int i = 0; i < GJ_CIE_COUNT; i++) {
        s[i] = gj_emission_eval(f, c, 360.0f + i);
        worst = fmax(worst, fabs(s[i] - jnum(v, i)) / jnum(v, i));
    }
    gj_spectrum_to_xyz(s, xyz);
    gj_xyz_to_rgb(xyz, out);
    printf("white emission (1,1,1): max relative diff to Mitsuba %.2g, sRGB (%.5f %.5f %.5f)\n",
           worst, out[0], out[1], out[2]);
    assert_true(worst < 1e-3);
    for (int k = 0; k < 3; k++) assert_float_equal(out[k], 1.0, 3e-3);
}

/* Uplift of the RGB cube corners and random RGBs: bounded, and their colour
 * under D65 returns the RGB (the optimiser's objective; the residual is what the
 * sigmoid family and the trilinear lookup leave: measured 1.9e-3 at worst, near (0.79, 1, 1)). */
static void test_uplift_round_trip(void **state)
{
    (void)state;
    uint64_t rng = 99;
    double worst = 0, d65[GJ_CIE_COUNT], wxyz[3];
    float wrgb[3] = {0, 0, 0};
    /* The optimiser's illuminant: D65 scaled so that s = 1 has Y = 1 exactly
     * (Mitsuba's constant gives Y = 0.9989 with our CIE table). */
    for (int i = 0; i < GJ_CIE_COUNT; i++) d65[i] = gj_d65(360.0f + i);
    gj_spectrum_to_xyz(d65, wxyz);
    for (int i = 0; i < GJ_CIE_COUNT; i++) d65[i] /= wxyz[1];
    for (int n = 0; n < 300; n++) {
        float rgb[3], c[3];
        for (int k = 0; k < 3; k++) rgb[k] = (float)(splitmix(&rng) >> 40) * 0x1p-24f;
        if (n < 8) for (int k = 0; k < 3; k++) rgb[k] = (n >> k) & 1 ? 1.0f : 0.0f;
        assert_int_equal(gj_rgb_to_sigmoid(rgb, c), 0);
        double s[GJ_CIE_COUNT], xyz[3], back[3];
        for (int i = 0; i < GJ_CIE_COUNT; i++) {
            double r = gj_sigmoid_spectrum(c, 360.0f + i);
            assert_true(r >= 0.0 && r <= 1.0);
            s[i] = r * d65[i];
        }
        gj_spectrum_to_xyz(s, xyz);
        gj_xyz_to_rgb(xyz, back);
        for (int k = 0; k < 3; k++)
            if (fabs(back[k] - rgb[k]) > worst) {
                worst = fabs(back[k] - rgb[k]);
                memcpy(wrgb, rgb, sizeof wrgb);
            }
    }
    printf("uplift round trip (300 RGBs incl. corners): max |rgb' - rgb| = %.4f at (%.3f %.3f %.3f)\n",
           worst, wrgb[0], wrgb[1], wrgb[2]);
    assert_true(worst < 3e-3);
}

static void test_uplift_bad_file(void **state)
{
    (void)state;
    char err[4352];
    assert_int_not_equal(gj_uplift_init("/nonexistent/table.bin", err, sizeof err), 0);
    assert_non_null(strstr(err, "/nonexistent/table.bin"));
    assert_int_not_equal(gj_uplift_init(CIE_DATA "xyz_to_linear_srgb.csv", err, sizeof err), 0);
    assert_non_null(strstr(err, "bad header"));
    cJSON_Delete(mitsuba);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cie_tables_match_csv),
        cmocka_unit_test(test_wss_fit),
        cmocka_unit_test(test_equal_energy_exact),
        cmocka_unit_test(test_d65_white),
        cmocka_unit_test(test_d65_normalized_is_unit_white),
        cmocka_unit_test(test_pdf_positive_normalised),
        cmocka_unit_test(test_inverse_cdf_exact),
        cmocka_unit_test(test_equal_energy_monte_carlo),
        cmocka_unit_test(test_rgb_variance_design),
        cmocka_unit_test(test_stratified_u),
        cmocka_unit_test(test_stratified_error),
        cmocka_unit_test(test_sigmoid_eval_vs_mitsuba),
        cmocka_unit_test(test_uplift_vs_mitsuba),
        cmocka_unit_test(test_uplift_round_trip),
        cmocka_unit_test(test_uplift_bad_file),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
