/*
 * rc_tess_flat.c -- the flat primitives of the tessellator (rc_tess_priv.h):
 * rectangles and boxes as regular grids (a box numbers only its surface
 * lattice points, so faces share their edge vertices), and planar simple
 * polygons, checked (distinct points, not collinear, planar, non-zero net
 * area, no crossing edges) and ear-clipped in their plane's 2D coordinates.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "rc_tess_priv.h"

/* ------------------------------------------------------------------------ */
/* Rectangle and box                                                         */

/* Two facets (v00, v10, v11), (v00, v11, v01) of a grid cell, CCW seen from
 * the side where axis1 x axis2 points. */
static rc_status add_cell(rc_mesh *m, uint32_t v00, uint32_t v10, uint32_t v11, uint32_t v01,
                          rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_mesh_add_facet(m, v00, v10, v11, err));
  RC_TRY(rc_mesh_add_facet(m, v00, v11, v01, err));
cleanup:
  return status;
}

/* Rectangle a x b centred in the xy-plane, front +z, grid nu x nv:
 * vertex (i, j) at (a (i/nu - 1/2), b (j/nv - 1/2), 0). */
rc_status rc_mesh_tess_rectangle(rc_mesh *m, const rc_scene_primitive *p,
                                 const rc_mesh_tess_resolution *res, rc_error *err) {
  rc_status status = RC_OK;
  size_t nu = (size_t)res->divisions[0], nv = (size_t)res->divisions[1];
  RC_TRY(rc_mesh_reserve(m, (nu + 1) * (nv + 1), 2 * nu * nv, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t j = 0; j <= nv; j++) {
    for (size_t i = 0; i <= nu; i++) {
      double x = p->size[0] * ((double)i / (double)nu - 0.5);
      double y = p->size[1] * ((double)j / (double)nv - 0.5);
      RC_TRY(rc_mesh_tess_add_local(m, p, rc_v3(x, y, 0.0), err));
    }
  }
  for (size_t j = 0; j < nv; j++) {
    for (size_t i = 0; i < nu; i++) {
      uint32_t v00 = base + (uint32_t)(j * (nu + 1) + i);
      uint32_t v01 = v00 + (uint32_t)(nu + 1);
      RC_TRY(add_cell(m, v00, v00 + 1, v01 + 1, v01, err));
    }
  }
cleanup:
  return status;
}

/* Index of the surface lattice point (i, j, k) of an n[0] x n[1] x n[2] box
 * grid: the bottom layer k = 0 row by row, then each middle layer's
 * perimeter anticlockwise from (0, 0), then the top layer row by row. */
static size_t box_vid(size_t i, size_t j, size_t k, const size_t n[3]) {
  size_t nx = n[0], ny = n[1], nz = n[2];
  size_t nxy = (nx + 1) * (ny + 1), per = 2 * (nx + ny);
  if (k == 0) {
    return j * (nx + 1) + i;
  }
  if (k == nz) {
    return nxy + (nz - 1) * per + j * (nx + 1) + i;
  }
  size_t q;
  if (j == 0) {
    q = i;
  } else if (i == nx) {
    q = nx + j;
  } else if (j == ny) {
    q = nx + ny + (nx - i);
  } else {
    q = 2 * nx + ny + (ny - j);
  }
  return nxy + (k - 1) * per + q;
}

/* Inverse of the perimeter numbering of box_vid. */
static void box_perimeter(size_t q, size_t nx, size_t ny, size_t *i, size_t *j) {
  if (q <= nx) {
    *i = q;
    *j = 0;
  } else if (q <= nx + ny) {
    *i = nx;
    *j = q - nx;
  } else if (q <= 2 * nx + ny) {
    *i = nx - (q - nx - ny);
    *j = ny;
  } else {
    *i = 0;
    *j = ny - (q - 2 * nx - ny);
  }
}

/* Box a x b x c centred at the origin, outward, faces gridded by
 * (nx, ny, nz); lattice point (i, j, k) at (a (i/nx - 1/2), ...). */
rc_status rc_mesh_tess_box(rc_mesh *m, const rc_scene_primitive *p,
                           const rc_mesh_tess_resolution *res, rc_error *err) {
  rc_status status = RC_OK;
  size_t n[3] = {(size_t)res->divisions[0], (size_t)res->divisions[1], (size_t)res->divisions[2]};
  size_t nxy = (n[0] + 1) * (n[1] + 1), per = 2 * (n[0] + n[1]);
  size_t nvert = 2 * nxy + (n[2] - 1) * per;
  size_t nfacet = 4 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0]);
  RC_TRY(rc_mesh_reserve(m, nvert, nfacet, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t v = 0; v < nvert; v++) {
    size_t ijk[3];
    if (v < nxy) {
      ijk[0] = v % (n[0] + 1);
      ijk[1] = v / (n[0] + 1);
      ijk[2] = 0;
    } else if (v < nxy + (n[2] - 1) * per) {
      box_perimeter((v - nxy) % per, n[0], n[1], &ijk[0], &ijk[1]);
      ijk[2] = 1 + (v - nxy) / per;
    } else {
      size_t w = v - nxy - (n[2] - 1) * per;
      ijk[0] = w % (n[0] + 1);
      ijk[1] = w / (n[0] + 1);
      ijk[2] = n[2];
    }
    double c[3];
    for (int d = 0; d < 3; d++) {
      c[d] = p->size[d] * ((double)ijk[d] / (double)n[d] - 0.5);
    }
    RC_TRY(rc_mesh_tess_add_local(m, p, rc_v3(c[0], c[1], c[2]), err));
  }
  /* faces: fixed axis and side, and two in-face axes d1, d2 with
   * e_d1 x e_d2 = outward normal */
  static const int face[6][4] = {
      {2, 1, 0, 1}, /* +z: x, y */
      {2, 0, 1, 0}, /* -z: y, x */
      {0, 1, 1, 2}, /* +x: y, z */
      {0, 0, 2, 1}, /* -x: z, y */
      {1, 1, 2, 0}, /* +y: z, x */
      {1, 0, 0, 2}, /* -y: x, z */
  };
  for (int f = 0; f < 6; f++) {
    int ax = face[f][0], d1 = face[f][2], d2 = face[f][3];
    size_t idx[3];
    idx[ax] = face[f][1] ? n[ax] : 0;
    for (size_t b = 0; b < n[d2]; b++) {
      for (size_t a = 0; a < n[d1]; a++) {
        uint32_t v[4];
        static const int da[4] = {0, 1, 1, 0}, db[4] = {0, 0, 1, 1};
        for (int c = 0; c < 4; c++) {
          idx[d1] = a + (size_t)da[c];
          idx[d2] = b + (size_t)db[c];
          v[c] = base + (uint32_t)box_vid(idx[0], idx[1], idx[2], n);
        }
        RC_TRY(add_cell(m, v[0], v[1], v[2], v[3], err));
      }
    }
  }
cleanup:
  return status;
}

/* ------------------------------------------------------------------------ */
/* Polygon                                                                   */

static rc_vec3 poly_pt(const rc_scene_primitive *p, size_t i) {
  return rc_v3_load(p->points + 3 * i);
}

/* Largest point-to-point distance of the polygon's points. */
double rc_mesh_tess_poly_diameter(const rc_scene_primitive *p) {
  double d2 = 0.0;
  for (size_t i = 0; i < p->npoints; i++) {
    for (size_t j = i + 1; j < p->npoints; j++) {
      rc_vec3 d = rc_v3_sub(poly_pt(p, i), poly_pt(p, j));
      double s = rc_v3_dot(d, d);
      d2 = s > d2 ? s : d2;
    }
  }
  return sqrt(d2);
}

/* Drop points within tol of the previously kept one, then trailing kept
 * points within tol of the first (a repeated closing point).  Returns the
 * number of distinct points; keep (may be NULL) receives their indices. */
size_t rc_mesh_tess_poly_clean(const rc_scene_primitive *p, double tol, size_t *keep) {
  size_t kept = 0, trail = 0, last = 0;
  for (size_t i = 0; i < p->npoints; i++) {
    if (kept > 0 && rc_v3_norm(rc_v3_sub(poly_pt(p, i), poly_pt(p, last))) <= tol) {
      continue;
    }
    if (kept > 0 && rc_v3_norm(rc_v3_sub(poly_pt(p, i), poly_pt(p, 0))) <= tol) {
      trail++;
    } else {
      trail = 0;
    }
    if (keep) {
      keep[kept] = i;
    }
    last = i;
    kept++;
  }
  return kept - trail;
}

/* Twice the signed area of the 2D triangle (a, b, c). */
static double orient2(const double *a, const double *b, const double *c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* orient2(a, b, c) is |b - a| times the signed distance of c from the line
 * a -> b (positive on its left); these compare that distance with tol, so
 * that every tolerance of the polygon is the one length tol, whatever the
 * lengths of its edges (a convex 10 000-gon has triangles of consecutive
 * points far below tol x D, but its vertices stand well clear of tol). */
static int left_of(const double *a, const double *b, const double *c, double tol) {
  return orient2(a, b, c) > tol * hypot(b[0] - a[0], b[1] - a[1]);
}

static int not_right_of(const double *a, const double *b, const double *c, double tol) {
  return orient2(a, b, c) >= -tol * hypot(b[0] - a[0], b[1] - a[1]);
}

/* c on the segment [a, b], given that the three are collinear. */
static int on_segment(const double *a, const double *b, const double *c) {
  return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
         c[1] <= fmax(a[1], b[1]);
}

/* Closed segments [a, b] and [c, d] share a point. */
static int segments_meet(const double *a, const double *b, const double *c, const double *d) {
  double d1 = orient2(c, d, a), d2 = orient2(c, d, b), d3 = orient2(a, b, c), d4 = orient2(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return 1;
  }
  return (d1 == 0 && on_segment(c, d, a)) || (d2 == 0 && on_segment(c, d, b)) ||
         (d3 == 0 && on_segment(a, b, c)) || (d4 == 0 && on_segment(a, b, d));
}

/* Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations
 * (A' = J^T A J, Numerical Recipes 11.1): on return a is diagonal (the
 * eigenvalues) and the columns of v are the unit eigenvectors. */
static void sym3_eigen(double a[3][3], double v[3][3]) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      v[i][j] = i == j ? 1.0 : 0.0;
    }
  }
  for (int sweep = 0; sweep < 64; sweep++) {
    if (a[0][1] == 0.0 && a[0][2] == 0.0 && a[1][2] == 0.0) {
      break;
    }
    for (int p = 0; p < 2; p++) {
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0.0) {
          continue;
        }
        double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        double t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; k++) {
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
        a[p][q] = a[q][p] = 0.0;
      }
    }
  }
}

/* Simplicity of the polygon's n points xy (2D, in its plane; keep: their
 * indices among the given points): consecutive edges must not fold back,
 * others must not meet (RC_ERR_INPUT naming the edges). */
static rc_status poly_check_simple(const rc_scene_primitive *p, const double *xy,
                                   const size_t *keep, size_t n, double tol, rc_error *err) {
  rc_status status = RC_OK;
  for (size_t i = 0; i < n; i++) {
    size_t i1 = (i + 1) % n, i2 = (i + 2) % n;
    const double *a = xy + 2 * i, *b = xy + 2 * i1, *cc = xy + 2 * i2;
    if (!left_of(a, b, cc, tol) && not_right_of(a, b, cc, tol) &&
        (a[0] - b[0]) * (cc[0] - b[0]) + (a[1] - b[1]) * (cc[1] - b[1]) > 0.0) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line,
              "polygon is self-intersecting: edges %zu-%zu and %zu-%zu overlap", keep[i] + 1,
              keep[i1] + 1, keep[i1] + 1, keep[i2] + 1);
    }
    for (size_t j = i + 2; j < n; j++) {
      if ((j + 1) % n == i) {
        continue; /* adjacent through the closing edge */
      }
      size_t j1 = (j + 1) % n;
      if (segments_meet(a, b, xy + 2 * j, xy + 2 * j1)) {
        RC_FAIL(RC_ERR_INPUT, p->file, p->line,
                "polygon is self-intersecting: edges %zu-%zu and %zu-%zu cross", keep[i] + 1,
                keep[i1] + 1, keep[j] + 1, keep[j1] + 1);
      }
    }
  }
cleanup:
  return status;
}

/* Planar simple polygon, front by the right-hand rule of the point order.
 * Checks (RC_ERR_INPUT, tolerances RC_TESS_POLYGON_REL_TOL x diameter D):
 * >= 3 distinct points; not collinear (distance from the principal axis of
 * the points); planar (distance from the least-squares plane: through the
 * centroid, normal = eigenvector of the smallest eigenvalue of the
 * covariance matrix); non-zero net area (Newell's vector area
 * 1/2 sum p_i x p_(i+1), whose direction gives the front); no two edges
 * meeting except consecutive ones at their shared point (nor folding back
 * onto each other).  Then ear clipping in the plane's 2D coordinates
 * (n - 2 triangles of the original points); collinear consecutive points
 * are kept as vertices and never become the tip of a degenerate ear.  A
 * point within tol = RC_TESS_POLYGON_REL_TOL x D of a line counts as on it
 * (left_of, not_right_of).  At most RC_TESS_POLYGON_MAX_POINTS points: the
 * diameter, the crossing test and the ear clipping are quadratic. */
rc_status rc_mesh_tess_polygon(rc_mesh *m, const rc_scene_primitive *p, rc_error *err) {
  rc_status status = RC_OK;
  size_t *keep = NULL;
  double *xy = NULL;
  size_t *next = NULL, *prv = NULL;
  size_t np = p->npoints;
  double D = rc_mesh_tess_poly_diameter(p), tol = RC_TESS_POLYGON_REL_TOL * D;
  keep = rc_malloc((np ? np : 1) * sizeof *keep);
  RC_CHECK_ALLOC(keep, np * sizeof *keep);
  size_t n = rc_mesh_tess_poly_clean(p, tol, keep);
  if (n < 3 || D == 0.0) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon needs at least 3 distinct points, got %zu (of %zu given)",
            D == 0.0 && n > 0 ? 1 : n, np);
  }
  /* centroid and covariance */
  rc_vec3 c = rc_v3(0, 0, 0);
  for (size_t i = 0; i < n; i++) {
    c = rc_v3_add(c, poly_pt(p, keep[i]));
  }
  c = rc_v3_scale(c, 1.0 / (double)n);
  double cov[3][3] = {{0}}, ev[3][3];
  for (size_t i = 0; i < n; i++) {
    rc_vec3 d = rc_v3_sub(poly_pt(p, keep[i]), c);
    double dv[3] = {d.x, d.y, d.z};
    for (int a = 0; a < 3; a++) {
      for (int b = 0; b < 3; b++) {
        cov[a][b] += dv[a] * dv[b];
      }
    }
  }
  sym3_eigen(cov, ev);
  int big = 0, small = 0;
  for (int a = 1; a < 3; a++) {
    big = cov[a][a] > cov[big][big] ? a : big;
    small = cov[a][a] < cov[small][small] ? a : small;
  }
  if (big == small) {
    small = (big + 1) % 3;
  }
  rc_vec3 e1 = rc_v3_normalize(rc_v3(ev[0][big], ev[1][big], ev[2][big]));
  rc_vec3 e3 = rc_v3_normalize(rc_v3(ev[0][small], ev[1][small], ev[2][small]));
  double dline = 0.0, dplane = 0.0;
  size_t worst = 0;
  for (size_t i = 0; i < n; i++) {
    rc_vec3 d = rc_v3_sub(poly_pt(p, keep[i]), c);
    double dl = rc_v3_norm(rc_v3_sub(d, rc_v3_scale(e1, rc_v3_dot(d, e1))));
    double dp = fabs(rc_v3_dot(d, e3));
    dline = dl > dline ? dl : dline;
    if (dp > dplane) {
      dplane = dp;
      worst = keep[i];
    }
  }
  if (dline <= tol) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon has zero area: its %zu distinct points are collinear (all within %.3g m of "
            "a line)",
            n, dline);
  }
  if (dplane > tol) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon is not planar: point %zu is %.3g m from the best-fit plane of the points "
            "(tolerance %.3g m = %g x diameter %.3g m)",
            worst + 1, dplane, tol, RC_TESS_POLYGON_REL_TOL, D);
  }
  /* Newell's vector area: its sign along e3 gives the front */
  rc_vec3 newell = rc_v3(0, 0, 0);
  for (size_t i = 0; i < n; i++) {
    rc_vec3 a = rc_v3_sub(poly_pt(p, keep[i]), c), b = rc_v3_sub(poly_pt(p, keep[(i + 1) % n]), c);
    newell = rc_v3_add(newell, rc_v3_cross(a, b));
  }
  double area = 0.5 * rc_v3_dot(newell, e3);
  if (fabs(area) <= RC_TESS_POLYGON_REL_TOL * D * D) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon is self-intersecting: its net area is %.3g m^2 (diameter %.3g m)", area, D);
  }
  if (area < 0.0) {
    e3 = rc_v3_scale(e3, -1.0);
  }
  rc_vec3 e2 = rc_v3_cross(e3, e1); /* (e1, e2) anticlockwise seen from the front */
  xy = rc_malloc(2 * n * sizeof *xy);
  RC_CHECK_ALLOC(xy, 2 * n * sizeof *xy);
  for (size_t i = 0; i < n; i++) {
    rc_vec3 d = rc_v3_sub(poly_pt(p, keep[i]), c);
    xy[2 * i] = rc_v3_dot(d, e1);
    xy[2 * i + 1] = rc_v3_dot(d, e2);
  }
  RC_TRY(poly_check_simple(p, xy, keep, n, tol, err));
  /* ear clipping on a circular doubly linked list */
  next = rc_malloc(2 * n * sizeof *next);
  RC_CHECK_ALLOC(next, 2 * n * sizeof *next);
  prv = next + n;
  for (size_t i = 0; i < n; i++) {
    next[i] = (i + 1) % n;
    prv[i] = (i + n - 1) % n;
  }
  RC_TRY(rc_mesh_reserve(m, n, n - 2, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t i = 0; i < n; i++) {
    RC_TRY(rc_mesh_tess_add_local(m, p, poly_pt(p, keep[i]), err));
  }
  size_t left = n, cur = 0, misses = 0;
  while (left > 3) {
    size_t a = prv[cur], b = next[cur];
    const double *pa = xy + 2 * a, *pc = xy + 2 * cur, *pb = xy + 2 * b;
    /* an ear: strictly convex (cur farther than tol from the line a b), and
     * no other remaining vertex inside it or on its boundary (within tol) */
    int ear = left_of(pb, pa, pc, tol);
    for (size_t k = next[b]; ear && k != a; k = next[k]) {
      const double *pk = xy + 2 * k;
      if (not_right_of(pa, pc, pk, tol) && not_right_of(pc, pb, pk, tol) &&
          not_right_of(pb, pa, pk, tol)) {
        ear = 0;
      }
    }
    if (ear) {
      RC_TRY(
          rc_mesh_add_facet(m, base + (uint32_t)a, base + (uint32_t)cur, base + (uint32_t)b, err));
      next[a] = b;
      prv[b] = a;
      left--;
      misses = 0;
      cur = b;
    } else {
      cur = next[cur];
      if (++misses > left) {
        RC_FAIL(RC_ERR_INPUT, p->file, p->line,
                "polygon could not be triangulated: ear clipping found no ear among %zu "
                "remaining points (self-intersecting or degenerate polygon)",
                left);
      }
    }
  }
  RC_TRY(rc_mesh_add_facet(m, base + (uint32_t)prv[cur], base + (uint32_t)cur,
                           base + (uint32_t)next[cur], err));
cleanup:
  rc_free(keep);
  rc_free(xy);
  rc_free(next);
  return status;
}
