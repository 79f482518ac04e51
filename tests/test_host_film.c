/* Film reduction: spectral samples -> XYZ / RGB / Stokes images. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "film/film.h"
#include "spectral/spectrum.h"
#include "kernels/spectral/wavelength.h"

static char err[512];

static void test_create_bad_size(void **state)
{
    (void)state;
    assert_null(gj_film_create(0, 10, err, sizeof err));
    assert_non_null(strstr(err, "bad size"));
    assert_null(gj_film_create(10, -1, err, sizeof err));
    gj_film *f = gj_film_create(3, 2, err, sizeof err);
    assert_non_null(f);
    assert_int_equal(gj_film_width(f), 3);
    assert_int_equal(gj_film_height(f), 2);
    assert_int_equal(gj_film_max_spp(f), 0);
    gj_film_destroy(f);
}

/* One sample: XYZ_j = S_j cmf(l) / (p(l) integral ybar), exactly. */
static void test_single_sample_weight(void **state)
{
    (void)state;
    gj_film *f = gj_film_create(2, 1, err, sizeof err);
    gj_spectral_sample s = {1, 551.25f, {2.0f, 1.0f, -0.5f, 0.25f}};
    gj_film_add_samples(f, &s, 1);
    float xyz[6], st[4 * 6], stx[4 * 6], rgb[6], c[3];
    gj_film_resolve_xyz(f, xyz);
    gj_film_resolve_stokes(f, st);
    gj_film_resolve_stokes_xyz(f, stx);
    gj_film_resolve_rgb(f, rgb);
    gj_cmf_eval(551.25f, c);
    double w = 1.0 / (gj_wavelength_pdf(551.25f) * gj_cie_y_integral());
    for (int k = 0; k < 3; k++) {
        assert_float_equal(xyz[k], 0.0, 0.0); /* pixel 0 has no sample */
        assert_float_equal(xyz[3 + k], 2.0 * c[k] * w, 1e-6 * xyz[3 + k]);
    }
    double x[3] = {xyz[3], xyz[4], xyz[5]}, r[3];
    gj_xyz_to_rgb(x, r);
    for (int j = 0; j < 4; j++)
        for (int k = 0; k < 3; k++) {
            double sj = s.stokes[j] / 2.0;
            assert_float_equal(stx[j * 6 + 3 + k], sj * xyz[3 + k], 1e-6 * fabs(xyz[3 + k]));
            assert_float_equal(st[j * 6 + 3 + k], sj * r[k], 1e-5 * fabs(r[k]) + 1e-7);
        }
    for (int k = 0; k < 3; k++) assert_float_equal(rgb[3 + k], st[3 + k], 0.0); /* S0 = intensity */
    assert_int_equal(gj_film_counts(f)[1], 1);
    assert_int_equal(gj_film_counts(f)[0], 0);
    gj_film_destroy(f);
}

/* A constant unit spectrum at 64 stratified spp per pixel over 32 x 32 pixels:
 * the mean over pixels is the equal-energy XYZ (1.00008, 1, 1.00033). The per
 * pixel error at 64 spp is < 0.05 (test_host_spectrum) and the pixels' rotations
 * are independent, so the 1024-pixel mean errs by < 0.05 / sqrt(1024) = 1.6e-3
 * per standard deviation; 5e-3 is > 3 of them. */
static void test_constant_spectrum(void **state)
{
    (void)state;
    enum { W = 32, H = 32, SPP = 64 };
    gj_film *f = gj_film_create(W, H, err, sizeof err);
    gj_spectral_sample *s = malloc(sizeof *s * W * H);
    for (int n = 0; n < SPP; n++) {
        for (unsigned p = 0; p < W * H; p++) {
            float pdf;
            s[p].pixel = p;
            s[p].lambda = gj_wavelength_sample(gj_wavelength_u(p, n), &pdf);
            s[p].stokes[0] = 1.0f;
            s[p].stokes[1] = 0.5f;
            s[p].stokes[2] = -0.25f;
            s[p].stokes[3] = 0.0f;
        }
        gj_film_add_samples(f, s, W * H);
    }
    assert_int_equal(gj_film_min_spp(f), SPP);
    assert_int_equal(gj_film_max_spp(f), SPP);
    assert_int_equal(gj_film_total_samples(f), (uint64_t)SPP * W * H);
    float *xyz = malloc(sizeof(float) * 3 * W * H), *st = malloc(sizeof(float) * 12 * W * H);
    gj_film_resolve_xyz(f, xyz);
    gj_film_resolve_stokes_xyz(f, st);
    double mean[3] = {0, 0, 0};
    for (int p = 0; p < W * H; p++)
        for (int k = 0; k < 3; k++) {
            mean[k] += xyz[3 * p + k] / (W * H);
            assert_float_equal(st[(1 * W * H + p) * 3 + k], 0.5 * xyz[3 * p + k], 1e-6);
            assert_float_equal(st[(2 * W * H + p) * 3 + k], -0.25 * xyz[3 * p + k], 1e-6);
            assert_float_equal(st[(3 * W * H + p) * 3 + k], 0.0, 0.0);
        }
    printf("constant spectrum, %d spp stratified: mean XYZ (%.5f %.5f %.5f)\n", SPP, mean[0],
           mean[1], mean[2]);
    assert_float_equal(mean[0], 1.0000805, 5e-3);
    assert_float_equal(mean[1], 1.0, 5e-3);
    assert_float_equal(mean[2], 1.0003313, 5e-3);
    free(xyz);
    free(st);
    free(s);
    gj_film_destroy(f);
}

/* Bad samples: pixel out of range skipped; NaN / inf / lambda out of range count
 * as a sample with zero contribution. */
static void test_bad_samples(void **state)
{
    (void)state;
    gj_film *f = gj_film_create(2, 2, err, sizeof err);
    gj_spectral_sample s[5] = {
        {4, 550.0f, {1, 0, 0, 0}},
        {0, 550.0f, {NAN, 0, 0, 0}},
        {0, 550.0f, {1, INFINITY, 0, 0}},
        {1, 300.0f, {1, 0, 0, 0}},
        {2, 550.0f, {1, 0, 0, 0}},
    };
    gj_film_add_samples(f, s, 5);
    assert_int_equal(gj_film_rejected(f), 1);
    assert_int_equal(gj_film_nonfinite(f), 3);
    assert_int_equal(gj_film_counts(f)[0], 2);
    assert_int_equal(gj_film_counts(f)[1], 1);
    assert_int_equal(gj_film_counts(f)[2], 1);
    float rgb[12];
    gj_film_resolve_rgb(f, rgb);
    for (int k = 0; k < 6; k++) assert_float_equal(rgb[k], 0.0, 0.0);
    assert_true(rgb[7] > 0.0f);
    gj_film_clear(f);
    assert_int_equal(gj_film_max_spp(f), 0);
    assert_int_equal(gj_film_rejected(f), 0);
    gj_film_destroy(f);
}

/* Merging two films = one film fed both halves. */
static void test_merge(void **state)
{
    (void)state;
    enum { W = 8, H = 4, N = 2000 };
    gj_film *a = gj_film_create(W, H, err, sizeof err), *b = gj_film_create(W, H, err, sizeof err),
            *all = gj_film_create(W, H, err, sizeof err), *other = gj_film_create(H, W, err, sizeof err);
    gj_spectral_sample s[N];
    for (int i = 0; i < N; i++) {
        s[i].pixel = (unsigned)(i * 7) % (W * H);
        s[i].lambda = 360.0f + 470.0f * (float)((i * 0.618034) - floor(i * 0.618034));
        for (int j = 0; j < 4; j++) s[i].stokes[j] = (float)(1.0 + 0.1 * j + 0.001 * i);
    }
    gj_film_add_samples(a, s, N / 2);
    gj_film_add_samples(b, s + N / 2, N - N / 2);
    gj_film_add_samples(all, s, N);
    assert_int_equal(gj_film_merge(a, b, err, sizeof err), 0);
    assert_int_not_equal(gj_film_merge(a, other, err, sizeof err), 0);
    assert_non_null(strstr(err, "size"));
    float ra[12 * W * H], rall[12 * W * H];
    gj_film_resolve_stokes(a, ra);
    gj_film_resolve_stokes(all, rall);
    for (int i = 0; i < 12 * W * H; i++) assert_float_equal(ra[i], rall[i], 1e-6 * fabs(rall[i]) + 1e-9);
    for (int p = 0; p < W * H; p++) assert_int_equal(gj_film_counts(a)[p], gj_film_counts(all)[p]);
    gj_film_destroy(a);
    gj_film_destroy(b);
    gj_film_destroy(all);
    gj_film_destroy(other);
}

/* gj_film_add_samples_threads equals gj_film_add_samples bit for bit at 1 to 5 threads, for
 * samples in a scattered pixel order with rejected (pixel out of range) and non-finite ones. */
static void test_threads_bit_exact(void **state)
{
    (void)state;
    enum { W = 23, H = 17 };
    const size_t n = 5 * 65536 + 123;
    gj_spectral_sample *s = malloc(n * sizeof *s);
    assert_non_null(s);
    uint32_t x = 12345u;
    for (size_t i = 0; i < n; i++) {
        x ^= x << 13; x ^= x >> 17; x ^= x << 5;
        s[i].pixel = x % (W * H + 3);       /* 3 of W * H + 3 values out of range */
        s[i].lambda = 355.0f + (float)(x % 4800u) * 0.1f; /* a few below 360 nm */
        for (int j = 0; j < 4; j++) s[i].stokes[j] = (float)((x >> (3 * j)) & 1023u) / 256.0f - (j ? 2.0f : 0.0f);
        if (i % 9973 == 0) s[i].stokes[1] = NAN;
    }
    gj_film *serial = gj_film_create(W, H, err, sizeof err);
    gj_film_add_samples(serial, s, n);
    gj_film_add_samples(serial, s, n / 3);
    assert_true(gj_film_rejected(serial) > 0);
    assert_true(gj_film_nonfinite(serial) > 0);
    static uint32_t a[W * H * GJ_FILM_STATE_WORDS], b[W * H * GJ_FILM_STATE_WORDS];
    gj_film_export_words(serial, a);
    for (int t = 1; t <= 5; t++) {
        gj_film *f = gj_film_create(W, H, err, sizeof err);
        gj_film_add_samples_threads(f, s, n, t);
        gj_film_add_samples_threads(f, s, n / 3, t);
        gj_film_export_words(f, b);
        assert_memory_equal(a, b, sizeof a);
        assert_int_equal(gj_film_rejected(f), gj_film_rejected(serial));
        assert_int_equal(gj_film_nonfinite(f), gj_film_nonfinite(serial));
        gj_film_destroy(f);
    }
    gj_film_destroy(serial);
    free(s);
}

/* Throughput of gj_film_add_samples (reported; the bound only catches a gross
 * regression and allows for the sanitizer build). */
static void test_throughput(void **state)
{
    (void)state;
    enum { W = 512, H = 512 };
    const size_t n = 1 << 22;
    gj_film *f = gj_film_create(W, H, err, sizeof err);
    gj_spectral_sample *s = malloc(n * sizeof *s);
    for (size_t i = 0; i < n; i++) {
        float pdf;
        s[i].pixel = (unsigned)(i % (W * H)); /* one pass = one sample per pixel, in order */
        s[i].lambda = gj_wavelength_sample(gj_wavelength_u((unsigned)i, (unsigned)(i / (W * H))), &pdf);
        for (int j = 0; j < 4; j++) s[i].stokes[j] = 0.5f;
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (int rep = 0; rep < 4; rep++) gj_film_add_samples(f, s, n);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double sec = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    double rate = 4.0 * n / sec;
    printf("film reduction: %.1f M samples/s (%d x %d film, 4 x %zu samples, %.3f s)\n", rate * 1e-6,
           W, H, n, sec);
    assert_int_equal(gj_film_min_spp(f), 4 * n / (W * H));
    assert_true(rate > 1e6);
    free(s);
    gj_film_destroy(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create_bad_size),
        cmocka_unit_test(test_single_sample_weight),
        cmocka_unit_test(test_constant_spectrum),
        cmocka_unit_test(test_bad_samples),
        cmocka_unit_test(test_merge),
        cmocka_unit_test(test_threads_bit_exact),
        cmocka_unit_test(test_throughput),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
