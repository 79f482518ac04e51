/* Test helper: the shared OpenCL device of a test group (see cl_fixture.h). */
#include "cl_fixture.h"

#include <stdio.h>

gj_cl g_cl;

const gj_settings *gj_test_settings(void)
{
    static gj_settings s;
    static int read;
    if (!read) {
        gj_settings_from_env(&s);
        read = 1;
    }
    return &s;
}

/* Names the device a test binary runs on, once per process (make test runs the kernel tests
 * on every OpenCL implementation it finds; tests/run_tests.sh). */
static void print_device(const gj_cl *cl)
{
    static int printed;
    if (printed++) return;
    printf("  OpenCL device: %s / %s (driver %s)\n", cl->platform_name, cl->device_name, cl->driver_version);
}

int gj_test_cl_setup(void **state)
{
    (void)state;
    char err[512];
    if (gj_cl_open(&g_cl, gj_test_settings(), err, sizeof(err))) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    print_device(&g_cl);
    return 0;
}

int gj_test_cl_teardown(void **state)
{
    (void)state;
    gj_cl_close(&g_cl);
    return 0;
}

int gj_test_cl_open_program(gj_cl *cl, const char *file, const char *options, cl_program *prog)
{
    char err[4352], path[GJ_SETTINGS_PATH_MAX + 256];
    if (gj_cl_open(cl, gj_test_settings(), err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    print_device(cl);
    snprintf(path, sizeof path, "%s/tests/kernels/%s", cl->settings.source_dir, file);
    if (gj_cl_build_program(cl, path, options, prog, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}
