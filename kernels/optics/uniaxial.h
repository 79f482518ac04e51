/* Double refraction at the boundary of a uniaxial crystal: the two eigenmodes a plane wave
 * from an isotropic medium splits into, their directions and their complete Fresnel
 * amplitudes (the boundary-value problem of McClain, Hillman & Chipman 1993, "Polarization
 * ray tracing in anisotropic optically active media", JOSA A 10(11); Weidlich & Wilkie 2008,
 * "Realistic rendering of birefringency in uniaxial crystals", ACM TOG 27(1)).
 *
 * Units: wave vectors in units of k0 (|k| = the mode's index), fields real where the waves
 * propagate (lossless media), complex for an evanescent one (its k and E: real parts and, in
 * the solvers, imaginary parts). Optic axis c (unit), ordinary index
 * n_o, extraordinary n_e; the relative permittivity is eps = n_o^2 (I - c c^T) + n_e^2 c c^T.
 *
 *  - ordinary wave: |k_o| = n_o (Snell's law at n_o), D_o = E_o along k_o x c, ray along k_o;
 *  - extraordinary wave: k_e^T M k_e = 1 with M = I/n_e^2 + (1/n_o^2 - 1/n_e^2) c c^T (the
 *    index ellipsoid: 1/n(theta)^2 = cos^2(theta)/n_o^2 + sin^2(theta)/n_e^2, theta the angle
 *    between k and c), solved for the normal component with the tangential one of the
 *    incident wave (Snell); D_e along k_e x (k_e x c), E_e = eps^-1 D_e; the ray (Poynting
 *    vector E x H, H = k x E in these units) is along M k_e, off k_e by the walk-off angle
 *    rho, tan(rho) = (n_o^2 - n_e^2) sin(theta) cos(theta) / (n_e^2 cos^2 + n_o^2 sin^2);
 *  - amplitudes: the tangential E and H are continuous across the boundary; with the
 *    incident wave of unit amplitude in s or p (PHYSICS.md s. 3 frames: s = normalize(d x N),
 *    p = w x s per wave), the four unknowns (r_s, r_p, t_o, t_e) solve a 4x4 linear system
 *    (Cramer's rule with 2x2 minors: no arrays).
 * Energy: the normal flux of a wave of field E and wave vector k is (E x (k x E)) . normal;
 * R + T = 1 over the two reflected and the two transmitted waves (tested), entering
 * (gj_uniaxial_refract) and leaving (gj_uniaxial_leave: a mode inside onto the surface, into
 * s and p outside and two reflected modes); the flux-normalized amplitudes of the two are
 * reciprocal (|t~(X -> m)| = |t~(m -> X)| for the reversed waves, tested).
 * Total internal reflection inside the crystal (gj_uniaxial_leave with |k_t| > n1: evanescent
 * transmitted waves) is solved with complex amplitudes (checked against the reference
 * glass -> air rows past 41.8 degrees in the isotropic limit), and so is a reflected mode past its
 * own critical angle (evanescent in the crystal, gj_uniaxial_mode_c). Limits: a lossless crystal;
 * entering from a denser medium past a mode's critical angle (an evanescent transmitted mode)
 * gives valid = 0 in gj_uniaxial_refract: the caller falls back. */
#ifndef GJ_OPTICS_UNIAXIAL_H
#define GJ_OPTICS_UNIAXIAL_H

#include "math/complex.h"
#include "math/real.h"

/* The waves of one boundary. Amplitude a_XY: incident polarization X (s, p) into wave Y
 * (reflected s, p; transmitted o, e), of the unit field vectors below. */
typedef struct gj_uniaxial_waves {
    real3 k_o, k_e;      /* wave vectors (|k| = index) */
    real3 ray_o, ray_e;  /* ray (Poynting) directions, unit */
    real3 e_o, e_e;      /* unit electric fields */
    real3 s, p_i, p_r;   /* the incident side's s and p frames (incident, reflected) */
    cplx r_ss, r_sp, r_ps, r_pp;   /* reflected s, p from incident s, p */
    cplx t_so, t_se, t_po, t_pe;   /* transmitted o, e from incident s, p */
    real flux_i;         /* normal flux of the unit incident wave, n1 cos(theta_i) */
    real flux_o, flux_e; /* normal flux of the unit o and e waves (into the crystal; 0: evanescent) */
    real flux_r;         /* of a unit reflected wave (= flux_i) */
    int valid;           /* the boundary is solved (every lossless case but a singular system) */
    int prop;            /* both transmitted modes propagate (else: real amplitudes are complex, the
                            evanescent mode's k_, e_ the real parts of its complex wave vector, field) */
    int tir;             /* both transmitted modes evanescent: total internal reflection */
} gj_uniaxial_waves;

/* 2x2 minor of columns a, b on rows i, j. */
#define GJ_UX_M(a, b, i, j) ((a).i * (b).j - (a).j * (b).i)

/* det [a b c d] (columns, rows x y z w) by Laplace expansion on the first two columns. */
GJ_INLINE real gj_det4(real4 a, real4 b, real4 c, real4 d)
{
    return GJ_UX_M(a, b, x, y) * GJ_UX_M(c, d, z, w) - GJ_UX_M(a, b, x, z) * GJ_UX_M(c, d, y, w) +
           GJ_UX_M(a, b, x, w) * GJ_UX_M(c, d, y, z) + GJ_UX_M(a, b, y, z) * GJ_UX_M(c, d, x, w) -
           GJ_UX_M(a, b, y, w) * GJ_UX_M(c, d, x, z) + GJ_UX_M(a, b, z, w) * GJ_UX_M(c, d, x, y);
}

/* Cramer's rule for [a b c d] x = y: x_k = det [.. y in column k ..] * inv, inv = 1 / det [a b c d]
 * (gj_det4_inv: 0 for a singular system, so every x_k is 0). */
GJ_INLINE real gj_det4_inv(real4 a, real4 b, real4 c, real4 d)
{
    real det = gj_det4(a, b, c, d);
    return det != R(0.0) ? R(1.0) / det : R(0.0);
}

GJ_INLINE real4 gj_cramer4(real4 a, real4 b, real4 c, real4 d, real4 y, real inv)
{
    return make_real4(gj_det4(y, b, c, d) * inv, gj_det4(a, y, c, d) * inv, gj_det4(a, b, y, d) * inv,
                      gj_det4(a, b, c, y) * inv);
}

/* The tangential components (t1 . E, t2 . E, t1 . H, t2 . H) of a wave, H = k x E. */
GJ_INLINE real4 gj_ux_tangential(real3 t1, real3 t2, real3 k, real3 e)
{
    real3 h = cross(k, e);
    return make_real4(dot(t1, e), dot(t2, e), dot(t1, h), dot(t2, h));
}

/* The normal flux (along nu) of a wave of field e and wave vector k: (e x (k x e)) . nu. */
GJ_INLINE real gj_ux_flux(real3 k, real3 e, real3 nu)
{
    return dot(cross(e, cross(k, e)), nu);
}

/* Any unit vector perpendicular to unit a. */
GJ_INLINE real3 gj_ux_perp(real3 a)
{
    real3 h = fabs(a.x) < R(0.9) ? make_real3(R(1.0), R(0.0), R(0.0)) : make_real3(R(0.0), R(1.0), R(0.0));
    return normalize(cross(a, h));
}

/* The two modes of tangential wave vector kt (perpendicular to nu) whose energy flows along
 * the unit normal nu: wave vectors k = kt + q nu and unit fields. Returns 1 when both
 * propagate (no evanescent mode). */
GJ_INLINE int gj_uniaxial_modes(real3 kt, real3 nu, real3 c, real n_o, real n_e, real3 *k_o, real3 *k_e, real3 *e_o,
                                real3 *e_e)
{
    real kt2 = dot(kt, kt);
    real qo2 = n_o * n_o - kt2;
    /* extraordinary: (nu^T M nu) q^2 + 2 (kt^T M nu) q + kt^T M kt - 1 = 0, M = I/ne^2 + g c c^T */
    real ie = R(1.0) / (n_e * n_e), io = R(1.0) / (n_o * n_o), g = io - ie;
    real cn = dot(c, nu), ct = dot(c, kt);
    real qa = ie + g * cn * cn, qb = R(2.0) * g * ct * cn, qc = ie * kt2 + g * ct * ct - R(1.0);
    real disc = qb * qb - R(4.0) * qa * qc;
    real qo = sqrt(fmax(qo2, R(0.0)));
    /* the root whose energy (along M k: (M k) . nu = qb/2 + qa q) flows along nu */
    real qe = (-qb + sqrt(fmax(disc, R(0.0)))) / (R(2.0) * qa);
    *k_o = kt + qo * nu;
    *k_e = kt + qe * nu;
    /* fields: D_o along k_o x c, D_e along k_e x (k_e x c) (in the plane of k_e and c) */
    real3 dox = cross(*k_o, c);
    *e_o = dot(dox, dox) > R(1e-12) * n_o * n_o ? normalize(dox) : gj_ux_perp(normalize(*k_o));
    real3 dex = cross(*k_e, cross(*k_e, c));
    /* along the optic axis the e-wave is degenerate with the o-wave: the other transverse axis */
    real3 de = dot(dex, dex) > R(1e-12) ? dex : cross(*k_e, *e_o);
    *e_e = normalize(de * io + (ie - io) * dot(c, de) * c);   /* E = eps^-1 D */
    return qo2 > R(0.0) && disc > R(0.0);
}

/* The ray (Poynting) direction of a wave: along e x (k x e). */
GJ_INLINE real3 gj_uniaxial_ray(real3 k, real3 e)
{
    return normalize(cross(e, cross(k, e)));
}

/* The radiance invariant of a mode, the n^2 of L / n^2 in an isotropic medium: the area of the
 * mode's wave-vector surface per solid angle of its ray directions, dS_k / d omega_ray (the
 * etendue through a boundary is dA d^2 k_t with d^2 k_t = dS_k cos(theta_ray)), i.e. the inverse
 * Gaussian curvature of the surface at k. o: the sphere of radius n_o, n_o^2; e: the ellipsoid
 * k^T M k = 1 of semi-axes n_o (along c) and n_e, 1/K = n_o^2 n_e^4 |M k|^4 (n^2 when
 * n_o = n_e = n). A refraction or reflection between modes a -> b carries the radiance ratio
 * N_b / N_a besides its flux fraction. */
GJ_INLINE real gj_uniaxial_radiance_n2(real3 k, int mode, real3 c, real n_o, real n_e)
{
    if (!mode) return n_o * n_o;
    real ie = R(1.0) / (n_e * n_e), g = R(1.0) / (n_o * n_o) - ie;
    real3 mk = ie * k + g * dot(c, k) * c;
    real m2 = dot(mk, mk);
    return n_o * n_o * n_e * n_e * n_e * n_e * m2 * m2;
}

/* A column of complex tangential components (t1 . E, t2 . E, t1 . H, t2 . H). */
typedef struct gj_ux_c4 {
    real4 re, im;
} gj_ux_c4;

GJ_INLINE gj_ux_c4 gj_ux_c4_real(real4 a)
{
    gj_ux_c4 c;
    c.re = a;
    c.im = make_real4(R(0.0), R(0.0), R(0.0), R(0.0));
    return c;
}

/* Complex 2x2 minor of columns a, b on rows i, j. */
#define GJ_UX_MC(a, b, i, j) \
    cx_sub(cx_mul(cx((a).re.i, (a).im.i), cx((b).re.j, (b).im.j)), cx_mul(cx((a).re.j, (a).im.j), cx((b).re.i, (b).im.i)))

/* det [a b c d] of complex columns (Laplace expansion on the first two, as gj_det4). */
GJ_INLINE cplx gj_det4c(gj_ux_c4 a, gj_ux_c4 b, gj_ux_c4 c, gj_ux_c4 d)
{
    cplx t = cx_mul(GJ_UX_MC(a, b, x, y), GJ_UX_MC(c, d, z, w));
    t = cx_sub(t, cx_mul(GJ_UX_MC(a, b, x, z), GJ_UX_MC(c, d, y, w)));
    t = cx_add(t, cx_mul(GJ_UX_MC(a, b, x, w), GJ_UX_MC(c, d, y, z)));
    t = cx_add(t, cx_mul(GJ_UX_MC(a, b, y, z), GJ_UX_MC(c, d, x, w)));
    t = cx_sub(t, cx_mul(GJ_UX_MC(a, b, y, w), GJ_UX_MC(c, d, x, z)));
    return cx_add(t, cx_mul(GJ_UX_MC(a, b, z, w), GJ_UX_MC(c, d, x, y)));
}

#undef GJ_UX_MC

/* The complex Cramer's rule (as gj_cramer4): inv = 1 / det [a b c d], 0 unless ok and the system
 * is regular (*solved says which). */
GJ_INLINE cplx gj_det_inv(cplx det, int ok, int *solved)
{
    *solved = ok && cx_abs2(det) > R(0.0);
    return *solved ? cx_div(cx_one(), det) : cx(R(0.0), R(0.0));
}

GJ_INLINE cplx gj_det4c_inv(gj_ux_c4 a, gj_ux_c4 b, gj_ux_c4 c, gj_ux_c4 d, int ok, int *solved)
{
    return gj_det_inv(gj_det4c(a, b, c, d), ok, solved);
}

typedef struct gj_ux_x4 { cplx x0, x1, x2, x3; } gj_ux_x4;

GJ_INLINE gj_ux_x4 gj_cramer4c(gj_ux_c4 a, gj_ux_c4 b, gj_ux_c4 c, gj_ux_c4 d, gj_ux_c4 y, cplx inv)
{
    gj_ux_x4 x;
    x.x0 = cx_mul(gj_det4c(y, b, c, d), inv);
    x.x1 = cx_mul(gj_det4c(a, y, c, d), inv);
    x.x2 = cx_mul(gj_det4c(a, b, y, d), inv);
    x.x3 = cx_mul(gj_det4c(a, b, c, y), inv);
    return x;
}

/* The tangential column of a wave with complex wave vector kr + i ki and field er + i ei
 * (an evanescent mode), H = k x E. */
GJ_INLINE gj_ux_c4 gj_ux_tangential_c(real3 t1, real3 t2, real3 kr, real3 ki, real3 er, real3 ei)
{
    real3 hr = cross(kr, er) - cross(ki, ei), hi = cross(kr, ei) + cross(ki, er);
    gj_ux_c4 c;
    c.re = make_real4(dot(t1, er), dot(t2, er), dot(t1, hr), dot(t2, hr));
    c.im = make_real4(dot(t1, ei), dot(t2, ei), dot(t1, hi), dot(t2, hi));
    return c;
}

/* Mode `mode` of tangential wave vector kt, travelling along nu or, beyond its critical angle,
 * evanescent and decaying along nu: k = kt + q nu with complex q (Im q > 0), E = eps^-1 D with
 * D along k x c (o) or k x (k x c) (e), complex. Returns 1 when it propagates; *kr + i *ki,
 * *er + i *ei (the field scaled to |E| = 1). */
GJ_INLINE int gj_uniaxial_mode_c(real3 kt, real3 nu, real3 c, real n_o, real n_e, int mode, real3 *kr, real3 *ki,
                                 real3 *er, real3 *ei)
{
    real3 ko, ke, eo, ee;
    int ok = gj_uniaxial_modes(kt, nu, c, n_o, n_e, &ko, &ke, &eo, &ee);
    real kt2 = dot(kt, kt);
    real ie = R(1.0) / (n_e * n_e), io = R(1.0) / (n_o * n_o), g = io - ie;
    real zero3x = R(0.0);
    *ki = make_real3(zero3x, zero3x, zero3x);
    *ei = make_real3(zero3x, zero3x, zero3x);
    if (!mode) {
        real qo2 = n_o * n_o - kt2;
        if (qo2 > R(0.0)) {
            *kr = ko;
            *er = eo;
            return 1;
        }
        real kap = sqrt(-qo2);
        *kr = kt;
        *ki = kap * nu;
        real3 dr = cross(kt, c), di = kap * cross(nu, c);   /* D along k x c */
        real l = sqrt(dot(dr, dr) + dot(di, di));
        *er = l > R(0.0) ? dr / l : eo;
        *ei = l > R(0.0) ? di / l : *ei;
        return 0;
    }
    real cn = dot(c, nu), ct = dot(c, kt);
    real qa = ie + g * cn * cn, qb = R(2.0) * g * ct * cn, qc = ie * kt2 + g * ct * ct - R(1.0);
    real disc = qb * qb - R(4.0) * qa * qc;
    if (disc > R(0.0)) {
        *kr = ke;
        *er = ee;
        return ok || disc > R(0.0);
    }
    real qr = -qb / (R(2.0) * qa), qi = sqrt(-disc) / (R(2.0) * qa);
    *kr = kt + qr * nu;
    *ki = qi * nu;
    /* D = k (k . c) - c (k . k), complex */
    real kcr = dot(*kr, c), kci = dot(*ki, c);
    real kkr = dot(*kr, *kr) - dot(*ki, *ki), kki = R(2.0) * dot(*kr, *ki);
    real3 dr = *kr * kcr - *ki * kci - c * kkr, di = *kr * kci + *ki * kcr - c * kki;
    real3 xr = dr * io + (ie - io) * dot(c, dr) * c, xi = di * io + (ie - io) * dot(c, di) * c;   /* eps^-1 D */
    real l = sqrt(dot(xr, xr) + dot(xi, xi));
    *er = xr / l;
    *ei = xi / l;
    return 0;
}

/* The wave from the isotropic medium n1 along the unit direction d onto the crystal, whose
 * surface has the unit normal N on the incident side (dot(d, N) < 0). Both modes propagating,
 * the real system (as before, bit for bit); from a denser medium past a mode's critical angle
 * (|k_t| beyond the mode's index along it) that mode is evanescent, k = k_t + (q' + i q'') nu
 * decaying into the crystal (gj_uniaxial_mode_c), carries no flux, and the system is complex:
 * the reflected and the other mode's amplitudes take its phase; both evanescent: total internal
 * reflection, |r| = 1 in flux (R = 1). */
GJ_INLINE gj_uniaxial_waves gj_uniaxial_refract(real n1, real3 d, real3 N, real3 c, real n_o, real n_e)
{
    gj_uniaxial_waves w;
    real3 nu = -N;   /* into the crystal */
    real cos_i = -dot(d, N);
    real3 kt = n1 * (d + cos_i * N);   /* tangential wave vector (Snell: shared by every wave) */
    w.prop = gj_uniaxial_modes(kt, nu, c, n_o, n_e, &w.k_o, &w.k_e, &w.e_o, &w.e_e);
    /* the incident side: s = normalize(d x N), p = w x s */
    real3 r = d + R(2.0) * cos_i * N;
    real3 sx = cross(d, N);
    w.s = dot(sx, sx) > R(1e-12) ? normalize(sx) : gj_ux_perp(d);
    w.p_i = cross(d, w.s);
    w.p_r = cross(r, w.s);
    /* boundary conditions on the tangential axes t1 = s, t2 = N x s */
    real3 t1 = w.s, t2 = cross(N, w.s);
    real4 cs = -gj_ux_tangential(t1, t2, n1 * r, w.s), cp = -gj_ux_tangential(t1, t2, n1 * r, w.p_r);
    real4 bs = gj_ux_tangential(t1, t2, n1 * d, w.s), bp = gj_ux_tangential(t1, t2, n1 * d, w.p_i);
    w.flux_i = n1 * cos_i;
    w.flux_r = n1 * cos_i;
    w.tir = 0;
    w.valid = 1;
    if (w.prop) {
        real4 co = gj_ux_tangential(t1, t2, w.k_o, w.e_o), ce = gj_ux_tangential(t1, t2, w.k_e, w.e_e);
        real inv = gj_det4_inv(cs, cp, co, ce);
        real4 xs = gj_cramer4(cs, cp, co, ce, bs, inv), xp = gj_cramer4(cs, cp, co, ce, bp, inv);
        real zero = R(0.0);
        w.r_ss = cx(xs.x, zero);
        w.r_sp = cx(xs.y, zero);
        w.t_so = cx(xs.z, zero);
        w.t_se = cx(xs.w, zero);
        w.r_ps = cx(xp.x, zero);
        w.r_pp = cx(xp.y, zero);
        w.t_po = cx(xp.z, zero);
        w.t_pe = cx(xp.w, zero);
        w.flux_o = gj_ux_flux(w.k_o, w.e_o, nu);
        w.flux_e = gj_ux_flux(w.k_e, w.e_e, nu);
    } else {
        real3 koi, kei, eoi, eei;
        int po = gj_uniaxial_mode_c(kt, nu, c, n_o, n_e, 0, &w.k_o, &koi, &w.e_o, &eoi);
        int pe = gj_uniaxial_mode_c(kt, nu, c, n_o, n_e, 1, &w.k_e, &kei, &w.e_e, &eei);
        gj_ux_c4 zs = gj_ux_c4_real(cs), zp = gj_ux_c4_real(cp);
        gj_ux_c4 zo = gj_ux_tangential_c(t1, t2, w.k_o, koi, w.e_o, eoi), ze = gj_ux_tangential_c(t1, t2, w.k_e, kei, w.e_e, eei);
        gj_ux_c4 ys = gj_ux_c4_real(bs), yp = gj_ux_c4_real(bp);
        cplx inv = gj_det4c_inv(zs, zp, zo, ze, 1, &w.valid);
        gj_ux_x4 xs = gj_cramer4c(zs, zp, zo, ze, ys, inv), xp = gj_cramer4c(zs, zp, zo, ze, yp, inv);
        w.r_ss = xs.x0;
        w.r_sp = xs.x1;
        w.t_so = xs.x2;
        w.t_se = xs.x3;
        w.r_ps = xp.x0;
        w.r_pp = xp.x1;
        w.t_po = xp.x2;
        w.t_pe = xp.x3;
        w.flux_o = po ? gj_ux_flux(w.k_o, w.e_o, nu) : R(0.0);   /* an evanescent mode carries none */
        w.flux_e = pe ? gj_ux_flux(w.k_e, w.e_e, nu) : R(0.0);
        w.tir = !po && !pe;
    }
    w.ray_o = gj_uniaxial_ray(w.k_o, w.e_o);
    w.ray_e = gj_uniaxial_ray(w.k_e, w.e_e);
    return w;
}

/* Leaving the crystal: a mode inside meets the surface and splits into the transmitted s and p
 * waves in the isotropic medium n1 and the two reflected modes (each with its own direction:
 * a reflection inside a crystal splits too). Beyond the critical angle (|k_t| > n1) the
 * transmitted waves are evanescent, k = k_t + i kappa N (kappa = sqrt(k_t^2 - n1^2)), and the
 * amplitudes complex (total internal reflection, the reflected modes' phases). For either
 * case the transmitted columns are, with kz = n1 cos(theta_t) or i kappa (H = k x E,
 * E_p = k x s / n1): s: (1, 0, 0, kz), p: (0, kz / n1, -n1, 0). */
typedef struct gj_uniaxial_exit {
    real3 k_i, e_i;      /* the incident mode (wave vector, unit field) */
    real3 d_t, s, p_t;   /* the transmitted direction (tangential only under TIR) and its s, p = d_t x s */
    real3 k_ro, k_re, e_ro, e_re;  /* the reflected modes (of an evanescent one, the real parts) */
    cplx t_s, t_p, r_o, r_e;       /* amplitudes from the unit incident mode */
    real flux_i, flux_t, flux_ro, flux_re;   /* normal fluxes of unit waves (flux_t = 0 under TIR) */
    int valid;           /* the incident mode propagates (a reflected mode past its critical angle is
                            evanescent: solved with its complex field, flux 0) */
    int tir;             /* total internal reflection: the transmitted waves are evanescent */
} gj_uniaxial_exit;

/* The isotropic side n1 of a boundary left along N (the unit normal into it) by waves of
 * tangential wave vector kt: the transmitted direction (tangential only under total internal
 * reflection), s = normalize(kt x N), p_t = d_t x s, the second tangential axis t2 = N x s, and
 * the s and p columns of the transmitted waves (the comment above), the normal flux of a unit
 * transmitted wave ((s x (n1 d_t x s)) . N = n1 cos(theta_t); 0 under TIR). Shared by
 * gj_uniaxial_leave and gj_biaxial_leave. */
typedef struct gj_ux_iso_side {
    real3 d_t, s, p_t, t2;
    gj_ux_c4 cs, cp;
    real flux_t;
    int tir;
} gj_ux_iso_side;

GJ_INLINE gj_ux_iso_side gj_ux_iso_out(real3 kt, real3 N, real n1)
{
    gj_ux_iso_side o;
    real kt2 = dot(kt, kt), qt2 = n1 * n1 - kt2;
    o.tir = !(qt2 > R(0.0));
    real q = sqrt(fabs(qt2));
    cplx kz = o.tir ? cx(R(0.0), q) : cx(q, R(0.0));
    o.d_t = (kt + (o.tir ? R(0.0) : q) * N) / n1;
    real3 sx = cross(kt, N);
    o.s = dot(sx, sx) > R(1e-12) ? normalize(sx) : gj_ux_perp(N);
    o.p_t = cross(o.d_t, o.s);
    o.t2 = cross(N, o.s);
    o.cs.re = make_real4(R(1.0), R(0.0), R(0.0), kz.x);
    o.cs.im = make_real4(R(0.0), R(0.0), R(0.0), kz.y);
    o.cp.re = make_real4(R(0.0), kz.x / n1, -n1, R(0.0));
    o.cp.im = make_real4(R(0.0), kz.y / n1, R(0.0), R(0.0));
    o.flux_t = o.tir ? R(0.0) : q;
    return o;
}

/* The mode `mode` (0: o, 1: e) of tangential wave vector kt whose energy flows along N, the
 * unit normal of the surface on the isotropic side (out of the crystal). */
GJ_INLINE gj_uniaxial_exit gj_uniaxial_leave(real3 kt, int mode, real3 N, real3 c, real n_o, real n_e, real n1)
{
    gj_uniaxial_exit x;
    real3 kii, eii, koi, kei, eoi, eei;
    x.valid = gj_uniaxial_mode_c(kt, N, c, n_o, n_e, mode, &x.k_i, &kii, &x.e_i, &eii);
    int ro = gj_uniaxial_mode_c(kt, -N, c, n_o, n_e, 0, &x.k_ro, &koi, &x.e_ro, &eoi);
    int re = gj_uniaxial_mode_c(kt, -N, c, n_o, n_e, 1, &x.k_re, &kei, &x.e_re, &eei);
    gj_ux_iso_side o = gj_ux_iso_out(kt, N, n1);
    x.tir = o.tir;
    x.d_t = o.d_t;
    x.s = o.s;
    x.p_t = o.p_t;
    real3 t1 = o.s, t2 = o.t2;
    gj_ux_c4 cs = o.cs, cp = o.cp;
    gj_ux_c4 co = gj_ux_tangential_c(t1, t2, x.k_ro, koi, x.e_ro, eoi), ce = gj_ux_tangential_c(t1, t2, x.k_re, kei, x.e_re, eei);
    co.re = -co.re;
    co.im = -co.im;
    ce.re = -ce.re;
    ce.im = -ce.im;
    gj_ux_c4 b = gj_ux_c4_real(gj_ux_tangential(t1, t2, x.k_i, x.e_i));
    int solved;
    gj_ux_x4 a = gj_cramer4c(cs, cp, co, ce, b, gj_det4c_inv(cs, cp, co, ce, 1, &solved));
    x.t_s = a.x0;
    x.t_p = a.x1;
    x.r_o = a.x2;
    x.r_e = a.x3;
    x.flux_i = gj_ux_flux(x.k_i, x.e_i, N);
    x.flux_t = o.flux_t;
    x.flux_ro = ro ? -gj_ux_flux(x.k_ro, x.e_ro, N) : R(0.0);   /* an evanescent mode carries none */
    x.flux_re = re ? -gj_ux_flux(x.k_re, x.e_re, N) : R(0.0);
    return x;
}

/* A boundary between two uniaxial crystals A and B in contact (e.g. the two wedges of a
 * Wollaston prism, their optic axes crossed): mode `mode` of A (0: o, 1: e), of tangential wave
 * vector kt and its energy along N (the unit normal into B), splits into the two reflected modes
 * of A (energy along -N) and the two transmitted modes of B (along N), each of them evanescent
 * past its own critical angle (gj_uniaxial_mode_c: complex k and field, no flux). The four
 * unknowns (r_o, r_e, t_o, t_e) from the continuity of the tangential E and H: the complex 4x4
 * system [-c_ro, -c_re, c_to, c_te] x = c_i (Cramer with 2x2 minors, gj_det4c). R + T = 1 over
 * the propagating waves; B = A passes the wave unchanged (t = 1 into its own mode, r = 0). */
typedef struct gj_uniaxial_pair {
    real3 k_i, e_i;                    /* the incident mode (real: it propagates when valid) */
    real3 k_ro, k_re, e_ro, e_re;      /* reflected modes in A (of an evanescent one, the real parts) */
    real3 k_to, k_te, e_to, e_te;      /* transmitted modes in B */
    cplx r_o, r_e, t_o, t_e;           /* amplitudes from the unit incident mode */
    real flux_i, flux_ro, flux_re, flux_to, flux_te;   /* normal fluxes of unit waves (0: evanescent) */
    int valid;                         /* the incident mode propagates and the system is regular */
    int tir;                           /* both transmitted modes evanescent */
} gj_uniaxial_pair;

/* The pair's system in pieces (the incident mode, the two sides), shared by the uniaxial and
 * the biaxial solve (gj_ux_pair_from_sides). The tangential axes t1 = s (normalize(kt x N)),
 * t2 = N x s. */
GJ_INLINE void gj_ux_pair_axes(real3 kt, real3 N, real3 *t1, real3 *t2)
{
    real3 sx = cross(kt, N);
    *t1 = dot(sx, sx) > R(1e-12) ? normalize(sx) : gj_ux_perp(N);
    *t2 = cross(N, *t1);
}

/* The incident mode: wave vector, unit field, normal flux along N, its column b (the system's
 * right-hand side), ok: it propagates. */
typedef struct gj_ux_pair_in {
    real3 k, e;
    real flux;
    gj_ux_c4 b;
    int ok;
} gj_ux_pair_in;

/* One side's two modes leaving the boundary: refl, the incident crystal's reflected modes
 * (energy along -N, columns -c_ro, -c_re); else the other crystal's transmitted ones (along N,
 * c_to, c_te). Fluxes 0 for an evanescent mode (prop0, prop1: which propagate); ok: both were
 * found (uniaxial: always). */
typedef struct gj_ux_pair_side {
    real3 k0, k1, e0, e1;   /* (of an evanescent mode the real parts) */
    real flux0, flux1;
    gj_ux_c4 c0, c1;
    int prop0, prop1, ok;
} gj_ux_pair_side;

/* A side's two columns from its modes (k0, e0, k1, e1 set: their real parts; ki, ei the
 * imaginary ones), negated on the reflected side (refl: the system's -c_ro, -c_re). Shared by
 * gj_uniaxial_pair_side and gj_biaxial_pair_side. */
GJ_INLINE void gj_ux_pair_columns(gj_ux_pair_side *p, int refl, real3 t1, real3 t2, real3 ki0, real3 ei0, real3 ki1,
                                  real3 ei1)
{
    p->c0 = gj_ux_tangential_c(t1, t2, p->k0, ki0, p->e0, ei0);
    p->c1 = gj_ux_tangential_c(t1, t2, p->k1, ki1, p->e1, ei1);
    if (refl) {
        p->c0.re = -p->c0.re;
        p->c0.im = -p->c0.im;
        p->c1.re = -p->c1.re;
        p->c1.im = -p->c1.im;
    }
}

GJ_INLINE gj_ux_pair_in gj_uniaxial_pair_incident(real3 kt, int mode, real3 N, real3 t1, real3 t2, real3 c, real n_o,
                                                  real n_e)
{
    gj_ux_pair_in in;
    real3 ki, ei;
    in.ok = gj_uniaxial_mode_c(kt, N, c, n_o, n_e, mode, &in.k, &ki, &in.e, &ei);
    in.b = gj_ux_c4_real(gj_ux_tangential(t1, t2, in.k, in.e));
    in.flux = gj_ux_flux(in.k, in.e, N);
    return in;
}

GJ_INLINE gj_ux_pair_side gj_uniaxial_pair_side(real3 kt, real3 N, int refl, real3 t1, real3 t2, real3 c, real n_o,
                                                real n_e)
{
    gj_ux_pair_side p;
    real3 ki0, ki1, ei0, ei1;
    real3 nu = refl ? -N : N;
    p.prop0 = gj_uniaxial_mode_c(kt, nu, c, n_o, n_e, 0, &p.k0, &ki0, &p.e0, &ei0);
    p.prop1 = gj_uniaxial_mode_c(kt, nu, c, n_o, n_e, 1, &p.k1, &ki1, &p.e1, &ei1);
    gj_ux_pair_columns(&p, refl, t1, t2, ki0, ei0, ki1, ei1);
    if (refl) {
        p.flux0 = p.prop0 ? -gj_ux_flux(p.k0, p.e0, N) : R(0.0);   /* an evanescent mode carries none */
        p.flux1 = p.prop1 ? -gj_ux_flux(p.k1, p.e1, N) : R(0.0);
    } else {
        p.flux0 = p.prop0 ? gj_ux_flux(p.k0, p.e0, N) : R(0.0);
        p.flux1 = p.prop1 ? gj_ux_flux(p.k1, p.e1, N) : R(0.0);
    }
    p.ok = 1;
    return p;
}

/* The pair system's determinant det [-c_ro, -c_re, c_to, c_te] (r: the reflected side, t: the
 * transmitted one). */
GJ_INLINE cplx gj_ux_pair_det(gj_ux_pair_side r, gj_ux_pair_side t) { return gj_det4c(r.c0, r.c1, t.c0, t.c1); }

/* Unknown w (0: r_o, 1: r_e, 2: t_o, 3: t_e) of the pair's system for the incident column b,
 * by Cramer's rule (gj_cramer4c's x_w; inv from gj_det_inv). */
GJ_INLINE cplx gj_ux_pair_unknown(gj_ux_pair_side r, gj_ux_pair_side t, gj_ux_c4 b, int w, cplx inv)
{
    return cx_mul(gj_det4c(w == 0 ? b : r.c0, w == 1 ? b : r.c1, w == 2 ? b : t.c0, w == 3 ? b : t.c1), inv);
}

/* The pair's solution from its incident column and its two sides (uniaxial or biaxial: the
 * same system); ok: every mode was found. */
GJ_INLINE gj_uniaxial_pair gj_ux_pair_from_sides(gj_ux_pair_in in, gj_ux_pair_side r, gj_ux_pair_side t, int ok)
{
    gj_uniaxial_pair x;
    cplx inv = gj_det_inv(gj_ux_pair_det(r, t), ok, &x.valid);
    x.r_o = gj_ux_pair_unknown(r, t, in.b, 0, inv);
    x.r_e = gj_ux_pair_unknown(r, t, in.b, 1, inv);
    x.t_o = gj_ux_pair_unknown(r, t, in.b, 2, inv);
    x.t_e = gj_ux_pair_unknown(r, t, in.b, 3, inv);
    x.k_i = in.k;
    x.e_i = in.e;
    x.k_ro = r.k0;
    x.k_re = r.k1;
    x.e_ro = r.e0;
    x.e_re = r.e1;
    x.k_to = t.k0;
    x.k_te = t.k1;
    x.e_to = t.e0;
    x.e_te = t.e1;
    x.flux_i = in.flux;
    x.flux_ro = r.flux0;
    x.flux_re = r.flux1;
    x.flux_to = t.flux0;
    x.flux_te = t.flux1;
    x.tir = !t.prop0 && !t.prop1;
    return x;
}

GJ_INLINE gj_uniaxial_pair gj_uniaxial_pair_solve(real3 kt, int mode, real3 N, real3 ca, real n_oa, real n_ea, real3 cb,
                                                  real n_ob, real n_eb)
{
    real3 t1, t2;
    gj_ux_pair_axes(kt, N, &t1, &t2);
    gj_ux_pair_in in = gj_uniaxial_pair_incident(kt, mode, N, t1, t2, ca, n_oa, n_ea);
    gj_ux_pair_side r = gj_uniaxial_pair_side(kt, N, 1, t1, t2, ca, n_oa, n_ea);
    gj_ux_pair_side t = gj_uniaxial_pair_side(kt, N, 0, t1, t2, cb, n_ob, n_eb);
    return gj_ux_pair_from_sides(in, r, t, in.ok);
}

#undef GJ_UX_M

#endif
