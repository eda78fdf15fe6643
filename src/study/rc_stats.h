/*
 * rc_stats.h -- summaries of Monte Carlo results and variance-based
 * sensitivity indices.  Every function is a deterministic function of its
 * input array in index order (so serial, threaded and MPI runs agree to the
 * bit once the samples are gathered in order).
 */
#ifndef RC_STATS_H
#define RC_STATS_H

#include <stddef.h>

#include "../core/rc_error.h"

#define RC_STATS_NQ 5
/* quantile levels of rc_study_summary.q: 0.025 0.16 0.5 0.84 0.975 */
extern const double rc_study_stats_qlevels[RC_STATS_NQ];

typedef struct rc_study_summary {
  size_t n;
  double mean, std;  /* sample mean, standard deviation (n - 1) */
  double mean_error; /* std / sqrt(n) */
  double std_error;  /* standard error of std (from the 4th central moment) */
  double min, max;
  double q[RC_STATS_NQ];       /* quantiles (type 7 interpolation) */
  double q_error[RC_STATS_NQ]; /* their standard errors (order-statistic interval, say which) */
} rc_study_summary;

/* Summary of x[0..n-1] (n >= 2; workspace: a sorted copy, allocated here).
 * Failure: RC_ERR_INPUT for n < 2 or a non-finite value, RC_ERR_NOMEM. */
RC_NODISCARD rc_status rc_study_summary_compute(rc_study_summary *out, const double *x, size_t n,
                                                rc_error *err);

/*
 * First-order and total Sobol' indices of d parameters from Saltelli's
 * scheme (Saltelli et al., Comput. Phys. Commun. 181 (2010) 259, Table 2:
 * S_i = (1/N) sum f(B)(f(A_B^i) - f(A)) / V  and Jansen's
 * ST_i = (1/2N) sum (f(A) - f(A_B^i))^2 / V, V the variance of f over A and B).
 * fA, fB: N values; fAB: d x N (row i = the matrix A with column i from B).
 * S1, ST, S1_err, ST_err: d values (errors: standard errors by the bootstrap
 * or the delta method; say which).  Failure: RC_ERR_INPUT for N < 2 or zero
 * variance.
 */
RC_NODISCARD rc_status rc_study_sobol_indices(double *S1, double *ST, double *S1_err,
                                              double *ST_err, const double *fA, const double *fB,
                                              const double *fAB, size_t N, size_t d, rc_error *err);

/* Histogram of x into nbin equal bins over [lo, hi]; counts: nbin values. */
void rc_study_stats_histogram(size_t *counts, size_t nbin, double lo, double hi, const double *x,
                              size_t n);

#endif /* RC_STATS_H */
