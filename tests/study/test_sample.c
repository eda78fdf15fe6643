/*
 * test_sample.c -- the counter-based generator, Phi and Phi^-1, the inverse
 * CDFs of the study distributions and the Gaussian copula, against values
 * computed independently here: quantiles by bisection on erfc, analytic
 * moments (truncated normal formulas, lognormal by Gauss-Legendre
 * quadrature of its density), Kolmogorov-Smirnov distances against CDFs
 * written in this file, and correlations of copula samples.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rc_test.h"
#include "study/rc_sample.h"

#define NDRAW 1000000

static double t_Phi(double z) {
  return 0.5 * erfc(-z / sqrt(2.0));
}

static double t_phi(double z) {
  return isinf(z) ? 0.0 : exp(-0.5 * z * z) / sqrt(2.0 * 3.14159265358979323846);
}

/* Phi^-1(p) for p <= 1/2 by bisection on Phi over [-40, 0]. */
static double t_quantile_bisect(double p) {
  double lo = -40.0, hi = 0.0;
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi);
    if (t_Phi(mid) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

static void test_quantiles(void) {
  /* tabulated standard normal quantiles */
  static const double p[] = {0.975, 0.99, 0.995, 0.025, 0.5};
  static const double z[] = {1.959963984540054, 2.326347874040841, 2.575829303548901,
                             -1.959963984540054, 0.0};
  for (size_t i = 0; i < sizeof p / sizeof p[0]; i++) {
    RC_CHECK_CLOSE(rc_study_sample_normal_quantile(p[i]), z[i], 1e-14, 1e-15, "tabulated quantile");
  }
  /* against bisection, deep into the lower tail */
  static const double q[] = {1e-300, 1e-100, 1e-20, 1e-10, 1e-5, 1e-3, 0.01, 0.02425, 0.1, 0.3};
  for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
    char what[64];
    snprintf(what, sizeof what, "Phi^-1(%g) vs bisection", q[i]);
    double want = t_quantile_bisect(q[i]);
    RC_CHECK_CLOSE(rc_study_sample_normal_quantile(q[i]), want, 1e-14, 1e-15, what);
    if (q[i] > 1e-15) { /* 1 - q rounds to 1 below that */
      RC_CHECK_CLOSE(rc_study_sample_normal_quantile(1.0 - q[i]),
                     -t_quantile_bisect(1.0 - (1.0 - q[i])), 1e-13, 1e-15, "upper-tail symmetry");
    }
  }
  RC_CHECK(isinf(rc_study_sample_normal_quantile(0.0)) && rc_study_sample_normal_quantile(0.0) < 0,
           "Q(0)");
  RC_CHECK(isinf(rc_study_sample_normal_quantile(1.0)) && rc_study_sample_normal_quantile(1.0) > 0,
           "Q(1)");
  RC_CHECK(isnan(rc_study_sample_normal_quantile(1.5)), "Q(1.5) is NaN");
  /* round trip Phi^-1(Phi(z)): exact up to the rounding of Phi(z), whose
   * effect is eps Phi(z) / phi(z) in z */
  double worst = 0.0;
  for (int k = -3700; k <= 800; k++) {
    double zz = k * 0.01, P = t_Phi(zz);
    double back = rc_study_sample_normal_quantile(rc_study_sample_normal_cdf(zz));
    double tol = 8.0 * DBL_EPSILON * fmax(fabs(zz), P / t_phi(zz)) + 1e-300;
    if (!(fabs(back - zz) <= tol)) {
      RC_CHECK(0, "round trip at z = %g: got %.17g (tol %g)", zz, back, tol);
    }
    worst = fmax(worst, fabs(back - zz) / tol);
  }
  RC_CHECK(worst <= 1.0, "round trip worst error / tolerance %g", worst);
  RC_CHECK_CLOSE(rc_study_sample_normal_cdf(-1.0), 0.15865525393145705, 1e-15, 0, "Phi(-1)");
}

static void test_generator(void) {
  /* reproducibility and sensitivity to every counter word */
  int same = 1, differ = 1, range = 1;
  for (uint64_t k = 0; k < 1000; k++) {
    uint64_t seed = k * 7919u + 3u;
    uint32_t stream = (uint32_t)(k % 2), attempt = (uint32_t)(k % 3), param = (uint32_t)(k % 5);
    double u = rc_study_sample_uniform(seed, stream, k, attempt, param);
    same &= u == rc_study_sample_uniform(seed, stream, k, attempt, param);
    range &= u > 0.0 && u < 1.0;
    differ &= u != rc_study_sample_uniform(seed + 1, stream, k, attempt, param);
    differ &= u != rc_study_sample_uniform(seed, stream + 1, k, attempt, param);
    differ &= u != rc_study_sample_uniform(seed, stream, k + 1, attempt, param);
    differ &= u != rc_study_sample_uniform(seed, stream, k, attempt + 1, param);
    differ &= u != rc_study_sample_uniform(seed, stream, k, attempt, param + 1);
  }
  RC_CHECK(same, "same counter -> same value");
  RC_CHECK(differ, "a different counter word -> a different value");
  RC_CHECK(range, "values in (0, 1)");
  /* mean, variance and lag-1 correlation over the sample index */
  double s = 0, s2 = 0, lag = 0, prev = 0;
  for (uint64_t k = 0; k < NDRAW; k++) {
    double u = rc_study_sample_uniform(42, 0, k, 0, 0) - 0.5;
    s += u;
    s2 += u * u;
    lag += k ? u * prev : 0.0;
    prev = u;
  }
  double n = NDRAW;
  RC_CHECK(fabs(s / n) < 5.0 * sqrt(1.0 / 12.0 / n), "uniform mean %g", s / n + 0.5);
  RC_CHECK_CLOSE(s2 / n, 1.0 / 12.0, 5.0 * sqrt(4.0 / 5.0 / n), 0, "uniform variance");
  RC_CHECK(fabs(lag / (n - 1) * 12.0) < 5.0 / sqrt(n), "lag-1 correlation %g", lag / (n - 1) * 12);
  /* correlation between parameters 0 and 1 of the same sample */
  double c01 = 0;
  for (uint64_t k = 0; k < NDRAW; k++) {
    c01 += (rc_study_sample_uniform(42, 0, k, 0, 0) - 0.5) *
           (rc_study_sample_uniform(42, 0, k, 0, 1) - 0.5);
  }
  RC_CHECK(fabs(c01 / n * 12.0) < 5.0 / sqrt(n), "param 0-1 correlation %g", c01 / n * 12.0);
}

/* ------------------------------------------------------------------ */
/* distributions: analytic CDFs and moments written here                */

typedef struct tcase {
  const char *name;
  rc_study_dist d;
} tcase;

static rc_study_dist mk(rc_study_dist_kind k, double mean, double sigma, double min, double max,
                        double mode) {
  rc_study_dist d = {k, mean, sigma, min, max, mode};
  return d;
}

/* lognormal parameters from the mean m and sd s of the variable */
static void t_logparams(double m, double s, double *mu, double *sig) {
  *sig = sqrt(log(1.0 + s * s / (m * m)));
  *mu = log(m * m / sqrt(m * m + s * s));
}

static double t_cdf(const rc_study_dist *d, double x) {
  double a, b, z, mu, sig;
  switch (d->kind) {
  case RC_DIST_NORMAL:
    a = (d->min - d->mean) / d->sigma;
    b = (d->max - d->mean) / d->sigma;
    z = (x - d->mean) / d->sigma;
    if (a > 0) { /* upper tail: differences of Phi(-x), which are accurate there */
      return fmin(1.0, fmax(0.0, (t_Phi(-a) - t_Phi(-z)) / (t_Phi(-a) - t_Phi(-b))));
    }
    return fmin(1.0, fmax(0.0, (t_Phi(z) - t_Phi(a)) / (t_Phi(b) - t_Phi(a))));
  case RC_DIST_LOGNORMAL:
    t_logparams(d->mean, d->sigma, &mu, &sig);
    a = d->min > 0 ? t_Phi((log(d->min) - mu) / sig) : 0.0;
    b = isfinite(d->max) ? t_Phi((log(d->max) - mu) / sig) : 1.0;
    z = x > 0 ? t_Phi((log(x) - mu) / sig) : 0.0;
    return fmin(1.0, fmax(0.0, (z - a) / (b - a)));
  case RC_DIST_UNIFORM:
    return fmin(1.0, fmax(0.0, (x - d->min) / (d->max - d->min)));
  case RC_DIST_TRIANGULAR:
    if (x <= d->min) {
      return 0.0;
    }
    if (x >= d->max) {
      return 1.0;
    }
    if (x <= d->mode) {
      return (x - d->min) * (x - d->min) / ((d->max - d->min) * (d->mode - d->min));
    }
    return 1.0 - (d->max - x) * (d->max - x) / ((d->max - d->min) * (d->max - d->mode));
  }
  return NAN;
}

/* Mean and variance written independently of the program: truncated
 * normal by the standard formulas (Johnson, Kotz & Balakrishnan 13.134),
 * truncated lognormal by 400-point Gauss-Legendre quadrature of x f(x) and
 * x^2 f(x) in t = ln x over the truncation interval (clipped to +-12 s),
 * uniform and triangular in closed form. */
static void t_moments(const rc_study_dist *d, double *mean, double *var) {
  if (d->kind == RC_DIST_NORMAL) {
    double a = (d->min - d->mean) / d->sigma, b = (d->max - d->mean) / d->sigma;
    double Z = t_Phi(b) - t_Phi(a);
    if (a > 0) { /* tail: Z from the upper-tail function */
      Z = 0.5 * erfc(a / sqrt(2.0)) - 0.5 * erfc(b / sqrt(2.0));
    }
    double pa = t_phi(a), pb = t_phi(b);
    double apa = isinf(a) ? 0 : a * pa, bpb = isinf(b) ? 0 : b * pb;
    *mean = d->mean + d->sigma * (pa - pb) / Z;
    *var = d->sigma * d->sigma * (1.0 + (apa - bpb) / Z - ((pa - pb) / Z) * ((pa - pb) / Z));
  } else if (d->kind == RC_DIST_LOGNORMAL) {
    double mu, sig;
    t_logparams(d->mean, d->sigma, &mu, &sig);
    double lo = d->min > 0 ? log(d->min) : mu - 12 * sig;
    double hi = isfinite(d->max) ? log(d->max) : mu + 12 * sig;
    enum { NG = 400 };
    static double x[NG], w[NG];
    rc_test_gauss_legendre(NG, x, w);
    double m0 = 0, m1 = 0, m2 = 0;
    for (int i = 0; i < NG; i++) {
      double t = 0.5 * (hi + lo) + 0.5 * (hi - lo) * x[i], wt = 0.5 * (hi - lo) * w[i];
      double f = t_phi((t - mu) / sig) / sig; /* density of t = ln X */
      m0 += wt * f;
      m1 += wt * f * exp(t);
      m2 += wt * f * exp(2 * t);
    }
    *mean = m1 / m0;
    *var = m2 / m0 - *mean * *mean;
  } else if (d->kind == RC_DIST_UNIFORM) {
    *mean = 0.5 * (d->min + d->max);
    *var = (d->max - d->min) * (d->max - d->min) / 12.0;
  } else {
    double a = d->min, b = d->max, c = d->mode;
    *mean = (a + b + c) / 3.0;
    *var = (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0;
  }
}

static int cmp_d(const void *pa, const void *pb) {
  double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

static void test_distributions(void) {
  const double inf = HUGE_VAL;
  tcase cases[] = {
      {"normal", mk(RC_DIST_NORMAL, 0.6, 0.1, -inf, inf, NAN)},
      {"normal truncated [0.5, 1]", mk(RC_DIST_NORMAL, 0.6, 0.1, 0.5, 1.0, NAN)},
      {"normal truncated [0, 0.55]", mk(RC_DIST_NORMAL, 0.6, 0.1, 0.0, 0.55, NAN)},
      {"normal far tail [6, 8]", mk(RC_DIST_NORMAL, 0.0, 1.0, 6.0, 8.0, NAN)},
      {"normal far lower tail [-inf, -7]", mk(RC_DIST_NORMAL, 0.0, 1.0, -inf, -7.0, NAN)},
      {"uniform", mk(RC_DIST_UNIFORM, NAN, NAN, 0.0, 0.2, NAN)},
      {"lognormal", mk(RC_DIST_LOGNORMAL, 2.0, 0.5, -inf, inf, NAN)},
      {"lognormal truncated [1.5, 3]", mk(RC_DIST_LOGNORMAL, 2.0, 0.5, 1.5, 3.0, NAN)},
      {"triangular", mk(RC_DIST_TRIANGULAR, NAN, NAN, 0.0, 1.0, 0.3)},
      {"triangular mode = min", mk(RC_DIST_TRIANGULAR, NAN, NAN, 2.0, 5.0, 2.0)},
  };
  size_t nc = sizeof cases / sizeof cases[0];
  rc_study_dist dists[16];
  for (size_t i = 0; i < nc; i++) {
    dists[i] = cases[i].d;
  }
  rc_study_sampler *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_study_sampler_create(&s, dists, nc, NULL, 7, &err);
  RC_CHECK(st == RC_OK && rc_study_sampler_size(s) == nc, "sampler: %s", err.message);
  if (st != RC_OK) {
    return;
  }
  double *x = malloc(nc * NDRAW * sizeof *x);
  double row[16];
  for (size_t k = 0; k < NDRAW; k++) {
    rc_study_sampler_draw(s, 0, k, 0, row);
    for (size_t i = 0; i < nc; i++) {
      x[i * NDRAW + k] = row[i];
    }
  }
  for (size_t i = 0; i < nc; i++) {
    double *xi = x + i * NDRAW, n = NDRAW;
    const rc_study_dist *d = &cases[i].d;
    double sum = 0;
    int inside = 1;
    for (size_t k = 0; k < NDRAW; k++) {
      sum += xi[k];
      inside &= isfinite(xi[k]) && xi[k] >= d->min && xi[k] <= d->max;
    }
    double m = sum / n, m2 = 0, m4 = 0;
    for (size_t k = 0; k < NDRAW; k++) {
      double e = xi[k] - m;
      m2 += e * e;
      m4 += e * e * e * e;
    }
    double var = m2 / (n - 1);
    m4 /= n;
    double want_m, want_v;
    t_moments(d, &want_m, &want_v);
    char what[128];
    RC_CHECK(inside, "%s: every draw finite and inside [min, max]", cases[i].name);
    snprintf(what, sizeof what, "%s: sample mean (5 sigma)", cases[i].name);
    RC_CHECK_CLOSE(m, want_m, 0, 5.0 * sqrt(want_v / n), what);
    snprintf(what, sizeof what, "%s: sample variance (5 sigma)", cases[i].name);
    RC_CHECK_CLOSE(var, want_v, 0, 5.0 * sqrt((m4 - var * var) / n), what);
    /* the program's own moments against the formulas here */
    double pm, psd;
    rc_study_dist_moments(d, &pm, &psd);
    snprintf(what, sizeof what, "%s: rc_study_dist_moments mean", cases[i].name);
    RC_CHECK_CLOSE(pm, want_m, 1e-9, 1e-12, what);
    snprintf(what, sizeof what, "%s: rc_study_dist_moments sd", cases[i].name);
    RC_CHECK_CLOSE(psd, sqrt(want_v), 1e-7, 1e-12, what);
    /* Kolmogorov-Smirnov distance against the CDF written here; the
     * critical value at the 0.1 % level is 1.95 / sqrt(n) */
    qsort(xi, NDRAW, sizeof *xi, cmp_d);
    double D = 0;
    for (size_t k = 0; k < NDRAW; k++) {
      double F = t_cdf(d, xi[k]);
      D = fmax(D, fmax(fabs(F - (double)k / n), fabs((double)(k + 1) / n - F)));
    }
    RC_CHECK(D < 1.95 / sqrt(n), "%s: KS distance %g >= %g", cases[i].name, D, 1.95 / sqrt(n));
    /* the program's CDF and quantile against the CDF here */
    double worst = 0;
    for (int k = 1; k < 100; k++) {
      double u = k / 100.0, q = rc_study_dist_quantile(d, u);
      worst = fmax(worst, fabs(t_cdf(d, q) - u));
      worst = fmax(worst, fabs(rc_study_dist_cdf(d, q) - u));
    }
    RC_CHECK(worst < 1e-9, "%s: F(Q(u)) - u up to %g", cases[i].name, worst);
  }
  free(x);
  rc_study_sampler_destroy(&s);
  RC_CHECK(s == NULL, "destroy clears the pointer");
}

/* ------------------------------------------------------------------ */
/* Gaussian copula                                                      */

static void test_copula(void) {
  enum { NP = 4 };
  const double inf = HUGE_VAL;
  rc_study_dist d[NP] = {
      mk(RC_DIST_NORMAL, 0.0, 1.0, -inf, inf, NAN), mk(RC_DIST_NORMAL, 5.0, 2.0, -inf, inf, NAN),
      mk(RC_DIST_NORMAL, -1.0, 0.5, -inf, inf, NAN), mk(RC_DIST_UNIFORM, NAN, NAN, 0.0, 1.0, NAN)};
  /* parameter 3 (uniform) correlated 0.5 with parameter 0 in the copula */
  double C[NP * NP] = {1.0,  0.6, -0.3, 0.5, 0.6, 1.0, 0.2, 0.0,
                       -0.3, 0.2, 1.0,  0.0, 0.5, 0.0, 0.0, 1.0};
  rc_study_sampler *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_study_sampler_create(&s, d, NP, C, 11, &err);
  RC_CHECK(st == RC_OK, "copula sampler: %s", err.message);
  if (st != RC_OK) {
    return;
  }
  double sum[NP] = {0}, sxy[NP][NP] = {{0}}, x[NP], y[NP];
  double *all = malloc((size_t)NDRAW * NP * sizeof *all);
  for (size_t k = 0; k < NDRAW; k++) {
    rc_study_sampler_draw(s, 0, k, 0, all + k * NP);
    for (int i = 0; i < NP; i++) {
      sum[i] += all[k * NP + i];
    }
  }
  double n = NDRAW;
  for (size_t k = 0; k < NDRAW; k++) {
    for (int i = 0; i < NP; i++) {
      for (int j = 0; j < NP; j++) {
        sxy[i][j] += (all[k * NP + i] - sum[i] / n) * (all[k * NP + j] - sum[j] / n);
      }
    }
  }
  for (int i = 0; i < 3; i++) {
    for (int j = i + 1; j < 3; j++) {
      double r = sxy[i][j] / sqrt(sxy[i][i] * sxy[j][j]), rho = C[i * NP + j];
      char what[64];
      snprintf(what, sizeof what, "Pearson r of normals %d-%d", i, j);
      /* standard error of r: (1 - rho^2) / sqrt(n) */
      RC_CHECK_CLOSE(r, rho, 0, 5.0 * (1 - rho * rho) / sqrt(n), what);
    }
  }
  /* a uniform through the copula: Pearson correlation with the normal
   * N(0,1) parameter 0 is rho * E[Z Phi(Z)] / (sd_U) = rho (1 / (2 sqrt pi))
   * sqrt(12) = rho sqrt(3 / pi) */
  double r03 = sxy[0][3] / sqrt(sxy[0][0] * sxy[3][3]);
  RC_CHECK_CLOSE(r03, 0.5 * sqrt(3.0 / 3.14159265358979323846), 0, 5.0 / sqrt(n),
                 "Pearson r normal-uniform");
  RC_CHECK_CLOSE(sum[1] / n, 5.0, 0, 5.0 * 2.0 / sqrt(n), "marginal mean of parameter 1");
  RC_CHECK_CLOSE(sqrt(sxy[1][1] / (n - 1)), 2.0, 5.0 * sqrt(0.5 / n), 0, "marginal sd 1");
  /* reproducibility of whole draws */
  rc_study_sampler_draw(s, 0, 12345, 0, x);
  rc_study_sampler_draw(s, 0, 12345, 0, y);
  RC_CHECK(memcmp(x, y, sizeof x) == 0, "same counter -> same draw");
  rc_study_sampler_draw(s, 0, 12345, 1, y);
  RC_CHECK(x[0] != y[0] && x[3] != y[3], "next attempt -> another draw");
  rc_study_sampler_draw(s, 1, 12345, 0, y);
  RC_CHECK(x[0] != y[0], "stream 1 -> another draw");
  free(all);
  rc_study_sampler_destroy(&s);

  /* not positive definite: rho 0.9, 0.9, -0.9 */
  double bad[9] = {1, 0.9, 0.9, 0.9, 1, -0.9, 0.9, -0.9, 1};
  rc_error_clear(&err);
  st = rc_study_sampler_create(&s, d, 3, bad, 1, &err);
  RC_CHECK(st == RC_ERR_INPUT && s == NULL, "non-PD matrix: status %d", (int)st);
  RC_CHECK(strstr(err.message, "positive definite") != NULL, "message: %s", err.message);
}

int main(void) {
  test_quantiles();
  test_generator();
  test_distributions();
  test_copula();
  return rc_test_summary("study_sample");
}
