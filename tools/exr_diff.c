/* exr_diff A.exr B.exr: compares every channel of two EXR files (as floats) and prints
 * "N of M values differ (K by more than 1e-3 relative), largest |a - b| X (channel C, relative R),
 * mean R G B a vs b" or "identical values".
 * Exit 0 when every value is bit for bit the same, 1 when any differs, 2 on a read error
 * or when the files do not have the same size and channels. Used by tools/check_images.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image/exr.h"

#define MAX_CHANNELS 64

static int split_channels(char *list, const char *names[MAX_CHANNELS])
{
    int n = 0;
    for (char *tok = strtok(list, ","); tok && n < MAX_CHANNELS; tok = strtok(NULL, ","))
        names[n++] = tok;
    return n;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: exr_diff A.exr B.exr\n");
        return 2;
    }
    char err[1024], list_a[4096], list_b[4096];
    int count_a, count_b;
    if (gj_exr_channel_list(argv[1], list_a, sizeof list_a, &count_a, err, sizeof err) ||
        gj_exr_channel_list(argv[2], list_b, sizeof list_b, &count_b, err, sizeof err)) {
        fprintf(stderr, "exr_diff: %s\n", err);
        return 2;
    }
    if (strcmp(list_a, list_b)) {
        printf("channels differ: %s | %s\n", list_a, list_b);
        return 2;
    }
    const char *names[MAX_CHANNELS];
    int n = split_channels(list_a, names);
    int wa, ha, wb, hb;
    float *a = NULL, *b = NULL;
    if (gj_exr_read_channels(argv[1], names, n, &wa, &ha, &a, err, sizeof err) ||
        gj_exr_read_channels(argv[2], names, n, &wb, &hb, &b, err, sizeof err)) {
        fprintf(stderr, "exr_diff: %s\n", err);
        free(a);
        return 2;
    }
    if (wa != wb || ha != hb) {
        printf("sizes differ: %dx%d | %dx%d\n", wa, ha, wb, hb);
        free(a);
        free(b);
        return 2;
    }
    size_t total = (size_t)wa * ha * n, differ = 0, large = 0, worst = 0;
    double worst_abs = 0.0, mean_a[3] = { 0, 0, 0 }, mean_b[3] = { 0, 0, 0 };
    for (size_t i = 0; i < total; i++) {
        const char *c = names[i % n];
        int rgb = !strcmp(c, "R") ? 0 : !strcmp(c, "G") ? 1 : !strcmp(c, "B") ? 2 : -1;
        if (rgb >= 0) { mean_a[rgb] += a[i]; mean_b[rgb] += b[i]; }
        if (memcmp(&a[i], &b[i], sizeof(float)) == 0) continue;
        differ++;
        double d = fabs((double)a[i] - (double)b[i]);
        if (d > 1e-3 * fmax(fabs((double)a[i]), fabs((double)b[i]))) large++;
        if (!(d <= worst_abs)) { worst_abs = d; worst = i; }
    }
    size_t pixels = (size_t)wa * ha;
    if (!differ) {
        printf("identical values\n");
    } else {
        double ref = fmax(fabs((double)a[worst]), fabs((double)b[worst]));
        printf("%zu of %zu values differ (%zu by more than 1e-3 relative), largest |a - b| %.3g (channel %s, "
               "relative %.3g); mean RGB %.6g %.6g %.6g vs %.6g %.6g %.6g\n",
               differ, total, large, worst_abs, names[worst % n], ref > 0.0 ? worst_abs / ref : 0.0,
               mean_a[0] / pixels, mean_a[1] / pixels, mean_a[2] / pixels, mean_b[0] / pixels, mean_b[1] / pixels,
               mean_b[2] / pixels);
    }
    free(a);
    free(b);
    return differ ? 1 : 0;
}
