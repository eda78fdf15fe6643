/*
 * test_tess_input.c -- tessellation of what a scene may give (src/mesh/rc_tess.c):
 * polygons (valid ones against the shoelace area, every refusal), invalid
 * primitive parameters, the facet limit, whole scenes, counts that would
 * overflow, and mesh files.  Expected values computed here (tess_check.h).
 */

#include "tess_check.h"

static double shoelace(const double *pts, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double *a = pts + 3 * i, *b = pts + 3 * ((i + 1) % n);
    s += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * s;
}

static rc_status poly_status(double *pts, size_t n, long line, rc_error *err) {
  rc_scene_primitive p = prim(RC_PRIM_POLYGON, line);
  p.points = pts;
  p.npoints = n;
  rc_mesh *m = NULL;
  rc_error_clear(err);
  rc_status st = rc_mesh_create(&m, 0, err);
  if (st == RC_OK) {
    st = rc_mesh_tess_primitive(m, &p, err);
    RC_CHECK(st == RC_OK || m->nfacet == 0, "failed polygon left %zu facets", m->nfacet);
  }
  rc_mesh_destroy(&m);
  return st;
}

static void test_polygon(void) {
  /* L shape, anticlockwise in xy: front +z */
  double L[] = {0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0};
  rc_scene_primitive p = prim(RC_PRIM_POLYGON, 20);
  p.points = L;
  p.npoints = 6;
  g_poly_normal = rc_v3(0, 0, 1);
  RC_CHECK(rc_mesh_tess_count(&p) == 4.0, "L count %g", rc_mesh_tess_count(&p));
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
  RC_CHECK(rc_mesh_tess_count(&p) == (double)(nc - 2), "comb count %g of %zu",
           rc_mesh_tess_count(&p), nc);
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
  RC_CHECK(rc_mesh_tess_count(&p) == 6.0, "tilted L count %g (8 distinct points)",
           rc_mesh_tess_count(&p));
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
    RC_CHECK(rc_mesh_tess_count(&p) == 2.0, "hypotenuse polygon count %g", rc_mesh_tess_count(&p));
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
  rc_scene_primitive s = prim(RC_PRIM_SPHERE, 41);
  s.radius = -1.0;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_tess_primitive(m, &s, &err) == RC_ERR_INPUT && err.line == 41,
           "negative radius: %s", err.message);
  rc_scene_primitive c = prim(RC_PRIM_CYLINDER, 42);
  c.radius = 1;
  c.length = 1;
  c.segments = 2;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_tess_primitive(m, &c, &err) == RC_ERR_INPUT && err.line == 42, "2 segments: %s",
           err.message);
  c.segments = 0;
  c.max_edge = 0.0;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_tess_primitive(m, &c, &err) == RC_ERR_INPUT && err.line == 42, "max_edge 0: %s",
           err.message);
  rc_scene_primitive d = prim(RC_PRIM_DISK, 43);
  d.radius = 1;
  d.inner_radius = 1;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_tess_primitive(m, &d, &err) == RC_ERR_INPUT && err.line == 43,
           "inner radius = radius: %s", err.message);
  RC_CHECK(m->nfacet == 0 && m->nvert == 0, "failures added nothing (%zu facets)", m->nfacet);
  rc_mesh_destroy(&m);
}

static void test_limits(void) {
  rc_error err;
  /* huge resolution: RC_ERR_LIMIT before any mesh exists */
  rc_scene_primitive prims[2];
  prims[0] = prim(RC_PRIM_RECTANGLE, 50);
  prims[0].size[0] = prims[0].size[1] = 1.0;
  prims[1] = prim(RC_PRIM_SPHERE, 52);
  prims[1].radius = 1.0;
  prims[1].segments = 100000;
  prims[1].divisions[0] = 100000;
  rc_scene_part part;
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
  rc_status st = rc_mesh_tess_scene(&out, &sc, NULL, &err);
  double dt = now_s() - t0;
  RC_CHECK(st == RC_ERR_LIMIT && err.line == 52 && strcmp(err.file, TEST_FILE) == 0,
           "huge sphere: status %d line %ld: %s", st, err.line, err.message);
  RC_CHECK(out == NULL, "no mesh on failure");
  RC_CHECK(dt < 0.5, "the limit is found before allocating (took %.3g s)", dt);
  RC_CHECK(strstr(err.message, "2e+10") != NULL && strstr(err.message, "in total") != NULL,
           "message gives the scene's total: %s", err.message);

  /* the running count crosses the limit at the third primitive */
  rc_scene_primitive three[3];
  for (int i = 0; i < 3; i++) {
    three[i] = prim(RC_PRIM_RECTANGLE, 60 + i);
    three[i].size[0] = three[i].size[1] = 1.0;
    three[i].divisions[0] = 4;
    three[i].divisions[1] = 5; /* 40 facets */
  }
  part.prims = three;
  part.nprims = 3;
  rc_mesh_tess_options opt;
  rc_mesh_tess_options_default(&opt);
  RC_CHECK(opt.max_facets == RC_MESH_DEFAULT_MAX_FACETS, "default limit %zu", opt.max_facets);
  opt.max_facets = 100;
  rc_error_clear(&err);
  st = rc_mesh_tess_scene(&out, &sc, &opt, &err);
  RC_CHECK(st == RC_ERR_LIMIT && err.line == 62 && out == NULL &&
               strstr(err.message, "120 facets in total") != NULL,
           "running limit: %d line %ld: %s", st, err.line, err.message);
  opt.max_facets = 120;
  rc_error_clear(&err);
  st = rc_mesh_tess_scene(&out, &sc, &opt, &err);
  RC_CHECK(st == RC_OK && out != NULL && out->nfacet == 120, "exactly at the limit: %d %s", st,
           err.message);
  rc_mesh_destroy(&out);

  /* rc_mesh_tess_primitive alone watches the mesh's limit */
  rc_mesh *m = NULL;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_create(&m, 50, &err) == RC_OK, "create");
  if (m != NULL) {
    rc_scene_primitive c = prim(RC_PRIM_CYLINDER, 70);
    c.radius = 1;
    c.length = 1;
    c.segments = 100;
    rc_error_clear(&err);
    st = rc_mesh_tess_primitive(m, &c, &err);
    RC_CHECK(st == RC_ERR_LIMIT && err.line == 70 && m->nfacet == 0,
             "primitive over the limit: %d line %ld %zu facets: %s", st, err.line, m->nfacet,
             err.message);
    rc_mesh_destroy(&m);
  }
}

static void test_scene(void) {
  rc_scene_primitive a[2], b[1];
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
  rc_scene_part parts[2];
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
  rc_status st = rc_mesh_tess_scene(&m, &sc, NULL, &err);
  RC_CHECK(st == RC_OK && m != NULL, "scene: %s", err.message);
  if (m == NULL) {
    return;
  }
  size_t n0 = (size_t)rc_mesh_tess_count(&a[0]), n1 = (size_t)rc_mesh_tess_count(&a[1]);
  size_t n2 = (size_t)rc_mesh_tess_count(&b[0]);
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
  rc_scene_primitive sphere = prim(RC_PRIM_SPHERE, 90), box = prim(RC_PRIM_BOX, 91);
  sphere.radius = 4e125;
  sphere.segments = 8;
  sphere.divisions[0] = 4;
  sphere.closed = 1;
  box.size[0] = box.size[1] = box.size[2] = 1e300;
  box.divisions[0] = box.divisions[1] = box.divisions[2] = 1;
  box.closed = 1;
  const rc_scene_primitive *cases[2] = {&sphere, &box};
  for (int k = 0; k < 2; k++) {
    rc_scene_part part;
    memset(&part, 0, sizeof part);
    part.name = "huge";
    part.prims = (rc_scene_primitive *)cases[k];
    part.nprims = 1;
    rc_scene sc;
    memset(&sc, 0, sizeof sc);
    sc.file = TEST_FILE;
    sc.parts = &part;
    sc.nparts = 1;
    rc_mesh *m = NULL;
    rc_error err;
    rc_error_clear(&err);
    rc_status st = rc_mesh_tess_scene(&m, &sc, NULL, &err);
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
  rc_scene_primitive p = prim(RC_PRIM_MESH, 90);
  p.mesh_file = path;
  p.scale = 2.5;
  p.xform = test_xform();
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_create(&m, 0, &err) == RC_OK, "create");
  rc_mesh_set_attributes(m, 0, 4, 5, RC_SIDE_FRONT);
  rc_status st = rc_mesh_tess_primitive(m, &p, &err);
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
  st = rc_mesh_tess_primitive(m, &p, &err);
  RC_CHECK(st == RC_ERR_INPUT && m->nfacet == 4, "missing mesh file: %d: %s", st, err.message);
  rc_mesh_destroy(&m);
}

int main(void) {
  double t0 = now_s();
  test_polygon();
  test_invalid();
  test_limits();
  test_scene();
  test_mesh_file();
  test_overflow();
  double dt = now_s() - t0;
  printf("  run time %.3f s\n", dt);
  RC_CHECK(dt < TIME_LIMIT_S, "the test took %.3g s (limit %g s)", dt, TIME_LIMIT_S);
  return rc_test_summary("tess_input");
}
