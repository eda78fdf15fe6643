/*
 * rc_sundials.c -- KINSOL and CVODE behind plain-array callbacks (see
 * rc_sundials.h for the equations (T6)-(T8) and the API).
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
#include "rc_sundials.h"
#include "../core/rc_alloc.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

const char *rc_sundials_version(void) {
  return SUNDIALS_VERSION;
}

/* ---------------------------------------------------------------- shared */

#define MSG_MAX 400

/* A validated copy of a CSR pattern, with the diagonal's position per row. */
typedef struct pattern {
  size_t n, nnz;
  sunindextype *rowptr, *col;
  size_t *diag;
} pattern;

static void pattern_free(pattern *p) {
  rc_free(p->rowptr);
  rc_free(p->col);
  rc_free(p->diag);
  memset(p, 0, sizeof *p);
}

static rc_status pattern_copy(pattern *p, size_t n, const rc_sundials_pattern *src, rc_error *err) {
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
    pattern_free(p);
  }
  return status;
}

/* Write the pattern into A and zero its values. */
static void pattern_load(const pattern *p, SUNMatrix A) {
  memcpy(SUNSparseMatrix_IndexPointers(A), p->rowptr, (p->n + 1) * sizeof *p->rowptr);
  memcpy(SUNSparseMatrix_IndexValues(A), p->col, p->nnz * sizeof *p->col);
  memset(SUNSparseMatrix_Data(A), 0, p->nnz * sizeof(double));
}

/* The first non-finite value of v[0..n), or SIZE_MAX. */
static size_t first_nonfinite(const double *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(v[i])) {
      return i;
    }
  }
  return SIZE_MAX;
}

/* State shared by both solvers: the first callback failure and messages. */
typedef struct cbstate {
  rc_status status;
  rc_error err;
  char sunmsg[MSG_MAX]; /* SUNDIALS' last error message */
  char note[MSG_MAX];   /* our last remark: non-finite value, KLU failure */
} cbstate;

static void cb_reset(cbstate *c) {
  c->status = RC_OK;
  rc_error_clear(&c->err);
  c->sunmsg[0] = '\0';
  c->note[0] = '\0';
}

static int cb_fail(cbstate *c, rc_status st, const rc_error *e, const char *what) {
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

static void sun_err_handler(int code, const char *module, const char *function, char *msg,
                            void *data) {
  cbstate *c = data;
  snprintf(c->sunmsg, sizeof c->sunmsg, "%s: %s: %s (flag %d)", module ? module : "SUNDIALS",
           function ? function : "?", msg ? msg : "", code);
}

/* Copy SUNDIALS' malloc'd flag name into buf. */
static void flag_name(char *buf, size_t n, char *name) {
  snprintf(buf, n, "%s", name ? name : "UNKNOWN");
  rc_free(name);
}

/* KLU's status after a failed factorisation, as words. */
static void klu_note(cbstate *c, SUNLinearSolver klu, const char *what) {
  sun_klu_common *common = SUNLinSol_KLUGetCommon(klu);
  long st = common ? (long)common->status : 0L;
  snprintf(c->note, sizeof c->note, "KLU could not factorise the %s (KLU status %ld%s)", what, st,
           st == KLU_SINGULAR ? ": singular matrix" : "");
}

/* " (detail)" parts for a message. */
static void details(char *buf, size_t n, const cbstate *c) {
  buf[0] = '\0';
  if (c->note[0]) {
    snprintf(buf, n, "; %s", c->note);
  }
  if (c->sunmsg[0]) {
    size_t l = strlen(buf);
    snprintf(buf + l, n - l, "; %s", c->sunmsg);
  }
}

/* ----------------------------------------------------------------- steady */

struct rc_sundials_steady {
  SUNContext sun;
  void *kin;
  N_Vector u, uscale, fscale, tmp, constraints;
  SUNMatrix A;         /* direct: Jacobian; Krylov: preconditioner P */
  SUNLinearSolver ls;  /* KLU (direct) or SPGMR (Krylov) */
  SUNLinearSolver klu; /* Krylov: KLU for P */
  rc_sundials_steady_problem prob;
  rc_sundials_steady_options opt;
  pattern pat;
  double *last_x, *last_r; /* the last finite residual evaluation */
  int have_last;
  size_t nres, njvp, nmat;
  cbstate cb;
};

void rc_sundials_steady_options_default(rc_sundials_steady_options *opt) {
  opt->method = RC_SUNDIALS_NEWTON_KRYLOV;
  opt->heat_tolerance = 1e-9;
  opt->max_newton = 50;
  opt->max_linear_iterations = 100;
  opt->krylov_dim = 30;
  opt->line_search = 1;
  opt->setup_interval = 1;
  opt->x_typical = 1.0;
  opt->step_tolerance = 0.0;
  opt->positive = 0;
}

static int kin_residual(N_Vector u, N_Vector f, void *data) {
  rc_sundials_steady *s = data;
  const double *x = N_VGetArrayPointer(u);
  double *r = N_VGetArrayPointer(f);
  rc_error e;
  rc_error_clear(&e);
  s->nres++;
  rc_status st = s->prob.residual(s->prob.ctx, x, r, &e);
  if (st != RC_OK) {
    return cb_fail(&s->cb, st, &e, "residual");
  }
  size_t bad = first_nonfinite(r, s->prob.n);
  if (bad != SIZE_MAX) {
    snprintf(s->cb.note, sizeof s->cb.note, "residual %zu is %g at x[%zu] = %g", bad, r[bad], bad,
             x[bad]);
    return 1;
  }
  memcpy(s->last_x, x, s->prob.n * sizeof *x);
  memcpy(s->last_r, r, s->prob.n * sizeof *r);
  s->have_last = 1;
  return 0;
}

/* Fill A with the matrix callback at x; -1 on failure. */
static int steady_fill(rc_sundials_steady *s, const double *x, SUNMatrix A) {
  rc_error e;
  rc_error_clear(&e);
  pattern_load(&s->pat, A);
  s->nmat++;
  double *val = SUNSparseMatrix_Data(A);
  rc_status st = s->prob.matrix(s->prob.ctx, x, val, &e);
  if (st != RC_OK) {
    return cb_fail(&s->cb, st, &e, "matrix");
  }
  size_t bad = first_nonfinite(val, s->pat.nnz);
  if (bad != SIZE_MAX) {
    rc_error_set(&e, RC_ERR_NUMERIC, NULL, 0, "matrix value %zu of the pattern is %g", bad,
                 val[bad]);
    return cb_fail(&s->cb, RC_ERR_NUMERIC, &e, "matrix");
  }
  return 0;
}

static int kin_jac(N_Vector u, N_Vector fu, SUNMatrix J, void *data, N_Vector t1, N_Vector t2) {
  (void)fu;
  (void)t1;
  (void)t2;
  return steady_fill(data, N_VGetArrayPointer(u), J);
}

static int kin_psetup(N_Vector u, N_Vector us, N_Vector fv, N_Vector fs, void *data) {
  rc_sundials_steady *s = data;
  (void)us;
  (void)fv;
  (void)fs;
  if (steady_fill(s, N_VGetArrayPointer(u), s->A) != 0) {
    return -1;
  }
  if (SUNLinSolSetup(s->klu, s->A) != 0) {
    klu_note(&s->cb, s->klu, "preconditioner");
    return -1;
  }
  return 0;
}

static int kin_psolve(N_Vector u, N_Vector us, N_Vector fv, N_Vector fs, N_Vector v, void *data) {
  rc_sundials_steady *s = data;
  (void)u;
  (void)us;
  (void)fv;
  (void)fs;
  if (SUNLinSolSolve(s->klu, s->A, s->tmp, v, 0.0) != 0) {
    snprintf(s->cb.note, sizeof s->cb.note, "KLU solve with the preconditioner failed");
    return -1;
  }
  N_VScale(1.0, s->tmp, v);
  return 0;
}

static int kin_jtimes(N_Vector v, N_Vector jv, N_Vector u, booleantype *new_u, void *data) {
  rc_sundials_steady *s = data;
  rc_error e;
  rc_error_clear(&e);
  (void)new_u;
  s->njvp++;
  rc_status st = s->prob.jvp(s->prob.ctx, N_VGetArrayPointer(u), N_VGetArrayPointer(v),
                             N_VGetArrayPointer(jv), &e);
  return st == RC_OK ? 0 : cb_fail(&s->cb, st, &e, "jvp");
}

/* A SUNDIALS set-up call failed: RC_ERR_NOMEM for a *_MEM_FAIL flag,
 * RC_ERR_LIBRARY otherwise, naming the flag. */
typedef char *(*flag_name_fn)(long int flag);

static char *sunls_flag_name(long int flag) {
  (void)flag;
  return NULL; /* SUNLinSol has no flag-name function: the number is printed */
}

static rc_status setup_failed(rc_error *err, int flag, const char *what, flag_name_fn fn,
                              const cbstate *cb) {
  char name[48];
  char *nm = fn(flag);
  snprintf(name, sizeof name, "%s", nm ? nm : "SUNLinSol flag");
  rc_free(nm);
  rc_status st = strstr(name, "MEM_FAIL") ? RC_ERR_NOMEM : RC_ERR_LIBRARY;
  return rc_error_set(err, st, NULL, 0, "SUNDIALS %s failed with %s (%d)%s%s", what, name, flag,
                      cb->sunmsg[0] ? ": " : "", cb->sunmsg);
}

#define SUN_CALL(call, what, fn, cb)                                                               \
  do {                                                                                             \
    int flag_ = (call);                                                                            \
    if (flag_ != 0) {                                                                              \
      status = setup_failed(err, flag_, what, fn, cb);                                             \
      goto cleanup;                                                                                \
    }                                                                                              \
  } while (0)

#define SUN_NEW(ptr, what)                                                                         \
  do {                                                                                             \
    if ((ptr) == NULL) {                                                                           \
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "SUNDIALS could not create the %s (out of memory?)", what);   \
    }                                                                                              \
  } while (0)

rc_status rc_sundials_steady_create(rc_sundials_steady **out,
                                    const rc_sundials_steady_problem *prob,
                                    const rc_sundials_steady_options *opt, rc_error *err) {
  rc_status status = RC_OK;
  rc_sundials_steady *s = NULL;
  *out = NULL;
  rc_sundials_steady_options dflt;
  if (opt == NULL) {
    rc_sundials_steady_options_default(&dflt);
    opt = &dflt;
  }
  int direct = opt->method == RC_SUNDIALS_NEWTON_DIRECT;
  if (prob->n == 0 || prob->residual == NULL || (direct && prob->matrix == NULL)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "steady solver: n = %zu (>= 1), residual %s, matrix %s (required in direct mode)",
            prob->n, prob->residual ? "given" : "missing", prob->matrix ? "given" : "missing");
  }
  if (opt->method != RC_SUNDIALS_NEWTON_KRYLOV && !direct) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "steady solver: unknown method %d", (int)opt->method);
  }
  if (!(opt->heat_tolerance > 0.0) || opt->max_newton < 1 || opt->krylov_dim < 1 ||
      opt->max_linear_iterations < 1 || opt->setup_interval < 1 || !(opt->x_typical > 0.0) ||
      !(opt->step_tolerance >= 0.0) || opt->max_newton > (size_t)LONG_MAX ||
      opt->krylov_dim > (size_t)INT_MAX || opt->setup_interval > (size_t)LONG_MAX) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "steady solver options out of range: ftol %g (> 0), max_iterations %zu, "
            "max_linear_iterations %zu, krylov_dim %zu, setup_interval %zu (all >= 1), "
            "x_typical %g (> 0), step_tolerance %g (>= 0)",
            opt->heat_tolerance, opt->max_newton, opt->max_linear_iterations, opt->krylov_dim,
            opt->setup_interval, opt->x_typical, opt->step_tolerance);
  }
  s = rc_calloc(1, sizeof *s);
  RC_CHECK_ALLOC(s, sizeof *s);
  s->prob = *prob;
  s->opt = *opt;
  cb_reset(&s->cb);
  size_t n = prob->n;
  if (prob->matrix != NULL) {
    RC_TRY(pattern_copy(&s->pat, n, &prob->pattern, err));
  }
  s->last_x = rc_malloc(n * sizeof *s->last_x);
  s->last_r = rc_malloc(n * sizeof *s->last_r);
  RC_CHECK_ALLOC(s->last_x != NULL && s->last_r != NULL ? s->last_x : NULL, 2 * n * sizeof(double));
  if (SUNContext_Create(NULL, &s->sun) != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "SUNContext_Create failed");
  }
  sunindextype sn = (sunindextype)n;
  s->u = N_VNew_Serial(sn, s->sun);
  s->uscale = N_VNew_Serial(sn, s->sun);
  s->fscale = N_VNew_Serial(sn, s->sun);
  s->tmp = N_VNew_Serial(sn, s->sun);
  SUN_NEW(s->u && s->uscale && s->fscale && s->tmp ? s->u : NULL, "KINSOL vectors");
  N_VConst(0.0, s->u);
  s->kin = KINCreate(s->sun);
  SUN_NEW(s->kin, "KINSOL memory");
  SUN_CALL(KINSetErrHandlerFn(s->kin, sun_err_handler, &s->cb), "KINSetErrHandlerFn",
           KINGetReturnFlagName, &s->cb);
  SUN_CALL(KINInit(s->kin, kin_residual, s->u), "KINInit", KINGetReturnFlagName, &s->cb);
  SUN_CALL(KINSetUserData(s->kin, s), "KINSetUserData", KINGetReturnFlagName, &s->cb);
  SUN_CALL(KINSetNumMaxIters(s->kin, (long)opt->max_newton), "KINSetNumMaxIters",
           KINGetReturnFlagName, &s->cb);
  SUN_CALL(KINSetFuncNormTol(s->kin, opt->heat_tolerance), "KINSetFuncNormTol",
           KINGetReturnFlagName, &s->cb);
  SUN_CALL(KINSetMaxSetupCalls(s->kin, (long)opt->setup_interval), "KINSetMaxSetupCalls",
           KINGetReturnFlagName, &s->cb);
  if (opt->step_tolerance > 0.0) {
    SUN_CALL(KINSetScaledStepTol(s->kin, opt->step_tolerance), "KINSetScaledStepTol",
             KINGetReturnFlagName, &s->cb);
  }
  if (opt->positive) {
    s->constraints = N_VNew_Serial(sn, s->sun);
    SUN_NEW(s->constraints, "KINSOL constraint vector");
    N_VConst(2.0, s->constraints); /* 2: x_i > 0 */
    SUN_CALL(KINSetConstraints(s->kin, s->constraints), "KINSetConstraints", KINGetReturnFlagName,
             &s->cb);
  }
  if (prob->matrix != NULL) {
    s->A = SUNSparseMatrix(sn, sn, (sunindextype)s->pat.nnz, CSR_MAT, s->sun);
    SUN_NEW(s->A, "sparse matrix");
    pattern_load(&s->pat, s->A);
  }
  if (direct) {
    s->ls = SUNLinSol_KLU(s->u, s->A, s->sun);
    SUN_NEW(s->ls, "KLU linear solver");
    SUN_CALL(KINSetLinearSolver(s->kin, s->ls, s->A), "KINSetLinearSolver", KINGetLinReturnFlagName,
             &s->cb);
    SUN_CALL(KINSetJacFn(s->kin, kin_jac), "KINSetJacFn", KINGetLinReturnFlagName, &s->cb);
  } else {
    int pre = prob->matrix != NULL ? SUN_PREC_RIGHT : SUN_PREC_NONE;
    s->ls = SUNLinSol_SPGMR(s->u, pre, (int)opt->krylov_dim, s->sun);
    SUN_NEW(s->ls, "SPGMR linear solver");
    size_t restarts = (opt->max_linear_iterations + opt->krylov_dim - 1) / opt->krylov_dim - 1;
    SUN_CALL(
        SUNLinSol_SPGMRSetMaxRestarts(s->ls, restarts > (size_t)INT_MAX ? INT_MAX : (int)restarts),
        "SUNLinSol_SPGMRSetMaxRestarts", sunls_flag_name, &s->cb);
    SUN_CALL(KINSetLinearSolver(s->kin, s->ls, NULL), "KINSetLinearSolver", KINGetLinReturnFlagName,
             &s->cb);
    if (prob->matrix != NULL) {
      s->klu = SUNLinSol_KLU(s->tmp, s->A, s->sun);
      SUN_NEW(s->klu, "KLU preconditioner");
      SUN_CALL(SUNLinSolInitialize(s->klu), "SUNLinSolInitialize (KLU)", sunls_flag_name, &s->cb);
      SUN_CALL(KINSetPreconditioner(s->kin, kin_psetup, kin_psolve), "KINSetPreconditioner",
               KINGetLinReturnFlagName, &s->cb);
    }
    if (prob->jvp != NULL) {
      SUN_CALL(KINSetJacTimesVecFn(s->kin, kin_jtimes), "KINSetJacTimesVecFn",
               KINGetLinReturnFlagName, &s->cb);
    }
  }
  *out = s;
  s = NULL;
cleanup:
  rc_sundials_steady_destroy(&s);
  return status;
}

static rc_status kin_flag_status(int flag) {
  switch (flag) {
  case KIN_MEM_FAIL:
    return RC_ERR_NOMEM;
  case KIN_LINESEARCH_NONCONV:
  case KIN_MAXITER_REACHED:
  case KIN_MXNEWT_5X_EXCEEDED:
  case KIN_LINESEARCH_BCFAIL:
  case KIN_LINSOLV_NO_RECOVERY:
  case KIN_LSETUP_FAIL:
  case KIN_LSOLVE_FAIL:
  case KIN_SYSFUNC_FAIL:
  case KIN_FIRST_SYSFUNC_ERR:
  case KIN_REPTD_SYSFUNC_ERR:
    return RC_ERR_NUMERIC;
  default:
    return RC_ERR_LIBRARY;
  }
}

rc_status rc_sundials_steady_solve(rc_sundials_steady *s, double *x, double scale,
                                   rc_sundials_steady_report *report, rc_error *err) {
  rc_status status = RC_OK;
  rc_sundials_steady_report rep;
  memset(&rep, 0, sizeof rep);
  rep.max_residual = (double)NAN;
  rep.worst_index = SIZE_MAX;
  snprintf(rep.flag, sizeof rep.flag, "%s", "NOT_RUN");
  size_t n = s->prob.n;
  if (!(scale > 0.0) || !isfinite(scale)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "steady solve: residual scale %g must be finite and > 0", scale);
  }
  rep.tolerance = s->opt.heat_tolerance * scale;
  cb_reset(&s->cb);
  s->have_last = 0;
  s->nres = s->njvp = s->nmat = 0;
  memcpy(N_VGetArrayPointer(s->u), x, n * sizeof *x);
  N_VConst(1.0 / s->opt.x_typical, s->uscale);
  N_VConst(1.0 / scale, s->fscale);
  int flag =
      KINSol(s->kin, s->u, s->opt.line_search ? KIN_LINESEARCH : KIN_NONE, s->uscale, s->fscale);
  memcpy(x, N_VGetArrayPointer(s->u), n * sizeof *x);
  flag_name(rep.flag, sizeof rep.flag, KINGetReturnFlagName(flag));
  long nni = 0, nli = 0;
  KINGetNumNonlinSolvIters(s->kin, &nni);
  if (s->opt.method == RC_SUNDIALS_NEWTON_KRYLOV) {
    KINGetNumLinIters(s->kin, &nli);
  }
  rep.iterations = (size_t)nni;
  rep.linear_iterations = (size_t)nli;
  /* the residual at the returned x: the last evaluation if it was there */
  if (s->cb.status == RC_OK && !(s->have_last && memcmp(s->last_x, x, n * sizeof *x) == 0)) {
    rc_error e;
    rc_error_clear(&e);
    s->nres++;
    rc_status st = s->prob.residual(s->prob.ctx, x, s->last_r, &e);
    if (st != RC_OK) {
      cb_fail(&s->cb, st, &e, "residual");
    } else {
      s->have_last = 1;
    }
  }
  if (s->cb.status == RC_OK && s->have_last) {
    double worst = -1.0;
    for (size_t i = 0; i < n; i++) {
      double a = fabs(s->last_r[i]);
      if (!(a <= worst)) { /* NaN counts as worst */
        worst = a;
        rep.worst_index = i;
      }
    }
    rep.max_residual = isnan(s->last_r[rep.worst_index]) ? (double)NAN : worst;
    rep.converged = rep.max_residual <= rep.tolerance;
  }
  rep.residual_evaluations = s->nres;
  rep.jvp_evaluations = s->njvp;
  rep.matrix_evaluations = s->nmat;
  if (s->cb.status != RC_OK) {
    if (err != NULL && err->status == RC_OK) {
      *err = s->cb.err;
    }
    status = s->cb.status;
    goto cleanup;
  }
  if (flag == KIN_LSETUP_FAIL && s->opt.method == RC_SUNDIALS_NEWTON_DIRECT && !s->cb.note[0]) {
    klu_note(&s->cb, s->ls, "Jacobian");
  }
  if (!rep.converged) {
    char det[2 * MSG_MAX + 8];
    details(det, sizeof det, &s->cb);
    RC_FAIL(flag < 0 ? kin_flag_status(flag) : RC_ERR_NUMERIC, NULL, 0,
            "KINSOL %s (%s) after %zu Newton iteration%s (%zu linear): max |R| = %g at "
            "unknown %zu exceeds the tolerance %g (ftol %g * scale %g)%s",
            flag < 0 ? "failed" : "stopped without converging", rep.flag, rep.iterations,
            rep.iterations == 1 ? "" : "s", rep.linear_iterations, rep.max_residual,
            rep.worst_index, rep.tolerance, s->opt.heat_tolerance, scale, det);
  }
cleanup:
  if (report != NULL) {
    *report = rep;
  }
  return status;
}

void rc_sundials_steady_destroy(rc_sundials_steady **sp) {
  if (sp == NULL || *sp == NULL) {
    return;
  }
  rc_sundials_steady *s = *sp;
  if (s->kin != NULL) {
    KINFree(&s->kin);
  }
  if (s->ls != NULL) {
    SUNLinSolFree(s->ls);
  }
  if (s->klu != NULL) {
    SUNLinSolFree(s->klu);
  }
  if (s->A != NULL) {
    SUNMatDestroy(s->A);
  }
  N_Vector v[5] = {s->u, s->uscale, s->fscale, s->tmp, s->constraints};
  for (int i = 0; i < 5; i++) {
    if (v[i] != NULL) {
      N_VDestroy(v[i]);
    }
  }
  if (s->sun != NULL) {
    SUNContext_Free(&s->sun);
  }
  pattern_free(&s->pat);
  rc_free(s->last_x);
  rc_free(s->last_r);
  rc_free(s);
  *sp = NULL;
}

/* -------------------------------------------------------------- transient */

struct rc_sundials_transient {
  SUNContext sun;
  void *cv;
  N_Vector y, tmp;
  SUNMatrix A;         /* direct: Jacobian; Krylov: P = I - gamma J */
  SUNLinearSolver ls;  /* KLU (direct) or SPGMR (Krylov) */
  SUNLinearSolver klu; /* Krylov: KLU for P */
  double *saved_j;     /* Krylov: J values from the last matrix callback */
  int have_saved;
  rc_sundials_transient_problem prob;
  rc_sundials_transient_options opt;
  pattern pat;
  size_t nrhs, nmat, njvp;
  cbstate cb;
};

void rc_sundials_transient_options_default(rc_sundials_transient_options *opt) {
  opt->method = RC_SUNDIALS_BDF_DIRECT;
  opt->rtol = 1e-6;
  opt->atol = 1e-6;
  opt->max_order = 5;
  opt->max_steps = 100000;
  opt->krylov_dim = 30;
  opt->initial_step = 0.0;
  opt->max_step = 0.0;
}

static int cv_rhs(double t, N_Vector y, N_Vector ydot, void *data) {
  rc_sundials_transient *tr = data;
  const double *x = N_VGetArrayPointer(y);
  double *f = N_VGetArrayPointer(ydot);
  rc_error e;
  rc_error_clear(&e);
  tr->nrhs++;
  rc_status st = tr->prob.rhs(tr->prob.ctx, t, x, f, &e);
  if (st != RC_OK) {
    return cb_fail(&tr->cb, st, &e, "right-hand side");
  }
  size_t bad = first_nonfinite(f, tr->prob.n);
  if (bad != SIZE_MAX) {
    snprintf(tr->cb.note, sizeof tr->cb.note, "f[%zu] is %g at t = %.9g s, x[%zu] = %g", bad,
             f[bad], t, bad, x[bad]);
    return 1;
  }
  return 0;
}

/* Call the matrix callback into val (nnz values, zeroed first). */
static int transient_fill(rc_sundials_transient *tr, double t, const double *x, double *val) {
  rc_error e;
  rc_error_clear(&e);
  memset(val, 0, tr->pat.nnz * sizeof *val);
  tr->nmat++;
  rc_status st = tr->prob.matrix(tr->prob.ctx, t, x, val, &e);
  if (st != RC_OK) {
    return cb_fail(&tr->cb, st, &e, "matrix");
  }
  size_t bad = first_nonfinite(val, tr->pat.nnz);
  if (bad != SIZE_MAX) {
    rc_error_set(&e, RC_ERR_NUMERIC, NULL, 0, "matrix value %zu of the pattern is %g at t = %g s",
                 bad, val[bad], t);
    return cb_fail(&tr->cb, RC_ERR_NUMERIC, &e, "matrix");
  }
  return 0;
}

static int cv_jac(double t, N_Vector y, N_Vector fy, SUNMatrix J, void *data, N_Vector t1,
                  N_Vector t2, N_Vector t3) {
  rc_sundials_transient *tr = data;
  (void)fy;
  (void)t1;
  (void)t2;
  (void)t3;
  pattern_load(&tr->pat, J);
  return transient_fill(tr, t, N_VGetArrayPointer(y), SUNSparseMatrix_Data(J));
}

static int cv_psetup(double t, N_Vector y, N_Vector fy, booleantype jok, booleantype *jcur,
                     double gamma, void *data) {
  rc_sundials_transient *tr = data;
  (void)fy;
  if (!jok || !tr->have_saved) {
    if (transient_fill(tr, t, N_VGetArrayPointer(y), tr->saved_j) != 0) {
      return -1;
    }
    tr->have_saved = 1;
    *jcur = SUNTRUE;
  } else {
    *jcur = SUNFALSE;
  }
  pattern_load(&tr->pat, tr->A);
  double *p = SUNSparseMatrix_Data(tr->A);
  for (size_t q = 0; q < tr->pat.nnz; q++) {
    p[q] = -gamma * tr->saved_j[q];
  }
  for (size_t i = 0; i < tr->pat.n; i++) {
    p[tr->pat.diag[i]] += 1.0;
  }
  if (SUNLinSolSetup(tr->klu, tr->A) != 0) {
    klu_note(&tr->cb, tr->klu, "preconditioner I - gamma J");
    return 1; /* recoverable: CVODE retries with a fresh J or a smaller step */
  }
  return 0;
}

static int cv_psolve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma,
                     double delta, int lr, void *data) {
  rc_sundials_transient *tr = data;
  (void)t;
  (void)y;
  (void)fy;
  (void)gamma;
  (void)delta;
  (void)lr;
  if (SUNLinSolSolve(tr->klu, tr->A, z, r, 0.0) != 0) {
    snprintf(tr->cb.note, sizeof tr->cb.note, "KLU solve with the preconditioner failed");
    return -1;
  }
  return 0;
}

static int cv_jtimes(N_Vector v, N_Vector jv, double t, N_Vector y, N_Vector fy, void *data,
                     N_Vector tmp) {
  rc_sundials_transient *tr = data;
  rc_error e;
  rc_error_clear(&e);
  (void)fy;
  (void)tmp;
  tr->njvp++;
  rc_status st = tr->prob.jvp(tr->prob.ctx, t, N_VGetArrayPointer(y), N_VGetArrayPointer(v),
                              N_VGetArrayPointer(jv), &e);
  return st == RC_OK ? 0 : cb_fail(&tr->cb, st, &e, "jvp");
}

rc_status rc_sundials_transient_create(rc_sundials_transient **out,
                                       const rc_sundials_transient_problem *prob,
                                       const rc_sundials_transient_options *opt, rc_error *err) {
  rc_status status = RC_OK;
  rc_sundials_transient *tr = NULL;
  *out = NULL;
  rc_sundials_transient_options dflt;
  if (opt == NULL) {
    rc_sundials_transient_options_default(&dflt);
    opt = &dflt;
  }
  int direct = opt->method == RC_SUNDIALS_BDF_DIRECT;
  if (prob->n == 0 || prob->rhs == NULL || (direct && prob->matrix == NULL)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "transient solver: n = %zu (>= 1), rhs %s, matrix %s (required in direct mode)",
            prob->n, prob->rhs ? "given" : "missing", prob->matrix ? "given" : "missing");
  }
  if (opt->method != RC_SUNDIALS_BDF_KRYLOV && !direct) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "transient solver: unknown method %d", (int)opt->method);
  }
  if (!(opt->rtol > 0.0) || !(opt->atol > 0.0) || opt->max_order < 1 || opt->max_order > 5 ||
      opt->max_steps < 1 || opt->max_steps > (size_t)LONG_MAX || opt->krylov_dim < 1 ||
      opt->krylov_dim > (size_t)INT_MAX || !(opt->initial_step >= 0.0) || !(opt->max_step >= 0.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "transient solver options out of range: rtol %g, atol %g (> 0), max_order %d (1..5), "
            "max_steps %zu, krylov_dim %zu (>= 1), initial_step %g, max_step %g (>= 0)",
            opt->rtol, opt->atol, opt->max_order, opt->max_steps, opt->krylov_dim,
            opt->initial_step, opt->max_step);
  }
  tr = rc_calloc(1, sizeof *tr);
  RC_CHECK_ALLOC(tr, sizeof *tr);
  tr->prob = *prob;
  tr->opt = *opt;
  cb_reset(&tr->cb);
  size_t n = prob->n;
  if (prob->matrix != NULL) {
    RC_TRY(pattern_copy(&tr->pat, n, &prob->pattern, err));
    if (!direct) {
      tr->saved_j = rc_malloc(tr->pat.nnz * sizeof *tr->saved_j);
      RC_CHECK_ALLOC(tr->saved_j, tr->pat.nnz * sizeof *tr->saved_j);
    }
  }
  if (SUNContext_Create(NULL, &tr->sun) != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "SUNContext_Create failed");
  }
  sunindextype sn = (sunindextype)n;
  tr->y = N_VNew_Serial(sn, tr->sun);
  tr->tmp = N_VNew_Serial(sn, tr->sun);
  SUN_NEW(tr->y && tr->tmp ? tr->y : NULL, "CVODE vectors");
  N_VConst(0.0, tr->y);
  tr->cv = CVodeCreate(CV_BDF, tr->sun);
  SUN_NEW(tr->cv, "CVODE memory");
  SUN_CALL(CVodeSetErrHandlerFn(tr->cv, sun_err_handler, &tr->cb), "CVodeSetErrHandlerFn",
           CVodeGetReturnFlagName, &tr->cb);
  SUN_CALL(CVodeInit(tr->cv, cv_rhs, 0.0, tr->y), "CVodeInit", CVodeGetReturnFlagName, &tr->cb);
  SUN_CALL(CVodeSStolerances(tr->cv, opt->rtol, opt->atol), "CVodeSStolerances",
           CVodeGetReturnFlagName, &tr->cb);
  SUN_CALL(CVodeSetUserData(tr->cv, tr), "CVodeSetUserData", CVodeGetReturnFlagName, &tr->cb);
  SUN_CALL(CVodeSetMaxOrd(tr->cv, opt->max_order), "CVodeSetMaxOrd", CVodeGetReturnFlagName,
           &tr->cb);
  SUN_CALL(CVodeSetMaxNumSteps(tr->cv, (long)opt->max_steps), "CVodeSetMaxNumSteps",
           CVodeGetReturnFlagName, &tr->cb);
  if (opt->max_step > 0.0) {
    SUN_CALL(CVodeSetMaxStep(tr->cv, opt->max_step), "CVodeSetMaxStep", CVodeGetReturnFlagName,
             &tr->cb);
  }
  if (prob->matrix != NULL) {
    tr->A = SUNSparseMatrix(sn, sn, (sunindextype)tr->pat.nnz, CSR_MAT, tr->sun);
    SUN_NEW(tr->A, "sparse matrix");
    pattern_load(&tr->pat, tr->A);
  }
  if (direct) {
    tr->ls = SUNLinSol_KLU(tr->y, tr->A, tr->sun);
    SUN_NEW(tr->ls, "KLU linear solver");
    SUN_CALL(CVodeSetLinearSolver(tr->cv, tr->ls, tr->A), "CVodeSetLinearSolver",
             CVodeGetLinReturnFlagName, &tr->cb);
    SUN_CALL(CVodeSetJacFn(tr->cv, cv_jac), "CVodeSetJacFn", CVodeGetLinReturnFlagName, &tr->cb);
  } else {
    int pre = prob->matrix != NULL ? SUN_PREC_LEFT : SUN_PREC_NONE;
    tr->ls = SUNLinSol_SPGMR(tr->y, pre, (int)opt->krylov_dim, tr->sun);
    SUN_NEW(tr->ls, "SPGMR linear solver");
    SUN_CALL(CVodeSetLinearSolver(tr->cv, tr->ls, NULL), "CVodeSetLinearSolver",
             CVodeGetLinReturnFlagName, &tr->cb);
    if (prob->matrix != NULL) {
      tr->klu = SUNLinSol_KLU(tr->tmp, tr->A, tr->sun);
      SUN_NEW(tr->klu, "KLU preconditioner");
      SUN_CALL(SUNLinSolInitialize(tr->klu), "SUNLinSolInitialize (KLU)", sunls_flag_name, &tr->cb);
      SUN_CALL(CVodeSetPreconditioner(tr->cv, cv_psetup, cv_psolve), "CVodeSetPreconditioner",
               CVodeGetLinReturnFlagName, &tr->cb);
    }
    if (prob->jvp != NULL) {
      SUN_CALL(CVodeSetJacTimes(tr->cv, NULL, cv_jtimes), "CVodeSetJacTimes",
               CVodeGetLinReturnFlagName, &tr->cb);
    }
  }
  *out = tr;
  tr = NULL;
cleanup:
  rc_sundials_transient_destroy(&tr);
  return status;
}

static rc_status cv_flag_status(int flag) {
  switch (flag) {
  case CV_MEM_FAIL:
    return RC_ERR_NOMEM;
  case CV_TOO_MUCH_WORK:
  case CV_TOO_MUCH_ACC:
  case CV_ERR_FAILURE:
  case CV_CONV_FAILURE:
  case CV_LSETUP_FAIL:
  case CV_LSOLVE_FAIL:
  case CV_RHSFUNC_FAIL:
  case CV_FIRST_RHSFUNC_ERR:
  case CV_REPTD_RHSFUNC_ERR:
  case CV_UNREC_RHSFUNC_ERR:
  case CV_NLS_SETUP_FAIL:
  case CV_NLS_FAIL:
  case CV_CONSTR_FAIL:
    return RC_ERR_NUMERIC;
  default:
    return RC_ERR_LIBRARY;
  }
}

/* Add the counters of CVODE since its last (re)initialisation to rep (CVodeReInit zeroes
 * them: a run over several segments sums them here). */
static void transient_stats_add(rc_sundials_transient *tr, rc_sundials_transient_report *rep) {
  long v = 0;
  double h = 0.0;
  CVodeGetNumSteps(tr->cv, &v);
  rep->steps += (size_t)v;
  v = 0;
  CVodeGetNumNonlinSolvIters(tr->cv, &v);
  rep->nonlinear_iterations += (size_t)v;
  v = 0;
  CVodeGetNumNonlinSolvConvFails(tr->cv, &v);
  rep->nonlinear_failures += (size_t)v;
  v = 0;
  CVodeGetNumErrTestFails(tr->cv, &v);
  rep->error_test_failures += (size_t)v;
  v = 0;
  if (tr->opt.method == RC_SUNDIALS_BDF_KRYLOV) {
    CVodeGetNumLinIters(tr->cv, &v);
  }
  rep->linear_iterations += (size_t)v;
  if (CVodeGetLastStep(tr->cv, &h) == CV_SUCCESS && h != 0.0) {
    rep->last_step = h;
  }
  rep->rhs_evaluations = tr->nrhs;
  rep->matrix_evaluations = tr->nmat;
  rep->jvp_evaluations = tr->njvp;
}

/* Two times closer than this are the same instant for the integrator (CVODE refuses an
 * interval below 2 unit roundoffs of the times). */
static double same_instant(double a, double b) {
  return 1e3 * DBL_EPSILON * fmax(fabs(a), fabs(b));
}

static rc_status check_run_times(double t0, const double *times, size_t ntimes,
                                 const double *breaks, size_t nbreak, rc_error *err) {
  rc_status status = RC_OK;
  if (ntimes == 0 || !isfinite(t0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "transient: %zu output times from t0 = %g s (need >= 1, finite)",
            ntimes, t0);
  }
  for (size_t i = 0; i < ntimes; i++) {
    double prev = i == 0 ? t0 : times[i - 1];
    if (!isfinite(times[i]) || times[i] < prev || (i > 0 && times[i] == prev)) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "transient: output time %zu = %g s must be finite and %s %g s",
              i, times[i], i == 0 ? ">= t0 =" : "> the previous,", prev);
    }
  }
  if (nbreak > 0 && breaks == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "transient: %zu breakpoints but no array", nbreak);
  }
  for (size_t k = 0; k < nbreak; k++) {
    if (!isfinite(breaks[k]) || (k > 0 && breaks[k] < breaks[k - 1])) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0,
              "transient: breakpoint %zu = %g s must be finite and >= the previous", k, breaks[k]);
    }
  }
cleanup:
  return status;
}

/* The end of the segment that starts at tseg: the first breakpoint from *k on that lies
 * after tseg and before t_end (the same instant counts as neither), else t_end.  *is_break
 * says which. */
static double segment_end(const double *breaks, size_t nbreak, size_t *k, double tseg, double t_end,
                          int *is_break) {
  while (*k < nbreak && breaks[*k] <= tseg + same_instant(tseg, breaks[*k])) {
    (*k)++;
  }
  *is_break = *k < nbreak && breaks[*k] < t_end - same_instant(breaks[*k], t_end);
  return *is_break ? breaks[*k] : t_end;
}

/* One CVode call to tout (<= the stop time) in normal mode; a failure as an rc_status. */
static rc_status cv_advance(rc_sundials_transient *tr, double tout, size_t iout, double tgoal,
                            rc_sundials_transient_report *rep, rc_error *err) {
  rc_status status = RC_OK;
  double tret = rep->t_reached;
  int flag = CVode(tr->cv, tout, tr->y, &tret, CV_NORMAL);
  flag_name(rep->flag, sizeof rep->flag, CVodeGetReturnFlagName(flag));
  rep->t_reached = tret;
  if (tr->cb.status != RC_OK) {
    if (err != NULL && err->status == RC_OK) {
      *err = tr->cb.err;
    }
    status = tr->cb.status;
    goto cleanup;
  }
  if (flag == CV_LSETUP_FAIL && tr->opt.method == RC_SUNDIALS_BDF_DIRECT && !tr->cb.note[0]) {
    klu_note(&tr->cb, tr->ls, "Newton matrix I - gamma J");
  }
  if (flag < 0) {
    char det[2 * MSG_MAX + 8];
    double h = 0.0;
    long nst = 0;
    details(det, sizeof det, &tr->cb);
    CVodeGetCurrentStep(tr->cv, &h);
    CVodeGetNumSteps(tr->cv, &nst);
    RC_FAIL(cv_flag_status(flag), NULL, 0,
            "CVODE failed with %s at t = %.9g s on the way to output time %zu = %.9g s "
            "(step %g s, %ld steps since t = %.9g s, max_steps %zu per output)%s",
            rep->flag, tret, iout, tgoal, h, nst, rep->segment_start, tr->opt.max_steps, det);
  }
  rep->t_reached = tout;
cleanup:
  return status;
}

/* Restart CVODE at t from the state in tr->y (BDF order 1, a fresh step estimate) with the
 * stop time `stop`. */
static rc_status cv_restart(rc_sundials_transient *tr, double t, double stop,
                            rc_sundials_transient_report *rep, rc_error *err) {
  rc_status status = RC_OK;
  SUN_CALL(CVodeReInit(tr->cv, t, tr->y), "CVodeReInit", CVodeGetReturnFlagName, &tr->cb);
  if (tr->opt.initial_step > 0.0) {
    SUN_CALL(CVodeSetInitStep(tr->cv, tr->opt.initial_step), "CVodeSetInitStep",
             CVodeGetReturnFlagName, &tr->cb);
  }
  SUN_CALL(CVodeSetStopTime(tr->cv, stop), "CVodeSetStopTime", CVodeGetReturnFlagName, &tr->cb);
  tr->have_saved = 0;
  rep->segment_start = t;
cleanup:
  return status;
}

static rc_status transient_output(rc_sundials_transient *tr, double t, rc_sundials_output_fn output,
                                  void *out_ctx, rc_sundials_transient_report *rep, rc_error *err) {
  if (output == NULL) {
    return RC_OK;
  }
  rc_error e;
  rc_error_clear(&e);
  rc_status st = output(out_ctx, t, N_VGetArrayPointer(tr->y), &e);
  rep->outputs++;
  if (st != RC_OK) {
    cb_fail(&tr->cb, st, &e, "output");
    if (err != NULL && err->status == RC_OK) {
      *err = tr->cb.err;
    }
  }
  return st;
}

rc_status rc_sundials_transient_run(rc_sundials_transient *tr, double t0, double *x,
                                    const double *times, size_t ntimes, const double *breaks,
                                    size_t nbreak, rc_sundials_output_fn output, void *out_ctx,
                                    rc_sundials_transient_report *report, rc_error *err) {
  rc_status status = RC_OK;
  rc_sundials_transient_report rep;
  memset(&rep, 0, sizeof rep);
  rep.t_reached = t0;
  rep.segment_start = t0;
  snprintf(rep.flag, sizeof rep.flag, "%s", "NOT_RUN");
  size_t n = tr->prob.n;
  int started = 0;
  RC_TRY(check_run_times(t0, times, ntimes, breaks, nbreak, err));
  cb_reset(&tr->cb);
  tr->nrhs = tr->nmat = tr->njvp = 0;
  memcpy(N_VGetArrayPointer(tr->y), x, n * sizeof *x);
  double t_end = times[ntimes - 1], tseg = t0;
  size_t k = 0;
  int is_break = 0;
  double stop = segment_end(breaks, nbreak, &k, tseg, t_end, &is_break);
  RC_TRY(cv_restart(tr, t0, stop, &rep, err));
  started = 1;
  for (size_t i = 0; i < ntimes; i++) {
    /* times[i] within the same instant as the segment's start: the state there */
    while (times[i] > tseg + same_instant(tseg, times[i])) {
      double tout = times[i] < stop ? times[i] : stop;
      RC_TRY(cv_advance(tr, tout, i, times[i], &rep, err));
      if (tout < stop || !is_break) {
        break;
      }
      /* a breakpoint: restart there, so that no step spans it (T8b) */
      transient_stats_add(tr, &rep);
      tseg = stop;
      k++;
      stop = segment_end(breaks, nbreak, &k, tseg, t_end, &is_break);
      RC_TRY(cv_restart(tr, tseg, stop, &rep, err));
      rep.breakpoints++;
    }
    rep.t_reached = times[i];
    RC_TRY(transient_output(tr, times[i], output, out_ctx, &rep, err));
  }
cleanup:
  if (started) {
    memcpy(x, N_VGetArrayPointer(tr->y), n * sizeof *x);
    transient_stats_add(tr, &rep);
  }
  if (report != NULL) {
    *report = rep;
  }
  return status;
}

void rc_sundials_transient_destroy(rc_sundials_transient **tp) {
  if (tp == NULL || *tp == NULL) {
    return;
  }
  rc_sundials_transient *tr = *tp;
  if (tr->cv != NULL) {
    CVodeFree(&tr->cv);
  }
  if (tr->ls != NULL) {
    SUNLinSolFree(tr->ls);
  }
  if (tr->klu != NULL) {
    SUNLinSolFree(tr->klu);
  }
  if (tr->A != NULL) {
    SUNMatDestroy(tr->A);
  }
  if (tr->y != NULL) {
    N_VDestroy(tr->y);
  }
  if (tr->tmp != NULL) {
    N_VDestroy(tr->tmp);
  }
  if (tr->sun != NULL) {
    SUNContext_Free(&tr->sun);
  }
  pattern_free(&tr->pat);
  rc_free(tr->saved_j);
  rc_free(tr);
  *tp = NULL;
}
