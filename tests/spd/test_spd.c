/*
 * test_spd.c -- CHOLMOD and PCG solves of SPD systems with a known answer:
 * A = the 2-D five-point Laplacian on an m x m grid plus a diagonal shift,
 * x* chosen in the test, b = A x* computed here by a dense-free matvec.
 */
#include <stdlib.h>
#include <string.h>

#include "spd/rc_spd.h"
#include "rc_test.h"

typedef struct laplace {
  size_t n;
  int64_t *colptr, *row;
  double *val;
} laplace;

/* Upper triangle, column j: neighbours i < j (left, below), then the diagonal. */
static void build(laplace *L, size_t m, double shift) {
  size_t n = m * m;
  L->n = n;
  L->colptr = malloc((n + 1) * sizeof(int64_t));
  L->row = malloc(3 * n * sizeof(int64_t));
  L->val = malloc(3 * n * sizeof(double));
  size_t k = 0;
  for (size_t j = 0; j < n; j++) {
    L->colptr[j] = (int64_t)k;
    size_t gx = j % m, gy = j / m;
    if (gy > 0) {
      L->row[k] = (int64_t)(j - m);
      L->val[k++] = -1.0;
    }
    if (gx > 0) {
      L->row[k] = (int64_t)(j - 1);
      L->val[k++] = -1.0;
    }
    L->row[k] = (int64_t)j;
    L->val[k++] = 4.0 + shift;
  }
  L->colptr[n] = (int64_t)k;
}

static void matvec(const laplace *L, size_t m, double shift, const double *x, double *y) {
  for (size_t j = 0; j < L->n; j++) {
    size_t gx = j % m, gy = j / m;
    double s = (4.0 + shift) * x[j];
    s -= gx > 0 ? x[j - 1] : 0.0;
    s -= gx + 1 < m ? x[j + 1] : 0.0;
    s -= gy > 0 ? x[j - m] : 0.0;
    s -= gy + 1 < m ? x[j + m] : 0.0;
    y[j] = s;
  }
}

static void run(rc_spd_method method, const char *name) {
  const size_t m = 40, nrhs = 3;
  const double shift = 0.01;
  laplace L;
  build(&L, m, shift);
  size_t n = L.n;
  double *xs = malloc(n * nrhs * sizeof *xs), *b = malloc(n * nrhs * sizeof *b),
         *x = malloc(n * nrhs * sizeof *x);
  for (size_t k = 0; k < nrhs; k++) {
    for (size_t i = 0; i < n; i++) {
      xs[k * n + i] = sin(0.1 * (double)i + (double)k) + (double)k;
    }
    matvec(&L, m, shift, xs + k * n, b + k * n);
  }
  rc_spd_matrix a = {n, L.colptr, L.row, L.val};
  rc_spd_options opt;
  rc_spd_options_default(&opt);
  opt.method = method;
  rc_spd *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_spd_create(&s, &a, &opt, &err);
  RC_CHECK(st == RC_OK, "%s create: %s", name, err.message);
  if (st == RC_OK) {
    st = rc_spd_solve(s, x, b, nrhs, &err);
    RC_CHECK(st == RC_OK, "%s solve: %s", name, err.message);
    double worst = 0;
    for (size_t i = 0; i < n * nrhs; i++) {
      worst = fmax(worst, fabs(x[i] - xs[i]) / (1.0 + fabs(xs[i])));
    }
    RC_CHECK(worst < 1e-9, "%s: worst error %g", name, worst);
    rc_spd_info info;
    rc_spd_get_info(s, &info);
    RC_CHECK(method != RC_SPD_CHOLMOD || info.nnz_l >= (double)n, "%s: nnz(L) %g", name,
             info.nnz_l);
    /* in-place solve (x aliases b) gives the same answer */
    memcpy(x, b, n * sizeof *x);
    st = rc_spd_solve(s, x, x, 1, &err);
    double w2 = 0;
    for (size_t i = 0; i < n; i++) {
      w2 = fmax(w2, fabs(x[i] - xs[i]) / (1.0 + fabs(xs[i])));
    }
    RC_CHECK(st == RC_OK && w2 < 1e-9, "%s in place: worst %g", name, w2);
  }
  rc_spd_destroy(&s);
  RC_CHECK(s == NULL, "destroy sets NULL");
  free(xs);
  free(b);
  free(x);
  free(L.colptr);
  free(L.row);
  free(L.val);
}

static void not_spd(void) {
  /* [[1, 2], [2, 1]] has eigenvalues 3 and -1 */
  int64_t colptr[3] = {0, 1, 3}, row[3] = {0, 0, 1};
  double val[3] = {1, 2, 1};
  rc_spd_matrix a = {2, colptr, row, val};
  rc_spd *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_spd_options opt;
  rc_spd_options_default(&opt);
  opt.method = RC_SPD_CHOLMOD;
  rc_status st = rc_spd_create(&s, &a, &opt, &err);
  RC_CHECK(st == RC_ERR_NUMERIC && s == NULL, "indefinite matrix: status %d (%s)", (int)st,
           err.message);
}

static void auto_fallback(void) {
  /* a memory limit of 1 byte forces PCG in AUTO mode, with a message */
  laplace L;
  build(&L, 10, 0.5);
  rc_spd_matrix a = {L.n, L.colptr, L.row, L.val};
  rc_spd_options opt;
  rc_spd_options_default(&opt);
  opt.radiosity_memory = 1;
  rc_spd *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_spd_create(&s, &a, &opt, &err);
  rc_spd_info info;
  if (st == RC_OK) {
    rc_spd_get_info(s, &info);
    RC_CHECK(strcmp(info.method, "pcg") == 0 && info.message[0], "fallback to pcg: %s",
             info.method);
  }
  RC_CHECK(st == RC_OK, "create: %s", err.message);
  rc_spd_destroy(&s);
  free(L.colptr);
  free(L.row);
  free(L.val);
}

/* rc_spd_create_like: the same pattern with other values (shift 0.5 instead
 * of 0.01) reuses the analysis and solves to the known answer; a different
 * pattern (another grid) analyses afresh. */
static void like(void) {
  const size_t m = 30;
  laplace L0, L1, L2;
  build(&L0, m, 0.01);
  build(&L1, m, 0.5);
  build(&L2, m + 1, 0.5);
  rc_spd_matrix a0 = {L0.n, L0.colptr, L0.row, L0.val};
  rc_spd_matrix a1 = {L1.n, L1.colptr, L1.row, L1.val};
  rc_spd_matrix a2 = {L2.n, L2.colptr, L2.row, L2.val};
  rc_spd_options opt;
  rc_spd_options_default(&opt);
  opt.method = RC_SPD_CHOLMOD;
  rc_spd *s0 = NULL, *s1 = NULL, *s2 = NULL;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_spd_create(&s0, &a0, &opt, &err) == RC_OK, "base: %s", err.message);
  RC_CHECK(rc_spd_create_like(&s1, &a1, s0, &opt, &err) == RC_OK, "like: %s", err.message);
  RC_CHECK(rc_spd_create_like(&s2, &a2, s0, &opt, &err) == RC_OK, "other: %s", err.message);
  if (s0 && s1 && s2) {
    rc_spd_info i1, i2;
    rc_spd_get_info(s1, &i1);
    rc_spd_get_info(s2, &i2);
    RC_CHECK(i1.reused_analysis == 1, "the same pattern reuses the analysis");
    RC_CHECK(i2.reused_analysis == 0, "another pattern is analysed afresh");
    size_t n = L1.n;
    double *xs = malloc(n * sizeof *xs), *b = malloc(n * sizeof *b), *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) {
      xs[i] = cos(0.05 * (double)i);
    }
    matvec(&L1, m, 0.5, xs, b);
    RC_CHECK(rc_spd_solve(s1, x, b, 1, &err) == RC_OK, "solve");
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
      worst = fmax(worst, fabs(x[i] - xs[i]));
    }
    RC_CHECK(worst < 1e-10, "reused analysis solves the new values (worst %g)", worst);
    free(xs);
    free(b);
    free(x);
  }
  rc_spd_destroy(&s0);
  rc_spd_destroy(&s1);
  rc_spd_destroy(&s2);
  laplace *ls[3] = {&L0, &L1, &L2};
  for (int k = 0; k < 3; k++) {
    free(ls[k]->colptr);
    free(ls[k]->row);
    free(ls[k]->val);
  }
}

int main(void) {
  run(RC_SPD_CHOLMOD, "cholmod");
  run(RC_SPD_PCG, "pcg");
  not_spd();
  auto_fallback();
  like();
  return rc_test_summary("spd");
}
