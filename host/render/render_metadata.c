/* The render's record in its outputs' headers (see render_metadata.h). */
#include "render/render_metadata.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl/runtime.h"
#include "core/exit_codes.h"
#include "core/hash.h"
#include "image/exr.h"
#include "image/png.h"

void gj_metadata_init(gj_render_metadata *m) { memset(m, 0, sizeof *m); }

void gj_metadata_free(gj_render_metadata *m)
{
    for (int i = 0; i < m->count; i++) {
        free(m->entries[i].key);
        free(m->entries[i].value);
    }
    gj_metadata_init(m);
}

static char *dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

int gj_metadata_set(gj_render_metadata *m, const char *key, const char *value)
{
    char *v = dup(value);
    if (!v) return 1;
    for (int i = 0; i < m->count; i++)
        if (!strcmp(m->entries[i].key, key)) {
            free(m->entries[i].value);
            m->entries[i].value = v;
            return 0;
        }
    char *k = m->count < GJ_METADATA_MAX ? dup(key) : NULL;
    if (!k) {
        free(v);
        return 1;
    }
    m->entries[m->count].key = k;
    m->entries[m->count].value = v;
    m->count++;
    return 0;
}

const char *gj_metadata_get(const gj_render_metadata *m, const char *key)
{
    for (int i = 0; i < m->count; i++)
        if (!strcmp(m->entries[i].key, key)) return m->entries[i].value;
    return NULL;
}

int gj_metadata_copy(gj_render_metadata *dst, const gj_render_metadata *src)
{
    gj_metadata_init(dst);
    for (int i = 0; i < src->count; i++)
        if (gj_metadata_set(dst, src->entries[i].key, src->entries[i].value)) {
            gj_metadata_free(dst);
            return 1;
        }
    return 0;
}

/* ---- gjpt/options ---------------------------------------------------------- */

/* Appends " key=value" (no space before the first pair), value escaped. Returns 1 when full. */
static int put_pair(char *buf, size_t n, size_t *used, const char *key, const char *value)
{
    int w = snprintf(buf + *used, n - *used, "%s%s=", *used ? " " : "", key);
    if (w < 0 || (size_t)w >= n - *used) return 1;
    *used += (size_t)w;
    for (const unsigned char *p = (const unsigned char *)value; *p; p++) {
        int plain = *p > ' ' && *p < 0x7f && *p != '%' && *p != '=';
        w = plain ? snprintf(buf + *used, n - *used, "%c", *p) : snprintf(buf + *used, n - *used, "%%%02X", *p);
        if (w < 0 || (size_t)w >= n - *used) return 1;
        *used += (size_t)w;
    }
    return 0;
}

int gj_render_options_canonical(const gj_render_options *ro, int camera_index, const gj_output_opts *oo, char *buf,
                                size_t n)
{
    char v[10][1100];
    snprintf(v[0], sizeof v[0], "%d", ro->width);
    snprintf(v[1], sizeof v[1], "%d", ro->height);
    snprintf(v[2], sizeof v[2], "%d", camera_index);
    snprintf(v[3], sizeof v[3], "%d", ro->max_depth);
    snprintf(v[4], sizeof v[4], "%d", ro->rr_depth);
    snprintf(v[5], sizeof v[5], "%d", !ro->no_polarization);
    if (oo && oo->analyzer) snprintf(v[6], sizeof v[6], "%.17g", oo->analyzer_deg);
    else snprintf(v[6], sizeof v[6], "none");
    if (ro->env.type == GJ_ENV_MAP) snprintf(v[7], sizeof v[7], "map");
    else if (ro->env.type == GJ_ENV_UNIFORM)
        snprintf(v[7], sizeof v[7], "color:%.9g,%.9g,%.9g", (double)ro->env.color[0], (double)ro->env.color[1],
                 (double)ro->env.color[2]);
    else if (ro->env.type == GJ_ENV_SKY)
        snprintf(v[7], sizeof v[7], "sky:%.9g,%.9g,%.9g,%.9g", (double)ro->env.sky[0], (double)ro->env.sky[1],
                 (double)ro->env.sky[2], (double)ro->env.sky[3]);
    else snprintf(v[7], sizeof v[7], "none");
    snprintf(v[8], sizeof v[8], "%.9g", ro->fixed_lambda > 0.0f ? (double)ro->fixed_lambda : 0.0);
    snprintf(v[9], sizeof v[9], "%s", ro->cl_options ? ro->cl_options : "");
    static const char *const keys[10] = {"width", "height", "camera", "max-depth", "rr-depth", "polarization",
                                         "analyzer", "env", "fixed-lambda", "cl-options"};
    size_t used = 0;
    if (n) buf[0] = 0;
    for (int i = 0; i < 10; i++)
        if (put_pair(buf, n, &used, keys[i], v[i])) return 1;
    if (ro->spectral_guide) { /* only when on: files rendered without it keep their options */
        char g[64];
        snprintf(g, sizeof g, "%.9g:%d:%d:%d", (double)ro->spectral_guide_alpha, ro->spectral_guide_spp,
                 ro->spectral_guide_tile, ro->spectral_guide_mode);
        if (put_pair(buf, n, &used, "spectral-guide", g)) return 1;
    }
    return 0;
}

/* The start of key's "key=" in options (at the start or after a space), NULL when absent. */
static const char *find_key(const char *options, const char *key)
{
    size_t k = strlen(key);
    for (const char *p = options; p && *p;) {
        if (!strncmp(p, key, k) && p[k] == '=') return p;
        p = strchr(p, ' ');
        if (p) p++;
    }
    return NULL;
}

int gj_options_get(const char *options, const char *key, char *buf, size_t n)
{
    const char *p = find_key(options, key);
    if (!p) return 1;
    p += strlen(key) + 1;
    size_t len = strcspn(p, " ");
    snprintf(buf, n, "%.*s", (int)len, p);
    return 0;
}

int gj_options_set(const char *options, const char *key, const char *value, char *out, size_t n)
{
    const char *p = find_key(options, key);
    int w;
    if (!p) {
        w = snprintf(out, n, "%s%s%s=%s", options, *options ? " " : "", key, value);
    } else {
        const char *end = p + strlen(key) + 1;
        end += strcspn(end, " ");
        w = snprintf(out, n, "%.*s%s=%s%s", (int)(p - options), options, key, value, end);
    }
    return w < 0 || (size_t)w >= n;
}

/* ---- collecting ------------------------------------------------------------ */

int gj_render_metadata_collect(gj_render_metadata *m, const gj_scene *scene, const gj_render_options *ro,
                               int camera_index, const gj_output_opts *oo, const char *device, char *err,
                               size_t errlen)
{
    gj_metadata_init(m);
    uint64_t h = scene->file_hash;
    const char *env = ro->env.type == GJ_ENV_MAP ? ro->env.path : NULL;
    if (env) {
        size_t size = 0;
        char *bytes = gj_read_file(env, &size);
        if (!bytes) {
            snprintf(err, errlen, "%s: cannot read the environment map to hash it", env);
            return GJ_EXIT_INPUT;
        }
        h = gj_hash_file_part(h, bytes, size);
        free(bytes);
    }
    char num[64], hash[32], options[8192];
    if (gj_render_options_canonical(ro, camera_index, oo, options, sizeof options)) {
        snprintf(err, errlen, "%s: the render's options do not fit the header record (GJPT_CL_OPTIONS too long?)",
                 scene->path);
        return GJ_EXIT_USAGE;
    }
    int bad = 0;
    gj_hash_format(h, hash, sizeof hash);
    bad = bad || gj_metadata_set(m, "gjpt/version", GJPT_VERSION);
    snprintf(num, sizeof num, "%u", ro->seed);
    bad = bad || gj_metadata_set(m, "gjpt/seed", num);
    snprintf(num, sizeof num, "%d", ro->spp);
    bad = bad || gj_metadata_set(m, "gjpt/sppRequested", num) || gj_metadata_set(m, "gjpt/options", options) ||
          gj_metadata_set(m, "gjpt/scene", scene->path) || gj_metadata_set(m, "gjpt/sceneHash", hash) ||
          (env && gj_metadata_set(m, "gjpt/env", env)) || gj_metadata_set(m, "gjpt/device", device);
    if (bad) {
        gj_metadata_free(m);
        snprintf(err, errlen, "%s: out of memory for the render's metadata", scene->path);
        return GJ_EXIT_INPUT;
    }
    return 0;
}

/* ---- reading back ------------------------------------------------------------ */

typedef struct read_state {
    gj_render_metadata *m;
    int failed;
} read_state;

static void keep_gjpt(const char *key, const char *value, void *user)
{
    read_state *r = user;
    if (!strncmp(key, "gjpt/", 5) && gj_metadata_set(r->m, key, value)) r->failed = 1;
}

int gj_render_metadata_read(const char *path, gj_render_metadata *m, char *err, size_t errlen)
{
    gj_metadata_init(m);
    read_state r = {m, 0};
    gj_output_format f = gj_output_format_of(path);
    int bad;
    if (f == GJ_FORMAT_EXR) {
        bad = gj_exr_read_string_attrs(path, keep_gjpt, &r, err, errlen);
        int spp;
        char e[256], num[32];
        if (!bad && !gj_exr_read_int_attr(path, "gjpt/spp", &spp, e, sizeof e)) {
            snprintf(num, sizeof num, "%d", spp);
            keep_gjpt("gjpt/spp", num, &r);
        }
    } else if (f == GJ_FORMAT_PNG) {
        bad = gj_png_read_text(path, keep_gjpt, &r, err, errlen);
    } else {
        snprintf(err, errlen, "%s: %s", path,
                 f == GJ_FORMAT_PFM ? "a PFM file has no room for metadata" : "not an .exr or .png file");
        bad = 1;
    }
    if (!bad && r.failed) {
        snprintf(err, errlen, "%s: more than %d gjpt/ keys, or out of memory", path, GJ_METADATA_MAX);
        bad = 1;
    }
    if (bad) gj_metadata_free(m);
    return bad;
}
