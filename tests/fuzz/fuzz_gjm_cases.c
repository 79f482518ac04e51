/* libFuzzer target: `gjm eval`'s input, a case file in the reference format (gjm-reference/1),
 * parsed and checked by gjm_cases_load and written back by gjm_cases_write. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_file.h"
#include "tools/gjm/cases.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = gj_fuzz_write("cases.json", data, size);
    if (!path) return 0;
    gjm_case_file f;
    char err[1024], out[600];
    if (gjm_cases_load(path, &f, err, sizeof err) == 0) {
        double(*x)[9][2] = calloc((size_t)f.n + 1, sizeof *x);
        snprintf(out, sizeof out, "%s.out", path);
        if (x) gjm_cases_write(&f, (const double(*)[9][2])x, 0, out, err, sizeof err);
        free(x);
        gjm_cases_free(&f);
    }
    return 0;
}
