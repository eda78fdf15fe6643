/*
 * test_quality.c -- the mesh-quality report.
 *
 * Small meshes with a known topology are built here: a closed tetrahedron
 * (no boundary, consistent winding), the same with one facet flipped (its 3
 * edges become inconsistent), an open nx x ny grid (boundary = perimeter
 * 2 (nx + ny) edges), three facets on one edge (non-manifold), and triangles
 * whose quality q = 4 sqrt(3) A / (l1^2 + l2^2 + l3^2) is computed here from
 * their side lengths (Heron's formula, independent of the cross product the
 * library uses).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "mesh/rc_quality.h"
#include "rc_test.h"

static rc_mesh *new_mesh(void) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_create(&m, 0, &err) == RC_OK, "rc_mesh_create: %s", err.message);
  return m;
}

static uint32_t add_v(rc_mesh *m, double x, double y, double z) {
  rc_error err;
  rc_error_clear(&err);
  uint32_t i = 0;
  RC_CHECK(rc_mesh_add_vertex(m, rc_v3(x, y, z), &i, &err) == RC_OK, "add_vertex: %s", err.message);
  return i;
}

static void add_f(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c) {
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_add_facet(m, a, b, c, &err) == RC_OK, "add_facet: %s", err.message);
}

static rc_mesh_quality_report check(const rc_mesh *m, size_t first, size_t count,
                                    const rc_mesh_quality_options *opt) {
  rc_mesh_quality_report r;
  memset(&r, 0xab, sizeof r);
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_mesh_quality_check(&r, m, first, count, opt, &err);
  RC_CHECK(st == RC_OK, "rc_mesh_quality_check: %s", err.message);
  return r;
}

/* Quality from the side lengths alone: Heron's area, then q. */
static double heron_quality(double p[3][3]) {
  double l[3];
  for (int k = 0; k < 3; k++) {
    const double *a = p[k], *b = p[(k + 1) % 3];
    l[k] = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
  }
  double s = 0.5 * (l[0] + l[1] + l[2]);
  double area = sqrt(s * (s - l[0]) * (s - l[1]) * (s - l[2]));
  return 4.0 * sqrt(3.0) * area / (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
}

/* Regular tetrahedron, outward CCW faces. flip: facet index to reverse, -1 none. */
static rc_mesh *make_tetra(int flip, double shift) {
  rc_mesh *m = new_mesh();
  add_v(m, 1 + shift, 1, 1);
  add_v(m, 1 + shift, -1, -1);
  add_v(m, -1 + shift, 1, -1);
  add_v(m, -1 + shift, -1, 1);
  /* outward: (v1-v0)x(v2-v0) points away from the centre for each face */
  const uint32_t f[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (int i = 0; i < 4; i++) {
    if (i == flip) {
      add_f(m, f[i][0], f[i][2], f[i][1]);
    } else {
      add_f(m, f[i][0], f[i][1], f[i][2]);
    }
  }
  return m;
}

static void test_tetra(void) {
  rc_mesh *m = make_tetra(-1, 0.0);
  /* independent check that the faces are outward: normal . (centroid) > 0 */
  for (size_t f = 0; f < m->nfacet; f++) {
    double d = m->normal[3 * f] * m->centroid[3 * f] +
               m->normal[3 * f + 1] * m->centroid[3 * f + 1] +
               m->normal[3 * f + 2] * m->centroid[3 * f + 2];
    RC_CHECK(d > 0.0, "tetra facet %zu points inward", f);
  }
  rc_mesh_quality_report r = check(m, 0, 0, NULL);
  RC_CHECK(r.facets == 4, "facets %zu", r.facets);
  RC_CHECK(r.boundary_edges == 0, "closed tetra: %zu boundary edges", r.boundary_edges);
  RC_CHECK(r.inconsistent_edges == 0, "closed tetra: %zu inconsistent edges", r.inconsistent_edges);
  RC_CHECK(r.nonmanifold_edges == 0, "closed tetra: %zu non-manifold edges", r.nonmanifold_edges);
  RC_CHECK(r.degenerate == 0 && r.slivers == 0, "tetra: %zu degenerate, %zu slivers", r.degenerate,
           r.slivers);
  RC_CHECK_CLOSE(r.min_quality, 1.0, 0.0, 1e-12, "regular tetra min quality");
  rc_mesh_destroy(&m);

  for (int flip = 0; flip < 4; flip++) {
    m = make_tetra(flip, 0.0);
    r = check(m, 0, 0, NULL);
    RC_CHECK(r.inconsistent_edges == 3, "flip %d: %zu inconsistent edges (want 3)", flip,
             r.inconsistent_edges);
    RC_CHECK(r.boundary_edges == 0 && r.nonmanifold_edges == 0, "flip %d: %zu boundary, %zu nm",
             flip, r.boundary_edges, r.nonmanifold_edges);
    rc_mesh_destroy(&m);
  }
}

static void test_equilateral(void) {
  rc_mesh *m = new_mesh();
  add_v(m, 0, 0, 0);
  add_v(m, 1, 0, 0);
  add_v(m, 0.5, sqrt(3.0) / 2.0, 0);
  add_f(m, 0, 1, 2);
  rc_mesh_quality_report r = check(m, 0, 0, NULL);
  RC_CHECK_CLOSE(r.min_quality, 1.0, 0.0, 1e-12, "equilateral triangle quality");
  RC_CHECK(r.worst_facet == 0, "worst facet %zu", r.worst_facet);
  RC_CHECK(r.boundary_edges == 3, "lone triangle: %zu boundary edges (want 3)", r.boundary_edges);
  rc_mesh_destroy(&m);
}

static void test_grid(int nx, int ny) {
  rc_mesh *m = new_mesh();
  for (int j = 0; j <= ny; j++) {
    for (int i = 0; i <= nx; i++) {
      add_v(m, 0.2 * i, 0.3 * j, 0.05 * i * j);
    }
  }
  for (int j = 0; j < ny; j++) {
    for (int i = 0; i < nx; i++) {
      uint32_t a = (uint32_t)(j * (nx + 1) + i), b = a + 1, c = b + (uint32_t)(nx + 1),
               d = a + (uint32_t)(nx + 1);
      add_f(m, a, b, c);
      add_f(m, a, c, d);
    }
  }
  size_t perimeter = 2 * (size_t)(nx + ny);
  /* interior edges: horizontal nx (ny - 1), vertical (nx - 1) ny, diagonals nx ny */
  rc_mesh_quality_report r = check(m, 0, 0, NULL);
  RC_CHECK(r.facets == 2 * (size_t)(nx * ny), "grid facets %zu", r.facets);
  RC_CHECK(r.boundary_edges == perimeter, "grid %dx%d: %zu boundary edges, want %zu", nx, ny,
           r.boundary_edges, perimeter);
  RC_CHECK(r.inconsistent_edges == 0 && r.nonmanifold_edges == 0,
           "grid: %zu inconsistent, %zu non-manifold", r.inconsistent_edges, r.nonmanifold_edges);
  /* every facet of the grid is non-degenerate: q is the minimum over facets
   * of the quality computed here with Heron's formula */
  double qmin = 2.0;
  for (size_t f = 0; f < m->nfacet; f++) {
    double p[3][3];
    for (int k = 0; k < 3; k++) {
      memcpy(p[k], m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k], sizeof p[k]);
    }
    double q = heron_quality(p);
    qmin = q < qmin ? q : qmin;
  }
  RC_CHECK_CLOSE(r.min_quality, qmin, 1e-12, 0.0, "grid min quality");
  rc_mesh_destroy(&m);
}

static void test_sliver_and_degenerate(void) {
  rc_mesh *m = new_mesh();
  const double h = 0.002;
  double sl[3][3] = {{0, 0, 0}, {1, 0, 0}, {0.5, h, 0}};
  double q_sliver = heron_quality(sl);
  /* with the base 1 and height h: A = h/2, sum l^2 = 1 + 2 (1/4 + h^2) */
  RC_CHECK_CLOSE(q_sliver, 4.0 * sqrt(3.0) * (0.5 * h) / (1.0 + 2.0 * (0.25 + h * h)), 1e-9, 0.0,
                 "Heron vs closed form");
  RC_CHECK(q_sliver < 0.01 && q_sliver > 0.001, "test sliver q %g must lie in (0.001, 0.01)",
           q_sliver);
  /* facet 0: equilateral, facet 1: sliver, facet 2: collinear (A = 0),
   * facet 3: area 5e-17, below 1e-14 x (bbox diagonal)^2, facet 4: repeats a vertex */
  add_v(m, 0, 0, 0);
  add_v(m, 1, 0, 0);
  add_v(m, 0.5, sqrt(3.0) / 2.0, 0);
  add_f(m, 0, 1, 2);
  uint32_t a = add_v(m, sl[0][0], sl[0][1], 1), b = add_v(m, sl[1][0], sl[1][1], 1),
           c = add_v(m, sl[2][0], sl[2][1], 1);
  add_f(m, a, b, c);
  uint32_t d = add_v(m, 2, 0, 1);
  add_f(m, a, b, d);
  uint32_t e = add_v(m, 0.5, 1e-16, 1);
  add_f(m, a, b, e);
  add_f(m, a, a, c);
  rc_mesh_quality_report r = check(m, 0, 0, NULL);
  RC_CHECK(r.degenerate == 3, "%zu degenerate facets (want 3)", r.degenerate);
  RC_CHECK(r.slivers == 1, "%zu slivers (want 1)", r.slivers);
  RC_CHECK_CLOSE(r.min_quality, q_sliver, 1e-9, 0.0, "min quality = the sliver's");
  RC_CHECK(r.worst_facet == 1, "worst facet %zu (want 1)", r.worst_facet);
  /* the threshold is an option: at 0.001 the sliver is not one */
  rc_mesh_quality_options opt;
  rc_mesh_quality_options_default(&opt);
  RC_CHECK(opt.sliver_quality == 0.01 && opt.degenerate_area == 1e-14, "documented defaults");
  opt.sliver_quality = 0.001;
  r = check(m, 0, 0, &opt);
  RC_CHECK(r.slivers == 0, "sliver_quality 0.001: %zu slivers", r.slivers);
  /* and a degenerate_area of 0 keeps only the exactly-zero facets */
  rc_mesh_quality_options_default(&opt);
  opt.degenerate_area = 0.0;
  r = check(m, 0, 0, &opt);
  RC_CHECK(r.degenerate == 2, "degenerate_area 0: %zu degenerate (want 2)", r.degenerate);
  RC_CHECK(r.slivers == 2, "degenerate_area 0: the 5e-17 facet is a sliver: %zu", r.slivers);
  /* only facets 0 and 1: one sliver, no degenerate */
  r = check(m, 0, 2, NULL);
  RC_CHECK(r.facets == 2 && r.degenerate == 0 && r.slivers == 1, "range [0, 2): %zu %zu %zu",
           r.facets, r.degenerate, r.slivers);
  /* everything degenerate: min_quality 1, no worst facet */
  r = check(m, 2, 1, NULL);
  RC_CHECK(r.degenerate == 1 && r.min_quality == 1.0 && r.worst_facet == (size_t)-1,
           "all degenerate: %zu, q %g, worst %zu", r.degenerate, r.min_quality, r.worst_facet);
  rc_mesh_destroy(&m);
}

static void test_nonmanifold(void) {
  rc_mesh *m = new_mesh();
  uint32_t v0 = add_v(m, 0, 0, 0), v1 = add_v(m, 1, 0, 0), v2 = add_v(m, 0.5, 1, 0),
           v3 = add_v(m, 0.5, -1, 0), v4 = add_v(m, 0.5, 0, 1);
  add_f(m, v0, v1, v2);
  add_f(m, v1, v0, v3);
  add_f(m, v0, v1, v4);
  rc_mesh_quality_report r = check(m, 0, 0, NULL);
  RC_CHECK(r.nonmanifold_edges == 1, "%zu non-manifold edges (want 1)", r.nonmanifold_edges);
  /* each facet's two other edges are used once */
  RC_CHECK(r.boundary_edges == 6, "%zu boundary edges (want 6)", r.boundary_edges);
  RC_CHECK(r.inconsistent_edges == 0, "%zu inconsistent", r.inconsistent_edges);
  rc_mesh_destroy(&m);
}

static void test_ranges(void) {
  /* two disjoint tetrahedra; check only the second, then 3 of its facets */
  rc_mesh *m = make_tetra(-1, 0.0);
  rc_mesh *t2 = make_tetra(0, 5.0);
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_append(m, t2, NULL, &err) == RC_OK, "append: %s", err.message);
  rc_mesh_quality_report r = check(m, 4, 4, NULL);
  RC_CHECK(r.facets == 4 && r.boundary_edges == 0 && r.inconsistent_edges == 3,
           "second tetra: %zu facets, %zu boundary, %zu inconsistent", r.facets, r.boundary_edges,
           r.inconsistent_edges);
  r = check(m, 0, 0, NULL);
  RC_CHECK(r.facets == 8 && r.inconsistent_edges == 3, "both: %zu facets, %zu inconsistent",
           r.facets, r.inconsistent_edges);
  r = check(m, 5, 3, NULL);
  RC_CHECK(r.boundary_edges == 3 && r.inconsistent_edges == 0,
           "3 facets of a tetra: %zu boundary (want 3), %zu inconsistent", r.boundary_edges,
           r.inconsistent_edges);
  r = check(m, 0, 0, NULL);
  RC_CHECK(r.facets == 8, "count 0 = to the end: %zu", r.facets);
  /* bad ranges and options */
  rc_mesh_quality_report bad;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_quality_check(&bad, m, 6, 3, NULL, &err) == RC_ERR_INPUT, "range past the end");
  RC_CHECK(strstr(err.message, "8 facets") != NULL, "message '%s'", err.message);
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_quality_check(&bad, m, 9, 0, NULL, &err) == RC_ERR_INPUT, "first past the end");
  rc_mesh_quality_options opt;
  rc_mesh_quality_options_default(&opt);
  opt.sliver_quality = (double)NAN;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_quality_check(&bad, m, 0, 0, &opt, &err) == RC_ERR_INPUT, "NaN option");
  rc_mesh_destroy(&t2);
  rc_mesh_destroy(&m);
}

int main(void) {
  test_tetra();
  test_equilateral();
  test_grid(7, 5);
  test_grid(1, 1);
  test_grid(20, 13);
  test_sliver_and_degenerate();
  test_nonmanifold();
  test_ranges();
  return rc_test_summary("quality");
}
