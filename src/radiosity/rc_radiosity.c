/*
 * rc_radiosity.c -- assembly and solution of the radiosity system
 * (rc_radiosity.h; docs/theory.md, Eqs. 10-12).
 *
 * Assembly collects the upper triangle of M = diag(A_k / rho_d,k) - G over
 * the unknowns as (row, column, value) triplets, G_kl entering as G_kl/2
 * from row k and G_lk/2 from row l, sorts them column-major and sums
 * duplicates into compressed-column form for rc_spd.  Workspaces for the
 * right-hand sides grow to the largest nrhs seen and are reused.
 */
#include "rc_radiosity.h"

#include <stdlib.h>
#include <string.h>

struct rc_radiosity {
  const rc_mesh *mesh;
  const rc_trace_channel *ch;
  size_t nface, nunk;
  int64_t *unk;   /* nface: unknown index or -1 */
  size_t *face;   /* nunk: face of each unknown */
  uint8_t *known; /* nface: active with rho_d = 0 (J = E) */
  double *area;   /* nface: A_i */
  double *rd, *w; /* nface: rho_d, 1 - rho_s */
  rc_spd *spd;
  double *b; /* nunk x cap_rhs */
  size_t cap_rhs;
};

rc_status rc_face_optics_create(rc_face_optics *out, const rc_mesh *m, const double *diffuse,
                                const double *specular, size_t nmat, rc_error *err) {
  rc_status status = RC_OK;
  size_t nface = 2 * m->nfacet;
  memset(out, 0, sizeof *out);
  out->diffuse = malloc(nface * sizeof(double));
  out->specular = malloc(nface * sizeof(double));
  out->emissivity = malloc(nface * sizeof(double));
  RC_CHECK_ALLOC(out->diffuse && out->specular && out->emissivity ? out : NULL,
                 3 * nface * sizeof(double));
  for (size_t f = 0; f < m->nfacet; f++) {
    uint32_t mats[2] = {m->mat_front[f], m->mat_back[f]};
    for (int s = 0; s < 2; s++) {
      if (mats[s] >= nmat) {
        RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "facet %zu: material index %u beyond %zu", f, mats[s],
                nmat);
      }
      size_t i = 2 * f + (size_t)s;
      out->diffuse[i] = diffuse[mats[s]];
      out->specular[i] = specular ? specular[mats[s]] : 0.0;
      /* Eq. 1: epsilon = 1 - rho_d - rho_s */
      out->emissivity[i] = 1.0 - out->diffuse[i] - out->specular[i];
    }
  }
cleanup:
  if (status != RC_OK) {
    rc_face_optics_free(out);
  }
  return status;
}

void rc_face_optics_free(rc_face_optics *o) {
  free(o->diffuse);
  free(o->specular);
  free(o->emissivity);
  memset(o, 0, sizeof *o);
}

typedef struct triplet {
  int64_t row, col;
  double val;
} triplet;

static int triplet_cmp(const void *a, const void *b) {
  const triplet *x = a, *y = b;
  if (x->col != y->col) {
    return x->col < y->col ? -1 : 1;
  }
  return x->row < y->row ? -1 : (x->row > y->row ? 1 : 0);
}

rc_status rc_radiosity_create(rc_radiosity **out, const rc_mesh *m, const rc_trace_result *r,
                              int which, const rc_face_optics *optics, const rc_spd_options *opt,
                              rc_error *err) {
  return rc_radiosity_create_channel(out, m, r, rc_trace_channel_get(r, which), optics, opt, err);
}

rc_status rc_radiosity_create_channel(rc_radiosity **out, const rc_mesh *m,
                                      const rc_trace_result *r, const rc_trace_channel *ch,
                                      const rc_face_optics *optics, const rc_spd_options *opt,
                                      rc_error *err) {
  rc_status status = RC_OK;
  rc_radiosity *rad = NULL;
  triplet *t = NULL;
  int64_t *colptr = NULL, *rows = NULL;
  double *vals = NULL;
  *out = NULL;
  if (r->nfacet != m->nfacet) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "radiosity: trace result has %zu facets, mesh %zu", r->nfacet,
            m->nfacet);
  }
  rad = calloc(1, sizeof *rad);
  RC_CHECK_ALLOC(rad, sizeof *rad);
  rad->mesh = m;
  rad->ch = ch;
  size_t nface = r->nface;
  rad->nface = nface;
  rad->unk = malloc(nface * sizeof *rad->unk);
  rad->face = malloc(nface * sizeof *rad->face);
  rad->known = calloc(nface, 1);
  rad->area = malloc(nface * sizeof *rad->area);
  rad->rd = malloc(nface * sizeof *rad->rd);
  rad->w = malloc(nface * sizeof *rad->w);
  RC_CHECK_ALLOC(rad->unk && rad->face && rad->known && rad->area && rad->rd && rad->w ? rad : NULL,
                 nface * 49);
  for (size_t i = 0; i < nface; i++) {
    rad->area[i] = m->area[i / 2];
    rad->rd[i] = optics->diffuse[i];
    rad->w[i] = 1.0 - optics->specular[i];
    rad->unk[i] = -1;
    if (r->active[i]) {
      if (rad->rd[i] > 0.0 && rad->w[i] > 0.0) {
        rad->face[rad->nunk] = i;
        rad->unk[i] = (int64_t)rad->nunk++;
      } else {
        rad->known[i] = 1;
      }
    }
  }
  size_t n = rad->nunk;
  /* triplets: diagonal + two halves of each off-diagonal coupling */
  size_t cap = n;
  for (size_t u = 0; u < n; u++) {
    size_t i = rad->face[u];
    cap += ch->row[i + 1] - ch->row[i];
  }
  t = malloc((cap ? cap : 1) * sizeof *t);
  RC_CHECK_ALLOC(t, cap * sizeof *t);
  size_t nt = 0;
  for (size_t u = 0; u < n; u++) {
    size_t i = rad->face[u];
    /* Eq. 12: diagonal A_k / rho_d,k */
    t[nt++] = (triplet){(int64_t)u, (int64_t)u, rad->area[i] / rad->rd[i]};
    for (size_t k = ch->row[i]; k < ch->row[i + 1]; k++) {
      size_t j = ch->col[k];
      int64_t v = rad->unk[j];
      if (v < 0) {
        continue;
      }
      /* -G_ij / 2 with G_ij = A_i F_ij / w_j, placed in the upper triangle */
      double g = -0.5 * rad->area[i] * ch->val[k] / rad->w[j];
      int64_t a = (int64_t)u < v ? (int64_t)u : v, b = (int64_t)u < v ? v : (int64_t)u;
      t[nt++] = (triplet){a, b, (int64_t)u == v ? 2.0 * g : g};
    }
  }
  qsort(t, nt, sizeof *t, triplet_cmp);
  colptr = calloc(n + 1, sizeof *colptr);
  rows = malloc((nt ? nt : 1) * sizeof *rows);
  vals = malloc((nt ? nt : 1) * sizeof *vals);
  RC_CHECK_ALLOC(colptr && rows && vals ? colptr : NULL, nt * 16 + n * 8);
  size_t nz = 0;
  for (size_t k = 0; k < nt; k++) {
    if (nz > 0 && rows[nz - 1] == t[k].row && k > 0 && t[k - 1].col == t[k].col) {
      vals[nz - 1] += t[k].val;
    } else {
      rows[nz] = t[k].row;
      vals[nz] = t[k].val;
      colptr[t[k].col + 1]++;
      nz++;
    }
  }
  for (size_t c = 0; c < n; c++) {
    colptr[c + 1] += colptr[c];
  }
  free(t);
  t = NULL;
  rc_spd_matrix a = {n, colptr, rows, vals};
  if (n > 0) {
    RC_TRY(rc_spd_create(&rad->spd, &a, opt, err));
  }
  *out = rad;
  rad = NULL;
cleanup:
  free(t);
  free(colptr);
  free(rows);
  free(vals);
  rc_radiosity_destroy(&rad);
  return status;
}

rc_status rc_radiosity_solve(rc_radiosity *rad, double *J, const double *E, size_t nrhs,
                             rc_error *err) {
  rc_status status = RC_OK;
  size_t n = rad->nunk, nface = rad->nface;
  const rc_trace_channel *ch = rad->ch;
  if (nrhs > rad->cap_rhs) {
    double *b = realloc(rad->b, (n ? n : 1) * nrhs * sizeof *b);
    RC_CHECK_ALLOC(b, n * nrhs * sizeof *b);
    rad->b = b;
    rad->cap_rhs = nrhs;
  }
  for (size_t c = 0; c < nrhs; c++) {
    const double *e = E + c * nface;
    double *b = rad->b + c * n;
    /* Eq. 12, right-hand side: A_k E_k / rho_d,k + sum_{i known} A_i F_ik E_i / w_k */
    for (size_t u = 0; u < n; u++) {
      size_t k = rad->face[u];
      b[u] = rad->area[k] * e[k] / rad->rd[k];
    }
    for (size_t i = 0; i < nface; i++) {
      if (!rad->known[i] || e[i] == 0.0) {
        continue;
      }
      for (size_t k = ch->row[i]; k < ch->row[i + 1]; k++) {
        int64_t v = rad->unk[ch->col[k]];
        if (v >= 0) {
          b[v] += rad->area[i] * ch->val[k] * e[i] / rad->w[ch->col[k]];
        }
      }
    }
  }
  if (n > 0) {
    RC_TRY(rc_spd_solve(rad->spd, rad->b, rad->b, nrhs, err));
  }
  for (size_t c = 0; c < nrhs; c++) {
    const double *e = E + c * nface;
    double *j = J + c * nface;
    for (size_t i = 0; i < nface; i++) {
      j[i] = rad->known[i] ? e[i] : 0.0;
    }
    for (size_t u = 0; u < n; u++) {
      j[rad->face[u]] = rad->b[c * n + u];
    }
  }
cleanup:
  return status;
}

size_t rc_radiosity_unknowns(const rc_radiosity *rad) {
  return rad->nunk;
}

void rc_radiosity_get_info(const rc_radiosity *rad, rc_spd_info *info) {
  if (rad->spd) {
    rc_spd_get_info(rad->spd, info);
  } else {
    memset(info, 0, sizeof *info);
    info->method = "none";
  }
}

void rc_radiosity_get_matrix(const rc_radiosity *rad, rc_spd_matrix *a, const size_t **face) {
  memset(a, 0, sizeof *a);
  if (rad->spd) {
    rc_spd_get_matrix(rad->spd, a);
  }
  *face = rad->face;
}

void rc_radiosity_destroy(rc_radiosity **rad) {
  if (rad == NULL || *rad == NULL) {
    return;
  }
  rc_radiosity *r = *rad;
  rc_spd_destroy(&r->spd);
  free(r->unk);
  free(r->face);
  free(r->known);
  free(r->area);
  free(r->rd);
  free(r->w);
  free(r->b);
  free(r);
  *rad = NULL;
}
