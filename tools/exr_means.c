/* exr_means A.exr B.exr [NAME]: compares the per-channel means of the R, G and B channels of
 * two renders of one scene made on two devices (the cross-implementation check,
 * tests/cross_implementation.sh). Per channel it prints both means, their relative difference
 * and the standard error of the difference, sqrt(var_a + var_b) / sqrt(N) with var the
 * variance over the N pixels (an upper bound on the Monte Carlo error: the pixel variance also
 * holds the image's own contrast). A channel agrees when |a - b| <= 0.5% of the mean or
 * <= 4 standard errors. Exit 0 when all three agree, 1 when one does not, 2 on a read error
 * or different sizes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "image/exr.h"

int main(int argc, char **argv)
{
    if (argc != 3 && argc != 4) {
        fprintf(stderr, "usage: exr_means A.exr B.exr [NAME]\n");
        return 2;
    }
    const char *names[3] = { "R", "G", "B" };
    char err[1024];
    int wa, ha, wb, hb;
    float *a = NULL, *b = NULL;
    if (gj_exr_read_channels(argv[1], names, 3, &wa, &ha, &a, err, sizeof err) ||
        gj_exr_read_channels(argv[2], names, 3, &wb, &hb, &b, err, sizeof err)) {
        fprintf(stderr, "exr_means: %s\n", err);
        free(a);
        return 2;
    }
    if (wa != wb || ha != hb) {
        fprintf(stderr, "exr_means: sizes differ: %dx%d (%s) and %dx%d (%s)\n", wa, ha, argv[1], wb, hb, argv[2]);
        free(a);
        free(b);
        return 2;
    }
    size_t n = (size_t)wa * ha;
    int agree = 1;
    printf("%-28s", argc == 4 ? argv[3] : argv[1]);
    for (int c = 0; c < 3; c++) {
        double sa = 0, sb = 0, qa = 0, qb = 0;
        for (size_t i = 0; i < n; i++) {
            double x = a[3 * i + c], y = b[3 * i + c];
            sa += x; qa += x * x;
            sb += y; qb += y * y;
        }
        double ma = sa / n, mb = sb / n;
        double va = fmax(qa / n - ma * ma, 0.0), vb = fmax(qb / n - mb * mb, 0.0);
        double se = sqrt((va + vb) / n), d = fabs(ma - mb), m = 0.5 * (fabs(ma) + fabs(mb));
        int ok = d <= 0.005 * m || d <= 4.0 * se;
        agree &= ok;
        printf("  %s %.6g vs %.6g (%+.1e, %.2f SE)%s", names[c], ma, mb, m > 0 ? (mb - ma) / m : 0.0,
               se > 0 ? d / se : 0.0, ok ? "" : " DISAGREE");
    }
    printf("\n");
    free(a);
    free(b);
    return agree ? 0 : 1;
}
