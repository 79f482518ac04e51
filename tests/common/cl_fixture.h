/* Test helper: one OpenCL device (gj_test_settings: GJPT_DEVICE, else the default choice) shared by the tests
 * of a cmocka group, opened in the group setup and closed in its teardown. */
#ifndef GJ_TEST_CL_FIXTURE_H
#define GJ_TEST_CL_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>

#include "cl/runtime.h"

extern gj_cl g_cl;

/* The settings of the environment (gj_settings_from_env: GJPT_DEVICE picks the device the
 * kernel tests run on, as for `render`), read once. */
const gj_settings *gj_test_settings(void);

int gj_test_cl_setup(void **state);
int gj_test_cl_teardown(void **state);

/* Opens the device of gj_test_settings into *cl and builds the test kernel file tests/kernels/<file>
 * with `options` into *prog. On failure prints the error (with the build log) to stderr
 * and returns -1, as a cmocka group setup does. */
int gj_test_cl_open_program(gj_cl *cl, const char *file, const char *options, cl_program *prog);

/* Aborts the test binary with the call, the place and the error name when an OpenCL
 * call does not return CL_SUCCESS. */
#define CHECK(call)                                                                                    \
    do {                                                                                               \
        cl_int st_ = (call);                                                                           \
        if (st_ != CL_SUCCESS) {                                                                       \
            fprintf(stderr, "%s:%d: %s: %s\n", __FILE__, __LINE__, #call, gj_cl_error_name(st_));     \
            abort();                                                                                   \
        }                                                                                              \
    } while (0)

#endif
