/* Write-to-temporary, fsync, rename (see atomic_file.h). */
#include "core/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int gj_atomic_begin(gj_atomic_file *a, const char *path, char *err, size_t errlen)
{
    memset(a, 0, sizeof *a);
    if (snprintf(a->path, sizeof a->path, "%s", path) >= (int)sizeof a->path) {
        snprintf(err, errlen, "%.200s...: path too long", path);
        return 1;
    }
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        a->in_place = 1;
        snprintf(a->tmp, sizeof a->tmp, "%s", path);
        return 0;
    }
    const char *slash = strrchr(path, '/');
    int dir_len = slash ? (int)(slash - path + 1) : 0;
    if (snprintf(a->tmp, sizeof a->tmp, "%.*s.%s.tmp-XXXXXX", dir_len, path, path + dir_len) >= (int)sizeof a->tmp) {
        snprintf(err, errlen, "%.200s...: path too long", path);
        return 1;
    }
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create a temporary file in its folder: %s", path, strerror(errno));
        return 1;
    }
    mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask)) { /* mkstemp makes 0600 */
        snprintf(err, errlen, "%s: %s: %s", path, a->tmp, strerror(errno));
        close(fd);
        unlink(a->tmp);
        return 1;
    }
    close(fd);
    return 0;
}

static void fsync_folder(const char *path)
{
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, sizeof dir, ".");
    else snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        fsync(fd); /* best effort: the rename is done either way */
        close(fd);
    }
}

int gj_atomic_commit(gj_atomic_file *a, char *err, size_t errlen)
{
    if (a->in_place) return 0;
    int fd = open(a->tmp, O_WRONLY);
    if (fd < 0 || fsync(fd)) {
        snprintf(err, errlen, "%s: flushing %s to disk failed: %s", a->path, a->tmp, strerror(errno));
        if (fd >= 0) close(fd);
        unlink(a->tmp);
        return 1;
    }
    if (close(fd) || rename(a->tmp, a->path)) {
        snprintf(err, errlen, "%s: renaming %s over it failed: %s", a->path, a->tmp, strerror(errno));
        unlink(a->tmp);
        return 1;
    }
    fsync_folder(a->path);
    return 0;
}

void gj_atomic_abort(gj_atomic_file *a)
{
    if (!a->in_place) unlink(a->tmp);
}

int gj_atomic_write_bytes(const char *path, const void *data, size_t n, char *err, size_t errlen)
{
    gj_atomic_file a;
    if (gj_atomic_begin(&a, path, err, errlen)) return 1;
    FILE *f = fopen(a.tmp, "wb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open for writing: %s", a.tmp, strerror(errno));
        gj_atomic_abort(&a);
        return 1;
    }
    size_t wrote = fwrite(data, 1, n, f);
    int e = wrote == n ? 0 : errno;
    if (fflush(f) && !e) e = errno ? errno : EIO;
    if (fclose(f) && !e) e = errno ? errno : EIO;
    if (e) {
        snprintf(err, errlen, "%s: writing failed: %s", path, strerror(e));
        gj_atomic_abort(&a);
        return 1;
    }
    return gj_atomic_commit(&a, err, errlen);
}
