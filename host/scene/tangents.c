/* Generated vertex tangents, MikkTSpace-like (Mikkelsen 2008, "Simulation of wrinkled
 * surfaces revisited"; the algorithm of mikktspace.c that glTF names for missing tangents):
 *   1. per triangle, T = dP/du and B = -dP/dv from the UV derivatives (gj_triangle_tangent);
 *   2. per corner, T and B projected onto the plane of the vertex normal, normalized, and
 *      weighted by the corner's angle, summed into the vertex;
 *   3. per vertex, t = the sum orthogonalised to n (Gram-Schmidt), w = sign(cross(n, t) . B).
 * What mikktspace.c does beyond this: it welds vertices with equal position, normal and UV
 * before accumulating (here the loader's vertices are taken as they are: glTF primitives
 * share vertices by index already) and splits a vertex whose triangles disagree in handedness
 * (a mirrored UV seam sharing vertices) into two; here such a vertex gets the sum's
 * handedness. On smooth meshes without mirror seams the directions agree with mikktspace to
 * the accuracy of its own weighting (tests/test_host_scene.c compares against the tangents
 * stored in AnisotropyStrengthTest). The UV set is the normal texture's (else the anisotropy
 * texture's, else TEXCOORD_0). */
#include "scene/tangents.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int tex_in_range(const gj_scene *scene, const gj_texref *t)
{
    return t->texture >= 0 && (size_t)t->texture < scene->num_textures;
}

int gj_material_needs_tangents(const gj_scene *scene, const gj_material *m)
{
    return tex_in_range(scene, &m->normal_tex) || m->anisotropy_strength > 0.0f ||
           (m->clearcoat > 0.0f && tex_in_range(scene, &m->clearcoat_normal_tex));
}

int gj_triangle_tangent(const float p0[3], const float p1[3], const float p2[3], const float uv0[2],
                        const float uv1[2], const float uv2[2], double t[3], double b[3])
{
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = (double)p1[k] - p0[k];
        e2[k] = (double)p2[k] - p0[k];
    }
    double du1 = (double)uv1[0] - uv0[0], dv1 = (double)uv1[1] - uv0[1];
    double du2 = (double)uv2[0] - uv0[0], dv2 = (double)uv2[1] - uv0[1];
    double det = du1 * dv2 - du2 * dv1;
    if (!(fabs(det) > 1e-20) || !isfinite(det)) return 0;
    /* [e1 e2] = [T Bv] [du1 du2; dv1 dv2] with T = dP/du, Bv = dP/dv. */
    for (int k = 0; k < 3; k++) {
        t[k] = (e1[k] * dv2 - e2[k] * dv1) / det;
        b[k] = -(e2[k] * du1 - e1[k] * du2) / det;
    }
    return 1;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* v minus its component along the unit n, normalized; 0 when it vanishes. */
static int project_unit(const double n[3], double v[3])
{
    double d = dot3(v, n);
    for (int k = 0; k < 3; k++) v[k] -= d * n[k];
    double l = sqrt(dot3(v, v));
    if (!(l > 1e-30) || !isfinite(l)) return 0;
    for (int k = 0; k < 3; k++) v[k] /= l;
    return 1;
}

/* The angle at corner a of the triangle (a, b, c). */
static double corner_angle(const float *a, const float *b, const float *c)
{
    double u[3], v[3];
    for (int k = 0; k < 3; k++) {
        u[k] = (double)b[k] - a[k];
        v[k] = (double)c[k] - a[k];
    }
    double lu = sqrt(dot3(u, u)), lv = sqrt(dot3(v, v));
    if (!(lu > 0.0) || !(lv > 0.0)) return 0.0;
    double c_ = dot3(u, v) / (lu * lv);
    return acos(c_ < -1.0 ? -1.0 : (c_ > 1.0 ? 1.0 : c_));
}

static const float *uv_set(const gj_scene *scene, const gj_material *m)
{
    int set = tex_in_range(scene, &m->normal_tex) ? m->normal_tex.texcoord
              : tex_in_range(scene, &m->anisotropy_tex) ? m->anisotropy_tex.texcoord : 0;
    return set == 1 ? scene->texcoords1 : scene->texcoords0;
}

int gj_scene_tangents(gj_scene *scene, char *err, size_t errlen)
{
    size_t nv = scene->num_vertices;
    int any = 0;
    for (size_t m = 0; m < scene->num_materials; m++) any |= gj_material_needs_tangents(scene, &scene->materials[m]);
    if (!any || nv == 0) {
        free(scene->tangents);
        scene->tangents = NULL;
        return 0;
    }
    if (!scene->tangents) {
        scene->tangents = calloc(nv * 4, sizeof(float));
        if (!scene->tangents) goto oom;
    }
    /* acc: T sum (3), B sum (3) per vertex; need: the vertex is generated. */
    double *acc = calloc(nv * 6, sizeof(double));
    char *need = calloc(nv, 1);
    if (!acc || !need) {
        free(acc);
        free(need);
        goto oom;
    }
    for (size_t t = 0; t < scene->num_triangles; t++) {
        const gj_material *mat = &scene->materials[scene->tri_material[t]];
        if (!gj_material_needs_tangents(scene, mat)) continue;
        const uint32_t *ix = scene->indices + 3 * t;
        int missing = 0;
        for (int k = 0; k < 3; k++) missing |= scene->tangents[4 * (size_t)ix[k] + 3] == 0.0f;
        if (!missing) continue;
        const float *uv = uv_set(scene, mat);
        const float *p[3];
        for (int k = 0; k < 3; k++) p[k] = scene->positions + 3 * (size_t)ix[k];
        double tt[3], bb[3];
        int ok = gj_triangle_tangent(p[0], p[1], p[2], uv + 2 * (size_t)ix[0], uv + 2 * (size_t)ix[1],
                                     uv + 2 * (size_t)ix[2], tt, bb);
        for (int k = 0; k < 3; k++) {
            size_t v = ix[k];
            if (scene->tangents[4 * v + 3] != 0.0f) continue;
            need[v] = 1;
            if (!ok) continue;
            double n[3] = {scene->normals[3 * v], scene->normals[3 * v + 1], scene->normals[3 * v + 2]};
            double tc[3] = {tt[0], tt[1], tt[2]}, bc[3] = {bb[0], bb[1], bb[2]};
            double w = corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            if (project_unit(n, tc))
                for (int c = 0; c < 3; c++) acc[6 * v + c] += w * tc[c];
            if (project_unit(n, bc))
                for (int c = 0; c < 3; c++) acc[6 * v + 3 + c] += w * bc[c];
        }
    }
    for (size_t v = 0; v < nv; v++) {
        if (!need[v]) continue;
        double n[3] = {scene->normals[3 * v], scene->normals[3 * v + 1], scene->normals[3 * v + 2]};
        double t[3] = {acc[6 * v], acc[6 * v + 1], acc[6 * v + 2]};
        const double *b = acc + 6 * v + 3;
        if (!project_unit(n, t)) {
            /* No usable UV derivative: any direction orthogonal to n (Frisvad / Duff et al. 2017). */
            double s = n[2] >= 0.0 ? 1.0 : -1.0, a = -1.0 / (s + n[2]);
            t[0] = 1.0 + s * n[0] * n[0] * a;
            t[1] = s * n[0] * n[1] * a;
            t[2] = -s * n[0];
        }
        double c[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0]};
        for (int k = 0; k < 3; k++) scene->tangents[4 * v + k] = (float)t[k];
        scene->tangents[4 * v + 3] = dot3(c, b) < 0.0 ? -1.0f : 1.0f;
    }
    free(acc);
    free(need);
    return 0;
oom:
    snprintf(err, errlen, "%s: out of memory generating vertex tangents", scene->path);
    return -1;
}
