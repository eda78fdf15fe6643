/*
 * test_stats.c -- summaries, quantiles with their errors, Sobol' indices and
 * histograms, on data whose answers are known: the integers 0..n-1
 * (quantiles exactly (n - 1) p), normal samples (sigma / sqrt(2n) for the
 * error of the standard deviation), and the Ishigami function, whose Sobol'
 * indices are derived here from its variance decomposition (Ishigami &
 * Homma 1990; Saltelli et al., Global Sensitivity Analysis: The Primer,
 * 2008, sec. 4.9).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rc_test.h"
#include "study/rc_sample.h"
#include "study/rc_stats.h"

#define PI 3.14159265358979323846

static void test_integers(void) {
  enum { N = 1001 };
  double *x = malloc(N * sizeof *x);
  /* 0..n-1 in a scrambled order: the summary must not depend on it */
  for (size_t i = 0; i < N; i++) {
    x[i] = (double)((i * 389) % N);
  }
  rc_study_summary s;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_study_summary_compute(&s, x, N, &err);
  RC_CHECK(st == RC_OK, "summary: %s", err.message);
  double n = N;
  RC_CHECK(s.n == N, "n");
  RC_CHECK_CLOSE(s.mean, (n - 1) / 2, 1e-14, 0, "mean of 0..n-1");
  /* sample variance of 0..n-1 with n - 1: n (n + 1) / 12 */
  RC_CHECK_CLOSE(s.std, sqrt(n * (n + 1) / 12), 1e-13, 0, "std of 0..n-1");
  RC_CHECK_CLOSE(s.mean_error, sqrt(n * (n + 1) / 12) / sqrt(n), 1e-13, 0, "mean error");
  RC_CHECK(s.min == 0 && s.max == n - 1, "min %g max %g", s.min, s.max);
  /* discrete uniform: m4 = (n^2 - 1)(3 n^2 - 7) / 240 (population), so
   * Var s^2 = (m4 - (n-3)/(n-1) s^4) / n and se(s) = sqrt(Var s^2) / (2 s) */
  double m4 = (n * n - 1) * (3 * n * n - 7) / 240, v = n * (n + 1) / 12;
  double se = sqrt((m4 - (n - 3) / (n - 1) * v * v) / n) / (2 * sqrt(v));
  RC_CHECK_CLOSE(s.std_error, se, 1e-10, 0, "std error");
  for (int k = 0; k < RC_STATS_NQ; k++) {
    double p = rc_study_stats_qlevels[k], e = sqrt(p * (1 - p) / n);
    char what[64];
    snprintf(what, sizeof what, "quantile %g of 0..n-1", p);
    RC_CHECK_CLOSE(s.q[k], (n - 1) * p, 1e-13, 1e-12, what);
    /* the order-statistic interval on a line of slope n - 1 */
    snprintf(what, sizeof what, "quantile error %g", p);
    RC_CHECK_CLOSE(s.q_error[k], (n - 1) * e, 1e-12, 1e-12, what);
  }
  RC_CHECK(rc_study_stats_qlevels[0] == 0.025 && rc_study_stats_qlevels[2] == 0.5 &&
               rc_study_stats_qlevels[4] == 0.975,
           "quantile levels");
  /* failures */
  rc_error_clear(&err);
  RC_CHECK(rc_study_summary_compute(&s, x, 1, &err) == RC_ERR_INPUT, "n = 1 rejected");
  x[5] = NAN;
  rc_error_clear(&err);
  RC_CHECK(rc_study_summary_compute(&s, x, N, &err) == RC_ERR_INPUT &&
               strstr(err.message, "finite"),
           "NaN rejected: %s", err.message);
  free(x);
}

static void test_normal_errors(void) {
  /* standard normal samples by inverse transform; se of std = 1/sqrt(2n),
   * se of the median = sqrt(pi / 2) / sqrt(n), of the 0.975 quantile
   * sqrt(p (1 - p) / n) / phi(1.959964) */
  enum { N = 200000 };
  double *x = malloc(N * sizeof *x);
  for (size_t i = 0; i < N; i++) {
    x[i] = rc_study_sample_normal_quantile(rc_study_sample_uniform(3, 0, i, 0, 0));
  }
  rc_study_summary s;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_study_summary_compute(&s, x, N, &err) == RC_OK, "summary: %s", err.message);
  double n = N;
  RC_CHECK_CLOSE(s.std_error, 1 / sqrt(2 * n), 0.03, 0, "std error of a normal sample");
  RC_CHECK_CLOSE(s.q_error[2], sqrt(PI / 2 / n), 0.05, 0, "median error");
  double z975 = 1.959963984540054, f975 = exp(-0.5 * z975 * z975) / sqrt(2 * PI);
  RC_CHECK_CLOSE(s.q_error[4], sqrt(0.975 * 0.025 / n) / f975, 0.08, 0, "0.975 quantile error");
  RC_CHECK_CLOSE(s.q[4], z975, 0, 5 * sqrt(0.975 * 0.025 / n) / f975, "0.975 quantile");
  RC_CHECK_CLOSE(s.q[1], -0.994457883209753, 0, 5 * s.q_error[1], "0.16 quantile");
  free(x);
}

/* Ishigami: f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi). */
static double ishigami(const double *x, double a, double b) {
  return sin(x[0]) + a * sin(x[1]) * sin(x[1]) + b * pow(x[2], 4) * sin(x[0]);
}

/* The Sobol' estimates over R replications: their mean against the exact
 * indices, and their spread against the reported standard errors. */
static void run_ishigami(size_t N, uint64_t seed, double *S1, double *ST, double *S1e,
                         double *STe) {
  const double a = 7.0, b = 0.1;
  rc_study_dist u = {RC_DIST_UNIFORM, NAN, NAN, -PI, PI, NAN};
  rc_study_dist d[3] = {u, u, u};
  rc_study_sampler *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK_OK(rc_study_sampler_create(&s, d, 3, NULL, seed, &err));
  double *fA = malloc(N * sizeof *fA), *fB = malloc(N * sizeof *fB);
  double *fAB = malloc(3 * N * sizeof *fAB);
  for (size_t j = 0; j < N; j++) {
    double A[3], B[3], AB[3];
    rc_study_sampler_draw(s, 0, j, 0, A);
    rc_study_sampler_draw(s, 1, j, 0, B);
    fA[j] = ishigami(A, a, b);
    fB[j] = ishigami(B, a, b);
    for (int i = 0; i < 3; i++) {
      memcpy(AB, A, sizeof AB);
      AB[i] = B[i];
      fAB[(size_t)i * N + j] = ishigami(AB, a, b);
    }
  }
  rc_status st = rc_study_sobol_indices(S1, ST, S1e, STe, fA, fB, fAB, N, 3, &err);
  RC_CHECK(st == RC_OK, "sobol: %s", err.message);
  free(fA);
  free(fB);
  free(fAB);
  rc_study_sampler_destroy(&s);
}

static void test_ishigami(void) {
  const double a = 7.0, b = 0.1, p4 = pow(PI, 4), p8 = pow(PI, 8);
  /* V1 = (1 + b pi^4 / 5)^2 / 2, V2 = a^2 / 8, V3 = 0,
   * V13 = b^2 pi^8 (1/18 - 1/50) = 8 b^2 pi^8 / 225,
   * V = 1/2 + a^2/8 + b pi^4 / 5 + b^2 pi^8 / 18 */
  double V1 = 0.5 * (1 + b * p4 / 5) * (1 + b * p4 / 5), V2 = a * a / 8, V3 = 0;
  double V13 = 8 * b * b * p8 / 225, V = 0.5 + a * a / 8 + b * p4 / 5 + b * b * p8 / 18;
  RC_CHECK_CLOSE(V1 + V2 + V3 + V13, V, 1e-12, 0, "Ishigami decomposition sums to V");
  double S1x[3] = {V1 / V, V2 / V, V3 / V}, STx[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  RC_CHECK_CLOSE(S1x[0], 0.3139, 0, 1e-4, "exact S1_1 = 0.3139");
  RC_CHECK_CLOSE(STx[2], 0.2437, 0, 1e-4, "exact ST_3 = 0.2437");
  /* one large run: N = 2^16 rows, estimates within 4 standard errors and
   * within 0.02 */
  double S1[3], ST[3], S1e[3], STe[3];
  run_ishigami(65536, 1, S1, ST, S1e, STe);
  for (int i = 0; i < 3; i++) {
    printf("Ishigami N = 65536: S1_%d = %.4f +- %.4f (exact %.4f), ST_%d = %.4f +- %.4f (exact "
           "%.4f)\n",
           i + 1, S1[i], S1e[i], S1x[i], i + 1, ST[i], STe[i], STx[i]);
    char what[64];
    snprintf(what, sizeof what, "S1_%d (4 se = %.3g)", i + 1, 4 * S1e[i]);
    RC_CHECK_CLOSE(S1[i], S1x[i], 0, fmin(0.02, 4 * S1e[i]), what);
    snprintf(what, sizeof what, "ST_%d (4 se = %.3g)", i + 1, 4 * STe[i]);
    RC_CHECK_CLOSE(ST[i], STx[i], 0, fmin(0.02, 4 * STe[i]), what);
    RC_CHECK(S1e[i] > 0 && S1e[i] < 0.02 && STe[i] > 0 && STe[i] < 0.02, "errors %g %g", S1e[i],
             STe[i]);
  }
  /* calibration of the delta-method errors: 100 replications of N = 1000;
   * the spread of the estimates against the mean reported error (the
   * spread of a standard deviation from 100 values is ~7 %: allow 25 %) */
  enum { R = 100 };
  double m1[3] = {0}, q1[3] = {0}, e1[3] = {0}, mt[3] = {0}, qt[3] = {0}, et[3] = {0};
  for (int r = 0; r < R; r++) {
    run_ishigami(1000, 100 + (uint64_t)r, S1, ST, S1e, STe);
    for (int i = 0; i < 3; i++) {
      m1[i] += S1[i] / R;
      q1[i] += S1[i] * S1[i] / R;
      e1[i] += S1e[i] / R;
      mt[i] += ST[i] / R;
      qt[i] += ST[i] * ST[i] / R;
      et[i] += STe[i] / R;
    }
  }
  for (int i = 0; i < 3; i++) {
    double sd1 = sqrt((q1[i] - m1[i] * m1[i]) * R / (R - 1));
    double sdt = sqrt((qt[i] - mt[i] * mt[i]) * R / (R - 1));
    printf("Ishigami N = 1000, %d runs: S1_%d error %.4f vs spread %.4f, ST_%d error %.4f vs "
           "spread %.4f\n",
           R, i + 1, e1[i], sd1, i + 1, et[i], sdt);
    char what[64];
    snprintf(what, sizeof what, "S1_%d: reported error vs spread", i + 1);
    RC_CHECK_CLOSE(e1[i], sd1, 0.25, 0, what);
    snprintf(what, sizeof what, "ST_%d: reported error vs spread", i + 1);
    RC_CHECK_CLOSE(et[i], sdt, 0.25, 0, what);
    /* unbiased: mean of 100 estimates within 4 se of the mean */
    snprintf(what, sizeof what, "S1_%d mean of replications", i + 1);
    RC_CHECK_CLOSE(m1[i], S1x[i], 0, 4 * sd1 / sqrt(R), what);
    snprintf(what, sizeof what, "ST_%d mean of replications", i + 1);
    RC_CHECK_CLOSE(mt[i], STx[i], 0, 4 * sdt / sqrt(R), what);
  }
  /* a constant output and N < 2 are rejected */
  double c[4] = {1, 1, 1, 1}, o1[1], o2[1], o3[1], o4[1];
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_study_sobol_indices(o1, o2, o3, o4, c, c, c, 4, 1, &err) == RC_ERR_INPUT,
           "constant output rejected");
  rc_error_clear(&err);
  RC_CHECK(rc_study_sobol_indices(o1, o2, o3, o4, c, c, c, 1, 1, &err) == RC_ERR_INPUT, "N = 1");
}

static void test_histogram(void) {
  double x[] = {0.0, 0.1, 0.25, 0.5, 0.74, 0.75, 0.99, 1.0, -0.1, 1.1, NAN};
  size_t counts[4] = {9, 9, 9, 9};
  rc_study_stats_histogram(counts, 4, 0.0, 1.0, x, sizeof x / sizeof x[0]);
  /* [0,.25): 0, 0.1; [.25,.5): 0.25; [.5,.75): 0.5, 0.74; [.75,1]: 0.75 0.99 1.0 */
  RC_CHECK(counts[0] == 2 && counts[1] == 1 && counts[2] == 2 && counts[3] == 3,
           "counts %zu %zu %zu %zu", counts[0], counts[1], counts[2], counts[3]);
  rc_study_stats_histogram(counts, 4, 1.0, 1.0, x, 3);
  RC_CHECK(counts[0] == 0 && counts[3] == 0, "empty range counts nothing");
}

int main(void) {
  test_integers();
  test_normal_errors();
  test_ishigami();
  test_histogram();
  return rc_test_summary("study_stats");
}
