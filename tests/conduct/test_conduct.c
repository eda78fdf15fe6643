/*
 * test_conduct.c -- the conduction network against values computed here:
 *  - rectangle grids (split like the tessellator's) of aspect 1, 2 and 1/2:
 *    a linear field T = a x at the nodes carries exactly k t w a through
 *    every cross-section and leaves every interior cell balanced
 *    (ORTHOGONAL); the CENTROID formula carries (2/sqrt 5) k t w a on
 *    square cells, which the geometry gives in closed form;
 *  - an equilateral strip: zero net flow at every interior node and the
 *    exact cross-section flow, for both methods; the same for a row of
 *    isosceles trapezoids (cocircular pairs merged, (Eq. T2b));
 *  - seams between primitives of one part (welding by tolerance), no
 *    conduction between parts, the series formula for two k t, folded
 *    pairs, the non-Delaunay fallback, a three-sheet junction (Eq. T3);
 *  - user couplings (Eq. T4) by brute force in the test, k-d tree == brute;
 *  - the CSR helpers, capacitances and bad input.
 */
#include <stdio.h>

#include "../thermal/thermal_fixture.h"

static rc_mesh *new_mesh(void) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  if (rc_mesh_create(&m, 0, &err) != RC_OK) {
    return NULL;
  }
  return m;
}

static rc_conduct_matrix *build(const rc_mesh *m, double kt, const rc_conduct_coupling *cp,
                                size_t ncp, const rc_conduct_options *opt) {
  size_t n = m->nfacet;
  double *t = malloc(n * sizeof *t), *k = malloc(n * sizeof *k);
  for (size_t f = 0; f < n; f++) {
    t[f] = 1e-3;
    k[f] = kt / 1e-3;
  }
  rc_conduct_matrix *G = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_conduct_build(&G, m, t, k, cp, ncp, NULL, opt, &err);
  RC_CHECK(st == RC_OK, "build: %s", err.message);
  free(t);
  free(k);
  return G;
}

/* Structure: rows sorted, no diagonal, positive values, exact symmetry. */
static void check_structure(const rc_conduct_matrix *G, const char *what) {
  int ok = 1;
  for (size_t f = 0; f < G->n && ok; f++) {
    for (int64_t p = G->rowptr[f]; p < G->rowptr[f + 1]; p++) {
      size_t g = (size_t)G->col[p];
      if (g == f || !(G->val[p] > 0.0) || (p > G->rowptr[f] && G->col[p] <= G->col[p - 1]) ||
          rc_conduct_get(G, g, f) != G->val[p]) {
        ok = 0;
        RC_CHECK(0, "%s: bad entry (%zu, %zu) = %g", what, f, g, G->val[p]);
        break;
      }
    }
  }
  RC_CHECK(ok, "%s: symmetric CSR without diagonal", what);
}

/* Heat flow in +x across the cut between nodes with key < x0 and >= x0. */
static double cut_flow(const rc_conduct_matrix *G, const double *T, const double *xnode,
                       double x0) {
  double Q = 0.0;
  for (size_t f = 0; f < G->n; f++) {
    for (int64_t p = G->rowptr[f]; p < G->rowptr[f + 1]; p++) {
      size_t g = (size_t)G->col[p];
      if (xnode[f] < x0 && xnode[g] >= x0) {
        Q += G->val[p] * (T[f] - T[g]);
      }
    }
  }
  return Q;
}

/* ------------------------------------------------------- rectangle grids */

static void test_rect(double dx, double dy) {
  const size_t nx = 8, ny = 4;
  const double kt = 2.5, a = 3.0, w = (double)ny * dy;
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  if (m == NULL || rc_mesh_begin_part(m, &err) != RC_OK ||
      !grid(m, 0.0, 0.0, 0.0, (double)nx * dx, w, nx, ny) || rc_mesh_end_parts(m, &err) != RC_OK) {
    RC_CHECK(0, "rect mesh");
    rc_mesh_destroy(&m);
    return;
  }
  size_t n = m->nfacet;
  double *T = malloc(n * sizeof *T), *q = malloc(n * sizeof *q), *xc = malloc(n * sizeof *xc);
  char what[96];
  for (int method = 0; method < 2; method++) {
    rc_conduct_options opt;
    rc_conduct_options_default(&opt);
    opt.method = method == 0 ? RC_CONDUCT_ORTHOGONAL : RC_CONDUCT_CENTROID;
    rc_conduct_matrix *G = build(m, kt, NULL, 0, &opt);
    if (G == NULL) {
      continue;
    }
    snprintf(what, sizeof what, "rect %gx%g %s", dx, dy, method == 0 ? "orthogonal" : "centroid");
    check_structure(G, what);
    for (size_t f = 0; f < n; f++) {
      /* node: circumcentre (orthogonal) or centroid */
      xc[f] = method == 0 ? circumcentre(m, f).x : m->centroid[3 * f];
      T[f] = a * xc[f];
    }
    rc_conduct_flow(G, T, q);
    /* exact flow across x = const between columns: -k t w a for (Eq. T2);
     * for (Eq. T1) on squares: 3 k t / sqrt 5 per vertical edge times the
     * centroid x difference 2 dx / 3: -(2 / sqrt 5) k t w a */
    double want = method == 0 ? -kt * w * a : -(2.0 / sqrt(5.0)) * kt * w * a;
    double worst = 0.0;
    for (size_t i = 1; i < nx; i++) {
      double Q = cut_flow(G, T, xc, (double)i * dx);
      worst = fmax(worst, fabs(Q - want) / fabs(want));
    }
    if (method == 0 || dx == dy) {
      RC_CHECK(worst <= 1e-12, "%s: cross-section flow off by %.3e relative (want %g W)", what,
               worst, want);
      printf("%s: cross-section flow %.15g W (exact %.15g), worst relative error %.2e\n", what,
             cut_flow(G, T, xc, 0.5 * (double)nx * dx), want, worst);
    }
    if (method == 0) {
      /* every interior cell (both triangles) balanced */
      double cell_worst = 0.0;
      for (size_t j = 0; j < ny; j++) {
        for (size_t i = 1; i + 1 < nx; i++) {
          size_t c = j * nx + i;
          cell_worst = fmax(cell_worst, fabs(q[2 * c] + q[2 * c + 1]));
        }
      }
      RC_CHECK(cell_worst <= 1e-12 * kt * a * dy, "%s: interior cell net flow %.3e W", what,
               cell_worst);
      /* and every interior node: the cocircular halves of a cell are merged */
      double node_worst = 0.0;
      for (size_t f = 0; f < n; f++) {
        size_t i = (f / 2) % nx;
        if (i > 0 && i + 1 < nx) {
          node_worst = fmax(node_worst, fabs(q[f]));
        }
      }
      RC_CHECK(node_worst <= 1e-12 * kt * a * dy, "%s: interior node net flow %.3e W", what,
               node_worst);
      RC_CHECK(G->stats.edges == (nx - 1) * ny + (ny - 1) * nx + nx * ny &&
                   G->stats.cocircular == nx * ny && G->stats.fallback == 0 &&
                   G->stats.unmerged == 0 && G->stats.boundary_edges == 2 * (nx + ny),
               "%s: stats edges %zu cocircular %zu fallback %zu unmerged %zu boundary %zu", what,
               G->stats.edges, G->stats.cocircular, G->stats.fallback, G->stats.unmerged,
               G->stats.boundary_edges);
      /* no conductance beyond the (Eq. T1) value of the diagonal, 3 k t */
      double gmax = 0.0;
      for (int64_t p = 0; p < G->rowptr[n]; p++) {
        gmax = fmax(gmax, G->val[p]);
      }
      RC_CHECK(gmax <= 3.0 * kt * (1.0 + 1e-12) || gmax <= kt * fmax(dx / dy, dy / dx),
               "%s: largest conductance %g W/K", what, gmax);
    }
    rc_conduct_destroy(&G);
  }
  free(T);
  free(q);
  free(xc);
  rc_mesh_destroy(&m);
}

/* ------------------------------------------------------ equilateral strip */

static void test_equilateral(void) {
  const size_t nx = 10, ny = 3;
  const double s = 0.1, h = s * sqrt(3.0) / 2.0, kt = 1.7, a = -2.0;
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  if (m == NULL || rc_mesh_begin_part(m, &err) != RC_OK) {
    rc_mesh_destroy(&m);
    return;
  }
  for (size_t j = 0; j <= ny; j++) {
    for (size_t i = 0; i <= nx; i++) {
      RC_CHECK_OK(rc_mesh_add_vertex(
          m, rc_v3(((double)i + 0.5 * (double)(j % 2)) * s, (double)j * h, 0.0), NULL, &err));
    }
  }
  for (size_t j = 0; j < ny; j++) {
    uint32_t b = (uint32_t)(j * (nx + 1)), t = (uint32_t)((j + 1) * (nx + 1));
    for (uint32_t i = 0; i < nx; i++) {
      if (j % 2 == 0) {
        RC_CHECK_OK(rc_mesh_add_facet(m, b + i, b + i + 1, t + i, &err));
        RC_CHECK_OK(rc_mesh_add_facet(m, b + i + 1, t + i + 1, t + i, &err));
      } else {
        RC_CHECK_OK(rc_mesh_add_facet(m, b + i, b + i + 1, t + i + 1, &err));
        RC_CHECK_OK(rc_mesh_add_facet(m, b + i, t + i + 1, t + i, &err));
      }
    }
  }
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  size_t n = m->nfacet;
  double *T = malloc(n * sizeof *T), *q = malloc(n * sizeof *q), *xc = malloc(n * sizeof *xc);
  for (size_t f = 0; f < n; f++) {
    xc[f] = m->centroid[3 * f];
    T[f] = a * xc[f];
  }
  for (int method = 0; method < 2; method++) {
    rc_conduct_options opt;
    rc_conduct_options_default(&opt);
    opt.method = method == 0 ? RC_CONDUCT_ORTHOGONAL : RC_CONDUCT_CENTROID;
    rc_conduct_matrix *G = build(m, kt, NULL, 0, &opt);
    if (G == NULL) {
      continue;
    }
    check_structure(G, "equilateral");
    rc_conduct_flow(G, T, q);
    double worst = 0.0;
    size_t interior = 0;
    for (size_t f = 0; f < n; f++) {
      if (G->rowptr[f + 1] - G->rowptr[f] == 3) {
        worst = fmax(worst, fabs(q[f]));
        interior++;
      }
      /* every link is sqrt(3) k t: L / (2 inradius) */
      for (int64_t p = G->rowptr[f]; p < G->rowptr[f + 1]; p++) {
        RC_CHECK_CLOSE(G->val[p], sqrt(3.0) * kt, 1e-13, 0.0, "equilateral link");
      }
    }
    RC_CHECK(interior > 0 && worst <= 1e-13 * kt * fabs(a) * s,
             "equilateral (%s): %zu interior nodes, net flow up to %.3e W", method ? "T1" : "T2",
             interior, worst);
    /* any vertical cut: k t a H through the zig-zag of edges it crosses */
    double Q = cut_flow(G, T, xc, 4.0 * s + 0.125 * s), want = -kt * a * (double)ny * h;
    RC_CHECK_CLOSE(Q, want, 1e-12, 0.0, "equilateral cross-section flow");
    printf("equilateral (%s): interior net flow <= %.2e W, cut flow %.15g W (exact %.15g)\n",
           method ? "centroid" : "orthogonal", worst, Q, want);
    RC_CHECK(G->stats.cocircular == 0 && G->stats.fallback == 0,
             "equilateral: no cocircular pair, no fallback");
    rc_conduct_destroy(&G);
  }
  free(T);
  free(q);
  free(xc);
  rc_mesh_destroy(&m);
}

/* ------------------------------------------------- isosceles trapezoids */

/* One row of alternating isosceles trapezoids (cyclic quads, like the rings
 * of a tessellated disk), split like grid(): cell i has its centre at
 * (i + 1/2) s, bottom width s + delta (even i) or s - delta (odd i). */
static void test_trapezoids(void) {
  const size_t nx = 10;
  const double s = 0.1, d = 0.04, h = 0.07, kt = 0.8, a = 5.0;
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  for (size_t k = 0; k <= nx; k++) {
    double sg = k % 2 == 0 ? -0.5 : 0.5;
    RC_CHECK_OK(rc_mesh_add_vertex(m, rc_v3((double)k * s + sg * d, 0.0, 0.0), NULL, &err));
    RC_CHECK_OK(rc_mesh_add_vertex(m, rc_v3((double)k * s - sg * d, h, 0.0), NULL, &err));
  }
  for (uint32_t i = 0; i < nx; i++) {
    uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    RC_CHECK_OK(rc_mesh_add_facet(m, b0, b1, t1, &err));
    RC_CHECK_OK(rc_mesh_add_facet(m, b0, t1, t0, &err));
  }
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  size_t n = m->nfacet;
  rc_conduct_matrix *G = build(m, kt, NULL, 0, NULL);
  if (G != NULL) {
    check_structure(G, "trapezoids");
    double *T = malloc(n * sizeof *T), *q = malloc(n * sizeof *q), *xc = malloc(n * sizeof *xc);
    for (size_t f = 0; f < n; f++) {
      xc[f] = circumcentre(m, f).x;
      T[f] = a * xc[f];
    }
    rc_conduct_flow(G, T, q);
    double worst = 0.0, cut = 0.0;
    for (size_t f = 2; f + 2 < n; f++) {
      worst = fmax(worst, fabs(q[f]));
    }
    for (size_t i = 1; i < nx; i++) {
      double Q = cut_flow(G, T, xc, 0.5 * (xc[2 * i - 1] + xc[2 * i]));
      cut = fmax(cut, fabs(Q + kt * a * h) / (kt * a * h));
    }
    RC_CHECK(G->stats.cocircular == nx && worst <= 1e-12 * kt * a * h && cut <= 1e-12,
             "trapezoids: %zu cocircular pairs, interior net flow %.3e W, cut flow error %.3e",
             G->stats.cocircular, worst, cut);
    printf("isosceles trapezoids: interior net flow <= %.2e W, cut flow relative error %.2e\n",
           worst, cut);
    free(T);
    free(q);
    free(xc);
    rc_conduct_destroy(&G);
  }
  /* no merging allowed: the pairs stay (Eq. T1) links */
  rc_conduct_options opt;
  rc_conduct_options_default(&opt);
  opt.cluster_max = 1;
  G = build(m, kt, NULL, 0, &opt);
  if (G != NULL) {
    RC_CHECK(G->stats.unmerged == nx && G->rowptr[n] == 2 * (2 * nx - 1),
             "cluster_max 1: %zu unmerged, %lld entries", G->stats.unmerged,
             (long long)G->rowptr[n]);
    rc_conduct_destroy(&G);
  }
  rc_mesh_destroy(&m);
}

/* ------------------------------------------------------------------ seams */

/* Two 4 x 2 grids of one part (or two parts) meeting at x = X, the right
 * one shifted by delta in x; flow across the seam for T = a x_node. */
static double seam_flow(int two_parts, double delta, double weld, size_t *welded) {
  const double X = 0.4, w = 0.2, kt = 1.0, a = 1.0;
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.0, 0.0, 0.0, X, w, 4, 2);
  if (two_parts) {
    RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  }
  grid(m, X + delta, 0.0, 0.0, X, w, 4, 2);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  rc_conduct_options opt;
  rc_conduct_options_default(&opt);
  opt.weld_tolerance = weld;
  rc_conduct_matrix *G = build(m, kt, NULL, 0, &opt);
  double Q = (double)NAN;
  if (G != NULL) {
    size_t n = m->nfacet;
    double *T = malloc(n * sizeof *T), *xc = malloc(n * sizeof *xc);
    for (size_t f = 0; f < n; f++) {
      xc[f] = circumcentre(m, f).x;
      T[f] = a * xc[f];
    }
    Q = cut_flow(G, T, xc, X) / (-kt * w * a);
    *welded = G->stats.welded;
    free(T);
    free(xc);
  }
  rc_conduct_destroy(&G);
  rc_mesh_destroy(&m);
  return Q;
}

static void test_seams(void) {
  size_t welded = 0;
  double q = seam_flow(0, 0.0, 1e-6, &welded);
  RC_CHECK(fabs(q - 1.0) <= 1e-12 && welded == 3,
           "seam of one part: flow %.15g of k t w a, %zu welds", q, welded);
  q = seam_flow(0, 1e-9, 1e-6, &welded); /* within the tolerance (1e-6 x 0.89 m) */
  RC_CHECK(fabs(q - 1.0) <= 1e-6 && welded == 3, "seam 1e-9 apart: flow %.15g, %zu welds", q,
           welded);
  q = seam_flow(0, 1e-9, 1e-12, &welded); /* beyond a tighter tolerance */
  RC_CHECK(q == 0.0 && welded == 0, "seam beyond the tolerance: flow %g, %zu welds", q, welded);
  q = seam_flow(1, 0.0, 1e-6, &welded);
  RC_CHECK(q == 0.0 && welded == 0, "two parts do not conduct in-plane: flow %g", q);
}

/* ------------------------------------------------------------- pair cases */

/* Two triangles on the edge (0,0,0)-(1,0,0) with apexes p (part of f)
 * and r (of g), kappas kf, kg; g folded about the edge by `fold` rad. */
static rc_conduct_matrix *pair_mesh(rc_mesh **mp, rc_vec3 p, rc_vec3 r, double fold, double kf,
                                    double kg, rc_conduct_method method) {
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  rc_xform x = rc_xform_rotation(rc_v3(1, 0, 0), fold * 180.0 / RC_PI);
  rc_vec3 rr = rc_xform_point(&x, r);
  RC_CHECK_OK(rc_mesh_add_vertex(m, rc_v3(0, 0, 0), NULL, &err));
  RC_CHECK_OK(rc_mesh_add_vertex(m, rc_v3(1, 0, 0), NULL, &err));
  RC_CHECK_OK(rc_mesh_add_vertex(m, p, NULL, &err));
  RC_CHECK_OK(rc_mesh_add_vertex(m, rr, NULL, &err));
  RC_CHECK_OK(rc_mesh_add_facet(m, 0, 1, 2, &err));
  RC_CHECK_OK(rc_mesh_add_facet(m, 1, 0, 3, &err));
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  double t[2] = {1.0, 1.0}, k[2] = {kf, kg};
  rc_conduct_options opt;
  rc_conduct_options_default(&opt);
  opt.method = method;
  rc_conduct_matrix *G = NULL;
  RC_CHECK(rc_conduct_build(&G, m, t, k, NULL, 0, NULL, &opt, &err) == RC_OK, "pair: %s",
           err.message);
  *mp = m;
  return G;
}

/* Distance of point o from the line y = 0, z = 0 (the shared edge). */
static double line_dist(rc_vec3 o) {
  return sqrt(o.y * o.y + o.z * o.z);
}

static void test_pairs(void) {
  const rc_vec3 p = rc_v3(0.4, 0.8, 0.0), r = rc_v3(0.7, -0.6, 0.0);
  const double kf = 2.0, kg = 5.0;
  for (int fold = 0; fold < 2; fold++) {
    double ang = fold ? 0.5 * RC_PI : 0.0;
    rc_mesh *m = NULL;
    rc_conduct_matrix *G = pair_mesh(&m, p, r, ang, kf, kg, RC_CONDUCT_ORTHOGONAL);
    /* circumcentres are inside both (acute) triangles: s = their distance
     * from the edge line, (Eq. T2) the series formula */
    double sf = line_dist(circumcentre(m, 0)), sg = line_dist(circumcentre(m, 1));
    double want = 1.0 / (sf / kf + sg / kg);
    RC_CHECK(G != NULL && G->n == 2, "pair built");
    if (G != NULL) {
      RC_CHECK_CLOSE(rc_conduct_get(G, 0, 1), want, 1e-13, 0.0,
                     fold ? "folded pair (Eq. T2)" : "pair (Eq. T2)");
      rc_conduct_destroy(&G);
    }
    rc_mesh_destroy(&m);
    G = pair_mesh(&m, p, r, ang, kf, kg, RC_CONDUCT_CENTROID);
    rc_vec3 mid = rc_v3(0.5, 0, 0);
    double df = rc_v3_norm(rc_v3_sub(rc_v3_load(m->centroid), mid));
    double dg = rc_v3_norm(rc_v3_sub(rc_v3_load(m->centroid + 3), mid));
    if (G != NULL) {
      RC_CHECK_CLOSE(rc_conduct_get(G, 0, 1), 1.0 / (df / kf + dg / kg), 1e-13, 0.0,
                     fold ? "folded pair (Eq. T1)" : "pair (Eq. T1)");
      rc_conduct_destroy(&G);
    }
    rc_mesh_destroy(&m);
  }
  /* not Delaunay: both apexes close to the edge (obtuse) -> (Eq. T1) */
  rc_mesh *m = NULL;
  rc_conduct_matrix *G =
      pair_mesh(&m, rc_v3(0.5, 0.1, 0), rc_v3(0.45, -0.1, 0), 0.0, 1.0, 1.0, RC_CONDUCT_ORTHOGONAL);
  if (G != NULL) {
    double df = rc_v3_norm(rc_v3_sub(rc_v3_load(m->centroid), rc_v3(0.5, 0, 0)));
    double dg = rc_v3_norm(rc_v3_sub(rc_v3_load(m->centroid + 3), rc_v3(0.5, 0, 0)));
    RC_CHECK_CLOSE(rc_conduct_get(G, 0, 1), 1.0 / (df + dg), 1e-13, 0.0, "non-Delaunay fallback");
    RC_CHECK(G->stats.fallback == 1, "fallback counted: %zu", G->stats.fallback);
    rc_conduct_destroy(&G);
  }
  rc_mesh_destroy(&m);
  /* k t = 0 on one side: no link */
  G = pair_mesh(&m, p, r, 0.0, 1.0, 0.0, RC_CONDUCT_ORTHOGONAL);
  if (G != NULL) {
    RC_CHECK(G->rowptr[2] == 0, "k t = 0 does not conduct: %lld entries", (long long)G->rowptr[2]);
    rc_conduct_destroy(&G);
  }
  rc_mesh_destroy(&m);
}

/* Three sheets on one edge (a fin on a plate): (Eq. T3) star-mesh. */
static void test_junction(void) {
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  const rc_vec3 apex[3] = {rc_v3(0.5, 0.7, 0), rc_v3(0.4, -0.6, 0), rc_v3(0.55, 0, 0.8)};
  for (int i = 0; i < 3; i++) { /* separate vertices: welded by position */
    uint32_t b = (uint32_t)m->nvert;
    RC_CHECK_OK(rc_mesh_add_vertex(m, rc_v3(0, 0, 0), NULL, &err));
    RC_CHECK_OK(rc_mesh_add_vertex(m, rc_v3(1, 0, 0), NULL, &err));
    RC_CHECK_OK(rc_mesh_add_vertex(m, apex[i], NULL, &err));
    RC_CHECK_OK(rc_mesh_add_facet(m, b, b + 1, b + 2, &err));
  }
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  double t[3] = {1, 1, 1}, k[3] = {1.0, 2.0, 3.0};
  rc_conduct_matrix *G = NULL;
  RC_CHECK(rc_conduct_build(&G, m, t, k, NULL, 0, NULL, NULL, &err) == RC_OK, "junction: %s",
           err.message);
  if (G != NULL) {
    double g[3], gs = 0.0;
    for (int i = 0; i < 3; i++) {
      double s = line_dist(circumcentre(m, (size_t)i)); /* acute: s > 0 */
      g[i] = k[i] * 1.0 / s;
      gs += g[i];
    }
    for (int i = 0; i < 3; i++) {
      for (int j = i + 1; j < 3; j++) {
        RC_CHECK_CLOSE(rc_conduct_get(G, (size_t)i, (size_t)j), g[i] * g[j] / gs, 1e-13, 0.0,
                       "junction star-mesh conductance");
      }
    }
    RC_CHECK(G->stats.junctions == 1 && G->stats.welded >= 2, "junction stats: %zu, %zu welds",
             G->stats.junctions, G->stats.welded);
    rc_conduct_destroy(&G);
  }
  rc_mesh_destroy(&m);
}

/* -------------------------------------------------------------- couplings */

static double longest(const rc_mesh *m, size_t f) {
  double l = 0.0;
  for (int k = 0; k < 3; k++) {
    rc_vec3 a = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k]);
    rc_vec3 b = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + (size_t)((k + 1) % 3)]);
    l = fmax(l, rc_v3_norm(rc_v3_sub(b, a)));
  }
  return l;
}

static void test_coupling_rule(void) {
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.0, 0.0, 0.0, 1.0, 1.0, 2, 2);
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.2, 0.3, 0.5, 1.2, 0.9, 3, 3);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  const double GAB = 7.0;
  rc_conduct_coupling cp = {0, 1, GAB};
  rc_conduct_matrix *G = build(m, 0.0, &cp, 1, NULL); /* no in-plane conduction */
  if (G == NULL) {
    rc_mesh_destroy(&m);
    return;
  }
  size_t a0 = m->part_first[0], a1 = m->part_first[1], b1 = m->part_first[2];
  size_t na = a1 - a0, nb = b1 - a1;
  double dist[8][18], dmin = HUGE_VAL;
  size_t nnb[8], nna[18];
  for (size_t i = 0; i < na; i++) {
    for (size_t j = 0; j < nb; j++) {
      dist[i][j] = rc_v3_norm(rc_v3_sub(rc_v3_load(m->centroid + 3 * (a0 + i)),
                                        rc_v3_load(m->centroid + 3 * (a1 + j))));
      dmin = fmin(dmin, dist[i][j]);
    }
  }
  for (size_t i = 0; i < na; i++) { /* nearest partner, lowest index on ties */
    nnb[i] = 0;
    for (size_t j = 1; j < nb; j++) {
      nnb[i] = dist[i][j] < dist[i][nnb[i]] ? j : nnb[i];
    }
  }
  for (size_t j = 0; j < nb; j++) {
    nna[j] = 0;
    for (size_t i = 1; i < na; i++) {
      nna[j] = dist[i][j] < dist[nna[j]][j] ? i : nna[j];
    }
  }
  int in[8][18];
  memset(in, 0, sizeof in);
  for (size_t i = 0; i < na; i++) {
    in[i][nnb[i]] |= dist[i][nnb[i]] <= dmin + longest(m, a0 + i);
  }
  for (size_t j = 0; j < nb; j++) {
    in[nna[j]][j] |= dist[nna[j]][j] <= dmin + longest(m, a1 + j);
  }
  double wsum = 0.0, total = 0.0, worst = 0.0;
  size_t npairs = 0;
  for (size_t i = 0; i < na; i++) {
    for (size_t j = 0; j < nb; j++) {
      wsum += in[i][j] ? m->area[a0 + i] * m->area[a1 + j] : 0.0;
      npairs += (size_t)in[i][j];
    }
  }
  for (size_t i = 0; i < na; i++) {
    for (size_t j = 0; j < nb; j++) {
      double want = in[i][j] ? GAB * m->area[a0 + i] * m->area[a1 + j] / wsum : 0.0;
      double got = rc_conduct_get(G, a0 + i, a1 + j);
      worst = fmax(worst, fabs(got - want));
      total += got;
    }
  }
  RC_CHECK(worst <= 1e-14 * GAB, "coupling pairs differ from the rule by %.3e W/K", worst);
  RC_CHECK_CLOSE(total, GAB, 1e-14, 0.0, "coupling total conductance");
  RC_CHECK(npairs == G->stats.coupling_pairs && npairs > 1 && npairs <= na + nb,
           "coupling selected %zu pairs (stats %zu)", npairs, G->stats.coupling_pairs);
  printf("coupling rule: %zu pairs of %zu x %zu facets (d_min %.4f m), total %.15g W/K\n", npairs,
         na, nb, dmin, total);
  rc_conduct_destroy(&G);
  rc_mesh_destroy(&m);
}

static void test_coupling_kdtree(void) {
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh(), *b = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.0, 0.0, 0.0, 2.0, 1.0, 30, 15);
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(b, 0.0, 0.0, 0.0, 1.5, 1.5, 25, 25);
  rc_xform r = rc_xform_rotation(rc_v3(1, 1, 0), 35.0),
           tr = rc_xform_translation(rc_v3(0.6, -0.2, 0.3));
  rc_xform x = rc_xform_compose(&tr, &r);
  RC_CHECK_OK(rc_mesh_append(m, b, &x, &err));
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  rc_conduct_coupling cp = {1, 0, 3.0};
  rc_conduct_options brute, kd;
  rc_conduct_options_default(&brute);
  rc_conduct_options_default(&kd);
  brute.brute_force_pairs = 1e12;
  kd.brute_force_pairs = 0.0;
  rc_conduct_matrix *G1 = build(m, 0.5, &cp, 1, &brute), *G2 = build(m, 0.5, &cp, 1, &kd);
  if (G1 != NULL && G2 != NULL) {
    int same = G1->rowptr[G1->n] == G2->rowptr[G2->n] &&
               G1->stats.coupling_pairs == G2->stats.coupling_pairs;
    double worst = 0.0;
    for (size_t i = 0; same && i < (size_t)G1->rowptr[G1->n]; i++) {
      same = G1->col[i] == G2->col[i];
      worst = fmax(worst, fabs(G1->val[i] - G2->val[i]) / G1->val[i]);
    }
    RC_CHECK(same && worst <= 1e-13,
             "k-d tree and brute force agree: same pattern %d, %zu vs %zu pairs, values %.2e", same,
             G1->stats.coupling_pairs, G2->stats.coupling_pairs, worst);
    printf("coupling k-d tree: %zu pairs of %zu x %zu facets, same as brute force (%.1e)\n",
           G2->stats.coupling_pairs, m->part_first[1], m->nfacet - m->part_first[1], worst);
    check_structure(G2, "coupled network");
  }
  rc_conduct_destroy(&G1);
  rc_conduct_destroy(&G2);
  rc_mesh_destroy(&b);
  rc_mesh_destroy(&m);
}

/* ------------------------------------------------------- helpers, inputs */

static void test_laplacian(void) {
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.0, 0.0, 0.0, 1.0, 0.5, 5, 3);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  rc_conduct_matrix *G = build(m, 1.3, NULL, 0, NULL);
  if (G == NULL) {
    rc_mesh_destroy(&m);
    return;
  }
  size_t n = m->nfacet, nu = 0;
  int64_t *unk = malloc(n * sizeof *unk);
  double *T = malloc(n * sizeof *T), *q = malloc(n * sizeof *q);
  for (size_t f = 0; f < n; f++) {
    /* every third facet fixed; unknowns numbered backwards */
    unk[f] = f % 3 == 1 ? -1 : 0;
    T[f] = 250.0 + 40.0 * sin(0.7 * (double)f);
  }
  for (size_t f = n; f-- > 0;) {
    if (unk[f] == 0) {
      unk[f] = (int64_t)nu++;
    }
  }
  int64_t *rp = NULL, *col = NULL;
  RC_CHECK(rc_conduct_pattern(G, unk, nu, &rp, &col, &err) == RC_OK, "pattern: %s", err.message);
  if (rp != NULL) {
    double *val = calloc((size_t)rp[nu], sizeof *val);
    RC_CHECK(rc_conduct_add_laplacian(G, unk, nu, -1.0, rp, col, val, &err) == RC_OK,
             "laplacian: %s", err.message);
    rc_conduct_flow(G, T, q);
    double worst = 0.0;
    for (size_t f = 0; f < n; f++) {
      if (unk[f] < 0) {
        continue;
      }
      /* q_f = sum_j J_ij T_j + sum_{g fixed} G_fg T_g with J = -L (unknowns) */
      double s = 0.0;
      size_t i = (size_t)unk[f];
      for (int64_t p = rp[i]; p < rp[i + 1]; p++) {
        for (size_t g = 0; g < n; g++) {
          if (unk[g] == col[p]) {
            s += val[p] * T[g];
          }
        }
      }
      for (size_t g = 0; g < n; g++) {
        if (unk[g] < 0) {
          s += rc_conduct_get(G, f, g) * T[g];
        }
      }
      /* rounding scale: sum_g G_fg |T| */
      double mag = 0.0;
      for (int64_t p = G->rowptr[f]; p < G->rowptr[f + 1]; p++) {
        mag += G->val[p] * 300.0;
      }
      worst = fmax(worst, fabs(s - q[f]) / mag);
    }
    RC_CHECK(worst <= 1e-14, "Laplacian on the unknowns reproduces the flows: %.3e relative",
             worst);
    /* a pattern without the links: the helper names the missing entry */
    int64_t diag_rp[64], diag_col[64];
    for (size_t i = 0; i <= nu && i < 64; i++) {
      diag_rp[i] = (int64_t)i;
      diag_col[i < 63 ? i : 63] = (int64_t)i;
    }
    rc_error_clear(&err);
    RC_CHECK(nu < 64 &&
                 rc_conduct_add_laplacian(G, unk, nu, -1.0, diag_rp, diag_col, val, &err) ==
                     RC_ERR_INPUT &&
                 strstr(err.message, "not in the CSR pattern"),
             "missing pattern entry: %s", err.message);
    free(val);
  }
  free(rp);
  free(col);
  free(unk);
  free(T);
  free(q);
  rc_conduct_destroy(&G);
  rc_mesh_destroy(&m);
}

static void test_inputs(void) {
  rc_error err;
  rc_mesh *m = new_mesh();
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.0, 0.0, 0.0, 1.0, 1.0, 2, 1);
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  grid(m, 0.0, 0.0, 1.0, 1.0, 1.0, 2, 1);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  const char *names[] = {"bus", "plate"};
  double t[8], k[8], rho[8], c[8], cap[8];
  for (int f = 0; f < 8; f++) {
    t[f] = 0.002;
    k[f] = 150.0;
    rho[f] = 2700.0;
    c[f] = 900.0;
  }
  rc_conduct_matrix *G = NULL;
  k[6] = -1.0; /* facet 2 of part 'plate' */
  rc_error_clear(&err);
  rc_status st = rc_conduct_build(&G, m, t, k, NULL, 0, names, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && G == NULL && strstr(err.message, "facet 2 of part 'plate'") &&
               strstr(err.message, "conductivity -1"),
           "negative conductivity: %s", err.message);
  k[6] = 150.0;
  t[1] = -0.5;
  rc_error_clear(&err);
  st = rc_conduct_build(&G, m, t, k, NULL, 0, names, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "facet 1 of part 'bus'") &&
               strstr(err.message, "thickness -0.5"),
           "negative thickness: %s", err.message);
  t[1] = (double)NAN;
  rc_error_clear(&err);
  st = rc_conduct_build(&G, m, t, k, NULL, 0, NULL, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "facet 1 of part 0"), "NaN thickness: %s",
           err.message);
  t[1] = 0.002;
  rc_conduct_coupling cp = {0, 1, -2.0};
  rc_error_clear(&err);
  st = rc_conduct_build(&G, m, t, k, &cp, 1, names, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "coupling 0") &&
               strstr(err.message, "'bus' and 'plate'") && strstr(err.message, "-2"),
           "negative coupling: %s", err.message);
  cp.conductance = 1.0;
  cp.part_b = 7;
  rc_error_clear(&err);
  st = rc_conduct_build(&G, m, t, k, &cp, 1, names, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "part 7") && strstr(err.message, "2 parts"),
           "unknown part: %s", err.message);
  cp.part_b = 0;
  rc_error_clear(&err);
  st = rc_conduct_build(&G, m, t, k, &cp, 1, names, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "to itself"), "self coupling: %s",
           err.message);
  /* capacitances (Eq. T5) */
  rc_error_clear(&err);
  st = rc_conduct_capacitance(m, t, rho, c, names, cap, &err);
  RC_CHECK(st == RC_OK, "capacitance: %s", err.message);
  for (int f = 0; f < 8; f++) {
    RC_CHECK_CLOSE(cap[f], 2700.0 * 900.0 * 0.002 * 0.25, 1e-14, 0.0, "C = rho c t A");
  }
  c[3] = -900.0;
  rc_error_clear(&err);
  st = rc_conduct_capacitance(m, t, rho, c, names, cap, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "facet 3 of part 'bus'") &&
               strstr(err.message, "specific heat -900"),
           "negative specific heat: %s", err.message);
  c[3] = 900.0;
  rho[5] = -1.0;
  rc_error_clear(&err);
  st = rc_conduct_capacitance(m, t, rho, c, names, cap, &err);
  RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "facet 1 of part 'plate'") &&
               strstr(err.message, "density -1"),
           "negative density: %s", err.message);
  rc_mesh_destroy(&m);
}

int main(void) {
  test_rect(0.1, 0.1);
  test_rect(0.2, 0.1);
  test_rect(0.1, 0.2);
  test_equilateral();
  test_trapezoids();
  test_seams();
  test_pairs();
  test_junction();
  test_coupling_rule();
  test_coupling_kdtree();
  test_laplacian();
  test_inputs();
  return rc_test_summary("thermal_conduct");
}
