/* Test kernels for kernels/geometry/bvh_traverse.h, triangle4.h and triangle.h:
 * BVH closest and any hit, brute force over all triangles with the same
 * watertight test, the scalar traversal that the SIMD leaves replaced, and the
 * SIMD leaf test against the scalar one lane by lane.
 * bvh = traversal buffer (gj_bvh_pack_traversal), nodes = host-layout nodes
 * (gj_bvh.nodes), tris = leaf-ordered triangles (gj_bvh_pack_triangles).
 * Rays: org_tmin[i] = (org, tmin), dir_tmax[i] = (dir, tmax).
 * Hits: (t, u, v, as_float(prim)), prim = -1 on a miss. extent: the host's
 * gj_bvh_root_extent, as a render's frame passes it; the references compute it
 * from the nodes (gj_bvh_scene_extent), and scene_extent checks the two agree. */
#include "geometry/bvh_traverse.h"
#include "geometry/triangle4_lane.h"

__kernel void scene_extent(__global const gj_bvh_node *nodes, __global float *out)
{
    if (get_global_id(0) == 0) out[0] = gj_bvh_scene_extent(nodes);
}

__kernel void bvh_closest(__global const gj_bvh_node *bvh, float extent, __global const float4 *org_tmin,
                          __global const float4 *dir_tmax, __global float4 *hits)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    gj_hit h;
    gj_bvh_closest(bvh, extent, o.xyz, d.xyz, o.w, d.w, &h);
    hits[i] = (float4)(h.t, h.u, h.v, as_float(h.prim));
}

__kernel void bvh_any(__global const gj_bvh_node *bvh, float extent, __global const float4 *org_tmin,
                      __global const float4 *dir_tmax, __global int *occluded)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    occluded[i] = gj_bvh_any(bvh, extent, o.xyz, d.xyz, o.w, d.w);
}

/* gj_ray_shear_make as it was written before its branch-free form (the
 * reference that form must match bit for bit). */
static gj_ray_shear ref_shear_make(float3 org, float3 dir, float eps)
{
    float3 ad = fabs(dir);
    int kz = (ad.x >= ad.y) ? ((ad.x >= ad.z) ? 0 : 2) : ((ad.y >= ad.z) ? 1 : 2);
    float dz = kz == 0 ? dir.x : (kz == 1 ? dir.y : dir.z);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (dz < 0.0f) { int t = kx; kx = ky; ky = t; }
    float dx = kx == 0 ? dir.x : (kx == 1 ? dir.y : dir.z);
    float dy = ky == 0 ? dir.x : (ky == 1 ? dir.y : dir.z);
    float sz = 1.0f / dz;
    float sx = dx * sz, sy = dy * sz;
    float3 ex = (float3)(1.0f, 0.0f, 0.0f), ey = (float3)(0.0f, 1.0f, 0.0f);
    float3 ez = (float3)(-sx, -sy, sz);
    gj_ray_shear r;
    r.org = org;
    r.dir = dir;
    r.eps = eps;
    r.c0 = kx == 0 ? ex : (ky == 0 ? ey : ez);
    r.c1 = kx == 1 ? ex : (ky == 1 ? ey : ez);
    r.c2 = kx == 2 ? ex : (ky == 2 ? ey : ez);
    return r;
}

/* Closest hit by testing every triangle (the lowest index wins exact ties;
 * the reference ray setup), and the number of triangles hit within (tmin, tmax). Only the root node is
 * read, for the tolerance of the ghost-hit check. */
__kernel void brute_closest(__global const gj_bvh_node *nodes, __global const float4 *tris, int num_tris,
                            __global const float4 *org_tmin, __global const float4 *dir_tmax,
                            __global float4 *hits, __global int *num_hits)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    gj_ray_shear sh = ref_shear_make(o.xyz, d.xyz, gj_bvh_ray_eps(gj_bvh_scene_extent(nodes), o.xyz));
    float best = d.w, bu = 0.0f, bv = 0.0f;
    int prim = -1, n = 0;
    for (int k = 0; k < num_tris; k++) {
        float t, u, v;
        if (gj_triangle_intersect(&sh, tris[3 * k].xyz, tris[3 * k + 1].xyz, tris[3 * k + 2].xyz,
                                  o.w, d.w, &t, &u, &v)) {
            n++;
            if (t < best) { best = t; bu = u; bv = v; prim = k; }
        }
    }
    hits[i] = (float4)(best, bu, bv, as_float(prim));
    num_hits[i] = n;
}

/* The traversal as it was before the SIMD leaves (host-layout nodes: a leaf is
 * a range of triangles, tested one by one with the scalar test against the
 * shrinking closest hit; fmin/fmax slab tests, selects in the ray setup), kept
 * as the reference that gj_bvh_closest /
 * gj_bvh_any must reproduce bit for bit. */
static int scalar_trace(__global const gj_bvh_node *nodes, __global const float4 *tris, float3 org, float3 dir,
                        float tmin, float tmax, int any_hit, gj_hit *hit)
{
    __global const float4 *nf = (__global const float4 *)nodes;
    hit->t = tmax;
    hit->u = 0.0f;
    hit->v = 0.0f;
    hit->prim = -1;
    float3 inv = 1.0f / dir;
    float eps = gj_bvh_ray_eps(gj_bvh_scene_extent(nodes), org);
    gj_ray_shear sh = ref_shear_make(org, dir, eps);
    int nx = inv.x < 0.0f ? 3 : 0, ny = inv.y < 0.0f ? 4 : 1, nz = inv.z < 0.0f ? 5 : 2;
    int fx = nx == 0 ? 3 : 0, fy = ny == 1 ? 4 : 1, fz = nz == 2 ? 5 : 2;
    float e2 = 2.0f * eps;
    float onx = org.x + (nx == 0 ? e2 : -e2), ofx = org.x + (nx == 0 ? -e2 : e2);
    float ony = org.y + (ny == 1 ? e2 : -e2), ofy = org.y + (ny == 1 ? -e2 : e2);
    float onz = org.z + (nz == 2 ? e2 : -e2), ofz = org.z + (nz == 2 ? -e2 : e2);
    int2 stack[GJ_BVH_STACK_SIZE];
    float stack_t[GJ_BVH_STACK_SIZE];
    int sp = 0;
    float closest = tmax;
    int node = 0;
    for (;;) {
        __global const float4 *n = nf + 8 * node;
        float4 tn = fmax(fmax((n[nx] - onx) * inv.x, (n[ny] - ony) * inv.y), fmax((n[nz] - onz) * inv.z, (float4)(tmin)));
        float4 tf = fmin(fmin((n[fx] - ofx) * inv.x, (n[fy] - ofy) * inv.y), fmin((n[fz] - ofz) * inv.z, (float4)(closest)));
        int4 hit4 = tn <= tf * GJ_SLAB_TFAR_SCALE;
        int4 off4 = as_int4(n[6]), cnt4 = as_int4(n[7]);
        int base = sp;
        if (any_hit) tn = select(tn, (float4)(-INFINITY), cnt4 > 0);
        if (hit4.s0) { stack[sp] = (int2)(off4.s0, cnt4.s0); stack_t[sp] = tn.s0; sp++; }
        if (hit4.s1) { stack[sp] = (int2)(off4.s1, cnt4.s1); stack_t[sp] = tn.s1; sp++; }
        if (hit4.s2) { stack[sp] = (int2)(off4.s2, cnt4.s2); stack_t[sp] = tn.s2; sp++; }
        if (hit4.s3) { stack[sp] = (int2)(off4.s3, cnt4.s3); stack_t[sp] = tn.s3; sp++; }
        for (int i = base + 1; i < sp; i++) {
            int2 e = stack[i];
            float t = stack_t[i];
            int j = i - 1;
            while (j >= base && stack_t[j] < t) { stack[j + 1] = stack[j]; stack_t[j + 1] = stack_t[j]; j--; }
            stack[j + 1] = e;
            stack_t[j + 1] = t;
        }
        for (;;) {
            if (sp == 0) return hit->prim >= 0;
            sp--;
            if (stack_t[sp] > closest * GJ_SLAB_TFAR_SCALE) continue;
            int2 e = stack[sp];
            if (e.y == 0) { node = e.x; break; }
            for (int i = e.x; i < e.x + e.y; i++) {
                float t, b1, b2;
                if (gj_triangle_intersect(&sh, tris[3 * i].xyz, tris[3 * i + 1].xyz, tris[3 * i + 2].xyz,
                                          tmin, closest, &t, &b1, &b2)) {
                    closest = t;
                    hit->t = t;
                    hit->u = b1;
                    hit->v = b2;
                    hit->prim = i;
                    if (any_hit) return 1;
                }
            }
        }
    }
}

__kernel void scalar_closest(__global const gj_bvh_node *nodes, __global const float4 *tris,
                             __global const float4 *org_tmin, __global const float4 *dir_tmax,
                             __global float4 *hits, __global int *occluded)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    gj_hit h;
    scalar_trace(nodes, tris, o.xyz, d.xyz, o.w, d.w, 0, &h);
    hits[i] = (float4)(h.t, h.u, h.v, as_float(h.prim));
    occluded[i] = scalar_trace(nodes, tris, o.xyz, d.xyz, o.w, d.w, 1, &h);
}

/* Lane `lane` of group g against gj_triangle_intersect on the same vertices
 * (the group's own floats) and (tmin, tmax): hit/miss must agree and, on a
 * hit, t, b1, b2 bit for bit; a padding lane must miss in both (its zero
 * vertices alone already do). The same for the scalar lane test of the GPU
 * traversal (triangle4_lane.h). Returns 1 on a mismatch; *t_hit = the scalar
 * t on a scalar hit of a real lane, else +inf. */
static int lane_differs(const gj_ray_shear *sh, __global const float4 *g, int lane, int4 m, const gj_tri4_hits *h,
                        float tmin, float tmax, float *t_hit)
{
    float4 c[9];
    for (int j = 0; j < 9; j++) c[j] = g[j];
    const float *f = (const float *)c;
    float3 v0 = (float3)(f[0 + lane], f[4 + lane], f[8 + lane]);
    float3 v1 = (float3)(f[12 + lane], f[16 + lane], f[20 + lane]);
    float3 v2 = (float3)(f[24 + lane], f[28 + lane], f[32 + lane]);
    int prim = ((__global const int *)(g + 9))[lane];
    float t = 0.0f, b1 = 0.0f, b2 = 0.0f;
    int s = gj_triangle_intersect(sh, v0, v1, v2, tmin, tmax, &t, &b1, &b2);
    int4 mm = m;
    int v = ((const int *)&mm)[lane] != 0;
    float lt = 0.0f, lb1 = 0.0f, lb2 = 0.0f;
    int l = gj_triangle4_lane_intersect(sh, (__global const float *)g, lane, tmin, tmax, &lt, &lb1, &lb2);
    *t_hit = s && prim >= 0 ? t : INFINITY;
    if (prim < 0) return s || v || l;
    if (s != v || s != l) return 1;
    if (!s) return 0;
    if (as_uint(t) != as_uint(lt) || as_uint(b1) != as_uint(lb1) || as_uint(b2) != as_uint(lb2)) return 1;
    float4 ht = h->t, hb1 = h->b1, hb2 = h->b2;
    return as_uint(t) != as_uint(((const float *)&ht)[lane]) || as_uint(b1) != as_uint(((const float *)&hb1)[lane]) ||
           as_uint(b2) != as_uint(((const float *)&hb2)[lane]);
}

/* Every group of the traversal buffer (num_groups from float4 first_group on)
 * against ray i, with its (tmin, tmax) and again with tmax = the nearest
 * scalar hit's t, which puts that triangle on the boundary of the t test.
 * out[i] = (scalar hits of real lanes over both passes, mismatching lanes,
 * padding lanes). */
__kernel void tri4_lanes(__global const gj_bvh_node *bvh, int first_group, int num_groups,
                         __global const float4 *org_tmin, __global const float4 *dir_tmax, __global int4 *out)
{
    size_t i = get_global_id(0);
    float4 o = org_tmin[i], d = dir_tmax[i];
    gj_ray_shear sh = gj_ray_shear_make(o.xyz, d.xyz, gj_bvh_ray_eps(gj_bvh_scene_extent(bvh), o.xyz));
    __global const float4 *nf = (__global const float4 *)bvh;
    int hits = 0, bad = 0, padding = 0;
    float tmax = d.w, nearest = d.w;
    for (int pass = 0; pass < 2; pass++) {
        for (int k = 0; k < num_groups; k++) {
            __global const float4 *g = nf + first_group + GJ_BVH_TRI4_FLOAT4S * k;
            gj_tri4_hits h;
            int4 m = gj_triangle4_intersect(&sh, g, o.w, tmax, &h);
            for (int lane = 0; lane < 4; lane++) {
                float t;
                bad += lane_differs(&sh, g, lane, m, &h, o.w, tmax, &t);
                hits += t < INFINITY;
                nearest = fmin(nearest, t);
                if (pass == 0) padding += ((__global const int *)(g + 9))[lane] < 0;
            }
        }
        tmax = nearest;
    }
    out[i] = (int4)(hits, bad, padding, 0);
}
