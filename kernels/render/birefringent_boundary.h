/* The boundary of a uniaxial crystal with double refraction (GJPT_materials_medium
 * "double_refraction": true; built with -DGJ_DOUBLE_REFRACTION where a scene has one), between
 * the crystal and an isotropic medium of index n1, or between two crystals in contact
 * (kernels/optics/uniaxial.h for the optics).
 *
 * A path inside the crystal is in one of its two modes (path flags GJ_PATH_MODE, GJ_PATH_MODE_E):
 * the light of that path travelled the crystal as the o- or the e-wave, along the mode's ray
 * (Poynting) direction, which the camera path follows backward. One mode needs no phase (a
 * path's global phase never matters) and no GJM: T's right factor is the mode's field.
 *
 * Each event is the light's own process, computed in the light's direction, with its Jones
 * matrix from the field arriving to the field leaving toward the camera, the flux-normalized
 * amplitudes (|a|^2 F_out / F_in) and the radiance ratio N_out / N_in as an amplitude factor
 * sqrt(N_out / N_in) (N: n^2 outside, the mode's invariant gj_uniaxial_radiance_n2 inside);
 * the event is chosen with probability proportional to ||T J||^2, as the smooth dielectric
 * does (medium_boundary.h).
 *  - The camera path outside (the light leaves the surface toward the camera on the outside):
 *    the light came along -r and was reflected (the crystal's reflection mixes s and p), or
 *    came out of the crystal in mode o or e (gj_uniaxial_leave; the path goes on backward along
 *    that mode's ray inside).
 *  - The camera path inside in mode m (the light leaves the surface into the crystal in mode m):
 *    the light came from outside and was refracted into m (gj_uniaxial_refract from the
 *    outside direction whose tangential wave vector is m's), or came in mode o or e from inside
 *    and was reflected into m (gj_uniaxial_leave's reflected modes; total internal reflection
 *    included).
 *  - Two crystals in contact (gj_crystal_between; optics/uniaxial.h gj_uniaxial_pair_solve): the
 *    camera path in mode m of one, the light came from the other in mode o or e and was
 *    transmitted into m, or came in mode o or e of the same crystal and was reflected into m. */
#ifndef GJ_RENDER_BIREFRINGENT_BOUNDARY_H
#define GJ_RENDER_BIREFRINGENT_BOUNDARY_H

#include "compat.h"
#include "math/cmat3.h"
#include "optics/media.h"
#include "optics/uniaxial.h"
#include "render/crystal_modes.h"   /* gj_crystal: uniaxial, or biaxial with -DGJ_BIAXIAL_REFRACTION */

/* One event's weight for the choice: ||T J||^2 (||J||^2 without T). */
GJ_INLINE float gj_crystal_event_weight(int has_T, const cmat3 *T, cmat3 J)
{
    return has_T ? cm3_frobenius2(cm3_mul(*T, J)) : cm3_frobenius2(J);
}

/* Chooses among three events of weights a0..a2 with u; returns the index (-1: none possible) and
 * *weight = sum / a_chosen. */
GJ_INLINE int gj_crystal_choose(float a0, float a1, float a2, float u, float *weight)
{
    float sum = a0 + a1 + a2;
    if (!(sum > 0.0f)) return -1;
    float t = u * sum;
    int k = t < a0 ? 0 : (t < a0 + a1 || !(a2 > 0.0f) ? 1 : 2);
    if (k == 1 && !(a1 > 0.0f)) k = a0 > 0.0f ? 0 : 2;
    float a = k == 0 ? a0 : (k == 1 ? a1 : a2);
    *weight = sum / a;
    return k;
}

/* One candidate event of rank one (a reflection inside, the events of two crystals in contact):
 * its Jones matrix in factors, J = c u v^T (v: the light's field arriving, u: the field leaving
 * toward the camera), 8 floats, not J's 18: the choice among the events keeps every candidate
 * live (GPU registers); the camera path's next direction, the wave vector of the light's mode
 * inside, the event's choice weight. gj_crystal_event_J builds J. */
typedef struct gj_crystal_event {
    float3 u, v;
    cplx c;
    float3 dir, k;
    float a;
} gj_crystal_event;

GJ_INLINE cmat3 gj_crystal_event_J(gj_crystal_event ev) { return cm3_cscale(cm3_outer_real(ev.u, ev.v), ev.c); }

/* The event of the light in the mode of wave vector k and field v leaving toward the camera in
 * the field u, amplitude a times f (the flux and radiance factor, sqrt(F_out / F_in N_out /
 * N_in); 0: not possible, weight 0). */
GJ_INLINE gj_crystal_event gj_crystal_event_of(float3 u, float3 v, float3 k, cplx a, float f, int has_T, const cmat3 *T)
{
    gj_crystal_event ev;
    ev.u = u;
    ev.v = v;
    ev.c = cx_scale(a, f);
    ev.dir = -gj_uniaxial_ray(k, v);
    ev.k = k;
    ev.a = f > 0.0f ? gj_crystal_event_weight(has_T, T, gj_crystal_event_J(ev)) : 0.0f;
    return ev;
}

/* The light leaving the crystal toward the camera: J = c_s s v^T + c_p p v^T (v: the mode's
 * field, s and p outside), in factors as gj_crystal_event. */
typedef struct gj_crystal_exit_ev {
    float3 s, p, v;
    cplx cs, cp;
    float3 dir, k;
    float a;
} gj_crystal_exit_ev;

GJ_INLINE cmat3 gj_crystal_exit_J(gj_crystal_exit_ev ev)
{
    return cm3_add(cm3_cscale(cm3_outer_real(ev.s, ev.v), ev.cs), cm3_cscale(cm3_outer_real(ev.p, ev.v), ev.cp));
}

/* The light leaving the crystal in mode m toward the camera (tangential wave vector kt outside,
 * n: the normal on the outside): J from the mode's field to the transmitted s, p field. */
GJ_INLINE gj_crystal_exit_ev gj_crystal_exit_event(float3 kt, int m, float3 n, float n1, gj_crystal x, int has_T,
                                                   const cmat3 *T)
{
    gj_crystal_exit_ev ev;
    gj_uniaxial_exit e = gj_crystal_leave(kt, m, n, x, n1);
    float f = e.valid && !e.tir && e.flux_i > 0.0f
                  ? sqrt(e.flux_t / e.flux_i * n1 * n1 / gj_crystal_n2(x, e.k_i, m))
                  : 0.0f;
    ev.s = e.s;
    ev.p = e.p_t;
    ev.v = e.e_i;
    ev.cs = cx_scale(e.t_s, f);
    ev.cp = cx_scale(e.t_p, f);
    ev.dir = -gj_uniaxial_ray(e.k_i, e.e_i);
    ev.k = e.k_i;
    ev.a = f > 0.0f ? gj_crystal_event_weight(has_T, T, gj_crystal_exit_J(ev)) : 0.0f;
    return ev;
}

/* The light in mode mi from inside reflected into the path's mode m (tangential kt, nout: the
 * normal on the outside, n1 outside; Nm: mode m's radiance invariant). */
GJ_INLINE gj_crystal_event gj_crystal_reflect_event(float3 kt, int mi, int m, float Nm, float3 nout, float n1,
                                                    gj_crystal x, int has_T, const cmat3 *T)
{
    gj_uniaxial_exit e = gj_crystal_leave(kt, mi, nout, x, n1);   /* !valid: no mode mi here */
    cplx rm = m ? e.r_e : e.r_o;
    float3 em = m ? e.e_re : e.e_ro;
    float fr = m ? e.flux_re : e.flux_ro;
    float Ni = gj_crystal_n2(x, e.k_i, mi);
    float f = e.valid && e.flux_i > 0.0f ? sqrt(fr / e.flux_i * Nm / Ni) : 0.0f;
    return gj_crystal_event_of(em, e.e_i, e.k_i, rm, f, has_T, T);
}

/* The camera path outside (isotropic n1, its ray `dir`, n: the surface normal on its side) at the
 * crystal. Returns 1 when it crosses into the crystal (*mode: 0 o, 1 e), 0 for a reflection, -1
 * when no event is possible, -2 where the optics do not apply (a singular boundary system: the
 * caller falls back to the mean-index boundary). From a denser medium past a mode's critical
 * angle that mode is evanescent (no flux: its exit event has weight 0) and the reflection's
 * amplitudes complex; past both, total internal reflection outside. */
GJ_INLINE int gj_crystal_from_outside(float3 dir, float3 n, float n1, gj_crystal x, float u, int has_T, const cmat3 *T,
                                      float3 *wi, cmat3 *J, float *weight, int *mode, int *alt)
{
    float3 r = dir - 2.0f * dot(dir, n) * n;
    /* reflection: the light along -r, reflected into -dir */
    gj_uniaxial_waves w = gj_crystal_refract(n1, -r, n, x);
    if (!w.valid) return -2;
    cmat3 Jr = cm3_add(cm3_add(cm3_cscale(cm3_outer_real(w.s, w.s), w.r_ss), cm3_cscale(cm3_outer_real(w.p_r, w.s), w.r_sp)),
                       cm3_add(cm3_cscale(cm3_outer_real(w.s, w.p_i), w.r_ps), cm3_cscale(cm3_outer_real(w.p_r, w.p_i), w.r_pp)));
    float ar = gj_crystal_event_weight(has_T, T, Jr);
    /* the light leaving the crystal in mode o or e toward the camera (along -dir) */
    float3 kt = -n1 * (dir - dot(dir, n) * n);
    gj_crystal_exit_ev eo = gj_crystal_exit_event(kt, 0, n, n1, x, has_T, T);
    gj_crystal_exit_ev ee = gj_crystal_exit_event(kt, 1, n, n1, x, has_T, T);
    int k = gj_crystal_choose(ar, eo.a, ee.a, u, weight);
    if (k < 0) return -1;
    if (k == 0) {
        *wi = r;
        *J = Jr;
        return 0;
    }
    *mode = k - 1;
    *wi = k == 1 ? eo.dir : ee.dir;
    *J = gj_crystal_exit_J(k == 1 ? eo : ee);
    *alt = gj_crystal_ray_alt(x, *mode, -*wi, k == 1 ? eo.k : ee.k);
    return 1;
}

/* The camera path inside the crystal in mode `mode` (its ray `dir`, n: the surface normal on its
 * side, into the crystal; n1 the index outside). Returns 1 when it crosses out (the light came
 * in from outside), 0 for an internal reflection (*mode: the mode the light arrived in), -1 when
 * no event is possible, -2 where the optics do not apply. */
GJ_INLINE int gj_crystal_from_inside(float3 dir, float3 n, float n1, gj_crystal x, float u, int has_T, const cmat3 *T,
                                     float3 *wi, cmat3 *J, float *weight, int *mode, int *alt)
{
    int m = *mode;
    float3 km = gj_crystal_k_of_ray_alt(x, m, -dir, *alt);   /* the light leaves the surface along -dir */
    float Nm = gj_crystal_n2(x, km, m);
    float3 kt = km - dot(km, n) * n;
    float kt2 = dot(kt, kt);
    float3 nout = -n;
    /* the light from outside refracted into mode m (none past the critical angle): its J =
     * c_s em s^T + c_p em p^T in factors (as gj_crystal_event), built for the chosen event */
    float3 dt = dir, em = (float3)(0.0f), ts = em, tp = em;
    cplx cs = cx(0.0f, 0.0f), cp = cs;
    float at = 0.0f;
    int refr = kt2 < n1 * n1;
    if (refr) {
        float3 dl = (kt + sqrt(n1 * n1 - kt2) * n) / n1;
        gj_uniaxial_waves w = gj_crystal_refract(n1, dl, nout, x);
        if (!w.valid) return -2;
        cplx tsm = m ? w.t_se : w.t_so, tpm = m ? w.t_pe : w.t_po;
        em = m ? w.e_e : w.e_o;
        float fm = m ? w.flux_e : w.flux_o;
        float f = sqrt(fm / w.flux_i * Nm / (n1 * n1));
        ts = w.s;
        tp = w.p_i;
        cs = cx_scale(tsm, f);
        cp = cx_scale(tpm, f);
        dt = -dl;
        at = gj_crystal_event_weight(has_T, T, cm3_add(cm3_cscale(cm3_outer_real(em, ts), cs), cm3_cscale(cm3_outer_real(em, tp), cp)));
    }
    /* the light in mode o or e from inside, reflected into m */
    gj_crystal_event ro = gj_crystal_reflect_event(kt, 0, m, Nm, nout, n1, x, has_T, T);
    gj_crystal_event re = gj_crystal_reflect_event(kt, 1, m, Nm, nout, n1, x, has_T, T);
    int k = gj_crystal_choose(at, ro.a, re.a, u, weight);
    if (k < 0) return -1;
    if (k == 0) {
        *wi = dt;
        *J = refr ? cm3_add(cm3_cscale(cm3_outer_real(em, ts), cs), cm3_cscale(cm3_outer_real(em, tp), cp)) : cm3_zero();
        return 1;
    }
    *mode = k - 1;
    *wi = k == 1 ? ro.dir : re.dir;
    *J = gj_crystal_event_J(k == 1 ? ro : re);
    *alt = gj_crystal_ray_alt(x, *mode, -*wi, k == 1 ? ro.k : re.k);
    return 0;
}

/* The camera path in mode *mode of crystal xa (its ray `dir`, n: the normal on its side, into xa)
 * at a boundary with crystal xb (two crystals in contact: a Wollaston or Rochon prism, a crystal
 * cemented to another): the light came from xb in its mode o or e and was transmitted into the
 * path's mode, or came in mode o or e of xa and was reflected into it (gj_crystal_pair: the four
 * waves of the boundary, evanescent ones carry nothing). ma, mb: the media of xa and xb (each
 * crystal made from its description where it is used, gj_crystal_at at lambda: the comment in
 * the body). Returns 1 when it crosses into xb (*mode:
 * the light's mode there), 0 for a reflection (*mode in xa), -1 when no event is possible. */
GJ_INLINE int gj_crystal_between(float3 dir, float3 n, __global const gj_medium_desc *ma, __global const gj_medium_desc *mb,
                                 float lambda, float u, int has_T, const cmat3 *T, float3 *wi, cmat3 *J, float *weight,
                                 int *mode, int *alt)
{
    int m = *mode;
    gj_crystal xa = gj_crystal_at(ma, lambda);
    float3 km = gj_crystal_k_of_ray_alt(xa, m, -dir, *alt);   /* the light leaves the surface along -dir */
    float Nm = gj_crystal_n2(xa, km, m);
    float3 kt = km - dot(km, n) * n;
    /* the four events (0, 1: from xb's o, e transmitted; 2, 3: xa's o, e reflected) in one loop,
     * one boundary solve live at a time: chosen with probability a_k / sum by one uniform,
     * rescaled after each event (weighted reservoir sampling); the chosen event's J in factors,
     * its direction made from them after the loop (-ray(k, v): not kept through it). GPU stack
     * (the loop's live values; ptxas spills under the 128-register cap): the crystals made from
     * their descriptions in each event (gj_crystal_at of ma or mb by the event: loads the
     * compiler cannot hoist), not kept through the loop (two gj_biaxial, 40 floats); each
     * event's whole system solved (gj_crystal_pair, every unknown), measured better than the
     * staged solve (only the unknown of mode m, 2 of 5 determinants) once the crystals are not
     * live. Measured (sm_90 under ptxas --maxrregcount 128: stack bytes; gfx90a: scratch bytes)
     * in a kernel of this function alone, sm_90 424 -> 280 (the crystals from their media) -> 248
     * (and the whole solve) -> 240 (and the direction after the loop); in gj_shade:biaxial_pair
     * (make occupancy's row) 600 / 1312 -> 456 / 1088 (the crystals from their media) -> 432 /
     * 1072 (and the whole solve) -> 440 / 1072 (and the direction after the loop, with
     * shade/crystal_boundary.h's single crystal made in its branch: not measured apart).
     * Tried before, worse: the event's solve out of line on NVIDIA (sm_90's stack 480 -> 896
     * bytes in a kernel of this function alone); carrying only the choice and solving the chosen
     * event again after the loop (gj_shade:biaxial_pair 600 -> 992 bytes). */
    float sum = 0.0f, a_sel = 0.0f;
    int k_sel = -1;
    gj_crystal_event sel;
    sel.a = 0.0f;
    for (int k = 0; k < 4; ++k) {
        int refl = k >> 1, mi = k & 1;
        /* the light from xi, along N into xo */
        gj_crystal xi = gj_crystal_at(refl ? ma : mb, lambda), xo = gj_crystal_at(refl ? mb : ma, lambda);
        float3 N = refl ? -n : n;
        gj_uniaxial_pair pr = gj_crystal_pair(kt, mi, N, xi, xo);
        cplx a = refl ? (m ? pr.r_e : pr.r_o) : (m ? pr.t_e : pr.t_o);
        float3 em = refl ? (m ? pr.e_re : pr.e_ro) : (m ? pr.e_te : pr.e_to);
        float fm = refl ? (m ? pr.flux_re : pr.flux_ro) : (m ? pr.flux_te : pr.flux_to);
        float Ni = gj_crystal_n2(xi, pr.k_i, mi);
        float f = pr.valid && pr.flux_i > 0.0f && fm > 0.0f ? sqrt(fm / pr.flux_i * Nm / Ni) : 0.0f;
        gj_crystal_event ev = gj_crystal_event_of(em, pr.e_i, pr.k_i, a, f, has_T, T);
        if (!(ev.a > 0.0f)) continue;
        sum += ev.a;
        float p = ev.a / sum;
        if (u < p) {
            sel = ev;
            k_sel = k;
            a_sel = ev.a;
            u = u / p;
        } else {
            u = (u - p) / (1.0f - p);
        }
    }
    if (k_sel < 0) return -1;
    *weight = sum / a_sel;
    *mode = k_sel & 1;
    *wi = -gj_uniaxial_ray(sel.k, sel.v);   /* sel.dir, not kept through the loop */
    *J = gj_crystal_event_J(sel);
    *alt = gj_crystal_ray_alt(gj_crystal_at(k_sel < 2 ? mb : ma, lambda), *mode, -*wi, sel.k);
    return k_sel < 2;
}

#endif
