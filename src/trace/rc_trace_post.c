/*
 * rc_trace_post.c -- what is done with traced results: normalisation of the
 * raw sums, per-part aggregation, reciprocity/closure enforcement and
 * reweighting of recorded specular paths (formulas in rc_trace.h).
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

static rc_status check_match(const rc_trace_result *r, const rc_mesh *m, rc_error *err) {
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
  RC_TRY(check_match(r, m, err));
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
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory aggregating %zu parts", np);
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
/* Reciprocity and closure                                                   */

/* Weight w_j of face j for channel `which` (see rc_trace_symmetrize). */
static double face_weight(const rc_mesh *m, const double *specular, int spec, size_t j) {
  if (!spec || specular == NULL) {
    return 1.0;
  }
  size_t f = j >> 1;
  uint32_t mat = (j & 1) ? m->mat_back[f] : m->mat_front[f];
  return 1.0 - specular[mat];
}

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

/* The defects of the report: reciprocity, the largest |G_ij - G_ji| /
 * max(A_i, A_j) over the entries (i, j) of the symmetric block (both faces
 * active, both weights > 0; G_ij = A_i F_ij / w_j, G_ji = 0 where F_ji is
 * absent); closure, the largest |sum_j F_ij + E_i - 1| over active faces.
 * rc_trace_symmetrize takes them in its sweeps, before and after. */

rc_status rc_trace_symmetrize(rc_trace_result *r, const rc_mesh *m, const double *specular,
                              size_t nmat, int which, rc_trace_sym_report *rep, rc_error *err) {
  rc_status status = RC_OK;
  uint8_t *symflag = NULL;
  double *w = NULL, *rowsum = NULL, *pacc = NULL, *scale = NULL, *target = NULL;
  size_t *trow = NULL, *nrow = NULL, *nprow = NULL, *fill = NULL;
  uint32_t *tcol = NULL, *ncol = NULL, *npcol = NULL, *touched = NULL;
  double *nval = NULL, *nfm = NULL, *npval = NULL, *npvar = NULL, *npmom = NULL, *nptor = NULL;
  uint8_t *hit = NULL, *sfit = NULL;
  float *nbv = NULL;
  size_t *tsrc = NULL, *partner = NULL;
  RC_TRY(check_match(r, m, err));
  int spec = which == RC_TRACE_SPECULAR && r->nchannel > 1;
  rc_trace_channel *ch = &r->chan[spec ? 1 : 0];
  size_t nface = r->nface, np = r->npart;
  if (spec && specular) {
    for (size_t f = 0; f < m->nfacet; f++) {
      if (m->mat_front[f] >= nmat || m->mat_back[f] >= nmat) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0, "facet %zu names materials %u/%u beyond the %zu given", f,
                m->mat_front[f], m->mat_back[f], nmat);
      }
    }
  }
  w = rc_calloc(nface ? nface : 1, sizeof *w);
  RC_CHECK_ALLOC(w, nface * sizeof *w);
  for (size_t j = 0; j < nface; j++) {
    w[j] = face_weight(m, specular, spec, j);
  }
  rc_trace_sym_report rp;
  memset(&rp, 0, sizeof rp);
  /* the defects before (see above) are taken in the merge below,
   * which meets every entry and its transpose */
  /* Which entries take part: both faces active with positive weights. */
#define QUAL(i, j) (r->active[i] && r->active[j] && w[i] > 0.0 && w[j] > 0.0)
  /* pattern of the transpose of the qualifying part: T(j, i) exists when
   * F_ij does; tsrc holds the index of that F_ij, so that its value is read
   * without a search (peak memory near 20 bytes per entry of the result,
   * above its own size) */
  trow = rc_calloc(nface + 1, sizeof *trow);
  RC_CHECK_ALLOC(trow, (nface + 1) * sizeof *trow);
  for (size_t i = 0; i < nface; i++) {
    for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
      size_t j = ch->col[e];
      if (QUAL(i, j)) {
        trow[j + 1]++;
      }
    }
  }
  for (size_t j = 0; j < nface; j++) {
    trow[j + 1] += trow[j];
  }
  size_t tn = trow[nface];
  tcol = rc_malloc((tn ? tn : 1) * sizeof *tcol);
  tsrc = rc_malloc((tn ? tn : 1) * sizeof *tsrc);
  fill = rc_malloc((nface ? nface : 1) * sizeof *fill);
  RC_CHECK_ALLOC(tcol, (tn ? tn : 1) * sizeof *tcol);
  RC_CHECK_ALLOC(tsrc, (tn ? tn : 1) * sizeof *tsrc);
  RC_CHECK_ALLOC(fill, nface * sizeof *fill);
  memcpy(fill, trow, nface * sizeof *fill);
  for (size_t i = 0; i < nface; i++) { /* rows in order: columns of T ascend */
    for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
      size_t j = ch->col[e];
      if (QUAL(i, j)) {
        tsrc[fill[j]] = e;
        tcol[fill[j]++] = (uint32_t)i;
      }
    }
  }
  /* new rows: union of row i of F and row i of T */
  size_t cap = ch->nnz + tn;
  nrow = rc_calloc(nface + 1, sizeof *nrow);
  ncol = rc_malloc((cap ? cap : 1) * sizeof *ncol);
  nval = rc_malloc((cap ? cap : 1) * sizeof *nval);
  RC_CHECK_ALLOC(nrow, (nface + 1) * sizeof *nrow);
  RC_CHECK_ALLOC(ncol, (cap ? cap : 1) * sizeof *ncol);
  RC_CHECK_ALLOC(nval, (cap ? cap : 1) * sizeof *nval);
  if (ch->fmom) {
    /* momenta stay as traced: an entry created by the transpose gets 0 */
    nfm = rc_calloc(3 * (cap ? cap : 1), sizeof *nfm);
    RC_CHECK_ALLOC(nfm, 3 * (cap ? cap : 1) * sizeof *nfm);
  }
  size_t ng = (size_t)r->groups;
  if (ch->bval) {
    /* so do the batch-group estimates (the traced values, for the error
     * propagation of rc_trace_linear_var) */
    nbv = rc_calloc(ng * (cap ? cap : 1), sizeof *nbv);
    RC_CHECK_ALLOC(nbv, ng * (cap ? cap : 1) * sizeof *nbv);
  }
  size_t nn = 0;
  for (size_t i = 0; i < nface; i++) {
    double Ai = m->area[i >> 1];
    double rsum = 0.0; /* traced row sum, for the closure defect before */
    size_t p = ch->row[i], pe = ch->row[i + 1], q = trow[i], qe = trow[i + 1];
    while (p < pe || q < qe) {
      size_t jp = p < pe ? ch->col[p] : SIZE_MAX, jq = q < qe ? tcol[q] : SIZE_MAX;
      size_t j = jp < jq ? jp : jq;
      double v;
      if (jp == j && !QUAL(i, j)) {
        v = ch->val[p]; /* not part of the symmetric block: unchanged */
      } else {
        double Aj = m->area[j >> 1];
        double fij = jp == j ? ch->val[p] : 0.0, fji = 0.0;
        if (jq == j) {
          fji = ch->val[tsrc[q]]; /* T(i, j) exists: so does F_ji */
        }
        double gij = Ai * fij / w[j], gji = Aj * fji / w[i];
        if (jp == j) {
          /* reciprocity defect before, see above */
          double d = fabs(gij - gji) / (Ai > Aj ? Ai : Aj);
          rp.reciprocity_before = d > rp.reciprocity_before ? d : rp.reciprocity_before;
        }
        /* Eq. 10h: the weighted mean of the two estimates of G_ij = G_ji with
         * weights that do not depend on them, a_i = N / A_i (the inverse of
         * var(G_ij) = A_i G (1 - F_ij / w_j) / N without the factor that
         * would have to be estimated; Eq. 10i: weights taken from the
         * estimates bias the mean upward by ~1/(2N)).  The small face, which
         * sends many more rays per unit area towards the pair, dominates.
         * Evaluated in the same order for (i, j) and (j, i), so that the two
         * results are the same bits. */
        double g = i < j ? (Aj * gij + Ai * gji) / (Ai + Aj) : (Ai * gji + Aj * gij) / (Aj + Ai);
        v = w[j] * g / Ai;
      }
      if (nfm && jp == j) {
        memcpy(nfm + 3 * nn, ch->fmom + 3 * p, 3 * sizeof(double));
      }
      if (nbv && jp == j) {
        memcpy(nbv + ng * nn, ch->bval + ng * p, ng * sizeof(float));
      }
      if (jp == j) {
        rsum += ch->val[p];
      }
      p += jp == j;
      q += jq == j;
      ncol[nn] = (uint32_t)j;
      nval[nn++] = v;
    }
    nrow[i + 1] = nn;
    if (r->active[i]) {
      double c = fabs(rsum + ch->escape[i] - 1.0);
      rp.closure_before = c > rp.closure_before ? c : rp.closure_before;
    }
  }
  rc_free(tcol);
  tcol = NULL;
  rc_free(tsrc);
  tsrc = NULL;
  /* which stored entries are symmetric, once (the sweeps below read it) */
  symflag = rc_malloc(nn ? nn : 1);
  RC_CHECK_ALLOC(symflag, nn ? nn : 1);
  for (size_t i = 0; i < nface; i++) {
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      symflag[e] = (uint8_t)QUAL(i, ncol[e]);
    }
  }
  /* partner[e]: the index of (j, i) for a symmetric entry e = (i, j).  The
   * symmetric entries are structurally symmetric (row i is the union of
   * row and column i), so visiting rows i in order meets the entries of
   * column j in the order of row j's symmetric entries: a cursor per row.
   * A mismatch (never expected) falls back to the search. */
  partner = rc_malloc((nn ? nn : 1) * sizeof *partner);
  RC_CHECK_ALLOC(partner, (nn ? nn : 1) * sizeof *partner);
  memcpy(fill, nrow, nface * sizeof *fill);
  for (size_t i = 0; i < nface; i++) {
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      if (!symflag[e]) {
        continue;
      }
      size_t j = ncol[e], t = fill[j];
      while (t < nrow[j + 1] && !symflag[t]) {
        t++;
      }
      if (t < nrow[j + 1] && ncol[t] == i) {
        fill[j] = t + 1;
      } else {
        t = rc_trace__find_entry(nrow, ncol, j, i);
      }
      partner[e] = t;
    }
  }
  /* closure, step 1: symmetric iterative proportional fitting of the
   * symmetric block towards the traced row sums, F'_ij = s_i F_ij s_j for
   * qualifying (i, j), so that G stays symmetric */
  rowsum = rc_malloc((nface ? nface : 1) * sizeof *rowsum);
  scale = rc_malloc((nface ? nface : 1) * sizeof *scale);
  target = rc_malloc((nface ? nface : 1) * sizeof *target);
  RC_CHECK_ALLOC(rowsum, nface * sizeof *rowsum);
  RC_CHECK_ALLOC(scale, nface * sizeof *scale);
  RC_CHECK_ALLOC(target, nface * sizeof *target);
  for (size_t i = 0; i < nface; i++) {
    double fixed = 0.0, sym = 0.0;
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      if (symflag[e]) {
        sym += nval[e];
      } else {
        fixed += nval[e];
      }
    }
    scale[i] = 1.0;
    /* target of the symmetric block: traced row sum 1 - E_i minus the
     * entries that are not part of it; rows without a (positive) target
     * keep s_i = 1 */
    /* Only rows whose rays all hit (E_i = 0 as traced: faces inside an
     * enclosure) are fitted back to their total: there the mean must not
     * open a leak. Elsewhere the traced total is itself noisy (a face with a
     * single hit on a small neighbour), and fitting to it would push that
     * noise back into the neighbour's accurate row; those rows take
     * E_i = 1 - sum_j F_ij below. */
    target[i] =
        r->active[i] && sym > 0.0 && ch->escape[i] == 0.0 ? (1.0 - ch->escape[i]) - fixed : 0.0;
  }
  double defect = 0.0, past = HUGE_VAL; /* past: the defect RC_TRACE_SYM_STALL sweeps ago */
  int it = 0;
  for (;; it++) {
    defect = 0.0;
    for (size_t i = 0; i < nface; i++) {
      if (target[i] <= 0.0) {
        continue;
      }
      double s = 0.0;
      for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
        if (symflag[e]) {
          s += nval[e] * scale[ncol[e]];
        }
      }
      rowsum[i] = s * scale[i];
      defect = fmax(defect, fabs(rowsum[i] / target[i] - 1.0));
    }
    if (defect <= RC_TRACE_SYM_TOL || it >= RC_TRACE_SYM_MAX_ITER) {
      break;
    }
    if (it % RC_TRACE_SYM_STALL == 0) {
      if (defect > 0.5 * past) {
        break; /* stalled: the targets are not all reachable */
      }
      past = defect;
    }
    for (size_t i = 0; i < nface; i++) {
      if (target[i] > 0.0 && rowsum[i] > 0.0) {
        scale[i] *= sqrt(target[i] / rowsum[i]);
      }
    }
  }
  rp.iterations = it;
  rp.target_defect = defect;
  sfit = rc_malloc(nface ? nface : 1);
  RC_CHECK_ALLOC(sfit, nface ? nface : 1);
  for (size_t i = 0; i < nface; i++) {
    sfit[i] = target[i] > 0.0;
  }
  for (size_t i = 0; i < nface; i++) {
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      if (symflag[e]) {
        nval[e] *= scale[i] * scale[ncol[e]]; /* s_i s_j == s_j s_i exactly */
      }
    }
  }
  /* step 2: where a target could not be met and the row is over-full,
   * scale row and column i down by 1 / (row sum), in index order (this only
   * lowers other rows, so one pass leaves every row sum <= 1) */
  for (size_t i = 0; i < nface; i++) {
    double s = 0.0;
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      s += nval[e];
    }
    rowsum[i] = s;
  }
  for (size_t i = 0; i < nface; i++) {
    if (!r->active[i] || rowsum[i] <= 1.0 + RC_TRACE_SYM_TOL) {
      continue; /* an excess at the fitting tolerance is left to the clamp below */
    }
    double s = 1.0 / rowsum[i];
    rp.scaled_rows++;
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      size_t j = ncol[e];
      nval[e] *= s;
      if (j != i && symflag[e]) {
        size_t t = partner[e];
        if (t != (size_t)-1) {
          double old = nval[t];
          nval[t] = old * s;
          rowsum[j] -= old - nval[t];
        }
      }
    }
    rowsum[i] = 1.0;
  }
#undef QUAL
  for (size_t i = 0; i < nface; i++) {
    if (!r->active[i]) {
      continue;
    }
    double s = 0.0;
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      s += nval[e];
    }
    double e_ = 1.0 - s;
    ch->escape[i] = e_ > 0.0 ? e_ : 0.0;
  }
  /* the defects after, on the result (its
   * symmetric entries are symflag's, their transposes partner's) */
  for (size_t i = 0; i < nface; i++) {
    if (!r->active[i]) {
      continue;
    }
    double s = 0.0, Ai = m->area[i >> 1];
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      size_t j = ncol[e];
      s += nval[e];
      if (!symflag[e]) {
        continue;
      }
      double Aj = m->area[j >> 1];
      size_t t = partner[e];
      double gij = Ai * nval[e] / w[j];
      double gji = t == (size_t)-1 ? 0.0 : Aj * nval[t] / w[i];
      double d = fabs(gij - gji) / (Ai > Aj ? Ai : Aj);
      rp.reciprocity_after = d > rp.reciprocity_after ? d : rp.reciprocity_after;
    }
    double c = fabs(s + ch->escape[i] - 1.0);
    rp.closure_after = c > rp.closure_after ? c : rp.closure_after;
  }
  rc_free(partner);
  partner = NULL;
  /* face-to-part rows from the new face rows (momenta/variances kept for
   * the parts already present, zero for new ones) */
  pacc = rc_calloc(np ? np : 1, sizeof *pacc);
  hit = rc_calloc(np ? np : 1, 1);
  touched = rc_malloc((np ? np : 1) * sizeof *touched);
  nprow = rc_calloc(nface + 1, sizeof *nprow);
  RC_CHECK_ALLOC(pacc, np * sizeof *pacc);
  RC_CHECK_ALLOC(hit, np);
  RC_CHECK_ALLOC(touched, np * sizeof *touched);
  RC_CHECK_ALLOC(nprow, (nface + 1) * sizeof *nprow);
  size_t pcap = ch->pnnz + nn;
  pcap = pcap ? pcap : 1;
  npcol = rc_malloc(pcap * sizeof *npcol);
  npval = rc_malloc(pcap * sizeof *npval);
  npvar = rc_malloc(pcap * sizeof *npvar);
  npmom = rc_malloc(3 * pcap * sizeof *npmom);
  nptor = rc_malloc(3 * pcap * sizeof *nptor);
  RC_CHECK_ALLOC(npcol, pcap * sizeof *npcol);
  RC_CHECK_ALLOC(npval, pcap * sizeof *npval);
  RC_CHECK_ALLOC(npvar, pcap * sizeof *npvar);
  RC_CHECK_ALLOC(npmom, 3 * pcap * sizeof *npmom);
  RC_CHECK_ALLOC(nptor, 3 * pcap * sizeof *nptor);
  size_t pn = 0;
  for (size_t i = 0; i < nface; i++) {
    size_t nt = 0;
    for (size_t e = nrow[i]; e < nrow[i + 1]; e++) {
      uint32_t q = m->part[ncol[e] >> 1];
      if (!hit[q]) {
        hit[q] = 1;
        touched[nt++] = q;
      }
      pacc[q] += nval[e];
    }
    for (size_t e = ch->prow[i]; e < ch->prow[i + 1]; e++) {
      uint32_t q = ch->pcol[e];
      if (!hit[q]) {
        hit[q] = 1;
        touched[nt++] = q;
      }
    }
    /* parts in ascending order (insertion sort: rows touch few parts) */
    for (size_t a = 1; a < nt; a++) {
      uint32_t k = touched[a];
      size_t b = a;
      while (b > 0 && touched[b - 1] > k) {
        touched[b] = touched[b - 1];
        b--;
      }
      touched[b] = k;
    }
    size_t old = ch->prow[i];
    for (size_t a = 0; a < nt; a++) {
      uint32_t q = touched[a];
      while (old < ch->prow[i + 1] && ch->pcol[old] < q) {
        old++;
      }
      int have = old < ch->prow[i + 1] && ch->pcol[old] == q;
      npcol[pn] = q;
      npval[pn] = pacc[q];
      npvar[pn] = have ? ch->pvar[old] : 0.0;
      for (int d = 0; d < 3; d++) {
        npmom[3 * pn + (size_t)d] = have ? ch->pmom[3 * old + (size_t)d] : 0.0;
        nptor[3 * pn + (size_t)d] = have ? ch->ptorque[3 * old + (size_t)d] : 0.0;
      }
      pn++;
      pacc[q] = 0.0;
      hit[q] = 0;
    }
    nprow[i + 1] = pn;
  }
  /* install */
  rc_free(ch->row);
  rc_free(ch->col);
  rc_free(ch->val);
  rc_free(ch->fmom);
  rc_free(ch->bval);
  rc_free(ch->sym_scale);
  rc_free(ch->sym_fit);
  rc_free(ch->sym_w);
  ch->sym_w = w;
  w = NULL;
  ch->row = nrow;
  ch->col = ncol;
  ch->val = nval;
  ch->fmom = nfm;
  ch->bval = nbv;
  ch->sym_scale = scale;
  ch->sym_fit = sfit;
  ch->nnz = nn;
  nrow = NULL;
  ncol = NULL;
  nval = NULL;
  nfm = NULL;
  nbv = NULL;
  scale = NULL;
  sfit = NULL;
  rc_free(ch->prow);
  rc_free(ch->pcol);
  rc_free(ch->pval);
  rc_free(ch->pvar);
  rc_free(ch->pmom);
  rc_free(ch->ptorque);
  ch->prow = nprow;
  ch->pcol = npcol;
  ch->pval = npval;
  ch->pvar = npvar;
  ch->pmom = npmom;
  ch->ptorque = nptor;
  ch->pnnz = pn;
  nprow = NULL;
  npcol = NULL;
  npval = NULL;
  npvar = NULL;
  npmom = NULL;
  nptor = NULL;
  if (rep) {
    *rep = rp;
  }
cleanup:
  rc_free(symflag);
  rc_free(sfit);
  rc_free(nbv);
  rc_free(w);
  rc_free(rowsum);
  rc_free(scale);
  rc_free(target);
  rc_free(pacc);
  rc_free(hit);
  rc_free(touched);
  rc_free(trow);
  rc_free(tcol);
  rc_free(tsrc);
  rc_free(partner);
  rc_free(fill);
  rc_free(nrow);
  rc_free(ncol);
  rc_free(nval);
  rc_free(nfm);
  rc_free(nprow);
  rc_free(npcol);
  rc_free(npval);
  rc_free(npvar);
  rc_free(npmom);
  rc_free(nptor);
  return status;
}

/* ------------------------------------------------------------------------ */
/* Reweighting recorded paths                                                */

static int u32_cmp(const void *a, const void *b) {
  uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return x < y ? -1 : (x > y);
}

rc_status rc_trace_reweight(rc_trace_channel *out, const rc_trace_result *r, const rc_mesh *m,
                            const double *specular, size_t nmat, rc_error *err) {
  rc_status status = RC_OK;
  double *acc = NULL;
  uint8_t *seen = NULL;
  uint32_t *keys = NULL;
  memset(out, 0, sizeof *out);
  RC_TRY(check_match(r, m, err));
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
  const rc_trace_channel *d = &r->chan[0];
  size_t nface = r->nface;
  double N = (double)r->rays, inv = 1.0 / N;
  if (!rc_trace__channel_alloc(out, nface)) {
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for a reweighted channel of %zu faces", nface);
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
  RC_CHECK_ALLOC(acc && seen && keys ? acc : NULL, nface * 9 + 8 * kcap);
  /* the result has at most `total` entries: reserve them once */
  out->col = rc_malloc((total ? total : 1) * sizeof *out->col);
  out->val = rc_malloc((total ? total : 1) * sizeof *out->val);
  if (out->col == NULL || out->val == NULL) {
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory reweighting paths (%zu entries)", total);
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
