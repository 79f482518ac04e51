/* Writes kernels/materials/glass_albedo_table.h: the directional albedo E(mu) of a rough dielectric
 * interface, reflection and refraction together (kernels/materials/dielectric.h, single scattering on
 * the GGX microsurface), from the side of index n_o onto the relative index eta = n_x / n_o (eta > 1:
 * into the denser medium; eta < 1: out of it, with total internal reflection), in flux units (the
 * level a lossless interface leaves invisible is 1):
 *
 *   E(mu) = E_{m ~ D_wo}[ F(wo.m) G2(wo, wr) / G1(wo) [wr above] + (1 - F) G2(wo, wt) / G1(wo) [wt below] ]
 *
 * with the GGX D, the height-correlated Smith G2 and the visible-normal sampling of
 * kernels/materials/ggx.h (Heitz 2018), F the unpolarized Fresnel reflectance. 1 - E is what single
 * scattering loses (the microsurface's inter-reflections). Written per lobe as its efficiency: the
 * reflected albedo E_r over P_r = E_m[F] and the refracted one E_t over 1 - P_r; a volume's interface
 * divides each lobe by its efficiency (albedo scaling, materials/glass_albedo.h), so that it conserves
 * energy whatever share of the light KHR_materials_specular moves between the two. Midpoint rule on an
 * NQ x NQ grid of the sampling's (u1, u2) (measure-preserving; the integrand is continuous).
 *
 * Grid (linear interpolation in each coordinate, kernels/materials/glass_albedo.h):
 *   mu = i / (NMU - 1)   (0 evaluated at 1e-4)
 *   r  = j / (NR - 1)    r = sqrt(alpha), the glTF roughness (r = 0: smooth, E = 1)
 *   s  = k DS            s = (e - 1) / (e + 1), e = eta (side 0) or 1 / eta (side 1)
 *
 *   make glass-albedo-table   (about 10 s; deterministic) */
#include <math.h>
#include <stdint.h>
#include <string.h>
#include <stdio.h>

#define NMU 16
#define NR 16
#define NS 5
#define DS 0.1
#define NQ 192

/* Unpolarized Fresnel reflectance onto relative index eta at cos c; 1 on total internal reflection. */
static double fresnel(double eta, double c)
{
    double s2 = 1.0 - c * c, ct2 = 1.0 - s2 / (eta * eta);
    if (ct2 <= 0.0) return 1.0;
    double ct = sqrt(ct2);
    double rs = (c - eta * ct) / (c + eta * ct), rp = (eta * c - ct) / (eta * c + ct);
    return 0.5 * (rs * rs + rp * rp);
}

static double lambda_ggx(double z, double alpha)
{
    double c2 = z * z, s2 = fmax(0.0, 1.0 - c2);
    if (c2 <= 0.0) return INFINITY;
    return 0.5 * (sqrt(1.0 + alpha * alpha * s2 / c2) - 1.0);
}

static double table[2][NS][NR][NMU][2];

/* IEEE binary16 bits of v, rounded to nearest even (the table is read by vload_half: half the
 * __constant memory of floats, NVIDIA allowing 64 KiB for all a program's tables). */
static unsigned short half_bits(double v)
{
    float f = (float)v;
    uint32_t x;
    memcpy(&x, &f, sizeof x);
    uint32_t sign = (x >> 16) & 0x8000u, m = x & 0x7fffffu;
    int e = (int)((x >> 23) & 0xffu) - 127 + 15;
    if (e >= 31) return (unsigned short)(sign | 0x7c00u);
    if (e <= 0) {   /* subnormal: (m | 2^23) 2^(e - 14 - 23 + 23) in units of 2^-24 */
        if (e < -10) return (unsigned short)sign;
        m |= 0x800000u;
        int shift = 14 - e;
        uint32_t hm = m >> shift, rem = m & ((1u << shift) - 1u), half = 1u << (shift - 1);
        if (rem > half || (rem == half && (hm & 1u))) hm++;
        return (unsigned short)(sign | hm);
    }
    uint32_t h = sign | ((uint32_t)e << 10) | (m >> 13), rem = m & 0x1fffu;
    if (rem > 0x1000u || (rem == 0x1000u && (h & 1u))) h++;   /* a carry moves into the exponent, as it should */
    return (unsigned short)h;
}

int main(void)
{
    for (int j = 0; j < NR; j++) {
        double r = (double)j / (NR - 1), alpha = r * r;
        for (int i = 0; i < NMU; i++) {
            double mu = (double)i / (NMU - 1);
            if (j == 0) {
                for (int side = 0; side < 2; side++)
                    for (int k = 0; k < NS; k++) table[side][k][j][i][0] = table[side][k][j][i][1] = 1.0;
                continue;
            }
            if (mu < 1e-4) mu = 1e-4;
            double wo[3] = {sqrt(1.0 - mu * mu), 0.0, mu};
            double lo = lambda_ggx(mu, alpha), g1o = 1.0 / (1.0 + lo);
            double vh[3] = {alpha * wo[0], alpha * wo[1], wo[2]};
            double l = sqrt(vh[0] * vh[0] + vh[1] * vh[1] + vh[2] * vh[2]);
            for (int q = 0; q < 3; q++) vh[q] /= l;
            double lensq = vh[0] * vh[0] + vh[1] * vh[1];
            double t1[3] = {1, 0, 0};
            if (lensq > 0) { t1[0] = -vh[1] / sqrt(lensq); t1[1] = vh[0] / sqrt(lensq); t1[2] = 0; }
            double t2[3] = {vh[1] * t1[2] - vh[2] * t1[1], vh[2] * t1[0] - vh[0] * t1[2], vh[0] * t1[1] - vh[1] * t1[0]};
            double acc[2][NS][3] = {{{0}}};   /* reflected, refracted albedo; the Fresnel reflectance's mean */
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
                    double m[3] = {alpha * nh[0], alpha * nh[1], fmax(1e-12, nh[2])};
                    double ml = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
                    for (int q = 0; q < 3; q++) m[q] /= ml;
                    double c = wo[0] * m[0] + wo[1] * m[1] + wo[2] * m[2];
                    if (!(c > 0.0)) continue;
                    double wrz = 2.0 * c * m[2] - wo[2];
                    double gr = wrz > 0.0 ? (1.0 / (1.0 + lo + lambda_ggx(wrz, alpha))) / g1o : 0.0;
                    for (int side = 0; side < 2; side++)
                        for (int k = 0; k < NS; k++) {
                            double s = k * DS, e = (1 + s) / (1 - s), eta = side ? 1.0 / e : e;
                            double f = fresnel(eta, c), vt = 0.0;
                            if (f < 1.0) {   /* refraction: wt = -wo / eta + (c / eta - ct) m */
                                double ie = 1.0 / eta, ct = sqrt(fmax(0.0, 1.0 - ie * ie * (1.0 - c * c)));
                                double wtz = -ie * wo[2] + (ie * c - ct) * m[2];
                                if (wtz < 0.0) vt = (1.0 - f) * (1.0 / (1.0 + lo + lambda_ggx(wtz, alpha))) / g1o;
                            }
                            acc[side][k][0] += f * gr;
                            acc[side][k][1] += vt;
                            acc[side][k][2] += f;
                        }
                }
            /* each lobe's efficiency: its albedo over the share of the light the Fresnel gives it (1 where
               the share vanishes: total internal reflection leaves no refraction) */
            for (int side = 0; side < 2; side++)
                for (int k = 0; k < NS; k++) {
                    double nq = (double)NQ * NQ, pr = acc[side][k][2] / nq;
                    table[side][k][j][i][0] = pr > 1e-9 ? acc[side][k][0] / nq / pr : 1.0;
                    table[side][k][j][i][1] = 1.0 - pr > 1e-9 ? acc[side][k][1] / nq / (1.0 - pr) : 1.0;
                }
        }
    }
    printf("/* Made by tools/gen_glass_albedo.c (make glass-albedo-table): do not edit. The directional\n"
           " * albedo E(mu) of a rough dielectric interface, reflection plus refraction (GGX, height-correlated\n"
           " * Smith, unpolarized Fresnel; flux units), on the grid mu = i / (NMU - 1), r = sqrt(alpha) =\n"
           " * j / (NR - 1), s = (e - 1)/(e + 1) = k DS with e = eta (side 0, into the denser side) or 1 / eta\n"
           " * (side 1); each lobe's efficiency (its albedo over its Fresnel share), reflection (lobe 0) and\n"
           " * refraction (lobe 1), stored as its loss 1 - E in IEEE half bits (read by vload_half; 1e-3 of the\n"
           " * loss): gj_glass_loss_table[(((lobe 2 + side) NS + k) NR + j) NMU + i] (kernels/materials/glass_albedo.h). */\n");
    printf("#ifndef GJ_MATERIALS_GLASS_ALBEDO_TABLE_H\n#define GJ_MATERIALS_GLASS_ALBEDO_TABLE_H\n\n");
    printf("#define GJ_GLASS_E_NMU %d\n#define GJ_GLASS_E_NR %d\n#define GJ_GLASS_E_NS %d\n#define GJ_GLASS_E_DS %.2ff\n\n",
           NMU, NR, NS, DS);
    printf("__constant ushort gj_glass_loss_table[2 * 2 * GJ_GLASS_E_NS * GJ_GLASS_E_NR * GJ_GLASS_E_NMU] = {\n");
    for (int lobe = 0; lobe < 2; lobe++)
        for (int side = 0; side < 2; side++)
            for (int k = 0; k < NS; k++)
                for (int j = 0; j < NR; j++) {
                    printf("    /* %s side %d s %.2f r %.4f */", lobe ? "refraction" : "reflection", side, k * DS,
                           (double)j / (NR - 1));
                    for (int i = 0; i < NMU; i++)
                        printf("%s0x%04x,", i % 8 == 0 ? "\n    " : " ", half_bits(1.0 - table[side][k][j][i][lobe]));
                    printf("\n");
                }
    printf("};\n\n");
    /* the power-law interpolation in r between nodes j and j + 1 (materials/glass_albedo.h): its exponent
       log2(x / j) / log2((j + 1) / j) at x = r (NR - 1), the divisor's reciprocal per node */
    printf("/* 1 / log2((j + 1) / j) per roughness node j >= 1 (0 at j = 0, where the interpolation is r^4): the\n"
           " * exponent of the power-law interpolation between nodes j and j + 1 is log2(x / j) times it. */\n");
    printf("__constant float gj_glass_e_inv_log2_step[GJ_GLASS_E_NR] = {");
    for (int j = 0; j < NR; j++)
        printf("%s%.9ef,", j % 4 == 0 ? "\n    " : " ", j == 0 ? 0.0 : (double)(float)(1.0 / log2((j + 1.0) / j)));
    printf("\n};\n\n#endif\n");
    return 0;
}
