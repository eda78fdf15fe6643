/*
 * test_tessellate.c -- tessellation of scene primitives (src/mesh/rc_tess.c).
 *
 * Primitives are built directly as rc_primitive structs.  Every expected
 * value is computed here from geometry: analytic areas (and the exact areas
 * of the inscribed polyhedra, whose band faces are planar isosceles
 * trapezoids), analytic outward/front normals at facet centroids, the
 * implicit equation of each surface for its vertices, an edge-pairing check
 * for watertightness, the resolution rules of the file header of rc_tess.c
 * re-derived here, and facet counts from those resolutions.  Each geometric
 * check runs with the identity transform and with a rotation + translation,
 * the mesh vertices being mapped back to local coordinates by the inverse
 * transform R^T (v - t).
 */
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

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static rc_primitive prim(rc_prim_kind kind, long line) {
  rc_primitive p;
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
static rc_xform test_xform(void) {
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
 * rc_tess_count predicted the facet count. NULL on failure. */
static rc_mesh *tess_one(const char *name, const rc_primitive *p) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_mesh_create(&m, 0, &err);
  RC_CHECK(st == RC_OK, "%s: mesh create", name);
  if (st != RC_OK) {
    return NULL;
  }
  st = rc_tess_primitive(m, p, &err);
  RC_CHECK(st == RC_OK, "%s: rc_tess_primitive failed: %s", name, err.message);
  if (st != RC_OK) {
    rc_mesh_destroy(&m);
    return NULL;
  }
  double want = rc_tess_count(p);
  RC_CHECK((double)m->nfacet == want, "%s: produced %zu facets, rc_tess_count said %.17g", name,
           m->nfacet, want);
  return m;
}

static double rho(rc_vec3 v) {
  return sqrt(v.x * v.x + v.y * v.y);
}

/* Distance outside the interval [lo, hi]. */
static double outside(double x, double lo, double hi) {
  return x < lo ? lo - x : (x > hi ? x - hi : 0.0);
}

static double min2(double a, double b) {
  return a < b ? a : b;
}

/* Prism support function: max over the side faces of (x, y) . n_m minus
 * the apothem; 0 on the side faces, < 0 inside. */
static double prism_support(const rc_primitive *p, rc_vec3 v) {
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
static double surface_residual(const rc_primitive *p, rc_vec3 v) {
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
static rc_vec3 expected_normal(const rc_primitive *p, const rc_vec3 v[3], int *flat) {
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

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : (x > y ? 1 : 0);
}

/* Watertight: every directed edge occurs exactly once and its reverse
 * occurs too, i.e. each edge is shared by exactly two facets traversed in
 * opposite directions. Returns the number of offending directed edges. */
static size_t edge_defects(const rc_mesh *m) {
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
static double check_geometry(const char *name, const rc_primitive *p, int closed,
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
static double check_both(const char *name, rc_primitive p, int closed, double scale_len) {
  char buf[128];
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
static double revolution_area(int S, int n, const double *r, const double *z) {
  double a = 0.0, sn = sin(RC_PI / S), cs = cos(RC_PI / S);
  for (int i = 0; i + 1 < n; i++) {
    double e0 = 2.0 * r[i] * sn, e1 = 2.0 * r[i + 1] * sn;
    double da = (r[i + 1] - r[i]) * cs, dz = z[i + 1] - z[i];
    a += S * 0.5 * (e0 + e1) * sqrt(da * da + dz * dz);
  }
  return a;
}

/* ---------------------------------------------------------------- tests */

/* Resolution rules, re-derived: ceil with a slack well below the rule's. */
static int rule(double x, double e, int lo) {
  double c = ceil(x / e - 1e-6);
  return c > lo ? (int)c : lo;
}

/* Meridian arc length of z = r^2/(4f) by composite Simpson quadrature. */
static double simpson_arc(double R, double f) {
  int n = 2000;
  double h = R / n, s = 0.0;
  for (int i = 0; i <= n; i++) {
    double r = i * h, g = sqrt(1.0 + (r / (2 * f)) * (r / (2 * f)));
    s += g * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return s * h / 3.0;
}

static void test_resolve(void) {
  rc_tess_resolution res;
  double e = 0.1;
  rc_primitive c = prim(RC_PRIM_CYLINDER, 1);
  c.radius = 1.0;
  c.length = 2.0;
  c.max_edge = e;
  rc_tess_resolve(&res, &c);
  RC_CHECK(res.segments == rule(2 * RC_PI, e, 12), "cylinder segments %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(2.0, e, 1), "cylinder divisions %d", res.divisions[0]);
  RC_CHECK(res.rings == rule(1.0, e, 1), "cylinder rings %d", res.rings);
  c.max_edge = 10.0;
  rc_tess_resolve(&res, &c);
  RC_CHECK(res.segments == 12 && res.divisions[0] == 1 && res.rings == 1,
           "coarse cylinder: %d %d %d", res.segments, res.divisions[0], res.rings);
  c.segments = 7;
  c.divisions[0] = 5;
  c.rings = 3;
  rc_tess_resolve(&res, &c);
  RC_CHECK(res.segments == 7 && res.divisions[0] == 5 && res.rings == 3,
           "given counts are kept: %d %d %d", res.segments, res.divisions[0], res.rings);

  rc_primitive s = prim(RC_PRIM_SPHERE, 1);
  s.radius = 0.5;
  rc_tess_resolve(&res, &s);
  RC_CHECK(res.segments == rule(RC_PI, 0.1, 12), "sphere segments %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(RC_PI * 0.5, 0.1, 6), "sphere bands %d", res.divisions[0]);
  s.max_edge = 5.0;
  rc_tess_resolve(&res, &s);
  RC_CHECK(res.segments == 12 && res.divisions[0] == 6, "coarse sphere %d %d", res.segments,
           res.divisions[0]);

  rc_primitive k = prim(RC_PRIM_CONE, 1);
  k.radius = 1.0;
  k.top_radius = 2.5;
  k.length = 2.0;
  k.max_edge = 0.07;
  rc_tess_resolve(&res, &k);
  RC_CHECK(res.segments == rule(2 * RC_PI * 2.5, 0.07, 12), "cone segments %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(2.5, 0.07, 1), "cone slant divisions %d", res.divisions[0]);
  RC_CHECK(res.rings == rule(2.5, 0.07, 1), "cone rings %d", res.rings);

  rc_primitive pr = prim(RC_PRIM_PRISM, 1);
  pr.nsides = 6;
  pr.radius = 1.0;
  pr.length = 0.5;
  pr.max_edge = 0.3;
  rc_tess_resolve(&res, &pr);
  RC_CHECK(res.segments == rule(1.0, 0.3, 1), "prism per-side %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(0.5, 0.3, 1), "prism divisions %d", res.divisions[0]);
  RC_CHECK(res.rings == rule(1.0, 0.3, 1), "prism rings %d", res.rings);

  rc_primitive d = prim(RC_PRIM_DISK, 1);
  d.radius = 1.0;
  d.inner_radius = 0.4;
  d.max_edge = 0.05;
  rc_tess_resolve(&res, &d);
  RC_CHECK(res.segments == rule(2 * RC_PI, 0.05, 12) && res.rings == rule(0.6, 0.05, 1),
           "annulus %d %d", res.segments, res.rings);

  rc_primitive pb = prim(RC_PRIM_PARABOLOID, 1);
  pb.diameter = 3.0;
  pb.focal_length = 0.4;
  pb.max_edge = 0.05;
  rc_tess_resolve(&res, &pb);
  RC_CHECK(res.segments == rule(3.0 * RC_PI, 0.05, 12), "paraboloid segments %d", res.segments);
  RC_CHECK(res.rings == rule(simpson_arc(1.5, 0.4), 0.05, 1), "paraboloid rings %d (arc %.6g)",
           res.rings, simpson_arc(1.5, 0.4));

  rc_primitive b = prim(RC_PRIM_BOX, 1);
  b.size[0] = 0.3;
  b.size[1] = 1.0;
  b.size[2] = 0.05;
  rc_tess_resolve(&res, &b);
  RC_CHECK(res.divisions[0] == 3 && res.divisions[1] == 10 && res.divisions[2] == 1, "box %d %d %d",
           res.divisions[0], res.divisions[1], res.divisions[2]);
  rc_primitive r = prim(RC_PRIM_RECTANGLE, 1);
  r.size[0] = 0.7;
  r.size[1] = 0.25;
  rc_tess_resolve(&res, &r);
  RC_CHECK(res.divisions[0] == 7 && res.divisions[1] == 3, "rectangle %d %d", res.divisions[0],
           res.divisions[1]);
}

/* Explicit resolutions: facet counts from the resolution and exact areas of
 * the inscribed polyhedra. */
static void test_exact(void) {
  char name[128];
  /* cylinder, caps both */
  {
    rc_primitive p = prim(RC_PRIM_CYLINDER, 3);
    p.radius = 0.7;
    p.length = 1.3;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    int S = 16, D = 3, K = 2;
    p.segments = S;
    p.divisions[0] = D;
    p.rings = K;
    RC_CHECK(rc_tess_count(&p) == 2.0 * S * D + 2.0 * S * (2 * K - 1), "cylinder count %g",
             rc_tess_count(&p));
    double a = check_both("cylinder S16", p, 1, 2.0);
    double want = S * 2 * p.radius * sin(RC_PI / S) * p.length +
                  2 * (S / 2.0) * p.radius * p.radius * sin(2 * RC_PI / S);
    RC_CHECK_CLOSE(a, want, 1e-12, 0.0, "inscribed cylinder area");
    for (int caps = 0; caps < 3; caps++) {
      p.caps = caps;
      p.closed = 0;
      snprintf(name, sizeof name, "cylinder caps=%d", caps);
      double got = check_both(name, p, 0, 2.0);
      double wc = S * 2 * p.radius * sin(RC_PI / S) * p.length +
                  (caps ? 1 : 0) * (S / 2.0) * p.radius * p.radius * sin(2 * RC_PI / S);
      RC_CHECK_CLOSE(got, wc, 1e-12, 0.0, name);
    }
  }
  /* cone frustum (both caps) and apex cone (bottom cap) */
  {
    rc_primitive p = prim(RC_PRIM_CONE, 4);
    p.radius = 1.0;
    p.top_radius = 0.4;
    p.length = 1.5;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    int S = 20, D = 4, K = 3;
    p.segments = S;
    p.divisions[0] = D;
    p.rings = K;
    RC_CHECK(rc_tess_count(&p) == 2.0 * S * D + 2.0 * S * (2 * K - 1), "frustum count %g",
             rc_tess_count(&p));
    double a = check_both("frustum", p, 1, 2.0);
    double r[2] = {p.radius, p.top_radius}, z[2] = {0.0, p.length};
    double want =
        revolution_area(S, 2, r, z) +
        (S / 2.0) * sin(2 * RC_PI / S) * (p.radius * p.radius + p.top_radius * p.top_radius);
    RC_CHECK_CLOSE(a, want, 1e-12, 0.0, "inscribed frustum area");
    p.top_radius = 0.0;
    p.caps = RC_CAPS_BOTTOM;
    RC_CHECK(rc_tess_count(&p) == S * (2.0 * D - 1) + S * (2.0 * K - 1), "apex cone count %g",
             rc_tess_count(&p));
    a = check_both("apex cone", p, 1, 2.0);
    r[1] = 0.0;
    want = revolution_area(S, 2, r, z) + (S / 2.0) * sin(2 * RC_PI / S) * p.radius * p.radius;
    RC_CHECK_CLOSE(a, want, 1e-12, 0.0, "inscribed apex cone area");
    /* inverted: apex at the bottom, cap on top (caps=TOP), and caps=BOTH
     * with a zero top radius (the top cap is then absent) */
    p.radius = 0.0;
    p.top_radius = 0.8;
    p.caps = RC_CAPS_TOP;
    check_both("inverted apex cone", p, 1, 2.0);
    p.radius = 1.0;
    p.top_radius = 0.0;
    p.caps = RC_CAPS_BOTH;
    check_both("apex cone caps=both", p, 1, 2.0);
  }
  /* disk and annulus */
  {
    rc_primitive p = prim(RC_PRIM_DISK, 5);
    p.radius = 1.2;
    int S = 24, K = 3;
    p.segments = S;
    p.rings = K;
    RC_CHECK(rc_tess_count(&p) == S * (2.0 * K - 1), "disk count %g", rc_tess_count(&p));
    double a = check_both("disk", p, 0, 2.0);
    RC_CHECK_CLOSE(a, (S / 2.0) * sin(2 * RC_PI / S) * 1.44, 1e-12, 0.0, "inscribed disk area");
    p.inner_radius = 0.5;
    RC_CHECK(rc_tess_count(&p) == 2.0 * S * K, "annulus count %g", rc_tess_count(&p));
    a = check_both("annulus", p, 0, 2.0);
    RC_CHECK_CLOSE(a, (S / 2.0) * sin(2 * RC_PI / S) * (1.44 - 0.25), 1e-12, 0.0,
                   "inscribed annulus area");
  }
  /* prism: exact for any resolution */
  for (int res = 1; res <= 3; res++) {
    rc_primitive p = prim(RC_PRIM_PRISM, 6);
    p.nsides = 3 + 2 * res;
    p.radius = 0.9;
    p.length = 1.7;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    p.segments = res;
    p.divisions[0] = 2 * res;
    p.rings = res;
    double n = p.nsides, S = n * res;
    RC_CHECK(rc_tess_count(&p) == 2.0 * S * 2 * res + 2.0 * S * (2 * res - 1), "prism count %g",
             rc_tess_count(&p));
    snprintf(name, sizeof name, "prism n=%d res=%d", p.nsides, res);
    double a = check_both(name, p, 1, 2.0);
    double want = n * 2 * p.radius * sin(RC_PI / n) * p.length +
                  2 * (n / 2) * p.radius * p.radius * sin(2 * RC_PI / n);
    RC_CHECK_CLOSE(a, want, 1e-12, 0.0, name);
    p.caps = RC_CAPS_TOP;
    p.closed = 0;
    check_both("prism top cap", p, 0, 2.0);
  }
  /* sphere */
  {
    rc_primitive p = prim(RC_PRIM_SPHERE, 7);
    p.radius = 0.8;
    p.closed = 1;
    int S = 10, B = 7;
    p.segments = S;
    p.divisions[0] = B;
    RC_CHECK(rc_tess_count(&p) == 2.0 * S * (B - 1), "sphere count %g", rc_tess_count(&p));
    double a = check_both("sphere", p, 1, 1.0);
    double r[8], z[8];
    for (int i = 0; i <= B; i++) {
      r[i] = (i == 0 || i == B) ? 0.0 : p.radius * sin(RC_PI * i / B);
      z[i] = p.radius * cos(RC_PI * i / B);
    }
    RC_CHECK_CLOSE(a, revolution_area(S, B + 1, r, z), 1e-12, 0.0, "inscribed sphere area");
    p.divisions[0] = 2;
    p.segments = 3;
    check_both("sphere 3x2", p, 1, 1.0);
  }
  /* paraboloid */
  {
    rc_primitive p = prim(RC_PRIM_PARABOLOID, 8);
    p.diameter = 2.0;
    p.focal_length = 0.6;
    int S = 18, K = 5;
    p.segments = S;
    p.rings = K;
    RC_CHECK(rc_tess_count(&p) == S * (2.0 * K - 1), "paraboloid count %g", rc_tess_count(&p));
    check_both("paraboloid", p, 0, 1.0);
  }
  /* rectangle and box: exact */
  for (int res = 1; res <= 3; res++) {
    rc_primitive p = prim(RC_PRIM_RECTANGLE, 9);
    p.size[0] = 1.5;
    p.size[1] = 0.4;
    p.divisions[0] = res;
    p.divisions[1] = 2 * res + 1;
    RC_CHECK(rc_tess_count(&p) == 2.0 * res * (2 * res + 1), "rectangle count %g",
             rc_tess_count(&p));
    double a = check_both("rectangle", p, 0, 2.0);
    RC_CHECK_CLOSE(a, 1.5 * 0.4, 1e-12, 0.0, "rectangle area");
    rc_primitive b = prim(RC_PRIM_BOX, 10);
    b.size[0] = 1.5;
    b.size[1] = 0.4;
    b.size[2] = 0.8;
    b.closed = 1;
    int nx = res, ny = res + 1, nz = 2 * res + 1;
    b.divisions[0] = nx;
    b.divisions[1] = ny;
    b.divisions[2] = nz;
    RC_CHECK(rc_tess_count(&b) == 4.0 * (nx * ny + ny * nz + nz * nx), "box count %g",
             rc_tess_count(&b));
    snprintf(name, sizeof name, "box %dx%dx%d", nx, ny, nz);
    a = check_both(name, b, 1, 2.0);
    RC_CHECK_CLOSE(a, 2 * (1.5 * 0.4 + 0.4 * 0.8 + 0.8 * 1.5), 1e-12, 0.0, "box area");
  }
}

/* Area convergence as max_edge falls; the error must fall at every step and
 * at the finest be below (h / R)^2 / 2 relative (the inscribed-facet error
 * is O(h^2 / R^2) with a constant well below 1/2 for these shapes). */
static void converge(const char *name, rc_primitive p, double want, double R, int closed) {
  double edges[4] = {0.4, 0.2, 0.1, 0.05}, prev = HUGE_VAL, err = 0.0;
  for (int i = 0; i < 4; i++) {
    p.max_edge = edges[i] * R;
    char buf[128];
    snprintf(buf, sizeof buf, "%s max_edge=%g", name, p.max_edge);
    double a = check_geometry(buf, &p, closed, 4.0 * R);
    err = fabs(a - want) / want;
    RC_CHECK(err < prev, "%s: relative area error %.3g did not fall (previous %.3g)", buf, err,
             prev);
    prev = err;
  }
  double tol = 0.5 * 0.05 * 0.05;
  RC_CHECK(err <= tol, "%s: finest relative area error %.3g above %.3g", name, err, tol);
  printf("  %-28s finest relative area error %.3g (tol %.3g)\n", name, err, tol);
}

static void test_convergence(void) {
  rc_xform x = test_xform();
  {
    rc_primitive p = prim(RC_PRIM_CYLINDER, 11);
    p.radius = 0.6;
    p.length = 1.1;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    p.xform = x;
    double want = 2 * RC_PI * 0.6 * 1.1 + 2 * RC_PI * 0.36;
    converge("cylinder + caps", p, want, 0.6, 1);
  }
  {
    rc_primitive p = prim(RC_PRIM_CONE, 12);
    double r1 = 0.8, r2 = 0.3, L = 1.2;
    p.radius = r1;
    p.top_radius = r2;
    p.length = L;
    converge("cone frustum (open)", p, RC_PI * (r1 + r2) * sqrt((r1 - r2) * (r1 - r2) + L * L), r1,
             0);
  }
  {
    rc_primitive p = prim(RC_PRIM_SPHERE, 13);
    p.radius = 0.75;
    p.closed = 1;
    p.xform = x;
    converge("sphere", p, 4 * RC_PI * 0.75 * 0.75, 0.75, 1);
  }
  {
    rc_primitive p = prim(RC_PRIM_PARABOLOID, 14);
    double D = 2.0, f = 0.5, R = D / 2;
    p.diameter = D;
    p.focal_length = f;
    p.xform = x;
    double want = (8 * RC_PI * f * f / 3) * (pow(1 + R * R / (4 * f * f), 1.5) - 1);
    converge("paraboloid", p, want, R, 0);
  }
  {
    rc_primitive p = prim(RC_PRIM_DISK, 15);
    p.radius = 1.0;
    p.inner_radius = 0.35;
    converge("annulus", p, RC_PI * (1.0 - 0.35 * 0.35), 1.0, 0);
  }
  /* flat primitives: exact at every derived resolution */
  double edges[3] = {0.5, 0.2, 0.07};
  for (int i = 0; i < 3; i++) {
    rc_primitive pr = prim(RC_PRIM_PRISM, 16);
    pr.nsides = 7;
    pr.radius = 0.5;
    pr.length = 0.9;
    pr.caps = RC_CAPS_BOTH;
    pr.closed = 1;
    pr.max_edge = edges[i];
    pr.xform = x;
    double n = 7, R = 0.5;
    double want = n * 2 * R * sin(RC_PI / n) * 0.9 + 2 * (n / 2) * R * R * sin(2 * RC_PI / n);
    RC_CHECK_CLOSE(check_geometry("prism derived", &pr, 1, 2.0), want, 1e-12, 0.0,
                   "prism area (exact)");
    rc_primitive b = prim(RC_PRIM_BOX, 17);
    b.size[0] = 0.45;
    b.size[1] = 1.05;
    b.size[2] = 0.3;
    b.closed = 1;
    b.max_edge = edges[i];
    b.xform = x;
    RC_CHECK_CLOSE(check_geometry("box derived", &b, 1, 2.0),
                   2 * (0.45 * 1.05 + 1.05 * 0.3 + 0.3 * 0.45), 1e-12, 0.0, "box area (exact)");
    rc_primitive r = prim(RC_PRIM_RECTANGLE, 18);
    r.size[0] = 2.0;
    r.size[1] = 0.33;
    r.max_edge = edges[i];
    r.xform = x;
    RC_CHECK_CLOSE(check_geometry("rectangle derived", &r, 0, 3.0), 2.0 * 0.33, 1e-12, 0.0,
                   "rectangle area (exact)");
  }
}

/* Shoelace area of a polygon in the xy-plane (coordinates x, y, z). */
static double shoelace(const double *pts, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double *a = pts + 3 * i, *b = pts + 3 * ((i + 1) % n);
    s += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * s;
}

static rc_status poly_status(double *pts, size_t n, long line, rc_error *err) {
  rc_primitive p = prim(RC_PRIM_POLYGON, line);
  p.points = pts;
  p.npoints = n;
  rc_mesh *m = NULL;
  rc_error_clear(err);
  rc_status st = rc_mesh_create(&m, 0, err);
  if (st == RC_OK) {
    st = rc_tess_primitive(m, &p, err);
    RC_CHECK(st == RC_OK || m->nfacet == 0, "failed polygon left %zu facets", m->nfacet);
  }
  rc_mesh_destroy(&m);
  return st;
}

static void test_polygon(void) {
  /* L shape, anticlockwise in xy: front +z */
  double L[] = {0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0};
  rc_primitive p = prim(RC_PRIM_POLYGON, 20);
  p.points = L;
  p.npoints = 6;
  g_poly_normal = rc_v3(0, 0, 1);
  RC_CHECK(rc_tess_count(&p) == 4.0, "L count %g", rc_tess_count(&p));
  RC_CHECK_CLOSE(check_both("L polygon", p, 0, 3.0), shoelace(L, 6), 1e-12, 0.0, "L area");
  /* reversed order: front -z */
  double Lr[18];
  for (int i = 0; i < 6; i++) {
    memcpy(Lr + 3 * i, L + 3 * (5 - i), 3 * sizeof(double));
  }
  p.points = Lr;
  g_poly_normal = rc_v3(0, 0, -1);
  RC_CHECK_CLOSE(check_both("L polygon reversed", p, 0, 3.0), -shoelace(Lr, 6), 1e-12, 0.0,
                 "reversed L area");
  /* a comb: 4 teeth, strongly concave */
  double comb[3 * 20];
  size_t nc = 0;
  comb[3 * nc] = 0, comb[3 * nc + 1] = 0, comb[3 * nc + 2] = 0, nc++;
  comb[3 * nc] = 7, comb[3 * nc + 1] = 0, comb[3 * nc + 2] = 0, nc++;
  for (int t = 3; t >= 0; t--) {
    double x0 = 2.0 * t, x1 = 2.0 * t + 1.0;
    comb[3 * nc] = x1, comb[3 * nc + 1] = 3, comb[3 * nc + 2] = 0, nc++;
    comb[3 * nc] = x0, comb[3 * nc + 1] = 3, comb[3 * nc + 2] = 0, nc++;
    if (t > 0) {
      comb[3 * nc] = x0, comb[3 * nc + 1] = 1, comb[3 * nc + 2] = 0, nc++;
      comb[3 * nc] = x0 - 1, comb[3 * nc + 1] = 1, comb[3 * nc + 2] = 0, nc++;
    }
  }
  p.points = comb;
  p.npoints = nc;
  g_poly_normal = rc_v3(0, 0, 1);
  RC_CHECK(rc_tess_count(&p) == (double)(nc - 2), "comb count %g of %zu", rc_tess_count(&p), nc);
  RC_CHECK_CLOSE(check_both("comb polygon", p, 0, 10.0), shoelace(comb, nc), 1e-12, 0.0,
                 "comb area");
  /* every starting point (ear clipping must not depend on where it starts,
   * in particular when it starts at a reflex vertex) */
  double sh[3 * 20];
  for (size_t s0 = 1; s0 < nc; s0++) {
    for (size_t i = 0; i < nc; i++) {
      memcpy(sh + 3 * i, comb + 3 * ((i + s0) % nc), 3 * sizeof(double));
    }
    p.points = sh;
    p.npoints = nc;
    RC_CHECK_CLOSE(check_geometry("comb polygon shifted", &p, 0, 10.0), shoelace(comb, nc), 1e-12,
                   0.0, "shifted comb area");
  }
  for (size_t s0 = 1; s0 < 6; s0++) {
    for (size_t i = 0; i < 6; i++) {
      memcpy(sh + 3 * i, L + 3 * ((i + s0) % 6), 3 * sizeof(double));
    }
    p.points = sh;
    p.npoints = 6;
    RC_CHECK_CLOSE(check_geometry("L polygon shifted", &p, 0, 3.0), 3.0, 1e-12, 0.0,
                   "shifted L area");
  }
  /* the L tilted in 3D (points rotated, plus collinear mid-edge points and
   * a repeated closing point) */
  double T[3 * 9],
      base[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0, 0, 1, 0, 0, 0, 0};
  rc_xform rot = rc_xform_rotation(rc_v3(-2, 1, 0.5), 71.0);
  for (int i = 0; i < 9; i++) {
    rc_v3_store(T + 3 * i, rc_xform_point(&rot, rc_v3_load(base + 3 * i)));
  }
  p.points = T;
  p.npoints = 9;
  g_poly_normal = rc_xform_vector(&rot, rc_v3(0, 0, 1));
  RC_CHECK(rc_tess_count(&p) == 6.0, "tilted L count %g (8 distinct points)", rc_tess_count(&p));
  RC_CHECK_CLOSE(check_geometry("tilted L polygon", &p, 0, 3.0), 3.0, 1e-12, 0.0, "tilted L area");
  /* the tilted L (without its closing point) from every start, so that the
   * clipping also starts at a collinear mid-edge point; and a triangle with
   * a 4th point on its hypotenuse (a candidate ear with a vertex on its
   * boundary must be refused, else a zero-area facet remains) */
  for (size_t s0 = 0; s0 < 8; s0++) {
    for (size_t i = 0; i < 8; i++) {
      memcpy(sh + 3 * i, T + 3 * ((i + s0) % 8), 3 * sizeof(double));
    }
    p.points = sh;
    p.npoints = 8;
    RC_CHECK_CLOSE(check_geometry("tilted L shifted", &p, 0, 3.0), 3.0, 1e-12, 0.0,
                   "tilted L shifted area");
  }
  double hyp[] = {0, 0, 0, 2, 0, 0, 1, 1, 0, 0, 2, 0};
  for (size_t s0 = 0; s0 < 4; s0++) {
    for (size_t i = 0; i < 4; i++) {
      rc_v3_store(sh + 3 * i, rc_xform_point(&rot, rc_v3_load(hyp + 3 * ((i + s0) % 4))));
    }
    p.points = sh;
    p.npoints = 4;
    RC_CHECK(rc_tess_count(&p) == 2.0, "hypotenuse polygon count %g", rc_tess_count(&p));
    RC_CHECK_CLOSE(check_geometry("point on hypotenuse", &p, 0, 3.0), 2.0, 1e-12, 0.0,
                   "point on hypotenuse area");
  }

  /* errors: RC_ERR_INPUT at the primitive's line */
  rc_error err;
  double two[] = {0, 0, 0, 1, 0, 0};
  RC_CHECK(poly_status(two, 2, 31, &err) == RC_ERR_INPUT && err.line == 31 &&
               strcmp(err.file, TEST_FILE) == 0,
           "2 points: %d line %ld %s", err.status, err.line, err.message);
  double dup[] = {0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0};
  RC_CHECK(poly_status(dup, 4, 32, &err) == RC_ERR_INPUT && err.line == 32,
           "2 distinct points: %d line %ld %s", err.status, err.line, err.message);
  double col[] = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3};
  RC_CHECK(poly_status(col, 4, 33, &err) == RC_ERR_INPUT && err.line == 33 &&
               strstr(err.message, "collinear") != NULL,
           "collinear: %d line %ld %s", err.status, err.line, err.message);
  double np[] = {0, 0, 0, 1, 0, 0, 1, 1, 0.012, 0, 1, 0};
  RC_CHECK(poly_status(np, 4, 34, &err) == RC_ERR_INPUT && err.line == 34 &&
               strstr(err.message, "not planar") != NULL,
           "non-planar: %d line %ld %s", err.status, err.line, err.message);
  /* just inside the planarity tolerance (1e-9 x diameter): accepted */
  double ok[] = {0, 0, 0, 1, 0, 0, 1, 1, 1e-11, 0, 1, 0};
  RC_CHECK(poly_status(ok, 4, 35, &err) == RC_OK, "nearly planar: %s", err.message);
  double bow[] = {0, 0, 0, 1, 1, 0, 1, 0, 0, 0, 1, 0};
  RC_CHECK(poly_status(bow, 4, 36, &err) == RC_ERR_INPUT && err.line == 36 &&
               strstr(err.message, "self-intersecting") != NULL,
           "bow-tie: %d line %ld %s", err.status, err.line, err.message);
  double cross[] = {0, 0, 0, 4, 0, 0, 4, 2, 0, 1, -1, 0};
  RC_CHECK(poly_status(cross, 4, 37, &err) == RC_ERR_INPUT && err.line == 37 &&
               strstr(err.message, "self-intersecting") != NULL,
           "crossing edges: %d line %ld %s", err.status, err.line, err.message);
  double touch[] = {0, 0, 0, 4, 0, 0, 4, 4, 0, 2, 0, 0, 0, 4, 0};
  RC_CHECK(poly_status(touch, 5, 38, &err) == RC_ERR_INPUT && err.line == 38,
           "vertex touching an edge: %d line %ld %s", err.status, err.line, err.message);
}

static void test_invalid(void) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_create(&m, 0, &err) == RC_OK, "create");
  if (m == NULL) {
    return;
  }
  rc_primitive s = prim(RC_PRIM_SPHERE, 41);
  s.radius = -1.0;
  rc_error_clear(&err);
  RC_CHECK(rc_tess_primitive(m, &s, &err) == RC_ERR_INPUT && err.line == 41, "negative radius: %s",
           err.message);
  rc_primitive c = prim(RC_PRIM_CYLINDER, 42);
  c.radius = 1;
  c.length = 1;
  c.segments = 2;
  rc_error_clear(&err);
  RC_CHECK(rc_tess_primitive(m, &c, &err) == RC_ERR_INPUT && err.line == 42, "2 segments: %s",
           err.message);
  c.segments = 0;
  c.max_edge = 0.0;
  rc_error_clear(&err);
  RC_CHECK(rc_tess_primitive(m, &c, &err) == RC_ERR_INPUT && err.line == 42, "max_edge 0: %s",
           err.message);
  rc_primitive d = prim(RC_PRIM_DISK, 43);
  d.radius = 1;
  d.inner_radius = 1;
  rc_error_clear(&err);
  RC_CHECK(rc_tess_primitive(m, &d, &err) == RC_ERR_INPUT && err.line == 43,
           "inner radius = radius: %s", err.message);
  RC_CHECK(m->nfacet == 0 && m->nvert == 0, "failures added nothing (%zu facets)", m->nfacet);
  rc_mesh_destroy(&m);
}

static void test_limits(void) {
  rc_error err;
  /* huge resolution: RC_ERR_LIMIT before any mesh exists */
  rc_primitive prims[2];
  prims[0] = prim(RC_PRIM_RECTANGLE, 50);
  prims[0].size[0] = prims[0].size[1] = 1.0;
  prims[1] = prim(RC_PRIM_SPHERE, 52);
  prims[1].radius = 1.0;
  prims[1].segments = 100000;
  prims[1].divisions[0] = 100000;
  rc_part part;
  memset(&part, 0, sizeof part);
  part.name = "huge";
  part.prims = prims;
  part.nprims = 2;
  rc_scene sc;
  memset(&sc, 0, sizeof sc);
  sc.file = TEST_FILE;
  sc.parts = &part;
  sc.nparts = 1;
  rc_mesh *out = (rc_mesh *)&sc; /* must be reset to NULL */
  rc_error_clear(&err);
  double t0 = now_s();
  rc_status st = rc_tess_scene(&out, &sc, NULL, &err);
  double dt = now_s() - t0;
  RC_CHECK(st == RC_ERR_LIMIT && err.line == 52 && strcmp(err.file, TEST_FILE) == 0,
           "huge sphere: status %d line %ld: %s", st, err.line, err.message);
  RC_CHECK(out == NULL, "no mesh on failure");
  RC_CHECK(dt < 0.5, "the limit is found before allocating (took %.3g s)", dt);
  RC_CHECK(strstr(err.message, "2e+10") != NULL && strstr(err.message, "in total") != NULL,
           "message gives the scene's total: %s", err.message);

  /* the running count crosses the limit at the third primitive */
  rc_primitive three[3];
  for (int i = 0; i < 3; i++) {
    three[i] = prim(RC_PRIM_RECTANGLE, 60 + i);
    three[i].size[0] = three[i].size[1] = 1.0;
    three[i].divisions[0] = 4;
    three[i].divisions[1] = 5; /* 40 facets */
  }
  part.prims = three;
  part.nprims = 3;
  rc_tess_options opt;
  rc_tess_options_default(&opt);
  RC_CHECK(opt.max_facets == RC_MESH_DEFAULT_MAX_FACETS, "default limit %zu", opt.max_facets);
  opt.max_facets = 100;
  rc_error_clear(&err);
  st = rc_tess_scene(&out, &sc, &opt, &err);
  RC_CHECK(st == RC_ERR_LIMIT && err.line == 62 && out == NULL &&
               strstr(err.message, "120 facets in total") != NULL,
           "running limit: %d line %ld: %s", st, err.line, err.message);
  opt.max_facets = 120;
  rc_error_clear(&err);
  st = rc_tess_scene(&out, &sc, &opt, &err);
  RC_CHECK(st == RC_OK && out != NULL && out->nfacet == 120, "exactly at the limit: %d %s", st,
           err.message);
  rc_mesh_destroy(&out);

  /* rc_tess_primitive alone watches the mesh's limit */
  rc_mesh *m = NULL;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_create(&m, 50, &err) == RC_OK, "create");
  if (m != NULL) {
    rc_primitive c = prim(RC_PRIM_CYLINDER, 70);
    c.radius = 1;
    c.length = 1;
    c.segments = 100;
    rc_error_clear(&err);
    st = rc_tess_primitive(m, &c, &err);
    RC_CHECK(st == RC_ERR_LIMIT && err.line == 70 && m->nfacet == 0,
             "primitive over the limit: %d line %ld %zu facets: %s", st, err.line, m->nfacet,
             err.message);
    rc_mesh_destroy(&m);
  }
}

static void test_scene(void) {
  rc_primitive a[2], b[1];
  a[0] = prim(RC_PRIM_SPHERE, 80);
  a[0].radius = 0.5;
  a[0].closed = 1;
  a[0].max_edge = 0.2;
  a[1] = prim(RC_PRIM_RECTANGLE, 81);
  a[1].size[0] = 1.0;
  a[1].size[1] = 2.0;
  a[1].max_edge = 0.5;
  b[0] = prim(RC_PRIM_BOX, 83);
  b[0].size[0] = b[0].size[1] = b[0].size[2] = 0.3;
  b[0].closed = 1;
  rc_part parts[2];
  memset(parts, 0, sizeof parts);
  parts[0].name = "p0";
  parts[0].material = 1;
  parts[0].back_material = 2;
  parts[0].prims = a;
  parts[0].nprims = 2;
  parts[1].name = "p1";
  parts[1].material = 0;
  parts[1].back_material = 3;
  parts[1].sides = RC_SIDE_BACK;
  parts[1].prims = b;
  parts[1].nprims = 1;
  rc_scene sc;
  memset(&sc, 0, sizeof sc);
  sc.file = TEST_FILE;
  sc.parts = parts;
  sc.nparts = 2;
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_tess_scene(&m, &sc, NULL, &err);
  RC_CHECK(st == RC_OK && m != NULL, "scene: %s", err.message);
  if (m == NULL) {
    return;
  }
  size_t n0 = (size_t)rc_tess_count(&a[0]), n1 = (size_t)rc_tess_count(&a[1]);
  size_t n2 = (size_t)rc_tess_count(&b[0]);
  RC_CHECK(m->nfacet == n0 + n1 + n2, "scene facets %zu", m->nfacet);
  RC_CHECK(m->npart == 2 && m->part_first[0] == 0 && m->part_first[1] == n0 + n1 &&
               m->part_first[2] == m->nfacet,
           "part offsets %zu", m->npart);
  size_t bad = 0;
  for (size_t f = 0; f < m->nfacet; f++) {
    uint32_t wp = f < n0 + n1 ? 0 : 1;
    uint32_t wf = wp == 0 ? 1 : 0, wb = wp == 0 ? 2 : 3;
    uint8_t ws = f < n0 ? RC_SIDE_FRONT : (f < n0 + n1 ? RC_SIDE_BOTH : RC_SIDE_BACK);
    if (m->part[f] != wp || m->mat_front[f] != wf || m->mat_back[f] != wb || m->sides[f] != ws) {
      bad++;
    }
  }
  RC_CHECK(bad == 0, "%zu facets with wrong attributes", bad);
  rc_mesh_destroy(&m);
}

/* Finite sizes whose facets overflow (found by tests/fuzz/fuzz_scene): a
 * sphere of radius 4e125 m (the cross products of its edges, ~1e251 per
 * component, overflow when squared) and a box of side 1e300 m (face area
 * 1e600 m^2) are refused at the primitive's line, not meshed with infinite
 * areas. */
static void test_overflow(void) {
  rc_primitive sphere = prim(RC_PRIM_SPHERE, 90), box = prim(RC_PRIM_BOX, 91);
  sphere.radius = 4e125;
  sphere.segments = 8;
  sphere.divisions[0] = 4;
  sphere.closed = 1;
  box.size[0] = box.size[1] = box.size[2] = 1e300;
  box.divisions[0] = box.divisions[1] = box.divisions[2] = 1;
  box.closed = 1;
  const rc_primitive *cases[2] = {&sphere, &box};
  for (int k = 0; k < 2; k++) {
    rc_part part;
    memset(&part, 0, sizeof part);
    part.name = "huge";
    part.prims = (rc_primitive *)cases[k];
    part.nprims = 1;
    rc_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.file = TEST_FILE;
    sc.parts = &part;
    sc.nparts = 1;
    rc_mesh *m = NULL;
    rc_error err;
    rc_error_clear(&err);
    rc_status st = rc_tess_scene(&m, &sc, NULL, &err);
    RC_CHECK(st == RC_ERR_INPUT && m == NULL && err.line == cases[k]->line &&
                 strstr(err.message, "overflows") != NULL,
             "overflowing primitive %d: status %d, line %ld: %s", k, (int)st, err.line,
             err.message);
    rc_mesh_destroy(&m);
  }
}

static void test_mesh_file(void) {
  char path[256];
  snprintf(path, sizeof path, "/tmp/rc_test_tess_%ld.obj", (long)getpid());
  FILE *fp = fopen(path, "w");
  RC_CHECK(fp != NULL, "cannot write %s", path);
  if (fp == NULL) {
    return;
  }
  /* outward tetrahedron */
  double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  fprintf(fp, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  fclose(fp);
  rc_primitive p = prim(RC_PRIM_MESH, 90);
  p.mesh_file = path;
  p.scale = 2.5;
  p.xform = test_xform();
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_create(&m, 0, &err) == RC_OK, "create");
  rc_mesh_set_attributes(m, 0, 4, 5, RC_SIDE_FRONT);
  rc_status st = rc_tess_primitive(m, &p, &err);
  RC_CHECK(st == RC_OK && m->nfacet == 4 && m->nvert == 4, "mesh file: %d %zu: %s", st, m->nfacet,
           err.message);
  if (st == RC_OK && m->nvert == 4) {
    double worst = 0.0;
    for (int i = 0; i < 4; i++) {
      rc_vec3 want = rc_xform_point(&p.xform, rc_v3_scale(rc_v3_load(v[i]), 2.5));
      double d = rc_v3_norm(rc_v3_sub(rc_v3_load(m->vert + 3 * i), want));
      worst = d > worst ? d : worst;
    }
    RC_CHECK(worst < 1e-12, "mesh vertices scaled and transformed (off by %.3g)", worst);
    rc_vec3 ctr = rc_xform_point(&p.xform, rc_v3(0.625, 0.625, 0.625));
    size_t wrong = 0;
    for (size_t f = 0; f < 4; f++) {
      rc_vec3 a = rc_v3_load(m->vert + 3 * m->tri[3 * f]);
      rc_vec3 b = rc_v3_load(m->vert + 3 * m->tri[3 * f + 1]);
      rc_vec3 c = rc_v3_load(m->vert + 3 * m->tri[3 * f + 2]);
      rc_vec3 n = rc_v3_cross(rc_v3_sub(b, a), rc_v3_sub(c, a));
      rc_vec3 out = rc_v3_sub(rc_v3_scale(rc_v3_add(rc_v3_add(a, b), c), 1.0 / 3.0), ctr);
      wrong += rc_v3_dot(n, out) > 0 ? 0 : 1;
      wrong +=
          (m->mat_front[f] == 4 && m->mat_back[f] == 5 && m->sides[f] == RC_SIDE_FRONT) ? 0 : 1;
    }
    RC_CHECK(wrong == 0, "mesh facets keep orientation and get the current attributes");
    RC_CHECK(edge_defects(m) == 0, "tetrahedron is watertight");
  }
  remove(path);
  rc_error_clear(&err);
  st = rc_tess_primitive(m, &p, &err);
  RC_CHECK(st == RC_ERR_INPUT && m->nfacet == 4, "missing mesh file: %d: %s", st, err.message);
  rc_mesh_destroy(&m);
}

int main(void) {
  double t0 = now_s();
  test_resolve();
  test_exact();
  test_convergence();
  test_polygon();
  test_invalid();
  test_limits();
  test_scene();
  test_mesh_file();
  test_overflow();
  double dt = now_s() - t0;
  printf("  run time %.3f s\n", dt);
  RC_CHECK(dt < TIME_LIMIT_S, "the test took %.3g s (limit %g s)", dt, TIME_LIMIT_S);
  return rc_test_summary("tessellate");
}
