/*
 * fuzz_common.h -- helpers shared by the libFuzzer harnesses of tests/fuzz
 * (see tests/fuzz/meson.build and scripts/fuzz).
 *
 * Every harness checks, besides the sanitizers, the contract of the reader
 * it drives: a failure is reported as a status other than RC_ERR_INTERNAL
 * (a broken invariant is a bug, whatever the input) with a non-empty
 * message.  A violated check aborts, which libFuzzer records as a crash.
 * With RECOIL_FUZZ_VERBOSE set, every refusal is printed (to see how far
 * the seeds get: fuzz_NAME FILE...).
 *
 * Readers that take a path get the input through a file in a private
 * folder made once per process (fuzz_dir: under $TMPDIR, else /dev/shm,
 * else /tmp), removed at exit.
 */
#ifndef RC_FUZZ_COMMON_H
#define RC_FUZZ_COMMON_H

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/rc_error.h"

/* Abort with a message unless cond holds (a finding, not bad input). */
#define FUZZ_ASSERT(cond, ...)                                                                     \
  do {                                                                                             \
    if (!(cond)) {                                                                                 \
      fprintf(stderr, "fuzz check failed: %s (%s:%d): ", #cond, __FILE__, __LINE__);               \
      fprintf(stderr, __VA_ARGS__);                                                                \
      fputc('\n', stderr);                                                                         \
      abort();                                                                                     \
    }                                                                                              \
  } while (0)

/* The contract of a failed read: a status for bad input or resources, never
 * RC_ERR_INTERNAL, and a message. */
static inline void fuzz_check_failure(rc_status st, const rc_error *err) {
  static int verbose = -1; /* RECOIL_FUZZ_VERBOSE=1: print why inputs are refused */
  if (verbose < 0) {
    verbose = getenv("RECOIL_FUZZ_VERBOSE") != NULL;
  }
  if (verbose) {
    fprintf(stderr, "refused (%d): %s:%ld: %s\n", (int)st, err->file, err->line, err->message);
  }
  FUZZ_ASSERT(st != RC_ERR_INTERNAL, "internal error on input: %s:%ld: %s", err->file, err->line,
              err->message);
  FUZZ_ASSERT(err->message[0] != '\0', "status %d without a message", (int)st);
}

static char fuzz_dir_path[256];

/* atexit: remove the files of the private folder, then the folder. */
static void fuzz_dir_remove(void) {
  DIR *d = fuzz_dir_path[0] ? opendir(fuzz_dir_path) : NULL;
  if (d == NULL) {
    return;
  }
  char path[512];
  for (struct dirent *e = readdir(d); e; e = readdir(d)) {
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
      snprintf(path, sizeof path, "%s/%s", fuzz_dir_path, e->d_name);
      unlink(path);
    }
  }
  closedir(d);
  rmdir(fuzz_dir_path);
}

/* The process's private folder (created on first use). */
static inline const char *fuzz_dir(void) {
  if (fuzz_dir_path[0] == '\0') {
    const char *base = getenv("TMPDIR");
    if (base == NULL || access(base, W_OK) != 0) {
      base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    }
    snprintf(fuzz_dir_path, sizeof fuzz_dir_path, "%s/recoil-fuzz-XXXXXX", base);
    if (mkdtemp(fuzz_dir_path) == NULL) {
      perror("fuzz: mkdtemp");
      abort();
    }
    atexit(fuzz_dir_remove);
  }
  return fuzz_dir_path;
}

/* Write size bytes to fuzz_dir()/name; the path into path (cap bytes). */
static inline void fuzz_write(char *path, size_t cap, const char *name, const uint8_t *data,
                              size_t size) {
  snprintf(path, cap, "%s/%s", fuzz_dir(), name);
  FILE *fp = fopen(path, "wb");
  FUZZ_ASSERT(fp != NULL, "cannot write %s", path);
  FUZZ_ASSERT(size == 0 || fwrite(data, 1, size, fp) == size, "short write to %s", path);
  FUZZ_ASSERT(fclose(fp) == 0, "cannot close %s", path);
}

#endif /* RC_FUZZ_COMMON_H */
