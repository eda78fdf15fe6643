/*
 * rc_io.c -- atomic output files and whole-file reads (see rc_io.h).
 * The temporary file is `<path>.tmp.<pid>`, in the target's folder so that
 * rename(2) is atomic.
 */
#define _POSIX_C_SOURCE 200809L
#include "rc_io.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) {
    memcpy(d, s, n);
  }
  return d;
}

static void outfile_reset(rc_outfile *f) {
  free(f->path);
  free(f->tmp_path);
  f->fp = NULL;
  f->path = NULL;
  f->tmp_path = NULL;
}

rc_status rc_outfile_open(rc_outfile *f, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  f->fp = NULL;
  f->path = NULL;
  f->tmp_path = NULL;
  struct stat st;
  if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
    RC_FAIL(RC_ERR_IO, path, 0, "cannot write: '%s' is a directory", path);
  }
  size_t n = strlen(path) + 32;
  f->path = dup_str(path);
  f->tmp_path = malloc(n);
  RC_CHECK_ALLOC(f->path, strlen(path) + 1);
  RC_CHECK_ALLOC(f->tmp_path, n);
  snprintf(f->tmp_path, n, "%s.tmp.%ld", path, (long)getpid());
  f->fp = fopen(f->tmp_path, "wb");
  if (f->fp == NULL) {
    RC_FAIL(RC_ERR_IO, path, 0, "cannot write: %s", strerror(errno));
  }
cleanup:
  if (status != RC_OK) {
    outfile_reset(f);
  }
  return status;
}

rc_status rc_outfile_commit(rc_outfile *f, rc_error *err) {
  rc_status status = RC_OK;
  int bad = ferror(f->fp);
  if (fclose(f->fp) != 0) {
    bad = 1;
  }
  f->fp = NULL;
  if (bad) {
    remove(f->tmp_path);
    RC_FAIL(RC_ERR_IO, f->path, 0, "write failed: %s", strerror(errno));
  }
  if (rename(f->tmp_path, f->path) != 0) {
    int e = errno;
    remove(f->tmp_path);
    RC_FAIL(RC_ERR_IO, f->path, 0, "cannot rename into place: %s", strerror(e));
  }
cleanup:
  outfile_reset(f);
  return status;
}

void rc_outfile_abort(rc_outfile *f) {
  if (f->fp) {
    fclose(f->fp);
  }
  if (f->tmp_path) {
    remove(f->tmp_path);
  }
  outfile_reset(f);
}

rc_status rc_read_file(char **data, size_t *size, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  FILE *fp = NULL;
  char *buf = NULL;
  *data = NULL;
  if (size) {
    *size = 0;
  }
  struct stat st;
  if (stat(path, &st) != 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "cannot open: %s", strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "is a directory, not a file");
  }
  fp = fopen(path, "rb");
  if (fp == NULL) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "cannot open: %s", strerror(errno));
  }
  size_t cap = st.st_size > 0 ? (size_t)st.st_size + 1 : 4096, n = 0;
  buf = malloc(cap);
  RC_CHECK_ALLOC(buf, cap);
  for (;;) {
    if (n + 1 >= cap) {
      char *b = realloc(buf, cap * 2);
      RC_CHECK_ALLOC(b, cap * 2);
      buf = b;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - 1 - n, fp);
    n += got;
    if (got == 0) {
      break;
    }
  }
  if (ferror(fp)) {
    RC_FAIL(RC_ERR_IO, path, 0, "read failed: %s", strerror(errno));
  }
  buf[n] = '\0';
  *data = buf;
  buf = NULL;
  if (size) {
    *size = n;
  }
cleanup:
  if (fp) {
    fclose(fp);
  }
  free(buf);
  return status;
}
