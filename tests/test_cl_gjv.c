/* Generalized Jones vectors, Stokes parameters and irradiance on the OpenCL device
 * (kernels/optics/gjv.h, stokes.h through tests/kernels/gjv_eval.cl) against every case of
 * shared/reference/gjv (copied to tests/data/gjv): 1e-6 in float (the reference README:
 * float32 reproduces every component to 1.1e-7), 1e-12 in double. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "common/cl_fixture.h"
#include "cl/runtime.h"

#define GJV_OUT 38
#define MAXC 512

static gj_cl cl;
static cl_program prog[2];
static int ncase;
static double in[4 * MAXC];
/* expected outputs (same layout as the kernel); NAN where not compared */
static double want[GJV_OUT * MAXC];

static int get_num(const cJSON *c, const char *key, double *v)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(c, key);
    if (!cJSON_IsNumber(x))
        return 1;
    *v = x->valuedouble;
    return 0;
}

/* flattens a JSON array of numbers or of [re, im] pairs (nested to any depth) */
static int get_flat(const cJSON *x, double *out, int max)
{
    int n = 0;
    if (cJSON_IsNumber(x)) {
        if (max < 1)
            return -1;
        out[0] = x->valuedouble;
        return 1;
    }
    if (!cJSON_IsArray(x))
        return -1;
    const cJSON *e;
    cJSON_ArrayForEach(e, x) {
        int k = get_flat(e, out + n, max - n);
        if (k < 0)
            return -1;
        n += k;
    }
    return n;
}

static int load_reference(const char *path)
{
    size_t size = 0;
    char *text = gj_read_file(path, &size);
    if (!text)
        return fprintf(stderr, "%s: cannot read\n", path), 1;
    cJSON *root = cJSON_Parse(text);
    free(text);
    const cJSON *cases = root ? cJSON_GetObjectItemCaseSensitive(root, "cases") : NULL;
    if (!cJSON_IsArray(cases) || cJSON_GetArraySize(cases) > MAXC)
        return fprintf(stderr, "%s: no usable cases array\n", path), cJSON_Delete(root), 1;
    const cJSON *c;
    ncase = 0;
    cJSON_ArrayForEach(c, cases) {
        double *w = want + GJV_OUT * ncase, *a = in + 4 * ncase;
        for (int k = 0; k < GJV_OUT; ++k)
            w[k] = NAN;
        int bad = get_num(c, "theta", &a[0]) | get_num(c, "phi", &a[1]) | get_num(c, "chi", &a[2]) |
                  get_num(c, "psi", &a[3]);
        bad |= get_flat(cJSON_GetObjectItemCaseSensitive(c, "C"), w, 9) != 9;
        bad |= get_flat(cJSON_GetObjectItemCaseSensitive(c, "E0"), w + 9, 6) != 6;
        bad |= get_flat(cJSON_GetObjectItemCaseSensitive(c, "GJV"), w + 15, 6) != 6;
        bad |= get_flat(cJSON_GetObjectItemCaseSensitive(c, "k_dir"), w + 21, 3) != 3;
        bad |= get_flat(cJSON_GetObjectItemCaseSensitive(c, "stokes_canonical"), w + 24, 4) != 4;
        memcpy(w + 28, w + 24, 4 * sizeof(double)); /* C maps (x, y) to (s, p): same Stokes */
        memcpy(w + 32, w + 24, 4 * sizeof(double));
        bad |= get_num(c, "norm2", &w[36]);
        bad |= get_num(c, "irradiance_unit_amplitude_W_m2", &w[37]);
        if (bad) {
            fprintf(stderr, "%s: case %d: missing or malformed field\n", path, ncase);
            cJSON_Delete(root);
            return 1;
        }
        ++ncase;
    }
    cJSON_Delete(root);
    return 0;
}

static int setup(void **state)
{
    (void)state;
    char err[1024];
    if (gj_test_cl_open_program(&cl, "gjv_eval.cl", "", &prog[0])) return -1;
    const char *path = GJPT_SOURCE_DIR "/tests/kernels/gjv_eval.cl";
    if (cl.has_fp64 && gj_cl_build_program(&cl, path, "-DGJ_DOUBLE=1", &prog[1], err, sizeof err))
        return fprintf(stderr, "%s\n", err), -1;
    return load_reference(GJPT_SOURCE_DIR "/tests/data/gjv/cases.json") ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    for (int p = 0; p < 2; ++p)
        if (prog[p])
            clReleaseProgram(prog[p]);
    gj_cl_close(&cl);
    return 0;
}

static void run(int dbl, double *out)
{
    size_t rs = dbl ? sizeof(double) : sizeof(float), n = (size_t)ncase;
    void *hin = malloc(4 * n * rs), *hout = malloc(GJV_OUT * n * rs);
    assert_non_null(hin && hout);
    for (size_t k = 0; k < 4 * n; ++k) {
        if (dbl)
            ((double *)hin)[k] = in[k];
        else
            ((float *)hin)[k] = (float)in[k];
    }
    cl_int st;
    cl_kernel k = clCreateKernel(prog[dbl], "gjv_eval", &st);
    assert_int_equal(st, CL_SUCCESS);
    cl_mem bi = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, 4 * n * rs, hin, &st);
    assert_int_equal(st, CL_SUCCESS);
    cl_mem bo = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, GJV_OUT * n * rs, NULL, &st);
    assert_int_equal(st, CL_SUCCESS);
    cl_uint cn = (cl_uint)n;
    assert_int_equal(clSetKernelArg(k, 0, sizeof bi, &bi) | clSetKernelArg(k, 1, sizeof bo, &bo) |
                         clSetKernelArg(k, 2, sizeof cn, &cn),
                     CL_SUCCESS);
    assert_int_equal(clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &n, NULL, 0, NULL, NULL), CL_SUCCESS);
    assert_int_equal(clEnqueueReadBuffer(cl.queue, bo, CL_TRUE, 0, GJV_OUT * n * rs, hout, 0, NULL, NULL),
                     CL_SUCCESS);
    for (size_t j = 0; j < GJV_OUT * n; ++j)
        out[j] = dbl ? ((double *)hout)[j] : ((float *)hout)[j];
    clReleaseMemObject(bi);
    clReleaseMemObject(bo);
    clReleaseKernel(k);
    free(hin);
    free(hout);
}

static const char *field_name(int k)
{
    return k < 9 ? "C" : k < 15 ? "E0" : k < 21 ? "GJV" : k < 24 ? "k_dir" : k < 28 ? "stokes(E0)"
         : k < 32 ? "stokes(GJV in s,p)" : k < 36 ? "stokes(coherency)" : k == 36 ? "norm2" : "irradiance";
}

static void check(int dbl)
{
    if (!prog[dbl])
        skip();
    static double out[GJV_OUT * MAXC];
    run(dbl, out);
    double tol = dbl ? 1e-12 : 1e-6, worst = 0;
    int bad = 0;
    for (int i = 0; i < ncase; ++i)
        for (int k = 0; k < GJV_OUT; ++k) {
            double w = want[GJV_OUT * i + k], o = out[GJV_OUT * i + k];
            /* irradiance ~1.3e-3 W/m^2: compared relative */
            double e = k == 37 ? fabs(o - w) / w : fabs(o - w);
            worst = fmax(worst, e);
            if (!(e <= tol)) {
                if (bad++ < 10)
                    printf("  case %d %s[%d]: %.9g, reference %.9g\n", i, field_name(k), k, o, w);
            }
        }
    printf("GJV (%s): %d cases, worst deviation %.3g (tolerance %.0e)\n", dbl ? "double" : "float",
           ncase, worst, tol);
    assert_int_equal(bad, 0);
}

static void test_gjv_float(void **state)
{
    (void)state;
    check(0);
}

static void test_gjv_double(void **state)
{
    (void)state;
    check(1);
}

/* Sign conventions, stated in stokes.h, on the kernel's output: S2 has the sign of
 * sin(2 psi) (S2 > 0 for linear light at +45 deg from s toward p), S3 = -sin(2 chi)
 * (chi = +pi/4, E0 = (1, -i)/sqrt2: S3 = -1). */
static void test_stokes_signs(void **state)
{
    (void)state;
    static double out[GJV_OUT * MAXC];
    run(0, out);
    int n2 = 0, ncirc = 0;
    for (int i = 0; i < ncase; ++i) {
        const double *a = in + 4 * i, *o = out + GJV_OUT * i;
        double s2 = cos(2 * a[2]) * sin(2 * a[3]);
        for (int f = 24; f <= 28; f += 4) { /* E0 in (x, y) and GJV in (s, p) */
            if (fabs(s2) > 0.1) {
                assert_true(o[f + 2] * s2 > 0);
                ++n2;
            }
            assert_true(fabs(o[f + 3] + sin(2 * a[2])) < 1e-6);
            if (fabs(a[2] - M_PI / 4) < 1e-6) {
                assert_true(o[f + 3] < -0.999999);
                ++ncirc;
            }
        }
    }
    printf("Stokes signs: %d S2 signs and %d chi = +pi/4 cases checked\n", n2, ncirc);
    assert_true(n2 > 0 && ncirc > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gjv_float),
        cmocka_unit_test(test_gjv_double),
        cmocka_unit_test(test_stokes_signs),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
