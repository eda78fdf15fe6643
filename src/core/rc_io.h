/*
 * rc_io.h -- output files written atomically: everything goes to a
 * temporary file next to the target, which is renamed over the target only
 * when complete.  A failed or abandoned write removes the temporary file
 * and leaves any existing target untouched.
 */
#ifndef RC_IO_H
#define RC_IO_H

#include <stdio.h>

#include "rc_error.h"

typedef struct rc_outfile {
  FILE *fp;       /* write here */
  char *path;     /* final path (owned) */
  char *tmp_path; /* temporary path (owned) */
} rc_outfile;

/* Open a temporary file for `path`. Failure: RC_ERR_IO (e.g. the folder does
 * not exist or `path` is a directory). */
rc_status rc_outfile_open(rc_outfile *f, const char *path, rc_error *err);

/* Flush, close and rename into place. On any failure the temporary file is
 * removed and RC_ERR_IO returned. The record is reset either way. */
rc_status rc_outfile_commit(rc_outfile *f, rc_error *err);

/* Close and remove the temporary file (no-op on a reset record). */
void rc_outfile_abort(rc_outfile *f);

/* Read a whole file into a NUL-terminated buffer (*data owned by caller).
 * Failure: RC_ERR_INPUT for a missing file or a directory (message names
 * it), RC_ERR_IO otherwise. */
rc_status rc_read_file(char **data, size_t *size, const char *path, rc_error *err);

#endif /* RC_IO_H */
