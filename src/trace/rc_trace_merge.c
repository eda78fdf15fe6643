/*
 * rc_trace_merge.c -- merging the raw results of two rounds of tracing
 * (rc_trace_compute adds rounds until the tolerance is met).
 *
 * Data.  Both inputs are raw results (rc_trace_impl.h) over the same faces
 * and batch groups; the merged result is their sum: face rows are merged by
 * column (entries present in both are added, a's value first), face-to-part
 * rows likewise, per-face scalars and batch-group sums added, and the
 * recorded paths of a face are a's followed by b's.  Columns stay ascending
 * within each row, so the merge of rounds 1..k, done in round order, is the
 * same bytes at any thread count.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "rc_trace_impl.h"

/* c = a + b, face by face (raw channels over the same faces). */
static int merge_channel(rc_trace_channel *c, const rc_trace_channel *a, const rc_trace_channel *b,
                         size_t nface, int groups) {
  size_t ng = (size_t)groups;
  if (!rc_trace__channel_alloc(c, nface) || !rc_trace__channel_alloc_groups(c, nface, groups)) {
    rc_trace__channel_free(c);
    return 0;
  }
  size_t nnz = a->nnz + b->nnz, pnnz = a->pnnz + b->pnnz;
  c->col = rc_malloc((nnz ? nnz : 1) * sizeof *c->col);
  c->val = rc_malloc((nnz ? nnz : 1) * sizeof *c->val);
  int fm = a->fmom != NULL && b->fmom != NULL;
  c->fmom = fm ? rc_malloc(3 * (nnz ? nnz : 1) * sizeof *c->fmom) : NULL;
  c->bval = rc_malloc(ng * (nnz ? nnz : 1) * sizeof *c->bval);
  c->pcol = rc_malloc((pnnz ? pnnz : 1) * sizeof *c->pcol);
  c->pval = rc_malloc((pnnz ? pnnz : 1) * sizeof *c->pval);
  c->pvar = rc_malloc((pnnz ? pnnz : 1) * sizeof *c->pvar);
  c->pmom = rc_malloc(3 * (pnnz ? pnnz : 1) * sizeof *c->pmom);
  c->ptorque = rc_malloc(3 * (pnnz ? pnnz : 1) * sizeof *c->ptorque);
  if (!c->col || !c->val || (fm && !c->fmom) || !c->bval || !c->pcol || !c->pval || !c->pvar ||
      !c->pmom || !c->ptorque) {
    rc_trace__channel_free(c);
    return 0;
  }
  size_t n = 0, pn = 0;
  for (size_t i = 0; i < nface; i++) {
    size_t p = a->row[i], pe = a->row[i + 1], q = b->row[i], qe = b->row[i + 1];
    while (p < pe || q < qe) {
      if (q >= qe || (p < pe && a->col[p] < b->col[q])) {
        c->col[n] = a->col[p];
        if (fm) {
          memcpy(c->fmom + 3 * n, a->fmom + 3 * p, 3 * sizeof(double));
        }
        memcpy(c->bval + ng * n, a->bval + ng * p, ng * sizeof(float));
        c->val[n++] = a->val[p++];
      } else if (p >= pe || b->col[q] < a->col[p]) {
        c->col[n] = b->col[q];
        if (fm) {
          memcpy(c->fmom + 3 * n, b->fmom + 3 * q, 3 * sizeof(double));
        }
        memcpy(c->bval + ng * n, b->bval + ng * q, ng * sizeof(float));
        c->val[n++] = b->val[q++];
      } else {
        c->col[n] = a->col[p];
        for (int d = 0; d < 3 && fm; d++) {
          c->fmom[3 * n + (size_t)d] = a->fmom[3 * p + (size_t)d] + b->fmom[3 * q + (size_t)d];
        }
        for (size_t g = 0; g < ng; g++) {
          c->bval[ng * n + g] = a->bval[ng * p + g] + b->bval[ng * q + g];
        }
        c->val[n++] = a->val[p++] + b->val[q++];
      }
    }
    c->row[i + 1] = n;
    p = a->prow[i], pe = a->prow[i + 1], q = b->prow[i], qe = b->prow[i + 1];
    while (p < pe || q < qe) {
      int from_a = q >= qe || (p < pe && a->pcol[p] <= b->pcol[q]);
      int from_b = p >= pe || (q < qe && b->pcol[q] <= a->pcol[p]);
      c->pcol[pn] = from_a ? a->pcol[p] : b->pcol[q];
      c->pval[pn] = (from_a ? a->pval[p] : 0.0) + (from_b ? b->pval[q] : 0.0);
      c->pvar[pn] = (from_a ? a->pvar[p] : 0.0) + (from_b ? b->pvar[q] : 0.0);
      for (int d = 0; d < 3; d++) {
        c->pmom[3 * pn + (size_t)d] = (from_a ? a->pmom[3 * p + (size_t)d] : 0.0) +
                                      (from_b ? b->pmom[3 * q + (size_t)d] : 0.0);
        c->ptorque[3 * pn + (size_t)d] = (from_a ? a->ptorque[3 * p + (size_t)d] : 0.0) +
                                         (from_b ? b->ptorque[3 * q + (size_t)d] : 0.0);
      }
      pn++;
      p += (size_t)from_a;
      q += (size_t)from_b;
    }
    c->prow[i + 1] = pn;
    c->escape[i] = a->escape[i] + b->escape[i];
    for (size_t g = 0; g < ng; g++) {
      c->besc[ng * i + g] = a->besc[ng * i + g] + b->besc[ng * i + g];
    }
    for (size_t g = 0; g < 3 * ng; g++) {
      c->bemom[3 * ng * i + g] = a->bemom[3 * ng * i + g] + b->bemom[3 * ng * i + g];
      c->betor[3 * ng * i + g] = a->betor[3 * ng * i + g] + b->betor[3 * ng * i + g];
    }
    c->escape_var[i] = a->escape_var[i] + b->escape_var[i];
    for (int d = 0; d < 3; d++) {
      c->emom[3 * i + (size_t)d] = a->emom[3 * i + (size_t)d] + b->emom[3 * i + (size_t)d];
      c->emom_var[3 * i + (size_t)d] =
          a->emom_var[3 * i + (size_t)d] + b->emom_var[3 * i + (size_t)d];
      c->etorque[3 * i + (size_t)d] = a->etorque[3 * i + (size_t)d] + b->etorque[3 * i + (size_t)d];
      c->rmom[3 * i + (size_t)d] = a->rmom[3 * i + (size_t)d] + b->rmom[3 * i + (size_t)d];
      c->rtorque[3 * i + (size_t)d] = a->rtorque[3 * i + (size_t)d] + b->rtorque[3 * i + (size_t)d];
    }
  }
  c->nnz = n;
  c->pnnz = pn;
  return 1;
}

/* Paths of a then b, face by face. */
static int merge_paths(rc_trace_paths *c, const rc_trace_paths *a, const rc_trace_paths *b,
                       size_t nface) {
  memset(c, 0, sizeof *c);
  c->npath = a->npath + b->npath;
  c->nevent = a->nevent + b->nevent;
  c->face_first = rc_malloc((nface + 1) * sizeof *c->face_first);
  c->event_first = rc_malloc((c->npath + 1) * sizeof *c->event_first);
  c->events = rc_malloc((c->nevent ? c->nevent : 1) * sizeof *c->events);
  c->end = rc_malloc(c->npath ? c->npath : 1);
  c->dir = rc_malloc(3 * (c->npath ? c->npath : 1) * sizeof *c->dir);
  c->moment = rc_malloc(3 * (c->npath ? c->npath : 1) * sizeof *c->moment);
  if (!c->face_first || !c->event_first || !c->events || !c->end || !c->dir || !c->moment) {
    rc_trace__paths_free(c);
    return 0;
  }
  size_t np = 0, ne = 0;
  c->face_first[0] = 0;
  c->event_first[0] = 0;
  for (size_t i = 0; i < nface; i++) {
    const rc_trace_paths *src[2] = {a, b};
    for (int s = 0; s < 2; s++) {
      const rc_trace_paths *p = src[s];
      for (size_t k = p->face_first[i]; k < p->face_first[i + 1]; k++) {
        size_t e0 = p->event_first[k], e1 = p->event_first[k + 1];
        memcpy(c->events + ne, p->events + e0, (e1 - e0) * sizeof *c->events);
        ne += e1 - e0;
        c->end[np] = p->end[k];
        memcpy(c->dir + 3 * np, p->dir + 3 * k, 3 * sizeof *c->dir);
        memcpy(c->moment + 3 * np, p->moment + 3 * k, 3 * sizeof *c->moment);
        c->event_first[++np] = ne;
      }
    }
    c->face_first[i + 1] = np;
  }
  return 1;
}

/* *a = *a + *b (raw); b is consumed. */
rc_status rc_trace__merge_results(rc_trace_result *a, rc_trace_result *b, rc_error *err) {
  rc_status status = RC_OK;
  rc_trace_channel c[2];
  rc_trace_paths p;
  memset(c, 0, sizeof c);
  memset(&p, 0, sizeof p);
  for (size_t k = 0; k < a->nchannel; k++) {
    if (!merge_channel(&c[k], &a->chan[k], &b->chan[k], a->nface, a->groups)) {
      for (size_t j = 0; j < k; j++) {
        rc_trace__channel_free(&c[j]);
      }
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory merging rounds of ray tracing (%zu bytes)",
              rc_alloc_failed_bytes());
    }
  }
  if (a->paths.face_first && !merge_paths(&p, &a->paths, &b->paths, a->nface)) {
    for (size_t j = 0; j < a->nchannel; j++) {
      rc_trace__channel_free(&c[j]);
    }
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory merging recorded paths (%zu bytes)",
            rc_alloc_failed_bytes());
  }
  for (size_t k = 0; k < a->nchannel; k++) {
    rc_trace__channel_free(&a->chan[k]);
    a->chan[k] = c[k];
  }
  if (a->paths.face_first) {
    rc_trace__paths_free(&a->paths);
    a->paths = p;
  }
  a->rays += b->rays;
  a->batches += b->batches;
  a->rays_traced += b->rays_traced;
cleanup:
  return status;
}
