/* The kernels/spectral headers compiled as OpenCL C and run on the device, against
 * the same headers compiled as host C: wavelength sampling (u bit-exact, the pdf of
 * the returned lambda bit-exact with the host's gj_wavelength_pdf, as the film
 * needs), the RGB uplift and D65 emission, and the 24-byte sample layout. */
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
#include "film/film.h"
#include "spectral/spectrum.h"
#include "kernels/spectral/uplift.h"
#include "kernels/spectral/wavelength.h"

static gj_cl cl;
static cl_program prog;

static int setup(void **state)
{
    (void)state;
    char err[4352];
    if (gj_uplift_init(NULL, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    if (gj_test_cl_open_program(&cl, "spectral_check.cl", "", &prog)) return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    clReleaseProgram(prog);
    gj_cl_close(&cl);
    return 0;
}

static cl_mem upload(const void *p, size_t bytes)
{
    cl_int st;
    cl_mem m = clCreateBuffer(cl.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, (void *)p, &st);
    assert_int_equal(st, CL_SUCCESS);
    return m;
}

static void test_device_matches_host(void **state)
{
    (void)state;
    enum { N = 8192 };
    size_t nwl, nup, nd65;
    const float *wl = gj_wavelength_table(&nwl), *up = gj_uplift_table(&nup), *d65 = gj_d65_table(&nd65);
    static float rgb[3 * N];
    uint64_t x = 7;
    for (int i = 0; i < 3 * N; i++) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        rgb[i] = (float)(x >> 40) * 0x1p-24f;
    }
    cl_int st;
    cl_mem bwl = upload(wl, nwl * sizeof(float)), bup = upload(up, nup * sizeof(float)),
           bd65 = upload(d65, nd65 * sizeof(float)), brgb = upload(rgb, sizeof rgb);
    cl_mem bout = clCreateBuffer(cl.context, CL_MEM_WRITE_ONLY, N * sizeof(gj_spectral_sample), NULL, &st);
    assert_int_equal(st, CL_SUCCESS);
    cl_kernel k = clCreateKernel(prog, "spectral_check", &st);
    assert_int_equal(st, CL_SUCCESS);
    static gj_spectral_sample out[N];
    gj_film *film = gj_film_create(N, 1, NULL, 0);
    double worst_l = 0, worst_r = 0, worst_e = 0;
    for (cl_uint s = 0; s < 3; s++) {
        int n = N;
        clSetKernelArg(k, 0, sizeof bwl, &bwl);
        clSetKernelArg(k, 1, sizeof bup, &bup);
        clSetKernelArg(k, 2, sizeof bd65, &bd65);
        clSetKernelArg(k, 3, sizeof brgb, &brgb);
        clSetKernelArg(k, 4, sizeof s, &s);
        clSetKernelArg(k, 5, sizeof bout, &bout);
        clSetKernelArg(k, 6, sizeof n, &n);
        size_t gsz = N;
        assert_int_equal(clEnqueueNDRangeKernel(cl.queue, k, 1, NULL, &gsz, NULL, 0, NULL, NULL), CL_SUCCESS);
        assert_int_equal(clEnqueueReadBuffer(cl.queue, bout, CL_TRUE, 0, sizeof out, out, 0, NULL, NULL),
                         CL_SUCCESS);
        for (int i = 0; i < N; i++) {
            const gj_spectral_sample *o = &out[i];
            assert_int_equal(o->pixel, (unsigned)i);
            float u = gj_wavelength_u((unsigned)i, s), pdf;
            assert_true(o->stokes[1] == u); /* integer hash + exact conversion */
            float l = gj_wavelength_sample(u, &pdf);
            worst_l = fmax(worst_l, fabs(o->lambda - l));
            /* The film's weight: host pdf of the device's lambda, bit for bit. */
            assert_true(o->stokes[0] == gj_wavelength_pdf(o->lambda));
            float c[3];
            assert_int_equal(gj_rgb_to_sigmoid(&rgb[3 * i], c), 0);
            double refl = gj_sigmoid_spectrum(c, o->lambda);
            worst_r = fmax(worst_r, fabs(o->stokes[2] - refl));
            float e20[3] = {20 * rgb[3 * i], 20 * rgb[3 * i + 1], 20 * rgb[3 * i + 2]}, f;
            assert_int_equal(gj_emission_params(e20, &f, c), 0);
            double em = gj_emission_eval(f, c, o->lambda);
            worst_e = fmax(worst_e, fabs(o->stokes[3] - em) / fmax(em, 1e-3));
        }
        gj_film_add_samples(film, out, N);
    }
    printf("device vs host: max |lambda| diff %.3g nm, reflectance %.3g, emission (relative) %.3g\n",
           worst_l, worst_r, worst_e);
    /* OpenCL allows 3 ulp in sqrt and 2.5 ulp in division (float): lambda within
     * 1e-3 nm, spectra within 1e-5 of the host's. */
    assert_true(worst_l < 1e-3);
    assert_true(worst_r < 1e-5);
    assert_true(worst_e < 1e-5);
    assert_int_equal(gj_film_min_spp(film), 3);
    assert_int_equal(gj_film_nonfinite(film), 0);
    gj_film_destroy(film);
    clReleaseKernel(k);
    clReleaseMemObject(bwl);
    clReleaseMemObject(bup);
    clReleaseMemObject(bd65);
    clReleaseMemObject(brgb);
    clReleaseMemObject(bout);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_device_matches_host),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
