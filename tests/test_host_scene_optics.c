/* The vendor optics extensions (docs/extensions/GJPT_*.md) as the glTF loader reads them:
 * every extension from small files (values, defaults, axes through rotated / scaled nodes,
 * per-node material copies), the benchmark polarizer scenes' extras, one bad file per
 * defect (message and non-zero return), the shipped optics scenes and the documented
 * examples, and the extensions' JSON Schemas checked on load (what they catch beyond the
 * loader's own checks, where the two agree, the validator's messages, every good file of
 * scenes/ and tests/data accepted). Data: tests/data/scenes/optics/ (make_optics_tests.py)
 * and scenes/.
 *
 * Expected numbers are worked out by hand from the files (the comments say how). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <cjson/cJSON.h>
#include <dirent.h>
#include <sys/stat.h>

#include "spectral/metals.h"
#include "scene/optics_schema.h"
#include "scene/scene.h"

/* The kernels' media header, evaluated on the host in double precision on the records the
 * loader fills (real.h compiles as host C; `__global` means nothing here). */
#define GJ_DOUBLE 1
#define __global
#include "kernels/optics/media.h"
#include "common/test_util.h"

#define DATA GJPT_SOURCE_DIR "/tests/data/scenes/optics/"
#define PI 3.14159265358979323846
#define S2 0.70710678118654752

static void load_path(const char *path, gj_scene *s) { gj_test_load_scene(path, s); }

static void load_ok(const char *rel, gj_scene *s)
{
    char path[1024];
    snprintf(path, sizeof path, "%s%s", DATA, rel);
    load_path(path, s);
}

#define assert_close gj_test_assert_close
#define assert_vec3 gj_test_assert_vec3

static const gj_material *find_material(const gj_scene *s, const char *name)
{
    for (size_t i = 0; i < s->num_materials; ++i)
        if (strcmp(s->materials[i].name, name) == 0) return &s->materials[i];
    print_error("no material '%s'\n", name);
    fail();
    return NULL;
}

static int material_index(const gj_scene *s, const char *name)
{
    return (int)(find_material(s, name) - s->materials);
}

/* ---- GJPT_materials_optical_element ------------------------------------------------ */

/* good_element.gltf (make_optics_tests.py): node order pol_rot (Rz 90), pol_plain, qwp,
 * circ_front, circ_flipped (Ry 180), hwp_scaled (Rz 30 * S(3, 0.5, 1)), circ_given. */
static void test_element(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_element.gltf", &s);
    assert_int_equal(s.num_materials, 7); /* 5 + pol@node1 + circ@node4 */

    /* pol: local axis (2,0,0) -> unit -> Rz(90) -> (0,1,0); transmittance 0.81 -> t_pass 0.9,
     * extinction 10^4 -> t_block = 0.9 / 100 */
    const gj_material *pol = &s.materials[0];
    assert_string_equal(pol->name, "pol");
    assert_int_equal(pol->optics.flags, GJ_OPTICS_ELEMENT);
    assert_int_equal(pol->optics.element.type, GJ_ELEMENT_LINEAR_POLARIZER);
    assert_vec3(pol->optics.element.axis, 0, 1, 0, 1e-7);
    assert_close(pol->optics.element.t_pass, 0.9, 1e-7);
    assert_close(pol->optics.element.t_block, 0.009, 1e-8);
    assert_int_equal(s.tri_material[0], 0);
    /* the unrotated node gets its own copy with the axis (1,0,0) */
    const int pol1 = material_index(&s, "pol@node1");
    assert_int_equal(pol1, 5);
    assert_int_equal(s.tri_material[2], pol1);
    assert_vec3(s.materials[pol1].optics.element.axis, 1, 0, 0, 0.0);
    assert_close(s.materials[pol1].optics.element.t_block, 0.009, 1e-8);

    /* qwp: world space (node ignored), (1,1,0)/sqrt2, 0.25 waves at 550 nm = pi/2 there */
    const gj_optical_element *q = &s.materials[1].optics.element;
    assert_int_equal(q->type, GJ_ELEMENT_RETARDER);
    assert_vec3(q->axis, S2, S2, 0, 1e-7);
    assert_close(q->retardance, PI / 2, 1e-6);
    assert_close(q->design_lambda, 550, 0.0);
    assert_close(q->t_pass, 1.0, 0.0);

    /* circular polarizer, default QWP: front node (normal +Z): pass +X, QWP (X+Y)/sqrt2 */
    const gj_optical_element *c = &s.materials[2].optics.element;
    assert_int_equal(c->type, GJ_ELEMENT_CIRCULAR_POLARIZER);
    assert_vec3(c->axis, 1, 0, 0, 1e-7);
    assert_vec3(c->normal, 0, 0, 1, 1e-7);
    assert_vec3(c->qwp_fast_axis, S2, S2, 0, 1e-7);
    assert_close(c->retardance, PI / 2, 1e-6);
    assert_close(c->design_lambda, 0, 0.0);
    assert_close(c->t_block, 0, 0.0);
    /* flipped node (Ry 180): normal -Z, pass -X, QWP = -X turned +45 deg about -Z = (-X+Y)/sqrt2 */
    const int cf = material_index(&s, "circ@node4");
    assert_int_equal(s.tri_material[8], cf);
    const gj_optical_element *f = &s.materials[cf].optics.element;
    assert_vec3(f->normal, 0, 0, -1, 1e-7);
    assert_vec3(f->axis, -1, 0, 0, 1e-7);
    assert_vec3(f->qwp_fast_axis, -S2, S2, 0, 1e-7);

    /* hwp: local (0,1,0) through R_z(30) S(3,0.5,1): (0,0.5,0) -> 0.5 (-sin30, cos30, 0) -> unit */
    const gj_optical_element *h = &s.materials[3].optics.element;
    assert_vec3(h->axis, -0.5, sqrt(0.75), 0, 1e-6);
    assert_close(h->retardance, PI, 1e-6);

    /* circ_given: explicit world QWP axis, extinction 100 -> t_block 0.1, zero-order at 560 */
    const gj_optical_element *g = &s.materials[4].optics.element;
    assert_vec3(g->qwp_fast_axis, S2, -S2, 0, 1e-7);
    assert_vec3(g->normal, 0, 0, 1, 1e-7); /* the quad's normal, although the axes are world */
    assert_close(g->t_block, 0.1, 1e-7);
    assert_close(g->design_lambda, 560, 0.0);
    assert_non_null(s.warnings);
    assert_non_null(strstr(s.warnings, "material 4 'circ_given': GJPT_materials_optical_element: unknown member 'note'"));
    gj_scene_free(&s);
}

/* ---- GJPT_materials_medium --------------------------------------------------------- */

static double row_dot(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void assert_orthonormal_rows(const float axes[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) assert_close(row_dot(&axes[3 * i], &axes[3 * j]), i == j ? 1.0 : 0.0, 1e-6);
}

static void test_medium(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_medium.gltf", &s);
    assert_int_equal(s.num_materials, 6);

    /* glass: Cauchy (1.5046, 0.0042); attenuation 2 /m at 500 nm: kappa = 2 * 500e-9 / (4 pi) */
    const gj_material_optics *o = &find_material(&s, "glass")->optics;
    assert_int_equal(o->flags, GJ_OPTICS_MEDIUM);
    assert_int_equal(o->medium_type, GJ_MEDIUM_TYPE_ISOTROPIC);
    assert_int_equal(o->medium.kind, GJ_MEDIUM_PRINCIPAL);
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(o->medium.model[k], GJ_IOR_CAUCHY);
        assert_close(o->medium.coef[k][0], 1.5046, 1e-7);
        assert_close(o->medium.coef[k][1], 0.0042, 1e-9);
        assert_close(o->medium.kappa[k], 2.0 * 500e-9 / (4 * PI), 1e-13);
    }
    assert_close(gj_ior_eval(GJ_IOR_CAUCHY, o->medium.coef[0], 500.0), 1.5046 + 0.0042 / 0.25, 1e-6);
    assert_close(o->medium.rot_power, 0.0, 0.0);

    /* quartz: optic axis local +Z, node Rx(90) -> world -Y (row 2); n_o on rows 0, 1;
     * absorption [o, e] = [1e-7, 3e-7]. Ghosh 1999 at 589.3 nm: n_o 1.5442, n_e 1.5533. */
    o = &find_material(&s, "quartz")->optics;
    assert_int_equal(o->medium_type, GJ_MEDIUM_TYPE_UNIAXIAL);
    assert_vec3(&o->medium.axes[6], 0, -1, 0, 1e-7);
    assert_orthonormal_rows(o->medium.axes);
    for (int k = 0; k < 3; ++k) assert_int_equal(o->medium.model[k], GJ_IOR_SELLMEIER);
    assert_close(o->medium.kappa[0], 1e-7, 1e-14); /* float: 1.2e-7 relative */
    assert_close(o->medium.kappa[1], 1e-7, 1e-14);
    assert_close(o->medium.kappa[2], 3e-7, 4e-14);
    const double n_o = gj_ior_eval(o->medium.model[0], o->medium.coef[0], 589.3);
    const double n_e = gj_ior_eval(o->medium.model[2], o->medium.coef[2], 589.3);
    assert_close(n_o, 1.5442, 2e-4);
    assert_close(n_e, 1.5533, 2e-4);
    assert_close(n_e - n_o, 0.0091, 1e-4);

    /* biaxial, world space: axes (1,0,0), (1,1,0), (0,0,5) -> the identity; axis 2 Abbe */
    o = &find_material(&s, "biax")->optics;
    assert_int_equal(o->medium_type, GJ_MEDIUM_TYPE_BIAXIAL);
    assert_vec3(&o->medium.axes[0], 1, 0, 0, 1e-7);
    assert_vec3(&o->medium.axes[3], 0, 1, 0, 1e-7);
    assert_vec3(&o->medium.axes[6], 0, 0, 1, 1e-7);
    assert_int_equal(o->medium.model[0], GJ_IOR_CONSTANT);
    assert_close(o->medium.coef[1][0], 1.53, 1e-7);
    assert_int_equal(o->medium.model[2], GJ_IOR_ABBE);
    assert_close(o->medium.coef[2][0], 1.55, 1e-7);
    assert_close(o->medium.coef[2][1], 20.0 / 40.0, 1e-7);

    /* sugar: 0.0332 deg/mm = 0.0332 * pi/180 * 1000 rad/m; CD delta_kappa 1e-6 -> 5e-7 */
    o = &find_material(&s, "sugar")->optics;
    assert_close(o->medium.rot_power, 0.0332 * PI / 180 * 1000, 1e-6);
    assert_close(o->medium.rot_lambda, 589.3, 1e-4);
    assert_close(o->medium.circ_dichroism, 5e-7, 1e-13);
    assert_close(o->medium.kappa[0], 1e-6, 1e-13);
    assert_close(o->medium.coef[2][0], 1.36, 1e-7);

    /* raw, node Rz(90): A = [[.005, -.001i], [.001i, -.005]] (q_xy 0.01, v_xy 0.002) becomes
     * R A R^T = [[-.005, -.001i], [.001i, .005]]: q_xy -> -0.01, v_xy unchanged, g unchanged */
    o = &find_material(&s, "raw")->optics;
    assert_int_equal(o->medium_type, GJ_MEDIUM_TYPE_RAW);
    assert_int_equal(o->medium.kind, GJ_MEDIUM_RAW);
    const double want[18] = {1.5, 1e-6, -0.01, 0, 0, 0, 0.002, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 18; ++i) assert_close(o->medium.raw[i], want[i], 1e-8);
    /* raw in world space: not rotated */
    o = &find_material(&s, "raw_world")->optics;
    assert_close(o->medium.raw[2], 0.01, 1e-9);
    gj_scene_free(&s);
}

/* KHR_materials_volume + ior + dispersion -> isotropic Abbe medium (n_d 1.6, 20/V = 0.5);
 * thin-walled (thickness 0) -> none; a GJPT medium wins over KHR. */
static void test_khr_volume(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_khr_volume.gltf", &s);
    const gj_material *m = find_material(&s, "flint");
    assert_int_equal(m->optics.flags, GJ_OPTICS_MEDIUM | GJ_OPTICS_MEDIUM_FROM_KHR);
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(m->optics.medium.model[k], GJ_IOR_ABBE);
        assert_close(m->optics.medium.coef[k][0], 1.6, 1e-7);
        assert_close(m->optics.medium.coef[k][1], 0.5, 1e-7);
        assert_close(m->optics.medium.kappa[k], 0.0, 0.0); /* absorption stays as the colour */
    }
    assert_vec3(m->attenuation_color, 0.9, 0.5, 0.2, 1e-7);
    assert_close(m->attenuation_distance, 0.5, 0.0);
    assert_int_equal(find_material(&s, "thin")->optics.flags, 0);
    const gj_material *o = find_material(&s, "override");
    assert_int_equal(o->optics.flags, GJ_OPTICS_MEDIUM);
    assert_close(o->optics.medium.coef[0][0], 1.33, 1e-7);
    gj_scene_free(&s);
}

/* Nesting priorities (GJPT_materials_medium.priority; a KHR_materials_volume medium's from
 * the material's extras.gjpt_medium_priority; 0 by default) and the retarder's off_axis. */
static void test_priority_off_axis(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_priority_off_axis.gltf", &s);
    assert_int_equal(find_material(&s, "glass_p2")->optics.medium_priority, 2);
    const gj_material *k = find_material(&s, "khr_m1");
    assert_int_equal(k->optics.flags, GJ_OPTICS_MEDIUM | GJ_OPTICS_MEDIUM_FROM_KHR);
    assert_int_equal(k->optics.medium_priority, -1);
    assert_int_equal(find_material(&s, "plain")->optics.medium_priority, 0);
    assert_int_equal(find_material(&s, "retarder_mitsuba")->optics.element.off_axis, GJ_OFF_AXIS_MITSUBA);
    assert_int_equal(find_material(&s, "retarder_none")->optics.element.off_axis, GJ_OFF_AXIS_NONE);
    assert_int_equal(find_material(&s, "calcite_dr")->optics.double_refraction, 1);
    assert_int_equal(find_material(&s, "glass_p2")->optics.double_refraction, 0);
    gj_scene_free(&s);
}

/* ---- GJPT_materials_conductor ------------------------------------------------------ */

static void test_conductor(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_conductor.gltf", &s);
    const gj_conductor *c = &find_material(&s, "gold")->optics.conductor;
    assert_int_equal(c->kind, GJ_CONDUCTOR_TABULATED);
    assert_int_equal(c->metal, gj_metal_find("Au"));
    float n, k;
    gj_metal_ior(c->metal, 550.0f, &n, &k);
    assert_close(c->n, n, 0.0);
    assert_close(c->k, k, 0.0);
    c = &find_material(&s, "copper")->optics.conductor;
    assert_int_equal(c->metal, gj_metal_find("Cu"));
    c = &find_material(&s, "const")->optics.conductor;
    assert_int_equal(c->kind, GJ_CONDUCTOR_CONSTANT);
    assert_int_equal(c->metal, -1);
    assert_close(c->n, 0.2, 1e-7);
    assert_close(c->k, 3.5, 0.0);
    const gj_material *p = find_material(&s, "plain_metal");
    assert_int_equal(p->optics.flags, 0);
    assert_int_equal(p->optics.conductor.kind, GJ_CONDUCTOR_NONE);
    gj_scene_free(&s);
}

/* ---- GJPT_emitter_polarization ----------------------------------------------------- */

static void test_emitter(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_emitter.gltf", &s);
    /* linear, degree 0.5 at 30 deg: (1, 0.5 cos 60, 0.5 sin 60, 0), reference local +X */
    const gj_emitter_polarization *e = &find_material(&s, "lin")->optics.emitter;
    assert_int_equal(find_material(&s, "lin")->optics.flags, GJ_OPTICS_EMITTER);
    assert_int_equal(e->type, GJ_EMITTER_LINEAR);
    assert_close(e->stokes[0], 1, 0.0);
    assert_close(e->stokes[1], 0.25, 1e-7);
    assert_close(e->stokes[2], 0.5 * sqrt(0.75), 1e-7);
    assert_close(e->stokes[3], 0, 1e-7);
    assert_vec3(e->reference_axis, 1, 0, 0, 0.0);
    /* circular right: S3 = -1 (clockwise looking into the beam); reference +Y through Rz(90) = -X */
    e = &find_material(&s, "circ_right")->optics.emitter;
    assert_int_equal(e->type, GJ_EMITTER_CIRCULAR);
    assert_close(e->stokes[1], 0, 1e-7);
    assert_close(e->stokes[2], 0, 1e-7);
    assert_close(e->stokes[3], -1, 1e-7);
    assert_vec3(e->reference_axis, -1, 0, 0, 1e-7);
    /* elliptical left, chi 20, psi -45: (1, 0, -cos 40, sin 40); world reference +Z */
    e = &find_material(&s, "ell_left")->optics.emitter;
    assert_close(e->stokes[1], 0, 1e-7);
    assert_close(e->stokes[2], -cos(40 * PI / 180), 1e-7);
    assert_close(e->stokes[3], sin(40 * PI / 180), 1e-7);
    assert_vec3(e->reference_axis, 0, 0, 1, 0.0);
    e = &find_material(&s, "unpol")->optics.emitter;
    assert_int_equal(e->type, GJ_EMITTER_UNPOLARIZED);
    assert_close(e->stokes[1] * e->stokes[1] + e->stokes[2] * e->stokes[2] + e->stokes[3] * e->stokes[3], 0, 0.0);
    assert_non_null(strstr(s.warnings, "material 4 'not_emissive': GJPT_emitter_polarization: the material has no emission"));
    assert_non_null(strstr(s.warnings, "material 3 'unpol': GJPT_emitter_polarization: handedness ignored for type unpolarized"));
    assert_null(strstr(s.warnings, "extras")); /* extras inside an extension object are allowed */
    gj_scene_free(&s);
}

/* The four extensions in extensionsRequired load like optional ones. */
static void test_required(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_required.gltf", &s);
    assert_int_equal(s.materials[0].optics.flags, GJ_OPTICS_ELEMENT);
    assert_int_equal(s.materials[1].optics.flags, GJ_OPTICS_CONDUCTOR);
    assert_int_equal(s.materials[1].optics.conductor.metal, gj_metal_find("Au"));
    assert_int_equal(s.materials[2].optics.flags, GJ_OPTICS_MEDIUM);
    assert_int_equal(s.materials[3].optics.flags, GJ_OPTICS_EMITTER);
    assert_null(s.warnings);
    gj_scene_free(&s);
    /* a medium on a quad: 4 open edges, a warning */
    load_ok("good_medium_open.gltf", &s);
    assert_int_equal(s.materials[0].optics.flags, GJ_OPTICS_MEDIUM);
    assert_non_null(s.warnings);
    assert_non_null(strstr(s.warnings, "material 0 'film' has GJPT_materials_medium but the primitive is not closed (4 edges"));
    gj_scene_free(&s);
}

/* Materials without any optics, and gj_material_default(). */
static void test_defaults(void **state)
{
    (void)state;
    gj_material m = gj_material_default();
    assert_int_equal(m.optics.flags, 0);
    assert_int_equal(m.optics.element.type, GJ_ELEMENT_NONE);
    assert_int_equal(m.optics.conductor.metal, -1);
    assert_close(m.optics.emitter.stokes[0], 1.0, 0.0);
    gj_scene s;
    char path[1024];
    snprintf(path, sizeof path, "%s", GJPT_SOURCE_DIR "/scenes/cornell_box.gltf");
    load_path(path, &s);
    for (size_t i = 0; i < s.num_materials; ++i) assert_int_equal(s.materials[i].optics.flags, 0);
    gj_scene_free(&s);
}

/* ---- the benchmark polarizer scenes: extras -> elements ---------------------------- */

static void test_bench_extras(void **state)
{
    (void)state;
    gj_scene s;
    /* three_0_45_90: p1 (theta 0) along +X, mid (45) (1,-1,0)/sqrt2, p2 (90) -Y; ideal */
    load_ok("bench/three_0_45_90.gltf", &s);
    assert_int_equal(s.materials[0].optics.flags, 0); /* backlight */
    const uint32_t fx = GJ_OPTICS_ELEMENT | GJ_OPTICS_ELEMENT_FROM_EXTRAS;
    for (int i = 1; i <= 3; ++i) {
        assert_int_equal(s.materials[i].optics.flags, fx);
        assert_int_equal(s.materials[i].optics.element.type, GJ_ELEMENT_LINEAR_POLARIZER);
        assert_close(s.materials[i].optics.element.t_pass, 1.0, 0.0);
        assert_close(s.materials[i].optics.element.t_block, 0.0, 0.0);
    }
    assert_vec3(s.materials[1].optics.element.axis, 1, 0, 0, 1e-7);
    assert_vec3(s.materials[2].optics.element.axis, S2, -S2, 0, 1e-7);
    assert_vec3(s.materials[3].optics.element.axis, 0, -1, 0, 1e-7);
    assert_null(s.warnings);
    gj_scene_free(&s);

    /* crossed_qwp45: the mid sheet is a quarter-wave retarder, fast axis (1,-1,0)/sqrt2 */
    load_ok("bench/crossed_qwp45.gltf", &s);
    const gj_optical_element *r = &s.materials[2].optics.element;
    assert_int_equal(r->type, GJ_ELEMENT_RETARDER);
    assert_vec3(r->axis, S2, -S2, 0, 1e-7);
    assert_close(r->retardance, PI / 2, 1e-6);
    assert_close(r->design_lambda, 0, 0.0);
    assert_vec3(s.materials[3].optics.element.axis, 0, -1, 0, 1e-7);
    gj_scene_free(&s);

    /* the same file rewritten by tools/convert_polarizer_extras.py (extension required):
     * the same elements, now from the extension */
    gj_scene c;
    load_ok("bench/crossed_qwp45.gltf", &s);
    load_ok("bench/crossed_qwp45_converted.gltf", &c);
    assert_int_equal(s.num_materials, c.num_materials);
    for (size_t i = 0; i < s.num_materials; ++i) {
        const gj_material_optics *a = &s.materials[i].optics, *b = &c.materials[i].optics;
        assert_int_equal(a->flags & ~(uint32_t)GJ_OPTICS_ELEMENT_FROM_EXTRAS, b->flags);
        assert_int_equal(b->flags & GJ_OPTICS_ELEMENT_FROM_EXTRAS, 0);
        assert_memory_equal(&a->element, &b->element, sizeof a->element);
        assert_string_equal(c.materials[i].extras_json, i == 0 ? s.materials[0].extras_json : "");
    }
    gj_scene_free(&c);
    gj_scene_free(&s);

    load_ok("bench/d090.gltf", &s);
    assert_vec3(s.materials[1].optics.element.axis, 1, 0, 0, 1e-7);
    assert_vec3(s.materials[2].optics.element.axis, 0, -1, 0, 1e-7);
    gj_scene_free(&s);

    /* theta only (no world axis): the bench convention (cos, -sin, 0), with a warning */
    load_ok("good_extras_theta.gltf", &s);
    assert_vec3(s.materials[0].optics.element.axis, sqrt(0.75), -0.5, 0, 1e-7);
    assert_non_null(strstr(s.warnings, "theta_deg taken in the bench scenes' frame"));
    gj_scene_free(&s);
}

/* ---- bad input ------------------------------------------------------------------- */

static const struct {
    const char *file, *what;
} kBad[] = {
    {"element_type", "material 1 'bad_element_type': GJPT_materials_optical_element.type: unknown type 'wire_grid'"},
    {"element_axis_zero", "GJPT_materials_optical_element.transmission_axis: axis has zero length"},
    {"element_axis_count", "material 1 'bad_element_axis_count': GJPT_materials_optical_element.transmission_axis: expected 3 numbers"},
    {"element_axis_type", "GJPT_materials_optical_element.transmission_axis: expected 3 numbers"},
    {"element_axis_missing", "GJPT_materials_optical_element: missing required member 'fast_axis'"},
    {"element_type_missing", "GJPT_materials_optical_element: missing required member 'type'"},
    {"element_extinction", "GJPT_materials_optical_element.extinction_ratio: 0.5 is not >= 1"},
    {"element_transmittance", "GJPT_materials_optical_element.transmittance: 1.5 is not in (0, 1]"},
    {"element_waves_no_design", "retardance_waves needs design_wavelength_nm"},
    {"element_two_retardances", "give retardance_deg or retardance_waves, not both"},
    {"element_space", "GJPT_materials_optical_element.space: unknown value 'object'"},
    {"element_not_object", "material 1 'bad_element_not_object': GJPT_materials_optical_element: expected an object"},
    {"element_circular_closed", "circular polarizer on a primitive without a definite normal"},
    {"element_circular_axis_normal", "transmission_axis is along the sheet's normal (node 1)"},
    {"medium_kind", "GJPT_materials_medium.kind: unknown kind 'plasma'"},
    {"medium_kind_missing", "GJPT_materials_medium: missing required member 'kind'"},
    {"medium_optic_axis", "material 1 'bad_medium_optic_axis': GJPT_materials_medium.optic_axis: expected 3 numbers"},
    {"medium_optic_axis_zero", "GJPT_materials_medium.optic_axis: axis has zero length"},
    {"medium_ior_negative", "GJPT_materials_medium.ior: index -1.5 is not > 0"},
    {"medium_ior_zero", "GJPT_materials_medium.n_e: index 0 is not > 0"},
    {"medium_ior_string", "GJPT_materials_medium.ior: expected a number or a dispersion object, got a string"},
    {"medium_ior_model", "GJPT_materials_medium.ior: unknown dispersion model 'herzberger'"},
    {"medium_sellmeier_pole", "GJPT_materials_medium.ior: sellmeier: n(lambda) is not a positive finite number"},
    {"medium_sellmeier_short", "GJPT_materials_medium.ior.sellmeier.B: expected 3 numbers"},
    {"medium_abbe_vd", "GJPT_materials_medium.ior.abbe.vd: Abbe number must be > 0"},
    {"medium_axes_degenerate", "GJPT_materials_medium.axes: degenerate"},
    {"medium_axes_zero", "GJPT_materials_medium.axes: degenerate"},
    {"medium_indices_count", "GJPT_materials_medium.indices: expected 3 indices"},
    {"medium_absorption_negative", "GJPT_materials_medium.absorption: must be >= 0"},
    {"medium_attenuation_no_lambda", "GJPT_materials_medium.attenuation: missing required member 'wavelength_nm'"},
    {"medium_raw_no_g", "GJPT_materials_medium.coefficients: missing required member 'g'"},
    {"medium_raw_complex", "GJPT_materials_medium.coefficients.gq_xy: expected 2 numbers"},
    {"medium_raw_gain", "GJPT_materials_medium.coefficients: the coefficients amplify light"},
    {"medium_cd_no_absorption", "GJPT_materials_medium.circular_dichroism: |kappa_L - kappa_R|/2"},
    {"medium_rotatory_missing", "GJPT_materials_medium.rotatory_power: missing required member 'deg_per_mm'"},
    {"medium_with_element", "GJPT_materials_medium: cannot be combined with a polarizer/retarder in extras"},
    {"medium_priority", "GJPT_materials_medium.priority: expected an integer in [-1000000, 1000000], got 1.5"},
    {"medium_double_refraction", "GJPT_materials_medium.double_refraction: expected true or false, got a string"},
    {"extras_priority", "material 1 'bad_extras_priority': extras.gjpt_medium_priority: expected a number, got a string"},
    {"element_off_axis", "GJPT_materials_optical_element.off_axis: unknown value 'cosine' (expected \"none\" or \"mitsuba\")"},
    {"conductor_metal", "GJPT_materials_conductor.metal: unknown metal 'unobtainium' (known: Au (gold), Ag (silver), Cu (copper), Al (aluminium/aluminum))"},
    {"conductor_both", "GJPT_materials_conductor: give exactly one of 'metal' or 'n' and 'k'"},
    {"conductor_k_negative", "GJPT_materials_conductor.k: -3 is not >= 0"},
    {"conductor_n_zero", "GJPT_materials_conductor.n: 0 is not > 0"},
    {"conductor_metal_type", "GJPT_materials_conductor.metal: expected a string, got a number"},
    {"emitter_degree", "material 1 'bad_emitter_degree': GJPT_emitter_polarization.degree: 1.5 is not in [0, 1]"},
    {"emitter_degree_negative", "GJPT_emitter_polarization.degree: -0.1 is not in [0, 1]"},
    {"emitter_type", "GJPT_emitter_polarization.type: unknown type 'radial'"},
    {"emitter_handedness_missing", "GJPT_emitter_polarization: missing required member 'handedness'"},
    {"emitter_handedness", "GJPT_emitter_polarization.handedness: unknown value 'clockwise'"},
    {"emitter_ellipticity", "GJPT_emitter_polarization.ellipticity_deg: 60 is not in [0, 45]"},
    {"emitter_reference_axis", "GJPT_emitter_polarization.reference_axis: axis has zero length"},
    {"extras_axis", "material 1 'bad_extras_axis': extras.polarizer.transmission_axis_world: expected 3 numbers"},
    {"extras_type", "extras.retarder.type: unknown type 'wave_plate'"},
    {"extras_retardance_missing", "extras.retarder: missing required member 'retardance_deg'"},
    /* caught by the JSON Schema only: the loader alone loads these, with warnings at most */
    {"schema_element_extensions", "material 1 'bad_schema_element_extensions': GJPT_materials_optical_element.extensions: "
                                  "expected an object, got a number (GJPT_materials_optical_element.schema.json)"},
    {"schema_element_retardances", "GJPT_materials_optical_element: give retardance_deg or retardance_waves, not both "
                                   "(GJPT_materials_optical_element.schema.json)"},
    {"schema_medium_unused_axis", "GJPT_materials_medium.optic_axis: expected 3 items, got 2 (GJPT_materials_medium.schema.json)"},
    {"schema_medium_raw_absorption", "GJPT_materials_medium.absorption: -0.1 is not >= 0 (GJPT_materials_medium.schema.json)"},
    {"schema_emitter_handedness", "GJPT_emitter_polarization.handedness: unknown value 'up' (expected \"left\" or "
                                  "\"right\") (GJPT_emitter_polarization.schema.json)"},
};

/* The bad files whose extension objects the schema alone accepts: defects only the loader's
 * semantic checks see (zero axes, degenerate axes, a Sellmeier pole, passivity, an unknown
 * metal, the primitive's normal, combinations of extensions) and the extras (no schema).
 * The schema alone rejects every other bad file too. */
static const char *const kSchemaPasses[] = {
    "element_axis_zero",      "element_circular_closed",  "element_circular_axis_normal",
    "medium_optic_axis_zero", "medium_sellmeier_pole",    "medium_axes_degenerate",
    "medium_axes_zero",       "medium_raw_gain",          "medium_cd_no_absorption",
    "medium_with_element",    "conductor_metal",          "emitter_reference_axis",
    "extras_axis",            "extras_type",              "extras_retardance_missing",
    "extras_priority",
};

/* The schema's verdict on the "extensions" of material 1 of a bad file (cJSON reads the file:
 * tinygltf would drop the non-object members some of them have). */
static int schema_rejects(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    assert_non_null(text);
    assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
    text[n] = '\0';
    fclose(f);
    cJSON *g = cJSON_Parse(text);
    free(text);
    assert_non_null(g);
    const cJSON *m = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(g, "materials"), 1);
    const cJSON *ext = cJSON_GetObjectItemCaseSensitive(m, "extensions");
    char *json = ext ? cJSON_PrintUnformatted(ext) : NULL;
    char err[512];
    const int rc = gj_optics_schema_check(json ? json : "{}", err, sizeof err);
    cJSON_free(json);
    cJSON_Delete(g);
    return rc != 0;
}

static void test_bad_input(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof kBad / sizeof kBad[0]; ++i) {
        char path[1024], err[1024];
        snprintf(path, sizeof path, "%sbad_%s.gltf", DATA, kBad[i].file);
        gj_scene s;
        memset(&s, 0x5a, sizeof s);
        int rc = gj_scene_load_gltf(path, &s, err, sizeof err);
        if (rc == 0 || !strstr(err, kBad[i].what) || strncmp(err, path, strlen(path)) != 0 || strchr(err, '\n'))
            print_error("bad_%s: rc %d, message \"%s\", expected \"%s\"\n", kBad[i].file, rc, err, kBad[i].what);
        assert_int_not_equal(rc, 0);
        assert_int_equal(strncmp(err, path, strlen(path)), 0);
        assert_non_null(strstr(err, kBad[i].what));
        assert_null(strchr(err, '\n'));
        assert_int_equal(s.num_materials, 0);
        assert_null(s.materials);
        gj_scene_free(&s);
        /* the loader's own checks come first (their messages stay); the schema's name the
         * schema. Where the loader catches the defect, the schema agrees unless the defect is
         * one it cannot see (kSchemaPasses). */
        const int by_schema = strncmp(kBad[i].file, "schema_", 7) == 0;
        assert_int_equal(strstr(err, ".schema.json)") != NULL, by_schema);
        int passes = 0;
        for (size_t k = 0; k < sizeof kSchemaPasses / sizeof kSchemaPasses[0]; ++k)
            passes = passes || strcmp(kBad[i].file, kSchemaPasses[k]) == 0;
        if (schema_rejects(path) == passes) print_error("bad_%s: the schema alone %s it\n", kBad[i].file, passes ? "rejects" : "accepts");
        assert_int_equal(schema_rejects(path), !passes);
    }
}

/* Every bad_*.gltf of the optics data is in kBad. */
static void test_bad_files_listed(void **state)
{
    (void)state;
    DIR *d = opendir(DATA);
    assert_non_null(d);
    int files = 0;
    for (struct dirent *e; (e = readdir(d));) {
        const size_t n = strlen(e->d_name);
        if (strncmp(e->d_name, "bad_", 4) != 0 || n < 9 || strcmp(e->d_name + n - 5, ".gltf") != 0) continue;
        ++files;
        int listed = 0;
        for (size_t i = 0; i < sizeof kBad / sizeof kBad[0]; ++i)
            listed = listed || (strlen(kBad[i].file) == n - 9 && strncmp(e->d_name + 4, kBad[i].file, n - 9) == 0);
        if (!listed) print_error("%s is not in kBad\n", e->d_name);
        assert_true(listed);
    }
    closedir(d);
    assert_int_equal(files, (int)(sizeof kBad / sizeof kBad[0]));
}

/* ---- the JSON Schemas (docs/extensions/, embedded at build time) ---------------------- */

static void expect_schema(const char *extensions, const char *what)
{
    char err[512];
    const int rc = gj_optics_schema_check(extensions, err, sizeof err);
    if (what ? (rc == 0 || !strstr(err, what)) : rc != 0)
        print_error("%s: rc %d, \"%s\", expected %s\n", extensions, rc, err, what ? what : "valid");
    if (!what) {
        assert_int_equal(rc, 0);
        return;
    }
    assert_int_not_equal(rc, 0);
    assert_non_null(strstr(err, what));
}

/* The validator's keywords, one message each (the loader's path style, the schema named). */
static void test_schema_messages(void **state)
{
    (void)state;
    char err[512];
    assert_int_equal(gj_optics_schemas_build(err, sizeof err), 0);
    assert_int_equal(gj_optics_schema_count, 4);
    static const char *const names[] = {"GJPT_emitter_polarization", "GJPT_materials_conductor", "GJPT_materials_medium",
                                        "GJPT_materials_optical_element"};
    for (size_t i = 0; i < 4; ++i) assert_string_equal(gj_optics_schemas[i].name, names[i]);

    /* valid, and other extensions are not looked at */
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"uniaxial\", \"n_o\": 1.54, "
                  "\"n_e\": {\"cauchy\": [1.55, 0.004]}, \"optic_axis\": [0, 0, 1], \"note\": 1}, "
                  "\"KHR_materials_ior\": {\"ior\": \"x\"}}", NULL);
    expect_schema("{}", NULL);
    /* type, of the object itself */
    expect_schema("{\"GJPT_materials_conductor\": 5}",
                  "GJPT_materials_conductor: expected an object, got a number (GJPT_materials_conductor.schema.json)");
    /* $ref + oneOf: every alternative wants another type; or the one the value was meant to be */
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"isotropic\", \"ior\": \"glass\"}}",
                  "GJPT_materials_medium.ior: expected a number or an object, got a string");
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"isotropic\", \"ior\": {\"cauchy\": [1.5, \"x\"]}}}",
                  "GJPT_materials_medium.ior.cauchy[1]: expected a number, got a string");
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"isotropic\", \"ior\": {\"cauchy\": [1.5]}}}",
                  "GJPT_materials_medium.ior.cauchy: expected 2 to 3 items, got 1");
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"isotropic\", \"ior\": 0}}",
                  "GJPT_materials_medium.ior: 0 is not > 0");
    /* additionalProperties false (an IOR is one model) */
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"isotropic\", "
                  "\"ior\": {\"cauchy\": [1.5, 0.01], \"abbe\": {\"nd\": 1.5, \"vd\": 40}}}}",
                  "GJPT_materials_medium.ior: member 'abbe' is not allowed here");
    /* items, minItems = maxItems */
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"biaxial\", \"indices\": [1.5, 1.6], "
                  "\"axes\": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}",
                  "GJPT_materials_medium.indices: expected 3 items, got 2");
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"biaxial\", \"indices\": [1.5, 1.6, 1.7], "
                  "\"axes\": [[1, 0, 0], [0, 1], [0, 0, 1]]}}",
                  "GJPT_materials_medium.axes[1]: expected 3 items, got 2");
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"biaxial\", \"indices\": [1.5, 1.6, 1.7], "
                  "\"axes\": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], \"double_refraction\": 1}}",
                  "GJPT_materials_medium.double_refraction: expected a boolean, got a number");
    /* enum, minimum, maximum */
    expect_schema("{\"GJPT_emitter_polarization\": {\"type\": \"radial\"}}",
                  "GJPT_emitter_polarization.type: unknown value 'radial' (expected \"unpolarized\", \"linear\", "
                  "\"circular\" or \"elliptical\")");
    expect_schema("{\"GJPT_materials_conductor\": {\"n\": 0.2, \"k\": -1}}", "GJPT_materials_conductor.k: -1 is not >= 0");
    expect_schema("{\"GJPT_emitter_polarization\": {\"type\": \"circular\", \"handedness\": \"left\", "
                  "\"ellipticity_deg\": 60}}",
                  "GJPT_emitter_polarization.ellipticity_deg: 60 is not <= 45");
    /* if / then: required, const */
    expect_schema("{\"GJPT_emitter_polarization\": {\"type\": \"circular\"}}",
                  "GJPT_emitter_polarization: missing required member 'handedness'");
    expect_schema("{\"GJPT_emitter_polarization\": {\"type\": \"unpolarized\", \"degree\": 0.5}}",
                  "GJPT_emitter_polarization.degree: must be 0");
    /* dependentRequired, not (both members; any of some) */
    expect_schema("{\"GJPT_materials_optical_element\": {\"type\": \"retarder\", \"fast_axis\": [1, 0, 0], "
                  "\"retardance_waves\": 0.25}}",
                  "GJPT_materials_optical_element: retardance_waves needs design_wavelength_nm");
    expect_schema("{\"GJPT_materials_medium\": {\"kind\": \"isotropic\", \"ior\": 1.5, \"absorption\": 0, "
                  "\"attenuation\": {\"per_m\": 1, \"wavelength_nm\": 500}}}",
                  "GJPT_materials_medium: give absorption or attenuation, not both");
    expect_schema("{\"GJPT_materials_conductor\": {\"metal\": \"Au\", \"k\": 1}}",
                  "GJPT_materials_conductor: must not have n or k");
    expect_schema("{\"GJPT_materials_conductor\": {\"n\": 0.2}}", "GJPT_materials_conductor: missing required member 'k'");
    /* not JSON, not an object */
    expect_schema("[1]", "extensions: expected an object");
    expect_schema("{", "extensions: ");
}

/* Every scene of scenes/ and every good file of tests/data (all but bad_*) loads: the schemas
 * accept what the loader accepts there. */
static int load_tree(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int loaded = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.') continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        assert_int_equal(stat(path, &st), 0);
        if (S_ISDIR(st.st_mode)) {
            loaded += load_tree(path);
            continue;
        }
        const size_t n = strlen(e->d_name);
        const int gltf = n > 5 && (strcmp(e->d_name + n - 5, ".gltf") == 0 || strcmp(e->d_name + n - 4, ".glb") == 0);
        if (!gltf || strncmp(e->d_name, "bad_", 4) == 0) continue;
        gj_scene s;
        char err[1024];
        const int rc = gj_scene_load_gltf(path, &s, err, sizeof err);
        if (rc != 0) print_error("%s\n", err);
        assert_int_equal(rc, 0);
        gj_scene_free(&s);
        ++loaded;
    }
    closedir(d);
    return loaded;
}

static void test_schema_good_files(void **state)
{
    (void)state;
    const int n = load_tree(GJPT_SOURCE_DIR "/scenes") + load_tree(GJPT_SOURCE_DIR "/tests/data");
    assert_true(n >= 50);
}

/* ---- the shipped scenes and the documented examples ---------------------------------- */

/* Each scene of tools/make_optics_scenes.py, with what must be in it. */
static const struct {
    const char *file;
    uint32_t flags; /* union of the materials' optics flags it must have */
    int elements;   /* at least this many element materials */
} kScenes[] = {
    {"polarizers.gltf", GJ_OPTICS_ELEMENT, 3},
    {"brewster_window.gltf", GJ_OPTICS_ELEMENT | GJ_OPTICS_MEDIUM | GJ_OPTICS_MEDIUM_FROM_KHR, 1},
    {"soap_film.gltf", 0, 0},
    {"oil_slick.gltf", 0, 0},
    {"dispersive_prism.gltf", GJ_OPTICS_MEDIUM | GJ_OPTICS_MEDIUM_FROM_KHR, 0},
    {"birefringent_wedge.gltf", GJ_OPTICS_ELEMENT | GJ_OPTICS_MEDIUM, 2},
    {"sugar_solution.gltf", GJ_OPTICS_ELEMENT | GJ_OPTICS_MEDIUM, 2},
    {"circular_polarizer_mirror.gltf", GJ_OPTICS_ELEMENT | GJ_OPTICS_CONDUCTOR, 2},
    {"metal_spheres.gltf", GJ_OPTICS_CONDUCTOR, 0},
    {"calcite_rhomb.gltf", GJ_OPTICS_ELEMENT | GJ_OPTICS_MEDIUM, 1},
    {"aragonite_block.gltf", GJ_OPTICS_ELEMENT | GJ_OPTICS_MEDIUM, 1},
};

static void test_scenes(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof kScenes / sizeof kScenes[0]; ++i) {
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/%s", GJPT_SOURCE_DIR, kScenes[i].file);
        gj_scene s;
        load_path(path, &s);
        uint32_t flags = 0;
        int elements = 0;
        for (size_t m = 0; m < s.num_materials; ++m) {
            flags |= s.materials[m].optics.flags;
            elements += (s.materials[m].optics.flags & GJ_OPTICS_ELEMENT) != 0;
        }
        if ((flags & kScenes[i].flags) != kScenes[i].flags || elements < kScenes[i].elements || s.warnings)
            print_error("%s: flags %#x, %d elements, warnings: %s\n", kScenes[i].file, flags, elements,
                        s.warnings ? s.warnings : "none");
        assert_int_equal(flags & kScenes[i].flags, kScenes[i].flags);
        assert_true(elements >= kScenes[i].elements);
        assert_null(s.warnings);
        assert_true(s.num_cameras >= 1);
        assert_true(s.has_emissive_triangles || s.num_lights > 0);
        if (!strcmp(kScenes[i].file, "aragonite_block.gltf")) {   /* biaxial with double refraction */
            int dr = 0;
            for (size_t m = 0; m < s.num_materials; ++m)
                dr += s.materials[m].optics.medium_type == GJ_MEDIUM_TYPE_BIAXIAL && s.materials[m].optics.double_refraction;
            assert_int_equal(dr, 1);
        }
        gj_scene_free(&s);
    }
}

static void test_examples(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        uint32_t flag;
    } ex[] = {
        {"GJPT_materials_optical_element", GJ_OPTICS_ELEMENT},
        {"GJPT_materials_medium", GJ_OPTICS_MEDIUM},
        {"GJPT_materials_conductor", GJ_OPTICS_CONDUCTOR},
        {"GJPT_emitter_polarization", GJ_OPTICS_EMITTER},
    };
    for (size_t i = 0; i < sizeof ex / sizeof ex[0]; ++i) {
        char rel[256];
        snprintf(rel, sizeof rel, "examples/%s.gltf", ex[i].name);
        gj_scene s;
        load_ok(rel, &s);
        assert_true(s.num_materials >= 1);
        for (size_t m = 0; m < s.num_materials; ++m) assert_true(s.materials[m].optics.flags & ex[i].flag);
        if (s.warnings) print_error("%s: %s\n", rel, s.warnings);
        assert_null(s.warnings);
        gj_scene_free(&s);
    }
}

/* ---- the C helpers --------------------------------------------------------------- */

static void test_helpers(void **state)
{
    (void)state;
    char err[256];
    /* Sellmeier with a pole at 500 nm (C = 0.25 um^2) inside the range */
    const float pole[6] = {1, 0, 0, 0.25f, 0, 0};
    assert_int_not_equal(gj_ior_check(GJ_IOR_SELLMEIER, pole, err, sizeof err), 0);
    /* BK7 (Schott): n(587.6) = 1.5168 */
    const float bk7[6] = {1.03961212f, 0.231792344f, 1.01046945f, 0.00600069867f, 0.0200179144f, 103.560653f};
    assert_int_equal(gj_ior_check(GJ_IOR_SELLMEIER, bk7, err, sizeof err), 0);
    assert_close(gj_ior_eval(GJ_IOR_SELLMEIER, bk7, 587.56), 1.5168, 1e-4);
    /* Abbe: n(587.56) = n_d */
    const float abbe[6] = {1.6f, 0.5f, 0, 0, 0, 0};
    assert_close(gj_ior_eval(GJ_IOR_ABBE, abbe, 587.56), 1.6, 1e-5);
    /* kappa: alpha = 4 pi kappa / lambda */
    assert_close(gj_kappa_from_attenuation(4 * PI, 1000.0), 1e-6, 1e-18);
    /* Gram-Schmidt keeps a0, and the sign of a2 */
    double ax[3][3] = {{0, 0, 2}, {1, 0, 1}, {0, -3, 0}};
    assert_int_equal(gj_optics_orthonormalize(ax), 0);
    assert_close(ax[0][2], 1, 1e-12);
    assert_close(ax[1][0], 1, 1e-12);
    assert_close(ax[2][1], -1, 1e-12);
    double dg[3][3] = {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    assert_int_not_equal(gj_optics_orthonormalize(dg), 0);
    /* a raw rotation by the identity changes nothing; by 90 deg twice = 180 deg leaves a
     * symmetric in-plane tensor unchanged */
    float raw[18] = {1.5f, 0, 0.01f, 0, 0.003f, 0, 0, 0.002f, 0.02f, 0, 0.004f, 0, 0, 0, 0, 0.001f, 0, 0};
    float r2[18];
    memcpy(r2, raw, sizeof raw);
    const double rz[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
    gj_raw_coefficients_rotate(r2, rz);
    gj_raw_coefficients_rotate(r2, rz);
    /* R(180) about z: xz, yz terms flip sign, xy terms and diagonals stay */
    const double sign[9] = {1, 1, 1, 1, 1, -1, -1, -1, -1};
    for (int i = 0; i < 9; ++i) {
        assert_close(r2[2 * i], sign[i] * raw[2 * i], 1e-8);
        assert_close(r2[2 * i + 1], sign[i] * raw[2 * i + 1], 1e-8);
    }
    /* raw passivity: Hermitian A with Im g >= 0 is fine; an anti-Hermitian v with Im g = 0 gains */
    const float passive[18] = {1.5f, 1e-6f, 0.01f, 0, 0, 0, 0.002f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const float lossless[18] = {1.5f, 0, 0.01f, 0, 0.02f, 0, 0.002f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    float gain[18] = {1.5f, 0, 0, 0, 0, 0, 0, 0.002f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    assert_int_equal(gj_raw_coefficients_check(passive, err, sizeof err), 0);
    assert_int_equal(gj_raw_coefficients_check(lossless, err, sizeof err), 0);
    assert_int_not_equal(gj_raw_coefficients_check(gain, err, sizeof err), 0);
    gain[1] = 0.001f; /* K = 0.001 I +- 0.001: eigenvalues 0.002, 0, 0.001: passive again */
    assert_int_equal(gj_raw_coefficients_check(gain, err, sizeof err), 0);
    gain[1] = 0.0009f;
    assert_int_not_equal(gj_raw_coefficients_check(gain, err, sizeof err), 0);
    /* gj_material_optics_check catches a broken record */
    gj_material_optics o = gj_material_optics_none();
    assert_int_equal(gj_material_optics_check(&o, err, sizeof err), 0);
    o.flags = GJ_OPTICS_ELEMENT;
    o.element.type = GJ_ELEMENT_LINEAR_POLARIZER;
    assert_int_equal(gj_material_optics_check(&o, err, sizeof err), 0);
    o.element.axis[1] = 1.0f; /* (1, 1, 0): not unit */
    assert_int_not_equal(gj_material_optics_check(&o, err, sizeof err), 0);
    o = gj_material_optics_none();
    o.flags = GJ_OPTICS_CONDUCTOR;
    o.conductor.kind = GJ_CONDUCTOR_TABULATED;
    o.conductor.metal = gj_metal_count;
    o.conductor.n = 1.0f;
    assert_int_not_equal(gj_material_optics_check(&o, err, sizeof err), 0);
    o = gj_material_optics_none();
    o.flags = GJ_OPTICS_MEDIUM;
    o.medium.kappa[1] = -1e-3f;
    assert_int_not_equal(gj_material_optics_check(&o, err, sizeof err), 0);
    float st[4];
    gj_stokes_from_ellipse(1.0, 0.0, PI / 4, st);
    assert_close(st[3], 1.0, 1e-7);
    assert_string_equal(gj_element_type_name(GJ_ELEMENT_CIRCULAR_POLARIZER), "circular_polarizer");
    assert_string_equal(gj_medium_type_name(GJ_MEDIUM_TYPE_UNIAXIAL), "uniaxial");
}

/* ---- the loaded media through the kernels' segment matrix ------------------------------ */

static double wrap_pi(double a)
{
    while (a > PI) a -= 2 * PI;
    while (a <= -PI) a += 2 * PI;
    return a;
}

/* Quartz (optic axis world -Y after the node's rotation): light along +Z through 1 mm sees
 * the retardance k0 d (n_e - n_o) between the Y (extraordinary) and X (ordinary)
 * polarizations, and the decays exp(-k0 kappa d) with kappa_o = 1e-7, kappa_e = 3e-7. The
 * sugar solution turns the plane of polarization clockwise seen facing the beam (negative
 * about +Z) by 0.0332 deg/mm, scaled by Biot's law, and absorbs the S3 > 0 ("left") mode
 * more: kappa +- delta_kappa/2. */
static void test_media_through_kernels(void **state)
{
    (void)state;
    gj_scene s;
    load_ok("good_medium.gltf", &s);
    const gj_medium_desc *q = &find_material(&s, "quartz")->optics.medium;
    const real3 w = make_real3(0, 0, 1);
    const double lam = 589.3, d = 1e-3, k0 = 2 * PI / (lam * 1e-9);
    cmat3 x = gj_medium_segment(q, w, lam, k0, d);
    const double n_o = gj_ior_eval(q->model[0], q->coef[0], lam), n_e = gj_ior_eval(q->model[2], q->coef[2], lam);
    /* the loader's float coefficients through the kernel's double formulas agree with gj_ior_eval */
    assert_close(gj_medium_axis_index(q, 2, lam), n_e, 1e-12);
    const double ret = wrap_pi(cx_arg(x.m[4]) - cx_arg(x.m[0])); /* e (Y) minus o (X) */
    assert_close(ret, wrap_pi(k0 * d * (n_e - n_o)), 1e-6);
    assert_close(cx_abs(x.m[0]), exp(-k0 * 1e-7 * d), 1e-7);
    assert_close(cx_abs(x.m[4]), exp(-k0 * 3e-7 * d), 1e-7);
    assert_close(cx_abs(x.m[1]), 0.0, 1e-9);
    /* along the optic axis (world -Y): no birefringence */
    x = gj_medium_segment(q, make_real3(0, -1, 0), lam, k0, d);
    assert_close(wrap_pi(cx_arg(x.m[0]) - cx_arg(x.m[8])), 0.0, 1e-9);

    const gj_medium_desc *sug = &find_material(&s, "sugar")->optics.medium;
    const double l = 0.1;
    for (int i = 0; i < 2; ++i) {
        const double lm = i == 0 ? 589.3 : 450.0, kk = 2 * PI / (lm * 1e-9);
        x = gj_medium_segment(sug, w, lm, kk, l);
        /* X-polarized in: out = first column */
        const double ang = atan2(x.m[3].x, x.m[0].x);
        const double want = -0.0332 * 100.0 * (589.3 / lm) * (589.3 / lm) * PI / 180.0;
        assert_close(ang, want, 1e-6);
        /* circular modes: (1, i) (S3 > 0) decays with kappa + 5e-7, (1, -i) with kappa - 5e-7 */
        for (int h = -1; h <= 1; h += 2) {
            const double c = sqrt(0.5);
            cplx ex = cx(c, 0), ey = cx(0, h * c); /* (1, h i)/sqrt2 */
            cplx ox = cx_add(cx_mul(x.m[0], ex), cx_mul(x.m[1], ey));
            cplx oy = cx_add(cx_mul(x.m[3], ex), cx_mul(x.m[4], ey));
            const double amp = sqrt(cx_abs2(ox) + cx_abs2(oy));
            assert_close(amp, exp(-kk * (1e-6 + h * 5e-7) * l), 1e-9);
        }
    }
    gj_scene_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_element),   cmocka_unit_test(test_medium),       cmocka_unit_test(test_khr_volume),
        cmocka_unit_test(test_priority_off_axis),
        cmocka_unit_test(test_conductor), cmocka_unit_test(test_emitter),      cmocka_unit_test(test_required),
        cmocka_unit_test(test_defaults),  cmocka_unit_test(test_bench_extras), cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_helpers),   cmocka_unit_test(test_examples),     cmocka_unit_test(test_scenes),
        cmocka_unit_test(test_media_through_kernels), cmocka_unit_test(test_bad_files_listed),
        cmocka_unit_test(test_schema_messages), cmocka_unit_test(test_schema_good_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
