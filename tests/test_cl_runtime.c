/* OpenCL runtime: device choice, error names, program builds with #include
 * resolution, build-failure reporting and the binary cache (and its absence on PoCL, whose
 * own kernel cache serves warm builds). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <dirent.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "cl/runtime.h"
#include "core/settings.h"

static char tmpdir[256];
/* GJPT_DEVICE as the caller set it (test_device_choice unsets it): the build tests' device */
static char test_device[256];
static const char *caller_device(void) { return test_device[0] ? test_device : NULL; }

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* The environment's settings (as `render` reads them), the device `device` when not NULL. */
static const gj_settings *env_settings(const char *device)
{
    static gj_settings s;
    gj_settings_from_env(&s);
    gj_settings_set_device(&s, device);
    return &s;
}

static int setup(void **state)
{
    (void)state;
    const char *dev = getenv("GJPT_DEVICE");
    snprintf(test_device, sizeof test_device, "%s", dev ? dev : "");
    snprintf(tmpdir, sizeof tmpdir, "/tmp/gjpt-test-runtime-XXXXXX");
    if (!mkdtemp(tmpdir))
        return -1;
    char cache[512];
    snprintf(cache, sizeof cache, "%s/cache", tmpdir);
    setenv("GJPT_CACHE_DIR", cache, 1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_error_names(void **state)
{
    (void)state;
    assert_string_equal(gj_cl_error_name(CL_INVALID_WORK_GROUP_SIZE), "CL_INVALID_WORK_GROUP_SIZE");
    assert_string_equal(gj_cl_error_name(-54), "CL_INVALID_WORK_GROUP_SIZE");
    assert_string_equal(gj_cl_error_name(CL_BUILD_PROGRAM_FAILURE), "CL_BUILD_PROGRAM_FAILURE");
    assert_string_equal(gj_cl_error_name(-9999), "CL_UNKNOWN_ERROR(-9999)");
    char err[128];
    assert_int_equal(gj_cl_fail(CL_SUCCESS, "x", err, sizeof err), 0);
    assert_int_not_equal(gj_cl_fail(CL_OUT_OF_RESOURCES, "clEnqueueNDRangeKernel", err, sizeof err), 0);
    assert_string_equal(err, "clEnqueueNDRangeKernel: CL_OUT_OF_RESOURCES");
}

static void test_list_devices(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/list.txt", tmpdir);
    FILE *f = fopen(path, "w+");
    assert_non_null(f);
    assert_int_equal(gj_cl_list_devices(f), 0);
    fclose(f);
    char *text = gj_read_file(path, NULL);
    assert_non_null(text);
    assert_non_null(strstr(text, "platform:"));
    assert_non_null(strstr(text, "[0]"));
    assert_non_null(strstr(text, "compute units"));
    assert_non_null(strstr(text, "fp64"));
    assert_non_null(strstr(text, "OpenCL C"));
    free(text);
}

static void test_device_choice(void **state)
{
    (void)state;
    gj_cl cl;
    char err[512];
    unsetenv("GJPT_DEVICE");
    assert_int_equal(gj_cl_open(&cl, env_settings(NULL), err, sizeof err), 0);
    assert_true(strlen(cl.device_name) > 0);
    assert_non_null(cl.queue);
    cl_command_queue_properties qp = 0;
    clGetCommandQueueInfo(cl.queue, CL_QUEUE_PROPERTIES, sizeof qp, &qp, NULL);
    assert_true(qp & CL_QUEUE_PROFILING_ENABLE);
    assert_false(qp & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE);
    char first[256];
    snprintf(first, sizeof first, "%s", cl.device_name);
    gj_cl_close(&cl);

    assert_int_equal(gj_cl_open(&cl, env_settings("0"), err, sizeof err), 0);
    gj_cl_close(&cl);

    /* a name substring, case-insensitive */
    char sub[8];
    snprintf(sub, sizeof sub, "%.4s", first);
    for (char *s = sub; *s; s++)
        *s = (char)((*s >= 'a' && *s <= 'z') ? *s - 32 : (*s >= 'A' && *s <= 'Z') ? *s + 32 : *s);
    assert_int_equal(gj_cl_open(&cl, env_settings(sub), err, sizeof err), 0);
    gj_cl_close(&cl);

    assert_int_not_equal(gj_cl_open(&cl, env_settings("no-such-device-xyz"), err, sizeof err), 0);
    assert_non_null(strstr(err, "no-such-device-xyz"));
    assert_int_not_equal(gj_cl_open(&cl, env_settings("999"), err, sizeof err), 0);
    assert_non_null(strstr(err, "no such device"));

    setenv("GJPT_DEVICE", "no-such-env-device", 1);
    assert_int_not_equal(gj_cl_open(&cl, env_settings(NULL), err, sizeof err), 0);
    assert_non_null(strstr(err, "GJPT_DEVICE"));
    unsetenv("GJPT_DEVICE");
}

/* Runs kernel `k` writing out[i] = f(i) and returns out[3]. */
static float run_fill(gj_cl *cl, cl_program prog)
{
    cl_int st;
    cl_kernel k = clCreateKernel(prog, "fill", &st);
    assert_int_equal(st, CL_SUCCESS);
    cl_mem buf = clCreateBuffer(cl->context, CL_MEM_WRITE_ONLY, 16 * sizeof(float), NULL, &st);
    assert_int_equal(st, CL_SUCCESS);
    clSetKernelArg(k, 0, sizeof buf, &buf);
    size_t g = 16;
    assert_int_equal(clEnqueueNDRangeKernel(cl->queue, k, 1, NULL, &g, NULL, 0, NULL, NULL), CL_SUCCESS);
    float out[16];
    assert_int_equal(clEnqueueReadBuffer(cl->queue, buf, CL_TRUE, 0, sizeof out, out, 0, NULL, NULL),
                     CL_SUCCESS);
    clReleaseMemObject(buf);
    clReleaseKernel(k);
    return out[3];
}

/* PoCL: CL_PLATFORM_NAME "Portable Computing Language" */
static int on_pocl(const gj_cl *cl)
{
    return strstr(cl->platform_name, "Portable Computing Language") != NULL ||
           strstr(cl->device_version, "PoCL") != NULL;
}

/* The number of gjpt cache entries (*.clbin) in dir (0 when it does not exist). */
static int clbin_files(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        n += len > 6 && strcmp(e->d_name + len - 6, ".clbin") == 0;
    }
    closedir(d);
    return n;
}

/* PoCL's options that gj_cl_binary_cache_applies reads, as the caller had them (restored by
 * restore_pocl_options) */
static const char *const pocl_vars[2] = {"POCL_KERNEL_CACHE", "POCL_WORK_GROUP_SPECIALIZATION"};
static char saved_pocl[2][64];
static int had_pocl[2];
static void save_pocl_options(void)
{
    for (int i = 0; i < 2; i++) {
        const char *v = getenv(pocl_vars[i]);
        had_pocl[i] = v != NULL;
        snprintf(saved_pocl[i], sizeof saved_pocl[i], "%s", v ? v : "");
    }
}
static void restore_pocl_options(void)
{
    for (int i = 0; i < 2; i++) {
        if (had_pocl[i])
            setenv(pocl_vars[i], saved_pocl[i], 1);
        else
            unsetenv(pocl_vars[i]);
    }
}

static void test_build_include_and_cache(void **state)
{
    (void)state;
    gj_cl cl;
    char err[1024];
    /* gjpt's cache, on every implementation: on PoCL it applies where PoCL's own kernel cache is
     * off (POCL_KERNEL_CACHE=0; gjpt reads it at each build, PoCL at its start: PoCL's own
     * cache may still be on in this process, which the counts below do not see) */
    save_pocl_options();
    setenv("POCL_KERNEL_CACHE", "0", 1);
    assert_int_equal(gj_cl_open(&cl, env_settings(caller_device()), err, sizeof err), 0);
    assert_int_equal(gj_cl_binary_cache_applies(&cl), 1);
    char hdr[600], src[600];
    snprintf(hdr, sizeof hdr, "%s/local_helper.h", tmpdir);
    snprintf(src, sizeof src, "%s/fill.cl", tmpdir);
    write_file(hdr, "#ifndef LOCAL_HELPER_H\n#define LOCAL_HELPER_H\n"
                    "inline float twice(float x) { return 2.0f * x + OFFSET; }\n#endif\n");
    write_file(src, "#include \"local_helper.h\"\n#include \"local_helper.h\"\n"
                    "__kernel void fill(__global float *out) {\n"
                    "  int i = get_global_id(0);\n  out[i] = twice((float)i);\n}\n");

    gj_build_stats s0 = gj_cl_build_stats();
    cl_program prog;
    assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=0.5f", &prog, err, sizeof err), 0);
    gj_build_stats s1 = gj_cl_build_stats();
    assert_int_equal(s1.compiled, s0.compiled + 1);
    assert_int_equal(s1.cache_hits, s0.cache_hits);
    assert_true(run_fill(&cl, prog) == 6.5f);
    clReleaseProgram(prog);

    /* Second build of the same source and options: a cache hit, no compilation. */
    assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=0.5f", &prog, err, sizeof err), 0);
    gj_build_stats s2 = gj_cl_build_stats();
    assert_int_equal(s2.compiled, s1.compiled);
    assert_int_equal(s2.cache_hits, s1.cache_hits + 1);
    assert_true(run_fill(&cl, prog) == 6.5f);
    clReleaseProgram(prog);

    /* Other options: a new key, compiled again. */
    assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=1.5f", &prog, err, sizeof err), 0);
    gj_build_stats s3 = gj_cl_build_stats();
    assert_int_equal(s3.compiled, s2.compiled + 1);
    assert_true(run_fill(&cl, prog) == 7.5f);
    clReleaseProgram(prog);

    /* A change in an included header changes the key too. */
    write_file(hdr, "#ifndef LOCAL_HELPER_H\n#define LOCAL_HELPER_H\n"
                    "inline float twice(float x) { return 2.0f * x + OFFSET + 10.0f; }\n#endif\n");
    assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=0.5f", &prog, err, sizeof err), 0);
    gj_build_stats s4 = gj_cl_build_stats();
    assert_int_equal(s4.compiled, s3.compiled + 1);
    assert_true(run_fill(&cl, prog) == 16.5f);
    clReleaseProgram(prog);

    /* GJPT_NO_CACHE=1 (settings.no_cache) always compiles. */
    setenv("GJPT_NO_CACHE", "1", 1);
    assert_int_equal(env_settings(NULL)->no_cache, 1);
    unsetenv("GJPT_NO_CACHE");
    cl.settings.no_cache = 1;
    assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=0.5f", &prog, err, sizeof err), 0);
    cl.settings.no_cache = 0;
    assert_int_equal(gj_cl_build_stats().compiled, s4.compiled + 1);
    clReleaseProgram(prog);
    /* and so does GJ_BUILD_NO_CACHE */
    assert_int_equal(gj_cl_build_program_flags(&cl, src, "-DOFFSET=0.5f", GJ_BUILD_NO_CACHE, &prog, err, sizeof err), 0);
    assert_int_equal(gj_cl_build_stats().compiled, s4.compiled + 2);
    clReleaseProgram(prog);
    gj_cl_close(&cl);
    restore_pocl_options();
}

/* On PoCL with its kernel cache and work-group specialization on (the defaults) gjpt neither
 * stores nor loads program binaries: the build compiles from source every time (PoCL's cache
 * serves the repeats), and no cache file is written. With either off gjpt's cache applies, and
 * elsewhere whatever the two say. */
static void test_no_binary_cache_on_pocl(void **state)
{
    (void)state;
    gj_cl cl;
    char err[1024];
    save_pocl_options();
    unsetenv("POCL_KERNEL_CACHE");
    unsetenv("POCL_WORK_GROUP_SPECIALIZATION");
    assert_int_equal(gj_cl_open(&cl, env_settings(caller_device()), err, sizeof err), 0);
    char cache[600], src[600];
    snprintf(cache, sizeof cache, "%s/pocl_rule_cache", tmpdir);
    snprintf(cl.settings.cache_dir, sizeof cl.settings.cache_dir, "%s", cache);
    snprintf(src, sizeof src, "%s/fill_pocl.cl", tmpdir);
    write_file(src, "__kernel void fill(__global float *out) {\n"
                    "  int i = get_global_id(0);\n  out[i] = 3.0f * (float)i + OFFSET;\n}\n");
    int pocl = on_pocl(&cl);
    print_message("device %s (%s): %s\n", cl.device_name, cl.platform_name,
                  pocl ? "PoCL, gjpt's cache off unless POCL_KERNEL_CACHE=0 or POCL_WORK_GROUP_SPECIALIZATION=0"
                       : "not PoCL, gjpt's cache on");
    assert_int_equal(gj_cl_binary_cache_applies(&cl), !pocl);
    setenv("POCL_KERNEL_CACHE", "1", 1);
    setenv("POCL_WORK_GROUP_SPECIALIZATION", "1", 1);
    assert_int_equal(gj_cl_binary_cache_applies(&cl), !pocl);
    setenv("POCL_KERNEL_CACHE", "0", 1);
    assert_int_equal(gj_cl_binary_cache_applies(&cl), 1);
    setenv("POCL_KERNEL_CACHE", "1", 1);
    setenv("POCL_WORK_GROUP_SPECIALIZATION", "0", 1);
    assert_int_equal(gj_cl_binary_cache_applies(&cl), 1);
    unsetenv("POCL_KERNEL_CACHE");
    unsetenv("POCL_WORK_GROUP_SPECIALIZATION");

    /* two builds of the same source and options */
    cl_program prog;
    gj_build_stats s0 = gj_cl_build_stats();
    for (int k = 0; k < 2; k++) {
        assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=0.25f", &prog, err, sizeof err), 0);
        assert_true(run_fill(&cl, prog) == 9.25f);
        clReleaseProgram(prog);
    }
    gj_build_stats s1 = gj_cl_build_stats();
    if (pocl) {
        assert_int_equal(clbin_files(cache), 0);     /* nothing stored */
        assert_int_equal(s1.compiled, s0.compiled + 2);  /* nothing loaded */
        assert_int_equal(s1.cache_hits, s0.cache_hits);
        /* with the specialization off gjpt's cache applies: stored, then loaded (the count
         * can see a file) */
        setenv("POCL_WORK_GROUP_SPECIALIZATION", "0", 1);
        for (int k = 0; k < 2; k++) {
            assert_int_equal(gj_cl_build_program(&cl, src, "-DOFFSET=0.25f", &prog, err, sizeof err), 0);
            assert_true(run_fill(&cl, prog) == 9.25f);
            clReleaseProgram(prog);
        }
        gj_build_stats s2 = gj_cl_build_stats();
        assert_int_equal(clbin_files(cache), 1);
        assert_int_equal(s2.compiled, s1.compiled + 1);
        assert_int_equal(s2.cache_hits, s1.cache_hits + 1);
    } else {
        assert_int_equal(clbin_files(cache), 1);
        assert_int_equal(s1.compiled, s0.compiled + 1);
        assert_int_equal(s1.cache_hits, s0.cache_hits + 1);
    }
    gj_cl_close(&cl);
    restore_pocl_options();
}

static void test_build_failure_reports_log(void **state)
{
    (void)state;
    gj_cl cl;
    char err[1024];
    assert_int_equal(gj_cl_open(&cl, env_settings(NULL), err, sizeof err), 0);
    char src[600], logpath[600];
    snprintf(src, sizeof src, "%s/broken.cl", tmpdir);
    snprintf(logpath, sizeof logpath, "%s/stderr.txt", tmpdir);
    write_file(src, "__kernel void fill(__global float *out) {\n"
                    "  out[0] = 1.0f;\n"
                    "  out[1] = undeclared_identifier_xyz;\n}\n");
    /* capture stderr, where the build log goes */
    fflush(stderr);
    int saved = dup(2);
    FILE *logf = fopen(logpath, "w");
    assert_non_null(logf);
    dup2(fileno(logf), 2);
    cl_program prog;
    int rc = gj_cl_build_program(&cl, src, "", &prog, err, sizeof err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    fclose(logf);
    assert_int_not_equal(rc, 0);
    assert_null(prog);
    assert_non_null(strstr(err, "broken.cl"));
    assert_non_null(strstr(err, "CL_BUILD_PROGRAM_FAILURE"));
    char *log = gj_read_file(logpath, NULL);
    assert_non_null(log);
    assert_non_null(strstr(log, "undeclared_identifier_xyz"));
    /* the log names the original file and line (via #line) */
    assert_non_null(strstr(log, "broken.cl:3"));
    free(log);

    /* a missing include is reported with file and line */
    write_file(src, "#include \"does_not_exist.h\"\n__kernel void fill(__global float *o){o[0]=0;}\n");
    assert_int_not_equal(gj_cl_build_program(&cl, src, "", &prog, err, sizeof err), 0);
    assert_non_null(strstr(err, "broken.cl:1"));
    assert_non_null(strstr(err, "does_not_exist.h"));

    /* a missing source file */
    assert_int_not_equal(gj_cl_build_program(&cl, "/nonexistent/x.cl", "", &prog, err, sizeof err), 0);
    assert_non_null(strstr(err, "/nonexistent/x.cl"));
    gj_cl_close(&cl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_names),
        cmocka_unit_test(test_list_devices),
        cmocka_unit_test(test_device_choice),
        cmocka_unit_test(test_build_include_and_cache),
        cmocka_unit_test(test_no_binary_cache_on_pocl),
        cmocka_unit_test(test_build_failure_reports_log),
    };
    return cmocka_run_group_tests_name("cl_runtime", tests, setup, teardown);
}
