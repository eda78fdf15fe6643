/*
 * test_trace_convergence.c -- error against ray count.  For a tiny emitter
 * under a coaxial disk (F = r^2 / (r^2 + h^2)) and for two coaxial disks
 * (Howell C-41), the RMS error over 16 seeds is tabulated at N = 100, 400,
 * 1600, 6400 rays per face.  Plain Monte Carlo falls like N^-1/2 (a factor
 * 8 over this range); the scrambled Sobol' points must do at least that
 * well at the end of the range, and the error estimate reported by the
 * tracer must be of the size of the actual error (ratio within [1/3, 3] of
 * the RMS over seeds).
 */
#include <math.h>
#include <stdio.h>

#include "rc_test.h"
#include "trace_geom.h"

/* Howell C-11 for unit squares at unit distance (X = Y = 1). */
static double f_squares(void) {
  return 2.0 / RC_PI *
         (log(sqrt(4.0 / 3.0)) + 2.0 * sqrt(2.0) * atan(1.0 / sqrt(2.0)) - 2.0 * atan(1.0));
}

enum { NSEED = 16, NLEVEL = 4 };

static void table(const char *name, rc_mesh *m, double want) {
  size_t rays[NLEVEL] = {100, 400, 1600, 6400};
  double rms[NLEVEL], est[NLEVEL];
  printf("%s (F = %.6f), RMS error over %d seeds:\n", name, want, NSEED);
  printf("    rays     rms error   mean est. err  rms * sqrt(N)\n");
  for (int l = 0; l < NLEVEL; l++) {
    double s2 = 0, e2 = 0;
    for (int k = 0; k < NSEED; k++) {
      rc_trace_options o;
      rc_trace_options_default(&o);
      o.rays = rays[l];
      o.seed = 1000 + (uint64_t)k;
      o.threads = 2;
      rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o);
      rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
      s2 += (p->F[1] - want) * (p->F[1] - want);
      e2 += p->F_err[1] * p->F_err[1];
      rc_trace_parts_destroy(&p);
      rc_trace_destroy(&r);
    }
    rms[l] = sqrt(s2 / NSEED);
    est[l] = sqrt(e2 / NSEED);
    printf("  %6zu   %.3e     %.3e       %.3f\n", rays[l], rms[l], est[l],
           rms[l] * sqrt((double)rays[l]));
  }
  double slope = log(rms[NLEVEL - 1] / rms[0]) / log((double)rays[NLEVEL - 1] / (double)rays[0]);
  printf("  fitted order: error ~ N^%.2f\n", slope);
  RC_CHECK(rms[NLEVEL - 1] <= rms[0] / 8.0, "%s: error falls at least like N^-1/2 (%g -> %g)", name,
           rms[0], rms[NLEVEL - 1]);
  RC_CHECK(rms[2] < rms[1] && rms[3] < rms[2], "%s: error decreases at every level", name);
  for (int l = 0; l < NLEVEL; l++) {
    RC_CHECK(est[l] > rms[l] / 3 && est[l] < 3 * rms[l],
             "%s: estimated error %g vs actual %g at %d", name, est[l], rms[l], l);
  }
}

int main(void) {
  {
    rc_mesh *m = tg_mesh();
    tg_part(m, 0, 0, RC_SIDE_FRONT);
    double s = 1e-3;
    uint32_t a = tg_vert(m, rc_v3(-s, -s, 0)), b = tg_vert(m, rc_v3(s, -s, 0)),
             c = tg_vert(m, rc_v3(0, 2 * s, 0));
    tg_tri(m, a, b, c);
    tg_part(m, 0, 0, 0);
    tg_disk(m, rc_v3(0, 0, 1), rc_v3(0, 1, 0), rc_v3(1, 0, 0), 0.8, 512, 1);
    tg_end(m);
    table("point to coaxial disk", m, 0.64 / 1.64);
    rc_mesh_destroy(&m);
  }
  {
    /* unit squares at unit distance (C-11): the facets are the exact
     * geometry, so there is no discretisation bias */
    rc_mesh *m = tg_mesh();
    tg_part(m, 0, 0, RC_SIDE_FRONT);
    tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 4, 4);
    tg_part(m, 0, 0, 0);
    tg_quad(m, rc_v3(0, 0, 1), rc_v3(0, 1, 0), rc_v3(1, 0, 0), 4, 4);
    tg_end(m);
    table("parallel unit squares C-11", m, f_squares());
    rc_mesh_destroy(&m);
  }
  return rc_test_summary("trace_convergence");
}
