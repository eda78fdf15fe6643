/*
 * test_vtu.c -- writes the .vtu that tests/vtu_check.py reads back with VTK,
 * and checks the writer's failure modes itself.
 *
 * Usage: test_vtu OUT.vtu.  The mesh (which vtu_check.py rebuilds with the
 * same formulas) is
 *   part 0: a 4 x 3 grid, vertex (i, j) = (0.5 i, 0.25 j, 0.1 i j), facets
 *           (a, b, c), (a, c, d) per cell, front material 1, back 2, sides 1;
 *   part 1: the regular tetrahedron (+-1, +-1, +-1) (even sign changes)
 *           shifted by +5 in x, front = back material 3, sides 3;
 * with extra cell fields
 *   "temperature_K"  scalar  250 + 0.5 f + 1/3
 *   "force_N"        vector  (0.1 f, -2 f, 1 / (f + 1))
 *   "q<net>&W"       scalar  -f (a name with XML metacharacters).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/rc_vtu.h"
#include "rc_test.h"
#include "scene/rc_scene.h"

#define NX 4
#define NY 3

static void ok(rc_status st, const rc_error *err, const char *what) {
  RC_CHECK(st == RC_OK, "%s: %s", what, err->message);
}

static rc_mesh *build(void) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  ok(rc_mesh_create(&m, 0, &err), &err, "create");
  if (m == NULL) {
    return NULL;
  }
  ok(rc_mesh_begin_part(m, &err), &err, "part 0");
  rc_mesh_set_attributes(m, 0, 1, 2, RC_SIDE_FRONT);
  for (int j = 0; j <= NY; j++) {
    for (int i = 0; i <= NX; i++) {
      ok(rc_mesh_add_vertex(m, rc_v3(0.5 * i, 0.25 * j, 0.1 * i * j), NULL, &err), &err, "v");
    }
  }
  for (int j = 0; j < NY; j++) {
    for (int i = 0; i < NX; i++) {
      uint32_t a = (uint32_t)(j * (NX + 1) + i), b = a + 1, c = b + NX + 1, d = a + NX + 1;
      ok(rc_mesh_add_facet(m, a, b, c, &err), &err, "f");
      ok(rc_mesh_add_facet(m, a, c, d, &err), &err, "f");
    }
  }
  ok(rc_mesh_begin_part(m, &err), &err, "part 1");
  rc_mesh_set_attributes(m, 1, 3, 3, RC_SIDE_BOTH);
  uint32_t base = (uint32_t)m->nvert;
  const double tv[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (int k = 0; k < 4; k++) {
    ok(rc_mesh_add_vertex(m, rc_v3(tv[k][0] + 5.0, tv[k][1], tv[k][2]), NULL, &err), &err, "v");
  }
  const uint32_t tf[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (int k = 0; k < 4; k++) {
    ok(rc_mesh_add_facet(m, base + tf[k][0], base + tf[k][1], base + tf[k][2], &err), &err, "f");
  }
  ok(rc_mesh_end_parts(m, &err), &err, "end parts");
  return m;
}

static unsigned char *slurp(const char *path, size_t *n) {
  FILE *fp = fopen(path, "rb");
  *n = 0;
  if (fp == NULL) {
    return NULL;
  }
  fseek(fp, 0, SEEK_END);
  long len = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  unsigned char *b = malloc(len > 0 ? (size_t)len : 1);
  if (b && len > 0) {
    *n = fread(b, 1, (size_t)len, fp);
  }
  fclose(fp);
  return b;
}

/* A write that must fail with `want` and leave the file at path unchanged. */
static void expect_fail(const rc_mesh *m, const char *path, const rc_mesh_vtu_field *f, size_t nf,
                        rc_status want, const char *needle, const char *what) {
  size_t n0 = 0, n1 = 0;
  unsigned char *before = slurp(path, &n0);
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_mesh_vtu_write(m, path, f, nf, &err);
  RC_CHECK(st == want, "%s: status %d, want %d (%s)", what, (int)st, (int)want, err.message);
  RC_CHECK(strstr(err.message, needle) != NULL, "%s: message '%s' lacks '%s'", what, err.message,
           needle);
  unsigned char *after = slurp(path, &n1);
  RC_CHECK(n0 == n1 && (n0 == 0 || (before && after && memcmp(before, after, n0) == 0)),
           "%s: the existing file changed", what);
  free(before);
  free(after);
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s OUT.vtu\n", argv[0]);
    return 2;
  }
  const char *path = argv[1];
  rc_mesh *m = build();
  if (m == NULL) {
    return rc_test_summary("vtu");
  }
  size_t nf = m->nfacet;
  RC_CHECK(nf == 2 * NX * NY + 4, "%zu facets", nf);
  double *temp = malloc(nf * sizeof *temp), *force = malloc(3 * nf * sizeof *force),
         *q = malloc(nf * sizeof *q);
  for (size_t f = 0; f < nf; f++) {
    double x = (double)f;
    temp[f] = 250.0 + 0.5 * x + 1.0 / 3.0;
    force[3 * f] = 0.1 * x;
    force[3 * f + 1] = -2.0 * x;
    force[3 * f + 2] = 1.0 / (x + 1.0);
    q[f] = -x;
  }
  rc_mesh_vtu_field fields[3] = {
      {"temperature_K", 1, temp}, {"force_N", 3, force}, {"q<net>&W", 1, q}};
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_mesh_vtu_write(m, path, fields, 3, &err);
  RC_CHECK(st == RC_OK, "write %s: %s", path, err.message);

  /* failures: the file written above must survive each of them */
  rc_mesh_vtu_field bad = {"two", 2, temp};
  expect_fail(m, path, &bad, 1, RC_ERR_INPUT, "2 components", "ncomp 2");
  rc_mesh_vtu_field dup[2] = {{"x", 1, temp}, {"x", 1, q}};
  expect_fail(m, path, dup, 2, RC_ERR_INPUT, "'x'", "duplicate name");
  rc_mesh_vtu_field builtin = {"area", 1, temp};
  expect_fail(m, path, &builtin, 1, RC_ERR_INPUT, "built-in", "built-in name");
  rc_mesh_vtu_field noname = {"", 1, temp};
  expect_fail(m, path, &noname, 1, RC_ERR_INPUT, "no name", "empty name");
  double keep = force[3 * 5 + 1];
  force[3 * 5 + 1] = (double)NAN;
  expect_fail(m, path, &fields[1], 1, RC_ERR_INPUT, "facet 5", "NaN value");
  force[3 * 5 + 1] = keep;
  char nodir[4200];
  snprintf(nodir, sizeof nodir, "%s.no-such-dir/x.vtu", path);
  rc_error_clear(&err);
  st = rc_mesh_vtu_write(m, nodir, fields, 3, &err);
  RC_CHECK(st == RC_ERR_IO, "missing folder: status %d (%s)", (int)st, err.message);

  free(temp);
  free(force);
  free(q);
  rc_mesh_destroy(&m);
  return rc_test_summary("vtu");
}
