/*
 * rc_sample.h -- reproducible samples of a study's parameters.
 *
 * Every uniform number is a pure function of (seed, stream, sample, attempt,
 * parameter): a counter-based generator (a 64-bit mixing hash of the counter,
 * SplitMix64 finaliser, Steele, Lea & Flood, OOPSLA 2014), mapped to the
 * open interval (0, 1).  Sample k therefore has the same values whichever
 * thread or process draws it, in whatever order.  Values follow by inverse
 * transform, x = Q(u) (rc_study_dist_quantile), and correlations by a Gaussian
 * copula: z = L n with L the Cholesky factor of the correlation matrix and
 * n_j = Phi^-1(u_j), then x_j = Q_j(Phi(z_j)).
 * Streams: 0 the Monte Carlo samples (and the A matrix of Saltelli's
 * scheme), 1 the B matrix.
 */
#ifndef RC_SAMPLE_H
#define RC_SAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "../study/rc_study_file.h"

/* u in (0, 1) for the counter; exactly reproducible. */
double rc_study_sample_uniform(uint64_t seed, uint32_t stream, uint64_t sample, uint32_t attempt,
                               uint32_t param);

/* Standard normal CDF Phi and its inverse (|error| < 1e-15 after one
 * Halley step on Acklam's approximation; cite). */
double rc_study_sample_normal_cdf(double z);
double rc_study_sample_normal_quantile(double u);

/* Inverse CDF of d at u in (0, 1), truncation included; and the CDF. */
double rc_study_dist_quantile(const rc_study_dist *d, double u);
double rc_study_dist_cdf(const rc_study_dist *d, double x);

/* Mean and standard deviation of d (truncation included), for tests and
 * reports. */
void rc_study_dist_moments(const rc_study_dist *d, double *mean, double *sd);

/* The distribution's name as the study file writes it ("normal", ...). */
const char *rc_study_dist_kind_name(rc_study_dist_kind k);

/* A one-line description into buf (n bytes), e.g. "uniform[0, 1]",
 * "normal(mean 0.6, sigma 0.1, truncated to [0, 1])". */
void rc_study_dist_describe(char *buf, size_t n, const rc_study_dist *d);

typedef struct rc_study_sampler rc_study_sampler;

/*
 * n distributions (copied), an optional n x n correlation matrix (row-major,
 * unit diagonal; NULL = independent), the seed.  Failure: RC_ERR_INPUT when
 * the correlation matrix is not positive definite, RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_study_sampler_create(rc_study_sampler **out, const rc_study_dist *dists,
                                               size_t n, const double *corr, uint64_t seed,
                                               rc_error *err);

/* x (n values) of sample `sample` of `stream`, attempt `attempt` (0 first;
 * a rejected sample is redrawn with attempt + 1).  Thread-safe. */
void rc_study_sampler_draw(const rc_study_sampler *s, uint32_t stream, uint64_t sample,
                           uint32_t attempt, double *x);

size_t rc_study_sampler_size(const rc_study_sampler *s);
void rc_study_sampler_destroy(rc_study_sampler **s);

#endif /* RC_SAMPLE_H */
