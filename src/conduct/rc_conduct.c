/*
 * rc_conduct.c -- the conduction network (see rc_conduct.h for the
 * equations (T0)-(T5) and the data layout).
 *
 * Building goes through one list of facet pairs (f, g, G), f != g: the
 * in-plane pairs part by part (weld corners, sort edge records, apply (T2)
 * or (T1) per shared edge, (T3) at junctions), the merge of cocircular
 * pairs (T2b) over all of them, then the user couplings (T4).
 * The list becomes the symmetric CSR matrix by counting, scattering both
 * (f, g) and (g, f), sorting each row by (column, pair index) and summing
 * duplicates; the pair index makes both triangles sum in the same order, so
 * G_fg == G_gf exactly.  Workspaces are sized for the largest part and
 * allocated once.
 */
#include "rc_conduct.h"
#include "../core/rc_uf.h"
#include "../core/rc_alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rc_conduct_options_default(rc_conduct_options *opt) {
  opt->method = RC_CONDUCT_ORTHOGONAL;
  opt->weld_tolerance = 1e-6;
  opt->cocircular_tolerance = 0.05;
  opt->cluster_max = 4;
  opt->coupling_band = 1.0;
  opt->brute_force_pairs = 1e7;
}

/* ---------------------------------------------------------------- labels */

/* "'name'" or "3" for part p. */
static void part_label(char *buf, size_t n, const char *const *names, size_t p) {
  if (names != NULL && names[p] != NULL) {
    snprintf(buf, n, "'%s'", names[p]);
  } else {
    snprintf(buf, n, "%zu", p);
  }
}

/* "facet N of part P (mesh facet F)" for facet f. */
static void facet_label(char *buf, size_t n, const rc_mesh *m, const char *const *names, size_t f) {
  size_t p = m->part[f];
  char pl[300];
  if (m->part_first != NULL && p < m->npart) {
    part_label(pl, sizeof pl, names, p);
    snprintf(buf, n, "facet %zu of part %s (mesh facet %zu)", f - m->part_first[p], pl, f);
  } else {
    snprintf(buf, n, "mesh facet %zu (part %zu)", f, p);
  }
}

/* ------------------------------------------------------------ pair list */

typedef struct gpair {
  size_t f, g;
  double G;
} gpair;

typedef struct pairbuf {
  gpair *p;
  size_t n, cap;
} pairbuf;

static int pairbuf_push(pairbuf *b, size_t f, size_t g, double G) {
  if (b->n == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 1024;
    gpair *q = rc_realloc(b->p, cap * sizeof *q);
    if (q == NULL) {
      return 0;
    }
    b->p = q;
    b->cap = cap;
  }
  b->p[b->n].f = f;
  b->p[b->n].g = g;
  b->p[b->n].G = G;
  b->n++;
  return 1;
}

/* ------------------------------------------------------------- geometry */

static rc_vec3 corner(const rc_mesh *m, size_t f, int k) {
  return rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k]);
}

/* The geometry of facet f seen from its edge k (corners k, k+1): length L,
 * d = |c_f - midpoint| (T1a), s = signed circumcentre distance (T2a). */
typedef struct side {
  double L, d, s;
} side;

static side edge_side(const rc_mesh *m, size_t f, int k) {
  rc_vec3 P = corner(m, f, k), Q = corner(m, f, (k + 1) % 3), O = corner(m, f, (k + 2) % 3);
  rc_vec3 mid = rc_v3_scale(rc_v3_add(P, Q), 0.5);
  side sd;
  sd.L = rc_v3_norm(rc_v3_sub(Q, P));
  sd.d = rc_v3_norm(rc_v3_sub(rc_v3_load(m->centroid + 3 * f), mid));
  sd.s = sd.L * rc_v3_dot(rc_v3_sub(P, O), rc_v3_sub(Q, O)) / (4.0 * m->area[f]);
  return sd;
}

static double longest_edge(const rc_mesh *m, size_t f) {
  double l = 0.0;
  for (int k = 0; k < 3; k++) {
    double e = rc_v3_norm(rc_v3_sub(corner(m, f, (k + 1) % 3), corner(m, f, k)));
    l = e > l ? e : l;
  }
  return l;
}

/* -------------------------------------------------------------- welding */

/* Hash-grid cell size in weld tolerances (see part_network). */
#define WELD_CELLS 64.0

typedef struct ckey {
  int64_t k[3];
  size_t idx; /* corner index within the part's corner list */
} ckey;

static int cmp_k3(const int64_t *a, const int64_t *b) {
  for (int d = 0; d < 3; d++) {
    if (a[d] != b[d]) {
      return a[d] < b[d] ? -1 : 1;
    }
  }
  return 0;
}

static int cmp_ckey(const void *pa, const void *pb) {
  const ckey *a = pa, *b = pb;
  int c = cmp_k3(a->k, b->k);
  if (c != 0) {
    return c;
  }
  return a->idx < b->idx ? -1 : (a->idx > b->idx ? 1 : 0);
}

/* First position in keys[0..n) whose key is >= k. */
static size_t lower_bound_key(const ckey *keys, size_t n, const int64_t *k) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (cmp_k3(keys[mid].k, k) < 0) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

/* Edge record: welded endpoint ids a < b, the facet and its local edge. */
typedef struct erec {
  size_t a, b, facet;
  int k;
} erec;

static int cmp_erec(const void *pa, const void *pb) {
  const erec *x = pa, *y = pb;
  if (x->a != y->a) {
    return x->a < y->a ? -1 : 1;
  }
  if (x->b != y->b) {
    return x->b < y->b ? -1 : 1;
  }
  if (x->facet != y->facet) {
    return x->facet < y->facet ? -1 : 1;
  }
  return x->k - y->k;
}

/* (welded class, vertex index) of a corner, for counting welds. */
typedef struct vpair {
  size_t root;
  uint32_t v;
} vpair;

static int cmp_vpair(const void *pa, const void *pb) {
  const vpair *a = pa, *b = pb;
  if (a->root != b->root) {
    return a->root < b->root ? -1 : 1;
  }
  return a->v < b->v ? -1 : (a->v > b->v ? 1 : 0);
}

typedef struct workspace {
  vpair *vp;
  size_t *facets; /* conducting facets of the part */
  rc_vec3 *pos;   /* their corners */
  ckey *keys;
  size_t *parent;
  erec *edges;
  side *sides;   /* per facet of one edge group */
  double *kappa; /* per facet of one edge group */
  size_t *gfac;  /* facets of one edge group */
  size_t group_cap;
} workspace;

static void workspace_free(workspace *w) {
  rc_free(w->vp);
  rc_free(w->facets);
  rc_free(w->pos);
  rc_free(w->keys);
  rc_free(w->parent);
  rc_free(w->edges);
  rc_free(w->sides);
  rc_free(w->kappa);
  rc_free(w->gfac);
}

/* (T2)/(T1) branch distance for a junction branch. */
static double branch_distance(const side *sd, const rc_conduct_options *opt, rc_conduct_stats *st) {
  if (opt->method == RC_CONDUCT_CENTROID) {
    return sd->d;
  }
  if (sd->s <= opt->cocircular_tolerance * sd->d) {
    st->fallback++;
    return sd->d;
  }
  return sd->s;
}

/* Conductances of one edge group of m >= 2 distinct facets, pushed to out
 * (cocircular pairs to cocirc, for merging). */
static int edge_group(const workspace *w, size_t m, const rc_conduct_options *opt,
                      rc_conduct_stats *st, pairbuf *out, pairbuf *cocirc) {
  if (m == 2) {
    const side *a = &w->sides[0], *b = &w->sides[1];
    double ka = w->kappa[0], kb = w->kappa[1];
    double L = 0.5 * (a->L + b->L);
    double Rc = a->d / ka + b->d / kb, R = Rc;
    pairbuf *dest = out;
    if (opt->method == RC_CONDUCT_ORTHOGONAL) {
      double Rs = a->s / ka + b->s / kb, tau = opt->cocircular_tolerance;
      if (Rs > tau * Rc) {
        R = Rs;
      } else if (Rs >= -tau * Rc) {
        st->cocircular++;
        dest = cocirc;
      } else {
        st->fallback++;
      }
    }
    if (!(R > 0.0) || L <= 0.0) {
      return 1; /* degenerate edge (zero length after welding): no link */
    }
    st->edges++;
    return pairbuf_push(dest, w->gfac[0], w->gfac[1], L / R);
  }
  /* star-mesh transform (T3) */
  double gsum = 0.0;
  double gb[64];
  double *g = m <= 64 ? gb : rc_malloc(m * sizeof *g);
  if (g == NULL) {
    return 0;
  }
  for (size_t i = 0; i < m; i++) {
    double r = branch_distance(&w->sides[i], opt, st) / w->kappa[i];
    g[i] = r > 0.0 ? w->sides[i].L / r : 0.0;
    gsum += g[i];
  }
  int ok = 1;
  if (gsum > 0.0) {
    st->junctions++;
    for (size_t i = 0; i < m && ok; i++) {
      for (size_t j = i + 1; j < m && ok; j++) {
        double G = g[i] * g[j] / gsum;
        if (G > 0.0) {
          ok = pairbuf_push(out, w->gfac[i], w->gfac[j], G);
        }
      }
    }
  }
  if (g != gb) {
    rc_free(g);
  }
  return ok;
}

/* In-plane conductances of part p. */
static rc_status part_network(const rc_mesh *m, size_t p, const double *kappa,
                              const rc_conduct_options *opt, workspace *w, rc_conduct_stats *st,
                              pairbuf *out, pairbuf *cocirc, rc_error *err) {
  rc_status status = RC_OK;
  size_t f0 = m->part_first[p], f1 = m->part_first[p + 1], nf = 0;
  for (size_t f = f0; f < f1; f++) {
    if (kappa[f] > 0.0 && m->area[f] > 0.0) {
      w->facets[nf++] = f;
    }
  }
  if (nf < 2) {
    goto cleanup;
  }
  size_t nc = 3 * nf;
  rc_vec3 lo = rc_v3(HUGE_VAL, HUGE_VAL, HUGE_VAL), hi = rc_v3(-HUGE_VAL, -HUGE_VAL, -HUGE_VAL);
  for (size_t i = 0; i < nf; i++) {
    for (int k = 0; k < 3; k++) {
      rc_vec3 q = corner(m, w->facets[i], k);
      w->pos[3 * i + (size_t)k] = q;
      lo = rc_v3(fmin(lo.x, q.x), fmin(lo.y, q.y), fmin(lo.z, q.z));
      hi = rc_v3(fmax(hi.x, q.x), fmax(hi.y, q.y), fmax(hi.z, q.z));
    }
  }
  double diag = rc_v3_norm(rc_v3_sub(hi, lo));
  double tol = opt->weld_tolerance * diag;
  /* Hash grid of cell size WELD_CELLS tol: a corner farther than tol from
   * its cell's faces can only meet corners of its own cell (a run of the
   * sorted keys); the neighbour cells are searched only across the faces it
   * is near.  With tol = 0 only exact duplicates (same cell) weld. */
  double cell = tol > 0.0 ? WELD_CELLS * tol : (diag > 0.0 ? diag * 1e-3 : 1.0);
  for (size_t c = 0; c < nc; c++) {
    rc_vec3 q = rc_v3_sub(w->pos[c], lo);
    w->keys[c].k[0] = (int64_t)floor(q.x / cell);
    w->keys[c].k[1] = (int64_t)floor(q.y / cell);
    w->keys[c].k[2] = (int64_t)floor(q.z / cell);
    w->keys[c].idx = c;
    w->parent[c] = c;
  }
  qsort(w->keys, nc, sizeof *w->keys, cmp_ckey);
  double tol2 = tol * tol;
  for (size_t s = 0; s < nc; s++) {
    size_t c = w->keys[s].idx;
    rc_vec3 q = rc_v3_sub(w->pos[c], lo);
    double u[3] = {q.x, q.y, q.z};
    int near_lo[3], near_hi[3];
    for (int d = 0; d < 3; d++) {
      double r = u[d] - (double)w->keys[s].k[d] * cell; /* position within the cell */
      near_lo[d] = r < tol;
      near_hi[d] = r > cell - tol;
    }
    for (int o = 0; o < 27; o++) {
      int off[3] = {o % 3 - 1, (o / 3) % 3 - 1, o / 9 - 1};
      int needed = 1;
      for (int d = 0; d < 3; d++) {
        needed &= off[d] == 0 || (off[d] < 0 ? near_lo[d] : near_hi[d]);
      }
      if (!needed) {
        continue;
      }
      int same = off[0] == 0 && off[1] == 0 && off[2] == 0;
      int64_t k[3] = {w->keys[s].k[0] + off[0], w->keys[s].k[1] + off[1], w->keys[s].k[2] + off[2]};
      /* own cell: the rest of the run; other cells: binary search */
      size_t t = same ? s + 1 : lower_bound_key(w->keys, nc, k);
      for (; t < nc && cmp_k3(w->keys[t].k, k) == 0; t++) {
        size_t e = w->keys[t].idx;
        rc_vec3 dd = rc_v3_sub(w->pos[e], w->pos[c]);
        if (rc_v3_dot(dd, dd) <= tol2) {
          size_t rc = rc_uf_find(w->parent, c), re = rc_uf_find(w->parent, e);
          if (rc != re) {
            w->parent[re > rc ? re : rc] = re > rc ? rc : re;
          }
        }
      }
    }
  }
  /* welded vertices: distinct vertex indices per class, minus one */
  for (size_t c = 0; c < nc; c++) {
    w->vp[c].root = rc_uf_find(w->parent, c);
    w->vp[c].v = m->tri[3 * w->facets[c / 3] + c % 3];
  }
  qsort(w->vp, nc, sizeof *w->vp, cmp_vpair);
  for (size_t c = 1; c < nc; c++) {
    if (w->vp[c].root == w->vp[c - 1].root && w->vp[c].v != w->vp[c - 1].v) {
      st->welded++;
    }
  }
  size_t ne = 0;
  for (size_t i = 0; i < nf; i++) {
    for (int k = 0; k < 3; k++) {
      size_t a = rc_uf_find(w->parent, 3 * i + (size_t)k);
      size_t b = rc_uf_find(w->parent, 3 * i + (size_t)((k + 1) % 3));
      if (a == b) {
        continue; /* edge collapsed by the weld */
      }
      w->edges[ne].a = a < b ? a : b;
      w->edges[ne].b = a < b ? b : a;
      w->edges[ne].facet = w->facets[i];
      w->edges[ne].k = k;
      ne++;
    }
  }
  qsort(w->edges, ne, sizeof *w->edges, cmp_erec);
  for (size_t s = 0; s < ne;) {
    size_t t = s + 1;
    while (t < ne && w->edges[t].a == w->edges[s].a && w->edges[t].b == w->edges[s].b) {
      t++;
    }
    if (t - s > w->group_cap) {
      size_t cap = 2 * (t - s);
      side *ns = rc_realloc(w->sides, cap * sizeof *ns);
      if (ns != NULL) {
        w->sides = ns;
      }
      double *nk = rc_realloc(w->kappa, cap * sizeof *nk);
      if (nk != NULL) {
        w->kappa = nk;
      }
      size_t *ng = rc_realloc(w->gfac, cap * sizeof *ng);
      if (ng != NULL) {
        w->gfac = ng;
      }
      RC_CHECK_ALLOC(ns != NULL && nk != NULL && ng != NULL ? ns : NULL, cap * sizeof *ns);
      w->group_cap = cap;
    }
    size_t mcount = 0;
    for (size_t r = s; r < t; r++) {
      size_t f = w->edges[r].facet;
      if (mcount > 0 && w->gfac[mcount - 1] == f) {
        continue; /* the same facet twice on one edge (degenerate): once */
      }
      w->gfac[mcount] = f;
      w->kappa[mcount] = kappa[f];
      w->sides[mcount] = edge_side(m, f, w->edges[r].k);
      mcount++;
    }
    if (mcount == 1) {
      st->boundary_edges++;
    } else if (!edge_group(w, mcount, opt, st, out, cocirc)) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu conductance pairs", out->n);
    }
    s = t;
  }
cleanup:
  return status;
}

/* ------------------------------------------------------ cocircular merge */

/*
 * Pairs with coincident circumcentres (R_s ~ 0: the two triangles of a
 * rectangle) are one node for the two-point flux.  They are joined into
 * clusters (union-find over the pairs, at most cluster_max facets each;
 * a pair that would exceed it stays a plain (T1) link) linked inside by
 * their (T1) conductances, and every in-plane link between two clusters
 * C, D is spread over the member pairs (T2b):
 *   G_f'g' = G_fg w_f' w_g',  w_f' = A_f' / sum_{h in C} A_h,
 * so each member carries its area share of the cluster's flows.
 */
static rc_status merge_cocircular(const rc_mesh *m, pairbuf *links, const pairbuf *cocirc,
                                  const rc_conduct_options *opt, rc_conduct_stats *st,
                                  rc_error *err) {
  rc_status status = RC_OK;
  size_t n = m->nfacet;
  size_t *parent = NULL, *size = NULL, *first = NULL, *member = NULL, *fill = NULL;
  double *cw = NULL;
  pairbuf out = {NULL, 0, 0};
  if (cocirc->n == 0) {
    goto cleanup;
  }
  parent = rc_malloc(n * sizeof *parent);
  size = rc_malloc(n * sizeof *size);
  first = rc_calloc(n + 1, sizeof *first);
  member = rc_malloc(n * sizeof *member);
  fill = rc_calloc(n, sizeof *fill);
  cw = rc_malloc(n * sizeof *cw);
  RC_CHECK_ALLOC(parent && size && first && member && fill && cw ? parent : NULL,
                 n * (5 * sizeof(size_t) + sizeof(double)));
  for (size_t f = 0; f < n; f++) {
    parent[f] = f;
    size[f] = 1;
  }
  for (size_t i = 0; i < cocirc->n; i++) {
    size_t f = cocirc->p[i].f, g = cocirc->p[i].g;
    size_t rf = rc_uf_find(parent, f), rg = rc_uf_find(parent, g);
    if (rf != rg && size[rf] + size[rg] > opt->cluster_max) {
      st->unmerged++;
    } else if (rf != rg) {
      size_t lo = rf < rg ? rf : rg, hi = rf < rg ? rg : rf;
      parent[hi] = lo;
      size[lo] += size[hi];
    }
    /* the pair's own link, (T1), inside a cluster or plain */
    if (!pairbuf_push(links, f, g, cocirc->p[i].G)) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu conductance pairs", links->n);
    }
  }
  /* members of each cluster, in facet order, and their area weights */
  double *asum = cw; /* first the cluster areas, indexed by root */
  for (size_t f = 0; f < n; f++) {
    asum[f] = 0.0;
  }
  for (size_t f = 0; f < n; f++) {
    size_t r = rc_uf_find(parent, f);
    first[r + 1]++;
    asum[r] += m->area[f];
  }
  for (size_t r = 0; r < n; r++) {
    first[r + 1] += first[r];
  }
  for (size_t f = 0; f < n; f++) {
    size_t r = rc_uf_find(parent, f);
    member[first[r] + fill[r]++] = f;
  }
  for (size_t f = n; f-- > 0;) { /* roots last: their area sum is still needed */
    size_t r = rc_uf_find(parent, f);
    if (r != f) {
      cw[f] = m->area[f] / asum[r];
    }
  }
  for (size_t f = 0; f < n; f++) {
    if (rc_uf_find(parent, f) == f) {
      cw[f] = asum[f] > 0.0 ? m->area[f] / asum[f] : 1.0;
    }
  }
  for (size_t i = 0; i < links->n; i++) {
    gpair l = links->p[i];
    size_t rf = rc_uf_find(parent, l.f), rg = rc_uf_find(parent, l.g);
    size_t nf = first[rf + 1] - first[rf], ng = first[rg + 1] - first[rg];
    if (rf == rg || (nf == 1 && ng == 1)) {
      if (!pairbuf_push(&out, l.f, l.g, l.G)) {
        RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu conductance pairs", out.n);
      }
      continue;
    }
    for (size_t a = first[rf]; a < first[rf + 1]; a++) {
      for (size_t b = first[rg]; b < first[rg + 1]; b++) {
        size_t fa = member[a], gb = member[b];
        if (!pairbuf_push(&out, fa, gb, l.G * cw[fa] * cw[gb])) {
          RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu conductance pairs", out.n);
        }
      }
    }
  }
  rc_free(links->p);
  *links = out;
  out.p = NULL;
cleanup:
  rc_free(parent);
  rc_free(size);
  rc_free(first);
  rc_free(member);
  rc_free(fill);
  rc_free(cw);
  rc_free(out.p);
  return status;
}

/* ------------------------------------------------------------- k-d tree */

typedef struct kdtree {
  size_t *idx;     /* facet ids, permuted into an implicit balanced tree */
  uint8_t *axis;   /* split axis of the node stored at each position */
  double *box;     /* bounding box (lo xyz, hi xyz) of each node's subtree */
  const double *c; /* centroids, 3 per facet */
} kdtree;

static double kd_coord(const kdtree *t, size_t pos, int ax) {
  return t->c[3 * t->idx[pos] + (size_t)ax];
}

static void kd_swap(kdtree *t, size_t i, size_t j) {
  size_t tmp = t->idx[i];
  t->idx[i] = t->idx[j];
  t->idx[j] = tmp;
}

/* Reorder idx[lo..hi) so that position k (lo <= k < hi) holds the element
 * of rank k - lo along axis ax, smaller ones before it, larger after
 * (quickselect with a three-way partition about the middle element, so
 * that runs of equal coordinates cost no more than distinct ones). */
static void kd_select(kdtree *t, size_t lo, size_t hi, size_t k, int ax) {
  while (hi - lo > 1) {
    double pivot = kd_coord(t, lo + (hi - lo) / 2, ax);
    size_t lt = lo, i = lo, gt = hi; /* [lo,lt) < pivot, [lt,i) == pivot, [gt,hi) > pivot */
    while (i < gt) {
      double c = kd_coord(t, i, ax);
      if (c < pivot) {
        kd_swap(t, lt++, i++);
      } else if (c > pivot) {
        kd_swap(t, i, --gt);
      } else {
        i++;
      }
    }
    if (k < lt) {
      hi = lt;
    } else if (k >= gt) {
      lo = gt;
    } else {
      return;
    }
  }
}

static void kd_build(kdtree *t, size_t lo, size_t hi) {
  if (hi - lo < 1) {
    return;
  }
  double l[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, h[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t i = lo; i < hi; i++) {
    for (int d = 0; d < 3; d++) {
      double v = kd_coord(t, i, d);
      l[d] = v < l[d] ? v : l[d];
      h[d] = v > h[d] ? v : h[d];
    }
  }
  int ax = 0;
  for (int d = 1; d < 3; d++) {
    if (h[d] - l[d] > h[ax] - l[ax]) {
      ax = d;
    }
  }
  size_t mid = lo + (hi - lo) / 2;
  kd_select(t, lo, hi, mid, ax);
  t->axis[mid] = (uint8_t)ax;
  for (int d = 0; d < 3; d++) {
    t->box[6 * mid + (size_t)d] = l[d];
    t->box[6 * mid + 3 + (size_t)d] = h[d];
  }
  kd_build(t, lo, mid);
  kd_build(t, mid + 1, hi);
}

static double dist2(const double *a, const double *b) {
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

/* Squared distance from q to the box (lo xyz, hi xyz). */
static double box_dist2(const double *q, const double *box) {
  double s = 0.0;
  for (int d = 0; d < 3; d++) {
    double e = q[d] < box[d] ? box[d] - q[d] : (q[d] > box[3 + d] ? q[d] - box[3 + d] : 0.0);
    s += e * e;
  }
  return s;
}

/* Nearest point of the tree to q; ties go to the lowest facet id, so the
 * answer does not depend on the tree's shape (brute force agrees).
 * Subtrees are pruned by their bounding boxes (not only the split plane),
 * which keeps queries from far away -- a plate facing another -- at
 * O(log n) instead of visiting every node within the query radius. */
static void kd_nearest(const kdtree *t, size_t lo, size_t hi, const double *q, double *best2,
                       size_t *best) {
  if (hi <= lo) {
    return;
  }
  size_t mid = lo + (hi - lo) / 2, id = t->idx[mid];
  if (box_dist2(q, t->box + 6 * mid) > *best2) {
    return;
  }
  double d2 = dist2(q, t->c + 3 * id);
  if (d2 < *best2 || (d2 == *best2 && id < *best)) {
    *best2 = d2;
    *best = id;
  }
  int ax = t->axis[mid];
  if (q[ax] < kd_coord(t, mid, ax)) {
    kd_nearest(t, lo, mid, q, best2, best);
    kd_nearest(t, mid + 1, hi, q, best2, best);
  } else {
    kd_nearest(t, mid + 1, hi, q, best2, best);
    kd_nearest(t, lo, mid, q, best2, best);
  }
}

/* -------------------------------------------------------------- couplings */

/* Facets of part p with positive area. */
static size_t part_facets(const rc_mesh *m, size_t p, size_t *ids) {
  size_t k = 0;
  for (size_t f = m->part_first[p]; f < m->part_first[p + 1]; f++) {
    if (m->area[f] > 0.0) {
      ids[k++] = f;
    }
  }
  return k;
}

/* For every facet of `from` (nf ids), the nearest facet of `to` (nt ids)
 * and its squared centroid distance: all pairs when nf nt <= brute, else a
 * k-d tree over `to` (tree arrays of nt entries given). */
static void nearest_all(const rc_mesh *m, const size_t *from, size_t nf, const size_t *to,
                        size_t nt, double brute, kdtree *tree, size_t *nn, double *d2) {
  if ((double)nf * (double)nt <= brute) {
    for (size_t i = 0; i < nf; i++) {
      double best2 = HUGE_VAL;
      size_t best = SIZE_MAX;
      for (size_t j = 0; j < nt; j++) {
        double e = dist2(m->centroid + 3 * from[i], m->centroid + 3 * to[j]);
        if (e < best2 || (e == best2 && to[j] < best)) {
          best2 = e;
          best = to[j];
        }
      }
      nn[i] = best;
      d2[i] = best2;
    }
    return;
  }
  memcpy(tree->idx, to, nt * sizeof *to);
  kd_build(tree, 0, nt);
  for (size_t i = 0; i < nf; i++) {
    d2[i] = HUGE_VAL;
    nn[i] = SIZE_MAX;
    kd_nearest(tree, 0, nt, m->centroid + 3 * from[i], &d2[i], &nn[i]);
  }
}

static int cmp_gpair(const void *pa, const void *pb) {
  const gpair *a = pa, *b = pb;
  if (a->f != b->f) {
    return a->f < b->f ? -1 : 1;
  }
  return a->g < b->g ? -1 : (a->g > b->g ? 1 : 0);
}

/* Rule (T4): every facet of A whose nearest facet of B lies within
 * d_min + beta l_a is paired with that facet, and likewise from B; the
 * union of these pairs (at most nA + nB) shares G_AB by area product. */
static rc_status coupling_pairs(const rc_mesh *m, const rc_conduct_coupling *cp, size_t ci,
                                const char *const *names, const rc_conduct_options *opt,
                                const double *longest, pairbuf *out, rc_conduct_stats *st,
                                rc_error *err) {
  rc_status status = RC_OK;
  kdtree t = {NULL, NULL, NULL, m->centroid};
  size_t *ia = NULL, *ib = NULL, *nna = NULL, *nnb = NULL;
  double *da = NULL, *db = NULL;
  gpair *pp = NULL;
  char la[300], lb[300];
  size_t pa = cp->part_a, pb = cp->part_b;
  if (pa >= m->npart || pb >= m->npart) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "coupling %zu names part %zu, but the mesh has %zu parts (0 .. %zu)", ci,
            pa >= m->npart ? pa : pb, m->npart, m->npart ? m->npart - 1 : 0);
  }
  part_label(la, sizeof la, names, pa);
  part_label(lb, sizeof lb, names, pb);
  if (!isfinite(cp->conductance) || cp->conductance < 0.0) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "coupling %zu between parts %s and %s: conductance %g W/K is not a finite value >= 0",
            ci, la, lb, cp->conductance);
  }
  if (pa == pb) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "coupling %zu joins part %s to itself", ci, la);
  }
  size_t ma = m->part_first[pa + 1] - m->part_first[pa];
  size_t mb = m->part_first[pb + 1] - m->part_first[pb];
  size_t mx = ma > mb ? ma : mb;
  ia = rc_malloc((ma ? ma : 1) * sizeof *ia);
  ib = rc_malloc((mb ? mb : 1) * sizeof *ib);
  nna = rc_malloc((ma ? ma : 1) * sizeof *nna);
  nnb = rc_malloc((mb ? mb : 1) * sizeof *nnb);
  da = rc_malloc((ma ? ma : 1) * sizeof *da);
  db = rc_malloc((mb ? mb : 1) * sizeof *db);
  pp = rc_malloc((ma + mb ? ma + mb : 1) * sizeof *pp);
  t.idx = rc_malloc((mx ? mx : 1) * sizeof *t.idx);
  t.axis = rc_malloc(mx ? mx : 1);
  t.box = rc_malloc((mx ? mx : 1) * 6 * sizeof *t.box);
  int ok = ia && ib && nna && nnb && da && db && pp && t.idx && t.axis && t.box;
  RC_CHECK_ALLOC(ok ? ia : NULL, (ma + mb) * (3 * sizeof(size_t) + sizeof(double)));
  size_t na = part_facets(m, pa, ia), nb = part_facets(m, pb, ib);
  if (na == 0 || nb == 0) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "coupling %zu between parts %s and %s: part %s has no facet of positive area", ci, la,
            lb, na == 0 ? la : lb);
  }
  if (cp->conductance == 0.0) {
    goto cleanup;
  }
  nearest_all(m, ia, na, ib, nb, opt->brute_force_pairs, &t, nna, da);
  nearest_all(m, ib, nb, ia, na, opt->brute_force_pairs, &t, nnb, db);
  double dmin2 = HUGE_VAL;
  for (size_t i = 0; i < na; i++) {
    dmin2 = da[i] < dmin2 ? da[i] : dmin2;
  }
  double dmin = sqrt(dmin2), beta = opt->coupling_band;
  size_t np = 0;
  for (size_t i = 0; i < na; i++) {
    if (sqrt(da[i]) <= dmin + beta * longest[ia[i]]) {
      pp[np].f = ia[i];
      pp[np].g = nna[i];
      np++;
    }
  }
  for (size_t j = 0; j < nb; j++) {
    if (sqrt(db[j]) <= dmin + beta * longest[ib[j]]) {
      pp[np].f = nnb[j];
      pp[np].g = ib[j];
      np++;
    }
  }
  qsort(pp, np, sizeof *pp, cmp_gpair);
  size_t nu = 0;
  double wsum = 0.0;
  for (size_t i = 0; i < np; i++) {
    if (nu > 0 && pp[nu - 1].f == pp[i].f && pp[nu - 1].g == pp[i].g) {
      continue;
    }
    pp[nu] = pp[i];
    pp[nu].G = m->area[pp[i].f] * m->area[pp[i].g];
    wsum += pp[nu].G;
    nu++;
  }
  for (size_t i = 0; i < nu; i++) {
    if (!pairbuf_push(out, pp[i].f, pp[i].g, cp->conductance * (pp[i].G / wsum))) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu conductance pairs", out->n);
    }
  }
  st->coupling_pairs += nu;
cleanup:
  rc_free(t.idx);
  rc_free(t.axis);
  rc_free(t.box);
  rc_free(ia);
  rc_free(ib);
  rc_free(nna);
  rc_free(nnb);
  rc_free(da);
  rc_free(db);
  rc_free(pp);
  return status;
}

/* ------------------------------------------------------------- assembly */

typedef struct centry {
  int64_t col;
  size_t pair;
  double val;
} centry;

static int cmp_centry(const void *pa, const void *pb) {
  const centry *a = pa, *b = pb;
  if (a->col != b->col) {
    return a->col < b->col ? -1 : 1;
  }
  return a->pair < b->pair ? -1 : (a->pair > b->pair ? 1 : 0);
}

static rc_status assemble(rc_conduct_matrix *g, const pairbuf *pb, rc_error *err) {
  rc_status status = RC_OK;
  size_t n = g->n;
  centry *e = NULL;
  size_t *fill = NULL;
  g->rowptr = rc_calloc(n + 1, sizeof *g->rowptr);
  RC_CHECK_ALLOC(g->rowptr, (n + 1) * sizeof *g->rowptr);
  for (size_t i = 0; i < pb->n; i++) {
    g->rowptr[pb->p[i].f + 1]++;
    g->rowptr[pb->p[i].g + 1]++;
  }
  for (size_t r = 0; r < n; r++) {
    g->rowptr[r + 1] += g->rowptr[r];
  }
  size_t ne = (size_t)g->rowptr[n];
  e = rc_malloc((ne ? ne : 1) * sizeof *e);
  fill = rc_calloc(n ? n : 1, sizeof *fill);
  RC_CHECK_ALLOC(e != NULL && fill != NULL ? e : NULL, ne * sizeof *e + n * sizeof *fill);
  for (size_t i = 0; i < pb->n; i++) {
    size_t f = pb->p[i].f, h = pb->p[i].g;
    centry *x = &e[(size_t)g->rowptr[f] + fill[f]++];
    x->col = (int64_t)h;
    x->pair = i;
    x->val = pb->p[i].G;
    x = &e[(size_t)g->rowptr[h] + fill[h]++];
    x->col = (int64_t)f;
    x->pair = i;
    x->val = pb->p[i].G;
  }
  /* sort each row, sum duplicates, compact in place */
  size_t w = 0;
  int64_t start = 0;
  for (size_t r = 0; r < n; r++) {
    size_t a = (size_t)start, b = (size_t)g->rowptr[r + 1];
    start = g->rowptr[r + 1];
    qsort(e + a, b - a, sizeof *e, cmp_centry);
    g->rowptr[r] = (int64_t)w;
    for (size_t i = a; i < b; i++) {
      if (w > (size_t)g->rowptr[r] && e[w - 1].col == e[i].col) {
        e[w - 1].val += e[i].val;
      } else {
        e[w++] = e[i];
      }
    }
  }
  g->rowptr[n] = (int64_t)w;
  g->col = rc_malloc((w ? w : 1) * sizeof *g->col);
  g->val = rc_malloc((w ? w : 1) * sizeof *g->val);
  RC_CHECK_ALLOC(g->col != NULL && g->val != NULL ? g->col : NULL,
                 w * (sizeof *g->col + sizeof *g->val));
  for (size_t i = 0; i < w; i++) {
    g->col[i] = e[i].col;
    g->val[i] = e[i].val;
  }
cleanup:
  rc_free(e);
  rc_free(fill);
  return status;
}

/* ------------------------------------------------------------ public API */

static rc_status check_facet_value(const rc_mesh *m, const char *const *names, size_t f, double v,
                                   const char *what, const char *unit, rc_error *err) {
  if (isfinite(v) && v >= 0.0) {
    return RC_OK;
  }
  char fl[400];
  facet_label(fl, sizeof fl, m, names, f);
  return rc_error_set(err, RC_ERR_INPUT, NULL, 0, "%s: %s %g %s is not a finite value >= 0", fl,
                      what, v, unit);
}

rc_status rc_conduct_build(rc_conduct_matrix **out, const rc_mesh *mesh, const double *thickness,
                           const double *conductivity, const rc_conduct_coupling *couplings,
                           size_t ncoupling, const char *const *part_names,
                           const rc_conduct_options *opt, rc_error *err) {
  rc_status status = RC_OK;
  rc_conduct_options dflt;
  rc_conduct_matrix *g = NULL;
  double *kappa = NULL, *longest = NULL;
  pairbuf pb = {NULL, 0, 0}, cocirc = {NULL, 0, 0};
  workspace w;
  memset(&w, 0, sizeof w);
  *out = NULL;
  if (opt == NULL) {
    rc_conduct_options_default(&dflt);
    opt = &dflt;
  }
  if (!(opt->weld_tolerance >= 0.0) || !(opt->cocircular_tolerance >= 0.0) ||
      opt->cluster_max < 1 || !(opt->coupling_band >= 0.0) || !(opt->brute_force_pairs >= 0.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "conduction options out of range: weld_tolerance %g (>= 0), cocircular_tolerance %g "
            "(>= 0), cluster_max %zu (>= 1), coupling_band %g (>= 0), brute_force_pairs "
            "%g (>= 0)",
            opt->weld_tolerance, opt->cocircular_tolerance, opt->cluster_max, opt->coupling_band,
            opt->brute_force_pairs);
  }
  if (mesh->part_first == NULL || mesh->part_first[mesh->npart] != mesh->nfacet) {
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0,
            "rc_conduct_build: the mesh's part list is not closed (rc_mesh_end_parts)");
  }
  size_t n = mesh->nfacet;
  g = rc_calloc(1, sizeof *g);
  RC_CHECK_ALLOC(g, sizeof *g);
  g->n = n;
  kappa = rc_malloc((n ? n : 1) * sizeof *kappa);
  RC_CHECK_ALLOC(kappa, n * sizeof *kappa);
  for (size_t f = 0; f < n; f++) {
    RC_TRY(check_facet_value(mesh, part_names, f, thickness[f], "thickness", "m", err));
    RC_TRY(check_facet_value(mesh, part_names, f, conductivity[f], "conductivity", "W/(m K)", err));
    kappa[f] = thickness[f] * conductivity[f];
  }
  size_t maxpart = 0;
  for (size_t p = 0; p < mesh->npart; p++) {
    size_t np = mesh->part_first[p + 1] - mesh->part_first[p];
    maxpart = np > maxpart ? np : maxpart;
  }
  if (maxpart > 0) {
    w.facets = rc_malloc(maxpart * sizeof *w.facets);
    w.pos = rc_malloc(3 * maxpart * sizeof *w.pos);
    w.keys = rc_malloc(3 * maxpart * sizeof *w.keys);
    w.parent = rc_malloc(3 * maxpart * sizeof *w.parent);
    w.edges = rc_malloc(3 * maxpart * sizeof *w.edges);
    w.vp = rc_malloc(3 * maxpart * sizeof *w.vp);
    w.group_cap = 8;
    w.sides = rc_malloc(w.group_cap * sizeof *w.sides);
    w.kappa = rc_malloc(w.group_cap * sizeof *w.kappa);
    w.gfac = rc_malloc(w.group_cap * sizeof *w.gfac);
    int ok =
        w.facets && w.pos && w.keys && w.parent && w.edges && w.vp && w.sides && w.kappa && w.gfac;
    RC_CHECK_ALLOC(ok ? w.facets : NULL,
                   3 * maxpart * (sizeof *w.pos + sizeof *w.keys + sizeof *w.edges));
  }
  for (size_t p = 0; p < mesh->npart; p++) {
    RC_TRY(part_network(mesh, p, kappa, opt, &w, &g->stats, &pb, &cocirc, err));
  }
  RC_TRY(merge_cocircular(mesh, &pb, &cocirc, opt, &g->stats, err));
  if (ncoupling > 0) {
    longest = rc_malloc((n ? n : 1) * sizeof *longest);
    RC_CHECK_ALLOC(longest, n * sizeof *longest);
    for (size_t f = 0; f < n; f++) {
      longest[f] = longest_edge(mesh, f);
    }
  }
  for (size_t c = 0; c < ncoupling; c++) {
    RC_TRY(coupling_pairs(mesh, &couplings[c], c, part_names, opt, longest, &pb, &g->stats, err));
  }
  RC_TRY(assemble(g, &pb, err));
  *out = g;
  g = NULL;
cleanup:
  rc_conduct_destroy(&g);
  workspace_free(&w);
  rc_free(kappa);
  rc_free(longest);
  rc_free(pb.p);
  rc_free(cocirc.p);
  return status;
}

void rc_conduct_destroy(rc_conduct_matrix **g) {
  if (g == NULL || *g == NULL) {
    return;
  }
  rc_free((*g)->rowptr);
  rc_free((*g)->col);
  rc_free((*g)->val);
  rc_free(*g);
  *g = NULL;
}

/* Position of column c in CSR row r (columns sorted), or -1. */
static int64_t csr_find(const int64_t *rowptr, const int64_t *col, size_t r, int64_t c) {
  int64_t lo = rowptr[r], hi = rowptr[r + 1];
  while (lo < hi) {
    int64_t mid = lo + (hi - lo) / 2;
    if (col[mid] < c) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo < rowptr[r + 1] && col[lo] == c ? lo : -1;
}

double rc_conduct_get(const rc_conduct_matrix *g, size_t f, size_t h) {
  if (f >= g->n || h >= g->n) {
    return 0.0;
  }
  int64_t p = csr_find(g->rowptr, g->col, f, (int64_t)h);
  return p >= 0 ? g->val[p] : 0.0;
}

void rc_conduct_flow(const rc_conduct_matrix *g, const double *T, double *q) {
  for (size_t f = 0; f < g->n; f++) {
    double s = 0.0;
    for (int64_t p = g->rowptr[f]; p < g->rowptr[f + 1]; p++) {
      s += g->val[p] * (T[g->col[p]] - T[f]);
    }
    q[f] = s;
  }
}

/* Validate an unknown map: values in [-1, nunknown), each unknown used once. */
static rc_status check_unknowns(const rc_conduct_matrix *g, const int64_t *unknown, size_t nunknown,
                                rc_error *err) {
  rc_status status = RC_OK;
  unsigned char *seen = NULL;
  if (unknown == NULL) {
    if (nunknown != g->n) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0,
              "no unknown map, so every facet is an unknown: nunknown %zu must equal %zu", nunknown,
              g->n);
    }
    goto cleanup;
  }
  seen = rc_calloc(nunknown ? nunknown : 1, 1);
  RC_CHECK_ALLOC(seen, nunknown);
  for (size_t f = 0; f < g->n; f++) {
    int64_t u = unknown[f];
    if (u < -1 || u >= (int64_t)nunknown || (u >= 0 && seen[u])) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0,
              "unknown map: facet %zu has index %lld (want -1 or a new index below %zu)", f,
              (long long)u, nunknown);
    }
    if (u >= 0) {
      seen[u] = 1;
    }
  }
cleanup:
  rc_free(seen);
  return status;
}

static int cmp_i64(const void *pa, const void *pb) {
  int64_t a = *(const int64_t *)pa, b = *(const int64_t *)pb;
  return a < b ? -1 : (a > b ? 1 : 0);
}

rc_status rc_conduct_pattern(const rc_conduct_matrix *g, const int64_t *unknown, size_t nunknown,
                             int64_t **rowptr, int64_t **col, rc_error *err) {
  rc_status status = RC_OK;
  int64_t *rp = NULL, *cl = NULL;
  *rowptr = NULL;
  *col = NULL;
  RC_TRY(check_unknowns(g, unknown, nunknown, err));
  rp = rc_calloc(nunknown + 1, sizeof *rp);
  RC_CHECK_ALLOC(rp, (nunknown + 1) * sizeof *rp);
  for (size_t f = 0; f < g->n; f++) {
    int64_t i = unknown ? unknown[f] : (int64_t)f;
    if (i < 0) {
      continue;
    }
    rp[i + 1] = 1;
    for (int64_t p = g->rowptr[f]; p < g->rowptr[f + 1]; p++) {
      rp[i + 1] += (unknown ? unknown[g->col[p]] : g->col[p]) >= 0;
    }
  }
  for (size_t i = 0; i < nunknown; i++) {
    rp[i + 1] += rp[i];
  }
  cl = rc_malloc(((size_t)rp[nunknown] ? (size_t)rp[nunknown] : 1) * sizeof *cl);
  RC_CHECK_ALLOC(cl, (size_t)rp[nunknown] * sizeof *cl);
  for (size_t f = 0; f < g->n; f++) {
    int64_t i = unknown ? unknown[f] : (int64_t)f;
    if (i < 0) {
      continue;
    }
    int64_t w = rp[i];
    cl[w++] = i;
    for (int64_t p = g->rowptr[f]; p < g->rowptr[f + 1]; p++) {
      int64_t j = unknown ? unknown[g->col[p]] : g->col[p];
      if (j >= 0) {
        cl[w++] = j;
      }
    }
    qsort(cl + rp[i], (size_t)(w - rp[i]), sizeof *cl, cmp_i64);
  }
  *rowptr = rp;
  *col = cl;
  rp = NULL;
  cl = NULL;
cleanup:
  rc_free(rp);
  rc_free(cl);
  return status;
}

rc_status rc_conduct_add_laplacian(const rc_conduct_matrix *g, const int64_t *unknown,
                                   size_t nunknown, double scale, const int64_t *rowptr,
                                   const int64_t *col, double *val, rc_error *err) {
  rc_status status = RC_OK;
  for (size_t f = 0; f < g->n; f++) {
    int64_t i = unknown ? unknown[f] : (int64_t)f;
    if (i < 0) {
      continue;
    }
    if (i >= (int64_t)nunknown) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "unknown map: facet %zu has index %lld, beyond %zu", f,
              (long long)i, nunknown);
    }
    double sum = 0.0;
    for (int64_t p = g->rowptr[f]; p < g->rowptr[f + 1]; p++) {
      sum += g->val[p];
      int64_t j = unknown ? unknown[g->col[p]] : g->col[p];
      if (j < 0) {
        continue;
      }
      int64_t q = csr_find(rowptr, col, (size_t)i, j);
      if (q < 0) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0,
                "entry (%lld, %lld) (facets %zu, %lld) is not in the CSR pattern", (long long)i,
                (long long)j, f, (long long)g->col[p]);
      }
      val[q] -= scale * g->val[p];
    }
    int64_t q = csr_find(rowptr, col, (size_t)i, i);
    if (q < 0) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "diagonal entry (%lld, %lld) is not in the CSR pattern",
              (long long)i, (long long)i);
    }
    val[q] += scale * sum;
  }
cleanup:
  return status;
}

rc_status rc_conduct_capacitance(const rc_mesh *mesh, const double *thickness,
                                 const double *density, const double *specific_heat,
                                 const char *const *part_names, double *cap, rc_error *err) {
  rc_status status = RC_OK;
  for (size_t f = 0; f < mesh->nfacet; f++) {
    RC_TRY(check_facet_value(mesh, part_names, f, thickness[f], "thickness", "m", err));
    RC_TRY(check_facet_value(mesh, part_names, f, density[f], "density", "kg/m^3", err));
    RC_TRY(
        check_facet_value(mesh, part_names, f, specific_heat[f], "specific heat", "J/(kg K)", err));
    cap[f] = density[f] * specific_heat[f] * thickness[f] * mesh->area[f];
  }
cleanup:
  return status;
}

rc_status rc_conduct_check_transient(const rc_mesh *mesh, const double *cap, const int64_t *unknown,
                                     const char *const *part_names, rc_error *err) {
  for (size_t f = 0; f < mesh->nfacet; f++) {
    if (unknown != NULL && unknown[f] < 0) {
      continue;
    }
    if (!(cap[f] > 0.0) || !isfinite(cap[f])) {
      char fl[400];
      facet_label(fl, sizeof fl, mesh, part_names, f);
      return rc_error_set(err, RC_ERR_INPUT, NULL, 0,
                          "%s has zero heat capacity (C = %g J/K, area %g m^2) but is not held "
                          "at a fixed temperature: a transient needs rho c_p t > 0 on every "
                          "free facet",
                          fl, cap[f], mesh->area[f]);
    }
  }
  return RC_OK;
}
