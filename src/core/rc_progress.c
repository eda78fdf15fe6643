/* rc_progress.c -- the progress bar on stderr (rc_progress.h). */
#include "rc_progress.h"

#include <math.h>
#include <stdio.h>
#include "rc_clock.h"

void rc_progress_bar(char bar[33], double fraction) {
  double f = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
  int fill = (int)(32.0 * f);
  for (int i = 0; i < 32; i++) {
    bar[i] = i < fill ? '#' : '.';
  }
  bar[32] = '\0';
}

void rc_progress_fmt_time(char *buf, size_t n, double s) {
  if (!isfinite(s) || s < 0) {
    snprintf(buf, n, "--");
  } else if (s < 60) {
    snprintf(buf, n, "%.0f s", s);
  } else if (s < 3600) {
    snprintf(buf, n, "%d:%02d", (int)(s / 60), (int)fmod(s, 60));
  } else {
    snprintf(buf, n, "%dh%02d", (int)(s / 3600), (int)fmod(s / 60, 60));
  }
}

void rc_progress_start(rc_progress *p, const char *label, int enabled) {
  p->label = label;
  p->enabled = enabled;
  p->drawn = 0;
  p->t_start = rc_clock_s();
  p->t_last = p->t_start - 1e9;
}

static void draw(rc_progress *p, double fraction, double t) {
  char bar[33], eta[32];
  rc_progress_bar(bar, fraction);
  double el = t - p->t_start;
  rc_progress_fmt_time(eta, sizeof eta,
                       fraction > 0.0 ? el * (1.0 - fraction) / fraction : (double)NAN);
  fprintf(stderr, "\r%s [%s] %5.1f %%  ETA %s\033[K", p->label, bar, 100.0 * fraction, eta);
  fflush(stderr);
  p->drawn = 1;
  p->t_last = t;
}

void rc_progress_update(void *vp, double fraction) {
  rc_progress *p = vp;
  if (!p->enabled) {
    return;
  }
  double t = rc_clock_s();
  if (t - p->t_last >= 0.2) {
    draw(p, fraction, t);
  }
}

void rc_progress_finish(rc_progress *p) {
  if (!p->enabled || !p->drawn) {
    return;
  }
  draw(p, 1.0, rc_clock_s());
  fprintf(stderr, "\n");
  fflush(stderr);
}
