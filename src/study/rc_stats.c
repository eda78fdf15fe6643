/*
 * rc_stats.c -- summary statistics, Sobol' indices and histograms of Monte
 * Carlo results.
 *
 * No state: every function reads its arrays in index order and writes its
 * outputs, so the result depends on the values and their order only.  Sums
 * are plain left-to-right double sums after centring on the mean (two-pass),
 * which keeps the variance accurate when the mean is large against the
 * spread (accelerations ~1e-9 with spreads ~1e-10).
 */
#include "rc_stats.h"
#include "../core/rc_alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const double rc_study_stats_qlevels[RC_STATS_NQ] = {0.025, 0.16, 0.5, 0.84, 0.975};

static int cmp_double(const void *pa, const void *pb) {
  double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

/* Type 7 (Hyndman & Fan 1996): h = (n - 1) p, q = x_(floor h) + (h -
 * floor h)(x_(floor h + 1) - x_(floor h)) on the sorted x (0-based); p is
 * clamped to [0, 1]. */
static double quantile7(const double *sorted, size_t n, double p) {
  p = p < 0.0 ? 0.0 : (p > 1.0 ? 1.0 : p);
  double h = (double)(n - 1) * p;
  size_t lo = (size_t)floor(h);
  if (lo >= n - 1) {
    return sorted[n - 1];
  }
  double f = h - (double)lo;
  return sorted[lo] + f * (sorted[lo + 1] - sorted[lo]);
}

/*
 * mean = (1/n) sum x_i;  std = sqrt(sum (x_i - mean)^2 / (n - 1));
 * mean_error = std / sqrt(n);
 * std_error = sqrt(Var s^2) / (2 std) with Var s^2 = (m4 - (n - 3)/(n - 1)
 *   std^4) / n, m4 = (1/n) sum (x_i - mean)^4 (the sampling variance of the
 *   unbiased variance, Kendall & Stuart, vol. 1, 10.13, to leading order;
 *   the delta method then gives that of std); 0 when std = 0;
 * q[k] = type-7 quantile at p_k = rc_study_stats_qlevels[k];
 * q_error[k] = (Q(p_k + e) - Q(p_k - e)) / 2, e = sqrt(p_k (1 - p_k) / n),
 *   Q the type-7 sample quantile with its argument clamped to [0, 1]: the
 *   distribution-free order-statistic interval whose ranks are the
 *   binomial mean n p_k +- one binomial standard deviation (the number of
 *   samples below the true quantile is Binomial(n, p_k)); half its width
 *   is the one-sigma error.  It equals the asymptotic sqrt(p (1 - p) / n) /
 *   f(q) with the density f estimated by the central difference of the
 *   sample quantiles over that same step.
 */
rc_status rc_study_summary_compute(rc_study_summary *out, const double *x, size_t n,
                                   rc_error *err) {
  rc_status status = RC_OK;
  double *s = NULL;
  memset(out, 0, sizeof *out);
  if (n < 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "a summary needs at least 2 values, got %zu", n);
  }
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(x[i])) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "value %zu of %zu is not finite (%g)", i, n, x[i]);
    }
  }
  s = rc_malloc(n * sizeof *s);
  RC_CHECK_ALLOC(s, n * sizeof *s);
  memcpy(s, x, n * sizeof *s);
  qsort(s, n, sizeof *s, cmp_double);
  double dn = (double)n, sum = 0.0;
  for (size_t i = 0; i < n; i++) {
    sum += x[i];
  }
  double mean = sum / dn, m2 = 0.0, m4 = 0.0;
  for (size_t i = 0; i < n; i++) {
    double d = x[i] - mean, d2 = d * d;
    m2 += d2;
    m4 += d2 * d2;
  }
  double var = m2 / (dn - 1.0);
  m4 /= dn;
  out->n = n;
  out->mean = mean;
  out->std = sqrt(var);
  out->mean_error = out->std / sqrt(dn);
  double var_var = (m4 - (dn - 3.0) / (dn - 1.0) * var * var) / dn;
  out->std_error = out->std > 0 && var_var > 0 ? sqrt(var_var) / (2.0 * out->std) : 0.0;
  out->min = s[0];
  out->max = s[n - 1];
  for (int k = 0; k < RC_STATS_NQ; k++) {
    double p = rc_study_stats_qlevels[k], e = sqrt(p * (1.0 - p) / dn);
    out->q[k] = quantile7(s, n, p);
    out->q_error[k] = 0.5 * (quantile7(s, n, p + e) - quantile7(s, n, p - e));
  }
cleanup:
  rc_free(s);
  return status;
}

/*
 * With m = mean of the 2N values of fA and fB and every f replaced by f - m
 * (which leaves the expectation of both estimators unchanged and makes the
 * first-order one invariant to a shift of f):
 *   V     = (1/2N) sum_j (fA_j^2 + fB_j^2),
 *   S_i   = (1/N) sum_j Y_ij / V,   Y_ij = fB_j (fAB_ij - fA_j)   (Saltelli 2010),
 *   ST_i  = (1/N) sum_j T_ij / V,   T_ij = (fA_j - fAB_ij)^2 / 2  (Jansen 1999).
 * Standard errors by the delta method on the ratio of means over the N
 * independent rows j: with W_j = (fA_j^2 + fB_j^2) / 2 (mean V), the
 * influence of row j on S_i is psi_j = ((Y_ij - Ybar_i) - S_i (W_j - V)) / V
 * and S1_err_i = sqrt(sum_j psi_j^2 / (N (N - 1))); likewise for ST with
 * T in place of Y.  (The centring m is itself an estimate; its influence on
 * V vanishes at m = mean, and on the estimators it is of order 1/N.)
 */
rc_status rc_study_sobol_indices(double *S1, double *ST, double *S1_err, double *ST_err,
                                 const double *fA, const double *fB, const double *fAB, size_t N,
                                 size_t d, rc_error *err) {
  rc_status status = RC_OK;
  if (N < 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "Sobol' indices need N >= 2 rows, got %zu", N);
  }
  double dn = (double)N, sum = 0.0;
  for (size_t j = 0; j < N; j++) {
    sum += fA[j] + fB[j];
  }
  for (size_t i = 0; i < d; i++) {
    for (size_t j = 0; j < N; j++) {
      if (!isfinite(fAB[i * N + j])) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0, "f(A_B^%zu) of row %zu is not finite (%g)", i + 1, j,
                fAB[i * N + j]);
      }
    }
  }
  if (!isfinite(sum)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "f(A) or f(B) holds a non-finite value (sum %g)", sum);
  }
  double m = sum / (2.0 * dn), V = 0.0;
  for (size_t j = 0; j < N; j++) {
    double a = fA[j] - m, b = fB[j] - m;
    V += 0.5 * (a * a + b * b);
  }
  V /= dn;
  if (!(V > 0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "Sobol' indices of a constant output: the variance over A and B is %g", V);
  }
  for (size_t i = 0; i < d; i++) {
    const double *fi = fAB + i * N;
    double ys = 0.0, ts = 0.0;
    for (size_t j = 0; j < N; j++) {
      double a = fA[j] - m, b = fB[j] - m, c = fi[j] - m;
      ys += b * (c - a);
      ts += 0.5 * (a - c) * (a - c);
    }
    double ybar = ys / dn, tbar = ts / dn;
    double s1 = ybar / V, st = tbar / V, py = 0.0, pt = 0.0;
    for (size_t j = 0; j < N; j++) {
      double a = fA[j] - m, b = fB[j] - m, c = fi[j] - m;
      double w = 0.5 * (a * a + b * b) - V;
      double qy = (b * (c - a) - ybar) - s1 * w, qt = (0.5 * (a - c) * (a - c) - tbar) - st * w;
      py += qy * qy;
      pt += qt * qt;
    }
    S1[i] = s1;
    ST[i] = st;
    S1_err[i] = sqrt(py / (dn * (dn - 1.0))) / V;
    ST_err[i] = sqrt(pt / (dn * (dn - 1.0))) / V;
  }
cleanup:
  return status;
}

/* Bin k = floor((x - lo) / (hi - lo) nbin) for lo <= x < hi, x = hi in the
 * last bin; values outside [lo, hi], NaN, and everything when hi <= lo or
 * nbin = 0 are not counted.  counts are overwritten. */
void rc_study_stats_histogram(size_t *counts, size_t nbin, double lo, double hi, const double *x,
                              size_t n) {
  for (size_t k = 0; k < nbin; k++) {
    counts[k] = 0;
  }
  if (nbin == 0 || !(hi > lo)) {
    return;
  }
  double scale = (double)nbin / (hi - lo);
  for (size_t i = 0; i < n; i++) {
    if (!(x[i] >= lo && x[i] <= hi)) {
      continue;
    }
    double t = (x[i] - lo) * scale;
    size_t k = t >= (double)nbin ? nbin - 1 : (size_t)t;
    counts[k]++;
  }
}
