/* The fuzz targets' one helper: the loaders take paths, so each input is written to a file of
 * the process's own temporary folder (made once, removed at exit) and loaded from there. */
#ifndef GJ_FUZZ_FILE_H
#define GJ_FUZZ_FILE_H

#include <stddef.h>
#include <stdint.h>

/* Writes data to "<the process's temporary folder>/<name>" and returns that path (a static
 * buffer), or NULL when it cannot be written. */
const char *gj_fuzz_write(const char *name, const uint8_t *data, size_t size);

#endif
