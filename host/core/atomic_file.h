/* Replacing a file all at once: the new content goes to a temporary file in the same folder,
 * is flushed to disk (fsync) and renamed over the old one, so that a crash, a full disk or a
 * failed write leaves the old file whole and no temporary behind. A path that exists and is
 * not a regular file (/dev/null, a FIFO) is written in place. */
#ifndef GJ_CORE_ATOMIC_FILE_H
#define GJ_CORE_ATOMIC_FILE_H

#include <stddef.h>

typedef struct gj_atomic_file {
    char path[4096];    /* the file to replace */
    char tmp[4096];     /* where to write: a new temporary file, or path itself (in place) */
    int in_place;
} gj_atomic_file;

/* Creates the temporary file (empty, mode 0666 less the umask) and fills a. Returns 0, or
 * non-zero with a message naming the path. */
int gj_atomic_begin(gj_atomic_file *a, const char *path, char *err, size_t errlen);

/* fsync and rename over a->path (and fsync the folder). Returns 0, or non-zero with a message;
 * the temporary file is removed either way. */
int gj_atomic_commit(gj_atomic_file *a, char *err, size_t errlen);

/* Removes the temporary file: the old file stays as it was. */
void gj_atomic_abort(gj_atomic_file *a);

/* The whole of it: replaces path with n bytes of data. Returns 0, or non-zero with a message. */
int gj_atomic_write_bytes(const char *path, const void *data, size_t n, char *err, size_t errlen);

#endif
