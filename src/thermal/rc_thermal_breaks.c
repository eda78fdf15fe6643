/*
 * rc_thermal_breaks.c -- the breakpoints of a transient: the times at which
 * the heat balance (Eq. H8) is not smooth in t (see rc_thermal_breakpoints in
 * rc_thermal.h and docs/theory.md, Eq. T8b).
 *
 * Sources today: the points of the piecewise-linear <power> schedules
 * (Eq. 19: W_base has a kink or, for two close points, a near-step at
 * each; the decay factor 2^(-t / T) and the terms of Eq. 19b are smooth).
 * Only parts whose power enters the balance count: free parts with facets
 * of positive area (a fixed part's power is never used).  A future event
 * that switches the balance (a heater thermostat, a louver) adds its
 * times in collect() below, and every transient then stops at them.
 */
#include <math.h>
#include <stdlib.h>

#include "rc_thermal.h"
#include "../core/rc_alloc.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The candidate times in (t0, t1] into out (NULL: count only). */
static size_t collect(const rc_thermal *th, double t0, double t1, double *out) {
  size_t n = 0;
  for (size_t p = 0; p < th->npart; p++) {
    const rc_scene_part *pt = &th->scene->parts[p];
    if (!isnan(pt->temperature) || !(th->part_area[p] > 0.0)) {
      continue;
    }
    for (size_t i = 0; i < pt->nschedule; i++) {
      double t = pt->schedule[i].time;
      if (t > t0 && t <= t1) {
        if (out != NULL) {
          out[n] = t;
        }
        n++;
      }
    }
  }
  return n;
}

rc_status rc_thermal_breakpoints(const rc_thermal *th, double t0, double t1, double **out,
                                 size_t *n, rc_error *err) {
  rc_status status = RC_OK;
  double *b = NULL;
  *out = NULL;
  *n = 0;
  size_t cnt = collect(th, t0, t1, NULL);
  if (cnt == 0) {
    goto cleanup;
  }
  b = rc_malloc(cnt * sizeof *b);
  RC_CHECK_ALLOC(b, cnt * sizeof *b);
  collect(th, t0, t1, b);
  qsort(b, cnt, sizeof *b, cmp_double);
  size_t m = 0;
  for (size_t i = 0; i < cnt; i++) {
    if (m == 0 || b[i] != b[m - 1]) {
      b[m++] = b[i];
    }
  }
  *out = b;
  *n = m;
  b = NULL;
cleanup:
  rc_free(b);
  return status;
}
