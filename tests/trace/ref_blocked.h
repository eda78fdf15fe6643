/*
 * ref_blocked.h -- the quadrature reference of the blocked squares (used by
 * test_trace_obstructed.c and test_trace_coverage.c): two directly opposed
 * unit squares, emitter [0,1]^2 at z = 0 and receiver [0,1]^2 at z = 1, with
 * a parallel blocking strip [bx0,bx1] x [by0,by1] half-way.  For each emitter
 * point p the visible part of the receiver is the receiver minus the
 * blocker's shadow (a rectangle, since the blocker is parallel: q is hidden
 * iff (p + q)/2 lies in the blocker), and the point-to-parallel-rectangle
 * factor is exact (corner formula, Howell B-3, by superposition); the outer
 * integral over p is composite Gauss-Legendre, split at the kinks of the
 * integrand.  Call gauss_legendre() once before quad_blocked().
 */
#ifndef REF_BLOCKED_H
#define REF_BLOCKED_H

#include <math.h>

#include "core/rc_vec.h"
#include "rc_test.h"

/* Howell B-3: differential area to a parallel rectangle a x b at distance c
 * with one corner above the element. */
static double f_corner(double a, double b, double c) {
  double A = a / c, B = b / c;
  return (A / sqrt(1 + A * A) * atan(B / sqrt(1 + A * A)) +
          B / sqrt(1 + B * B) * atan(A / sqrt(1 + B * B))) /
         (2 * RC_PI);
}

/* The corner formula extended oddly in both coordinates. */
static double g_corner(double x, double y, double c) {
  double sx = x < 0 ? -1.0 : 1.0, sy = y < 0 ? -1.0 : 1.0;
  return sx * sy * f_corner(fabs(x), fabs(y), c);
}

/* Point at the origin to the parallel rectangle [x0,x1] x [y0,y1] at c. */
static double f_point_rect(double x0, double x1, double y0, double y1, double c) {
  if (x1 <= x0 || y1 <= y0) {
    return 0.0;
  }
  return g_corner(x1, y1, c) - g_corner(x0, y1, c) - g_corner(x1, y0, c) + g_corner(x0, y0, c);
}

/* 20-point Gauss-Legendre nodes and weights on [-1, 1], computed by Newton
 * iteration on P_20. */
enum { NGL = 20 };
static double gl_x[NGL], gl_w[NGL];
static void gauss_legendre(void) {
  rc_test_gauss_legendre(NGL, gl_x, gl_w);
}

/* Blocked squares: emitter [0,1]^2 at z = 0, receiver [0,1]^2 at z = 1,
 * blocker [bx0,bx1] x [by0,by1] at z = 1/2. */
static const double bx0 = 0.25, bx1 = 0.75, by0 = -0.5, by1 = 0.5;

static double visible_factor(double px, double py) {
  double full = f_point_rect(-px, 1 - px, -py, 1 - py, 1.0);
  /* shadow: q with (p + q)/2 in the blocker, i.e. q in 2B - p */
  double sx0 = fmax(0.0, 2 * bx0 - px), sx1 = fmin(1.0, 2 * bx1 - px);
  double sy0 = fmax(0.0, 2 * by0 - py), sy1 = fmin(1.0, 2 * by1 - py);
  return full - f_point_rect(sx0 - px, sx1 - px, sy0 - py, sy1 - py, 1.0);
}

/* Composite Gauss-Legendre over [a, b] in px with `panels` panels, and
 * over [0,1] in py (kinks of the integrand: px = 2 bx0, 2 bx1 - 1, and
 * py = 2 by1 - 1, 2 by0 + 1 clipped to [0,1]). */
static double quad_blocked(void) {
  double xs[8] = {0, 2 * bx0, 2 * bx1 - 1, 1}, ys[8] = {0, 2 * by1 - 1, 2 * by0 + 1, 1};
  int nx = 4, ny = 4;
  /* sort and clip breakpoints */
  for (int pass = 0; pass < 2; pass++) {
    double *v = pass ? ys : xs;
    int n = pass ? ny : nx;
    for (int i = 0; i < n; i++) {
      v[i] = fmin(1.0, fmax(0.0, v[i]));
    }
    for (int i = 1; i < n; i++) {
      for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
        double t = v[j];
        v[j] = v[j - 1];
        v[j - 1] = t;
      }
    }
  }
  double total = 0;
  for (int a = 0; a + 1 < nx; a++) {
    for (int b = 0; b + 1 < ny; b++) {
      double x0 = xs[a], x1 = xs[a + 1], y0 = ys[b], y1 = ys[b + 1];
      if (x1 <= x0 || y1 <= y0) {
        continue;
      }
      /* each interval in 4 sub-panels of 20 points */
      for (int sa = 0; sa < 4; sa++) {
        for (int sb = 0; sb < 4; sb++) {
          double u0 = x0 + (x1 - x0) * sa / 4, u1 = x0 + (x1 - x0) * (sa + 1) / 4;
          double v0 = y0 + (y1 - y0) * sb / 4, v1 = y0 + (y1 - y0) * (sb + 1) / 4;
          for (int i = 0; i < NGL; i++) {
            double px = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * gl_x[i];
            for (int j = 0; j < NGL; j++) {
              double py = 0.5 * (v0 + v1) + 0.5 * (v1 - v0) * gl_x[j];
              total += 0.25 * (u1 - u0) * (v1 - v0) * gl_w[i] * gl_w[j] * visible_factor(px, py);
            }
          }
        }
      }
    }
  }
  return total; /* emitter area 1 */
}

#endif /* REF_BLOCKED_H */
