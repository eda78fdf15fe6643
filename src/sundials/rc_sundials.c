/*
 * rc_sundials.c -- KINSOL and CVODE behind plain-array callbacks (see
 * rc_sundials.h for the equations (Eqs. T6–T8) and the API): the helpers both
 * solvers share (rc_sundials_impl.h).  KINSOL is in rc_sundials_steady.c,
 * CVODE in rc_sundials_transient.c.
 *
 * Each object holds: a SUNContext; serial N_Vectors; one SUNMatrix_Sparse
 * (CSR) built from the copied pattern -- the Jacobian in direct mode, the
 * preconditioner P in Krylov mode; the linear solver given to KINSOL/CVODE
 * (SUNLinSol_KLU or SUNLinSol_SPGMR) and, in Krylov mode with a matrix
 * callback, a second SUNLinSol_KLU that factorises P in the preconditioner
 * setup and applies P^-1 in the preconditioner solve.  SUNMatZero_Sparse
 * (called by KINLS/CVLS before a Jacobian evaluation) clears the index
 * arrays too, so the pattern is written back before every fill; since it
 * never changes, KLU's symbolic analysis of the first factorisation is
 * reused by every refactorisation.
 *
 * Callback failures are recorded in the object (the first one wins) and
 * reported as -1 (unrecoverable) to SUNDIALS; non-finite residuals or
 * right-hand sides as +1 (recoverable).  After KINSol/CVode returns, the
 * recorded failure takes precedence over SUNDIALS' flag.  SUNDIALS' own
 * error messages go to a handler that keeps the last one for our message
 * instead of printing it.
 */
#include "rc_sundials_impl.h"
#include "../core/rc_alloc.h"

const char *rc_sundials_version(void) {
  return SUNDIALS_VERSION;
}

/* ---------------------------------------------------------------- shared */

void rc_sundials_pattern_free(rc_sundials_csr *p) {
  rc_free(p->rowptr);
  rc_free(p->col);
  rc_free(p->diag);
  memset(p, 0, sizeof *p);
}

rc_status rc_sundials_pattern_copy(rc_sundials_csr *p, size_t n, const rc_sundials_pattern *src,
                                   rc_error *err) {
  rc_status status = RC_OK;
  memset(p, 0, sizeof *p);
  if (src->rowptr == NULL || src->col == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "a matrix callback needs a pattern (rowptr and col)");
  }
  if (src->rowptr[0] != 0 || src->rowptr[n] < (int64_t)n) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "pattern: rowptr[0] = %lld must be 0 and rowptr[n] = %lld at least n = %zu (the "
            "diagonal)",
            (long long)src->rowptr[0], (long long)src->rowptr[n], n);
  }
  p->n = n;
  p->nnz = (size_t)src->rowptr[n];
  p->rowptr = rc_malloc((n + 1) * sizeof *p->rowptr);
  p->col = rc_malloc(p->nnz * sizeof *p->col);
  p->diag = rc_malloc(n * sizeof *p->diag);
  RC_CHECK_ALLOC(p->rowptr != NULL && p->col != NULL && p->diag != NULL ? p->rowptr : NULL,
                 (n + 1 + p->nnz) * sizeof(sunindextype) + n * sizeof(size_t));
  for (size_t i = 0; i < n; i++) {
    int64_t a = src->rowptr[i], b = src->rowptr[i + 1];
    if (b < a || b > (int64_t)p->nnz) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "pattern: row %zu has rowptr %lld .. %lld (nnz %zu)", i,
              (long long)a, (long long)b, p->nnz);
    }
    int have_diag = 0;
    for (int64_t q = a; q < b; q++) {
      int64_t c = src->col[q];
      if (c < 0 || c >= (int64_t)n || (q > a && c <= src->col[q - 1])) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0,
                "pattern: row %zu, entry %lld has column %lld (columns must be strictly "
                "increasing and in 0 .. %zu)",
                i, (long long)(q - a), (long long)c, n - 1);
      }
      if (c == (int64_t)i) {
        have_diag = 1;
        p->diag[i] = (size_t)q;
      }
      p->col[q] = (sunindextype)c;
    }
    if (!have_diag) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "pattern: row %zu lacks its diagonal entry", i);
    }
    p->rowptr[i] = (sunindextype)a;
  }
  p->rowptr[n] = (sunindextype)p->nnz;
cleanup:
  if (status != RC_OK) {
    rc_sundials_pattern_free(p);
  }
  return status;
}

/* Write the pattern into A and zero its values. */
void rc_sundials_pattern_load(const rc_sundials_csr *p, SUNMatrix A) {
  memcpy(SUNSparseMatrix_IndexPointers(A), p->rowptr, (p->n + 1) * sizeof *p->rowptr);
  memcpy(SUNSparseMatrix_IndexValues(A), p->col, p->nnz * sizeof *p->col);
  memset(SUNSparseMatrix_Data(A), 0, p->nnz * sizeof(double));
}

/* The first non-finite value of v[0..n), or SIZE_MAX. */
size_t rc_sundials_first_nonfinite(const double *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(v[i])) {
      return i;
    }
  }
  return SIZE_MAX;
}

void rc_sundials_cb_reset(rc_sundials_cb *c) {
  c->status = RC_OK;
  rc_error_clear(&c->err);
  c->sunmsg[0] = '\0';
  c->note[0] = '\0';
}

int rc_sundials_cb_fail(rc_sundials_cb *c, rc_status st, const rc_error *e, const char *what) {
  if (c->status == RC_OK) {
    c->status = st;
    c->err = *e;
    if (c->err.status == RC_OK) {
      rc_error_set(&c->err, st, NULL, 0, "the %s callback failed (%s) without a message", what,
                   rc_status_message(st));
    }
  }
  return -1;
}

void rc_sundials_sun_err_handler(int code, const char *module, const char *function, char *msg,
                                 void *data) {
  rc_sundials_cb *c = data;
  snprintf(c->sunmsg, sizeof c->sunmsg, "%s: %s: %s (flag %d)", module ? module : "SUNDIALS",
           function ? function : "?", msg ? msg : "", code);
}

/* Copy SUNDIALS' malloc'd flag name into buf. */
void rc_sundials_flag_name(char *buf, size_t n, char *name) {
  snprintf(buf, n, "%s", name ? name : "UNKNOWN");
  rc_free(name);
}

/* KLU's status after a failed factorisation, as words; 1 when KLU ran out
 * of memory (the failure is then RC_ERR_NOMEM, not a convergence failure). */
int rc_sundials_klu_note(rc_sundials_cb *c, SUNLinearSolver klu, const char *what) {
  sun_klu_common *common = SUNLinSol_KLUGetCommon(klu);
  long st = common ? (long)common->status : 0L;
  char why[64] = "";
  if (st == KLU_SINGULAR) {
    snprintf(why, sizeof why, ": singular matrix");
  } else if (st == KLU_OUT_OF_MEMORY) {
    /* KLU allocates through rc_alloc (SuiteSparse_config, src/spd): its failed request */
    snprintf(why, sizeof why, ": out of memory, %zu bytes", rc_alloc_failed_bytes());
  }
  snprintf(c->note, sizeof c->note, "KLU could not factorise the %s (KLU status %ld%s)", what, st,
           why);
  return st == KLU_OUT_OF_MEMORY;
}

/* " (detail)" parts for a message. */
void rc_sundials_details(char *buf, size_t n, const rc_sundials_cb *c) {
  buf[0] = '\0';
  if (c->note[0]) {
    snprintf(buf, n, "; %s", c->note);
  }
  if (c->sunmsg[0]) {
    size_t l = strlen(buf);
    snprintf(buf + l, n - l, "; %s", c->sunmsg);
  }
}

/* SUNLinSol's flags by number (rc_sundials_flag_name_fn). */
char *rc_sundials_sunls_flag_name(long int flag) {
  (void)flag;
  return NULL; /* SUNLinSol has no flag-name function: the number is printed */
}

/* A SUNDIALS set-up call failed: RC_ERR_NOMEM for a *_MEM_FAIL flag,
 * RC_ERR_LIBRARY otherwise, naming the flag. */
rc_status rc_sundials_setup_failed(rc_error *err, int flag, const char *what,
                                   rc_sundials_flag_name_fn fn, const rc_sundials_cb *cb) {
  char name[48];
  char *nm = fn(flag);
  snprintf(name, sizeof name, "%s", nm ? nm : "SUNLinSol flag");
  rc_free(nm);
  rc_status st = strstr(name, "MEM_FAIL") ? RC_ERR_NOMEM : RC_ERR_LIBRARY;
  return rc_error_set(err, st, NULL, 0, "SUNDIALS %s failed with %s (%d)%s%s", what, name, flag,
                      cb->sunmsg[0] ? ": " : "", cb->sunmsg);
}
