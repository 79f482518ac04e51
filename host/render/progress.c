/* Progress bar (see progress.h). */
#include "render/progress.h"

#include <math.h>
#include <stdio.h>

void gj_progress_print(const gj_progress *p, double done, double total, double pixels, double rate, double elapsed,
                       int final)
{
    const int W = 30;
    double f = total > 0 ? done / total : 1.0;
    if (f > 1.0) f = 1.0;
    int n = (int)(f * W);
    char bar[W + 1];
    for (int i = 0; i < W; i++) bar[i] = i < n ? '=' : (i == n ? '>' : ' ');
    bar[W] = 0;
    double eta = rate > 0 ? (total - done) / rate : 0.0;
    fprintf(stderr, "%s[%s] %5.1f%%  %.0f/%.0f spp  %.2f Msamples/s  %s %.1f s   ", p->lines ? "" : "\r", bar,
            100.0 * f, pixels > 0 ? floor(done / pixels) : 0.0, pixels > 0 ? total / pixels : 0.0, rate / 1e6,
            final ? "time" : "ETA", final ? elapsed : eta);
    if (final || p->lines) fputc('\n', stderr);
    fflush(stderr);
}
