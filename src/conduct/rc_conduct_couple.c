/*
 * rc_conduct_couple.c -- the <conductor> couplings of the conduction
 * network (rc_conduct.h (Eq. T4)): a total conductance G_AB between two parts
 * spread over the facets of each that lie nearest the other, paired with
 * their nearest partner (all pairs below brute_force_pairs, else a k-d tree
 * over the centroids), in proportion to the area products.  Contract:
 * rc_conduct_coupling_pairs appends the pairs of one coupling to the list.
 */
#include "rc_conduct_impl.h"
#include "../core/rc_alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* Rule (Eq. T4): every facet of A whose nearest facet of B lies within
 * d_min + beta l_a is paired with that facet, and likewise from B; the
 * union of these pairs (at most nA + nB) shares G_AB by area product. */
rc_status rc_conduct_coupling_pairs(const rc_mesh *m, const rc_conduct_coupling *cp, size_t ci,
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
  rc_conduct_part_label(la, sizeof la, names, pa);
  rc_conduct_part_label(lb, sizeof lb, names, pb);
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
  RC_CHECK_ALLOC(ok ? ia : NULL, (ma + mb) * (sizeof *ia + sizeof *nna + sizeof *da + sizeof *pp) +
                                     mx * (sizeof *t.idx + 1 + 6 * sizeof *t.box));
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
    if (!rc_conduct_pairbuf_push(out, pp[i].f, pp[i].g, cp->conductance * (pp[i].G / wsum))) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu conductance pairs (%zu bytes)", out->n,
              rc_conduct_pairbuf_grow_bytes(out));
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
