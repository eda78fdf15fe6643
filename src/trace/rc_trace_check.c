/*
 * rc_trace_check.c -- a loaded trace result checked against the scene's mesh
 * field by field before use (rc_trace_check in rc_trace.h).
 *
 * The file's header hash only says which scene and options the writer
 * claims; a crafted file can carry any hash.  So every count, index and value
 * that later code relies on is checked here: sizes against the mesh, CSR
 * offsets and indices, and each value finite and in its physical range
 * (docs/theory.md, Eqs. 10a-10f): factors F_ij, F_iq and escapes E_i in
 * [0, 1], the row closure sum_j F_ij + E_i = 1 (it holds ray by ray),
 * variances in [0, 1] ([0, 4] for vector components: a batch mean is in
 * [0, 1] or [-1, 1] and s^2 = sum_b (x_b - x)^2 / (B (B - 1)) <= range^2 / (B - 1)), escape and
 * recoil vectors |e_i|, |r_i| <= 1, momenta |p_iq| <= 2 (RC_TRACE_BOUNCE_LIMIT + 1) (each of a
 * ray's at most max_bounces + 1 hits delivers at most 2 units), moments finite, path directions
 * unit vectors.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "rc_trace.h"
#include "rc_trace_impl.h"

/* Rounding allowance of the bounds: sums of at most a few million terms. */
#define CHECK_SLACK 1e-9
/* Closure allowance of a row (it holds ray by ray, to rounding). */
#define RC_TRACE_CLOSURE_TOL 1e-9

typedef struct checker {
  rc_error *err;
  const char *what; /* channel name for messages */
} checker;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static rc_status
bad(checker *k, const char *fmt, ...) {
  char msg[200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return rc_error_set(k->err, RC_ERR_INPUT, NULL, 0, "corrupt saved factors (%s): %s", k->what,
                      msg);
}

/* n values, each finite and in [lo, hi]. */
static rc_status range(checker *k, const char *field, const double *a, size_t n, double lo,
                       double hi) {
  for (size_t i = 0; i < n; i++) {
    if (!(a[i] >= lo && a[i] <= hi)) {
      return bad(k, "%s[%zu] = %.17g out of range", field, i, a[i]);
    }
  }
  return RC_OK;
}

/* n 3-vectors, each finite with length <= hi. */
static rc_status vectors(checker *k, const char *field, const double *a, size_t n, double hi) {
  for (size_t i = 0; i < n; i++) {
    double l =
        sqrt(a[3 * i] * a[3 * i] + a[3 * i + 1] * a[3 * i + 1] + a[3 * i + 2] * a[3 * i + 2]);
    if (!(isfinite(a[3 * i]) && isfinite(a[3 * i + 1]) && isfinite(a[3 * i + 2]) && l <= hi)) {
      return bad(k, "%s[%zu] has length %.17g or is not finite", field, i, l);
    }
  }
  return RC_OK;
}

/* Offsets a[0..n]: start at 0, never decrease, end at total. */
static rc_status offsets(checker *k, const char *field, const size_t *a, size_t n, size_t total) {
  if (a == NULL || a[0] != 0 || a[n] != total) {
    return bad(k, "%s[%zu] offsets do not span the entries (%g)", field, n, (double)total);
  }
  for (size_t i = 0; i < n; i++) {
    if (a[i + 1] < a[i]) {
      return bad(k, "%s[%zu] offsets decrease (%g)", field, i + 1, (double)a[i + 1]);
    }
  }
  return RC_OK;
}

/* Indices strictly ascending within each row, below `limit`; rows of
 * inactive faces empty. */
static rc_status columns(checker *k, const char *field, const rc_trace_result *r, const size_t *row,
                         const uint32_t *col, size_t limit) {
  for (size_t i = 0; i < r->nface; i++) {
    if (!r->active[i] && row[i + 1] != row[i]) {
      return bad(k, "%s: row %zu of an inactive face has %g entries", field, i,
                 (double)(row[i + 1] - row[i]));
    }
    for (size_t e = row[i]; e < row[i + 1]; e++) {
      if (col[e] >= limit || (e > row[i] && col[e] <= col[e - 1])) {
        return bad(k, "%s[%zu] = %g out of range or not ascending", field, e, (double)col[e]);
      }
    }
  }
  return RC_OK;
}

static rc_status check_channel(checker *k, const rc_trace_result *r, const rc_trace_channel *c) {
  rc_status status = RC_OK;
  rc_error *err = k->err;
  size_t nface = r->nface;
  double pmax = 2.0 * (RC_TRACE_BOUNCE_LIMIT + 1) * (1 + CHECK_SLACK);
  if (c->escape == NULL || c->escape_var == NULL || c->emom == NULL || c->emom_var == NULL ||
      c->etorque == NULL || c->rmom == NULL || c->rtorque == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "corrupt saved factors (%s): missing arrays", k->what);
  }
  RC_TRY(offsets(k, "row", c->row, nface, c->nnz));
  RC_TRY(columns(k, "col", r, c->row, c->col, nface));
  RC_TRY(range(k, "factor", c->val, c->nnz, 0.0, 1.0));
  RC_TRY(offsets(k, "part row", c->prow, nface, c->pnnz));
  RC_TRY(columns(k, "part col", r, c->prow, c->pcol, r->npart));
  RC_TRY(range(k, "part factor", c->pval, c->pnnz, 0.0, 1.0));
  RC_TRY(range(k, "part factor variance", c->pvar, c->pnnz, 0.0, 1.0));
  RC_TRY(vectors(k, "part momentum", c->pmom, c->pnnz, pmax));
  RC_TRY(vectors(k, "part moment", c->ptorque, c->pnnz, 1e300));
  RC_TRY(range(k, "escape", c->escape, nface, 0.0, 1.0));
  RC_TRY(range(k, "escape variance", c->escape_var, nface, 0.0, 1.0));
  RC_TRY(range(k, "escape momentum variance", c->emom_var, 3 * nface, 0.0, 4.0));
  RC_TRY(vectors(k, "escape momentum", c->emom, nface, 1.0 + CHECK_SLACK));
  RC_TRY(vectors(k, "recoil", c->rmom, nface, 1.0 + CHECK_SLACK));
  RC_TRY(vectors(k, "escape moment", c->etorque, nface, 1e300));
  RC_TRY(vectors(k, "recoil moment", c->rtorque, nface, 1e300));
  size_t ng = (size_t)r->groups;
  if (ng > 0) { /* batch groups (Eq. 10k): each group's estimate is itself a factor / escape */
    if ((c->nnz > 0 && c->bval == NULL) || c->besc == NULL || c->bemom == NULL ||
        c->betor == NULL) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "corrupt saved factors (%s): missing batch-group arrays",
              k->what);
    }
    for (size_t e = 0; e < ng * c->nnz; e++) {
      double v = (double)c->bval[e];
      if (!(v >= 0.0 && v <= 1.0 + CHECK_SLACK)) {
        RC_TRY(bad(k, "group factor[%zu] = %.9g out of range", e, v));
      }
    }
    RC_TRY(range(k, "group escape", c->besc, ng * nface, 0.0, 1.0 + CHECK_SLACK));
    RC_TRY(vectors(k, "group escape momentum", c->bemom, ng * nface, 1.0 + CHECK_SLACK));
    RC_TRY(vectors(k, "group escape moment", c->betor, ng * nface, 1e300));
  }
  for (size_t i = 0; i < nface; i++) {
    /* closure: sum_j F_ij + E_i = 1 on an active face (ray by ray), all 0 on an inactive one */
    double sum = c->escape[i];
    for (size_t e = c->row[i]; e < c->row[i + 1]; e++) {
      sum += c->val[e];
    }
    double want = r->active[i] ? 1.0 : 0.0;
    if (!(fabs(sum - want) <= RC_TRACE_CLOSURE_TOL)) {
      RC_TRY(bad(k, "%s: face %zu has sum_j F_ij + E_i = %.17g", "closure", i, sum));
    }
  }
cleanup:
  return status;
}

static rc_status check_paths(checker *k, const rc_trace_result *r) {
  rc_status status = RC_OK;
  const rc_trace_paths *p = &r->paths;
  k->what = "paths";
  if (p->face_first == NULL) {
    return RC_OK;
  }
  RC_TRY(offsets(k, "path first", p->face_first, r->nface, p->npath));
  RC_TRY(offsets(k, "event first", p->event_first, p->npath, p->nevent));
  for (size_t i = 0; i < r->nface; i++) {
    if (!r->active[i] && p->face_first[i + 1] != p->face_first[i]) {
      RC_TRY(bad(k, "%s: inactive face %zu has %g paths", "paths", i,
                 (double)(p->face_first[i + 1] - p->face_first[i])));
    }
  }
  for (size_t e = 0; e < p->nevent; e++) {
    if (p->events[e] >= r->nface) {
      RC_TRY(bad(k, "%s[%zu] = face %g out of range", "event", e, (double)p->events[e]));
    }
  }
  for (size_t q = 0; q < p->npath; q++) {
    const double *d = p->dir + 3 * q, *m = p->moment + 3 * q;
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    int escape = p->end[q] == RC_TRACE_PATH_ESCAPE;
    if (p->end[q] > RC_TRACE_PATH_ESCAPE || p->event_first[q + 1] == p->event_first[q] ||
        p->event_first[q + 1] - p->event_first[q] > RC_TRACE_BOUNCE_LIMIT + 1) {
      RC_TRY(bad(k, "%s %zu: bad end code or event count (%g)", "path", q, (double)p->end[q]));
    }
    if (!(escape ? fabs(l - 1.0) <= 1e-6 : l == 0.0) || !isfinite(m[0]) || !isfinite(m[1]) ||
        !isfinite(m[2])) {
      RC_TRY(bad(k, "%s %zu: direction of length %.17g or moment not finite", "path", q, l));
    }
  }
cleanup:
  return status;
}

rc_status rc_trace_check(const rc_trace_result *r, const rc_mesh *m, rc_error *err) {
  rc_status status = RC_OK;
  checker k = {err, "header"};
  size_t npart = rc_trace__npart(m);
  if (r->nfacet != m->nfacet || r->nface != 2 * m->nfacet) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "saved factors have %zu facets, the scene has %zu", r->nfacet,
            m->nfacet);
  }
  if (r->npart != npart) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "saved factors have %zu parts, the scene has %zu", r->npart,
            npart);
  }
  if (r->nchannel < 1 || r->nchannel > 2 || r->batches < 2 || r->rays == 0 ||
      r->rays % (size_t)r->batches != 0 || r->active == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "corrupt saved factors (header: %zu channels, %d batches, %zu rays)", r->nchannel,
            r->batches, r->rays);
  }
  size_t nactive = 0;
  for (size_t i = 0; i < r->nface; i++) {
    if (r->active[i] != (uint8_t)rc_trace__face_active(m, i)) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0,
              "saved factors do not match the scene: face %zu is %s there, %s in the scene", i,
              r->active[i] ? "active" : "inactive",
              rc_trace__face_active(m, i) ? "active" : "inactive");
    }
    nactive += r->active[i];
  }
  if (nactive != r->nactive) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "corrupt saved factors (%zu active faces, flags give %zu)",
            r->nactive, nactive);
  }
  for (size_t c = 0; c < r->nchannel; c++) {
    k.what = c == 0 ? "direct channel" : "specular channel";
    RC_TRY(check_channel(&k, r, &r->chan[c]));
  }
  RC_TRY(check_paths(&k, r));
cleanup:
  return status;
}
