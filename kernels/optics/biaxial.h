/* Double refraction at the boundary of a biaxial crystal: the two eigenmodes of the index
 * ellipsoid a plane wave from an isotropic medium splits into, their wave normals (Snell: the
 * tangential wave vector is continuous), ray (Poynting) directions and complete Fresnel
 * amplitudes (the four-wave boundary-value problem of McClain, Hillman & Chipman 1993, JOSA A
 * 10(11); Born & Wolf, Principles of Optics, 7th ed., s. 15.2-15.3 for the modes). Uniaxial is
 * the special case of two equal indices (optics/uniaxial.h, tested against it).
 *
 * Units and conventions as optics/uniaxial.h: wave vectors in units of k0 (|k| = the mode's
 * index), lossless crystal, real fields, H = k x E, the normal flux of a wave
 * (E x (k x E)) . nu. The crystal: principal axes a_x, a_y, a_z (orthonormal, world) and
 * principal indices n_x, n_y, n_z (any order), eps = sum n_i^2 a_i a_i^T.
 *
 * Modes (D picture): for a wave normal khat, D is transverse and an eigenvector of the
 * transverse inverse permittivity, P eps^-1 P D = D / n^2 (P = I - khat khat^T); the two
 * eigenvalues lambda_0 >= lambda_1 (mode 0: the lower index, the inner sheet of the
 * wave-vector surface; mode 1: the higher index, the outer sheet) are the roots of
 *     lambda^2 - (tr A - khat^T A khat) lambda + det(A) khat^T eps khat = 0,   A = eps^-1,
 * which is the Fresnel wave-normal equation det(k k^T - |k|^2 I + eps) = 0 (a quartic in the
 * normal component q of k = k_t + q nu, gj_biaxial_fresnel below) split into its two sheets.
 * Each sheet's forward root solves g_j(q) = |k|^2 lambda_j(khat(q)) - 1 = 0, a simple root even
 * where the two sheets touch (the conical-refraction directions, the optic axes: the quartic's
 * double root), by Newton's method from the fixed point of q = sqrt(1/lambda_j - k_t^2), with
 * the eigenvalue's derivative by Hellmann-Feynman: d lambda_j / dq = -2 (D.nu)(khat^T A D)/|k|.
 * The eigenproblem is solved in the transverse basis u = normalize(k_t x nu) (the s axis,
 * the same for every q), v = khat x u, on the anisotropic part A' = A - mean(1/n_i^2) I (no
 * cancellation against the mean): D_0 = cos(phi) u + sin(phi) v, phi = atan2(2 A'_uv,
 * A'_uu - A'_vv) / 2, D_1 = khat x D_0. Where the transverse A' is isotropic to rounding (on an
 * optic axis) the split is the one both D-orthogonal and flux-orthogonal, the eigenvectors of
 * the transverse part of (w nu^T + nu w^T), w = A khat: the limit of the two exact modes, whose
 * fluxes never cross (modes of one k_t and distinct q carry no interference flux), so
 * R + T0 + T1 = 1 holds there too. E = eps^-1 D; the ray along E x (k x E); the phase index
 * along the ray k . S (the segment along the ray S of length l has the phase k0 l k . S).
 *
 * Amplitudes: the tangential E and H are continuous; the incident wave of unit amplitude in s
 * or p (PHYSICS.md s. 3: s = normalize(d x N), p = w x s per wave) and the four unknowns
 * (r_s, r_p, t_0, t_1) solve a 4x4 system (Cramer with 2x2 minors, optics/uniaxial.h's gj_det4).
 * Leaving (gj_biaxial_leave): a mode inside onto the surface, into s and p outside and the two
 * reflected modes, total internal reflection (evanescent s, p outside) with complex
 * amplitudes. Limits: every crystal mode must propagate (an evanescent crystal mode, entering
 * from a denser medium past a mode's critical angle, or a reflected mode inside past its own:
 * valid = 0, the caller falls back); the forward root is the larger one of each sheet, checked
 * by the Poynting vector (S . nu > 0, else valid = 0). GPU cost: no arrays; per mode a few
 * Newton steps of a 2x2 eigenproblem (one atan2, cos, sin each). */
#ifndef GJ_OPTICS_BIAXIAL_H
#define GJ_OPTICS_BIAXIAL_H

#include "optics/uniaxial.h"   /* gj_det4, gj_det4c, gj_ux_tangential, gj_ux_flux, gj_ux_perp */

/* The crystal: principal axes (orthonormal) and indices. */
typedef struct gj_biaxial {
    real3 ax, ay, az;
    real nx, ny, nz;
} gj_biaxial;

/* A' v = (eps^-1 - mean(1/n_i^2) I) v: the anisotropic part of the inverse permittivity. */
GJ_INLINE real3 gj_bx_adev(gj_biaxial x, real3 v)
{
    real ix = R(1.0) / (x.nx * x.nx), iy = R(1.0) / (x.ny * x.ny), iz = R(1.0) / (x.nz * x.nz);
    real im = (ix + iy + iz) / R(3.0);
    return (ix - im) * dot(x.ax, v) * x.ax + (iy - im) * dot(x.ay, v) * x.ay + (iz - im) * dot(x.az, v) * x.az;
}

/* The mean of 1/n_i^2. */
GJ_INLINE real gj_bx_imean(gj_biaxial x)
{
    return (R(1.0) / (x.nx * x.nx) + R(1.0) / (x.ny * x.ny) + R(1.0) / (x.nz * x.nz)) / R(3.0);
}

/* eps^-1 v and eps v. */
GJ_INLINE real3 gj_bx_epsinv(gj_biaxial x, real3 v) { return gj_bx_imean(x) * v + gj_bx_adev(x, v); }

GJ_INLINE real3 gj_bx_eps(gj_biaxial x, real3 v)
{
    return x.nx * x.nx * dot(x.ax, v) * x.ax + x.ny * x.ny * dot(x.ay, v) * x.ay + x.nz * x.nz * dot(x.az, v) * x.az;
}

/* The Fresnel wave-normal equation F(k) = det(k k^T - |k|^2 I + eps)
 *   = |k|^2 k^T eps k - (|k|^2 tr(adj eps) - k^T adj(eps) k) + det(eps)
 * (the matrix determinant lemma on eps - |k|^2 I plus k k^T); zero on both sheets. */
GJ_INLINE real gj_biaxial_fresnel(gj_biaxial x, real3 k)
{
    real ex = x.nx * x.nx, ey = x.ny * x.ny, ez = x.nz * x.nz;
    real kx = dot(x.ax, k), ky = dot(x.ay, k), kz = dot(x.az, k);
    real k2 = kx * kx + ky * ky + kz * kz;
    real keps = ex * kx * kx + ey * ky * ky + ez * kz * kz;
    real kadj = ey * ez * kx * kx + ex * ez * ky * ky + ex * ey * kz * kz;
    return k2 * keps - (k2 * (ey * ez + ex * ez + ex * ey) - kadj) + ex * ey * ez;
}

/* The two modes of wave vector k (any length): khat's eigenvalues lambda_0 >= lambda_1 of the
 * transverse eps^-1 and the unit D fields, in the transverse basis (u, khat x u) (u: a unit
 * vector perpendicular to k). */
#ifndef GJ_BX_DEG
#define GJ_BX_DEG 1000
#endif
typedef struct gj_bx_split {
    real lam0, lam1;   /* 1/n^2 of mode 0 (lower index) and mode 1 */
    real3 d0, d1;      /* unit D fields, d1 = khat x d0 */
} gj_bx_split;

GJ_INLINE gj_bx_split gj_biaxial_split(gj_biaxial x, real3 k, real3 u, real3 nu)
{
    gj_bx_split s;
    real3 kh = normalize(k);
    real3 v = cross(kh, u);
    real3 au = gj_bx_adev(x, u), av = gj_bx_adev(x, v);
    real h = R(0.5) * (dot(u, au) - dot(v, av)), r = dot(u, av), m = R(0.5) * (dot(u, au) + dot(v, av));
    real rad = sqrt(h * h + r * r);
    real scale = fabs(x.nx - x.ny) + fabs(x.ny - x.nz) + fabs(x.nz - x.nx);   /* the anisotropy, ~ |A'| n^3 / 2 */
    if (!(rad > (real)GJ_BX_DEG * GJ_EPS * scale * gj_bx_imean(x))) {
        /* degenerate (an optic axis, or an isotropic crystal): the flux-orthogonal pair, the
         * eigenvectors of the transverse (w nu^T + nu w^T) = (nu.v) [[0, w_u], [w_u, 2 w_v]] */
        real wu = dot(u, gj_bx_adev(x, kh)), wv = dot(v, gj_bx_adev(x, kh)), nv = dot(nu, v);
        h = -nv * wv;
        r = nv * wu;
    }
    real phi = R(0.5) * atan2(r, h);
    real c = cos(phi), sn = sin(phi);
    s.d0 = c * u + sn * v;
    s.d1 = cross(kh, s.d0);
    real im = gj_bx_imean(x);
    s.lam0 = im + m + rad;
    s.lam1 = im + m - rad;
    return s;
}

/* The transverse basis vector u for tangential wave vector kt and normal nu (the s axis). */
GJ_INLINE real3 gj_bx_u(real3 kt, real3 nu)
{
    real3 sx = cross(kt, nu);
    return dot(sx, sx) > R(1e-24) ? normalize(sx) : gj_ux_perp(nu);
}

/* One mode of a boundary: wave vector, unit D and E, ray, normal flux of the unit-E wave. */
typedef struct gj_bx_mode {
    real3 k, d, e, ray;
    real flux;
    int ok;   /* propagates, energy along nu */
} gj_bx_mode;

/* Mode j (0: lower index, 1: higher) of tangential wave vector kt (perpendicular to the unit
 * nu) whose energy flows along nu: k = kt + q nu with g_j(q) = 0 (the header's comment). */
GJ_INLINE gj_bx_mode gj_biaxial_mode(gj_biaxial x, real3 kt, real3 nu, int j)
{
    gj_bx_mode md;
    real kt2 = dot(kt, kt);
    real3 u = gj_bx_u(kt, nu);
    real nmax = fmax(x.nx, fmax(x.ny, x.nz));
    /* start: the mean index, then one fixed-point step q = sqrt(1/lambda_j - kt^2) */
    real n0 = (x.nx + x.ny + x.nz) / R(3.0);
    real q = sqrt(fmax(n0 * n0 - kt2, R(0.0))) + R(1e-3) * nmax;
    int ok = 1;
    gj_bx_split s = gj_biaxial_split(x, kt + q * nu, u, nu);
    real lam = j ? s.lam1 : s.lam0;
    real q2 = R(1.0) / lam - kt2;
    ok = q2 > R(0.0);
    q = sqrt(fmax(q2, R(0.0)));
    /* Newton on g(q) = lam(q) (kt^2 + q^2) - 1 */
    for (int it = 0; it < 8 && ok; ++it) {
        real3 k = kt + q * nu;
        real kl = sqrt(dot(k, k));
        s = gj_biaxial_split(x, k, u, nu);
        real3 d = j ? s.d1 : s.d0;
        lam = j ? s.lam1 : s.lam0;
        real dlam = -R(2.0) * dot(d, nu) * dot(k, gj_bx_adev(x, d)) / (kl * kl);   /* A = A' + mean I, khat . d = 0 */
        real g = lam * kl * kl - R(1.0), dg = dlam * kl * kl + R(2.0) * q * lam;
        real dq = dg != R(0.0) ? g / dg : R(0.0);
        real qn = q - dq;
        if (!(qn > R(0.0))) qn = R(0.5) * q;   /* keep the forward root: stay on q > 0 */
        q = fmin(qn, R(2.0) * nmax);
        if (fabs(dq) <= R(4.0) * GJ_EPS * (q + sqrt(kt2))) break;
    }
    md.k = kt + q * nu;
    s = gj_biaxial_split(x, md.k, u, nu);
    md.d = j ? s.d1 : s.d0;
    md.e = normalize(gj_bx_epsinv(x, md.d));
    md.ray = normalize(cross(md.e, cross(md.k, md.e)));
    md.flux = gj_ux_flux(md.k, md.e, nu);
    md.ok = ok && md.flux > R(0.0);
    return md;
}

/* The phase index along the ray: k . S (the phase of a segment of length l along the ray S is
 * k0 l k . S; n cos(rho) with rho the walk-off). */
GJ_INLINE real gj_biaxial_ray_index(gj_bx_mode m) { return dot(m.k, m.ray); }

/* The waves of one boundary entered from outside. Amplitude a_XY: incident polarization X (s, p)
 * into wave Y (reflected s, p; transmitted modes 0, 1) of the unit fields below. */
typedef struct gj_biaxial_waves {
    gj_bx_mode m0, m1;   /* the transmitted modes (k, D, E, ray, flux) */
    real3 s, p_i, p_r;   /* the incident side's s and p frames (incident, reflected) */
    real r_ss, r_sp, r_ps, r_pp;
    real t_s0, t_s1, t_p0, t_p1;
    real flux_i;         /* normal flux of the unit incident (and reflected) wave, n1 cos(theta_i) */
    int valid;           /* both transmitted modes propagate */
} gj_biaxial_waves;

/* The wave from the isotropic medium n1 along the unit d onto the crystal, whose surface has
 * the unit normal N on the incident side (dot(d, N) < 0). */
GJ_INLINE gj_biaxial_waves gj_biaxial_refract(real n1, real3 d, real3 N, gj_biaxial x)
{
    gj_biaxial_waves w;
    real3 nu = -N;
    real cos_i = -dot(d, N);
    real3 kt = n1 * (d + cos_i * N);
    w.m0 = gj_biaxial_mode(x, kt, nu, 0);
    w.m1 = gj_biaxial_mode(x, kt, nu, 1);
    w.valid = w.m0.ok && w.m1.ok;
    real3 r = d + R(2.0) * cos_i * N;
    real3 sx = cross(d, N);
    w.s = dot(sx, sx) > R(1e-12) ? normalize(sx) : gj_ux_perp(d);
    w.p_i = cross(d, w.s);
    w.p_r = cross(r, w.s);
    real3 t1 = w.s, t2 = cross(N, w.s);
    real4 cs = -gj_ux_tangential(t1, t2, n1 * r, w.s), cp = -gj_ux_tangential(t1, t2, n1 * r, w.p_r);
    real4 c0 = gj_ux_tangential(t1, t2, w.m0.k, w.m0.e), c1 = gj_ux_tangential(t1, t2, w.m1.k, w.m1.e);
    real4 bs = gj_ux_tangential(t1, t2, n1 * d, w.s), bp = gj_ux_tangential(t1, t2, n1 * d, w.p_i);
    real det = gj_det4(cs, cp, c0, c1);
    real inv = det != R(0.0) ? R(1.0) / det : R(0.0);
    w.r_ss = gj_det4(bs, cp, c0, c1) * inv;
    w.r_sp = gj_det4(cs, bs, c0, c1) * inv;
    w.t_s0 = gj_det4(cs, cp, bs, c1) * inv;
    w.t_s1 = gj_det4(cs, cp, c0, bs) * inv;
    w.r_ps = gj_det4(bp, cp, c0, c1) * inv;
    w.r_pp = gj_det4(cs, bp, c0, c1) * inv;
    w.t_p0 = gj_det4(cs, cp, bp, c1) * inv;
    w.t_p1 = gj_det4(cs, cp, c0, bp) * inv;
    w.flux_i = n1 * cos_i;
    return w;
}

/* Leaving the crystal: mode `mode` inside, of tangential wave vector kt, meets the surface
 * (N: the unit normal on the isotropic side, out of the crystal) and splits into the s and p
 * waves in the isotropic n1 (evanescent under total internal reflection: columns as
 * gj_uniaxial_leave's) and the two reflected modes. */
typedef struct gj_biaxial_exit {
    gj_bx_mode mi, r0, r1;   /* the incident mode, the reflected modes (fluxes along -N) */
    real3 d_t, s, p_t;       /* the transmitted direction (tangential only under TIR), s, p = d_t x s */
    cplx t_s, t_p, r_0, r_1; /* amplitudes from the unit incident mode */
    real flux_t;             /* normal flux of a unit transmitted wave (0 under TIR) */
    int valid;               /* the incident and both reflected modes propagate */
    int tir;
} gj_biaxial_exit;

GJ_INLINE gj_biaxial_exit gj_biaxial_leave(real3 kt, int mode, real3 N, gj_biaxial x, real n1)
{
    gj_biaxial_exit e;
    e.mi = gj_biaxial_mode(x, kt, N, mode);
    e.r0 = gj_biaxial_mode(x, kt, -N, 0);
    e.r1 = gj_biaxial_mode(x, kt, -N, 1);
    e.valid = e.mi.ok && e.r0.ok && e.r1.ok;
    real kt2 = dot(kt, kt), qt2 = n1 * n1 - kt2;
    e.tir = !(qt2 > R(0.0));
    real q = sqrt(fabs(qt2));
    cplx kz = e.tir ? cx(R(0.0), q) : cx(q, R(0.0));
    e.d_t = (kt + (e.tir ? R(0.0) : q) * N) / n1;
    real3 sx = cross(kt, N);
    e.s = dot(sx, sx) > R(1e-12) ? normalize(sx) : gj_ux_perp(N);
    e.p_t = cross(e.d_t, e.s);
    real3 t1 = e.s, t2 = cross(N, e.s);
    gj_ux_c4 cs, cp;
    cs.re = make_real4(R(1.0), R(0.0), R(0.0), kz.x);
    cs.im = make_real4(R(0.0), R(0.0), R(0.0), kz.y);
    cp.re = make_real4(R(0.0), kz.x / n1, -n1, R(0.0));
    cp.im = make_real4(R(0.0), kz.y / n1, R(0.0), R(0.0));
    gj_ux_c4 c0 = gj_ux_c4_real(-gj_ux_tangential(t1, t2, e.r0.k, e.r0.e));
    gj_ux_c4 c1 = gj_ux_c4_real(-gj_ux_tangential(t1, t2, e.r1.k, e.r1.e));
    gj_ux_c4 b = gj_ux_c4_real(gj_ux_tangential(t1, t2, e.mi.k, e.mi.e));
    cplx det = gj_det4c(cs, cp, c0, c1);
    cplx inv = cx_abs2(det) > R(0.0) ? cx_div(cx_one(), det) : cx(R(0.0), R(0.0));
    e.t_s = cx_mul(gj_det4c(b, cp, c0, c1), inv);
    e.t_p = cx_mul(gj_det4c(cs, b, c0, c1), inv);
    e.r_0 = cx_mul(gj_det4c(cs, cp, b, c1), inv);
    e.r_1 = cx_mul(gj_det4c(cs, cp, c0, b), inv);
    e.flux_t = e.tir ? R(0.0) : q;
    return e;
}

#endif
