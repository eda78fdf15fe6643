/*
 * test_tessellate.c -- tessellation of scene primitives (src/mesh/rc_tess.c).
 *
 * Primitives are built directly as rc_scene_primitive structs.  Every expected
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

#include "tess_check.h"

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
  rc_mesh_tess_resolution res;
  double e = 0.1;
  rc_scene_primitive c = prim(RC_PRIM_CYLINDER, 1);
  c.radius = 1.0;
  c.length = 2.0;
  c.max_edge = e;
  rc_mesh_tess_resolve(&res, &c);
  RC_CHECK(res.segments == rule(2 * RC_PI, e, 12), "cylinder segments %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(2.0, e, 1), "cylinder divisions %d", res.divisions[0]);
  RC_CHECK(res.rings == rule(1.0, e, 1), "cylinder rings %d", res.rings);
  c.max_edge = 10.0;
  rc_mesh_tess_resolve(&res, &c);
  RC_CHECK(res.segments == 12 && res.divisions[0] == 1 && res.rings == 1,
           "coarse cylinder: %d %d %d", res.segments, res.divisions[0], res.rings);
  c.segments = 7;
  c.divisions[0] = 5;
  c.rings = 3;
  rc_mesh_tess_resolve(&res, &c);
  RC_CHECK(res.segments == 7 && res.divisions[0] == 5 && res.rings == 3,
           "given counts are kept: %d %d %d", res.segments, res.divisions[0], res.rings);

  rc_scene_primitive s = prim(RC_PRIM_SPHERE, 1);
  s.radius = 0.5;
  rc_mesh_tess_resolve(&res, &s);
  RC_CHECK(res.segments == rule(RC_PI, 0.1, 12), "sphere segments %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(RC_PI * 0.5, 0.1, 6), "sphere bands %d", res.divisions[0]);
  s.max_edge = 5.0;
  rc_mesh_tess_resolve(&res, &s);
  RC_CHECK(res.segments == 12 && res.divisions[0] == 6, "coarse sphere %d %d", res.segments,
           res.divisions[0]);

  rc_scene_primitive k = prim(RC_PRIM_CONE, 1);
  k.radius = 1.0;
  k.top_radius = 2.5;
  k.length = 2.0;
  k.max_edge = 0.07;
  rc_mesh_tess_resolve(&res, &k);
  RC_CHECK(res.segments == rule(2 * RC_PI * 2.5, 0.07, 12), "cone segments %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(2.5, 0.07, 1), "cone slant divisions %d", res.divisions[0]);
  RC_CHECK(res.rings == rule(2.5, 0.07, 1), "cone rings %d", res.rings);

  rc_scene_primitive pr = prim(RC_PRIM_PRISM, 1);
  pr.nsides = 6;
  pr.radius = 1.0;
  pr.length = 0.5;
  pr.max_edge = 0.3;
  rc_mesh_tess_resolve(&res, &pr);
  RC_CHECK(res.segments == rule(1.0, 0.3, 1), "prism per-side %d", res.segments);
  RC_CHECK(res.divisions[0] == rule(0.5, 0.3, 1), "prism divisions %d", res.divisions[0]);
  RC_CHECK(res.rings == rule(1.0, 0.3, 1), "prism rings %d", res.rings);

  rc_scene_primitive d = prim(RC_PRIM_DISK, 1);
  d.radius = 1.0;
  d.inner_radius = 0.4;
  d.max_edge = 0.05;
  rc_mesh_tess_resolve(&res, &d);
  RC_CHECK(res.segments == rule(2 * RC_PI, 0.05, 12) && res.rings == rule(0.6, 0.05, 1),
           "annulus %d %d", res.segments, res.rings);

  rc_scene_primitive pb = prim(RC_PRIM_PARABOLOID, 1);
  pb.diameter = 3.0;
  pb.focal_length = 0.4;
  pb.max_edge = 0.05;
  rc_mesh_tess_resolve(&res, &pb);
  RC_CHECK(res.segments == rule(3.0 * RC_PI, 0.05, 12), "paraboloid segments %d", res.segments);
  RC_CHECK(res.rings == rule(simpson_arc(1.5, 0.4), 0.05, 1), "paraboloid rings %d (arc %.6g)",
           res.rings, simpson_arc(1.5, 0.4));

  rc_scene_primitive b = prim(RC_PRIM_BOX, 1);
  b.size[0] = 0.3;
  b.size[1] = 1.0;
  b.size[2] = 0.05;
  rc_mesh_tess_resolve(&res, &b);
  RC_CHECK(res.divisions[0] == 3 && res.divisions[1] == 10 && res.divisions[2] == 1, "box %d %d %d",
           res.divisions[0], res.divisions[1], res.divisions[2]);
  rc_scene_primitive r = prim(RC_PRIM_RECTANGLE, 1);
  r.size[0] = 0.7;
  r.size[1] = 0.25;
  rc_mesh_tess_resolve(&res, &r);
  RC_CHECK(res.divisions[0] == 7 && res.divisions[1] == 3, "rectangle %d %d", res.divisions[0],
           res.divisions[1]);
}

/* Explicit resolutions: facet counts from the resolution and exact areas of
 * the inscribed polyhedra. */
/* The round primitives and the prism: counts and the exact areas of the
 * inscribed polyhedra. */
static void test_exact(void) {
  char name[128];
  /* cylinder, caps both */
  {
    rc_scene_primitive p = prim(RC_PRIM_CYLINDER, 3);
    p.radius = 0.7;
    p.length = 1.3;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    int S = 16, D = 3, K = 2;
    p.segments = S;
    p.divisions[0] = D;
    p.rings = K;
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0 * S * D + 2.0 * S * (2 * K - 1), "cylinder count %g",
             rc_mesh_tess_count(&p));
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
    rc_scene_primitive p = prim(RC_PRIM_CONE, 4);
    p.radius = 1.0;
    p.top_radius = 0.4;
    p.length = 1.5;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    int S = 20, D = 4, K = 3;
    p.segments = S;
    p.divisions[0] = D;
    p.rings = K;
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0 * S * D + 2.0 * S * (2 * K - 1), "frustum count %g",
             rc_mesh_tess_count(&p));
    double a = check_both("frustum", p, 1, 2.0);
    double r[2] = {p.radius, p.top_radius}, z[2] = {0.0, p.length};
    double want =
        revolution_area(S, 2, r, z) +
        (S / 2.0) * sin(2 * RC_PI / S) * (p.radius * p.radius + p.top_radius * p.top_radius);
    RC_CHECK_CLOSE(a, want, 1e-12, 0.0, "inscribed frustum area");
    p.top_radius = 0.0;
    p.caps = RC_CAPS_BOTTOM;
    RC_CHECK(rc_mesh_tess_count(&p) == S * (2.0 * D - 1) + S * (2.0 * K - 1), "apex cone count %g",
             rc_mesh_tess_count(&p));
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
    rc_scene_primitive p = prim(RC_PRIM_DISK, 5);
    p.radius = 1.2;
    int S = 24, K = 3;
    p.segments = S;
    p.rings = K;
    RC_CHECK(rc_mesh_tess_count(&p) == S * (2.0 * K - 1), "disk count %g", rc_mesh_tess_count(&p));
    double a = check_both("disk", p, 0, 2.0);
    RC_CHECK_CLOSE(a, (S / 2.0) * sin(2 * RC_PI / S) * 1.44, 1e-12, 0.0, "inscribed disk area");
    p.inner_radius = 0.5;
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0 * S * K, "annulus count %g", rc_mesh_tess_count(&p));
    a = check_both("annulus", p, 0, 2.0);
    RC_CHECK_CLOSE(a, (S / 2.0) * sin(2 * RC_PI / S) * (1.44 - 0.25), 1e-12, 0.0,
                   "inscribed annulus area");
  }
  /* prism: exact for any resolution */
  for (int res = 1; res <= 3; res++) {
    rc_scene_primitive p = prim(RC_PRIM_PRISM, 6);
    p.nsides = 3 + 2 * res;
    p.radius = 0.9;
    p.length = 1.7;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    p.segments = res;
    p.divisions[0] = 2 * res;
    p.rings = res;
    double n = p.nsides, S = n * res;
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0 * S * 2 * res + 2.0 * S * (2 * res - 1),
             "prism count %g", rc_mesh_tess_count(&p));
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
    rc_scene_primitive p = prim(RC_PRIM_SPHERE, 7);
    p.radius = 0.8;
    p.closed = 1;
    int S = 10, B = 7;
    p.segments = S;
    p.divisions[0] = B;
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0 * S * (B - 1), "sphere count %g",
             rc_mesh_tess_count(&p));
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
    rc_scene_primitive p = prim(RC_PRIM_PARABOLOID, 8);
    p.diameter = 2.0;
    p.focal_length = 0.6;
    int S = 18, K = 5;
    p.segments = S;
    p.rings = K;
    RC_CHECK(rc_mesh_tess_count(&p) == S * (2.0 * K - 1), "paraboloid count %g",
             rc_mesh_tess_count(&p));
    check_both("paraboloid", p, 0, 1.0);
  }
}

/* Rectangle and box: exact areas and counts at every resolution. */
static void test_exact_flat(void) {
  char name[128];
  /* rectangle and box: exact */
  for (int res = 1; res <= 3; res++) {
    rc_scene_primitive p = prim(RC_PRIM_RECTANGLE, 9);
    p.size[0] = 1.5;
    p.size[1] = 0.4;
    p.divisions[0] = res;
    p.divisions[1] = 2 * res + 1;
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0 * res * (2 * res + 1), "rectangle count %g",
             rc_mesh_tess_count(&p));
    double a = check_both("rectangle", p, 0, 2.0);
    RC_CHECK_CLOSE(a, 1.5 * 0.4, 1e-12, 0.0, "rectangle area");
    rc_scene_primitive b = prim(RC_PRIM_BOX, 10);
    b.size[0] = 1.5;
    b.size[1] = 0.4;
    b.size[2] = 0.8;
    b.closed = 1;
    int nx = res, ny = res + 1, nz = 2 * res + 1;
    b.divisions[0] = nx;
    b.divisions[1] = ny;
    b.divisions[2] = nz;
    RC_CHECK(rc_mesh_tess_count(&b) == 4.0 * (nx * ny + ny * nz + nz * nx), "box count %g",
             rc_mesh_tess_count(&b));
    snprintf(name, sizeof name, "box %dx%dx%d", nx, ny, nz);
    a = check_both(name, b, 1, 2.0);
    RC_CHECK_CLOSE(a, 2 * (1.5 * 0.4 + 0.4 * 0.8 + 0.8 * 1.5), 1e-12, 0.0, "box area");
  }
}

/* Area convergence as max_edge falls; the error must fall at every step and
 * at the finest be below (h / R)^2 / 2 relative (the inscribed-facet error
 * is O(h^2 / R^2) with a constant well below 1/2 for these shapes). */
static void converge(const char *name, rc_scene_primitive p, double want, double R, int closed) {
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
    rc_scene_primitive p = prim(RC_PRIM_CYLINDER, 11);
    p.radius = 0.6;
    p.length = 1.1;
    p.caps = RC_CAPS_BOTH;
    p.closed = 1;
    p.xform = x;
    double want = 2 * RC_PI * 0.6 * 1.1 + 2 * RC_PI * 0.36;
    converge("cylinder + caps", p, want, 0.6, 1);
  }
  {
    rc_scene_primitive p = prim(RC_PRIM_CONE, 12);
    double r1 = 0.8, r2 = 0.3, L = 1.2;
    p.radius = r1;
    p.top_radius = r2;
    p.length = L;
    converge("cone frustum (open)", p, RC_PI * (r1 + r2) * sqrt((r1 - r2) * (r1 - r2) + L * L), r1,
             0);
  }
  {
    rc_scene_primitive p = prim(RC_PRIM_SPHERE, 13);
    p.radius = 0.75;
    p.closed = 1;
    p.xform = x;
    converge("sphere", p, 4 * RC_PI * 0.75 * 0.75, 0.75, 1);
  }
  {
    rc_scene_primitive p = prim(RC_PRIM_PARABOLOID, 14);
    double D = 2.0, f = 0.5, R = D / 2;
    p.diameter = D;
    p.focal_length = f;
    p.xform = x;
    double want = (8 * RC_PI * f * f / 3) * (pow(1 + R * R / (4 * f * f), 1.5) - 1);
    converge("paraboloid", p, want, R, 0);
  }
  {
    rc_scene_primitive p = prim(RC_PRIM_DISK, 15);
    p.radius = 1.0;
    p.inner_radius = 0.35;
    converge("annulus", p, RC_PI * (1.0 - 0.35 * 0.35), 1.0, 0);
  }
  /* flat primitives: exact at every derived resolution */
  double edges[3] = {0.5, 0.2, 0.07};
  for (int i = 0; i < 3; i++) {
    rc_scene_primitive pr = prim(RC_PRIM_PRISM, 16);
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
    rc_scene_primitive b = prim(RC_PRIM_BOX, 17);
    b.size[0] = 0.45;
    b.size[1] = 1.05;
    b.size[2] = 0.3;
    b.closed = 1;
    b.max_edge = edges[i];
    b.xform = x;
    RC_CHECK_CLOSE(check_geometry("box derived", &b, 1, 2.0),
                   2 * (0.45 * 1.05 + 1.05 * 0.3 + 0.3 * 0.45), 1e-12, 0.0, "box area (exact)");
    rc_scene_primitive r = prim(RC_PRIM_RECTANGLE, 18);
    r.size[0] = 2.0;
    r.size[1] = 0.33;
    r.max_edge = edges[i];
    r.xform = x;
    RC_CHECK_CLOSE(check_geometry("rectangle derived", &r, 0, 3.0), 2.0 * 0.33, 1e-12, 0.0,
                   "rectangle area (exact)");
  }
}

/* Shoelace area of a polygon in the xy-plane (coordinates x, y, z). */

int main(void) {
  double t0 = now_s();
  test_resolve();
  test_exact();
  test_exact_flat();
  test_convergence();
  double dt = now_s() - t0;
  printf("  run time %.3f s\n", dt);
  RC_CHECK(dt < TIME_LIMIT_S, "the test took %.3g s (limit %g s)", dt, TIME_LIMIT_S);
  return rc_test_summary("tessellate");
}
