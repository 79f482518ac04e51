/* The guided wavelength pdf (kernels/spectral/wavelength_guide.h, host/film/spectral_guide.c),
 * on the host (the kernel header compiles as C): a guide built from synthetic pilot samples of
 * a saturated red and of a blue-green spectrum, mixed with p0 at alpha = 0.5, in the four modes:
 *  - every bin's mass is >= alpha / K and the C's end at 1;
 *  - the pdf p0(lambda) K (C_{k+1} - C_k) integrates to 1 over [360, 830];
 *  - wavelengths sampled through gj_guide_map_u and p0's CDF follow it (chi-square over
 *    10 nm bins against the pdf's own bin masses);
 *  - the weight p0 / p of a sampled wavelength is that of the bin u chose (the kernel's two
 *    searches agree, with gj_guide_keep_in_bin), so that E[f(lambda) w / p0] = integral of f
 *    (checked for ybar). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "common/test_util.h"
#include "film/spectral_guide.h"
#include "kernels/spectral/wavelength.h"
#include "kernels/spectral/wavelength_guide.h"
#include "spectral/spectrum.h"

enum { W = 8, H = 4, TILE = 4 };

/* A 2-tile guide: tile 0 lit by a red spectrum (lambda > 600 nm), tile 1 by a band at 480-540 nm;
 * mode 0 (from the samples per bin) or 1 (the tiles' colours uplifted). */
static float *make_table_mode(size_t *count, int mode)
{
    gj_spectral_guide *g = gj_spectral_guide_create(W, H, TILE, 0.5f);
    assert_non_null(g);
    gj_spectral_guide_set_mode(g, mode);
    const float *wl = gj_wavelength_table(NULL);
    uint64_t rng = 5;
    enum { N = 4000 };
    gj_spectral_sample *s = calloc(N, sizeof *s);
    for (int i = 0; i < N; i++) {
        float pdf;
        float l = gj_sample_wavelength(wl, (float)gj_test_rnd(&rng), &pdf);
        int tile = i & 1;
        s[i].pixel = (uint32_t)(tile ? 4 + (i / 2) % 4 : (i / 2) % 4);   /* x 4..7 or 0..3, row 0 */
        s[i].lambda = l;
        s[i].stokes[0] = tile ? (l > 480.0f && l < 540.0f ? 2.0f : 0.02f) : (l > 600.0f ? 1.0f : 0.01f);
    }
    gj_spectral_guide_add_samples(g, s, N);
    free(s);
    float *t = gj_spectral_guide_table(g, count);
    gj_spectral_guide_destroy(g);
    assert_non_null(t);
    assert_int_equal(*count, GJ_GUIDE_HEADER + 2 * GJ_GUIDE_BINS);
    return t;
}

static int g_mode = 0;
static float *make_table(size_t *count) { return make_table_mode(count, g_mode); }

static double guided_pdf(const float *t, unsigned pixel, float l)
{
    return gj_wavelength_pdf_eval(gj_wavelength_table(NULL), l) / gj_guide_weight(t, pixel, l);
}

static void test_masses_and_normalisation(void **state)
{
    (void)state;
    size_t n;
    float *t = make_table(&n);
    for (int tile = 0; tile < 2; tile++) {
        const float *c = t + GJ_GUIDE_HEADER + tile * GJ_GUIDE_BINS;
        double lo = 0.0, mmax = 0.0;
        for (int k = 0; k < GJ_GUIDE_BINS; k++) {
            double m = c[k] - lo;
            assert_true(m >= 0.5 / GJ_GUIDE_BINS - 1e-6);
            if (m > mmax) mmax = m;
            lo = c[k];
        }
        assert_true(c[GJ_GUIDE_BINS - 1] == 1.0f);
        assert_true(mmax > 2.0 / GJ_GUIDE_BINS);   /* the guide is not p0 */
        /* the integral of p, in 0.01 nm steps (p0 piecewise linear, p's steps at the edges) */
        unsigned pixel = tile ? 4u : 0u;
        double sum = 0.0;
        const int steps = 47000;
        for (int i = 0; i < steps; i++) {
            float l = GJ_LAMBDA_MIN + (GJ_LAMBDA_MAX - GJ_LAMBDA_MIN) * (float)((i + 0.5) / steps);
            sum += guided_pdf(t, pixel, l) * (GJ_LAMBDA_MAX - GJ_LAMBDA_MIN) / steps;
        }
        printf("tile %d: integral of p = %.6f, largest bin mass %.3f (p0: %.4f)\n", tile, sum, mmax,
               1.0 / GJ_GUIDE_BINS);
        /* float p0 table and edges: the integral of p0 alone is 1 to ~1e-5 */
        assert_true(fabs(sum - 1.0) < 2e-4);
    }
    free(t);
}

static void test_sampling_follows_pdf(void **state)
{
    (void)state;
    size_t n;
    float *t = make_table(&n);
    const float *wl = gj_wavelength_table(NULL);
    enum { N = 400000, NB = 47 };
    for (int tile = 0; tile < 2; tile++) {
        unsigned pixel = tile ? 5u : 1u;
        static double hist[NB];
        for (int b = 0; b < NB; b++) hist[b] = 0.0;
        uint64_t rng = 77 + (uint64_t)tile;
        double est_y = 0.0, est_y2 = 0.0;
        int mismatch = 0, moved = 0;
        for (int i = 0; i < N; i++) {
            float u = (float)gj_test_rnd(&rng);
            int kb;
            float up = gj_guide_map_u(t, pixel, u, &kb);
            float pdf0;
            float l0 = gj_sample_wavelength(wl, up, &pdf0);
            float l = gj_guide_keep_in_bin(t, kb, l0);
            if (l != l0) moved++;
            pdf0 = gj_wavelength_pdf_eval(wl, l);
            int b = (int)((l - GJ_LAMBDA_MIN) / 10.0f);
            if (b >= NB) b = NB - 1;
            hist[b] += 1.0;
            /* the bin u chose (its C's) against the bin the weight finds from lambda */
            if (gj_spectral_guide_bin(t, l) != kb) mismatch++;
            double f = gj_wss_ybar(l) * gj_guide_weight(t, pixel, l) / pdf0;
            est_y += f;
            est_y2 += f * f;
        }
        /* expected counts: the pdf integrated over each 10 nm bin (0.01 nm steps) */
        double chi2 = 0.0;
        for (int b = 0; b < NB; b++) {
            double m = 0.0;
            for (int i = 0; i < 1000; i++) {
                float l = GJ_LAMBDA_MIN + 10.0f * b + 0.01f * (i + 0.5f);
                m += guided_pdf(t, pixel, l) * 0.01;
            }
            double e = m * N;
            chi2 += (hist[b] - e) * (hist[b] - e) / e;
        }
        double ref = 0.0;
        for (int i = 0; i < 47000; i++) ref += gj_wss_ybar(GJ_LAMBDA_MIN + 0.01f * (i + 0.5f)) * 0.01;
        double mean = est_y / N, sd = sqrt((est_y2 / N - mean * mean) / N);
        printf("tile %d: chi-square %.1f (46 degrees of freedom; 0.1%% quantile 80.1), bin mismatches %d of %d (%d kept "
               "in their bin), E[ybar w / p0] = %.5f +- %.5f (integral %.5f)\n", tile, chi2, mismatch, N, moved, mean,
               sd, ref);
        assert_true(chi2 < 80.1);
        assert_int_equal(mismatch, 0);   /* gj_guide_keep_in_bin */
        assert_true(moved <= N / 100000);  /* float rounding at the 15 edges only */
        assert_true(fabs(mean - ref) < 5.0 * sd);
    }
    free(t);
}

/* Mode 1: the same checks, and the red tile's heaviest bin lies above 580 nm, the blue-green
 * tile's in 440-560 nm (the uplifted colours' spectra). */
static void test_mode1(void **state)
{
    g_mode = 1;
    test_masses_and_normalisation(state);
    test_sampling_follows_pdf(state);
    size_t n;
    float *t = make_table(&n);
    for (int tile = 0; tile < 2; tile++) {
        const float *c = t + GJ_GUIDE_HEADER + tile * GJ_GUIDE_BINS;
        int best = 0;
        double lo = 0.0, mmax = 0.0;
        for (int k = 0; k < GJ_GUIDE_BINS; k++) {
            if (c[k] - lo > mmax) { mmax = c[k] - lo; best = k; }
            lo = c[k];
        }
        float from = best ? t[4 + best - 1] : GJ_LAMBDA_MIN, to = best < GJ_GUIDE_BINS - 1 ? t[4 + best] : GJ_LAMBDA_MAX;
        printf("mode 1 tile %d: heaviest bin %d [%.1f, %.1f] nm, mass %.3f\n", tile, best, from, to, mmax);
        if (tile == 0) assert_true(from >= 580.0f);
        else assert_true(from >= 440.0f && to <= 560.0f);
    }
    free(t);
    g_mode = 0;
}

/* Mode 2 (the chroma's matching functions): normalisation and sampling as the others. */
static void test_mode2(void **state)
{
    g_mode = 2;
    test_masses_and_normalisation(state);
    test_sampling_follows_pdf(state);
    g_mode = 0;
}

/* The mass of the bin that holds lambda, in tile `tile` of table t. */
static double bin_mass_at(const float *t, int tile, float lambda)
{
    int k = gj_spectral_guide_bin(t, lambda);
    const float *c = t + GJ_GUIDE_HEADER + tile * GJ_GUIDE_BINS;
    return c[k] - (k ? c[k - 1] : 0.0f);
}

/* Mode 3 (mode 1 toward ||rgbbar|| + ybar / 2, the default of `on`): normalisation and sampling
 * as the others; in both tiles the bin of ybar's peak (555 nm) heavier than in mode 1 (the
 * luminance's share), and the bin of the tile's own colour (620 nm, 510 nm) still above the
 * uniform mass 1 / K. */
static void test_mode3(void **state)
{
    g_mode = 3;
    test_masses_and_normalisation(state);
    test_sampling_follows_pdf(state);
    size_t n1, n3;
    float *t1 = make_table_mode(&n1, 1), *t3 = make_table_mode(&n3, 3);
    for (int tile = 0; tile < 2; tile++) {
        double m1 = bin_mass_at(t1, tile, 555.0f), m3 = bin_mass_at(t3, tile, 555.0f);
        printf("mode 3 tile %d: mass of the 555 nm bin %.4f (mode 1: %.4f)\n", tile, m3, m1);
        assert_true(m3 > m1);
        assert_true(bin_mass_at(t3, tile, tile ? 510.0f : 620.0f) > 1.0 / GJ_GUIDE_BINS);
    }
    free(t1);
    free(t3);
    g_mode = 0;
}

static void test_black_tile_is_p0(void **state)
{
    (void)state;
    gj_spectral_guide *g = gj_spectral_guide_create(W, H, TILE, 0.3f);
    size_t n;
    float *t = gj_spectral_guide_table(g, &n);
    for (int k = 0; k < GJ_GUIDE_BINS; k++) gj_test_assert_close(t[GJ_GUIDE_HEADER + k], (k + 1.0) / GJ_GUIDE_BINS, 1e-6);
    for (float l = 361.0f; l < 830.0f; l += 7.0f) gj_test_assert_close(gj_guide_weight(t, 2u, l), 1.0, 1e-5);
    free(t);
    gj_spectral_guide_destroy(g);
    assert_null(gj_spectral_guide_create(W, H, 0, 0.5f));
    assert_null(gj_spectral_guide_create(W, H, 4, 0.0f));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_masses_and_normalisation),
        cmocka_unit_test(test_sampling_follows_pdf),
        cmocka_unit_test(test_mode1),
        cmocka_unit_test(test_mode2),
        cmocka_unit_test(test_mode3),
        cmocka_unit_test(test_black_tile_is_p0),
    };
    return cmocka_run_group_tests_name("host_wavelength_guide", tests, NULL, NULL);
}
