/* Writes kernels/materials/coat_albedo_table.h: the directional albedo E(mu) of the glTF base's
 * coat reflection (kernels/materials/coated_diffuse.h, spec_k = 1) and its cosine-weighted
 * hemispherical average E_avg = 2 int_0^1 E(mu) mu dmu, which the coat's energy-conserving
 * diffuse transmission is built from (Kulla & Conty 2017, "Revisiting Physically Based Shading
 * at Imageworks", the albedo-scaling layer (1 - E(mu_o)) (1 - E(mu_i)) / (1 - E_avg)).
 *
 *   E(mu) = int D(m) G2(wo, wi) F(wo.m) / (4 mu) dwi
 *         = E_{m ~ D_wo}[ F(wo.m) G2(wo, wi) / G1(wo) ],   wi = reflect(wo, m), 0 below the horizon,
 *
 * with the GGX D, the height-correlated Smith G2 and the visible-normal sampling of
 * kernels/materials/ggx.h (Heitz 2018), and the unpolarized Fresnel reflectance of a dielectric
 * of index n seen from outside. The expectation is a midpoint rule on an N x N grid of the
 * sampling's (u1, u2) (the map is measure-preserving; the integrand is continuous: G2 -> 0 at
 * wi's horizon). The smooth coat (roughness 0) is E = F(mu) exactly.
 *
 * Grid (the kernel interpolates linearly in each coordinate, kernels/materials/coat_albedo.h):
 *   mu    = i / (NMU - 1)        (mu = 0 evaluated at 1e-4 for rough coats, the grazing limit)
 *   r     = j / (NR - 1)         r = sqrt(alpha), the glTF roughness
 *   s     = k * DS               s = (n - 1) / (n + 1) = sqrt(f0)  (n from 1 to 7)
 * E_avg of a rough row is the exact integral of the row's piecewise-linear interpolant (so that
 * the diffuse lobe built from the interpolated E integrates to what E_avg says); of the smooth
 * row the exact average of F (the smooth coat uses the exact F, not the table).
 *
 *   cc -O2 tools/gen_coat_albedo.c -lm -o build/tools/gen_coat_albedo
 *   build/tools/gen_coat_albedo > kernels/materials/coat_albedo_table.h       (make coat-albedo-table)
 * Deterministic; about 10 s. */
#include <math.h>
#include <stdio.h>

#define NMU 32
#define NR 16
#define NS 16
#define DS 0.05
#define NQ 256   /* midpoint grid per axis */

/* Unpolarized Fresnel reflectance from index 1 onto index n at cos c (PHYSICS.md s. 3). */
static double fresnel(double n, double c)
{
    double s2 = 1.0 - c * c, ct2 = 1.0 - s2 / (n * n);
    if (ct2 <= 0.0) return 1.0;
    double ct = sqrt(ct2);
    double rs = (c - n * ct) / (c + n * ct), rp = (n * c - ct) / (n * c + ct);
    return 0.5 * (rs * rs + rp * rp);
}

static double lambda_ggx(double z, double alpha)
{
    double c2 = z * z, s2 = fmax(0.0, 1.0 - c2);
    if (c2 <= 0.0) return INFINITY;
    return 0.5 * (sqrt(1.0 + alpha * alpha * s2 / c2) - 1.0);
}

static double table[NS][NR][NMU], avg[NS][NR];

int main(void)
{
    static double wgt[NQ * NQ], cosm[NQ * NQ];
    for (int j = 0; j < NR; j++) {
        double r = (double)j / (NR - 1), alpha = r * r;
        for (int i = 0; i < NMU; i++) {
            double mu = (double)i / (NMU - 1);
            if (j == 0) {
                for (int k = 0; k < NS; k++) {
                    double s = k * DS, n = (1 + s) / (1 - s);
                    table[k][j][i] = k == 0 ? 0.0 : fresnel(n, mu);
                }
                continue;
            }
            if (mu < 1e-4) mu = 1e-4;
            double wo[3] = { sqrt(1.0 - mu * mu), 0.0, mu };
            double g1o = 1.0 / (1.0 + lambda_ggx(mu, alpha));
            /* visible normals (Heitz 2018), as kernels/materials/ggx.h gj_ggx_sample_vn */
            double vh[3] = { alpha * wo[0], alpha * wo[1], wo[2] };
            double l = sqrt(vh[0] * vh[0] + vh[1] * vh[1] + vh[2] * vh[2]);
            for (int q = 0; q < 3; q++) vh[q] /= l;
            double lensq = vh[0] * vh[0] + vh[1] * vh[1];
            double t1[3] = { 1, 0, 0 };
            if (lensq > 0) { t1[0] = -vh[1] / sqrt(lensq); t1[1] = vh[0] / sqrt(lensq); t1[2] = 0; }
            double t2[3] = { vh[1] * t1[2] - vh[2] * t1[1], vh[2] * t1[0] - vh[0] * t1[2], vh[0] * t1[1] - vh[1] * t1[0] };
            for (int a = 0; a < NQ; a++)
                for (int b = 0; b < NQ; b++) {
                    double u1 = (a + 0.5) / NQ, u2 = (b + 0.5) / NQ;
                    double rr = sqrt(u1), phi = 2 * M_PI * u2;
                    double p1 = rr * cos(phi), p2 = rr * sin(phi);
                    double sm = 0.5 * (1.0 + vh[2]);
                    p2 = (1.0 - sm) * sqrt(fmax(0.0, 1.0 - p1 * p1)) + sm * p2;
                    double p3 = sqrt(fmax(0.0, 1.0 - p1 * p1 - p2 * p2));
                    double nh[3];
                    for (int q = 0; q < 3; q++) nh[q] = p1 * t1[q] + p2 * t2[q] + p3 * vh[q];
                    double m[3] = { alpha * nh[0], alpha * nh[1], fmax(1e-12, nh[2]) };
                    double ml = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
                    for (int q = 0; q < 3; q++) m[q] /= ml;
                    double c = wo[0] * m[0] + wo[1] * m[1] + wo[2] * m[2];
                    double wiz = 2.0 * c * m[2] - wo[2];
                    double w = 0.0;
                    if (c > 0.0 && wiz > 0.0)
                        w = (1.0 / (1.0 + lambda_ggx(mu, alpha) + lambda_ggx(wiz, alpha))) / g1o;
                    wgt[a * NQ + b] = w;
                    cosm[a * NQ + b] = c;
                }
            for (int k = 0; k < NS; k++) {
                double s = k * DS, n = (1 + s) / (1 - s), e = 0.0;
                if (k > 0)
                    for (int q = 0; q < NQ * NQ; q++)
                        if (wgt[q] > 0.0) e += wgt[q] * fresnel(n, cosm[q]);
                table[k][j][i] = e / (NQ * NQ);
            }
        }
    }
    for (int k = 0; k < NS; k++) {
        double s = k * DS, n = (1 + s) / (1 - s);
        for (int j = 0; j < NR; j++) {
            double e = 0.0;
            if (j == 0) {
                const int nq = 200000;
                for (int q = 0; q < nq && k > 0; q++) {
                    double mu = (q + 0.5) / nq;
                    e += 2.0 * fresnel(n, mu) * mu / nq;
                }
            } else {
                /* 2 int mu (e0 + (e1 - e0) (mu - m0)/h) over each segment [m0, m0 + h] */
                double h = 1.0 / (NMU - 1);
                for (int i = 0; i + 1 < NMU; i++) {
                    double m0 = i * h, e0 = table[k][j][i], e1 = table[k][j][i + 1];
                    e += 2.0 * (e0 * (m0 * h + 0.5 * h * h) + (e1 - e0) * (0.5 * m0 * h + h * h / 3.0));
                }
            }
            avg[k][j] = e;
        }
    }
    printf("/* Made by tools/gen_coat_albedo.c (make coat-albedo-table): do not edit. The directional\n"
           " * albedo E(mu) of the glTF base's coat reflection (spec_k = 1; GGX, height-correlated Smith,\n"
           " * unpolarized dielectric Fresnel) and its hemispherical average E_avg, on the grid\n"
           " * mu = i / (NMU - 1), r = sqrt(alpha) = j / (NR - 1), s = (n - 1)/(n + 1) = k DS;\n"
           " * gj_coat_e_table[(k NR + j) NMU + i], gj_coat_e_avg_table[k NR + j]\n"
           " * (read by kernels/materials/coat_albedo.h). */\n");
    printf("#ifndef GJ_MATERIALS_COAT_ALBEDO_TABLE_H\n#define GJ_MATERIALS_COAT_ALBEDO_TABLE_H\n\n");
    printf("#define GJ_COAT_E_NMU %d\n#define GJ_COAT_E_NR %d\n#define GJ_COAT_E_NS %d\n#define GJ_COAT_E_DS %.2ff\n\n",
           NMU, NR, NS, DS);
    printf("__constant float gj_coat_e_table[GJ_COAT_E_NS * GJ_COAT_E_NR * GJ_COAT_E_NMU] = {\n");
    for (int k = 0; k < NS; k++)
        for (int j = 0; j < NR; j++) {
            printf("    /* s %.2f r %.4f */", k * DS, (double)j / (NR - 1));
            for (int i = 0; i < NMU; i++) printf("%s%.7ef,", i % 6 == 0 ? "\n    " : " ", table[k][j][i]);
            printf("\n");
        }
    printf("};\n\n__constant float gj_coat_e_avg_table[GJ_COAT_E_NS * GJ_COAT_E_NR] = {\n");
    for (int k = 0; k < NS; k++) {
        printf("    /* s %.2f */", k * DS);
        for (int j = 0; j < NR; j++) printf("%s%.7ef,", j % 6 == 0 ? "\n    " : " ", avg[k][j]);
        printf("\n");
    }
    printf("};\n\n#endif\n");
    return 0;
}
