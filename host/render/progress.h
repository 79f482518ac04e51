/* Progress of a render on stderr: a bar on a terminal (redrawn in place), whole lines every
 * 10 s elsewhere (logs). */
#ifndef GJ_RENDER_PROGRESS_H
#define GJ_RENDER_PROGRESS_H

typedef struct gj_progress {
    int lines;                /* 1: not a terminal: whole lines, seldom */
    double last;              /* when it was last printed (seconds) */
} gj_progress;

/* [bar] percent, samples per pixel done/total, Msamples/s, ETA (or the time taken when final). */
void gj_progress_print(const gj_progress *p, double done, double total, double pixels, double rate, double elapsed,
                       int final);

#endif
