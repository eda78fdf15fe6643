/*
 * rc_error.c -- the status table and the error record (see rc_error.h).
 * The table is indexed by rc_status; its size is checked at compile time.
 */
#include "rc_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const status_text[RC_STATUS_COUNT] = {
    [RC_OK] = "success",
    [RC_ERR_INPUT] = "invalid input",
    [RC_ERR_USAGE] = "invalid command line",
    [RC_ERR_IO] = "input/output error",
    [RC_ERR_NOMEM] = "out of memory",
    [RC_ERR_LIMIT] = "size limit exceeded",
    [RC_ERR_NUMERIC] = "numerical failure",
    [RC_ERR_LIBRARY] = "library error",
    [RC_ERR_INTERNAL] = "internal error",
    [RC_ERR_INTERRUPTED] = "interrupted",
};

const char *rc_status_message(rc_status status) {
  if ((int)status < 0 || status >= RC_STATUS_COUNT) {
    return "unknown status";
  }
  return status_text[status];
}

int rc_status_exit_code(rc_status status) {
  switch (status) {
  case RC_OK:
    return 0;
  case RC_ERR_INPUT:
  case RC_ERR_USAGE:
  case RC_ERR_LIMIT:
    return 2;
  default:
    return 1;
  }
}

void rc_error_clear(rc_error *err) {
  if (err == NULL) {
    return;
  }
  err->status = RC_OK;
  err->file[0] = '\0';
  err->line = 0;
  err->message[0] = '\0';
}

rc_status rc_error_set(rc_error *err, rc_status status, const char *file, long line,
                       const char *fmt, ...) {
  if (err == NULL || err->status != RC_OK) {
    return status;
  }
  err->status = status;
  snprintf(err->file, sizeof err->file, "%s", file ? file : "");
  err->line = line;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
  return status;
}

void rc_error_format(char *buf, size_t n, const rc_error *err) {
  if (n == 0) {
    return;
  }
  const char *msg = err->message[0] ? err->message : rc_status_message(err->status);
  if (err->file[0]) {
    snprintf(buf, n, "%s:%ld: %s", err->file, err->line, msg);
  } else {
    snprintf(buf, n, "recoil: %s", msg);
  }
}
