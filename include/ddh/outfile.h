/* outfile.h - writing an output file without destroying what the writer does not own.
 *
 * Every ddh writer (CSV, JSON, figures, reports, FMUs) goes through this. What happens
 * depends on what PATH is when the file is opened:
 *   - nothing, or a regular file: the output goes to PATH.tmp.XXXXXX in the same folder and
 *     replaces PATH on commit, so a failed or interrupted run leaves PATH as it was. A new
 *     file honours the umask; a replaced file keeps its permissions.
 *   - a symbolic link: the same, for the file the link points to; the link stays a link.
 *     A link to nothing is refused.
 *   - "-": standard output.
 *   - a character device or a FIFO (/dev/null, /dev/full, a pipe): written in place, and a
 *     write error (ENOSPC of /dev/full) fails the commit.
 *   - a folder, a block device, a socket: refused.
 * Temporaries in flight are remembered, so that ddh_outfile_cleanup() (async-signal-safe)
 * can remove them from a SIGINT/SIGTERM handler. */
#ifndef DDH_OUTFILE_H
#define DDH_OUTFILE_H

#include "ddh/ddh.h"
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif
#pragma GCC visibility push(default)

typedef struct ddh_outfile ddh_outfile;

/* Open PATH for one whole output. Nothing under PATH changes before commit. */
ddh_status ddh_outfile_open(const char *path, ddh_outfile **out, ddh_error *err);
/* The stream to write (owned by the outfile). */
FILE *ddh_outfile_stream(ddh_outfile *of);
/* The path as given. */
const char *ddh_outfile_path(const ddh_outfile *of);
/* Flush, check every write, and put the file in place; frees of. On failure PATH is left
 * as it was (a device may have taken part of the output). */
ddh_status ddh_outfile_commit(ddh_outfile *of, ddh_error *err);
/* Drop the output (the temporary is removed); frees of. NULL is a no-op. */
void ddh_outfile_abort(ddh_outfile *of);

/* Remember a path (a file, or a folder when dir != 0) that ddh_outfile_cleanup() removes;
 * ddh_outfile_forget() forgets it again. For scratch files a caller makes itself. */
void ddh_outfile_track(const char *path, int dir);
void ddh_outfile_forget(const char *path);
/* Remove every temporary in flight and every tracked path (files first, then folders).
 * Async-signal-safe: meant for a signal handler, which then re-raises the signal. */
void ddh_outfile_cleanup(void);

/* Nonzero if a and b name the same existing file (device and inode). */
int ddh_same_file(const char *a, const char *b);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif
#endif
