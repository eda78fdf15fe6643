/*
 * rc_study_summary.c -- statistics of a complete study block, always over
 * the groups in index order (rc_study.h): the summaries of the A rows,
 * Sobol' indices of a Saltelli block, the running mean and deviation, the
 * largest value of an output, and the surrogate's check against exact
 * re-evaluations.
 */
#include "rc_study.h"
#include "rc_study_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "../core/rc_csv.h"

/* ------------------------------------------------------------ statistics */

rc_status rc_study_summarize(const rc_study_block *b, const rc_study_problem *p,
                             rc_study_summary *out, rc_error *err) {
  rc_status status = RC_OK;
  size_t n = (size_t)(b->hi - b->lo);
  double *x = rc_malloc((n > 0 ? n : 1) * sizeof *x);
  RC_CHECK_ALLOC(x, n * sizeof *x);
  for (size_t o = 0; o < b->noutput; o++) {
    rc_study_column(b, 0, o, x);
    status = rc_study_summary_compute(&out[o], x, n, err);
    if (status != RC_OK) {
      rc_study__prefix_error(err, "output %s", rc_study_setup_output_name(p->setup, o));
      goto cleanup;
    }
  }
cleanup:
  rc_free(x);
  return status;
}

rc_status rc_study_sobol(const rc_study_block *b, double *S1, double *ST, double *S1_err,
                         double *ST_err, int *constant, rc_error *err) {
  rc_status status = RC_OK;
  size_t n = (size_t)(b->hi - b->lo), d = b->nparam;
  double *fA = NULL, *fB = NULL, *fAB = NULL;
  if (b->rows != d + 2 || b->vrows != 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "Sobol' indices need a study run with --sobol");
  }
  if (n < 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "Sobol' indices need at least 2 samples, got %zu", n);
  }
  fA = rc_malloc(n * sizeof *fA);
  fB = rc_malloc(n * sizeof *fB);
  fAB = rc_malloc(n * d * sizeof *fAB);
  RC_CHECK_ALLOC(fA && fB && fAB ? fA : NULL, n * (d + 2) * sizeof(double));
  for (size_t o = 0; o < b->noutput; o++) {
    rc_study_column(b, 0, o, fA);
    rc_study_column(b, 1, o, fB);
    int same = 1;
    for (size_t k = 0; k < n && same; k++) {
      same = fA[k] == fA[0] && fB[k] == fA[0];
    }
    constant[o] = same;
    if (same) {
      for (size_t i = 0; i < d; i++) {
        S1[o * d + i] = ST[o * d + i] = S1_err[o * d + i] = ST_err[o * d + i] = NAN;
      }
      continue;
    }
    for (size_t i = 0; i < d; i++) {
      rc_study_column(b, 2 + i, o, fAB + i * n);
    }
    RC_TRY(rc_study_sobol_indices(S1 + o * d, ST + o * d, S1_err + o * d, ST_err + o * d, fA, fB,
                                  fAB, n, d, err));
  }
cleanup:
  rc_free(fA);
  rc_free(fB);
  rc_free(fAB);
  return status;
}

size_t rc_study_convergence(const double *x, size_t n, size_t npoint, size_t *count, double *mean,
                            double *std, double *merr) {
  if (n < 2 || npoint < 2) {
    return 0;
  }
  size_t j = 0, next = 2;
  double m = 0.0, m2 = 0.0, ln = log((double)n / 2.0);
  for (size_t k = 1; k <= n; k++) {
    double delta = x[k - 1] - m;
    m += delta / (double)k;
    m2 += delta * (x[k - 1] - m);
    if (k == next || k == n) {
      double s = sqrt(m2 / (double)(k - 1));
      count[j] = k;
      mean[j] = m;
      std[j] = s;
      merr[j] = s / sqrt((double)k);
      j++;
      if (k == n || j == npoint) {
        break;
      }
      /* the next point: 2 (n / 2)^(j / (npoint - 1)), at least k + 1 */
      double t = 2.0 * exp(ln * (double)j / (double)(npoint - 1));
      size_t nx = (size_t)llround(t);
      next = nx > k ? nx : k + 1;
      if (next > n) {
        next = n;
      }
    }
  }
  return j;
}

double rc_study_column_max(const rc_study_block *b, size_t o) {
  double m = 0.0;
  size_t n = (size_t)(b->hi - b->lo);
  for (size_t k = 0; k < n * b->rows; k++) {
    double v = b->outputs[k * b->noutput + o];
    m = v > m ? v : m;
  }
  return m;
}

rc_status rc_study_surrogate_check(const rc_study_block *b, const rc_study_problem *p, int threads,
                                   size_t *ncheck, double *max_err, double *rms_err,
                                   rc_error *err) {
  rc_status status = RC_OK;
  size_t no = b->noutput, d = b->nparam;
  double *y = NULL, *xs = NULL, *ye = NULL;
  size_t nc = (size_t)(p->file->check_samples < b->nsample ? p->file->check_samples : b->nsample);
  *ncheck = nc;
  for (size_t o = 0; o < no; o++) {
    max_err[o] = rms_err[o] = 0.0;
  }
  y = rc_malloc((no ? no : 1) * sizeof *y);
  RC_CHECK_ALLOC(y, (no ? no : 1) * sizeof *y);
  if (nc == 0) {
    goto cleanup;
  }
  /* the check rows (row A of the first groups) evaluated exactly, in parallel */
  xs = rc_malloc(nc * d * sizeof *xs);
  ye = rc_malloc(nc * no * sizeof *ye);
  RC_CHECK_ALLOC(xs && ye ? xs : NULL, nc * (d + no) * sizeof(double));
  for (size_t k = 0; k < nc; k++) {
    memcpy(xs + k * d, b->values + k * b->vrows * d, d * sizeof *xs);
  }
  RC_TRY(rc_study_evaluate_rows(p->setup, xs, nc, d, threads, 1, ye, err));
  for (size_t k = 0; k < nc; k++) {
    const double *ys = b->outputs + k * b->rows * no;
    memcpy(y, ye + k * no, no * sizeof *y);
    for (size_t o = 0; o < no; o++) {
      double e = fabs(ys[o] - y[o]);
      max_err[o] = fmax(max_err[o], e);
      rms_err[o] += e * e;
    }
  }
  for (size_t o = 0; o < no; o++) {
    rms_err[o] = sqrt(rms_err[o] / (double)nc);
  }
cleanup:
  rc_free(xs);
  rc_free(ye);
  rc_free(y);
  return status;
}

void rc_study_write_csv(FILE *fp, const rc_study_block *b, const rc_study_problem *p) {
  size_t d = b->nparam;
  fprintf(fp, "sample");
  for (size_t i = 0; i < d; i++) {
    fputc(',', fp);
    rc_csv_field(fp, p->file->params[i].name); /* RFC 4180 quoting */
  }
  for (size_t o = 0; o < p->nuser; o++) {
    fputc(',', fp);
    rc_csv_field(fp, p->output_names[o]);
  }
  fprintf(fp, "\n");
  for (uint64_t k = 0; k < b->hi; k++) {
    fprintf(fp, "%llu", (unsigned long long)k);
    const double *v = b->values + k * b->vrows * d;
    for (size_t i = 0; i < d; i++) {
      fprintf(fp, ",%.17g", v[i]);
    }
    const double *y = b->outputs + k * b->rows * b->noutput;
    for (size_t o = 0; o < p->nuser; o++) {
      fprintf(fp, ",%.17g", y[o]);
    }
    fprintf(fp, "\n");
  }
}
