/*
 * rc_quality.c -- the mesh-quality report (see rc_quality.h).
 *
 * Facet classification uses the mesh's stored area A (rc_mesh keeps it
 * consistent with the vertices) and the squared edge lengths l_i^2:
 *   degenerate: A == 0, A not finite, or A < degenerate_area * D^2, where D
 *               is the diagonal of the bounding box of the facets checked;
 *   quality:    q = 4 sqrt(3) A / (l1^2 + l2^2 + l3^2)  (1 = equilateral);
 *   sliver:     not degenerate and q < sliver_quality.
 * Edge topology: every facet (a, b, c) contributes its edges (a,b), (b,c),
 * (c,a) as records {key = (min << 32) | max, dir = (first vertex > second)};
 * edges whose two ends are the same vertex (a facet that repeats a vertex)
 * are skipped, such facets are degenerate.  The records are sorted by key
 * (O(n log n)) and each run of equal keys is one geometric edge used by
 * `run` facets: 1 = boundary, > 2 = non-manifold, 2 with both records of the
 * same direction = inconsistently wound (the two fronts disagree).  The
 * record array (3 x count entries) is the only allocation.
 */
#include "rc_quality.h"
#include "../core/rc_alloc.h"

#include <stdlib.h>

/* Default quality below which a facet is a sliver. */
#define RC_QUALITY_DEFAULT_SLIVER 0.01
/* Default degenerate-area threshold, relative to the squared bbox diagonal. */
#define RC_QUALITY_DEFAULT_DEGENERATE 1e-14

void rc_mesh_quality_options_default(rc_mesh_quality_options *opt) {
  opt->sliver_quality = RC_QUALITY_DEFAULT_SLIVER;
  opt->degenerate_area = RC_QUALITY_DEFAULT_DEGENERATE;
}

typedef struct edge_rec {
  uint64_t key; /* (min vertex << 32) | max vertex */
  uint32_t dir; /* 0: traversed min -> max, 1: max -> min */
} edge_rec;

static int edge_cmp(const void *pa, const void *pb) {
  const edge_rec *a = pa, *b = pb;
  if (a->key != b->key) {
    return a->key < b->key ? -1 : 1;
  }
  return a->dir < b->dir ? -1 : (a->dir > b->dir ? 1 : 0);
}

/*
 * Fill *out for facets [first, first + count) of m (count 0: to the end).
 * opt: NULL for the defaults (sliver_quality 0.01, degenerate_area 1e-14).
 * worst_facet is an index into the whole mesh; it is (size_t)-1 and
 * min_quality is 1 when every facet checked is degenerate (or none is).
 * Failure: RC_ERR_INPUT for a facet range beyond the mesh or options that
 * are not finite and >= 0; RC_ERR_NOMEM for the edge records. *out is zeroed
 * on failure.
 */
rc_status rc_mesh_quality_check(rc_mesh_quality_report *out, const rc_mesh *m, size_t first,
                                size_t count, const rc_mesh_quality_options *opt, rc_error *err) {
  rc_status status = RC_OK;
  edge_rec *edges = NULL;
  rc_mesh_quality_report r = {0};
  rc_mesh_quality_options o;
  rc_mesh_quality_options_default(&o);
  if (opt) {
    o = *opt;
  }
  if (!isfinite(o.sliver_quality) || o.sliver_quality < 0.0 || !isfinite(o.degenerate_area) ||
      o.degenerate_area < 0.0) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0,
            "quality options must be finite and >= 0 (sliver_quality %g, degenerate_area %g)",
            o.sliver_quality, o.degenerate_area);
  }
  if (first > m->nfacet || (count > 0 && count > m->nfacet - first)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "facet range [%zu, %zu + %zu) lies beyond the %zu facets", first,
            first, count, m->nfacet);
  }
  if (count == 0) {
    count = m->nfacet - first;
  }
  r.facets = count;
  r.min_quality = 1.0;
  r.worst_facet = (size_t)-1;
  if (count == 0) {
    goto cleanup;
  }

  rc_vec3 lo, hi;
  rc_mesh_bbox(m, first, count, &lo, &hi);
  double diag = rc_v3_norm(rc_v3_sub(hi, lo));
  double min_area = o.degenerate_area * diag * diag;
  const double q_scale = 4.0 * sqrt(3.0);
  for (size_t f = first; f < first + count; f++) {
    double a = m->area[f];
    if (!(a > 0.0) || !isfinite(a) || a < min_area) {
      r.degenerate++;
      continue;
    }
    rc_vec3 p[3];
    for (int k = 0; k < 3; k++) {
      p[k] = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k]);
    }
    double l2 = 0.0;
    for (int k = 0; k < 3; k++) {
      rc_vec3 e = rc_v3_sub(p[(k + 1) % 3], p[k]);
      l2 += rc_v3_dot(e, e);
    }
    double q = q_scale * a / l2;
    if (q < o.sliver_quality) {
      r.slivers++;
    }
    if (r.worst_facet == (size_t)-1 || q < r.min_quality) {
      r.min_quality = q;
      r.worst_facet = f;
    }
  }

  edges = rc_malloc(3 * count * sizeof *edges);
  RC_CHECK_ALLOC(edges, 3 * count * sizeof *edges);
  size_t ne = 0;
  for (size_t f = first; f < first + count; f++) {
    for (size_t k = 0; k < 3; k++) {
      uint32_t a = m->tri[3 * f + k], b = m->tri[3 * f + (k + 1) % 3];
      if (a == b) {
        continue;
      }
      uint64_t lo_v = a < b ? a : b, hi_v = a < b ? b : a;
      edges[ne].key = (lo_v << 32) | hi_v;
      edges[ne].dir = a > b;
      ne++;
    }
  }
  qsort(edges, ne, sizeof *edges, edge_cmp);
  for (size_t i = 0; i < ne;) {
    size_t j = i + 1;
    while (j < ne && edges[j].key == edges[i].key) {
      j++;
    }
    size_t run = j - i;
    if (run == 1) {
      r.boundary_edges++;
    } else if (run > 2) {
      r.nonmanifold_edges++;
    } else if (edges[i].dir == edges[i + 1].dir) {
      r.inconsistent_edges++;
    }
    i = j;
  }

cleanup:
  rc_free(edges);
  if (status != RC_OK) {
    rc_mesh_quality_report zero = {0};
    r = zero;
  }
  *out = r;
  return status;
}
