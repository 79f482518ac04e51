/* Test helper: the shared OpenCL device of a test group (see cl_fixture.h). */
#include "cl_fixture.h"

#include <stdio.h>

gj_cl g_cl;

int gj_test_cl_setup(void **state)
{
    (void)state;
    char err[512];
    if (gj_cl_open(&g_cl, NULL, err, sizeof(err))) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

int gj_test_cl_teardown(void **state)
{
    (void)state;
    gj_cl_close(&g_cl);
    return 0;
}
