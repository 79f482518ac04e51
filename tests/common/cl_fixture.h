/* Test helper: one OpenCL device (the default choice of gj_cl_open) shared by the tests
 * of a cmocka group, opened in the group setup and closed in its teardown. */
#ifndef GJ_TEST_CL_FIXTURE_H
#define GJ_TEST_CL_FIXTURE_H

#include "cl_runtime.h"

extern gj_cl g_cl;

int gj_test_cl_setup(void **state);
int gj_test_cl_teardown(void **state);

#endif
