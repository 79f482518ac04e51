/* The film's reduction of a pass's samples on a thread of its own, while the device renders
 * the next pass. The film was filled between passes with the device idle: on glass_metal at
 * 256x256 on PoCL, 5.6% of a render's time went on reading the samples back and adding them
 * (19 ns a sample, bench/chroma.md), and on a GPU rendering tens of Msamples/s a serial
 * reduction at that rate would leave the device idle half of the time. Passes enter the film
 * one at a time, in their order, so its double sums add in the same order as before and every
 * image is the same bit for bit. */
#ifndef GJ_RENDER_FILM_FEED_H
#define GJ_RENDER_FILM_FEED_H

#include <pthread.h>
#include <stddef.h>

#include "film/film.h"
#include "film/spectral_film.h"
#include "kernels/spectral/sample.h"

typedef struct gj_film_feed {
    gj_film *film;
    gj_spectral_film *spectral;                                       /* or NULL */
    void (*on_samples)(const gj_spectral_sample *samples, size_t n, void *user); /* or NULL */
    void *user;
    int threads;                        /* of the film's reduction (gj_film_add_samples_threads) */
    const gj_spectral_sample *samples;  /* the pass being added, while busy */
    size_t n;
    int busy;                           /* a thread is adding samples: join it before the next */
    pthread_t thread;
} gj_film_feed;

void gj_film_feed_init(gj_film_feed *f, gj_film *film, gj_spectral_film *spectral,
                       void (*on_samples)(const gj_spectral_sample *, size_t, void *), void *user, int threads);

/* Waits for the pass in flight, then starts adding these n samples (on_samples first, then
 * the film, then the spectral film) on a new thread; the caller leaves the buffer alone until
 * the next gj_film_feed_wait. Where no thread can be started, adds them before returning. */
void gj_film_feed_start(gj_film_feed *f, const gj_spectral_sample *samples, size_t n);

/* Returns when every sample handed over so far is in the film. */
void gj_film_feed_wait(gj_film_feed *f);

#endif
