/* outfile.c - output files that replace only what they own (see include/ddh/outfile.h):
 * a temporary beside the target renamed over it, devices and FIFOs written in place, and a
 * registry of temporaries that a signal handler can remove. */
#define _GNU_SOURCE
#include "internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---------- the registry of paths to remove on a signal ---------- */
/* each slot holds "f<path>" or "d<path>" (a folder), so that one atomic load gives both */
#define TRACK_SLOTS 256
static _Atomic(char *) track_slot[TRACK_SLOTS];

static void track_add(const char *path, int dir) {
  size_t n = strlen(path);
  char *copy = malloc(n + 2);
  if (!copy) {
    return; /* not remembered: only the signal clean-up misses it */
  }
  copy[0] = dir ? 'd' : 'f';
  memcpy(copy + 1, path, n + 1);
  for (int i = 0; i < TRACK_SLOTS; i++) {
    char *expected = NULL;
    if (atomic_compare_exchange_strong(&track_slot[i], &expected, copy)) {
      return;
    }
  }
  free(copy);
}

void ddh_outfile_track(const char *path, int dir) {
  if (path) {
    track_add(path, dir != 0);
  }
}

void ddh_outfile_forget(const char *path) {
  for (int i = 0; path && i < TRACK_SLOTS; i++) {
    char *p = atomic_load(&track_slot[i]);
    if (p && strcmp(p + 1, path) == 0 &&
        atomic_compare_exchange_strong(&track_slot[i], &p, NULL)) {
      free(p);
      return;
    }
  }
}

void ddh_outfile_cleanup(void) {
  for (int pass = 0; pass < 2; pass++) {
    for (int i = TRACK_SLOTS - 1; i >= 0; i--) {
      char *p = atomic_load(&track_slot[i]);
      if (p && p[0] == (pass ? 'd' : 'f')) {
        if (pass == 0) {
          unlink(p + 1);
        } else {
          rmdir(p + 1);
        }
      }
    }
  }
}

int ddh_same_file(const char *a, const char *b) {
  struct stat sa, sb;
  return a && b && stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

/* ---------- one output ---------- */
struct ddh_outfile {
  FILE *f;
  char *path;   /* as given */
  char *target; /* the file renamed over (a link's target), NULL when written in place */
  char *tmp;    /* the temporary, NULL when written in place */
  int is_stdout;
};

static void outfile_free(ddh_outfile *of) {
  if (of->tmp) {
    ddh_outfile_forget(of->tmp);
  }
  free(of->path);
  free(of->target);
  free(of->tmp);
  free(of);
}

/* PATH.tmp.XXXXXX created with mode 0666, so that the umask applies as to any new file
 * (mkstemp would make it 0600) */
static int make_temporary(const char *target, char **tmp_out) {
  size_t n = strlen(target) + 12;
  char *tmp = malloc(n);
  if (!tmp) {
    errno = ENOMEM;
    return -1;
  }
  static const char abc[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  static atomic_uint counter;
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  unsigned long long x = (unsigned long long)ts.tv_nsec ^ ((unsigned long long)getpid() << 20);
  for (int attempt = 0; attempt < 100; attempt++) {
    x = x * 6364136223846793005ull + 1442695040888963407ull + atomic_fetch_add(&counter, 1u);
    char suffix[7];
    unsigned long long y = x >> 16;
    for (int k = 0; k < 6; k++, y /= 62) {
      suffix[k] = abc[y % 62];
    }
    suffix[6] = 0;
    snprintf(tmp, n, "%s.tmp.%s", target, suffix);
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      track_add(tmp, 0);
      *tmp_out = tmp;
      return fd;
    }
    if (errno != EEXIST) {
      break;
    }
  }
  int e = errno;
  free(tmp);
  errno = e;
  return -1;
}

ddh_status ddh_outfile_open(const char *path, ddh_outfile **out, ddh_error *err) {
  *out = NULL;
  if (!path || !path[0]) {
    return ddh_fail(err, DDH_ERR_ARG, "an output file needs a name");
  }
  ddh_outfile *of = calloc(1, sizeof *of);
  if (!of || !(of->path = strdup(path))) {
    free(of);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  if (strcmp(path, "-") == 0) {
    of->f = stdout;
    of->is_stdout = 1;
    *out = of;
    return DDH_OK;
  }
  struct stat st;
  int fd = -1, exists = 1;
  mode_t keep_mode = 0;
  int replace = 0;
  if (lstat(path, &st) != 0) {
    if (errno != ENOENT) {
      ddh_status s = ddh_fail(err, DDH_ERR_IO, "%s: %s", path, strerror(errno));
      outfile_free(of);
      return s;
    }
    of->target = strdup(path); /* a new file */
    exists = 0;
  } else if (S_ISLNK(st.st_mode)) {
    /* write through the link: the file it points to is the target */
    of->target = realpath(path, NULL);
    if (!of->target || stat(of->target, &st) != 0) {
      ddh_status s = ddh_fail(err, DDH_ERR_IO,
                              "%s: a symbolic link to a missing file; not replaced", path);
      outfile_free(of);
      return s;
    }
  } else {
    of->target = strdup(path);
  }
  if (!of->target) {
    outfile_free(of);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  if (exists) {
    if (S_ISREG(st.st_mode)) {
      replace = 1;
      keep_mode = st.st_mode & 07777;
    } else if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      fd = open(of->target, O_WRONLY | O_CLOEXEC | (S_ISCHR(st.st_mode) ? O_TRUNC : 0));
      if (fd < 0) {
        ddh_status s = ddh_fail(err, DDH_ERR_IO, "%s: %s", path, strerror(errno));
        outfile_free(of);
        return s;
      }
    } else {
      ddh_status s = ddh_fail(err, DDH_ERR_IO, "%s: %s; an output is a file, a device or a FIFO",
                              path, S_ISDIR(st.st_mode) ? "is a folder" : "is not a file");
      outfile_free(of);
      return s;
    }
  }
  if (fd < 0) {
    fd = make_temporary(of->target, &of->tmp);
    if (fd < 0) {
      ddh_status s = ddh_fail(err, DDH_ERR_IO, "%s: cannot create the output file: %s", path,
                              strerror(errno));
      outfile_free(of);
      return s;
    }
    if (replace) {
      /* the replaced file keeps its permissions (and, for root, its owner) */
      if (fchmod(fd, keep_mode) != 0) {
        /* not ours to change: the new file has the umask's permissions */
      }
      if (geteuid() == 0 && fchown(fd, st.st_uid, st.st_gid) != 0) {
        /* the owner could not be kept; the file is root's */
      }
    }
  }
  of->f = fdopen(fd, "w");
  if (!of->f) {
    close(fd);
    if (of->tmp) {
      unlink(of->tmp);
    }
    outfile_free(of);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  *out = of;
  return DDH_OK;
}

FILE *ddh_outfile_stream(ddh_outfile *of) { return of->f; }
const char *ddh_outfile_path(const ddh_outfile *of) { return of->path; }

ddh_status ddh_outfile_commit(ddh_outfile *of, ddh_error *err) {
  /* every step runs, whatever the earlier ones said */
  bool bad = fflush(of->f) != 0;
  int e = bad ? errno : 0;
  bad = (ferror(of->f) != 0) || bad;
  if (!of->is_stdout) {
    if (fclose(of->f) != 0 && !bad) {
      bad = true;
      e = errno;
    }
  }
  ddh_status s = DDH_OK;
  if (!bad && of->tmp && rename(of->tmp, of->target) != 0) {
    bad = true;
    e = errno;
  }
  if (bad) {
    if (of->tmp) {
      unlink(of->tmp);
    }
    s = ddh_fail(err, DDH_ERR_IO, "%s: writing the output failed%s%s", of->path,
                 e ? ": " : "", e ? strerror(e) : "");
  }
  outfile_free(of);
  return s;
}

void ddh_outfile_abort(ddh_outfile *of) {
  if (!of) {
    return;
  }
  if (!of->is_stdout) {
    fclose(of->f);
  } else {
    fflush(of->f);
  }
  if (of->tmp) {
    unlink(of->tmp);
  }
  outfile_free(of);
}
