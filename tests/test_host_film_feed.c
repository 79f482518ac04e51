/* The film feed (host/render/film_feed.h): passes added on a thread of their own give the
 * film the same double sums, bit for bit, as adding them in order on the caller's thread, and
 * the per-pass callback sees the passes in their order, each before the film has it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "film/film.h"
#include "render/film_feed.h"

#define W 7
#define H 5
#define PASS 3000
#define PASSES 4

static char err[512];

typedef struct calls {
    int count;
    size_t n[PASSES];
    const gj_spectral_sample *first[PASSES];
    uint64_t film_total[PASSES]; /* samples in the film when the callback ran */
    gj_film *film;
} calls;

static void on_pass(const gj_spectral_sample *s, size_t n, void *user)
{
    calls *c = user;
    if (c->count < PASSES) {
        c->n[c->count] = n;
        c->first[c->count] = s;
        c->film_total[c->count] = gj_film_total_samples(c->film);
    }
    c->count++;
}

static void fill(gj_spectral_sample *s, size_t n, unsigned seed)
{
    uint32_t x = seed * 2654435761u + 1u;
    for (size_t k = 0; k < n; k++) {
        x ^= x << 13; x ^= x >> 17; x ^= x << 5;
        s[k].pixel = (unsigned)(k % (W * H));
        s[k].lambda = 360.0f + (float)(x % 4700u) * 0.1f;
        for (int j = 0; j < 4; j++) s[k].stokes[j] = (float)((x >> (4 * j)) & 255u) / 64.0f - (j ? 2.0f : 0.0f);
    }
}

static void test_same_sums_in_order(void **state)
{
    (void)state;
    gj_spectral_sample *pass[PASSES];
    for (int p = 0; p < PASSES; p++) {
        pass[p] = malloc(PASS * sizeof *pass[p]);
        assert_non_null(pass[p]);
        fill(pass[p], PASS, (unsigned)p + 1u);
    }
    gj_film *serial = gj_film_create(W, H, err, sizeof err), *fed = gj_film_create(W, H, err, sizeof err);
    assert_non_null(serial);
    assert_non_null(fed);
    for (int p = 0; p < PASSES; p++) gj_film_add_samples(serial, pass[p], PASS);

    calls c = { 0 };
    c.film = fed;
    gj_film_feed feed;
    gj_film_feed_init(&feed, fed, NULL, on_pass, &c, 1);
    for (int p = 0; p < PASSES; p++) gj_film_feed_start(&feed, pass[p], PASS); /* each waits for the one before */
    gj_film_feed_wait(&feed);
    gj_film_feed_wait(&feed); /* nothing in flight: returns */

    uint32_t a[W * H * GJ_FILM_STATE_WORDS], b[W * H * GJ_FILM_STATE_WORDS];
    gj_film_export_words(serial, a);
    gj_film_export_words(fed, b);
    assert_memory_equal(a, b, sizeof a);
    assert_int_equal(gj_film_total_samples(fed), (uint64_t)PASSES * PASS);
    assert_int_equal(c.count, PASSES);
    for (int p = 0; p < PASSES; p++) {
        assert_int_equal(c.n[p], PASS);
        assert_ptr_equal(c.first[p], pass[p]);
        assert_int_equal(c.film_total[p], (uint64_t)p * PASS);
    }
    gj_film_destroy(serial);
    gj_film_destroy(fed);
    for (int p = 0; p < PASSES; p++) free(pass[p]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_sums_in_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
