/* Analyzer, four-angle polarization camera, mosaic and DoLP/AoLP from Stokes images. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "film/polarimetry.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* One-pixel Stokes image, the same state in R, G, B. */
static void fill(float *st, double s0, double s1, double s2, double s3)
{
    const double v[4] = {s0, s1, s2, s3};
    for (int j = 0; j < 4; j++)
        for (int c = 0; c < 3; c++)
            st[j * 3 + c] = (float)v[j];
}

static void test_analyzer_malus(void **state)
{
    (void)state;
    float st[12], out[3];
    for (int deg = -90; deg <= 180; deg += 15) {
        double psi = deg * M_PI / 180; /* linear polarization at psi, unit intensity */
        fill(st, 1, cos(2 * psi), sin(2 * psi), 0);
        for (int a = 0; a < 180; a += 30) {
            gj_polar_analyzer(st, 1, a * M_PI / 180, out);
            double expect = pow(cos(psi - a * M_PI / 180), 2);
            for (int c = 0; c < 3; c++)
                assert_true(fabs(out[c] - expect) < 1e-6);
        }
    }
    /* unpolarized and circular light: half through any analyzer */
    fill(st, 2, 0, 0, 0);
    gj_polar_analyzer(st, 1, 0.3, out);
    assert_true(fabs(out[0] - 1.0) < 1e-6);
    fill(st, 1, 0, 0, 1);
    gj_polar_analyzer(st, 1, 1.1, out);
    assert_true(fabs(out[1] - 0.5) < 1e-6);
}

static void test_camera4_recovers_stokes(void **state)
{
    (void)state;
    float st[12], i0[3], i45[3], i90[3], i135[3];
    float *out[4] = {i0, i45, i90, i135};
    fill(st, 1.0, 0.3, -0.5, 0.2);
    gj_polar_camera4(st, 1, out);
    /* what polarization-camera software does: S0 = (I0 + I45 + I90 + I135)/2,
     * S1 = I0 - I90, S2 = I45 - I135 */
    assert_true(fabs((i0[0] + i45[0] + i90[0] + i135[0]) / 2 - 1.0) < 1e-6);
    assert_true(fabs((i0[0] - i90[0]) - 0.3) < 1e-6);
    assert_true(fabs((i45[0] - i135[0]) + 0.5) < 1e-6);
}

static void test_mosaic(void **state)
{
    (void)state;
    assert_int_equal(gj_polar_mosaic_angle(0, 0), 90);
    assert_int_equal(gj_polar_mosaic_angle(1, 0), 45);
    assert_int_equal(gj_polar_mosaic_angle(0, 1), 135);
    assert_int_equal(gj_polar_mosaic_angle(1, 1), 0);
    assert_int_equal(gj_polar_mosaic_angle(3, 2), 45);
    enum { W = 4, H = 2, N = W * H };
    float st[4 * N * 3], out[N * 3];
    for (int p = 0; p < N; p++) /* horizontal polarization everywhere */
        for (int c = 0; c < 3; c++) {
            st[(0 * N + p) * 3 + c] = 1;
            st[(1 * N + p) * 3 + c] = 1;
            st[(2 * N + p) * 3 + c] = 0;
            st[(3 * N + p) * 3 + c] = 0;
        }
    gj_polar_mosaic(st, W, H, out);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double a = gj_polar_mosaic_angle(x, y) * M_PI / 180;
            assert_true(fabs(out[(y * W + x) * 3] - pow(cos(a), 2)) < 1e-6);
        }
}

static void test_dolp_aolp(void **state)
{
    (void)state;
    enum { N = 5 };
    float st[4 * N * 3] = {0};
    const double s[N][4] = {{1, 1, 0, 0}, {2, 0, 1, 0}, {1, 0, 0, 1}, {1, -0.25, 0, 0}, {0, 0, 0, 0}};
    for (int p = 0; p < N; p++)
        for (int j = 0; j < 4; j++)
            st[(j * N + p) * 3 + 1] = (float)s[p][j];
    float d[N], a[N], q[N];
    gj_polar_dolp_aolp(st, N, 1, d, a, q);
    assert_true(fabs(d[0] - 1) < 1e-6 && fabs(a[0]) < 1e-6);
    assert_true(fabs(d[1] - 0.5) < 1e-6 && fabs(a[1] - M_PI / 4) < 1e-6);
    assert_true(fabs(d[2]) < 1e-6 && fabs(q[2] - 1) < 1e-6);
    assert_true(fabs(d[3] - 0.25) < 1e-6 && fabs(a[3] - M_PI / 2) < 1e-6); /* vertical: +90 deg */
    assert_true(d[4] == 0 && a[4] == 0 && q[4] == 0);
    uint8_t rgb[N * 3];
    gj_polar_dolp_rgb8(d, N, rgb);
    gj_polar_aolp_rgb8(a, d, N, 1, rgb);
    assert_int_equal(rgb[3 * 4] + rgb[3 * 4 + 1] + rgb[3 * 4 + 2], 0); /* unpolarized: black */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_analyzer_malus),
        cmocka_unit_test(test_camera4_recovers_stokes),
        cmocka_unit_test(test_mosaic),
        cmocka_unit_test(test_dolp_aolp),
    };
    return cmocka_run_group_tests_name("polarimetry", tests, NULL, NULL);
}
