/*
 * rc_signal.c -- the recording SIGINT/SIGTERM handler (see rc_signal.h).
 */
#define _POSIX_C_SOURCE 200809L
#include "rc_signal.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

static volatile sig_atomic_t received = 0;

static void on_signal(int sig) {
  if (received == 0) {
    received = sig;
  }
}

rc_status rc_interrupt_install(rc_interrupt *h, rc_error *err) {
  rc_status status = RC_OK;
  memset(h, 0, sizeof *h);
  received = 0;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; /* writes in progress go on; the computation polls */
  if (sigaction(SIGINT, &sa, &h->old_int) != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "cannot install a SIGINT handler: %s", strerror(errno));
  }
  if (sigaction(SIGTERM, &sa, &h->old_term) != 0) {
    int e = errno;
    sigaction(SIGINT, &h->old_int, NULL);
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "cannot install a SIGTERM handler: %s", strerror(e));
  }
  h->installed = 1;
cleanup:
  return status;
}

void rc_interrupt_restore(rc_interrupt *h) {
  if (h == NULL || !h->installed) {
    return;
  }
  sigaction(SIGINT, &h->old_int, NULL);
  sigaction(SIGTERM, &h->old_term, NULL);
  h->installed = 0;
}

int rc_interrupt_signal(void) {
  return (int)received;
}

const char *rc_interrupt_name(int sig) {
  static char buf[32];
  if (sig == SIGINT) {
    return "SIGINT";
  }
  if (sig == SIGTERM) {
    return "SIGTERM";
  }
  snprintf(buf, sizeof buf, "signal %d", sig);
  return buf;
}
