/* Film reduction on a thread of its own (see film_feed.h). */
#include "render/film_feed.h"


static void add_pass(gj_film_feed *f)
{
    if (f->on_samples) f->on_samples(f->samples, f->n, f->user);
    gj_film_add_samples_threads(f->film, f->samples, f->n, f->threads);
    if (f->spectral) gj_spectral_film_add_samples(f->spectral, f->samples, f->n);
}

static void *feed_thread(void *arg)
{
    add_pass(arg);
    return NULL;
}

void gj_film_feed_init(gj_film_feed *f, gj_film *film, gj_spectral_film *spectral,
                       void (*on_samples)(const gj_spectral_sample *, size_t, void *), void *user, int threads)
{
    f->threads = threads;
    f->film = film;
    f->spectral = spectral;
    f->on_samples = on_samples;
    f->user = user;
    f->samples = NULL;
    f->n = 0;
    f->busy = 0;
}

void gj_film_feed_wait(gj_film_feed *f)
{
    if (!f->busy) return;
    pthread_join(f->thread, NULL);
    f->busy = 0;
}

void gj_film_feed_start(gj_film_feed *f, const gj_spectral_sample *samples, size_t n)
{
    gj_film_feed_wait(f);
    f->samples = samples;
    f->n = n;
    if (pthread_create(&f->thread, NULL, feed_thread, f) == 0)
        f->busy = 1;
    else
        add_pass(f); /* no thread: the same work, here */
}
