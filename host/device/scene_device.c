/* Flattens gj_scene into device buffers (see scene_gpu.h). */
#include "device/scene_device.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/bvh.h"
#include "image/exr.h"
#include "device/bsdfs.h"
#include "spectral/metals.h"
#include "render/render.h"
#include "spectral/spectrum.h"
#include "kernels/lights/light_gpu.h"
#include "kernels/materials/material_gpu.h"
#include "kernels/render/optics_gpu.h"

_Static_assert(sizeof(gj_gpu_material) == 224, "gj_gpu_material: host and kernel layouts must agree");

static float luminance(const float rgb[3])
{
    return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}

int gj_device_memory_check(const gj_cl *cl, const char *what, size_t total, size_t largest,
                           char *err, size_t errlen)
{
    /* $GJPT_DEVICE_MEM_LIMIT (bytes) pretends the device is that small: the
     * tests reach the out-of-memory path with it. */
    const char *lim = getenv("GJPT_DEVICE_MEM_LIMIT");
    if (lim && *lim) {
        cl_ulong l = strtoull(lim, NULL, 10);
        if ((cl_ulong)total > l) {
            snprintf(err, errlen, "%s: needs %.1f MiB of device memory, more than the %.3f MiB allowed "
                     "(GJPT_DEVICE_MEM_LIMIT) on %s", what, total / 1048576.0, l / 1048576.0, cl->device_name);
            return GJ_EXIT_DEVICE_MEMORY;
        }
    }
    if ((cl_ulong)largest > cl->max_alloc) {
        snprintf(err, errlen, "%s: a buffer of %.1f MiB exceeds the device's largest allocation "
                 "(CL_DEVICE_MAX_MEM_ALLOC_SIZE %.1f MiB on %s)", what, largest / 1048576.0,
                 cl->max_alloc / 1048576.0, cl->device_name);
        return GJ_EXIT_DEVICE_MEMORY;
    }
    if ((cl_ulong)total > cl->global_mem) {
        snprintf(err, errlen, "%s: needs %.1f MiB of device memory, the device has %.1f MiB "
                 "(CL_DEVICE_GLOBAL_MEM_SIZE on %s)", what, total / 1048576.0,
                 cl->global_mem / 1048576.0, cl->device_name);
        return GJ_EXIT_DEVICE_MEMORY;
    }
    return 0;
}

typedef struct host_buf { const void *data; size_t bytes; cl_mem *out; const char *name; } host_buf;

/* Builds the environment: uniform, or a map from an RGB float image. */
static int build_env_map(const char *path, float **tex_out, float **cdf_out, int *w_out, int *h_out,
                         double *mean_lum, char *err, size_t errlen)
{
    gj_exr_image img;
    if (gj_exr_read(path, &img, err, errlen)) return GJ_EXIT_INPUT;
    int W = img.width, H = img.height, nc = img.channels;
    size_t n = (size_t)W * H;
    float *tex = malloc(n * 4 * sizeof(float));
    float *cdf = malloc(((size_t)H + 1 + (size_t)H * (W + 1)) * sizeof(float));
    double *rowsum = malloc((size_t)H * sizeof(double));
    if (!tex || !cdf || !rowsum) {
        free(tex); free(cdf); free(rowsum); gj_exr_image_free(&img);
        snprintf(err, errlen, "%s: out of memory for a %dx%d environment", path, W, H);
        return GJ_EXIT_INPUT;
    }
    double total = 0.0, lum_sum = 0.0;
    for (int r = 0; r < H; r++) {
        double st = sin(M_PI * (r + 0.5) / H);
        float *cond = cdf + (H + 1) + (size_t)r * (W + 1);
        double acc = 0.0;
        cond[0] = 0.0f;
        for (int c = 0; c < W; c++) {
            const float *px = img.pixels + ((size_t)r * W + c) * nc;
            float rgb[3] = { fmaxf(px[0], 0.0f), fmaxf(px[1], 0.0f), fmaxf(px[2], 0.0f) };
            if (!isfinite(rgb[0]) || !isfinite(rgb[1]) || !isfinite(rgb[2])) rgb[0] = rgb[1] = rgb[2] = 0.0f;
            float f, co[3];
            gj_emission_params(rgb, &f, co);
            float *t = tex + ((size_t)r * W + c) * 4;
            t[0] = co[0]; t[1] = co[1]; t[2] = co[2]; t[3] = f;
            double l = luminance(rgb);
            lum_sum += l * st;
            acc += l * st + 1e-12;     /* never a zero row: keeps p > 0 where L > 0 */
            cond[c + 1] = (float)acc;
        }
        for (int c = 1; c <= W; c++) cond[c] = (float)(cond[c] / acc);
        cond[W] = 1.0f;
        rowsum[r] = acc;
        total += acc;
    }
    double a = 0.0;
    cdf[0] = 0.0f;
    for (int r = 0; r < H; r++) { a += rowsum[r]; cdf[r + 1] = (float)(a / total); }
    cdf[H] = 1.0f;
    double wsum = 0.0;
    for (int r = 0; r < H; r++) wsum += sin(M_PI * (r + 0.5) / H) * W;
    *mean_lum = wsum > 0 ? lum_sum / wsum : 0.0;
    free(rowsum);
    gj_exr_image_free(&img);
    *tex_out = tex; *cdf_out = cdf; *w_out = W; *h_out = H;
    return 0;
}

int gj_scene_gpu_upload(gj_cl *cl, const gj_scene *scene, const gj_env_options *env,
                        gj_scene_gpu *g, char *err, size_t errlen)
{
    memset(g, 0, sizeof(*g));
    g->env_light = -1;
    size_t nt = scene->num_triangles;
    if (nt == 0) {
        snprintf(err, errlen, "%s: the scene has no triangles", scene->path);
        return GJ_EXIT_INPUT;
    }
    int rc = GJ_EXIT_INPUT;
    float *verts = NULL, *packed = NULL, *trav = NULL, *nrm = NULL, *uvs = NULL, *light_cdf = NULL;
    float *env_tex = NULL, *env_cdf = NULL;
    int32_t *tmat = NULL, *tlight = NULL;
    gj_gpu_material *mats = NULL;
    gj_gpu_texture *texs = NULL;
    uint8_t *texels = NULL;
    gj_gpu_light *lights = NULL;
    gj_gpu_optics *optics = NULL;
    gj_medium_desc *media = NULL;
    gj_gpu_bsdf *bsdfs = NULL;
    float *metal_nk = NULL;
    gj_bvh bvh;
    memset(&bvh, 0, sizeof(bvh));

    verts = malloc(nt * 9 * sizeof(float));
    if (!verts) goto oom;
    for (size_t t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++)
            memcpy(verts + t * 9 + k * 3, scene->positions + 3 * (size_t)scene->indices[3 * t + k], 3 * sizeof(float));
    if (gj_bvh_build(verts, nt, NULL, &bvh, err, errlen)) { rc = GJ_EXIT_INPUT; goto fail; }
    g->bvh_ms = bvh.build_ms;
    g->bvh_depth = bvh.max_depth;
    g->num_nodes = bvh.num_nodes;
    g->num_tris = nt;

    size_t trav_bytes = gj_bvh_traversal_float4s(&bvh) * 4 * sizeof(float);
    trav = malloc(trav_bytes);
    packed = malloc(nt * 4 * GJ_BVH_TRI_FLOAT4S * sizeof(float));
    nrm = malloc(nt * 12 * sizeof(float));
    uvs = malloc(nt * 12 * sizeof(float));
    tmat = malloc(nt * sizeof(int32_t));
    tlight = malloc(nt * sizeof(int32_t));
    if (!trav || !packed || !nrm || !uvs || !tmat || !tlight) goto oom;
    gj_bvh_pack_traversal(&bvh, verts, trav);
    gj_bvh_pack_triangles(&bvh, verts, packed);
    g->bvh_bytes_per_tri = (double)(trav_bytes + nt * 4 * GJ_BVH_TRI_FLOAT4S * sizeof(float)) / (double)nt;

    /* Materials. */
    size_t nm = scene->num_materials ? scene->num_materials : 1;
    mats = calloc(nm, sizeof(gj_gpu_material));
    if (!mats) goto oom;
    for (size_t m = 0; m < nm; m++) {
        gj_material src = scene->num_materials ? scene->materials[m] : gj_material_default();
        gj_gpu_material *d = &mats[m];
        float c[3];
        gj_rgb_to_sigmoid(src.base_color, c);
        d->base[0] = c[0]; d->base[1] = c[1]; d->base[2] = c[2]; d->base[3] = src.base_color[3];
        memcpy(d->base_rgb, src.base_color, sizeof(d->base_rgb));
        float f = 0.0f;
        if (src.emissive[0] > 0.0f || src.emissive[1] > 0.0f || src.emissive[2] > 0.0f) {
            gj_emission_params(src.emissive, &f, c);
            d->emit[0] = c[0]; d->emit[1] = c[1]; d->emit[2] = c[2]; d->emit[3] = f;
            d->flags |= GJ_MAT_EMISSIVE;
        }
        d->metallic = fminf(fmaxf(src.metallic, 0.0f), 1.0f);
        float rough = fminf(fmaxf(src.roughness, 0.0f), 1.0f);
        d->alpha = fmaxf(rough * rough, 1e-3f);
        float ior = src.ior > 0.0f ? src.ior : 1.5f;
        float f0 = (ior - 1.0f) / (ior + 1.0f);
        f0 *= f0;
        float sc = (src.specular_color[0] + src.specular_color[1] + src.specular_color[2]) / 3.0f;
        d->spec_f0 = fminf(f0 * sc, 1.0f) * src.specular;
        d->spec_f90 = src.specular;
        if (src.double_sided) d->flags |= GJ_MAT_DOUBLE_SIDED;
        if (src.alpha_mode == GJ_ALPHA_MASK) {
            d->flags |= GJ_MAT_ALPHA_MASK;
            g->optics_flags |= GJ_SCENE_HAS_CUTOUTS; /* shadow rays then test alpha */
        }
        d->alpha_cutoff = src.alpha_cutoff;
        d->base_tex = (src.base_color_tex.texture >= 0 && (size_t)src.base_color_tex.texture < scene->num_textures)
                          ? src.base_color_tex.texture : -1;
        d->base_texcoord = src.base_color_tex.texcoord == 1 ? 1 : 0;
        memcpy(d->tex_xf, src.base_color_tex.transform, sizeof(d->tex_xf));
        /* metallicRoughnessTexture and emissiveTexture (kernels/materials/material_textures.h) */
        d->roughness = rough;
        const gj_texref *mr = &src.metallic_roughness_tex, *et = &src.emissive_tex;
        d->mr_tex = (mr->texture >= 0 && (size_t)mr->texture < scene->num_textures) ? mr->texture : -1;
        d->mr_texcoord = mr->texcoord == 1 ? 1 : 0;
        memcpy(d->mr_xf, mr->transform, sizeof(d->mr_xf));
        const gj_texref *it = &src.iridescence_thickness_tex;
        d->irid_tex = (it->texture >= 0 && (size_t)it->texture < scene->num_textures) ? it->texture : -1;
        d->irid_texcoord = it->texcoord == 1 ? 1 : 0;
        memcpy(d->irid_xf, it->transform, sizeof(d->irid_xf));
        d->emit_tex = (d->emit[3] > 0.0f && et->texture >= 0 && (size_t)et->texture < scene->num_textures)
                          ? et->texture : -1;
        d->emit_texcoord = et->texcoord == 1 ? 1 : 0;
        memcpy(d->emit_xf, et->transform, sizeof(d->emit_xf));
        memcpy(d->emit_rgb, src.emissive, 3 * sizeof(float));
    }

    /* Polarization optics, one record per material, and the medium table. */
    optics = calloc(nm, sizeof(gj_gpu_optics));
    media = calloc(nm, sizeof(gj_medium_desc));
    if (!optics || !media) goto oom;
    size_t nmed = 0;
    for (size_t m = 0; m < nm; m++) {
        gj_gpu_optics *o = &optics[m];
        o->medium = -1;
        o->emit_stokes[0] = 1.0f;
        o->emit_ref[0] = 1.0f;
        if (!scene->num_materials) continue;
        const gj_material *src = &scene->materials[m];
        const gj_material_optics *so = &src->optics;
        if (so->flags & GJ_OPTICS_ELEMENT && so->element.type != GJ_ELEMENT_NONE) {
            const gj_optical_element *e = &so->element;
            o->flags |= GJ_OPT_SHEET;
            o->element = e->type;
            memcpy(o->axis, e->axis, 3 * sizeof(float));
            memcpy(o->qwp_fast, e->qwp_fast_axis, 3 * sizeof(float));
            memcpy(o->normal, e->normal, 3 * sizeof(float));
            o->t_pass = e->t_pass;
            o->t_block = e->t_block;
            o->retardance = e->retardance;
            o->design_lambda = e->design_lambda;
            g->optics_flags |= GJ_SCENE_HAS_SHEETS;
        } else if (so->flags & GJ_OPTICS_MEDIUM) {
            o->flags |= GJ_OPT_MEDIUM;
            o->medium = (int)nmed;
            media[nmed++] = so->medium;
            if ((so->flags & GJ_OPTICS_MEDIUM_FROM_KHR) && isfinite(src->attenuation_distance) &&
                src->attenuation_distance > 0.0f) {
                float c[3], col[3];
                for (int k = 0; k < 3; k++) col[k] = fminf(fmaxf(src->attenuation_color[k], 1e-4f), 1.0f);
                gj_rgb_to_sigmoid(col, c);
                o->att[0] = c[0]; o->att[1] = c[1]; o->att[2] = c[2];
                o->att[3] = src->attenuation_distance;
            }
            g->optics_flags |= GJ_SCENE_HAS_MEDIA;
        }
        if ((so->flags & GJ_OPTICS_EMITTER) && so->emitter.type != GJ_EMITTER_UNPOLARIZED) {
            o->flags |= GJ_OPT_EMITTER_POL;
            memcpy(o->emit_stokes, so->emitter.stokes, 4 * sizeof(float));
            memcpy(o->emit_ref, so->emitter.reference_axis, 3 * sizeof(float));
            g->optics_flags |= GJ_SCENE_HAS_POL_EMITTERS;
        }
    }
    g->num_media = nmed;

    /* Surface BSDF records (kernels/materials/bsdf_gpu.h) and the metal tables. */
    bsdfs = calloc(nm, sizeof(gj_gpu_bsdf));
    metal_nk = gj_metal_pack();
    if (!bsdfs || !metal_nk) goto oom;
    for (size_t m = 0; m < nm; m++) {
        gj_material src = scene->num_materials ? scene->materials[m] : gj_material_default();
        if (gj_bsdf_gpu_from_material(&src, &bsdfs[m], err, errlen)) {
            rc = GJ_EXIT_INPUT;
            goto fail;
        }
    }

    /* Textures: one RGBA8 buffer. */
    size_t ntex = scene->num_textures, ntexels = 0;
    for (size_t t = 0; t < ntex; t++) ntexels += (size_t)scene->textures[t].width * scene->textures[t].height;
    texs = calloc(ntex ? ntex : 1, sizeof(gj_gpu_texture));
    texels = calloc(ntexels ? ntexels : 1, 4);
    if (!texs || !texels) goto oom;
    {
        size_t off = 0;
        for (size_t t = 0; t < ntex; t++) {
            const gj_texture *s = &scene->textures[t];
            size_t n = (size_t)s->width * s->height;
            texs[t].offset = (int)off;
            texs[t].width = s->width;
            texs[t].height = s->height;
            texs[t].flags = (s->wrap_s == 33071 ? 1 : 0) | (s->wrap_t == 33071 ? 2 : 0) |
                            (s->wrap_s == 33648 ? 4 : 0) | (s->wrap_t == 33648 ? 8 : 0) | (s->nearest ? 16 : 0);
            memcpy(texels + off * 4, s->rgba, n * 4);
            off += n;
        }
    }

    /* Per-triangle arrays in leaf order; emissive triangles become lights. */
    size_t nlight_max = nt + scene->num_lights + 1;
    lights = calloc(nlight_max, sizeof(gj_gpu_light));
    double *power = calloc(nlight_max, sizeof(double));
    if (!lights || !power) { free(power); goto oom; }
    size_t nl = 0;
    for (size_t i = 0; i < nt; i++) {
        uint32_t t = bvh.prim_order[i];
        int32_t mi = scene->tri_material[t];
        if (mi < 0 || (size_t)mi >= nm) mi = 0;
        tmat[i] = mi;
        tlight[i] = -1;
        for (int k = 0; k < 3; k++) {
            uint32_t vi = scene->indices[3 * t + k];
            memcpy(nrm + i * 12 + k * 4, scene->normals + 3 * (size_t)vi, 3 * sizeof(float));
            nrm[i * 12 + k * 4 + 3] = 0.0f;
            memcpy(uvs + i * 12 + k * 2, scene->texcoords0 + 2 * (size_t)vi, 2 * sizeof(float));
            memcpy(uvs + i * 12 + 6 + k * 2, scene->texcoords1 + 2 * (size_t)vi, 2 * sizeof(float));
        }
        const gj_gpu_material *m = &mats[mi];
        if (m->emit[3] > 0.0f) {
            const float *v0 = packed + i * 12, *v1 = v0 + 4, *v2 = v0 + 8;
            float e1[3] = { v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2] };
            float e2[3] = { v2[0] - v0[0], v2[1] - v0[1], v2[2] - v0[2] };
            float cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
            float area = 0.5f * sqrtf(cx * cx + cy * cy + cz * cz);
            if (!(area > 0.0f)) continue;
            lights[nl].n[0] = cx / (2.0f * area);
            lights[nl].n[1] = cy / (2.0f * area);
            lights[nl].n[2] = cz / (2.0f * area);
            gj_gpu_light *l = &lights[nl];
            l->type = GJ_LIGHT_TRI;
            l->prim = (int)i;
            l->area = area;
            memcpy(l->p0, v0, 3 * sizeof(float));
            memcpy(l->p1, e1, 3 * sizeof(float));
            memcpy(l->p2, e2, 3 * sizeof(float));
            memcpy(l->emit, m->emit, 4 * sizeof(float));
            const gj_material *sm = scene->num_materials ? &scene->materials[mi] : NULL;
            /* By the factor even with an emissive texture (the texel only scales it down):
             * unbiased, as every emitting triangle keeps a non-zero probability. */
            power[nl] = M_PI * area * (sm ? luminance(sm->emissive) : 1.0);
            tlight[i] = (int)nl;
            nl++;
        }
    }
    g->num_emissive_tris = nl;

    /* Scene extent (camera framing, ray offsets, light power estimates). */
    float radius = 0.0f;
    for (int k = 0; k < 3; k++) {
        g->center[k] = 0.5f * (scene->bounds_min[k] + scene->bounds_max[k]);
        float h = 0.5f * (scene->bounds_max[k] - scene->bounds_min[k]);
        radius += h * h;
    }
    g->radius = sqrtf(radius);
    if (!(g->radius > 0.0f)) g->radius = 1.0f;

    /* Punctual lights (KHR_lights_punctual). */
    for (size_t k = 0; k < scene->num_lights; k++) {
        const gj_light *s = &scene->lights[k];
        float rgb[3] = { s->color[0] * s->intensity, s->color[1] * s->intensity, s->color[2] * s->intensity };
        if (!(luminance(rgb) > 0.0f)) continue;
        gj_gpu_light *l = &lights[nl];
        l->prim = -1;
        float f, c[3];
        gj_emission_params(rgb, &f, c);
        l->emit[0] = c[0]; l->emit[1] = c[1]; l->emit[2] = c[2]; l->emit[3] = f;
        memcpy(l->p0, s->position, 3 * sizeof(float));
        memcpy(l->p1, s->direction, 3 * sizeof(float));
        double lum = luminance(rgb);
        if (s->type == GJ_LIGHT_DIRECTIONAL) {
            l->type = GJ_LIGHT_DIR;
            power[nl] = lum * M_PI * g->radius * g->radius;
        } else if (s->type == GJ_LIGHT_SPOT) {
            l->type = GJ_LIGHT_SPOT;
            l->p2[0] = cosf(s->outer_cone);
            l->p2[1] = cosf(s->inner_cone);
            power[nl] = lum * 2.0 * M_PI * (1.0 - 0.5 * (l->p2[0] + l->p2[1]));
        } else {
            l->type = GJ_LIGHT_POINT;
            power[nl] = lum * 4.0 * M_PI;
        }
        nl++;
    }
    g->num_punctual = nl - g->num_emissive_tris;

    /* Environment. */
    double env_lum = 0.0;
    g->env_type = env ? env->type : GJ_ENV_NONE;
    if (g->env_type == GJ_ENV_NONE && nl == 0) {
        g->env_type = GJ_ENV_UNIFORM;
        g->default_env = 1;
    }
    if (g->env_type == GJ_ENV_UNIFORM) {
        float rgb[3] = { 1.0f, 1.0f, 1.0f };
        if (!g->default_env) memcpy(rgb, env->color, sizeof(rgb));
        float f = 0.0f, c[3] = { 0, 0, 0 };
        if (luminance(rgb) > 0.0f || rgb[0] > 0 || rgb[1] > 0 || rgb[2] > 0) gj_emission_params(rgb, &f, c);
        g->env_coef[0] = c[0]; g->env_coef[1] = c[1]; g->env_coef[2] = c[2]; g->env_coef[3] = f;
        env_lum = luminance(rgb);
        if (!(f > 0.0f)) g->env_type = GJ_ENV_NONE;
    } else if (g->env_type == GJ_ENV_MAP) {
        rc = build_env_map(env->path, &env_tex, &env_cdf, &g->env_width, &g->env_height, &env_lum, err, errlen);
        if (rc) { free(power); goto fail; }
    }
    /* Only a map is sampled by next-event estimation: for a uniform environment
     * BRDF sampling alone is better (a cosine lobe is its exact importance
     * sampling for Lambert), so it is reached by BRDF sampling only, MIS weight 1. */
    if (g->env_type == GJ_ENV_MAP && env_lum > 0.0) {
        gj_gpu_light *l = &lights[nl];
        l->type = GJ_LIGHT_ENV;
        l->prim = -1;
        power[nl] = env_lum * 4.0 * M_PI * M_PI * g->radius * g->radius;
        g->env_light = (int)nl;
        nl++;
    }
    g->num_lights = nl;
    light_cdf = malloc((nl + 1) * sizeof(float));
    if (!light_cdf) { free(power); goto oom; }
    {
        double tot = 0.0;
        for (size_t k = 0; k < nl; k++) tot += power[k];
        double a = 0.0;
        light_cdf[0] = 0.0f;
        for (size_t k = 0; k < nl; k++) {
            double p = tot > 0.0 ? power[k] / tot : 1.0 / (double)nl;
            lights[k].pmf = (float)p;
            a += p;
            light_cdf[k + 1] = (float)a;
        }
        if (nl) light_cdf[nl] = 1.0f;
    }
    free(power);

    /* Spectral tables. */
    size_t n_d65, n_wl, n_up;
    const float *d65 = gj_d65_table(&n_d65);
    const float *wl = gj_wavelength_table(&n_wl);
    const float *up = gj_uplift_table(&n_up);
    if (!up) {
        snprintf(err, errlen, "the RGB uplift table could not be loaded (see the message above)");
        rc = GJ_EXIT_INPUT;
        goto fail;
    }
    float dummy[4] = { 0, 0, 0, 0 };
    size_t env_tex_bytes = env_tex ? (size_t)g->env_width * g->env_height * 4 * sizeof(float) : sizeof(dummy);
    size_t env_cdf_bytes = env_cdf ? ((size_t)g->env_height + 1 + (size_t)g->env_height * (g->env_width + 1)) * sizeof(float)
                                   : sizeof(dummy);
    host_buf bufs[] = {
        { trav, trav_bytes, &g->nodes, "BVH" },
        { packed, nt * 4 * GJ_BVH_TRI_FLOAT4S * sizeof(float), &g->tris, "triangles" },
        { nrm, nt * 12 * sizeof(float), &g->tri_normals, "normals" },
        { uvs, nt * 12 * sizeof(float), &g->tri_uvs, "texture coordinates" },
        { tmat, nt * sizeof(int32_t), &g->tri_mat, "triangle materials" },
        { tlight, nt * sizeof(int32_t), &g->tri_light, "triangle lights" },
        { mats, nm * sizeof(gj_gpu_material), &g->mats, "materials" },
        { optics, nm * sizeof(gj_gpu_optics), &g->optics, "material optics" },
        { media, (nmed ? nmed : 1) * sizeof(gj_medium_desc), &g->media, "media" },
        { bsdfs, nm * sizeof(gj_gpu_bsdf), &g->bsdfs, "material BSDFs" },
        { metal_nk, (size_t)gj_metal_count * GJ_METAL_SAMPLES * 2 * sizeof(float), &g->metal_nk, "metal tables" },
        { texs, (ntex ? ntex : 1) * sizeof(gj_gpu_texture), &g->textures, "texture table" },
        { texels, (ntexels ? ntexels : 1) * 4, &g->texels, "texels" },
        { up, n_up * sizeof(float), &g->uplift, "uplift table" },
        { nl ? (const void *)lights : dummy, nl ? nl * sizeof(gj_gpu_light) : sizeof(dummy), &g->lights, "lights" },
        { light_cdf, (nl + 1) * sizeof(float), &g->light_cdf, "light CDF" },
        { env_tex ? (const void *)env_tex : dummy, env_tex_bytes, &g->env_tex, "environment map" },
        { env_cdf ? (const void *)env_cdf : dummy, env_cdf_bytes, &g->env_cdf, "environment CDF" },
        { d65, n_d65 * sizeof(float), &g->d65, "D65 table" },
        { wl, n_wl * sizeof(float), &g->wl_table, "wavelength table" },
    };
    size_t nb = sizeof(bufs) / sizeof(bufs[0]), total = 0, largest = 0;
    for (size_t k = 0; k < nb; k++) {
        total += bufs[k].bytes;
        if (bufs[k].bytes > largest) largest = bufs[k].bytes;
    }
    rc = gj_device_memory_check(cl, scene->path, total, largest, err, errlen);
    if (rc) goto fail;
    for (size_t k = 0; k < nb; k++) {
        cl_int st;
        *bufs[k].out = clCreateBuffer(cl->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bufs[k].bytes,
                                      (void *)bufs[k].data, &st);
        if (st != CL_SUCCESS) {
            rc = (st == CL_MEM_OBJECT_ALLOCATION_FAILURE || st == CL_OUT_OF_RESOURCES || st == CL_OUT_OF_HOST_MEMORY)
                     ? GJ_EXIT_DEVICE_MEMORY : GJ_EXIT_OPENCL;
            snprintf(err, errlen, "%s: cannot create the %s buffer (%.1f MiB): %s", scene->path, bufs[k].name,
                     bufs[k].bytes / 1048576.0, gj_cl_error_name(st));
            goto fail;
        }
    }
    g->device_bytes = total;
    rc = 0;
    goto done;
oom:
    snprintf(err, errlen, "%s: out of host memory while preparing %zu triangles", scene->path, nt);
    rc = GJ_EXIT_INPUT;
fail:
    gj_scene_gpu_release(g);
done:
    free(verts); free(trav); free(packed); free(nrm); free(uvs); free(tmat); free(tlight); free(mats);
    free(optics); free(media); free(bsdfs); free(metal_nk);
    free(texs); free(texels); free(lights); free(light_cdf); free(env_tex); free(env_cdf);
    gj_bvh_free(&bvh);
    return rc;
}

void gj_scene_gpu_release(gj_scene_gpu *g)
{
    cl_mem *m[] = { &g->nodes, &g->tris, &g->tri_normals, &g->tri_uvs, &g->tri_mat, &g->tri_light,
                    &g->mats, &g->textures, &g->texels, &g->uplift, &g->lights, &g->light_cdf,
                    &g->env_tex, &g->env_cdf, &g->d65, &g->wl_table, &g->optics, &g->media, &g->bsdfs, &g->metal_nk };
    for (size_t k = 0; k < sizeof(m) / sizeof(m[0]); k++)
        if (*m[k]) { clReleaseMemObject(*m[k]); *m[k] = NULL; }
}
