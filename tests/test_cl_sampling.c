/* kernels/sampling/rng.h on the device: the Sobol dimensions against their
 * defining recurrences, the stratification of a pixel's camera samples (every
 * aligned block of 2^k samples is a (0,k,2)-net in the pixel position and a
 * (1,k,3)-net with the wavelength's u), and that one sample index is uniform
 * over the pixels (the scrambles keep the estimator unbiased). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "common/cl_fixture.h"
#include "cl/runtime.h"

static gj_cl cl;
static cl_program prog;

static int setup(void **state)
{
    (void)state;
    return gj_test_cl_open_program(&cl, "sampling_check.cl", "", &prog);
}

static int teardown(void **state)
{
    (void)state;
    clReleaseProgram(prog);
    gj_cl_close(&cl);
    return 0;
}

/* Runs kernel `name` over n work-items with args (out buffer, a, b, n) and reads
 * back out_bytes. */
static void run(const char *name, void *out, size_t out_bytes, cl_mem in, cl_uint a, cl_uint b, cl_uint n)
{
    cl_int st;
    cl_kernel k = clCreateKernel(prog, name, &st);
    assert_int_equal(st, CL_SUCCESS);
    cl_mem o = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, out_bytes, NULL, &st);
    assert_int_equal(st, CL_SUCCESS);
    int i = 0;
    st = clSetKernelArg(k, i++, sizeof(o), &o);
    if (in) st |= clSetKernelArg(k, i++, sizeof(in), &in);
    else {
        st |= clSetKernelArg(k, i++, sizeof(a), &a);
        st |= clSetKernelArg(k, i++, sizeof(b), &b);
    }
    st |= clSetKernelArg(k, i++, sizeof(n), &n);
    assert_int_equal(st, CL_SUCCESS);
    size_t g = n;
    assert_int_equal(clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &g, NULL, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, o, CL_TRUE, 0, out_bytes, out, 0, NULL, NULL), CL_SUCCESS);
    clReleaseMemObject(o);
    clReleaseKernel(k);
}

/* The defining recurrences (bit-reversed direction numbers, one per index bit). */
static uint32_t sobol1_ref(uint32_t n)
{
    uint32_t r = 0, rv = 1;
    for (int b = 0; b < 32; b++, rv ^= rv << 1)
        if (n >> b & 1) r ^= rv;
    return r;
}

static uint32_t sobol2_ref(uint32_t n)
{
    uint32_t r = 0, a = 1, b = 3; /* Joe-Kuo s = 2, a = 1, m = (1, 3) */
    for (int k = 0; k < 32; k++) {
        if (n >> k & 1) r ^= a;
        uint32_t c = b ^ a ^ (a << 2);
        a = b;
        b = c;
    }
    return r;
}

static void test_sobol_dimensions(void **state)
{
    (void)state;
    enum { N = 1 << 16 };
    uint32_t *idx = malloc(N * sizeof *idx), *out = malloc(2 * N * sizeof *out);
    assert_non_null(idx);
    assert_non_null(out);
    uint32_t x = 12345u;
    for (int i = 0; i < N; i++) {
        x = x * 1664525u + 1013904223u;
        idx[i] = i < 4096 ? (uint32_t)i : x;
    }
    cl_int st;
    cl_mem in = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, N * sizeof *idx, idx, &st);
    assert_int_equal(st, CL_SUCCESS);
    run("sobol_dims", out, 2 * N * sizeof *out, in, 0, 0, N);
    clReleaseMemObject(in);
    int bad = 0;
    for (int i = 0; i < N; i++) bad += out[2 * i] != sobol1_ref(idx[i]) || out[2 * i + 1] != sobol2_ref(idx[i]);
    printf("Sobol dimensions 1, 2: %d of %d indices differ from the recurrences\n", bad, N);
    assert_int_equal(bad, 0);
    free(idx);
    free(out);
}

/* Top `bits` bits of u in [0, 1). */
static unsigned cell(float u, int bits)
{
    return bits ? (unsigned)(u * (float)(1u << bits)) : 0u;
}

static void test_camera_samples_stratified(void **state)
{
    (void)state;
    enum { K = 8, N = 1 << K, BLOCKS = 4 };
    float (*s)[4] = malloc(sizeof(float[4]) * N * BLOCKS);
    assert_non_null(s);
    const cl_uint pixels[] = { 0, 1, 777, 65535 }, seeds[] = { 0, 1, 42 };
    int bad2 = 0, bad3 = 0, boxes = 0;
    for (size_t p = 0; p < sizeof pixels / sizeof *pixels; p++)
        for (size_t q = 0; q < sizeof seeds / sizeof *seeds; q++) {
            run("camera_samples", s, sizeof(float[4]) * N * BLOCKS, NULL, pixels[p], seeds[q], N * BLOCKS);
            for (int k = 1; k <= K; k++)
                for (int m = 0; m < (N * BLOCKS >> k); m++) {
                    const int n0 = m << k, n = 1 << k;
                    static int cnt[N];
                    /* (0,k,2)-net: every 2^-a x 2^-(k-a) box holds one sample. */
                    for (int a = 0; a <= k; a++) {
                        memset(cnt, 0, sizeof cnt);
                        for (int i = n0; i < n0 + n; i++) cnt[cell(s[i][0], a) << (k - a) | cell(s[i][1], k - a)]++;
                        for (int c = 0; c < n; c++) bad2 += cnt[c] != 1;
                        boxes += n;
                    }
                    /* (1,k,3)-net: every box of volume 2^(1-k) holds two. */
                    for (int a = 0; a <= k - 1; a++)
                        for (int b = 0; a + b <= k - 1; b++) {
                            const int c3 = k - 1 - a - b;
                            memset(cnt, 0, sizeof cnt);
                            for (int i = n0; i < n0 + n; i++)
                                cnt[((cell(s[i][0], a) << b | cell(s[i][1], b)) << c3) | cell(s[i][2], c3)]++;
                            for (int c = 0; c < n / 2; c++) bad3 += cnt[c] != 2;
                        }
                }
        }
    printf("camera samples: %d of %d (0,k,2) boxes and %d (1,k,3) boxes not stratified\n", bad2, boxes, bad3);
    assert_int_equal(bad2, 0);
    assert_int_equal(bad3, 0);
    free(s);
}

static void test_camera_samples_uniform_over_pixels(void **state)
{
    (void)state;
    enum { P = 1 << 16, BINS = 16 };
    float (*s)[4] = malloc(sizeof(float[4]) * P);
    assert_non_null(s);
    const cl_uint samples[] = { 0, 1, 5, 1000 };
    for (size_t j = 0; j < sizeof samples / sizeof *samples; j++) {
        run("camera_samples_pixels", s, sizeof(float[4]) * P, NULL, samples[j], 7, P);
        for (int d = 0; d < 3; d++) {
            double mean = 0.0;
            int hist[BINS] = { 0 };
            for (int i = 0; i < P; i++) {
                assert_true(s[i][d] >= 0.0f && s[i][d] < 1.0f);
                mean += s[i][d];
                hist[(int)(s[i][d] * BINS)]++;
            }
            mean /= P;
            double chi2 = 0.0, e = (double)P / BINS;
            for (int b = 0; b < BINS; b++) chi2 += (hist[b] - e) * (hist[b] - e) / e;
            /* mean: 5 sigma of sqrt(1/12/P); chi2 with 15 degrees of freedom: p < 1e-4 above 46. */
            printf("sample %u dim %d: mean %.5f chi2 %.1f\n", samples[j], d, mean, chi2);
            assert_true(fabs(mean - 0.5) < 5.0 * sqrt(1.0 / 12.0 / P));
            assert_true(chi2 < 46.0);
        }
    }
    free(s);
}

/* Sobol dimension d of Joe-Kuo's table by the Bratley-Fox recurrence (s, a, m_1..m_s), in
 * the kernels' bit-reversed form. */
static uint32_t reverse32(uint32_t x)
{
    uint32_t r = 0;
    for (int b = 0; b < 32; b++) r |= (x >> b & 1u) << (31 - b);
    return r;
}

static uint32_t sobol_ref(int s, unsigned a, const uint32_t *m_init, uint32_t n)
{
    uint32_t m[32], x = 0;
    for (int k = 0; k < 32; k++) {
        if (k < s) m[k] = m_init[k];
        else {
            uint32_t v = m[k - s] ^ (m[k - s] << s);
            for (int j = 1; j < s; j++)
                if (a >> (s - 1 - j) & 1u) v ^= m[k - j] << j;
            m[k] = v;
        }
        if (n >> k & 1u) x ^= m[k] << (31 - k);
    }
    return reverse32(x);
}

static void test_sobol_dimensions_3_4_5(void **state)
{
    (void)state;
    enum { N = 1 << 16 };
    static const uint32_t m3[] = { 1, 3, 1 }, m4[] = { 1, 1, 1 }, m5[] = { 1, 1, 3, 3 }, m2[] = { 1, 3 };
    uint32_t *idx = malloc(N * sizeof *idx), *out = malloc(4 * N * sizeof *out);
    assert_non_null(idx);
    assert_non_null(out);
    uint32_t x = 777u;
    for (int i = 0; i < N; i++) {
        x = x * 1664525u + 1013904223u;
        idx[i] = i < 4096 ? (uint32_t)i : x;
    }
    /* the general recurrence gives dimension 2 of the kernels too (checks the reference) */
    for (int i = 0; i < 4096; i++) assert_int_equal(sobol_ref(2, 1, m2, idx[i]), sobol2_ref(idx[i]));
    cl_int st;
    cl_mem in = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, N * sizeof *idx, idx, &st);
    assert_int_equal(st, CL_SUCCESS);
    run("sobol_dims345", out, 4 * N * sizeof *out, in, 0, 0, N);
    clReleaseMemObject(in);
    int bad = 0;
    for (int i = 0; i < N; i++)
        bad += out[4 * i] != sobol_ref(3, 1, m3, idx[i]) || out[4 * i + 1] != sobol_ref(3, 2, m4, idx[i]) ||
               out[4 * i + 2] != sobol_ref(4, 1, m5, idx[i]);
    printf("Sobol dimensions 3, 4, 5: %d of %d indices differ from the recurrences\n", bad, N);
    assert_int_equal(bad, 0);
    free(idx);
    free(out);
}

/* The joint pair (gj_rng_joint) and roulette number (gj_rng_joint_rr) with the wavelength's
 * u: every aligned block of 2^k samples of a pixel is stratified in u1, u2 and the roulette
 * number alone ((0,k,1)-nets), in (lambda, u1) and (lambda, rr) as (2,k,2)-nets, in
 * (lambda, u2) and (u1, u2) as (3,k,2)-nets (the t of Sobol dimensions 2-3, 2-5, 2-4 and 3-4,
 * found by enumeration up to k = 10). */
static int count_net(float (*s)[4], int n0, int k, int d0, int d1, int t)
{
    static int cnt[1 << 10];
    int bad = 0;
    for (int a = 0; a <= k - t; a++) {
        const int b = k - t - a;
        memset(cnt, 0, sizeof cnt);
        for (int i = n0; i < n0 + (1 << k); i++) cnt[cell(s[i][d0], a) << b | cell(s[i][d1], b)]++;
        for (int c = 0; c < (1 << (k - t)); c++) bad += cnt[c] != (1 << t);
    }
    return bad;
}

static void test_joint_pair_stratified(void **state)
{
    (void)state;
    enum { K = 8, N = 1 << K, BLOCKS = 4 };
    float (*s)[4] = malloc(sizeof(float[4]) * N * BLOCKS);
    assert_non_null(s);
    const cl_uint pixels[] = { 0, 3, 4099 }, seeds[] = { 0, 9 };
    int bad = 0;
    for (size_t p = 0; p < sizeof pixels / sizeof *pixels; p++)
        for (size_t q = 0; q < sizeof seeds / sizeof *seeds; q++) {
            run("joint_samples", s, sizeof(float[4]) * N * BLOCKS, NULL, pixels[p], seeds[q], N * BLOCKS);
            for (int k = 1; k <= K; k++)
                for (int m = 0; m < (N * BLOCKS >> k); m++) {
                    const int n0 = m << k;
                    /* 1D: u1, u2 and the roulette number */
                    for (int d = 1; d <= 3; d++) {
                        static int c1[N];
                        memset(c1, 0, sizeof c1);
                        for (int i = n0; i < n0 + (1 << k); i++) c1[cell(s[i][d], k)]++;
                        for (int c = 0; c < (1 << k); c++) bad += c1[c] != 1;
                    }
                    if (k >= 2) bad += count_net(s, n0, k, 0, 1, 2) + count_net(s, n0, k, 0, 3, 2);
                    if (k >= 3) bad += count_net(s, n0, k, 0, 2, 3) + count_net(s, n0, k, 1, 2, 3);
                }
        }
    printf("joint pair: %d boxes not stratified\n", bad);
    assert_int_equal(bad, 0);
    free(s);
}

static void test_joint_pair_uniform_over_pixels(void **state)
{
    (void)state;
    enum { P = 1 << 16, BINS = 16 };
    float (*s)[4] = malloc(sizeof(float[4]) * P);
    assert_non_null(s);
    const cl_uint samples[] = { 0, 1, 5, 1000 };
    for (size_t j = 0; j < sizeof samples / sizeof *samples; j++) {
        run("joint_samples_pixels", s, sizeof(float[4]) * P, NULL, samples[j], 3, P);
        for (int d = 1; d < 4; d++) {
            double mean = 0.0, corr = 0.0;
            int hist[BINS] = { 0 };
            for (int i = 0; i < P; i++) {
                assert_true(s[i][d] >= 0.0f && s[i][d] < 1.0f);
                mean += s[i][d];
                corr += (s[i][d] - 0.5) * (s[i][0] - 0.5);
                hist[(int)(s[i][d] * BINS)]++;
            }
            mean /= P;
            corr *= 12.0 / P;   /* correlation coefficient with the wavelength's u */
            double chi2 = 0.0, e = (double)P / BINS;
            for (int b = 0; b < BINS; b++) chi2 += (hist[b] - e) * (hist[b] - e) / e;
            /* mean and correlation: 5 sigma (sqrt(1/12/P), 1/sqrt(P)); chi2, 15 dof: p < 1e-4 above 46 */
            printf("joint sample %u dim %d: mean %.5f chi2 %.1f corr with lambda %+.4f\n", samples[j], d, mean, chi2, corr);
            assert_true(fabs(mean - 0.5) < 5.0 * sqrt(1.0 / 12.0 / P));
            assert_true(fabs(corr) < 5.0 / sqrt((double)P));
            assert_true(chi2 < 46.0);
        }
    }
    free(s);
}

/* The portable bit reversal (-DGJ_PORTABLE_BITREVERSE=1, the table form that Oclgrind can
 * run) gives the default's camera samples bit for bit: 4096 samples of two pixels. */
static void test_portable_bitreverse(void **state)
{
    (void)state;
    cl_program fast = prog, portable = NULL;
    char path[GJ_SETTINGS_PATH_MAX + 64], err[4096];
    snprintf(path, sizeof path, "%s/tests/kernels/sampling_check.cl", cl.settings.source_dir);
    if (gj_cl_build_program(&cl, path, "-DGJ_PORTABLE_BITREVERSE=1", &portable, err, sizeof err))
        fail_msg("%s", err);
    enum { n = 4096 };
    static float a[n * 4], b[n * 4];
    unsigned differ = 0;
    for (cl_uint pixel = 7; pixel < 9; pixel++) {
        prog = fast;
        run("camera_samples", a, sizeof a, NULL, pixel, 1234u, n);
        prog = portable;
        run("camera_samples", b, sizeof b, NULL, pixel, 1234u, n);
        differ += memcmp(a, b, sizeof a) != 0;
    }
    prog = fast;
    clReleaseProgram(portable);
    printf("  portable bit reversal: %s\n", differ ? "camera samples differ" : "camera samples identical");
    assert_int_equal(differ, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sobol_dimensions),
        cmocka_unit_test(test_camera_samples_stratified),
        cmocka_unit_test(test_camera_samples_uniform_over_pixels),
        cmocka_unit_test(test_sobol_dimensions_3_4_5),
        cmocka_unit_test(test_joint_pair_stratified),
        cmocka_unit_test(test_joint_pair_uniform_over_pixels),
        cmocka_unit_test(test_portable_bitreverse),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
