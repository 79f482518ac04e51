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
 * normal component q of k = k_t + q nu, gj_biaxial_fresnel below) split into its two sheets;
 * in closed form from the optic axes (gj_biaxial_split: lambda_0 - lambda_1 = (1/n_lo^2 -
 * 1/n_hi^2) sin(theta_1) sin(theta_2), D along the bisectors of the planes through khat and
 * the two optic axes, Born & Wolf 15.3.3). Each sheet's forward root solves
 * g_j(q) = |k|^2 lambda_j(khat(q)) - 1 = 0, a simple root even where the two sheets touch (the
 * conical-refraction directions, the optic axes: the quartic's double root), by Newton's method
 * from the fixed point of q = sqrt(1/lambda_j - k_t^2) at the mean index, with the eigenvalue's
 * derivative by Hellmann-Feynman: d lambda_j / dq = -2 (D.nu)(khat^T A D)/|k|. On an optic axis
 * the split is the one both D-orthogonal and flux-orthogonal: the limit of the two exact modes,
 * whose fluxes never cross (modes of one k_t and distinct q carry no interference flux; near an
 * axis the pair is made flux-orthogonal to rounding, gj_bx_flux_orthogonal), so R + T0 + T1 = 1
 * holds there too. E = eps^-1 D; the ray along E x (k x E); the phase index along the ray
 * k . S (a segment of length l along the ray S has the phase k0 l k . S).
 *
 * Amplitudes: the tangential E and H are continuous; the incident wave of unit amplitude in s
 * or p (PHYSICS.md s. 3: s = normalize(d x N), p = w x s per wave) and the four unknowns
 * (r_s, r_p, t_0, t_1) solve a 4x4 system (Cramer with 2x2 minors, optics/uniaxial.h's gj_det4).
 * Leaving (gj_biaxial_leave): a mode inside onto the surface, into s and p outside and the two
 * reflected modes, total internal reflection (evanescent s, p outside) with complex
 * amplitudes. An evanescent crystal mode (entering from a denser medium past a sheet's critical
 * angle, a reflected mode inside past its own, either side of two crystals in contact:
 * gj_biaxial_pair_solve) is solved with its complex root and field (gj_biaxial_evanescent,
 * gj_bx_quartic_pairs, polished by gj_bx_polish) and carries no flux; the forward root is the
 * larger one of each sheet, checked by the Poynting vector (S . nu > 0). GPU cost: no arrays, no trigonometry
 * off the optic axes; per mode up to 8 Newton steps (3-5 in practice) of the closed-form split
 * (two accurate cross products, a few dot products). */
#ifndef GJ_OPTICS_BIAXIAL_H
#define GJ_OPTICS_BIAXIAL_H

#include "optics/uniaxial.h"   /* gj_det4, gj_det4c, gj_ux_tangential, gj_ux_flux, gj_ux_perp */

/* The crystal: principal axes (orthonormal) and indices, and the same inverse permittivity in
 * the form of its optic axes (binormals; Born & Wolf s. 15.3.3):
 *     A = eps^-1 = i_mid I + (g / 2) (b1 b2^T + b2 b1^T),   g = 1/n_hi^2 - 1/n_lo^2 <= 0,
 * b1,2 = cos(V) a_hi +- sin(V) a_lo, sin^2 V = (1/n_lo^2 - 1/n_mid^2) / (1/n_lo^2 - 1/n_hi^2)
 * (a_lo, a_mid, a_hi: the axes of the lowest, middle, highest index). The kernels use this form:
 * its transverse eigenproblem has the closed form below, exact for the float b1, b2 (so the
 * modes stay consistent with the A they are used with near an optic axis, where the
 * eigenvectors turn fast with the wave normal). Uniaxial: b1 = +-b2 = the optic axis. */
typedef struct gj_biaxial {
    real3 ax, ay, az;
    real nx, ny, nz;
    real3 b1, b2;   /* the optic axes (unit) */
    real imid, g;   /* 1/n_mid^2, 1/n_hi^2 - 1/n_lo^2 */
} gj_biaxial;

GJ_INLINE real3 gj_bx_pick3(int i, real3 a, real3 b, real3 c) { return i == 0 ? a : (i == 1 ? b : c); }
GJ_INLINE real gj_bx_pick(int i, real a, real b, real c) { return i == 0 ? a : (i == 1 ? b : c); }

/* 1/a^2 - 1/b^2 without cancellation. */
GJ_INLINE real gj_bx_idiff(real a, real b) { return (b - a) * (b + a) / (a * a * b * b); }

GJ_INLINE gj_biaxial gj_biaxial_make(real3 ax, real3 ay, real3 az, real nx, real ny, real nz)
{
    gj_biaxial x;
    x.ax = ax;
    x.ay = ay;
    x.az = az;
    x.nx = nx;
    x.ny = ny;
    x.nz = nz;
    int lo = nx <= ny ? (nx <= nz ? 0 : 2) : (ny <= nz ? 1 : 2);
    int hi = nx > ny ? (nx > nz ? 0 : 2) : (ny > nz ? 1 : 2);   /* != lo, ties included */
    int mid = 3 - lo - hi;
    real nlo = gj_bx_pick(lo, nx, ny, nz), nmid = gj_bx_pick(mid, nx, ny, nz), nhi = gj_bx_pick(hi, nx, ny, nz);
    real span = gj_bx_idiff(nlo, nhi);   /* 1/n_lo^2 - 1/n_hi^2 >= 0 */
    real s2 = span > R(0.0) ? gj_bx_idiff(nlo, nmid) / span : R(0.0);
    real sv = sqrt(fmin(fmax(s2, R(0.0)), R(1.0))), cv = sqrt(fmin(fmax(R(1.0) - s2, R(0.0)), R(1.0)));
    real3 alo = gj_bx_pick3(lo, ax, ay, az), ahi = gj_bx_pick3(hi, ax, ay, az);
    x.b1 = cv * ahi + sv * alo;
    x.b2 = cv * ahi - sv * alo;
    x.imid = R(1.0) / (nmid * nmid);
    x.g = -span;
    return x;
}

/* A v = eps^-1 v (the optic-axis form). */
GJ_INLINE real3 gj_bx_epsinv(gj_biaxial x, real3 v)
{
    return x.imid * v + (R(0.5) * x.g) * (dot(x.b2, v) * x.b1 + dot(x.b1, v) * x.b2);
}

/* a b - c d to a few ulps of the result (Kahan's fma difference of products). */
GJ_INLINE real gj_bx_dop(real a, real b, real c, real d)
{
    real w = c * d;
    real e = fma(-c, d, w);
    return fma(a, b, -w) + e;
}

/* a x b with every component accurate relative to itself (the small k x b1 near an optic axis). */
GJ_INLINE real3 gj_bx_cross(real3 a, real3 b)
{
    return make_real3(gj_bx_dop(a.y, b.z, a.z, b.y), gj_bx_dop(a.z, b.x, a.x, b.z), gj_bx_dop(a.x, b.y, a.y, b.x));
}

/* The Fresnel wave-normal equation F(k) = det(k k^T - |k|^2 I + eps)
 *   = |k|^2 k^T eps k - (|k|^2 tr(adj eps) - k^T adj(eps) k) + det(eps)
 * (the matrix determinant lemma on eps - |k|^2 I plus k k^T), in the principal frame; zero on
 * both sheets. */
GJ_INLINE real gj_biaxial_fresnel(gj_biaxial x, real3 k)
{
    real ex = x.nx * x.nx, ey = x.ny * x.ny, ez = x.nz * x.nz;
    real kx = dot(x.ax, k), ky = dot(x.ay, k), kz = dot(x.az, k);
    real k2 = kx * kx + ky * ky + kz * kz;
    real keps = ex * kx * kx + ey * ky * ky + ez * kz * kz;
    real kadj = ey * ez * kx * kx + ex * ez * ky * ky + ex * ey * kz * kz;
    return k2 * keps - (k2 * (ey * ez + ex * ez + ex * ey) - kadj) + ex * ey * ez;
}

#ifndef GJ_BX_DEG
#define GJ_BX_DEG 16
#endif

/* The two modes of wave vector k (any length): the eigenvalues lambda_0 >= lambda_1 of the
 * transverse eps^-1 and the unit D fields. With p_j = the part of b_j transverse to k
 * (|p_j| = sin(theta_j), theta_j the angle to optic axis j):
 *     lambda = i_mid + (g / 2) (p1 . p2 -+ |p1| |p2|)
 * (lambda_0 - lambda_1 = (1/n_lo^2 - 1/n_hi^2) sin(theta_1) sin(theta_2), Born & Wolf 15.3 (35)),
 * the D fields along p1/|p1| - p2/|p2| (mode 0) and p1/|p1| + p2/|p2| (mode 1), the bisectors of
 * the planes through k and the optic axes; all from m_j = k x b_j (gj_bx_cross), accurate near
 * the axes. On an optic axis (sin(theta_1) sin(theta_2) below 16 ulps) the pair of the transverse
 * (w nu^T + nu w^T) = (nu.v) [[0, w_u], [w_u, 2 w_v]], w = A k, in the basis (u, v = khat x u),
 * u a unit vector perpendicular to k (the flux-orthogonal limit, the header's comment). */
typedef struct gj_bx_split {
    real lam0, lam1;   /* 1/n^2 of mode 0 (lower index) and mode 1 */
    real3 d0, d1;      /* unit D fields, d1 = khat x d0 */
} gj_bx_split;

GJ_INLINE gj_bx_split gj_biaxial_split(gj_biaxial x, real3 k, real3 u, real3 nu)
{
    gj_bx_split s;
    real k2 = dot(k, k), kl = sqrt(k2);
    real3 m1 = gj_bx_cross(k, x.b1), m2 = gj_bx_cross(k, x.b2);
    real s1 = sqrt(dot(m1, m1)), s2 = sqrt(dot(m2, m2));   /* |k| sin(theta_j) */
    real pp = dot(m1, m2) / k2, ss = s1 * s2 / k2;         /* p1 . p2, |p1| |p2| */
    s.lam0 = x.imid + R(0.5) * x.g * (pp - ss);
    s.lam1 = x.imid + R(0.5) * x.g * (pp + ss);
    if (ss > (real)GJ_BX_DEG * GJ_EPS && x.g != R(0.0)) {
        real3 p1 = cross(m1, k) / (s1 * kl), p2 = cross(m2, k) / (s2 * kl);   /* (k x b) x k = k^2 p */
        real3 dm = p1 - p2, dp = p1 + p2;
        real lm = dot(dm, dm), lp = dot(dp, dp);
        s.d0 = lm >= lp ? dm / sqrt(lm) : normalize(cross(k, dp));
    } else {
        real3 v = cross(k, u) / kl;
        real3 w = gj_bx_epsinv(x, k);
        real nv = dot(nu, v);
        real phi = R(0.5) * atan2(nv * dot(u, w), -nv * dot(v, w));
        s.d0 = cos(phi) * u + sin(phi) * v;
    }
    s.d1 = cross(k, s.d0) / kl;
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
/* Newton on g(q) = lam_j(q) (kt^2 + q^2) - 1 from q, and the mode there (ok: converged to a
 * root whose energy flows along nu). pos: keep q > 0 (the forward root of a sheet the line
 * crosses once on each side). */
GJ_INLINE gj_bx_mode gj_bx_solve(gj_biaxial x, real3 kt, real3 nu, int j, real q, int ok, int pos)
{
    gj_bx_mode md;
    real kt2 = dot(kt, kt);
    real3 u = gj_bx_u(kt, nu);
    real nmax = fmax(x.nx, fmax(x.ny, x.nz));
    for (int it = 0; it < 8 && ok; ++it) {
        real3 k = kt + q * nu;
        real kl = sqrt(dot(k, k));
        gj_bx_split s = gj_biaxial_split(x, k, u, nu);
        real3 d = j ? s.d1 : s.d0;
        real lam = j ? s.lam1 : s.lam0;
        real dlam = -R(2.0) * dot(d, nu) * dot(k, gj_bx_epsinv(x, d)) / (kl * kl);
        real g = lam * kl * kl - R(1.0), dg = dlam * kl * kl + R(2.0) * q * lam;
        real dq = dg != R(0.0) ? g / dg : R(0.0);
        real qn = q - dq;
        if (pos && !(qn > R(0.0))) qn = R(0.5) * q;   /* keep the forward root: stay on q > 0 */
        q = fmax(fmin(qn, R(2.0) * nmax), -R(2.0) * nmax);
        if (fabs(dq) <= R(4.0) * GJ_EPS * (fabs(q) + sqrt(kt2))) break;
    }
    md.k = kt + q * nu;
    gj_bx_split s = gj_biaxial_split(x, md.k, u, nu);
    real lamf = j ? s.lam1 : s.lam0;
    ok = ok && fabs(lamf * dot(md.k, md.k) - R(1.0)) < R(1e-4);   /* converged: a root (else no root, evanescent) */
    md.d = j ? s.d1 : s.d0;
    md.e = normalize(gj_bx_epsinv(x, md.d));
    md.ray = normalize(cross(md.e, cross(md.k, md.e)));
    md.flux = gj_ux_flux(md.k, md.e, nu);
    md.ok = ok && md.flux > R(0.0);
    return md;
}

GJ_INLINE gj_bx_mode gj_biaxial_mode(gj_biaxial x, real3 kt, real3 nu, int j)
{
    real kt2 = dot(kt, kt);
    real nmax = fmax(x.nx, fmax(x.ny, x.nz));
    /* start: the mean index, then one fixed-point step q = sqrt(1/lambda_j - kt^2) */
    real n0 = (x.nx + x.ny + x.nz) / R(3.0);
    real q = sqrt(fmax(n0 * n0 - kt2, R(0.0))) + R(1e-3) * nmax;
    gj_bx_split s = gj_biaxial_split(x, kt + q * nu, gj_bx_u(kt, nu), nu);
    real q2 = R(1.0) / (j ? s.lam1 : s.lam0) - kt2;
    gj_bx_mode m = gj_bx_solve(x, kt, nu, j, sqrt(fmax(q2, R(0.0))), q2 > R(0.0), 1);
    if (!m.ok && kt2 < nmax * nmax) {
        /* |k_t| above the sheet's lowest index: the line may cross it twice on the side of nu,
         * the forward root the farther one; Newton from beyond the sheet reaches it */
        gj_bx_mode m2 = gj_bx_solve(x, kt, nu, j, R(1.01) * sqrt(nmax * nmax - kt2), 1, 1);
        m = m2.ok ? m2 : m;
    }
    return m;
}

/* Mode b made flux-orthogonal to mode a (the same k_t, both along nu): b's field less the part
 * alpha E_a that carries the interference flux C = nu . (E_a x (k_b x E_b) + E_b x (k_a x E_a)),
 * alpha = C / nu . (E_a x (k_b x E_a) + E_a x (k_a x E_a)). Exact modes of distinct q carry no
 * interference flux, but near an optic axis (the two sheets close: a gap delta in 1/n^2) a
 * mode's polarization is fixed by the wave equation only to rounding / delta, and so is C; the
 * correction stays within that (its residual in the wave equation is of rounding size, E_a being
 * nearly a mode at k_b there) and makes R + T0 + T1 = 1 hold to rounding at every distance from
 * the axis (measured without it: errors growing as 1/delta, 3e-3 in float 1e-5 rad off an axis). */
GJ_INLINE gj_bx_mode gj_bx_flux_orthogonal(gj_bx_mode a, gj_bx_mode b, real3 nu)
{
    real c = dot(nu, cross(a.e, cross(b.k, b.e)) + cross(b.e, cross(a.k, a.e)));
    real f = dot(nu, cross(a.e, cross(b.k, a.e)) + cross(a.e, cross(a.k, a.e)));
    real alpha = f != R(0.0) ? c / f : R(0.0);
    b.e = normalize(b.e - alpha * a.e);
    b.ray = normalize(cross(b.e, cross(b.k, b.e)));
    b.flux = gj_ux_flux(b.k, b.e, nu);
    return b;
}

/* The phase index along the ray: k . S (the phase of a segment of length l along the ray S is
 * k0 l k . S; n cos(rho) with rho the walk-off). */
GJ_INLINE real gj_biaxial_ray_index(gj_bx_mode m) { return dot(m.k, m.ray); }

/* c (a b^T + b a^T) added to the symmetric matrix of rows hx, hy, hz. */
GJ_INLINE void gj_bx_sym_add(real3 *hx, real3 *hy, real3 *hz, real c, real3 a, real3 b)
{
    *hx += c * (a.x * b + b.x * a);
    *hy += c * (a.y * b + b.y * a);
    *hz += c * (a.z * b + b.z * a);
}

/* The radiance invariant of mode j at wave vector k (on its sheet), the n^2 of L / n^2 in an
 * isotropic medium (optics/uniaxial.h's gj_uniaxial_radiance_n2 for the uniaxial case): the
 * inverse Gaussian curvature 1/|K| of the sheet mu_j(k) = |k|^2 lambda_j(khat) = 1, with
 *     mu_j = i_mid |k|^2 + (g/2) (Q12 -+ sqrt(Q1 Q2)),  Q12 = (k x b1).(k x b2), Qi = |k x bi|^2
 * and K = grad^T adj(Hess) grad / |grad|^4 (the Gaussian curvature of an implicit surface,
 * Goldman 2005, "Curvature formulas for implicit curves and surfaces", CAGD 22). The outer sheet
 * is saddle-shaped near the optic axes (K < 0: the absolute value, the Jacobian's size). At an
 * optic axis (the conical point, Q1 Q2 = 0) the sheets are not smooth: the invariant is then
 * that of the smooth part Q12 alone (a finite placeholder for a set of measure zero). */
GJ_INLINE real gj_biaxial_radiance_n2(gj_biaxial x, real3 k, int j)
{
    real3 m1 = gj_bx_cross(k, x.b1), m2 = gj_bx_cross(k, x.b2);
    real q1 = dot(m1, m1), q2 = dot(m2, m2), r = sqrt(q1 * q2);
    real k2 = dot(k, k), kb1 = dot(k, x.b1), kb2 = dot(k, x.b2), bb = dot(x.b1, x.b2);
    real sg = j ? R(1.0) : R(-1.0), hg = R(0.5) * x.g;
    real3 g12 = R(2.0) * bb * k - kb2 * x.b1 - kb1 * x.b2;
    real3 gq1 = R(2.0) * (k - kb1 * x.b1), gq2 = R(2.0) * (k - kb2 * x.b2);
    real zero = R(0.0);
    real3 hx = make_real3(zero, zero, zero), hy = hx, hz = hx;
    real3 grad = R(2.0) * x.imid * k + hg * g12;
    real diag = R(2.0) * x.imid + hg * R(2.0) * bb;
    gj_bx_sym_add(&hx, &hy, &hz, -hg, x.b1, x.b2);
    if (r > (real)GJ_BX_DEG * GJ_EPS * k2) {
        real3 gr = (q2 * gq1 + q1 * gq2) / (R(2.0) * r);
        grad += hg * sg * gr;
        /* Hess r = (gq1 gq2^T + gq2 gq1^T + q2 H1 + q1 H2) / (2 r) - gr gr^T / r, Hi = 2 I - 2 bi bi^T */
        diag += hg * sg * (q1 + q2) / r;
        gj_bx_sym_add(&hx, &hy, &hz, hg * sg / (R(2.0) * r), gq1, gq2);
        gj_bx_sym_add(&hx, &hy, &hz, -R(0.5) * hg * sg * q2 / r, x.b1, x.b1);
        gj_bx_sym_add(&hx, &hy, &hz, -R(0.5) * hg * sg * q1 / r, x.b2, x.b2);
        gj_bx_sym_add(&hx, &hy, &hz, -R(0.5) * hg * sg / r, gr, gr);
    }
    hx.x += diag;
    hy.y += diag;
    hz.z += diag;
    /* adj(H) of the symmetric H: rows hy x hz, hz x hx, hx x hy */
    real num = grad.x * dot(cross(hy, hz), grad) + grad.y * dot(cross(hz, hx), grad) + grad.z * dot(cross(hx, hy), grad);
    real gl2 = dot(grad, grad);
    return gl2 * gl2 / fabs(num);
}

/* The wave vector of the ray mode e (unit E, transverse to S) of ray index^2 nr2: D = eps E,
 * H along S x E, khat along D x H, |k| = n_r / (khat . S). */
GJ_INLINE real3 gj_bx_k_of_ray_mode(gj_biaxial xd, real3 S, real3 e, real nr2)
{
    real3 d = gj_bx_epsinv(xd, e);   /* eps E (xd: the dual crystal) */
    real3 kh = normalize(cross(d, cross(S, e)));
    kh = dot(kh, S) < R(0.0) ? -kh : kh;
    return kh * (sqrt(nr2) / dot(kh, S));
}

/* How far k is from sheet j: |lambda_j(khat) |k|^2 - 1|. */
GJ_INLINE real gj_bx_sheet_residual(gj_biaxial x, real3 k, int j)
{
    gj_bx_split s = gj_biaxial_split(x, k, gj_ux_perp(normalize(k)), normalize(k));
    return fabs((j ? s.lam1 : s.lam0) * dot(k, k) - R(1.0));
}

/* The wave vector of mode j whose ray is along the unit S: the dual problem (Born & Wolf 15.2.2:
 * E <-> D, ray <-> wave normal, eps <-> eps^-1): E is an eigenvector of the transverse eps at S
 * with eigenvalue n_r^2 (the ray index n_r = n cos(rho)). Of the two ray modes, the one whose
 * wave vector lies on sheet j: mostly the larger n_r^2 is mode 1, but not near the optic axes
 * (the rays of one wave-normal sheet there spread over the internal cone of conical refraction,
 * which reaches across the ray axes, where the ray sheets' order swaps). */
GJ_INLINE real3 gj_biaxial_k_of_ray2(gj_biaxial x, int j, real3 S, real3 *other)
{
    gj_biaxial xd = gj_biaxial_make(x.ax, x.ay, x.az, R(1.0) / x.nx, R(1.0) / x.ny, R(1.0) / x.nz);
    real3 u = gj_ux_perp(S);
    gj_bx_split s = gj_biaxial_split(xd, S, u, S);
    real3 ka = gj_bx_k_of_ray_mode(xd, S, s.d0, s.lam0);   /* the larger ray index: mostly mode 1 */
    real3 kb = gj_bx_k_of_ray_mode(xd, S, s.d1, s.lam1);
    real3 kj = j ? ka : kb, ko = j ? kb : ka;
    /* keep kj unless ko is on sheet j and kj is not */
    int swap = gj_bx_sheet_residual(x, ko, j) < gj_bx_sheet_residual(x, ko, 1 - j) &&
               !(gj_bx_sheet_residual(x, kj, j) < gj_bx_sheet_residual(x, kj, 1 - j));
    *other = swap ? kj : ko;
    return swap ? ko : kj;
}

/* The first choice of gj_biaxial_k_of_ray2 (near an optic axis the other may be the path's: a
 * caller that knows which keeps it, render/crystal_modes.h's alt). */
GJ_INLINE real3 gj_biaxial_k_of_ray(gj_biaxial x, int j, real3 S)
{
    real3 o;
    return gj_biaxial_k_of_ray2(x, j, S, &o);
}

/* The waves of one boundary entered from outside. Amplitude a_XY: incident polarization X (s, p)
 * into wave Y (reflected s, p; transmitted modes 0, 1) of the unit fields below. */
typedef struct gj_biaxial_waves {
    gj_bx_mode m0, m1;   /* the transmitted modes (k, D, E, ray, flux) */
    real3 s, p_i, p_r;   /* the incident side's s and p frames (incident, reflected) */
    cplx r_ss, r_sp, r_ps, r_pp;   /* complex where a transmitted mode is evanescent */
    cplx t_s0, t_s1, t_p0, t_p1;
    real flux_i;         /* normal flux of the unit incident (and reflected) wave, n1 cos(theta_i) */
    int valid;           /* solved (both modes propagate, or the evanescent ones are found) */
    int prop;            /* both transmitted modes propagate */
    int tir;             /* both evanescent: total internal reflection outside */
} gj_biaxial_waves;

/* eps v (principal form). */
GJ_INLINE real3 gj_bx_eps(gj_biaxial x, real3 v)
{
    return x.nx * x.nx * dot(x.ax, v) * x.ax + x.ny * x.ny * dot(x.ay, v) * x.ay + x.nz * x.nz * dot(x.az, v) * x.az;
}

/* The field of the complex wave vector kr + i ki on a sheet: the null vector of the complex
 * symmetric M = k k^T - (k.k) I + eps (the largest cross product of two of its rows), scaled to
 * |E| = 1. Returns 0 where M has no single null direction (rows all parallel). */
GJ_INLINE int gj_bx_null_field(gj_biaxial x, real3 kr, real3 ki, real3 *er, real3 *ei)
{
    /* M = k k^T - (k.k) I + eps, complex: rows r_j = (k_j k - (k.k) e_j + eps e_j) */
    real kkr = dot(kr, kr) - dot(ki, ki), kki = R(2.0) * dot(kr, ki);
    real3 ux = make_real3(R(1.0), R(0.0), R(0.0)), uy = make_real3(R(0.0), R(1.0), R(0.0)), uz = make_real3(R(0.0), R(0.0), R(1.0));
    real3 xr = kr.x * kr - ki.x * ki - kkr * ux + gj_bx_eps(x, ux), xi = kr.x * ki + ki.x * kr - kki * ux;
    real3 yr = kr.y * kr - ki.y * ki - kkr * uy + gj_bx_eps(x, uy), yi = kr.y * ki + ki.y * kr - kki * uy;
    real3 zr = kr.z * kr - ki.z * ki - kkr * uz + gj_bx_eps(x, uz), zi = kr.z * ki + ki.z * kr - kki * uz;
    /* complex cross products of the row pairs */
    real3 c1r = cross(xr, yr) - cross(xi, yi), c1i = cross(xr, yi) + cross(xi, yr);
    real3 c2r = cross(yr, zr) - cross(yi, zi), c2i = cross(yr, zi) + cross(yi, zr);
    real3 c3r = cross(zr, xr) - cross(zi, xi), c3i = cross(zr, xi) + cross(zi, xr);
    real l1 = dot(c1r, c1r) + dot(c1i, c1i), l2 = dot(c2r, c2r) + dot(c2i, c2i), l3 = dot(c3r, c3r) + dot(c3i, c3i);
    real3 vr = l1 >= l2 && l1 >= l3 ? c1r : (l2 >= l3 ? c2r : c3r);
    real3 vi = l1 >= l2 && l1 >= l3 ? c1i : (l2 >= l3 ? c2i : c3i);
    real l = sqrt(fmax(l1, fmax(l2, l3)));
    if (!(l > R(0.0))) return 0;
    *er = vr / l;
    *ei = vi / l;
    return 1;
}

/* An evanescent mode inside (leaving, a reflected mode past its own critical angle): the sheet
 * misses the line k_t + q nu, and its two roots are the complex pair of the Fresnel quartic
 * F(q) = a4 q^4 + ... + a0 (gj_biaxial_fresnel along the line) left when the other sheet's two
 * real roots qa, qb are divided out: F = a4 (q^2 - (qa + qb) q + qa qb)(q^2 + beta q + gamma),
 * q = -beta/2 + i sqrt(gamma - beta^2/4) (decaying along nu). The field: the null vector of
 * the complex symmetric k k^T - (k.k) I + eps (the largest cross product of two of its rows),
 * scaled to |E| = 1. Returns 0 where the pair is not complex (the caller's valid = 0). */
GJ_INLINE int gj_biaxial_evanescent(gj_biaxial x, real3 kt, real3 nu, real qa, real qb, real3 *kr, real3 *ki, real3 *er,
                                    real3 *ei)
{
    real kt2 = dot(kt, kt);
    real3 et = gj_bx_eps(x, kt), en = gj_bx_eps(x, nu);
    real ex = x.nx * x.nx, ey = x.ny * x.ny, ez = x.nz * x.nz, s2 = ey * ez + ex * ez + ex * ey;
    /* adj(eps) = det(eps) eps^-1 with the principal eps^-1 */
    real det = ex * ey * ez;
    real3 cn = det * (dot(x.ax, nu) / ex * x.ax + dot(x.ay, nu) / ey * x.ay + dot(x.az, nu) / ez * x.az);
    real a4 = dot(nu, en), a3 = R(2.0) * dot(kt, en);
    real a2 = dot(kt, et) + kt2 * a4 - s2 + dot(nu, cn);
    real sa = qa + qb, pa = qa * qb;
    real beta = a3 / a4 + sa, gamma = a2 / a4 + sa * beta - pa;
    real disc = gamma - R(0.25) * beta * beta;
    if (!(disc > R(0.0))) {
        /* a real pair: the sheet crosses the line twice on one side (|k_t| above its lowest
         * index); *kr.x, *kr.y return the two roots for the caller to solve from */
        real h = sqrt(-disc);
        *kr = make_real3(-R(0.5) * beta - h, -R(0.5) * beta + h, R(0.0));
        return 0;
    }
    real qr = -R(0.5) * beta, qi = sqrt(disc);
    *kr = kt + qr * nu;
    *ki = qi * nu;
    return gj_bx_null_field(x, *kr, *ki, er, ei);
}


/* Polishes the complex root q = qr + i qi of the sheet through it (an evanescent mode), by
 * Newton's method on the sheet's own analytic function
 *     mu(q) = i_mid k.k + (g/2) (Q12 -+ sqrt(Q1 Q2)) - 1,  Q12 = (k x b1).(k x b2), Qi = (k x bi).(k x bi)
 * (gj_biaxial_radiance_n2's mu_j, continued to complex k = k_t + q nu with the bilinear dot):
 * a simple root with mu' ~ 2 i_mid q, as accurate as the propagating modes' Newton, where the
 * roots of the Fresnel quartic (a pair near merging at the critical angle) lose half the digits
 * in float. The sign: the sheet closer to the root at the start; up to `iters` steps. Returns the
 * sheet (0: -, 1: +). */
GJ_INLINE int gj_bx_polish(gj_biaxial x, real3 kt, real3 nu, real *qr, real *qi, int iters)
{
    real3 n1 = cross(nu, x.b1), n2 = cross(nu, x.b2);
    real hg = R(0.5) * x.g;
    int sheet = 0;
    for (int it = 0; it < iters; ++it) {
        real3 kr = kt + *qr * nu, ki = *qi * nu;
        real3 m1r = cross(kr, x.b1), m1i = cross(ki, x.b1), m2r = cross(kr, x.b2), m2i = cross(ki, x.b2);
        cplx kk = cx(dot(kr, kr) - dot(ki, ki), R(2.0) * dot(kr, ki));
        cplx q1 = cx(dot(m1r, m1r) - dot(m1i, m1i), R(2.0) * dot(m1r, m1i));
        cplx q2 = cx(dot(m2r, m2r) - dot(m2i, m2i), R(2.0) * dot(m2r, m2i));
        cplx q12 = cx(dot(m1r, m2r) - dot(m1i, m2i), dot(m1r, m2i) + dot(m1i, m2r));
        cplx dkk = cx(R(2.0) * dot(kr, nu), R(2.0) * dot(ki, nu));
        cplx dq1 = cx(R(2.0) * dot(m1r, n1), R(2.0) * dot(m1i, n1));
        cplx dq2 = cx(R(2.0) * dot(m2r, n2), R(2.0) * dot(m2i, n2));
        cplx dq12 = cx(dot(m1r, n2) + dot(m2r, n1), dot(m1i, n2) + dot(m2i, n1));
        cplx r = cx_sqrt(cx_mul(q1, q2));
        cplx base = cx_add(cx_scale(kk, x.imid), cx_scale(q12, hg));
        base.x -= R(1.0);
        if (it == 0) {
            cplx f0 = cx_sub(base, cx_scale(r, hg)), f1 = cx_add(base, cx_scale(r, hg));
            sheet = cx_abs2(f1) < cx_abs2(f0);
        }
        real sg = sheet ? R(1.0) : R(-1.0);
        cplx f = cx_add(base, cx_scale(r, sg * hg));
        cplx dr = cx_abs2(r) > R(0.0) ? cx_div(cx_add(cx_mul(dq1, q2), cx_mul(q1, dq2)), cx_scale(r, R(2.0))) : cx(R(0.0), R(0.0));
        cplx df = cx_add(cx_add(cx_scale(dkk, x.imid), cx_scale(dq12, hg)), cx_scale(dr, sg * hg));
        if (!(cx_abs2(df) > R(0.0))) break;
        cplx dq = cx_div(f, df);
        *qr -= dq.x;
        *qi -= dq.y;
        if (cx_abs2(dq) <= R(16.0) * GJ_EPS * GJ_EPS * (*qr * *qr + *qi * *qi)) break;
    }
    return sheet;
}

/* Both sheets miss the line k_t + q nu (entering from a denser medium past both critical
 * angles): the Fresnel quartic F(q) = a4 q^4 + ... + a0 along the line has two complex pairs,
 * F / a4 = (q^2 + b q + g)(q^2 + e q + h), the real factors found by Newton on (b, g) (Bairstow:
 * e = c3 - b, h = c2 - g - b e, residuals b h + g e - c1 and g h - c0) from the sheets' index
 * along k_t. Each pair's decaying root q = -b/2 + i sqrt(g - b^2/4), polished on its sheet
 * (gj_bx_polish, which names the sheet: mode 0 the lower index), and its field
 * (gj_bx_null_field). Where the two pairs coincide
 * (an isotropic crystal: M of rank 1) the fields are s = k_t x nu and k x s. Returns 0 where no
 * two complex pairs were found. */
GJ_INLINE int gj_bx_quartic_pairs(gj_biaxial x, real3 kt, real3 nu, real3 *kr0, real3 *ki0, real3 *er0, real3 *ei0,
                                  real3 *kr1, real3 *ki1, real3 *er1, real3 *ei1)
{
    real kt2 = dot(kt, kt);
    real3 et = gj_bx_eps(x, kt), en = gj_bx_eps(x, nu);
    real ex = x.nx * x.nx, ey = x.ny * x.ny, ez = x.nz * x.nz, s2 = ey * ez + ex * ez + ex * ey;
    real det = ex * ey * ez;
    /* adj(eps) v = det(eps) eps^-1 v */
    real3 an = det * (dot(x.ax, nu) / ex * x.ax + dot(x.ay, nu) / ey * x.ay + dot(x.az, nu) / ez * x.az);
    real3 at = det * (dot(x.ax, kt) / ex * x.ax + dot(x.ay, kt) / ey * x.ay + dot(x.az, kt) / ez * x.az);
    real a4 = dot(nu, en);
    real c3 = R(2.0) * dot(kt, en) / a4;
    real c2 = (dot(kt, et) + kt2 * a4 - s2 + dot(nu, an)) / a4;
    real c1 = (R(2.0) * kt2 * dot(kt, en) + R(2.0) * dot(kt, an)) / a4;
    real c0 = (kt2 * dot(kt, et) - s2 * kt2 + dot(kt, at) + det) / a4;
    gj_bx_split sp = gj_biaxial_split(x, kt, gj_bx_u(kt, nu), nu);
    real b = R(0.5) * c3, g = R(0.25) * b * b + kt2 - R(1.0) / sp.lam0;
    real e = c3 - b, h = c2 - g - b * e;
    for (int it = 0; it < 40; ++it) {
        e = c3 - b;
        h = c2 - g - b * e;
        real r1 = b * h + g * e - c1, r2 = g * h - c0;
        real j11 = h + b * (b - e) - g, j12 = e - b, j21 = g * (b - e), j22 = h - g;
        real jd = j11 * j22 - j12 * j21;
        real sc = R(1.0) + fabs(c0) + fabs(c1);
        if (!(fabs(jd) > R(64.0) * GJ_EPS * sc * sc)) break;   /* the two pairs coincide: converged */
        real db = (r1 * j22 - r2 * j12) / jd, dg = (j11 * r2 - j21 * r1) / jd;
        b -= db;
        g -= dg;
        if (fabs(db) + fabs(dg) <= R(4.0) * GJ_EPS * (R(1.0) + fabs(b) + fabs(g))) break;
    }
    e = c3 - b;
    h = c2 - g - b * e;
    real d1 = g - R(0.25) * b * b, d2 = h - R(0.25) * e * e;
    if (!(d1 > R(0.0)) || !(d2 > R(0.0))) return 0;
    real qra = -R(0.5) * b, qia = sqrt(d1), qrb = -R(0.5) * e, qib = sqrt(d2);
    int sa = gj_bx_polish(x, kt, nu, &qra, &qia, 4), sb = gj_bx_polish(x, kt, nu, &qrb, &qib, 4);
    int a0 = sa != sb ? !sa : qia >= qib;   /* mode 0: the - sheet (else the faster decaying) */
    real qr0 = a0 ? qra : qrb, qi0 = a0 ? qia : qib, qr1 = a0 ? qrb : qra, qi1_ = a0 ? qib : qia;
    *kr0 = kt + qr0 * nu;
    *ki0 = qi0 * nu;
    *kr1 = kt + qr1 * nu;
    *ki1 = qi1_ * nu;
    real gap = fabs(qr0 - qr1) + fabs(qi0 - qi1_);
    if (gap > R(1e-3) * (fabs(qi0) + fabs(qr0)) && gj_bx_null_field(x, *kr0, *ki0, er0, ei0) &&
        gj_bx_null_field(x, *kr1, *ki1, er1, ei1))
        return 1;
    /* degenerate pairs: any basis of the transverse null space, s and k x s (|.| = 1) */
    real3 sx = cross(kt, nu);
    real3 s = dot(sx, sx) > R(1e-24) ? normalize(sx) : gj_ux_perp(nu);
    real zero = R(0.0);
    *er0 = s;
    *ei0 = make_real3(zero, zero, zero);
    real3 pr = cross(*kr0, s), pi = cross(*ki0, s);
    real l = sqrt(dot(pr, pr) + dot(pi, pi));
    *kr1 = *kr0;
    *ki1 = *ki0;
    *er1 = pr / l;
    *ei1 = pi / l;
    return 1;
}

/* The wave from the isotropic medium n1 along the unit d onto the crystal, whose surface has
 * the unit normal N on the incident side (dot(d, N) < 0). Both modes propagating: the real
 * system. From a denser medium past a sheet's critical angle its mode is evanescent: with the
 * other sheet's two real roots (its forward mode and the backward one along -nu) the pair of
 * gj_biaxial_evanescent; past both, the quartic's two complex pairs (gj_bx_quartic_pairs); the
 * evanescent modes carry no flux (m.flux = 0, m.k and m.e their real parts) and the system is
 * complex (gj_det4c). */
GJ_INLINE gj_biaxial_waves gj_biaxial_refract(real n1, real3 d, real3 N, gj_biaxial x)
{
    gj_biaxial_waves w;
    real3 nu = -N;
    real cos_i = -dot(d, N);
    real3 kt = n1 * (d + cos_i * N);
    w.m0 = gj_biaxial_mode(x, kt, nu, 0);
    w.m1 = gj_biaxial_mode(x, kt, nu, 1);
    if (w.m0.ok) w.m1 = gj_bx_flux_orthogonal(w.m0, w.m1, nu);   /* (against a propagating mode only) */
    w.valid = w.m0.ok && w.m1.ok;
    w.prop = w.valid;
    w.tir = 0;
    real3 r = d + R(2.0) * cos_i * N;
    real3 sx = cross(d, N);
    w.s = dot(sx, sx) > R(1e-12) ? normalize(sx) : gj_ux_perp(d);
    w.p_i = cross(d, w.s);
    w.p_r = cross(r, w.s);
    real3 t1 = w.s, t2 = cross(N, w.s);
    real4 cs = -gj_ux_tangential(t1, t2, n1 * r, w.s), cp = -gj_ux_tangential(t1, t2, n1 * r, w.p_r);
    real4 bs = gj_ux_tangential(t1, t2, n1 * d, w.s), bp = gj_ux_tangential(t1, t2, n1 * d, w.p_i);
    w.flux_i = n1 * cos_i;
    if (w.valid) {
        real4 c0 = gj_ux_tangential(t1, t2, w.m0.k, w.m0.e), c1 = gj_ux_tangential(t1, t2, w.m1.k, w.m1.e);
        real inv = gj_det4_inv(cs, cp, c0, c1);
        real4 xs = gj_cramer4(cs, cp, c0, c1, bs, inv), xp = gj_cramer4(cs, cp, c0, c1, bp, inv);
        real zero = R(0.0);
        w.r_ss = cx(xs.x, zero);
        w.r_sp = cx(xs.y, zero);
        w.t_s0 = cx(xs.z, zero);
        w.t_s1 = cx(xs.w, zero);
        w.r_ps = cx(xp.x, zero);
        w.r_pp = cx(xp.y, zero);
        w.t_p0 = cx(xp.z, zero);
        w.t_p1 = cx(xp.w, zero);
        return w;
    }
    /* an evanescent mode (or two) */
    real zero = R(0.0);
    real3 k0i = make_real3(zero, zero, zero), e0i = k0i, k1i = k0i, e1i = k0i;
    int ok = 1;
    if (w.m0.ok != w.m1.ok) {
        int je = w.m0.ok ? 1 : 0;
        gj_bx_mode mp = je ? w.m0 : w.m1;
        gj_bx_mode mb = gj_biaxial_mode(x, kt, N, 1 - je);   /* the propagating sheet's backward root */
        real3 kr, ki, er, ei;
        ok = mb.ok && gj_biaxial_evanescent(x, kt, nu, dot(mp.k, nu), dot(mb.k, nu), &kr, &ki, &er, &ei);
        real qr = dot(kr - kt, nu), qi = dot(ki, nu);
        if (!ok) {
            /* no backward root on the propagating sheet (it crosses the line twice on the side of
             * nu): start from the evanescent sheet's index along k_t */
            gj_bx_split sp = gj_biaxial_split(x, kt, gj_bx_u(kt, nu), nu);
            qr = zero;
            qi = sqrt(fmax(dot(kt, kt) - R(1.0) / (je ? sp.lam1 : sp.lam0), R(1e-4)));
        }
        /* the root polished on its sheet, and its field there */
        int sh = gj_bx_polish(x, kt, nu, &qr, &qi, ok ? 4 : 16);
        kr = kt + qr * nu;
        ki = qi * nu;
        ok = (ok || (sh == je && qi > R(1e-3))) && gj_bx_null_field(x, kr, ki, &er, &ei);
        /* the mode written by branch, not through a selected pointer (which kept both modes in
         * memory on GPUs) */
        gj_bx_mode m = je ? w.m1 : w.m0;
        m.k = kr;
        m.e = er;
        m.d = er;
        m.ray = normalize(kt);
        m.flux = zero;
        if (je) {
            w.m1 = m;
            k1i = ki;
            e1i = ei;
        } else {
            w.m0 = m;
            k0i = ki;
            e0i = ei;
        }
    } else if (!w.m0.ok && !w.m1.ok) {
        ok = gj_bx_quartic_pairs(x, kt, nu, &w.m0.k, &k0i, &w.m0.e, &e0i, &w.m1.k, &k1i, &w.m1.e, &e1i);
        w.m0.d = w.m0.e;
        w.m1.d = w.m1.e;
        w.m0.ray = w.m1.ray = normalize(kt);
        w.m0.flux = w.m1.flux = zero;
        w.tir = ok;
    }
    gj_ux_c4 zs = gj_ux_c4_real(cs), zp = gj_ux_c4_real(cp);
    gj_ux_c4 z0 = gj_ux_tangential_c(t1, t2, w.m0.k, k0i, w.m0.e, e0i), z1 = gj_ux_tangential_c(t1, t2, w.m1.k, k1i, w.m1.e, e1i);
    gj_ux_c4 ys = gj_ux_c4_real(bs), yp = gj_ux_c4_real(bp);
    cplx inv = gj_det4c_inv(zs, zp, z0, z1, ok, &w.valid);
    gj_ux_x4 xs = gj_cramer4c(zs, zp, z0, z1, ys, inv), xp = gj_cramer4c(zs, zp, z0, z1, yp, inv);
    w.r_ss = xs.x0;
    w.r_sp = xs.x1;
    w.t_s0 = xs.x2;
    w.t_s1 = xs.x3;
    w.r_ps = xp.x0;
    w.r_pp = xp.x1;
    w.t_p0 = xp.x2;
    w.t_p1 = xp.x3;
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
    if (e.r0.ok && e.r1.ok) e.r1 = gj_bx_flux_orthogonal(e.r0, e.r1, -N);
    e.valid = e.mi.ok && e.r0.ok && e.r1.ok;
    gj_ux_iso_side o = gj_ux_iso_out(kt, N, n1);
    e.tir = o.tir;
    e.d_t = o.d_t;
    e.s = o.s;
    e.p_t = o.p_t;
    real3 t1 = o.s, t2 = o.t2;
    gj_ux_c4 cs = o.cs, cp = o.cp;
    gj_ux_c4 c0 = gj_ux_c4_real(-gj_ux_tangential(t1, t2, e.r0.k, e.r0.e));
    gj_ux_c4 c1 = gj_ux_c4_real(-gj_ux_tangential(t1, t2, e.r1.k, e.r1.e));
    if (e.mi.ok && (e.r0.ok != e.r1.ok)) {
        /* one reflected mode evanescent: the other sheet's real roots along -N are the
         * reflected mode's and the incident one's (-q_i) */
        gj_bx_mode rp = e.r0.ok ? e.r0 : e.r1;
        real qa = -dot(rp.k, N), qb = dot(e.mi.k, -N);
        real3 kr, ki, er, ei;
        int ev = gj_biaxial_evanescent(x, kt, -N, qa, qb, &kr, &ki, &er, &ei);
        int je = e.r0.ok ? 1 : 0;
        gj_bx_mode m = je ? e.r1 : e.r0;   /* (a copy, written back: no selected pointer, as in refract) */
        if (ev) {
            gj_ux_c4 ce = gj_ux_tangential_c(t1, t2, kr, ki, er, ei);
            ce.re = -ce.re;
            ce.im = -ce.im;
            if (je) c1 = ce;
            else c0 = ce;
            m.k = kr;
            m.e = er;
            m.flux = R(0.0);
            e.valid = 1;
        } else {
            /* the sheet crosses the line twice with the energy along -N at one of the two
             * roots: that one, polished by Newton */
            gj_bx_mode ma = gj_bx_solve(x, kt, -N, je, kr.x, 1, 0), mb = gj_bx_solve(x, kt, -N, je, kr.y, 1, 0);
            m = gj_bx_flux_orthogonal(rp, ma.ok ? ma : mb, -N);
            e.valid = m.ok;
            gj_ux_c4 cm = gj_ux_c4_real(-gj_ux_tangential(t1, t2, m.k, m.e));
            if (je) c1 = cm;
            else c0 = cm;
        }
        if (je) e.r1 = m;
        else e.r0 = m;
    }
    gj_ux_c4 b = gj_ux_c4_real(gj_ux_tangential(t1, t2, e.mi.k, e.mi.e));
    int solved;
    gj_ux_x4 a = gj_cramer4c(cs, cp, c0, c1, b, gj_det4c_inv(cs, cp, c0, c1, 1, &solved));
    e.t_s = a.x0;
    e.t_p = a.x1;
    e.r_0 = a.x2;
    e.r_1 = a.x3;
    e.flux_t = o.flux_t;
    return e;
}

/* Mode j of tangential wave vector kt with its energy along nu, or, where the sheet misses the
 * line, its evanescent root decaying along nu (from the sheet's index along k_t, polished on the
 * sheet: gj_bx_polish) with the complex field (gj_bx_null_field) and no flux. *ki, *ei the
 * imaginary parts (0 for a propagating mode). Returns 1 when it propagates, 0 when evanescent, -1
 * when neither was found. */
GJ_INLINE int gj_bx_mode_c(gj_biaxial x, real3 kt, real3 nu, int j, gj_bx_mode *m, real3 *ki, real3 *ei)
{
    real zero = R(0.0);
    *m = gj_biaxial_mode(x, kt, nu, j);
    *ki = make_real3(zero, zero, zero);
    *ei = *ki;
    if (m->ok) return 1;
    gj_bx_split sp = gj_biaxial_split(x, kt, gj_bx_u(kt, nu), nu);
    real qr = zero, qi = sqrt(fmax(dot(kt, kt) - R(1.0) / (j ? sp.lam1 : sp.lam0), R(1e-4)));
    int sh = gj_bx_polish(x, kt, nu, &qr, &qi, 16);
    m->k = kt + qr * nu;
    *ki = qi * nu;
    m->flux = zero;
    m->ray = normalize(kt);
    int ok = sh == j && qi > R(1e-3) && gj_bx_null_field(x, m->k, *ki, &m->e, ei);
    m->d = m->e;
    return ok ? 0 : -1;
}

/* Two biaxial crystals in contact (optics/uniaxial.h gj_uniaxial_pair_solve, its struct: "o" mode
 * 0, "e" mode 1, and its pieces: gj_ux_pair_in, gj_ux_pair_side): mode `mode` of xa, tangential
 * kt, energy along N (into xb). The incident mode (ok: it propagates). */
GJ_INLINE gj_ux_pair_in gj_biaxial_pair_incident(real3 kt, int mode, real3 N, real3 t1, real3 t2, gj_biaxial x)
{
    gj_ux_pair_in in;
    gj_bx_mode mi;
    real3 ki, ei;
    in.ok = gj_bx_mode_c(x, kt, N, mode, &mi, &ki, &ei) == 1;
    in.k = mi.k;
    in.e = mi.e;
    in.flux = mi.flux;
    in.b = gj_ux_c4_real(gj_ux_tangential(t1, t2, mi.k, mi.e));
    return in;
}

/* One side's two modes (refl: xa's reflected ones along -N; else xb's transmitted ones along N),
 * made flux-orthogonal where both propagate; ok: both were found (propagating or evanescent). */
GJ_INLINE gj_ux_pair_side gj_biaxial_pair_side(real3 kt, real3 N, int refl, real3 t1, real3 t2, gj_biaxial x)
{
    gj_ux_pair_side p;
    gj_bx_mode m0, m1;
    real3 ki0, ei0, ki1, ei1;
    real3 nu = refl ? -N : N;
    int a0 = gj_bx_mode_c(x, kt, nu, 0, &m0, &ki0, &ei0), a1 = gj_bx_mode_c(x, kt, nu, 1, &m1, &ki1, &ei1);
    if (a0 == 1 && a1 == 1) m1 = gj_bx_flux_orthogonal(m0, m1, nu);
    p.k0 = m0.k;
    p.k1 = m1.k;
    p.e0 = m0.e;
    p.e1 = m1.e;
    gj_ux_pair_columns(&p, refl, t1, t2, ki0, ei0, ki1, ei1);
    p.prop0 = a0 == 1;
    p.prop1 = a1 == 1;
    p.flux0 = a0 == 1 ? m0.flux : R(0.0);
    p.flux1 = a1 == 1 ? m1.flux : R(0.0);
    p.ok = a0 >= 0 && a1 >= 0;
    return p;
}

GJ_INLINE gj_uniaxial_pair gj_biaxial_pair_solve(real3 kt, int mode, real3 N, gj_biaxial xa, gj_biaxial xb)
{
    real3 t1, t2;
    gj_ux_pair_axes(kt, N, &t1, &t2);
    gj_ux_pair_in in = gj_biaxial_pair_incident(kt, mode, N, t1, t2, xa);
    gj_ux_pair_side r = gj_biaxial_pair_side(kt, N, 1, t1, t2, xa);
    gj_ux_pair_side t = gj_biaxial_pair_side(kt, N, 0, t1, t2, xb);
    return gj_ux_pair_from_sides(in, r, t, in.ok && r.ok && t.ok);
}

#endif
