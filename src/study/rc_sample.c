/*
 * rc_sample.c -- counter-based uniform numbers, the standard normal CDF and
 * its inverse, inverse CDFs of the study distributions, and the Gaussian
 * copula sampler.
 *
 * The generator keeps no state: a uniform is a hash of its counter (seed,
 * stream, sample, attempt, parameter).  An rc_study_sampler holds copies of the
 * distributions and, when correlated, the lower Cholesky factor L of the
 * correlation matrix (row-major, n x n, L L^T = C, positive diagonal); it is
 * immutable after creation, so drawing is thread-safe.
 *
 * Truncated normals are sampled in the tail where the arithmetic is
 * accurate: an interval [a, b] (standardised) with a >= 0 is mapped through
 * the upper-tail function Phi(-x), whose values there are small and carry
 * full relative precision, instead of Phi(x) = 1 - small.
 */
#include "rc_sample.h"
#include "../core/rc_alloc.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SQRT1_2 0.70710678118654752440  /* 1 / sqrt(2) */
#define SQRT_2PI 2.50662827463100050242 /* sqrt(2 pi) */

/* ------------------------------------------------------------------ */
/* counter-based generator                                              */

/* SplitMix64 output function (Steele, Lea & Flood 2014): the golden-gamma
 * increment, then Stafford's "Mix13" finaliser. */
static uint64_t splitmix(uint64_t z) {
  z += 0x9e3779b97f4a7c15u;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}

/*
 * h = mix(mix(mix(mix(seed) ^ (stream << 32 | attempt)) ^ sample) ^ param):
 * each counter word enters through its own round, so counters that differ
 * in any word give unrelated outputs.  u = (k + 1/2) 2^-52 with k the top 52
 * bits of h: the midpoints of 2^52 equal cells, exactly representable (53
 * significant bits), symmetric under u -> 1 - u, and in [2^-53, 1 - 2^-53],
 * never 0 or 1.
 */
double rc_study_sample_uniform(uint64_t seed, uint32_t stream, uint64_t sample, uint32_t attempt,
                               uint32_t param) {
  uint64_t h = splitmix(seed);
  h = splitmix(h ^ (((uint64_t)stream << 32) | attempt));
  h = splitmix(h ^ sample);
  h = splitmix(h ^ param);
  return ((double)(h >> 12) + 0.5) * 0x1p-52;
}

/* ------------------------------------------------------------------ */
/* standard normal                                                      */

/* Phi(z) = erfc(-z / sqrt 2) / 2 (full relative precision for z < 0). */
double rc_study_sample_normal_cdf(double z) {
  return 0.5 * erfc(-z * SQRT1_2);
}

/* Acklam's rational approximation for p <= 1/2 (relative error < 1.15e-9;
 * P. J. Acklam, "An algorithm for computing the inverse normal cumulative
 * distribution function", 2003), refined by one Halley step on
 * Phi(x) - p = 0 (x -= t / (1 + x t / 2), t = (Phi(x) - p) sqrt(2 pi)
 * e^{x^2/2}), which makes it accurate to a few ulps. */
static double lower_quantile(double p) {
  static const double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                              -2.759285104469687e+02, 1.383577518672690e+02,
                              -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                              6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                              -2.400758277161838e+00, -2.549732539343734e+00,
                              4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[4] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                              3.754408661907416e+00};
  const double p_low = 0.02425;
  double x;
  if (p < p_low) {
    double q = sqrt(-2.0 * log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  /* Halley step; skipped where e^{x^2/2} would overflow (p below ~1e-308:
   * Acklam's relative error alone then holds). */
  double t = (rc_study_sample_normal_cdf(x) - p) * SQRT_2PI * exp(0.5 * x * x);
  if (isfinite(t)) {
    x -= t / (1.0 + 0.5 * x * t);
  }
  return x;
}

/* Phi^-1(u): -inf at 0, +inf at 1, NaN outside [0, 1].  For u > 1/2 the
 * symmetry Phi^-1(u) = -Phi^-1(1 - u) is used (1 - u is exact there). */
double rc_study_sample_normal_quantile(double u) {
  if (!(u >= 0.0 && u <= 1.0)) {
    return NAN;
  }
  if (u == 0.0) {
    return -HUGE_VAL;
  }
  if (u == 1.0) {
    return HUGE_VAL;
  }
  return u <= 0.5 ? lower_quantile(u) : -lower_quantile(1.0 - u);
}

/* ------------------------------------------------------------------ */
/* distributions                                                        */

/* Standard-normal truncation [a, b] of the normal part of d (normal: of
 * (x - mean) / sigma; lognormal: of (ln x - mu) / s), with mu, s. */
static void normal_params(const rc_study_dist *d, double *mu, double *s, double *a, double *b) {
  if (d->kind == RC_DIST_LOGNORMAL) {
    /* ln X ~ N(mu, s^2): s^2 = ln(1 + sd^2 / m^2), mu = ln m - s^2 / 2
     * (= ln(m^2 / sqrt(m^2 + sd^2))) */
    double cv = d->sigma / d->mean;
    *s = sqrt(log1p(cv * cv));
    *mu = log(d->mean) - 0.5 * *s * *s;
    *a = d->min > 0 ? (log(d->min) - *mu) / *s : -HUGE_VAL;
    *b = d->max > 0 ? (log(d->max) - *mu) / *s : -HUGE_VAL;
  } else {
    *mu = d->mean;
    *s = d->sigma;
    *a = (d->min - d->mean) / d->sigma;
    *b = (d->max - d->mean) / d->sigma;
  }
}

/* P(a < Z < b), the difference taken in the tail that holds [a, b]. */
static double normal_mass(double a, double b) {
  if (a >= 0.0) {
    return rc_study_sample_normal_cdf(-a) - rc_study_sample_normal_cdf(-b);
  }
  return rc_study_sample_normal_cdf(b) - rc_study_sample_normal_cdf(a);
}

/* Quantile of the standard normal truncated to [a, b]:
 *   z = Phi^-1(Phi(a) + u (Phi(b) - Phi(a)))            for a < 0,
 *   z = -Phi^-1(Phi(-a) - u (Phi(-a) - Phi(-b)))         for a >= 0,
 * the second the same formula written with the upper tail; clamped to
 * [a, b] against rounding. */
static double trunc_normal_quantile(double a, double b, double u) {
  double z;
  if (a >= 0.0) {
    double pa = rc_study_sample_normal_cdf(-a), pb = rc_study_sample_normal_cdf(-b);
    z = -rc_study_sample_normal_quantile(pa - u * (pa - pb));
  } else {
    double pa = rc_study_sample_normal_cdf(a), pb = rc_study_sample_normal_cdf(b);
    z = rc_study_sample_normal_quantile(pa + u * (pb - pa));
  }
  return z < a ? a : (z > b ? b : z);
}

/*
 * x = Q(u):
 *   normal      mean + sigma z,  z the truncated standard quantile above;
 *   lognormal   exp(mu + s z),   likewise in ln x;
 *   uniform     min + u (max - min);
 *   triangular  min + sqrt(u (max - min)(mode - min))        for u < F(mode),
 *               max - sqrt((1 - u)(max - min)(max - mode))   otherwise,
 *               F(mode) = (mode - min) / (max - min).
 * NaN for u outside (0, 1) or an unknown kind.
 */
double rc_study_dist_quantile(const rc_study_dist *d, double u) {
  if (!(u > 0.0 && u < 1.0)) {
    return NAN;
  }
  double mu, s, a, b, w;
  switch (d->kind) {
  case RC_DIST_NORMAL:
  case RC_DIST_LOGNORMAL:
    normal_params(d, &mu, &s, &a, &b);
    if (d->kind == RC_DIST_NORMAL) {
      double x = mu + s * trunc_normal_quantile(a, b, u);
      return x < d->min ? d->min : (x > d->max ? d->max : x);
    }
    return exp(mu + s * trunc_normal_quantile(a, b, u));
  case RC_DIST_UNIFORM:
    return d->min + u * (d->max - d->min);
  case RC_DIST_TRIANGULAR:
    w = d->max - d->min;
    if (u < (d->mode - d->min) / w) {
      return d->min + sqrt(u * w * (d->mode - d->min));
    }
    return d->max - sqrt((1.0 - u) * w * (d->max - d->mode));
  }
  return NAN;
}

/*
 * F(x): normal (Phi(z) - Phi(a)) / (Phi(b) - Phi(a)) with z = (x - mean) /
 * sigma (lognormal: z = (ln x - mu) / s), 0 below the support and 1 above;
 * uniform (x - min) / (max - min); triangular (x - min)^2 / ((max - min)
 * (mode - min)) up to mode, 1 - (max - x)^2 / ((max - min)(max - mode))
 * above.
 */
double rc_study_dist_cdf(const rc_study_dist *d, double x) {
  if (isnan(x)) {
    return NAN;
  }
  double mu, s, a, b, z, w;
  switch (d->kind) {
  case RC_DIST_NORMAL:
  case RC_DIST_LOGNORMAL:
    normal_params(d, &mu, &s, &a, &b);
    if (d->kind == RC_DIST_NORMAL) {
      z = (x - mu) / s;
    } else {
      z = x > 0 ? (log(x) - mu) / s : -HUGE_VAL;
    }
    if (z <= a) {
      return 0.0;
    }
    if (z >= b) {
      return 1.0;
    }
    return normal_mass(a, z) / normal_mass(a, b);
  case RC_DIST_UNIFORM:
    return x <= d->min ? 0.0 : (x >= d->max ? 1.0 : (x - d->min) / (d->max - d->min));
  case RC_DIST_TRIANGULAR:
    w = d->max - d->min;
    if (x <= d->min) {
      return 0.0;
    }
    if (x >= d->max) {
      return 1.0;
    }
    if (x <= d->mode) {
      return (x - d->min) * (x - d->min) / (w * (d->mode - d->min));
    }
    return 1.0 - (d->max - x) * (d->max - x) / (w * (d->max - d->mode));
  }
  return NAN;
}

/* phi(z) z with the limit 0 at z = +-inf. */
static double zphi(double z) {
  return isinf(z) ? 0.0 : z * exp(-0.5 * z * z) / SQRT_2PI;
}

static double phi(double z) {
  return isinf(z) ? 0.0 : exp(-0.5 * z * z) / SQRT_2PI;
}

/*
 * Moments (Johnson, Kotz & Balakrishnan, Continuous Univariate
 * Distributions vol. 1, 2nd ed., 1994, sec. 10.1 and 14.3):
 *   truncated normal, Z = Phi(b) - Phi(a):
 *     mean = mu + sigma (phi(a) - phi(b)) / Z,
 *     var  = sigma^2 [1 + (a phi(a) - b phi(b)) / Z - ((phi(a) - phi(b)) / Z)^2];
 *   truncated lognormal: E X^k = e^{k mu + k^2 s^2 / 2}
 *     (Phi(b - k s) - Phi(a - k s)) / Z, var = E X^2 - (E X)^2;
 *   uniform (min + max) / 2, (max - min)^2 / 12;
 *   triangular (min + mode + max) / 3,
 *     (min^2 + mode^2 + max^2 - min mode - min max - mode max) / 18.
 */
void rc_study_dist_moments(const rc_study_dist *d, double *mean, double *sd) {
  double mu, s, a, b, Z, r, v = NAN, m = NAN;
  switch (d->kind) {
  case RC_DIST_NORMAL:
    normal_params(d, &mu, &s, &a, &b);
    Z = normal_mass(a, b);
    r = (phi(a) - phi(b)) / Z;
    m = mu + s * r;
    v = s * s * (1.0 + (zphi(a) - zphi(b)) / Z - r * r);
    break;
  case RC_DIST_LOGNORMAL: {
    normal_params(d, &mu, &s, &a, &b);
    Z = normal_mass(a, b);
    double m1 = exp(mu + 0.5 * s * s) * normal_mass(a - s, b - s) / Z;
    double m2 = exp(2.0 * mu + 2.0 * s * s) * normal_mass(a - 2.0 * s, b - 2.0 * s) / Z;
    m = m1;
    v = m2 - m1 * m1;
    break;
  }
  case RC_DIST_UNIFORM:
    m = 0.5 * (d->min + d->max);
    v = (d->max - d->min) * (d->max - d->min) / 12.0;
    break;
  case RC_DIST_TRIANGULAR:
    a = d->min;
    b = d->max;
    r = d->mode;
    m = (a + b + r) / 3.0;
    v = (a * a + b * b + r * r - a * b - a * r - b * r) / 18.0;
    break;
  }
  if (mean) {
    *mean = m;
  }
  if (sd) {
    *sd = v > 0 ? sqrt(v) : 0.0;
  }
}

/* ------------------------------------------------------------------ */
/* sampler                                                              */

struct rc_study_sampler {
  size_t n;
  uint64_t seed;
  rc_study_dist *dists; /* n */
  double *chol;         /* n x n lower factor, NULL when independent */
};

rc_status rc_study_sampler_create(rc_study_sampler **out, const rc_study_dist *dists, size_t n,
                                  const double *corr, uint64_t seed, rc_error *err) {
  rc_status status = RC_OK;
  rc_study_sampler *s = NULL;
  *out = NULL;
  if (n == 0 || dists == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "a sampler needs at least one distribution (got %zu)", n);
  }
  s = rc_calloc(1, sizeof *s);
  RC_CHECK_ALLOC(s, sizeof *s);
  s->n = n;
  s->seed = seed;
  s->dists = rc_malloc(n * sizeof *s->dists);
  RC_CHECK_ALLOC(s->dists, n * sizeof *s->dists);
  memcpy(s->dists, dists, n * sizeof *s->dists);
  if (corr) {
    s->chol = rc_calloc(n * n, sizeof *s->chol);
    RC_CHECK_ALLOC(s->chol, n * n * sizeof *s->chol);
    double *L = s->chol;
    /* Cholesky-Banachiewicz: L_jj = sqrt(C_jj - sum_k L_jk^2),
     * L_ij = (C_ij - sum_k L_ik L_jk) / L_jj (i > j). */
    for (size_t j = 0; j < n; j++) {
      double t = corr[j * n + j];
      for (size_t k = 0; k < j; k++) {
        t -= L[j * n + k] * L[j * n + k];
      }
      if (!(t > 0)) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0,
                "the correlation matrix is not positive definite (Cholesky pivot %g at "
                "parameter %zu)",
                t, j + 1);
      }
      L[j * n + j] = sqrt(t);
      for (size_t i = j + 1; i < n; i++) {
        double v = corr[i * n + j];
        for (size_t k = 0; k < j; k++) {
          v -= L[i * n + k] * L[j * n + k];
        }
        L[i * n + j] = v / L[j * n + j];
      }
    }
  }
  *out = s;
  s = NULL;
cleanup:
  rc_study_sampler_destroy(&s);
  return status;
}

/*
 * Independent: x_j = Q_j(u_j), u_j = rc_study_sample_uniform(seed, stream, sample,
 * attempt, j).  Correlated: n_j = Phi^-1(u_j), z = L n, x_j = Q_j(Phi(z_j))
 * with Phi(z_j) kept inside [DBL_MIN, 1 - 2^-53] (Phi rounds to 1 beyond
 * z ~ 8.3, where Q_j would return NaN).
 */
void rc_study_sampler_draw(const rc_study_sampler *s, uint32_t stream, uint64_t sample,
                           uint32_t attempt, double *x) {
  size_t n = s->n;
  for (size_t j = 0; j < n; j++) {
    x[j] = rc_study_sample_uniform(s->seed, stream, sample, attempt, (uint32_t)j);
  }
  if (s->chol == NULL) {
    for (size_t j = 0; j < n; j++) {
      x[j] = rc_study_dist_quantile(&s->dists[j], x[j]);
    }
    return;
  }
  for (size_t j = 0; j < n; j++) {
    x[j] = rc_study_sample_normal_quantile(x[j]);
  }
  /* z = L n in place, from the last row up (row i uses n_0..n_i only) */
  for (size_t i = n; i-- > 0;) {
    double z = 0.0;
    for (size_t k = 0; k <= i; k++) {
      z += s->chol[i * n + k] * x[k];
    }
    x[i] = z;
  }
  const double hi = 1.0 - 0x1p-53;
  for (size_t j = 0; j < n; j++) {
    double u = rc_study_sample_normal_cdf(x[j]);
    u = u < DBL_MIN ? DBL_MIN : (u > hi ? hi : u);
    x[j] = rc_study_dist_quantile(&s->dists[j], u);
  }
}

size_t rc_study_sampler_size(const rc_study_sampler *s) {
  return s ? s->n : 0;
}

void rc_study_sampler_destroy(rc_study_sampler **sp) {
  if (sp == NULL || *sp == NULL) {
    return;
  }
  rc_free((*sp)->dists);
  rc_free((*sp)->chol);
  rc_free(*sp);
  *sp = NULL;
}

void rc_study_dist_describe(char *buf, size_t n, const rc_study_dist *d) {
  char tr[96] = "";
  switch (d->kind) {
  case RC_DIST_NORMAL:
  case RC_DIST_LOGNORMAL:
    if (isfinite(d->min) || isfinite(d->max)) {
      snprintf(tr, sizeof tr, ", truncated to [%g, %g]", d->min, d->max);
    }
    snprintf(buf, n, "%s(mean %g, sigma %g%s)", d->kind == RC_DIST_NORMAL ? "normal" : "lognormal",
             d->mean, d->sigma, tr);
    break;
  case RC_DIST_UNIFORM:
    snprintf(buf, n, "uniform[%g, %g]", d->min, d->max);
    break;
  case RC_DIST_TRIANGULAR:
    snprintf(buf, n, "triangular(%g, %g, %g)", d->min, d->mode, d->max);
    break;
  }
}

const char *rc_study_dist_kind_name(rc_study_dist_kind k) {
  switch (k) {
  case RC_DIST_NORMAL:
    return "normal";
  case RC_DIST_UNIFORM:
    return "uniform";
  case RC_DIST_LOGNORMAL:
    return "lognormal";
  case RC_DIST_TRIANGULAR:
    return "triangular";
  }
  return "?";
}
