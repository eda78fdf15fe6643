/*
 * rc_clock.h -- the one monotonic clock of recoil: seconds since an
 * arbitrary origin, for timings, progress and rate limits only (never in a
 * result, so results do not depend on it).
 */
#ifndef RC_CLOCK_H
#define RC_CLOCK_H

#include <time.h>

/* Seconds on CLOCK_MONOTONIC (0 if the clock cannot be read). */
static inline double rc_clock_s(void) {
  struct timespec ts;
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
    return 0.0;
  }
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif /* RC_CLOCK_H */
