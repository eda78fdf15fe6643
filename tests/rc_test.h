/*
 * rc_test.h -- a minimal assertion harness for recoil's C tests.
 *
 * Each test program calls its checks from main() and ends with
 * `return rc_test_summary("name");`, which prints `N passed, N failed` for
 * that program and returns 0 only if nothing failed.  Checks never abort, so
 * one run reports every failure with the values involved.
 */
#ifndef RC_TEST_H
#define RC_TEST_H

#include <math.h>
#include <stdio.h>

static int rc_test_passed = 0;
static int rc_test_failed = 0;

#define RC_CHECK(cond, ...)                                                                        \
  do {                                                                                             \
    if (cond) {                                                                                    \
      rc_test_passed++;                                                                            \
    } else {                                                                                       \
      rc_test_failed++;                                                                            \
      fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);                     \
      fprintf(stderr, __VA_ARGS__);                                                                \
      fprintf(stderr, "\n");                                                                       \
    }                                                                                              \
  } while (0)

/* A call that returns rc_status (RC_NODISCARD) must return RC_OK (0). */
#define RC_CHECK_OK(call)                                                                          \
  do {                                                                                             \
    int st_ = (int)(call);                                                                         \
    RC_CHECK(st_ == 0, "status %d", st_);                                                          \
  } while (0)

/* |got - want| <= tol_rel * |want| + tol_abs */
#define RC_CHECK_CLOSE(got, want, tol_rel, tol_abs, what)                                          \
  do {                                                                                             \
    double g_ = (double)(got), w_ = (double)(want);                                                \
    double lim_ = (tol_rel)*fabs(w_) + (tol_abs);                                                  \
    RC_CHECK(isfinite(g_) && fabs(g_ - w_) <= lim_,                                                \
             "%s: got %.15g, want %.15g (diff %.3g, tol %.3g)", what, g_, w_, g_ - w_, lim_);      \
  } while (0)

/* Gauss-Legendre nodes x and weights w on [-1, 1] (n of each), by Newton
 * iteration on the Legendre polynomial P_n from the Chebyshev-like guess
 * cos(pi (i + 3/4) / (n + 1/2)) (Abramowitz & Stegun 25.4.29): the tests'
 * own quadrature, independent of the program. */
static inline void rc_test_gauss_legendre(int n, double *x, double *w) {
  for (int i = 0; i < n; i++) {
    double z = cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; k++) {
        double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      double dz = p1 / dp;
      z -= dz;
      if (fabs(dz) < 1e-16) {
        break;
      }
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

static inline int rc_test_summary(const char *name) {
  printf("%s: %d passed, %d failed\n", name, rc_test_passed, rc_test_failed);
  return rc_test_failed == 0 && rc_test_passed > 0 ? 0 : 1;
}

#endif /* RC_TEST_H */
