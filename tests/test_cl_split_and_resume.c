/* Renders split and resumed, end to end with the real binary (docs/cli.md): resume, sample
 * ranges, merge, device faults and several devices at once:
 * - a render resumed from a partial EXR (--samples 0:K, or one stopped by SIGTERM) equals the
 *   uninterrupted render with the same seed on the same device bit for bit;
 * - a resume with another scene or other options is refused (exit 2) naming what differs;
 * - `render merge` of disjoint --samples ranges equals one render over their union, to at most
 *   1 ulp per value (the merge adds the ranges' double sums, the single render sums sample by
 *   sample; the two orders of the double additions differ by a few 2^-53, which can move the
 *   float32 rounding of the mean by one ulp and no more); overlapping ranges, mixed scenes or
 *   options and files without a state are refused;
 * - a device out of resources (GJPT_FAULT_INJECT) is retried once with half the path slots
 *   (the image is the same bit for bit: a sample does not depend on its slot); a second fault
 *   stops the render with exit 4, the passes completed written with their state, and a
 *   message saying what to try; the render then resumes to the fault-free image;
 * - --devices: the device of the test opened twice, and split in two by device fission, each
 *   part rendering some of the passes, gives the one-device image bit for bit;
 * - a pass's samples read on the render's queue after it or beside the next pass
 *   (GJPT_READBACK=serial / overlap, host/render/pass_readback.h; overlap is the default on
 *   devices other than CPUs) give the same image bit for bit, with checkpoints after every pass too; a failed read
 *   (GJPT_FAULT_INJECT read:2) keeps the passes before it, and the render resumes from them to
 *   that image; the SIGTERM and device-fault cases above run in both modes. */
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "common/render_child.h"
#include "common/test_util.h"
#include "image/exr.h"

static char g_dir[256];
static char g_render[1024];
static char g_cornell[1024];

#define W "16"
#define H "16"

static void path_in_dir(char *out, size_t n, const char *name) { snprintf(out, n, "%s/%s", g_dir, name); }

/* Runs render with the test image size and seed plus args; asserts the exit code. */
static void render_expect(int code, const char *needle, const char *const *args)
{
    const char *argv[64];
    int n = 0;
    /* the common options first, so that args can override them */
    const char *common[] = {"--width", W, "--height", H, "--seed", "5", "--quiet", "--checkpoint", "0", NULL};
    if (strcmp(args[0], "merge") != 0)
        for (int i = 0; common[i]; i++) argv[n++] = common[i];
    for (int i = 0; args[i] && n < 60; i++) argv[n++] = args[i];
    argv[n] = NULL;
    char *err = NULL;
    int rc = gj_test_run_child(g_render, g_dir, argv, &err, 0, 0);
    if (rc != code || (needle && !strstr(err, needle)))
        fprintf(stderr, "render %s %s ...: exit %d (expected %d), stderr:\n%s\n", args[0], args[1], rc, code, err);
    assert_int_equal(rc, code);
    if (needle) assert_non_null(strstr(err, needle));
    free(err);
}

static const char *const k_channels[] = {"R", "G", "B", "S1.R", "S2.G", "S3.B"};
#define NCH 6

/* The largest difference in ulps between the channels of two EXRs (same size); *differ counts
 * the values that are not bit-equal. */
static int64_t max_ulps(const char *a, const char *b, int *differ)
{
    char err[1024];
    float *pa, *pb;
    int wa, ha, wb, hb;
    if (gj_exr_read_channels(a, k_channels, NCH, &wa, &ha, &pa, err, sizeof err)) fail_msg("%s", err);
    if (gj_exr_read_channels(b, k_channels, NCH, &wb, &hb, &pb, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(wa, wb);
    assert_int_equal(ha, hb);
    int64_t worst = 0;
    *differ = 0;
    for (size_t i = 0; i < (size_t)wa * ha * NCH; i++) {
        int32_t ia, ib;
        memcpy(&ia, &pa[i], 4);
        memcpy(&ib, &pb[i], 4);
        /* ordered integers of the float bits (sign-magnitude to two's complement) */
        int64_t oa = ia < 0 ? (int64_t)INT32_MIN - ia : ia, ob = ib < 0 ? (int64_t)INT32_MIN - ib : ib;
        int64_t d = llabs(oa - ob);
        if (d) (*differ)++;
        if (d > worst) worst = d;
    }
    free(pa);
    free(pb);
    return worst;
}

static void test_resume_is_bit_exact(void **state)
{
    (void)state;
    char full[512], part[512], resumed[512];
    path_in_dir(full, sizeof full, "full.exr");
    path_in_dir(part, sizeof part, "part.exr");
    path_in_dir(resumed, sizeof resumed, "resumed.exr");
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", full, "--spp", "7", "--stokes", NULL});
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", part, "--samples", "0:3", "--stokes", NULL});
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", resumed, "--spp", "7", "--stokes", "--resume", part, NULL});
    int differ;
    assert_int_equal(max_ulps(full, resumed, &differ), 0);
    /* into the checkpoint itself, as a user repeats the command with --resume */
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", part, "--spp", "7", "--stokes", "--resume", part, NULL});
    assert_int_equal(max_ulps(full, part, &differ), 0);
    /* a finished render keeps no state; asking again says so */
    render_expect(2, "holds no gjpt render state",
                  (const char *[]){g_cornell, "-o", resumed, "--spp", "9", "--resume", full, NULL});
}

/* The device the test runs on (GJPT_DEVICE, else 0), as --devices names it. */
static const char *test_device(void)
{
    const char *d = getenv("GJPT_DEVICE");
    return d && *d ? d : "0";
}

/* The case resume is for: a render stopped by SIGTERM (as Slurm's time limit sends) goes on
 * to the same image as one that was never stopped. */
/* devices: NULL, or the --devices list that the stopped render runs on (the resume and the
 * render in one go run on the test's device). */
static void resume_after_sigterm(const char *devices)
{
    char stopped[512], full[512], e[1024];
    path_in_dir(stopped, sizeof stopped, "stopped.exr");
    path_in_dir(full, sizeof full, "full_term.exr");
    const char *args[] = {g_cornell, "-o", stopped, "--spp", "1000000", "--width", "8", "--height", "8", "--seed", "5",
                          "--quiet", "--stokes", devices ? "--devices" : NULL, devices, NULL};
    char *err = NULL;
    int rc = gj_test_run_child(g_render, g_dir, args, &err, 2.5, SIGTERM);
    if (rc != 143) fprintf(stderr, "exit %d:\n%s\n", rc, err);
    assert_int_equal(rc, 143);
    free(err);
    gj_exr_image img;
    if (gj_exr_read(stopped, &img, e, sizeof e)) fail_msg("%s", e);
    int done = img.spp;
    gj_exr_image_free(&img);
    assert_true(done > 0);
    char target[32], range[64];
    snprintf(target, sizeof target, "%d", done + 3);
    if (gj_exr_read_string_attr(stopped, "gjpt/sampleRanges", range, sizeof range, e, sizeof e)) fail_msg("%s", e);
    char want[64];
    snprintf(want, sizeof want, "0:%d", done);
    assert_string_equal(range, want);
    const char *resume[] = {g_cornell, "-o", stopped, "--spp", target, "--width", "8", "--height", "8", "--seed", "5",
                            "--quiet", "--stokes", "--resume", stopped, NULL};
    assert_int_equal(gj_test_run_child(g_render, g_dir, resume, NULL, 0, 0), 0);
    const char *once[] = {g_cornell, "-o", full, "--spp", target, "--width", "8", "--height", "8", "--seed", "5",
                          "--quiet", "--stokes", NULL};
    assert_int_equal(gj_test_run_child(g_render, g_dir, once, NULL, 0, 0), 0);
    int differ;
    assert_int_equal(max_ulps(full, stopped, &differ), 0);
}

/* The two ways of reading a pass back (the child renders inherit GJPT_READBACK). */
static const char *const k_readback[2] = { "serial", "overlap" };

static void test_resume_after_sigterm(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        setenv("GJPT_READBACK", k_readback[m], 1);
        resume_after_sigterm(NULL);
    }
    unsetenv("GJPT_READBACK");
    /* stopped on two devices: the film holds the passes of both in sample order */
    char twice[64];
    snprintf(twice, sizeof twice, "%s,%s", test_device(), test_device());
    resume_after_sigterm(twice);
}

static void test_resume_refused(void **state)
{
    (void)state;
    char part[512], out[512], other[512];
    path_in_dir(part, sizeof part, "part_r.exr");
    path_in_dir(out, sizeof out, "out_r.exr");
    path_in_dir(other, sizeof other, "other_scene.gltf");
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", part, "--samples", "0:2", NULL});
    render_expect(2, "seed (5 in", (const char *[]){g_cornell, "-o", out, "--spp", "4", "--resume", part,
                                                    "--seed", "6", NULL});
    render_expect(2, "max-depth", (const char *[]){g_cornell, "-o", out, "--spp", "4", "--resume", part,
                                                   "--max-depth", "3", NULL});
    /* the same scene file with one byte changed is another scene */
    char cmd[2200];
    snprintf(cmd, sizeof cmd, "sed 's/\"asset\"/\"asset\" /' '%s' > '%s' && cp '%s/tests/data/render/cornell.bin' '%s/'",
             g_cornell, other, GJPT_SOURCE_DIR, g_dir);
    assert_int_equal(system(cmd), 0);
    render_expect(2, "scene (", (const char *[]){other, "-o", out, "--spp", "4", "--resume", part, NULL});
    /* a range that does not start the one asked for, and a missing file */
    render_expect(2, "do not start", (const char *[]){g_cornell, "-o", out, "--samples", "1:4", "--resume", part, NULL});
    render_expect(2, "cannot open", (const char *[]){g_cornell, "-o", out, "--spp", "4", "--resume", "/nonexistent.exr",
                                                     NULL});
    render_expect(1, "disagree", (const char *[]){g_cornell, "-o", out, "--samples", "0:4", "--spp", "3", NULL});
    render_expect(1, "not a sample range", (const char *[]){g_cornell, "-o", out, "--samples", "4:4", NULL});
}

static void test_merge_equals_one_render(void **state)
{
    (void)state;
    char full[512], p[3][512], merged[512], merged2[512];
    path_in_dir(full, sizeof full, "full_m.exr");
    path_in_dir(merged, sizeof merged, "merged.exr");
    path_in_dir(merged2, sizeof merged2, "merged2.exr");
    const char *ranges[3] = {"0:3", "3:4", "4:9"};
    for (int k = 0; k < 3; k++) {
        char name[32];
        snprintf(name, sizeof name, "range%d.exr", k);
        path_in_dir(p[k], sizeof p[k], name);
        render_expect(0, NULL, (const char *[]){g_cornell, "-o", p[k], "--samples", ranges[k], "--stokes", NULL});
    }
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", full, "--spp", "9", "--stokes", NULL});
    render_expect(0, NULL, (const char *[]){"merge", p[2], p[0], p[1], "-o", merged, "--stokes", NULL});
    int differ;
    int64_t ulps = max_ulps(full, merged, &differ);
    fprintf(stderr, "merge of 0:3, 3:4, 4:9 against one render of 0:9: %d of %d values differ, by at most %lld ulp\n",
            differ, 16 * 16 * NCH, (long long)ulps);
    assert_true(ulps <= 1);
    /* the order of the arguments does not matter */
    render_expect(0, NULL, (const char *[]){"merge", p[0], p[1], p[2], "-o", merged2, "--stokes", NULL});
    assert_int_equal(max_ulps(merged, merged2, &differ), 0);
    char range[64], e[512];
    if (gj_exr_read_string_attr(merged, "gjpt/sampleRanges", range, sizeof range, e, sizeof e)) fail_msg("%s", e);
    assert_string_equal(range, "0:9");
    /* refused: overlapping ranges, a file without a state, another seed */
    render_expect(2, "overlap", (const char *[]){"merge", p[0], merged, "-o", merged2, NULL});
    render_expect(2, "holds no gjpt render state", (const char *[]){"merge", p[0], full, "-o", merged2, NULL});
    char seed7[512];
    path_in_dir(seed7, sizeof seed7, "seed7.exr");
    const char *a7[] = {g_cornell, "-o", seed7, "--samples", "9:10", "--width", W, "--height", H, "--seed", "7",
                        "--quiet", NULL};
    assert_int_equal(gj_test_run_child(g_render, g_dir, a7, NULL, 0, 0), 0);
    render_expect(2, "seed (5 in", (const char *[]){"merge", p[0], seed7, "-o", merged2, NULL});
    render_expect(1, "give the partial renders", (const char *[]){"merge", "-o", merged2, NULL});
    /* a merged file goes on with --resume: 0:4 merged, then resumed to 9 */
    render_expect(0, NULL, (const char *[]){"merge", p[1], p[0], "-o", merged2, "--stokes", NULL});
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", merged2, "--spp", "9", "--stokes", "--resume", merged2,
                                            NULL});
    assert_true(max_ulps(full, merged2, &differ) <= 1);
}

/* Runs render with GJPT_FAULT_INJECT=fault; returns the exit code, stderr in *err. */
static int render_with_fault(const char *fault, const char *const *args, char **err)
{
    setenv("GJPT_FAULT_INJECT", fault, 1);
    int rc = gj_test_run_child(g_render, g_dir, args, err, 0, 0);
    unsetenv("GJPT_FAULT_INJECT");
    return rc;
}

/* all: every case; else only a fault that stops the render after its first pass, with the
 * wavefront (the case where a read of a finished pass may be in flight at the fault) */
static void device_fault_retry(int all)
{
    char clean[512], faulty[512];
    path_in_dir(clean, sizeof clean, "clean.exr");
    path_in_dir(faulty, sizeof faulty, "faulty.exr");
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", clean, "--spp", "40", "--slots", "256", "--stokes", NULL});
    const char *args[] = {g_cornell, "-o", faulty, "--spp", "40", "--slots", "256", "--width", W, "--height", H,
                          "--seed", "5", "--quiet", "--checkpoint", "0", "--stokes", NULL};
    /* one launch fails, then one allocation: each retried once with half the slots */
    const char *faults[2] = {"launch:3", "alloc:1"};
    for (int k = 0; k < 2 * all; k++) {
        char *err = NULL;
        int rc = render_with_fault(faults[k], args, &err);
        if (rc != 0 || !strstr(err, "retrying once with half the path slots (256 -> 128)"))
            fprintf(stderr, "%s: exit %d:\n%s\n", faults[k], rc, err);
        assert_int_equal(rc, 0);
        assert_non_null(strstr(err, "retrying once with half the path slots (256 -> 128)"));
        free(err);
        int differ;
        assert_int_equal(max_ulps(clean, faulty, &differ), 0);
    }
    /* two allocations fail: exit 4 before any pass, nothing written, what to try said */
    remove(faulty);
    char *err = NULL;
    if (all) {
        assert_int_equal(render_with_fault("alloc:2", args, &err), 4);
        assert_non_null(strstr(err, "try --slots 64"));
        assert_non_null(strstr(err, "another device"));
        free(err);
        assert_int_not_equal(access(faulty, F_OK), 0);
    }
    /* every launch from the Nth fails (after the first pass): exit 4, the passes done are kept
     * with their state, and the render goes on from them to the fault-free image. Both path
     * loops (docs/rendering.md): the wavefront's first pass here takes 5 launches an iteration
     * over ~8 iterations, the fused loop's one launch (256 slots x 16 paths per launch). */
    static const char *const loops[2][2] = { { "wavefront", "launch:100:1000000" }, { "fused", "launch:4:1000000" } };
    for (int k = 0; k < (all ? 2 : 1); k++) {
        remove(faulty);
        setenv("GJPT_PATH_LOOP", loops[k][0], 1);
        int rc = render_with_fault(loops[k][1], args, &err);
        if (rc != 4) fprintf(stderr, "GJPT_PATH_LOOP=%s %s: exit %d:\n%s\n", loops[k][0], loops[k][1], rc, err);
        assert_int_equal(rc, 4);
        assert_non_null(strstr(err, "go on with --resume"));
        free(err);
        char range[64], e[512];
        if (gj_exr_read_string_attr(faulty, "gjpt/sampleRanges", range, sizeof range, e, sizeof e)) fail_msg("%s", e);
        assert_true(strncmp(range, "0:", 2) == 0);
        render_expect(0, NULL, (const char *[]){g_cornell, "-o", faulty, "--spp", "40", "--slots", "256", "--stokes",
                                                "--resume", faulty, NULL});
        unsetenv("GJPT_PATH_LOOP");
        int differ;
        assert_int_equal(max_ulps(clean, faulty, &differ), 0);
    }
}

static void test_device_fault_retry(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) { /* overlap: the case where it matters */
        setenv("GJPT_READBACK", k_readback[m], 1);
        device_fault_retry(m == 0);
    }
    unsetenv("GJPT_READBACK");
}

/* The same image, bit for bit, from the samples read after each pass and beside the next one,
 * with no checkpoint and with one after every pass (each takes the read in flight into the
 * film first); --verbose says which way the passes came back. */
static void test_readback_modes(void **state)
{
    (void)state;
    char serial[512], overlap[512];
    path_in_dir(serial, sizeof serial, "readback_serial.exr");
    path_in_dir(overlap, sizeof overlap, "readback_overlap.exr");
    static const char *const said[2] = { "each pass's samples read after it, on the render's queue",
                                         "each pass's samples read beside the next pass" };
    /* serial, then overlap without checkpoints and with one after every pass */
    for (int run = 0; run < 3; run++) {
        const int m = run > 0, c = run == 2;
        setenv("GJPT_READBACK", k_readback[m], 1);
        const char *args[] = {g_cornell, "-o", m ? overlap : serial, "--spp", "48", "--slots", "256",
                              "--width", "32", "--height", "32", "--seed", "5", "--quiet", "--stokes",
                              "--verbose", "--checkpoint", c ? "0.000001" : "0", NULL};
        char *err = NULL;
        int rc = gj_test_run_child(g_render, g_dir, args, &err, 0, 0);
        const char *p = strstr(err, " passes, ");
        int passes = 0;
        while (p && p > err && p[-1] >= '0' && p[-1] <= '9') p--;
        if (p) passes = atoi(p);
        if (rc != 0 || !strstr(err, said[m]) || passes < 2)
            fprintf(stderr, "GJPT_READBACK=%s: exit %d, %d passes:\n%s\n", k_readback[m], rc, passes, err);
        assert_int_equal(rc, 0);
        assert_non_null(strstr(err, said[m]));
        assert_true(passes >= 2); /* the first pass is one spp (256 slots), then the rest */
        free(err);
        int differ;
        if (m) assert_int_equal(max_ulps(serial, overlap, &differ), 0);
    }
    /* the second read fails (the last pass's, waited for at the end): exit 3, the passes before
     * it written with their state, and the render resumed to the same image */
    remove(overlap);
    const char *args[] = {g_cornell, "-o", overlap, "--spp", "48", "--slots", "256", "--width", "32", "--height",
                          "32", "--seed", "5", "--quiet", "--stokes", "--checkpoint", "0", NULL};
    char *err = NULL;
    int rc = render_with_fault("read:2", args, &err);
    if (rc != 3 || !strstr(err, "go on with --resume")) fprintf(stderr, "read:2: exit %d:\n%s\n", rc, err);
    assert_int_equal(rc, 3);
    const char *said_done = strstr(err, "render: the ");
    int said_spp = said_done ? atoi(said_done + strlen("render: the ")) : -1;
    free(err);
    char range[64], e[512];
    if (gj_exr_read_string_attr(overlap, "gjpt/sampleRanges", range, sizeof range, e, sizeof e)) fail_msg("%s", e);
    int done = strncmp(range, "0:", 2) == 0 ? atoi(range + 2) : -1;
    if (done <= 0 || done >= 48 || said_spp != done)
        fprintf(stderr, "read:2: sample ranges %s, \"the %d spp completed\"\n", range, said_spp);
    assert_true(done > 0 && done < 48);
    assert_int_equal(said_spp, done); /* the render's count leaves the lost pass out too */
    const char *resume[] = {g_cornell, "-o", overlap, "--spp", "48", "--slots", "256", "--width", "32", "--height",
                            "32", "--seed", "5", "--quiet", "--stokes", "--checkpoint", "0", "--resume", overlap, NULL};
    assert_int_equal(gj_test_run_child(g_render, g_dir, resume, NULL, 0, 0), 0);
    int differ;
    assert_int_equal(max_ulps(serial, overlap, &differ), 0);
    unsetenv("GJPT_READBACK");
}

/* Samples per pixel that device i rendered, from --verbose's "render: device i (...): N spp". */
static int device_spp(const char *err, int i)
{
    char key[32];
    snprintf(key, sizeof key, "render: device %d (", i);
    const char *p = strstr(err, key);
    if (!p || !(p = strstr(p, "): "))) return -1;
    return atoi(p + 3);
}

static void test_several_devices(void **state)
{
    (void)state;
    char one[512], split[512], twice[64], halves[64];
    path_in_dir(one, sizeof one, "one_device.exr");
    path_in_dir(split, sizeof split, "devices.exr");
    snprintf(twice, sizeof twice, "%s,%s", test_device(), test_device());
    snprintf(halves, sizeof halves, "%s/2", test_device());
    render_expect(0, NULL, (const char *[]){g_cornell, "-o", one, "--spp", "1500", "--slots", "256", "--stokes", NULL});
    /* the device twice, split in two, and twice with a checkpoint after every pass (written by
     * the film's thread while the devices render) */
    const char *specs[3] = {twice, halves, twice};
    for (int k = 0; k < 3; k++) {
        const char *args[] = {"--width", W, "--height", H, "--seed", "5", "--quiet", "--checkpoint",
                              k == 2 ? "0.000001" : "0", g_cornell, "-o", split, "--spp", "1500", "--slots", "256",
                              "--stokes", "--verbose", "--devices", specs[k], NULL};
        char *err = NULL;
        int rc = gj_test_run_child(g_render, g_dir, args, &err, 0, 0);
        int a = device_spp(err, 0), b = device_spp(err, 1);
        if (rc != 0 || a <= 0 || b <= 0 || a + b != 1500)
            fprintf(stderr, "--devices %s: exit %d, spp %d + %d:\n%s\n", specs[k], rc, a, b, err);
        assert_int_equal(rc, 0);
        assert_true(a > 0 && b > 0);
        assert_int_equal(a + b, 1500);
        free(err);
        int differ;
        assert_int_equal(max_ulps(one, split, &differ), 0);
    }
    render_expect(1, "cannot be combined with --devices",
                  (const char *[]){g_cornell, "-o", split, "--spp", "2", "--devices", twice, "--profile", NULL});
    render_expect(1, "exclude each other",
                  (const char *[]){g_cornell, "-o", split, "--spp", "2", "--devices", twice, "--device", "0", NULL});
    render_expect(3, "--devices: 99", (const char *[]){g_cornell, "-o", split, "--spp", "2", "--devices", "99", NULL});
    render_expect(3, "/K must be", (const char *[]){g_cornell, "-o", split, "--spp", "2", "--devices", "0/0", NULL});
    render_expect(3, "cannot split", (const char *[]){g_cornell, "-o", split, "--spp", "2", "--devices", "0/16", NULL});
}

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "/tmp/gjpt_resume_XXXXXX");
    if (!mkdtemp(g_dir)) return -1;
    const char *r = getenv("GJPT_RENDER");
    snprintf(g_render, sizeof g_render, "%s", r ? r : GJPT_SOURCE_DIR "/build/render");
    snprintf(g_cornell, sizeof g_cornell, "%s/tests/data/render/cornell.gltf", GJPT_SOURCE_DIR);
    if (access(g_render, X_OK)) {
        fprintf(stderr, "test_cl_split_and_resume: %s is not built (make build/render)\n", g_render);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    gj_test_remove_dir(g_dir); /* keeps its EXRs on request (test_util.h) */
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resume_is_bit_exact),
        cmocka_unit_test(test_resume_after_sigterm),
        cmocka_unit_test(test_resume_refused),
        cmocka_unit_test(test_merge_equals_one_render),
        cmocka_unit_test(test_device_fault_retry),
        cmocka_unit_test(test_readback_modes),
        cmocka_unit_test(test_several_devices),
    };
    return cmocka_run_group_tests_name("cl_split_and_resume", tests, setup, teardown);
}
