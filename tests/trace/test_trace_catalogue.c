/*
 * test_trace_catalogue.c -- diffuse view factors of catalogue configurations
 * against their closed forms (Howell's catalogue numbering), evaluated here.
 * Each case traces at the default 1000 rays per face unless noted, checks
 * the per-part factor to 0.5 % relative, and prints the error with the
 * tracer's own standard error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rc_test.h"
#include "trace_geom.h"

/* C-11: directly opposed parallel rectangles a x b at distance c. */
static double f_parallel_rect(double a, double b, double c) {
  double X = a / c, Y = b / c;
  double s = log(sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y))) +
             X * sqrt(1 + Y * Y) * atan(X / sqrt(1 + Y * Y)) +
             Y * sqrt(1 + X * X) * atan(Y / sqrt(1 + X * X)) - X * atan(X) - Y * atan(Y);
  return 2.0 / (RC_PI * X * Y) * s;
}

/* C-14: perpendicular rectangles with a common edge of length l; emitter of
 * width w, receiver of height h. */
static double f_perp_rect(double w, double h, double l) {
  double W = w / l, H = h / l, W2 = W * W, H2 = H * H, R = sqrt(W2 + H2);
  double A = (1 + W2) * (1 + H2) / (1 + W2 + H2);
  double B = W2 * (1 + W2 + H2) / ((1 + W2) * (W2 + H2));
  double C = H2 * (1 + H2 + W2) / ((1 + H2) * (H2 + W2));
  double s = W * atan(1 / W) + H * atan(1 / H) - R * atan(1 / R) +
             0.25 * (log(A) + W2 * log(B) + H2 * log(C));
  return s / (RC_PI * W);
}

/* C-41: coaxial parallel disks, radii r1 (emitter), r2, distance h. */
static double f_coax_disks(double r1, double r2, double h) {
  double R1 = r1 / h, R2 = r2 / h;
  double S = 1 + (1 + R2 * R2) / (R1 * R1);
  return 0.5 * (S - sqrt(S * S - 4 * (r2 / r1) * (r2 / r1)));
}

/* Differential area parallel to a disk of radius r at height h, offset a
 * from its axis (a = 0: r^2 / (r^2 + h^2)). */
static double f_point_disk(double r, double h, double a) {
  double s = h * h + a * a + r * r;
  return 0.5 * (1.0 - (h * h + a * a - r * r) / sqrt(s * s - 4 * a * a * r * r));
}

/* Two infinitely long parallel cylinders of radius r, surfaces s apart. */
static double f_cylinders(double r, double s) {
  double X = 1 + s / (2 * r);
  return (sqrt(X * X - 1) + asin(1 / X) - X) / RC_PI;
}

/* The same by Hottel's crossed strings, from the geometry: circles of
 * radius r at centre distance D, F = (crossed - uncrossed) / (2 L1) with
 * L1 = 2 pi r.  Uncrossed: the two outer tangents, length D each.  Crossed:
 * from the top of circle 1 (an outer tangent point) the string wraps the
 * arc pi/2 - beta to the inner tangent point (cos beta = 2r/D: the radius
 * to it makes angle beta with the line of centres), runs along the inner
 * tangent (length sqrt(D^2 - 4r^2)) and wraps the same arc on circle 2 to
 * its bottom; two such strings. */
static double f_cylinders_strings(double r, double s) {
  double D = 2 * r + s;
  double t = sqrt(D * D - 4 * r * r);
  double beta = acos(2 * r / D);
  double crossed = 2 * (t + 2 * r * (RC_PI / 2 - beta));
  double uncrossed = 2 * D;
  return (crossed - uncrossed) / (2 * 2 * RC_PI * r);
}

static rc_trace_options opts(size_t rays, int threads) {
  rc_trace_options o;
  rc_trace_options_default(&o);
  o.rays = rays;
  o.threads = threads;
  return o;
}

static void check_case(const char *what, double got, double want, double sigma, double tol) {
  tg_report(what, got, want, sigma);
  RC_CHECK_CLOSE(got, want, tol, 0.0, what);
}

/* C-11: 2 x 1 rectangles at distance 1 */
static void check_c11(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(2, 0, 0), rc_v3(0, 1, 0), 16, 8);
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 1), rc_v3(0, 1, 0), rc_v3(2, 0, 0), 16, 8);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  double want = f_parallel_rect(2, 1, 1);
  check_case("C-11 parallel rectangles 2x1, c = 1: F12", p->F[1], want, p->F_err[1], 5e-3);
  check_case("C-11 parallel rectangles 2x1, c = 1: F21", p->F[2], want, p->F_err[2], 5e-3);
  RC_CHECK_CLOSE(p->escape[0], 1 - want, 5e-3, 0.0, "C-11 escape");
  /* faces: the receiver's front faces the emitter, so every hit of an
   * emitter face is on an even (front) face of a receiver facet, and
   * every hit from the receiver on an emitter's front */
  {
    const rc_trace_channel *c = rc_trace_channel_get(r, RC_TRACE_DIRECT);
    int front = 1, back_empty = 1;
    for (size_t i = 0; i < r->nface; i++) {
      for (size_t k = c->row[i]; k < c->row[i + 1]; k++) {
        front &= (c->col[k] & 1u) == 0 && (c->col[k] >> 1) / 256 != (i >> 1) / 256;
      }
      back_empty &= (i & 1) == 0 || (c->row[i + 1] == c->row[i] && !r->active[i]);
    }
    RC_CHECK(front, "hits land on front faces of the other rectangle");
    RC_CHECK(back_empty, "inactive back faces have empty rows");
  }
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

/* C-14: emitter w = 1 (z = 0 plane, x in [0,1]), receiver h = 2 (x = 0
 * plane, z in [0, 2]), common edge along y of length l = 1.5 */
static void check_c14(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1.5, 0), 8, 12);
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(0, 1.5, 0), rc_v3(0, 0, 2), 12, 16);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  check_case("C-14 perpendicular rectangles: F12", p->F[1], f_perp_rect(1, 2, 1.5), p->F_err[1],
             5e-3);
  check_case("C-14 perpendicular rectangles: F21", p->F[2], f_perp_rect(2, 1, 1.5), p->F_err[2],
             5e-3);
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

/* C-41: disks r1 = 1 (z = 0, facing +z) and r2 = 0.7 (z = 0.8, facing
 * -z); 256 segments (polygon area 1 - 1e-4 of the circle's) */
static void check_c41(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_disk(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 1.0, 256, 2);
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_disk(m, rc_v3(0, 0, 0.8), rc_v3(0, 1, 0), rc_v3(1, 0, 0), 0.7, 256, 2);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  check_case("C-41 coaxial disks r1 1, r2 0.7, h 0.8: F12", p->F[1], f_coax_disks(1, 0.7, 0.8),
             p->F_err[1], 5e-3);
  check_case("C-41 coaxial disks: F21", p->F[2], f_coax_disks(0.7, 1, 0.8), p->F_err[2], 5e-3);
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

/* differential area to a coaxial disk, on and off axis: one tiny
 * emitter (2e-3 across, centroid at the stated point) traced with 16000
 * rays (a point has no area to average over, so all the rays go into
 * the direction integral) */
static void check_point_disk(void) {
  rc_trace_options o4 = opts(16000, 2);
  double h = 1.0, R = 0.8, offs[2] = {0.0, 0.6}, s = 1e-3;
  for (int k = 0; k < 2; k++) {
    rc_mesh *m = tg_mesh();
    tg_part(m, 0, 0, RC_SIDE_FRONT);
    double a = offs[k];
    uint32_t v0 = tg_vert(m, rc_v3(a - s, -s, 0)), v1 = tg_vert(m, rc_v3(a + s, -s, 0)),
             v2 = tg_vert(m, rc_v3(a, 2 * s, 0));
    tg_tri(m, v0, v1, v2);
    tg_part(m, 0, 0, 0);
    tg_disk(m, rc_v3(0, 0, h), rc_v3(0, 1, 0), rc_v3(1, 0, 0), R, 512, 1);
    tg_end(m);
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o4);
    rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
    check_case(k == 0 ? "point to coaxial disk, on axis (16000 rays)"
                      : "point to disk, 0.6 off axis (16000 rays)",
               p->F[1], f_point_disk(R, h, a), p->F_err[1], 5e-3);
    rc_trace_parts_destroy(&p);
    rc_trace_destroy(&r);
    rc_mesh_destroy(&m);
  }
}

/* concentric spheres r1 = 0.5 (outward) inside r2 = 1 (inward):
 * F_12 = 1, F_21 = (r1/r2)^2, F_22 = 1 - (r1/r2)^2.  The two inscribed
 * polyhedra are similar (same angles), so their area ratio is exactly
 * 1/4 and, the inner body being convex, F_21 = A_1 / A_2 = 1/4 holds
 * for them exactly too. */
static void check_concentric_spheres(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_sphere(m, rc_v3(0, 0, 0), 0.5, 24, 48, 1);
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_sphere(m, rc_v3(0, 0, 0), 1.0, 24, 48, 0);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  check_case("concentric spheres F_12", p->F[1], 1.0, p->F_err[1], 5e-3);
  check_case("concentric spheres F_21", p->F[2], 0.25, p->F_err[2], 5e-3);
  check_case("concentric spheres F_22", p->F[3], 0.75, p->F_err[3], 5e-3);
  {
    const rc_trace_channel *c = rc_trace_channel_get(r, RC_TRACE_DIRECT);
    int closed = 1;
    for (size_t i = 0; i < r->nface; i++) {
      closed &= c->escape[i] == 0.0;
    }
    RC_CHECK(closed, "closed: E_i = 0 exactly on every face");
    RC_CHECK(fabs(p->escape[0]) < 1e-13 && fabs(p->escape[1]) < 1e-13, "closed: part escape %g %g",
             p->escape[0], p->escape[1]);
  }
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

/* interior of a sphere (24 bands x 48), split into the polar cap
 * theta < 60 deg (the first 8 bands: facets [0, 15 * 48)) and the rest:
 * F_ij = A_j / A for every pair */
/* 0, or 1 when out of memory */
static int check_sphere_interior(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_sphere(m, rc_v3(0, 0, 0), 1.0, 24, 48, 0);
  tg_end(m);
  size_t ncap = 15 * 48;
  for (size_t f = 0; f < m->nfacet; f++) {
    m->part[f] = f < ncap ? 0u : 1u;
  }
  size_t *pf = realloc(m->part_first, 3 * sizeof *pf);
  if (pf == NULL) {
    return 1;
  }
  m->part_first = pf;
  pf[0] = 0;
  pf[1] = ncap;
  pf[2] = m->nfacet;
  m->npart = 2;
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  double A = p->area[0] + p->area[1];
  check_case("sphere interior cap -> rest", p->F[1], p->area[1] / A, p->F_err[1], 5e-3);
  check_case("sphere interior rest -> cap", p->F[2], p->area[0] / A, p->F_err[2], 5e-3);
  check_case("sphere interior cap -> cap", p->F[0], p->area[0] / A, p->F_err[0], 5e-3);
  {
    const rc_trace_channel *c = rc_trace_channel_get(r, RC_TRACE_DIRECT);
    int closed = 1;
    for (size_t i = 0; i < r->nface; i++) {
      closed &= c->escape[i] == 0.0;
    }
    RC_CHECK(closed, "closed: E_i = 0 exactly on every face");
    RC_CHECK(fabs(p->escape[0]) < 1e-13 && fabs(p->escape[1]) < 1e-13, "closed: part escape %g %g",
             p->escape[0], p->escape[1]);
  }
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
  return 0;
}

/* two long parallel cylinders, r = 1, gap s = 1.5, length 60; only the
 * middle band |z| < 0.5 of cylinder 1 emits (part 0); the rest of
 * cylinder 1 (part 1, inactive) and cylinder 2 (part 2, inactive)
 * block and receive. The ends beyond |z| = 30 carry < 2e-4 of the
 * infinite-cylinder factor (estimate (4/(3 pi)) (D/Z)^3). */
static void check_cylinders(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_cylinder(m, 0, 0, 1, -0.5, 0.5, 256, 2);
  tg_part(m, 0, 0, 0);
  tg_cylinder(m, 0, 0, 1, -30, -0.5, 256, 1);
  tg_cylinder(m, 0, 0, 1, 0.5, 30, 256, 1);
  tg_part(m, 0, 0, 0);
  tg_cylinder(m, 3.5, 0, 1, -30, 30, 256, 1);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  check_case("parallel cylinders r 1, gap 1.5", p->F[2], f_cylinders(1, 1.5), p->F_err[2], 5e-3);
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

int main(void) {
  rc_trace_options o = opts(1000, 2);

  /* sanity of the reference formulas: catalogue values for unit squares */
  RC_CHECK_CLOSE(f_parallel_rect(1, 1, 1), 0.19982, 5e-5, 0.0, "C-11 unit squares");
  RC_CHECK_CLOSE(f_perp_rect(1, 1, 1), 0.20004, 5e-5, 0.0, "C-14 unit squares");
  RC_CHECK_CLOSE(f_coax_disks(1, 1, 1), 0.38197, 5e-5, 0.0, "C-41 r = h");
  RC_CHECK_CLOSE(f_cylinders(1, 0), 0.5 - 1 / RC_PI, 1e-12, 0.0, "touching cylinders");
  RC_CHECK_CLOSE(f_cylinders_strings(1, 1.5), f_cylinders(1, 1.5), 1e-12, 0.0,
                 "crossed strings agree");
  RC_CHECK_CLOSE(f_point_disk(1, 2, 0), 1.0 / 5.0, 1e-14, 0.0, "point-disk on axis");

  printf("catalogue view factors (%zu rays/face):\n", o.rays);
  check_c11(&o);
  check_c14(&o);
  check_c41(&o);
  check_point_disk();
  check_concentric_spheres(&o);
  if (check_sphere_interior(&o) != 0) {
    return 1;
  }
  check_cylinders(&o);
  return rc_test_summary("trace_catalogue");
}
