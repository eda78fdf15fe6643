/*
 * rc_progress.h -- the progress bar on stderr of long commands (study,
 * pointlike, compare): "\rLABEL [####....] 42.0 %  DETAIL  ETA 12 s".
 *
 * rc_progress_bar and rc_progress_fmt_time are the pieces (the study draws
 * its own line with them); rc_progress_update draws a whole line at most
 * every 0.2 s from the fraction done (its signature fits the progress
 * callbacks of rc_pl_options).  Not thread-safe: call from one thread.
 */
#ifndef RC_PROGRESS_H
#define RC_PROGRESS_H

#include <stddef.h>

/* The 32-character bar of fraction (clamped to [0, 1]), NUL-terminated. */
void rc_progress_bar(char bar[33], double fraction);

/* "--" (unknown), "12 s", "3:05" or "2h07" for s seconds. */
void rc_progress_fmt_time(char *buf, size_t n, double s);

typedef struct rc_progress {
  const char *label;
  int enabled;
  int drawn;
  double t_start, t_last;
} rc_progress;

/* Start a bar (enabled 0: every call does nothing). */
void rc_progress_start(rc_progress *p, const char *label, int enabled);

/* Draw fraction done (p: an rc_progress), at most every 0.2 s. */
void rc_progress_update(void *p, double fraction);

/* Draw 100 % and end the line, if anything was drawn. */
void rc_progress_finish(rc_progress *p);

#endif /* RC_PROGRESS_H */
