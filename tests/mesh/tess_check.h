/*
 * tess_check.h -- the geometric checks shared by the tessellation tests
 * (test_tessellate.c, test_tess_input.c), header-only because each test
 * program counts its own checks (rc_test.h): primitives built directly as
 * rc_scene_primitive structs, every mesh checked against geometry computed here
 * (vertices on the implicit surface, facet normals against the analytic
 * front normal at the centroid, edge pairing for watertightness, areas),
 * with the identity transform and with a rotation + translation (vertices
 * mapped back by R^T (v - t)).
 */
#ifndef TESS_CHECK_H
#define TESS_CHECK_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "rc_test.h"
#include "mesh/rc_mesh.h"
#include "mesh/rc_tess.h"

#define TEST_FILE "scene-test.xml"
/* Vertices must lie on the analytic surface to this relative accuracy. */
#define SURFACE_REL_TOL 1e-12
/* Flat faces: facet normal vs face normal, 1 - dot below this. */
#define FLAT_TOL 1e-12
/* The whole program must finish within this many seconds. */
#define TIME_LIMIT_S 5.0

static inline double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline rc_scene_primitive prim(rc_scene_prim_kind kind, long line) {
  rc_scene_primitive p;
  memset(&p, 0, sizeof p);
  p.kind = kind;
  p.line = line;
  p.file = TEST_FILE;
  p.max_edge = 0.1;
  p.scale = 1.0;
  p.xform = rc_xform_identity();
  return p;
}

/* A rotation by 37 degrees about (1, 2, 3) followed by a translation. */
static inline rc_xform test_xform(void) {
  rc_xform r = rc_xform_rotation(rc_v3(1, 2, 3), 37.0);
  rc_xform t = rc_xform_translation(rc_v3(0.5, -1.0, 2.0));
  return rc_xform_compose(&t, &r);
}

static rc_vec3 to_local(const rc_xform *x, rc_vec3 v) {
  rc_vec3 d = rc_v3_sub(v, x->t);
  return rc_v3(x->r[0][0] * d.x + x->r[1][0] * d.y + x->r[2][0] * d.z,
               x->r[0][1] * d.x + x->r[1][1] * d.y + x->r[2][1] * d.z,
               x->r[0][2] * d.x + x->r[1][2] * d.y + x->r[2][2] * d.z);
}

/* Tessellate one primitive into a fresh mesh; checks success and that
 * rc_mesh_tess_count predicted the facet count. NULL on failure. */
static inline rc_mesh *tess_one(const char *name, const rc_scene_primitive *p) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_mesh_create(&m, 0, &err);
  RC_CHECK(st == RC_OK, "%s: mesh create", name);
  if (st != RC_OK) {
    return NULL;
  }
  st = rc_mesh_tess_primitive(m, p, &err);
  RC_CHECK(st == RC_OK, "%s: rc_mesh_tess_primitive failed: %s", name, err.message);
  if (st != RC_OK) {
    rc_mesh_destroy(&m);
    return NULL;
  }
  double want = rc_mesh_tess_count(p);
  RC_CHECK((double)m->nfacet == want, "%s: produced %zu facets, rc_mesh_tess_count said %.17g",
           name, m->nfacet, want);
  return m;
}

static inline double rho(rc_vec3 v) {
  return sqrt(v.x * v.x + v.y * v.y);
}

/* Distance outside the interval [lo, hi]. */
static inline double outside(double x, double lo, double hi) {
  return x < lo ? lo - x : (x > hi ? x - hi : 0.0);
}

static inline double min2(double a, double b) {
  return a < b ? a : b;
}

/* Prism support function: max over the side faces of (x, y) . n_m minus
 * the apothem; 0 on the side faces, < 0 inside. */
static inline double prism_support(const rc_scene_primitive *p, rc_vec3 v) {
  double s = -HUGE_VAL;
  for (int m = 0; m < p->nsides; m++) {
    double a = (2.0 * m + 1.0) * RC_PI / p->nsides;
    double d = v.x * cos(a) + v.y * sin(a);
    s = d > s ? d : s;
  }
  return s - p->radius * cos(RC_PI / p->nsides);
}

static rc_vec3 g_poly_normal; /* expected front of the polygon under test */

/* Distance of a local vertex from the primitive's surface (all pieces). */
static inline double surface_residual(const rc_scene_primitive *p, rc_vec3 v) {
  double R = p->radius, L = p->length, r = rho(v);
  switch (p->kind) {
  case RC_PRIM_RECTANGLE:
    return fabs(v.z) + outside(v.x, -0.5 * p->size[0], 0.5 * p->size[0]) +
           outside(v.y, -0.5 * p->size[1], 0.5 * p->size[1]);
  case RC_PRIM_DISK:
    return fabs(v.z) + outside(r, p->inner_radius, R);
  case RC_PRIM_BOX: {
    double s = -HUGE_VAL, c[3] = {v.x, v.y, v.z};
    for (int d = 0; d < 3; d++) {
      double e = fabs(c[d]) - 0.5 * p->size[d];
      s = e > s ? e : s;
    }
    return fabs(s);
  }
  case RC_PRIM_CYLINDER: {
    double d = fabs(r - R) + outside(v.z, 0, L);
    if (p->caps & RC_CAPS_BOTTOM) {
      d = min2(d, fabs(v.z) + outside(r, 0, R));
    }
    if (p->caps & RC_CAPS_TOP) {
      d = min2(d, fabs(v.z - L) + outside(r, 0, R));
    }
    return d;
  }
  case RC_PRIM_CONE: {
    double r1 = p->radius, r2 = p->top_radius;
    double d = fabs(r - (r1 + (r2 - r1) * v.z / L)) + outside(v.z, 0, L);
    if (p->caps & RC_CAPS_BOTTOM) {
      d = min2(d, fabs(v.z) + outside(r, 0, r1));
    }
    if (p->caps & RC_CAPS_TOP) {
      d = min2(d, fabs(v.z - L) + outside(r, 0, r2));
    }
    return d;
  }
  case RC_PRIM_PRISM: {
    double s = prism_support(p, v);
    double d = fabs(s) + outside(v.z, 0, L);
    if (p->caps & RC_CAPS_BOTTOM) {
      d = min2(d, fabs(v.z) + (s > 0 ? s : 0));
    }
    if (p->caps & RC_CAPS_TOP) {
      d = min2(d, fabs(v.z - L) + (s > 0 ? s : 0));
    }
    return d;
  }
  case RC_PRIM_SPHERE:
    return fabs(rc_v3_norm(v) - R);
  case RC_PRIM_PARABOLOID: {
    double f = p->focal_length;
    return fabs(v.z - r * r / (4.0 * f)) + outside(r, 0, 0.5 * p->diameter);
  }
  case RC_PRIM_POLYGON:
    return fabs(rc_v3_dot(rc_v3_sub(v, rc_v3_load(p->points)), g_poly_normal));
  default:
    return HUGE_VAL;
  }
}

/* Analytic front (outward) normal at the facet's centroid c; *flat = 1 when
 * the facet lies on a plane face, whose normal it must then equal. */
static rc_vec3 expected_normal(const rc_scene_primitive *p, const rc_vec3 v[3], int *flat) {
  rc_vec3 c = rc_v3_scale(rc_v3_add(rc_v3_add(v[0], v[1]), v[2]), 1.0 / 3.0);
  double L = p->length;
  double zt = 1e-9 * (L > 0 ? L : 1.0); /* cap planes, after the inverse transform */
  int bottom = fabs(v[0].z) < zt && fabs(v[1].z) < zt && fabs(v[2].z) < zt;
  int top = fabs(v[0].z - L) < zt && fabs(v[1].z - L) < zt && fabs(v[2].z - L) < zt;
  *flat = 1;
  switch (p->kind) {
  case RC_PRIM_RECTANGLE:
  case RC_PRIM_DISK:
    return rc_v3(0, 0, 1);
  case RC_PRIM_POLYGON:
    return g_poly_normal;
  case RC_PRIM_BOX: {
    double cc[3] = {c.x, c.y, c.z}, best = -1.0, n[3] = {0, 0, 0};
    int bd = 0;
    for (int d = 0; d < 3; d++) {
      double q = fabs(cc[d]) / (0.5 * p->size[d]);
      if (q > best) {
        best = q;
        bd = d;
      }
    }
    n[bd] = cc[bd] > 0 ? 1.0 : -1.0;
    return rc_v3(n[0], n[1], n[2]);
  }
  case RC_PRIM_CYLINDER:
  case RC_PRIM_CONE:
  case RC_PRIM_PRISM:
    if (bottom) {
      return rc_v3(0, 0, -1);
    }
    if (top) {
      return rc_v3(0, 0, 1);
    }
    if (p->kind == RC_PRIM_CYLINDER) {
      *flat = 0;
      return rc_v3(c.x, c.y, 0);
    }
    if (p->kind == RC_PRIM_CONE) {
      /* gradient of rho - r(z), r(z) = r1 + (r2 - r1) z / L: (L rho_hat, r1 - r2) */
      double rr = rho(c);
      *flat = 0;
      return rc_v3(L * c.x / rr, L * c.y / rr, p->radius - p->top_radius);
    } else {
      double w = 2.0 * RC_PI / p->nsides, ang = atan2(c.y, c.x);
      if (ang < 0) {
        ang += 2.0 * RC_PI;
      }
      double a = (floor(ang / w) + 0.5) * w;
      return rc_v3(cos(a), sin(a), 0);
    }
  case RC_PRIM_SPHERE:
    *flat = 0;
    return c;
  case RC_PRIM_PARABOLOID:
    /* gradient of z - rho^2 / (4 f) */
    *flat = 0;
    return rc_v3(-c.x / (2.0 * p->focal_length), -c.y / (2.0 * p->focal_length), 1.0);
  default:
    *flat = 0;
    return rc_v3(0, 0, 0);
  }
}

static inline int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : (x > y ? 1 : 0);
}

/* Watertight: every directed edge occurs exactly once and its reverse
 * occurs too, i.e. each edge is shared by exactly two facets traversed in
 * opposite directions. Returns the number of offending directed edges. */
static inline size_t edge_defects(const rc_mesh *m) {
  size_t ne = 3 * m->nfacet, bad = 0;
  uint64_t *e = malloc((ne ? ne : 1) * sizeof *e);
  if (e == NULL) {
    return (size_t)-1;
  }
  for (size_t f = 0; f < m->nfacet; f++) {
    for (int k = 0; k < 3; k++) {
      uint64_t a = m->tri[3 * f + (size_t)k], b = m->tri[3 * f + (size_t)((k + 1) % 3)];
      e[3 * f + (size_t)k] = (a << 32) | b;
      if (a == b) {
        bad++;
      }
    }
  }
  qsort(e, ne, sizeof *e, cmp_u64);
  for (size_t i = 0; i < ne; i++) {
    if (i + 1 < ne && e[i + 1] == e[i]) {
      bad++;
      continue;
    }
    uint64_t rev = (e[i] << 32) | (e[i] >> 32);
    if (bsearch(&rev, e, ne, sizeof *e, cmp_u64) == NULL) {
      bad++;
    }
  }
  free(e);
  return bad;
}

/* Geometry checks of one primitive: count, vertices on the surface,
 * orientation of every facet, watertightness (when expected); returns the
 * total facet area computed here from the vertices (NAN on failure). */
static inline double check_geometry(const char *name, const rc_scene_primitive *p, int closed,
                                    double scale_len) {
  rc_mesh *m = tess_one(name, p);
  if (m == NULL) {
    return NAN;
  }
  rc_vec3 *loc = malloc((m->nvert ? m->nvert : 1) * sizeof *loc);
  RC_CHECK(loc != NULL, "%s: malloc", name);
  if (loc == NULL) {
    rc_mesh_destroy(&m);
    return NAN;
  }
  double worst = 0.0;
  size_t worst_v = 0;
  for (size_t i = 0; i < m->nvert; i++) {
    loc[i] = to_local(&p->xform, rc_v3_load(m->vert + 3 * i));
    double d = surface_residual(p, loc[i]);
    if (!(d <= worst)) {
      worst = d;
      worst_v = i;
    }
  }
  RC_CHECK(worst <= SURFACE_REL_TOL * scale_len,
           "%s: vertex %zu is %.3g m off the surface (tol %.3g)", name, worst_v, worst,
           SURFACE_REL_TOL * scale_len);
  size_t wrong = 0, notflat = 0, first_wrong = 0;
  double area = 0.0, worst_dot = 1.0;
  for (size_t f = 0; f < m->nfacet; f++) {
    rc_vec3 v[3];
    for (int k = 0; k < 3; k++) {
      v[k] = loc[m->tri[3 * f + (size_t)k]];
    }
    rc_vec3 cr = rc_v3_cross(rc_v3_sub(v[1], v[0]), rc_v3_sub(v[2], v[0]));
    area += 0.5 * rc_v3_norm(cr);
    int flat;
    rc_vec3 want = rc_v3_normalize(expected_normal(p, v, &flat));
    double dot = rc_v3_dot(rc_v3_normalize(cr), want);
    if (!(dot > 0.0)) {
      if (wrong == 0) {
        first_wrong = f;
      }
      wrong++;
    }
    if (flat && !(dot >= 1.0 - FLAT_TOL)) {
      notflat++;
    }
    worst_dot = dot < worst_dot ? dot : worst_dot;
  }
  RC_CHECK(m->nfacet > 0, "%s: no facets", name);
  RC_CHECK(wrong == 0, "%s: %zu of %zu facets face the wrong way (first: %zu), worst dot %.3g",
           name, wrong, m->nfacet, first_wrong, worst_dot);
  RC_CHECK(notflat == 0, "%s: %zu facets on flat faces deviate from the face normal", name,
           notflat);
  if (closed) {
    size_t bad = edge_defects(m);
    RC_CHECK(bad == 0, "%s: %zu directed edges are not paired with a reverse edge", name, bad);
  }
  free(loc);
  rc_mesh_destroy(&m);
  return area;
}

/* Run check_geometry with the identity and with test_xform(). */
static inline double check_both(const char *name, rc_scene_primitive p, int closed,
                                double scale_len) {
  char buf[160]; /* a name of up to 127 characters and the suffix */
  p.xform = rc_xform_identity();
  double a = check_geometry(name, &p, closed, scale_len);
  p.xform = test_xform();
  snprintf(buf, sizeof buf, "%s (rotated+translated)", name);
  double b = check_geometry(buf, &p, closed, scale_len);
  RC_CHECK_CLOSE(b, a, 1e-12, 0.0, "area is invariant under the rigid transform");
  return a;
}

/* Exact area of an inscribed surface of revolution: S points per ring, a
 * profile of rings (r_i, z_i); consecutive rings bound planar isosceles
 * trapezoids (triangles at a pole) with parallel sides 2 r sin(pi/S) at
 * apothem r cos(pi/S). */
static inline double revolution_area(int S, int n, const double *r, const double *z) {
  double a = 0.0, sn = sin(RC_PI / S), cs = cos(RC_PI / S);
  for (int i = 0; i + 1 < n; i++) {
    double e0 = 2.0 * r[i] * sn, e1 = 2.0 * r[i + 1] * sn;
    double da = (r[i + 1] - r[i]) * cs, dz = z[i + 1] - z[i];
    a += S * 0.5 * (e0 + e1) * sqrt(da * da + dz * dz);
  }
  return a;
}

#endif /* TESS_CHECK_H */
