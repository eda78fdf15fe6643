/*
 * rc_trace_var.c -- standard errors of linear functionals of a channel's
 * exchange factors, escape fractions and escape moments, propagated through
 * the reciprocity mean and the closure fitting of rc_trace_symmetrize
 * (docs/theory.md, Eqs. 10k-10n; contract in rc_trace.h).
 *
 * Data.  Every face's rays fall into G independent batch groups; the channel
 * keeps each group's estimate of the traced values (bval, besc, bemom,
 * betor).  A functional Y of the final values is linearised, its
 * sensitivities are pulled back to the traced values of each face (the
 * fitting's adjoint, one conjugate-gradient solve on the fitted rows, then
 * the transpose of the mean), and face i's part of Y is evaluated on each
 * of its groups.  Faces are independent, so the variance is the sum over
 * faces of the group variances.  Scratch: O(nnz) per functional.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rc_trace.h"
#include "rc_trace_impl.h"

/* Weight w_j (1 - rho_s in the specular channel, else 1). */
static double wface(const rc_mesh *m, const double *specular, int spec, size_t j) {
  if (!spec || specular == NULL) {
    return 1.0;
  }
  size_t f = j >> 1;
  uint32_t mat = (j & 1) ? m->mat_back[f] : m->mat_front[f];
  return 1.0 - specular[mat];
}

/* Index of entry (i, j), or (size_t)-1. */
static size_t entry_of(const rc_trace_channel *ch, size_t i, size_t j) {
  size_t lo = ch->row[i], hi = ch->row[i + 1];
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (ch->col[mid] < j) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo < ch->row[i + 1] && ch->col[lo] == j ? lo : (size_t)-1;
}

/* Workspace of one call. */
typedef struct vws {
  const rc_trace_result *r;
  const rc_mesh *m;
  const rc_trace_channel *ch;
  double *w;        /* nface weights */
  uint8_t *sym;     /* nnz: entry in the symmetric block */
  size_t *partner;  /* nnz: index of (j, i) for symmetric entries */
  double *rsum;     /* nface: R_i, fitted row sums of the symmetric block */
  double *sig;      /* nnz: sensitivity being pulled back */
  double *c, *y, *res, *p, *q, *dinv; /* nface CG vectors */
} vws;

static void vws_free(vws *v) {
  free(v->w);
  free(v->sym);
  free(v->partner);
  free(v->rsum);
  free(v->sig);
  free(v->c);
  free(v->y);
  free(v->res);
  free(v->p);
  free(v->q);
  free(v->dinv);
}

/* (S y)_i on the fitted rows, Eq. 10m: S = diag(A_i R_i / w_i) + A_i F'_ij / w_j. */
static void s_apply(const vws *v, const double *y, double *out) {
  const rc_trace_channel *ch = v->ch;
  for (size_t i = 0; i < v->r->nface; i++) {
    if (!ch->sym_fit[i]) {
      out[i] = 0.0;
      continue;
    }
    double Ai = v->m->area[i >> 1], s = Ai * v->rsum[i] / v->w[i] * y[i];
    for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
      size_t j = ch->col[e];
      if (v->sym[e] && ch->sym_fit[j]) {
        s += Ai * ch->val[e] / v->w[j] * y[j];
      }
    }
    out[i] = s;
  }
}

/* Solve S y = b on the fitted rows by Jacobi-preconditioned conjugate
 * gradients (S is symmetric by reciprocity and, for the direct channel, a
 * diagonally dominant signless Laplacian: positive semi-definite). Stops at
 * a relative residual of 1e-12, after 4 nfit iterations, or on breakdown. */
static void s_solve(vws *v, const double *b) {
  size_t n = v->r->nface, nfit = 0;
  double bb = 0.0;
  for (size_t i = 0; i < n; i++) {
    v->y[i] = 0.0;
    v->res[i] = v->ch->sym_fit[i] ? b[i] : 0.0;
    v->p[i] = v->res[i] * v->dinv[i];
    bb += v->res[i] * v->res[i];
    nfit += v->ch->sym_fit[i];
  }
  double rz = 0.0;
  for (size_t i = 0; i < n; i++) {
    rz += v->res[i] * v->res[i] * v->dinv[i];
  }
  for (size_t it = 0; bb > 0.0 && it < 4 * nfit + 10; it++) {
    s_apply(v, v->p, v->q);
    double pq = 0.0;
    for (size_t i = 0; i < n; i++) {
      pq += v->p[i] * v->q[i];
    }
    if (!(pq > 0.0)) {
      break;
    }
    double a = rz / pq, rr = 0.0, rz1 = 0.0;
    for (size_t i = 0; i < n; i++) {
      v->y[i] += a * v->p[i];
      v->res[i] -= a * v->q[i];
      rr += v->res[i] * v->res[i];
      rz1 += v->res[i] * v->res[i] * v->dinv[i];
    }
    if (rr <= 1e-24 * bb) {
      break;
    }
    double beta = rz1 / rz;
    rz = rz1;
    for (size_t i = 0; i < n; i++) {
      v->p[i] = v->res[i] * v->dinv[i] + beta * v->p[i];
    }
  }
}

/* Pull v->sig (sensitivities to the final F'_e, with the escape fractions
 * folded in) back to the traced values, in place (Eqs. 10l-10m). */
static void pull_back(vws *v) {
  const rc_trace_channel *ch = v->ch;
  const rc_mesh *m = v->m;
  size_t n = v->r->nface;
  int fitted = 0;
  for (size_t i = 0; i < n; i++) {
    fitted |= ch->sym_fit[i];
  }
  if (fitted) {
    /* c_k = sum_j sig_kj F'_kj + sum_i sig_ik F'_ik over symmetric entries */
    memset(v->c, 0, n * sizeof *v->c);
    for (size_t i = 0; i < n; i++) {
      for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
        if (!v->sym[e]) {
          continue;
        }
        size_t j = ch->col[e];
        double t = v->sig[e] * ch->val[e];
        if (ch->sym_fit[i]) {
          v->c[i] += t;
        }
        if (ch->sym_fit[j]) {
          v->c[j] += t;
        }
      }
    }
    /* M^T nu = c with M = A^-1 S W: S y = c / w, nu = A y */
    for (size_t i = 0; i < n; i++) {
      v->c[i] = ch->sym_fit[i] ? v->c[i] / v->w[i] : 0.0;
    }
    s_solve(v, v->c);
    for (size_t i = 0; i < n; i++) {
      if (!ch->sym_fit[i]) {
        continue;
      }
      double nu = m->area[i >> 1] * v->y[i];
      for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
        if (v->sym[e]) {
          v->sig[e] -= nu;
        }
      }
    }
  }
  /* through the scaling F' = s_i s_j F~ */
  for (size_t i = 0; i < n; i++) {
    for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
      if (v->sym[e]) {
        v->sig[e] *= ch->sym_scale[i] * ch->sym_scale[ch->col[e]];
      }
    }
  }
  /* transpose of the mean (Eq. 10h): dF~_ij/dF^_ij = A_j / (A_i + A_j),
   * dF~_ji/dF^_ij = A_i w_i / (w_j (A_i + A_j)); both partners are read
   * before either is written (the pair is handled at i < j) */
  for (size_t i = 0; i < n; i++) {
    double Ai = m->area[i >> 1];
    for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
      size_t j = ch->col[e];
      if (!v->sym[e] || j <= i) {
        continue; /* each pair once; a flat face never sees itself */
      }
      size_t t = v->partner[e];
      double Aj = m->area[j >> 1], sij = v->sig[e], sji = v->sig[t];
      double d = Ai + Aj;
      v->sig[e] = Aj / d * sij + Ai * v->w[i] / (v->w[j] * d) * sji;
      v->sig[t] = Ai / d * sji + Aj * v->w[j] / (v->w[i] * d) * sij;
    }
  }
}

rc_status rc_trace_linear_var(double *var, const rc_trace_result *r, const rc_mesh *m,
                              const double *specular, size_t nmat, int which, size_t nout,
                              const double *sF, const double *sE, const double *se,
                              const double *st, rc_error *err) {
  rc_status status = RC_OK;
  vws v;
  memset(&v, 0, sizeof v);
  const rc_trace_channel *ch = rc_trace_channel_get(r, which);
  size_t n = r->nface, nnz = ch->nnz, ng = (size_t)r->groups;
  int spec = which == RC_TRACE_SPECULAR && r->nchannel > 1;
  for (size_t k = 0; k < nout; k++) {
    var[k] = NAN;
  }
  if (m->nfacet != r->nfacet) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "the mesh has %zu facets but the exchange factors %zu",
            m->nfacet, r->nfacet);
  }
  if (ch->besc == NULL || (nnz > 0 && ch->bval == NULL) || ng < 2) {
    goto cleanup; /* no batch groups: the errors are unknown (NaN) */
  }
  if (spec && specular) {
    for (size_t f = 0; f < m->nfacet; f++) {
      if (m->mat_front[f] >= nmat || m->mat_back[f] >= nmat) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0, "facet %zu names materials %u/%u beyond the %zu given", f,
                m->mat_front[f], m->mat_back[f], nmat);
      }
    }
  }
  int symd = ch->sym_scale != NULL;
  v.r = r;
  v.m = m;
  v.ch = ch;
  v.w = malloc((n ? n : 1) * sizeof *v.w);
  v.sig = malloc((nnz ? nnz : 1) * sizeof *v.sig);
  RC_CHECK_ALLOC(v.w, n * sizeof *v.w);
  RC_CHECK_ALLOC(v.sig, nnz * sizeof *v.sig);
  for (size_t i = 0; i < n; i++) {
    v.w[i] = wface(m, specular, spec, i);
  }
  if (symd) {
    v.sym = malloc(nnz ? nnz : 1);
    v.partner = malloc((nnz ? nnz : 1) * sizeof *v.partner);
    v.rsum = calloc(n ? n : 1, sizeof *v.rsum);
    RC_CHECK_ALLOC(v.sym, nnz);
    RC_CHECK_ALLOC(v.partner, nnz * sizeof *v.partner);
    RC_CHECK_ALLOC(v.rsum, n * sizeof *v.rsum);
    for (size_t i = 0; i < n; i++) {
      for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
        size_t j = ch->col[e];
        int q = r->active[i] && r->active[j] && v.w[i] > 0.0 && v.w[j] > 0.0;
        v.partner[e] = q ? entry_of(ch, j, i) : (size_t)-1;
        v.sym[e] = (uint8_t)(q && v.partner[e] != (size_t)-1);
        if (v.sym[e]) {
          v.rsum[i] += ch->val[e];
        }
      }
    }
    double *cg[5];
    for (int k = 0; k < 5; k++) {
      cg[k] = calloc(n ? n : 1, sizeof(double));
      if (cg[k] == NULL) {
        for (int l = 0; l < k; l++) {
          free(cg[l]);
        }
        RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory: %zu bytes of error-propagation vectors",
                5 * n * sizeof(double));
      }
    }
    v.c = cg[0];
    v.y = cg[1];
    v.res = cg[2];
    v.p = cg[3];
    v.q = cg[4];
    v.dinv = malloc((n ? n : 1) * sizeof *v.dinv);
    RC_CHECK_ALLOC(v.dinv, n * sizeof *v.dinv);
    for (size_t i = 0; i < n; i++) {
      double d = 0.0;
      if (ch->sym_fit[i]) {
        double Ai = m->area[i >> 1];
        d = Ai * v.rsum[i] / v.w[i];
        size_t e = entry_of(ch, i, i);
        if (e != (size_t)-1 && v.sym[e]) {
          d += Ai * ch->val[e] / v.w[i];
        }
      }
      v.dinv[i] = d > 0.0 ? 1.0 / d : 0.0;
    }
  }
  for (size_t k = 0; k < nout; k++) {
    const double *sFk = sF ? sF + k * nnz : NULL, *sEk = sE ? sE + k * n : NULL;
    const double *sek = se ? se + 3 * k * n : NULL, *stk = st ? st + 3 * k * n : NULL;
    /* sensitivities to the final F'_e; after the symmetrisation E_i = 1 -
     * sum_j F'_ij on active faces, so dY/dE_i folds into row i */
    for (size_t i = 0; i < n; i++) {
      double fold = symd && sEk && r->active[i] ? sEk[i] : 0.0;
      for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
        v.sig[e] = (sFk ? sFk[e] : 0.0) - fold;
      }
    }
    if (symd) {
      pull_back(&v);
    }
    double total = 0.0;
    for (size_t i = 0; i < n; i++) {
      if (!r->active[i]) {
        continue;
      }
      double L[64], mean = 0.0;
      size_t G = ng < 64 ? ng : 64;
      for (size_t g = 0; g < G; g++) {
        double s = 0.0;
        for (size_t e = ch->row[i]; e < ch->row[i + 1]; e++) {
          s += v.sig[e] * (double)ch->bval[ng * e + g];
        }
        if (sEk && !symd) {
          s += sEk[i] * ch->besc[ng * i + g];
        }
        for (int d = 0; d < 3; d++) {
          size_t kk = 3 * (ng * i + g) + (size_t)d;
          if (sek) {
            s += sek[3 * i + (size_t)d] * ch->bemom[kk];
          }
          if (stk) {
            s += stk[3 * i + (size_t)d] * ch->betor[kk];
          }
        }
        L[g] = s;
        mean += s;
      }
      mean /= (double)G;
      double ss = 0.0;
      for (size_t g = 0; g < G; g++) {
        ss += (L[g] - mean) * (L[g] - mean);
      }
      total += ss / ((double)G * (double)(G - 1));
    }
    var[k] = total;
  }
cleanup:
  vws_free(&v);
  return status;
}
