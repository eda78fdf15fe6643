/*
 * rc_trace_post.c -- what is done with traced results: normalisation of the
 * raw sums, per-part aggregation and reweighting of recorded specular paths
 * (formulas in rc_trace.h); the reciprocity/closure enforcement is in
 * rc_trace_sym.c.
 *
 * All of it works on the CSR arrays of a channel; scratch is O(faces +
 * nnz) and allocated once per call.  Sums run in index order, so results are
 * deterministic.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rc_trace.h"
#include "../core/rc_alloc.h"
#include "rc_trace_impl.h"

/* Variance of the mean of B batch means from raw sum S (N rays) and M2. */
static inline double raw_var(double s, double m2, double n_total, int nb) {
  double mean = s / n_total;
  double b = (double)nb;
  double v = (m2 - b * mean * mean) / (b * (b - 1.0));
  return v > 0.0 ? v : 0.0;
}

void rc_trace__finalize(rc_trace_result *r) {
  double n = (double)r->rays, inv = 1.0 / n;
  int nb = r->batches;
  for (size_t c = 0; c < r->nchannel; c++) {
    rc_trace_channel *ch = &r->chan[c];
    for (size_t e = 0; e < ch->nnz; e++) {
      ch->val[e] *= inv;
    }
    for (size_t e = 0; ch->fmom && e < 3 * ch->nnz; e++) {
      ch->fmom[e] *= inv;
    }
    /* group sums -> group means: each group holds N / G rays */
    size_t ng = (size_t)r->groups;
    double ginv = (double)ng * inv;
    for (size_t e = 0; ch->bval && e < ng * ch->nnz; e++) {
      ch->bval[e] = (float)((double)ch->bval[e] * ginv);
    }
    for (size_t e = 0; ch->besc && e < ng * r->nface; e++) {
      ch->besc[e] *= ginv;
    }
    for (size_t e = 0; ch->bemom && e < 3 * ng * r->nface; e++) {
      ch->bemom[e] *= ginv;
      ch->betor[e] *= ginv;
    }
    for (size_t i = 0; i < r->nface; i++) {
      ch->escape_var[i] = raw_var(ch->escape[i], ch->escape_var[i], n, nb);
      ch->escape[i] *= inv;
      for (int d = 0; d < 3; d++) {
        size_t k = 3 * i + (size_t)d;
        ch->emom_var[k] = raw_var(ch->emom[k], ch->emom_var[k], n, nb);
        ch->emom[k] *= inv;
        ch->etorque[k] *= inv;
        ch->rmom[k] *= inv;
        ch->rtorque[k] *= inv;
      }
    }
    for (size_t e = 0; e < ch->pnnz; e++) {
      ch->pvar[e] = raw_var(ch->pval[e], ch->pvar[e], n, nb);
      ch->pval[e] *= inv;
      for (int d = 0; d < 3; d++) {
        ch->pmom[3 * e + (size_t)d] *= inv;
        ch->ptorque[3 * e + (size_t)d] *= inv;
      }
    }
  }
}

void rc_trace_parts_destroy(rc_trace_parts **pp) {
  if (pp == NULL || *pp == NULL) {
    return;
  }
  rc_trace_parts *p = *pp;
  rc_free(p->area);
  rc_free(p->F);
  rc_free(p->F_err);
  rc_free(p->escape);
  rc_free(p->escape_err);
  rc_free(p->emom);
  rc_free(p->emom_err);
  rc_free(p->mom);
  rc_free(p->torque);
  rc_free(p);
  *pp = NULL;
}

rc_status rc_trace__check_match(const rc_trace_result *r, const rc_mesh *m, rc_error *err) {
  if (m->nfacet != r->nfacet) {
    return rc_error_set(err, RC_ERR_INPUT, NULL, 0,
                        "the mesh has %zu facets but the exchange factors were computed for %zu",
                        m->nfacet, r->nfacet);
  }
  return RC_OK;
}

rc_status rc_trace__aggregate(rc_trace_parts **out, const rc_trace_result *r, const rc_mesh *m,
                              int which, int raw, rc_error *err) {
  rc_status status = RC_OK;
  rc_trace_parts *p = NULL;
  *out = NULL;
  RC_TRY(rc_trace__check_match(r, m, err));
  const rc_trace_channel *ch = rc_trace_channel_get(r, which);
  size_t np = r->npart;
  double n = (double)r->rays, inv = raw ? 1.0 / n : 1.0;
  p = rc_calloc(1, sizeof *p);
  RC_CHECK_ALLOC(p, sizeof *p);
  p->npart = np;
  size_t n1 = np ? np : 1, n2 = n1 * n1;
  p->area = rc_calloc(n1, sizeof *p->area);
  p->F = rc_calloc(n2, sizeof *p->F);
  p->F_err = rc_calloc(n2, sizeof *p->F_err);
  p->escape = rc_calloc(n1, sizeof *p->escape);
  p->escape_err = rc_calloc(n1, sizeof *p->escape_err);
  p->emom = rc_calloc(3 * n1, sizeof *p->emom);
  p->emom_err = rc_calloc(3 * n1, sizeof *p->emom_err);
  p->mom = rc_calloc(3 * n2, sizeof *p->mom);
  p->torque = rc_calloc(3 * n2, sizeof *p->torque);
  if (!p->area || !p->F || !p->F_err || !p->escape || !p->escape_err || !p->emom || !p->emom_err ||
      !p->mom || !p->torque) {
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory aggregating %zu parts (%zu bytes)", np,
            rc_alloc_failed_bytes());
  }
  for (size_t i = 0; i < r->nface; i++) {
    if (r->active[i]) {
      p->area[m->part[i >> 1]] += m->area[i >> 1];
    }
  }
  /* sums of A_i x_i and of A_i^2 var_i; divided by A_p (A_p^2) at the end */
  for (size_t i = 0; i < r->nface; i++) {
    if (!r->active[i]) {
      continue;
    }
    size_t a = m->part[i >> 1];
    double A = m->area[i >> 1];
    for (size_t e = ch->prow[i]; e < ch->prow[i + 1]; e++) {
      size_t q = ch->pcol[e];
      double v = ch->pval[e] * inv;
      double var = raw ? raw_var(ch->pval[e], ch->pvar[e], n, r->batches) : ch->pvar[e];
      p->F[a * np + q] += A * v;
      p->F_err[a * np + q] += A * A * var;
      for (int d = 0; d < 3; d++) {
        p->mom[3 * (a * np + q) + (size_t)d] += A * ch->pmom[3 * e + (size_t)d] * inv;
        p->torque[3 * (a * np + q) + (size_t)d] += A * ch->ptorque[3 * e + (size_t)d] * inv;
      }
    }
    double var = raw ? raw_var(ch->escape[i], ch->escape_var[i], n, r->batches) : ch->escape_var[i];
    p->escape_err[a] += A * A * var;
    for (int d = 0; d < 3; d++) {
      size_t k = 3 * i + (size_t)d;
      double vv = raw ? raw_var(ch->emom[k], ch->emom_var[k], n, r->batches) : ch->emom_var[k];
      p->emom[3 * a + (size_t)d] += A * ch->emom[k] * inv;
      p->emom_err[3 * a + (size_t)d] += A * A * vv;
    }
  }
  for (size_t a = 0; a < np; a++) {
    double A = p->area[a];
    if (A <= 0.0) {
      continue;
    }
    double s = 0.0;
    for (size_t q = 0; q < np; q++) {
      p->F[a * np + q] /= A;
      p->F_err[a * np + q] = sqrt(p->F_err[a * np + q]) / A;
      s += p->F[a * np + q];
      for (int d = 0; d < 3; d++) {
        p->mom[3 * (a * np + q) + (size_t)d] /= A;
        p->torque[3 * (a * np + q) + (size_t)d] /= A;
      }
    }
    p->escape[a] = 1.0 - s;
    p->escape_err[a] = sqrt(p->escape_err[a]) / A;
    for (int d = 0; d < 3; d++) {
      p->emom[3 * a + (size_t)d] /= A;
      p->emom_err[3 * a + (size_t)d] = sqrt(p->emom_err[3 * a + (size_t)d]) / A;
    }
  }
  *out = p;
  p = NULL;
cleanup:
  rc_trace_parts_destroy(&p);
  return status;
}

rc_status rc_trace_aggregate(rc_trace_parts **out, const rc_trace_result *r, const rc_mesh *m,
                             int which, rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_trace__aggregate(out, r, m, which, 0, err));
  status = rc_trace_parts_errors(*out, r, m, which, err);
  if (status != RC_OK) {
    rc_trace_parts_destroy(out);
  }
cleanup:
  return status;
}

/* ------------------------------------------------------------------------ */
/* CSR search                                                                */

/* Index of entry (i, j) in CSR rows, or (size_t)-1. */
size_t rc_trace__find_entry(const size_t *row, const uint32_t *col, size_t i, size_t j) {
  size_t lo = row[i], hi = row[i + 1];
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (col[mid] < j) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo < row[i + 1] && col[lo] == j ? lo : (size_t)-1;
}

/* ------------------------------------------------------------------------ */
/* Reweighting recorded paths                                                */

static int u32_cmp(const void *a, const void *b) {
  uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return x < y ? -1 : (x > y);
}

/* The inputs of rc_trace_reweight: mesh, recorded paths, reflectances in
 * [0, 1] for every material named. */
static rc_status reweight_check(const rc_trace_result *r, const rc_mesh *m, const double *specular,
                                size_t nmat, rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_trace__check_match(r, m, err));
  const rc_trace_paths *P = &r->paths;
  if (P->face_first == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "no specular paths were recorded (trace with record_paths = 1 and specular "
            "surfaces)");
  }
  if (specular == NULL) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "reweighting needs the new specular reflectances");
  }
  for (size_t k = 0; k < nmat; k++) {
    if (!(specular[k] >= 0.0 && specular[k] <= 1.0)) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "material %zu: specular reflectance %g is not in [0, 1]", k,
              specular[k]);
    }
  }
  for (size_t f = 0; f < m->nfacet; f++) {
    if (m->mat_front[f] >= nmat || m->mat_back[f] >= nmat) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "facet %zu names materials %u/%u beyond the %zu given", f,
              m->mat_front[f], m->mat_back[f], nmat);
    }
  }
cleanup:
  return status;
}

rc_status rc_trace_reweight(rc_trace_channel *out, const rc_trace_result *r, const rc_mesh *m,
                            const double *specular, size_t nmat, rc_error *err) {
  rc_status status = RC_OK;
  double *acc = NULL;
  uint8_t *seen = NULL;
  uint32_t *keys = NULL;
  memset(out, 0, sizeof *out);
  RC_TRY(reweight_check(r, m, specular, nmat, err));
  const rc_trace_paths *P = &r->paths;
  const rc_trace_channel *d = &r->chan[0];
  size_t nface = r->nface;
  double N = (double)r->rays, inv = 1.0 / N;
  if (!rc_trace__channel_alloc(out, nface)) {
    RC_FAIL(RC_ERR_NOMEM, NULL, 0,
            "out of memory for a reweighted channel of %zu faces (%zu bytes)", nface,
            rc_alloc_failed_bytes());
  }
  rc_free(out->prow);
  out->prow = NULL;
  /* per row: the deposits summed per receiving face in a dense
   * accumulator (acc, in the order the contributions come, as the ray
   * counts of the direct row first, then the paths in order), the faces
   * met listed in keys: the direct row's (ascending) first, then the new
   * ones from the paths, sorted and merged in */
  acc = rc_malloc((nface ? nface : 1) * sizeof *acc);
  seen = rc_calloc(nface ? nface : 1, 1);
  size_t kcap = 0, total = 0;
  for (size_t i = 0; i < nface; i++) {
    size_t need = (d->row[i + 1] - d->row[i]) +
                  (P->event_first[P->face_first[i + 1]] - P->event_first[P->face_first[i]]);
    kcap = need > kcap ? need : kcap;
    total += need;
  }
  keys = rc_malloc(2 * (kcap ? kcap : 1) * sizeof *keys);
  RC_CHECK_ALLOC(acc, (nface ? nface : 1) * sizeof *acc);
  RC_CHECK_ALLOC(seen, nface ? nface : 1);
  RC_CHECK_ALLOC(keys, 2 * (kcap ? kcap : 1) * sizeof *keys);
  /* the result has at most `total` entries: reserve them once */
  out->col = rc_malloc((total ? total : 1) * sizeof *out->col);
  out->val = rc_malloc((total ? total : 1) * sizeof *out->val);
  if (out->col == NULL || out->val == NULL) {
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory reweighting paths (%zu entries, %zu bytes)",
            total, rc_alloc_failed_bytes());
  }
  size_t nnz = 0;
  for (size_t i = 0; i < nface; i++) {
    size_t nd = 0, nk;
    /* direct row in ray counts (exact integers: weights were 1) */
    for (size_t e = d->row[i]; e < d->row[i + 1]; e++) {
      uint32_t j = d->col[e];
      keys[nd++] = j;
      seen[j] = 1;
      acc[j] = 0.0;
      acc[j] += rint(d->val[e] * N);
    }
    nk = nd;
    double esc = rint(d->escape[i] * N);
    double ev[3] = {d->emom[3 * i], d->emom[3 * i + 1], d->emom[3 * i + 2]};
    double et[3] = {d->etorque[3 * i], d->etorque[3 * i + 1], d->etorque[3 * i + 2]};
    for (size_t k = P->face_first[i]; k < P->face_first[i + 1]; k++) {
      size_t e0 = P->event_first[k], e1 = P->event_first[k + 1];
      double wt = 1.0;
      uint32_t j0 = P->events[e0];
      if (!seen[j0]) { /* counted in the direct row: never expected */
        seen[j0] = 1;
        acc[j0] = 0.0;
        keys[nk++] = j0;
      }
      acc[j0] += -1.0; /* this ray's first hit, counted in the direct row */
      for (size_t e = e0; e < e1; e++) {
        uint32_t j = P->events[e];
        size_t f = j >> 1;
        double rho = specular[(j & 1) ? m->mat_back[f] : m->mat_front[f]];
        double dep;
        if (e + 1 == e1 && P->end[k] == RC_TRACE_PATH_STOP) {
          dep = wt;
          wt = 0.0;
        } else {
          dep = wt - wt * rho;
          wt = wt * rho;
        }
        if (!seen[j]) {
          seen[j] = 1;
          acc[j] = 0.0;
          keys[nk++] = j;
        }
        acc[j] += dep;
      }
      if (P->end[k] == RC_TRACE_PATH_ESCAPE) {
        esc += wt;
        for (int c = 0; c < 3; c++) {
          ev[c] += wt * P->dir[3 * k + (size_t)c] * inv;
          et[c] += wt * P->moment[3 * k + (size_t)c] * inv;
        }
      }
    }
    /* the faces in ascending order: the new ones sorted, then merged with
     * the direct row's into keys + kcap */
    qsort(keys + nd, nk - nd, sizeof *keys, u32_cmp);
    uint32_t *sorted = keys + kcap;
    for (size_t x = 0, y = nd, z = 0; z < nk; z++) {
      sorted[z] = y >= nk || (x < nd && keys[x] < keys[y]) ? keys[x++] : keys[y++];
    }
    size_t len = 0;
    for (size_t z = 0; z < nk; z++) {
      uint32_t j = sorted[z];
      double sum = acc[j];
      seen[j] = 0;
      if (sum != 0.0) {
        out->col[nnz] = j;
        out->val[nnz++] = sum * inv;
        len++;
      }
    }
    out->row[i + 1] = out->row[i] + len;
    out->escape[i] = esc * inv;
    memcpy(out->rmom + 3 * i, d->rmom + 3 * i, 3 * sizeof(double));
    memcpy(out->rtorque + 3 * i, d->rtorque + 3 * i, 3 * sizeof(double));
    for (int c = 0; c < 3; c++) {
      out->emom[3 * i + (size_t)c] = ev[c];
      out->etorque[3 * i + (size_t)c] = et[c];
    }
  }
  out->nnz = out->row[nface];
  if (nnz < total) { /* give back the reserve (keep it if the system will not) */
    uint32_t *c2 = rc_realloc(out->col, (nnz ? nnz : 1) * sizeof *c2);
    out->col = c2 ? c2 : out->col;
    double *v2 = rc_realloc(out->val, (nnz ? nnz : 1) * sizeof *v2);
    out->val = v2 ? v2 : out->val;
  }
cleanup:
  rc_free(acc);
  rc_free(seen);
  rc_free(keys);
  if (status != RC_OK) {
    rc_trace__channel_free(out);
  }
  return status;
}
