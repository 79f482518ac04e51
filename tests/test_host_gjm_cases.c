/* Case-file handling of the gjm tool (host/tools/gjm/cases.c), pure host code (also run under
 * ASan + UBSan): the reference file loads, Gamma from the coefficients matches the
 * reference A, the error metric and tolerances, write-back, and bad inputs fail with a
 * message naming the file and the case. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "cl/runtime.h"
#include "tools/gjm/cases.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/gjpt-test-gjm-cases-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_reference_loads(void **state)
{
    (void)state;
    gjm_case_file f;
    char err[512];
    assert_int_equal(gjm_cases_load(GJPT_SOURCE_DIR "/tests/data/gjm/cases.json", &f, err, sizeof err), 0);
    assert_int_equal(f.n, 296);
    double worst = 0;
    for (int i = 0; i < f.n; ++i) {
        const gjm_case *c = &f.cases[i];
        assert_true(c->has_ref && c->has_a);
        assert_true(c->cond_scale >= 0);
        /* Gamma - g I from the host formula equals the reference A (double rounding only) */
        double gm[9][2], d = 0, s = 0;
        gjm_case_gamma(c->coefs, gm);
        for (int k = 0; k < 9; ++k) {
            double re = gm[k][0], im = gm[k][1];
            if (k % 4 == 0)
                re -= c->coefs[0][0], im -= c->coefs[0][1];
            d += pow(re - c->a_ref[k][0], 2) + pow(im - c->a_ref[k][1], 2);
            s += pow(c->a_ref[k][0], 2) + pow(c->a_ref[k][1], 2);
        }
        double scale = sqrt(s) + hypot(c->coefs[0][0], c->coefs[0][1]);
        worst = fmax(worst, sqrt(d) / fmax(scale, 1e-300));
        /* err of the reference against itself */
        assert_true(gjm_case_err(c->x_ref, c->x_ref) == 0);
    }
    assert_true(worst < 1e-15);
    /* cond_scale recomputed from the coefficients agrees with derived.cond_scale */
    for (int i = 0; i < f.n; ++i) {
        const gjm_case *c = &f.cases[i];
        double gm[9][2];
        gjm_case_gamma(c->coefs, gm);
        for (int k = 0; k < 9; k += 4)
            gm[k][0] -= c->coefs[0][0], gm[k][1] -= c->coefs[0][1];
        double cs = fabs(c->l) * (hypot(c->coefs[0][0], c->coefs[0][1]) + gjm_norm2(gm));
        if (fabs(cs - c->cond_scale) > 1e-6 * fmax(1, c->cond_scale))
            fail_msg("%s: cond_scale %.17g, recomputed %.17g", c->id, c->cond_scale, cs);
    }
    gjm_cases_free(&f);
}

static void test_metric_and_tolerance(void **state)
{
    (void)state;
    double a[9][2] = {{0}}, b[9][2] = {{0}};
    a[0][0] = 3; /* ||ref|| = 3: relative */
    b[0][0] = 3;
    b[4][1] = 0.03;
    assert_true(fabs(gjm_case_err(b, a) - 0.01) < 1e-15);
    a[0][0] = 0.5; /* ||ref|| < 1: absolute */
    b[0][0] = 0.5;
    assert_true(fabs(gjm_case_err(b, a) - 0.03) < 1e-15);
    assert_true(fabs(gjm_case_tolerance(0, 1000) - (1e-5 + 16 * 1000 * ldexp(1, -24))) < 1e-18);
    assert_true(fabs(gjm_case_tolerance(1, 1000) - (1e-10 + 1024 * 1000 * ldexp(1, -53))) < 1e-22);
    b[1][0] = NAN;
    assert_true(isinf(gjm_case_err(b, a)));
}

static const char *good_case =
    "{\"cases\": [{\"id\": \"one\", \"family\": \"f\", \"l\": 2, \"coefs\": {\"g\": [1.5, 0.25],"
    " \"gq_xy\": [0.5, 0], \"gu_xy\": [0, 0], \"gv_xy\": [0, 0], \"gq_z\": [0, 0], \"gu_xz\": [0, 0],"
    " \"gv_xz\": [0, 0], \"gu_yz\": [0, 0], \"gv_yz\": [0, 0]}}]}";

static void test_write_back(void **state)
{
    (void)state;
    char in[128], out[128], err[512];
    snprintf(in, sizeof in, "%s/in.json", dir);
    snprintf(out, sizeof out, "%s/out.json", dir);
    write_text(in, good_case);
    gjm_case_file f;
    assert_int_equal(gjm_cases_load(in, &f, err, sizeof err), 0);
    assert_int_equal(f.n, 1);
    assert_false(f.cases[0].has_ref);
    /* no derived.cond_scale: l (|g| + ||A||_2), A = diag(0.25, -0.25, 0); ||A||_2 comes from
     * the trigonometric cubic solution, accurate to ~sqrt(u64) at a double singular value
     * as here (plenty for a tolerance scale) */
    assert_true(fabs(f.cases[0].cond_scale - 2 * (hypot(1.5, 0.25) + 0.25)) < 1e-7);
    double x[1][9][2] = {{{0}}};
    x[0][0][0] = 0.125;
    x[0][8][1] = -1.0 / 3.0;
    assert_int_equal(gjm_cases_write(&f, (const double(*)[9][2])x, 0, out, err, sizeof err), 0);
    gjm_cases_free(&f);
    /* read back: X_eval is there (as the reference-format X would be: 3x3 of [re, im]) */
    size_t size;
    char *text = gj_read_file(out, &size);
    assert_non_null(text);
    assert_non_null(strstr(text, "\"X_eval\""));
    assert_null(strstr(text, "\"err\""));
    free(text);
    /* a file that has X gets err and err_ratio */
    char with_x[4096];
    snprintf(with_x, sizeof with_x,
             "{\"cases\": [{\"id\": \"two\", \"l\": 1, \"X\": [[[1,0],[0,0],[0,0]],[[0,0],[1,0],[0,0]],"
             "[[0,0],[0,0],[1,0]]], \"derived\": {\"cond_scale\": 0}, \"coefs\": {\"g\": [0, 0], \"gq_xy\": [0, 0],"
             " \"gu_xy\": [0, 0], \"gv_xy\": [0, 0], \"gq_z\": [0, 0], \"gu_xz\": [0, 0], \"gv_xz\": [0, 0],"
             " \"gu_yz\": [0, 0], \"gv_yz\": [0, 0]}}]}");
    write_text(in, with_x);
    assert_int_equal(gjm_cases_load(in, &f, err, sizeof err), 0);
    assert_true(f.cases[0].has_ref);
    double id[1][9][2] = {{{0}}};
    id[0][0][0] = id[0][4][0] = id[0][8][0] = 1;
    id[0][4][1] = 1e-6;
    assert_int_equal(gjm_cases_write(&f, (const double(*)[9][2])id, 0, out, err, sizeof err), 0);
    gjm_cases_free(&f);
    text = gj_read_file(out, &size);
    assert_non_null(text);
    assert_non_null(strstr(text, "\"err\""));
    assert_non_null(strstr(text, "\"err_ratio\""));
    free(text);
}

static void expect_failure(const char *content, const char *needle)
{
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/bad.json", dir);
    write_text(path, content);
    gjm_case_file f;
    int rc = gjm_cases_load(path, &f, err, sizeof err);
    if (rc == 0 || !strstr(err, path) || !strstr(err, needle))
        fail_msg("input %s: rc %d, message \"%s\" (expected \"%s\")", content, rc, err, needle);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    char err[512];
    gjm_case_file f;
    assert_int_not_equal(gjm_cases_load("/nonexistent/cases.json", &f, err, sizeof err), 0);
    assert_non_null(strstr(err, "/nonexistent/cases.json"));
    expect_failure("", "not valid JSON");
    expect_failure("[1, 2", "not valid JSON");
    expect_failure("[]", "cases");
    expect_failure("{\"cases\": {}}", "cases");
    expect_failure("{\"cases\": [3]}", "case 0");
    expect_failure("{\"cases\": [{\"id\": \"x\"}]}", "(x)");
    expect_failure("{\"cases\": [{\"id\": \"x\", \"l\": \"one\"}]}", "\"l\"");
    expect_failure("{\"cases\": [{\"id\": \"x\", \"l\": 1}]}", "coefs");
    expect_failure("{\"cases\": [{\"id\": \"x\", \"l\": 1, \"coefs\": {\"g\": [1, 0]}}]}", "coefs.gq_xy");
    expect_failure("{\"cases\": [{\"id\": \"x\", \"l\": 1, \"coefs\": {\"g\": [1, 0, 3]}}]}", "coefs.g ");
    expect_failure("{\"cases\": [{\"id\": \"x\", \"l\": 1, \"coefs\": {\"g\": [\"a\", 0]}}]}", "coefs.g ");
    /* second case broken: the message names it */
    char two[2048];
    snprintf(two, sizeof two, "{\"cases\": [%.*s, {\"id\": \"second\", \"l\": 1, \"coefs\": 7}]}",
             (int)(strlen(good_case) - strlen("{\"cases\": [") - 2), good_case + strlen("{\"cases\": ["));
    expect_failure(two, "case 1 (second)");
    /* a wrongly sized X */
    expect_failure("{\"cases\": [{\"id\": \"x\", \"l\": 1, \"X\": [[1]], \"coefs\": {\"g\": [0, 0], \"gq_xy\": [0, 0],"
                   " \"gu_xy\": [0, 0], \"gv_xy\": [0, 0], \"gq_z\": [0, 0], \"gu_xz\": [0, 0], \"gv_xz\": [0, 0],"
                   " \"gu_yz\": [0, 0], \"gv_yz\": [0, 0]}}]}",
                   "\"X\" must be a 3x3");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_loads),
        cmocka_unit_test(test_metric_and_tolerance),
        cmocka_unit_test(test_write_back),
        cmocka_unit_test(test_bad_inputs),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
