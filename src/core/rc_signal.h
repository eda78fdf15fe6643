/*
 * rc_signal.h -- SIGINT and SIGTERM as a request to stop cleanly.
 *
 * A long computation that writes its outputs as it goes (a transient's VTU
 * frames) installs these handlers around the part that can be
 * interrupted: the handler only records the signal (an async-signal-safe
 * store of a volatile sig_atomic_t; repeated signals are absorbed), and
 * the computation polls rc_interrupt_signal() at safe points (rc_thermal:
 * every right-hand side and output of a transient), stops there with
 * RC_ERR_INTERRUPTED and leaves its outputs complete for what was done.
 * Outside an install the default actions apply (the process ends at once,
 * which is safe as long as nothing has been written yet).
 *
 * Data: the signal number lives in one process-wide variable; the saved
 * dispositions in the caller's rc_interrupt.  Not for two overlapping
 * installs.
 */
#ifndef RC_SIGNAL_H
#define RC_SIGNAL_H

#include <signal.h>

#include "rc_error.h"

typedef struct rc_interrupt {
  struct sigaction old_int, old_term; /* the dispositions replaced */
  int installed;
} rc_interrupt;

/* Clear the recorded signal and install the recording handler for SIGINT
 * and SIGTERM.  Failure: RC_ERR_LIBRARY (sigaction), nothing installed. */
RC_NODISCARD rc_status rc_interrupt_install(rc_interrupt *h, rc_error *err);

/* Put the saved dispositions back (no-op when not installed).  The
 * recorded signal is kept for the caller to read. */
void rc_interrupt_restore(rc_interrupt *h);

/* The signal received since the last install (SIGINT or SIGTERM), or 0. */
int rc_interrupt_signal(void);

/* "SIGINT", "SIGTERM" or "signal N" (static storage). */
const char *rc_interrupt_name(int sig);

#endif /* RC_SIGNAL_H */
