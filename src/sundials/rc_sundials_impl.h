/*
 * rc_sundials_impl.h -- internals shared by the files of src/sundials:
 * rc_sundials.c (the shared helpers below), rc_sundials_steady.c (KINSOL)
 * and rc_sundials_transient.c (CVODE).  Not part of the API (rc_sundials.h).
 *
 * Data: rc_sundials_csr, a validated copy of a caller's CSR pattern in
 * SUNDIALS' index type with the diagonal's position per row (owned by the
 * solver object; written back into the SUNMatrix before every fill), and
 * rc_sundials_cb, the first callback failure and the last messages of one
 * solver object.  The SUNDIALS headers are included here only: this folder
 * is the only stage given SUNDIALS.
 */
#ifndef RC_SUNDIALS_IMPL_H
#define RC_SUNDIALS_IMPL_H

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

#define MSG_MAX 400

/* A validated copy of a CSR pattern, with the diagonal's position per row. */
typedef struct rc_sundials_csr {
  size_t n, nnz;
  sunindextype *rowptr, *col;
  size_t *diag;
} rc_sundials_csr;

/* State shared by both solvers: the first callback failure and messages. */
typedef struct rc_sundials_cb {
  rc_status status;
  rc_error err;
  char sunmsg[MSG_MAX]; /* SUNDIALS' last error message */
  char note[MSG_MAX];   /* our last remark: non-finite value, KLU failure */
} rc_sundials_cb;

void rc_sundials_pattern_free(rc_sundials_csr *p);

/* Validate src (n rows: rowptr[0] = 0, columns strictly increasing in 0 .. n-1, every
 * diagonal present) and copy it into p.  Failure: RC_ERR_INPUT, RC_ERR_NOMEM. */
RC_NODISCARD rc_status rc_sundials_pattern_copy(rc_sundials_csr *p, size_t n,
                                                const rc_sundials_pattern *src, rc_error *err);

/* Write the pattern into A and zero its values. */
void rc_sundials_pattern_load(const rc_sundials_csr *p, SUNMatrix A);

/* The first non-finite value of v[0..n), or SIZE_MAX. */
size_t rc_sundials_first_nonfinite(const double *v, size_t n);

void rc_sundials_cb_reset(rc_sundials_cb *c);

/* Record a callback's failure (the first one wins); returns -1 for SUNDIALS. */
int rc_sundials_cb_fail(rc_sundials_cb *c, rc_status st, const rc_error *e, const char *what);

/* SUNDIALS' error handler: keeps the last message in the rc_sundials_cb data. */
void rc_sundials_sun_err_handler(int code, const char *module, const char *function, char *msg,
                                 void *data);

/* Copy SUNDIALS' malloc'd flag name into buf (and free it). */
void rc_sundials_flag_name(char *buf, size_t n, char *name);

/* KLU's status after a failed factorisation, as words, into c->note. */
int rc_sundials_klu_note(rc_sundials_cb *c, SUNLinearSolver klu, const char *what);

/* "; note; sunmsg" parts for a message. */
void rc_sundials_details(char *buf, size_t n, const rc_sundials_cb *c);

/* A SUNDIALS set-up call failed: RC_ERR_NOMEM for a *_MEM_FAIL flag,
 * RC_ERR_LIBRARY otherwise, naming the flag (fn its name function). */
typedef char *(*rc_sundials_flag_name_fn)(long int flag);
char *rc_sundials_sunls_flag_name(long int flag);
RC_NODISCARD rc_status rc_sundials_setup_failed(rc_error *err, int flag, const char *what,
                                                rc_sundials_flag_name_fn fn,
                                                const rc_sundials_cb *cb);

#define SUN_CALL(call, what, fn, cb)                                                               \
  do {                                                                                             \
    int flag_ = (call);                                                                            \
    if (flag_ != 0) {                                                                              \
      status = rc_sundials_setup_failed(err, flag_, what, fn, cb);                                 \
      goto cleanup;                                                                                \
    }                                                                                              \
  } while (0)

#define SUN_NEW(ptr, what)                                                                         \
  do {                                                                                             \
    if ((ptr) == NULL) {                                                                           \
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "SUNDIALS could not create the %s (out of memory?)", what);   \
    }                                                                                              \
  } while (0)

#endif /* RC_SUNDIALS_IMPL_H */
