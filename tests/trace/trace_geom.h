/*
 * trace_geom.h -- meshes for the ray-tracing tests, built facet by facet
 * with the rc_mesh API (independent of the tessellator), and helpers to
 * trace them and read per-part results.
 *
 * Every builder appends to the mesh with its current attributes (part,
 * materials, sides: call tg_part first).  Orientation: the front normal of
 * every facet is stated per builder.  Curved surfaces are inscribed
 * polygons/polyhedra; the tests choose resolutions whose discretisation
 * error is far below their tolerance (stated where it matters).
 */
#ifndef TRACE_GEOM_H
#define TRACE_GEOM_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/rc_vec.h"
#include "mesh/rc_mesh.h"
#include "scene/rc_scene.h"
#include "trace/rc_trace.h"

/* Abort the test program on a setup failure (not a check: the test cannot
 * go on without its mesh). */
static inline void tg_ok(rc_status st, const rc_error *err, const char *what) {
  if (st != RC_OK) {
    char buf[2048];
    rc_error_format(buf, sizeof buf, err);
    fprintf(stderr, "setup failed (%s): %s\n", what, buf);
    exit(1);
  }
}

static inline rc_mesh *tg_mesh(void) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_mesh_create(&m, 0, &err), &err, "rc_mesh_create");
  return m;
}

/* Start a new part with materials (front, back) and active sides. */
static inline void tg_part(rc_mesh *m, uint32_t front, uint32_t back, uint8_t sides) {
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_mesh_begin_part(m, &err), &err, "rc_mesh_begin_part");
  rc_mesh_set_attributes(m, m->cur_part, front, back, sides);
}

static inline void tg_end(rc_mesh *m) {
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_mesh_end_parts(m, &err), &err, "rc_mesh_end_parts");
}

static inline uint32_t tg_vert(rc_mesh *m, rc_vec3 p) {
  uint32_t i;
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_mesh_add_vertex(m, p, &i, &err), &err, "rc_mesh_add_vertex");
  return i;
}

static inline void tg_tri(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c) {
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_mesh_add_facet(m, a, b, c, &err), &err, "rc_mesh_add_facet");
}

/* Parallelogram p0 + s eu + t ev (s, t in [0,1]) as nu x nv cells of two
 * triangles; front normal along eu x ev. */
static inline void tg_quad(rc_mesh *m, rc_vec3 p0, rc_vec3 eu, rc_vec3 ev, int nu, int nv) {
  uint32_t base = (uint32_t)m->nvert;
  for (int j = 0; j <= nv; j++) {
    for (int i = 0; i <= nu; i++) {
      rc_vec3 p = rc_v3_add(
          p0, rc_v3_add(rc_v3_scale(eu, (double)i / nu), rc_v3_scale(ev, (double)j / nv)));
      tg_vert(m, p);
    }
  }
  for (int j = 0; j < nv; j++) {
    for (int i = 0; i < nu; i++) {
      uint32_t a = base + (uint32_t)(j * (nu + 1) + i), b = a + 1, c = a + (uint32_t)(nu + 1),
               d = c + 1;
      tg_tri(m, a, b, d);
      tg_tri(m, a, d, c);
    }
  }
}

/* Disk of radius r centred at c in the plane spanned by unit e1, e2; front
 * normal e1 x e2.  nseg segments, nring rings (ring k at radius r k / nring;
 * the centre fan and quads split in two). */
static inline void tg_disk(rc_mesh *m, rc_vec3 c, rc_vec3 e1, rc_vec3 e2, double r, int nseg,
                           int nring) {
  uint32_t centre = tg_vert(m, c);
  uint32_t base = (uint32_t)m->nvert;
  for (int k = 1; k <= nring; k++) {
    double rk = r * k / nring;
    for (int s = 0; s < nseg; s++) {
      double a = 2.0 * RC_PI * s / nseg;
      tg_vert(m,
              rc_v3_add(c, rc_v3_add(rc_v3_scale(e1, rk * cos(a)), rc_v3_scale(e2, rk * sin(a)))));
    }
  }
  for (int s = 0; s < nseg; s++) {
    tg_tri(m, centre, base + (uint32_t)s, base + (uint32_t)((s + 1) % nseg));
  }
  for (int k = 1; k < nring; k++) {
    uint32_t in = base + (uint32_t)((k - 1) * nseg), out = base + (uint32_t)(k * nseg);
    for (int s = 0; s < nseg; s++) {
      uint32_t s1 = (uint32_t)((s + 1) % nseg);
      tg_tri(m, in + (uint32_t)s, out + (uint32_t)s, out + s1);
      tg_tri(m, in + (uint32_t)s, out + s1, in + s1);
    }
  }
}

/* Sphere of radius r at c: nlat bands, nlon segments, vertices on the
 * sphere; front normal outward if outward != 0, else inward. */
static inline void tg_sphere(rc_mesh *m, rc_vec3 c, double r, int nlat, int nlon, int outward) {
  uint32_t north = tg_vert(m, rc_v3_add(c, rc_v3(0, 0, r)));
  uint32_t base = (uint32_t)m->nvert;
  for (int k = 1; k < nlat; k++) {
    double th = RC_PI * k / nlat;
    for (int s = 0; s < nlon; s++) {
      double ph = 2.0 * RC_PI * s / nlon;
      tg_vert(m, rc_v3_add(c, rc_v3(r * sin(th) * cos(ph), r * sin(th) * sin(ph), r * cos(th))));
    }
  }
  uint32_t south = tg_vert(m, rc_v3_add(c, rc_v3(0, 0, -r)));
#define TG_TRI(a, b, cc)                                                                           \
  do {                                                                                             \
    if (outward) {                                                                                 \
      tg_tri(m, a, b, cc);                                                                         \
    } else {                                                                                       \
      tg_tri(m, a, cc, b);                                                                         \
    }                                                                                              \
  } while (0)
  for (int s = 0; s < nlon; s++) {
    uint32_t s1 = (uint32_t)((s + 1) % nlon);
    TG_TRI(north, base + (uint32_t)s, base + s1);
  }
  for (int k = 1; k < nlat - 1; k++) {
    uint32_t up = base + (uint32_t)((k - 1) * nlon), dn = base + (uint32_t)(k * nlon);
    for (int s = 0; s < nlon; s++) {
      uint32_t s1 = (uint32_t)((s + 1) % nlon);
      TG_TRI(up + (uint32_t)s, dn + (uint32_t)s, dn + s1);
      TG_TRI(up + (uint32_t)s, dn + s1, up + s1);
    }
  }
  uint32_t last = base + (uint32_t)((nlat - 2) * nlon);
  for (int s = 0; s < nlon; s++) {
    uint32_t s1 = (uint32_t)((s + 1) % nlon);
    TG_TRI(last + (uint32_t)s, south, last + s1);
  }
#undef TG_TRI
}

/* Lateral surface of the cylinder of radius r about the axis through
 * (cx, cy) parallel to z, from z0 to z1; nseg segments, nz divisions; front
 * normal outward. */
static inline void tg_cylinder(rc_mesh *m, double cx, double cy, double r, double z0, double z1,
                               int nseg, int nz) {
  uint32_t base = (uint32_t)m->nvert;
  for (int k = 0; k <= nz; k++) {
    double z = z0 + (z1 - z0) * k / nz;
    for (int s = 0; s < nseg; s++) {
      double a = 2.0 * RC_PI * s / nseg;
      tg_vert(m, rc_v3(cx + r * cos(a), cy + r * sin(a), z));
    }
  }
  for (int k = 0; k < nz; k++) {
    uint32_t lo = base + (uint32_t)(k * nseg), hi = lo + (uint32_t)nseg;
    for (int s = 0; s < nseg; s++) {
      uint32_t s1 = (uint32_t)((s + 1) % nseg);
      tg_tri(m, lo + (uint32_t)s, lo + s1, hi + s1);
      tg_tri(m, lo + (uint32_t)s, hi + s1, hi + (uint32_t)s);
    }
  }
}

/* Axis-aligned box [lo, hi] of 6 faces, each n x n cells; front normal
 * outward. */
static inline void tg_box(rc_mesh *m, rc_vec3 lo, rc_vec3 hi, int n) {
  double dx = hi.x - lo.x, dy = hi.y - lo.y, dz = hi.z - lo.z;
  tg_quad(m, lo, rc_v3(0, dy, 0), rc_v3(dx, 0, 0), n, n);                      /* z = lo, -z */
  tg_quad(m, rc_v3(lo.x, lo.y, hi.z), rc_v3(dx, 0, 0), rc_v3(0, dy, 0), n, n); /* +z */
  tg_quad(m, lo, rc_v3(dx, 0, 0), rc_v3(0, 0, dz), n, n);                      /* y = lo, -y */
  tg_quad(m, rc_v3(lo.x, hi.y, lo.z), rc_v3(0, 0, dz), rc_v3(dx, 0, 0), n, n); /* +y */
  tg_quad(m, lo, rc_v3(0, 0, dz), rc_v3(0, dy, 0), n, n);                      /* x = lo, -x */
  tg_quad(m, rc_v3(hi.x, lo.y, lo.z), rc_v3(0, dy, 0), rc_v3(0, 0, dz), n, n); /* +x */
}

/* Trace with the given options (defaults when NULL); abort on failure. */
static inline rc_trace_result *tg_trace(const rc_mesh *m, const double *spec, const double *phong,
                                        size_t nmat, const rc_trace_options *opt) {
  rc_trace_result *r = NULL;
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_trace_compute(&r, m, spec, phong, nmat, opt, &err), &err, "rc_trace_compute");
  return r;
}

static inline rc_trace_parts *tg_parts(const rc_trace_result *r, const rc_mesh *m, int which) {
  rc_trace_parts *p = NULL;
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_trace_aggregate(&p, r, m, which, &err), &err, "rc_trace_aggregate");
  return p;
}

/* Print one validation line: case, got, want, relative error, sigma. */
static inline void tg_report(const char *what, double got, double want, double sigma) {
  printf("  %-44s got %.6f want %.6f  rel.err %+.3e  sigma %.2e (%.1f sigma)\n", what, got, want,
         (got - want) / want, sigma, sigma > 0 ? fabs(got - want) / sigma : 0.0);
}

#endif /* TRACE_GEOM_H */
