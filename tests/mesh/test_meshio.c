/*
 * test_meshio.c -- OBJ / STL import and export.
 *
 * Meshes are built here (a tetrahedron, a curved grid with shared vertices,
 * random vertices from a fixed-seed LCG), written in every format to a
 * temporary folder, read back and compared facet by facet with the
 * originals: OBJ bit-identical, binary STL equal to the float rounding of the
 * original coordinates, ASCII STL equal to it after rounding to float, and
 * the same vertex sharing after welding.  Bad files are written by the test
 * and every error is checked for status, file, the exact line and the values
 * in the message.
 */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/rc_io.h"
#include "mesh/rc_meshio.h"
#include "rc_test.h"
#include "scene/rc_scene.h"

static char tmpdir[256];

static const char *tmp_path(const char *name) {
  static char buf[4][512];
  static int which = 0;
  which = (which + 1) % 4;
  snprintf(buf[which], sizeof buf[which], "%s/%s", tmpdir, name);
  return buf[which];
}

static void write_bytes(const char *path, const void *data, size_t n) {
  FILE *fp = fopen(path, "wb");
  RC_CHECK(fp != NULL, "cannot create %s", path);
  if (fp) {
    RC_CHECK(fwrite(data, 1, n, fp) == n, "short write to %s", path);
    fclose(fp);
  }
}

static void write_text(const char *path, const char *text) {
  write_bytes(path, text, strlen(text));
}

/* Whole file into a malloc'ed buffer (test-side reader, independent of rc_io). */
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

/* -------------------------------------------------------- mesh builders */

static uint64_t lcg_state = 0x2545f4914f6cdd1dull;

/* Knuth's MMIX LCG; the top 53 bits as a double in [0, 1). */
static double lcg_uniform(void) {
  lcg_state = lcg_state * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg_state >> 11) * (1.0 / 9007199254740992.0);
}

static rc_mesh *new_mesh(void) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_mesh_create(&m, 0, &err);
  RC_CHECK(st == RC_OK, "rc_mesh_create: %s", err.message);
  if (m) {
    RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  }
  return m;
}

static void add_v(rc_mesh *m, double x, double y, double z) {
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_add_vertex(m, rc_v3(x, y, z), NULL, &err) == RC_OK, "add_vertex: %s",
           err.message);
}

static void add_f(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c) {
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_add_facet(m, a, b, c, &err) == RC_OK, "add_facet: %s", err.message);
}

static void finish(rc_mesh *m) {
  rc_error err;
  rc_error_clear(&err);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
}

/* Tetrahedron with coordinates that are not exact in binary. */
static rc_mesh *make_tetra(void) {
  rc_mesh *m = new_mesh();
  add_v(m, 0.1, 0.2, 0.3);
  add_v(m, 1.1, 0.2, 0.3);
  add_v(m, 0.1, 0.2 + 1.0 / 3.0, 0.3);
  add_v(m, 0.1, 0.2, 1.7);
  add_f(m, 0, 2, 1);
  add_f(m, 0, 1, 3);
  add_f(m, 0, 3, 2);
  add_f(m, 1, 2, 3);
  finish(m);
  return m;
}

/* Curved nx x ny grid, two facets per cell, vertices shared. */
static rc_mesh *make_grid(int nx, int ny) {
  rc_mesh *m = new_mesh();
  for (int j = 0; j <= ny; j++) {
    for (int i = 0; i <= nx; i++) {
      add_v(m, 0.1 * i + 0.01 * j, 0.37 * j, sin(0.3 * i) * cos(0.2 * j));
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
  finish(m);
  return m;
}

/* Cube [-0.3, 0.7]^3 with outward facets: every vertex has neighbours that
 * differ from it in a single coordinate, so welding must compare all three. */
static rc_mesh *make_cube(void) {
  rc_mesh *m = new_mesh();
  for (int v = 0; v < 8; v++) {
    add_v(m, (v & 1) ? 0.7 : -0.3, (v & 2) ? 0.7 : -0.3, (v & 4) ? 0.7 : -0.3);
  }
  const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; f++) {
    add_f(m, q[f][0], q[f][1], q[f][2]);
    add_f(m, q[f][0], q[f][2], q[f][3]);
  }
  finish(m);
  return m;
}

/* nv random vertices over 12 decades of magnitude, every vertex used. */
static rc_mesh *make_random(uint32_t nv, uint32_t nextra) {
  rc_mesh *m = new_mesh();
  for (uint32_t v = 0; v < nv; v++) {
    double c[3];
    for (int d = 0; d < 3; d++) {
      double u = lcg_uniform(), e = floor(lcg_uniform() * 12.0) - 6.0;
      c[d] = (2.0 * u - 1.0) * pow(10.0, e);
    }
    add_v(m, c[0], c[1], c[2]);
  }
  for (uint32_t k = 0; k + 2 < nv; k += 3) {
    add_f(m, k, k + 1, k + 2);
  }
  for (uint32_t k = 0; k < nextra; k++) {
    uint32_t a = (uint32_t)(lcg_uniform() * nv), b = a, c = a;
    while (b == a) {
      b = (uint32_t)(lcg_uniform() * nv);
    }
    while (c == a || c == b) {
      c = (uint32_t)(lcg_uniform() * nv);
    }
    add_f(m, a, b, c);
  }
  finish(m);
  return m;
}

/* ----------------------------------------------------------- comparisons */

static int same_bits(double a, double b) {
  return memcmp(&a, &b, sizeof a) == 0;
}

static void check_import_layout(const char *what, const rc_mesh *m) {
  RC_CHECK(m->npart == 1 && m->part_first[0] == 0 && m->part_first[1] == m->nfacet,
           "%s: one part expected (npart %zu)", what, m->npart);
  int bad = 0;
  for (size_t f = 0; f < m->nfacet; f++) {
    bad += m->part[f] != 0 || m->mat_front[f] != 0 || m->mat_back[f] != 0 ||
           m->sides[f] != RC_SIDE_BOTH;
  }
  RC_CHECK(bad == 0, "%s: %d facets with non-default attributes", what, bad);
}

/* OBJ: same vertex list and facets, coordinates bit-identical. */
static void compare_obj(const char *what, const rc_mesh *a, const rc_mesh *b) {
  RC_CHECK(a->nvert == b->nvert && a->nfacet == b->nfacet, "%s: sizes %zu/%zu vs %zu/%zu", what,
           a->nvert, a->nfacet, b->nvert, b->nfacet);
  if (a->nvert != b->nvert || a->nfacet != b->nfacet) {
    return;
  }
  size_t bad = 0;
  for (size_t i = 0; i < 3 * a->nvert; i++) {
    if (!same_bits(a->vert[i], b->vert[i])) {
      if (bad++ == 0) {
        fprintf(stderr, "%s: coordinate %zu: %.17g vs %.17g\n", what, i, a->vert[i], b->vert[i]);
      }
    }
  }
  RC_CHECK(bad == 0, "%s: %zu coordinates differ", what, bad);
  bad = 0;
  for (size_t i = 0; i < 3 * a->nfacet; i++) {
    bad += a->tri[i] != b->tri[i];
  }
  RC_CHECK(bad == 0, "%s: %zu facet indices differ", what, bad);
  check_import_layout(what, b);
}

/* STL: facet by facet, each corner equal to the float rounding of the
 * original (exact = 1: bit-identical to (double)(float)x, as binary STL
 * stores floats; exact = 0: equal after rounding the read value to float,
 * as ASCII holds decimals). The vertex sharing must be the same: the map
 * original index -> read index must be a bijection. */
static void compare_stl(const char *what, const rc_mesh *a, const rc_mesh *b, int exact) {
  RC_CHECK(a->nvert == b->nvert && a->nfacet == b->nfacet, "%s: sizes %zu/%zu vs %zu/%zu", what,
           a->nvert, a->nfacet, b->nvert, b->nfacet);
  if (a->nvert != b->nvert || a->nfacet != b->nfacet) {
    return;
  }
  uint32_t *fwd = malloc(a->nvert * sizeof *fwd), *rev = malloc(b->nvert * sizeof *rev);
  memset(fwd, 0xff, a->nvert * sizeof *fwd);
  memset(rev, 0xff, b->nvert * sizeof *rev);
  size_t bad_coord = 0, bad_share = 0;
  for (size_t i = 0; i < 3 * a->nfacet; i++) {
    uint32_t ia = a->tri[i], ib = b->tri[i];
    for (int d = 0; d < 3; d++) {
      double x = a->vert[3 * (size_t)ia + (size_t)d], y = b->vert[3 * (size_t)ib + (size_t)d];
      float fx = (float)x;
      int ok = exact ? same_bits(y, (double)fx) : (float)y == fx;
      if (!ok && bad_coord++ == 0) {
        fprintf(stderr, "%s: corner %zu coordinate %d: read %.17g, want float %.9g\n", what, i, d,
                y, (double)fx);
      }
    }
    if (fwd[ia] == UINT32_MAX && rev[ib] == UINT32_MAX) {
      fwd[ia] = ib;
      rev[ib] = ia;
    } else if (fwd[ia] != ib || rev[ib] != ia) {
      bad_share++;
    }
  }
  RC_CHECK(bad_coord == 0, "%s: %zu coordinates differ from their float rounding", what, bad_coord);
  RC_CHECK(bad_share == 0, "%s: %zu corners with different vertex sharing", what, bad_share);
  check_import_layout(what, b);
  free(fwd);
  free(rev);
}

static void round_trip(const char *name, const rc_mesh *m) {
  char file[128];
  rc_error err;
  rc_mesh *got = NULL;
  rc_status st;

  snprintf(file, sizeof file, "%s.obj", name);
  rc_error_clear(&err);
  st = rc_mesh_io_write(m, tmp_path(file), RC_MESHIO_AUTO, &err);
  RC_CHECK(st == RC_OK, "%s: write OBJ: %s", name, err.message);
  rc_error_clear(&err);
  st = rc_mesh_io_read(&got, tmp_path(file), RC_MESHIO_AUTO, 0, &err);
  RC_CHECK(st == RC_OK && got, "%s: read OBJ: %s", name, err.message);
  if (got) {
    compare_obj(file, m, got);
  }
  rc_mesh_destroy(&got);

  snprintf(file, sizeof file, "%s_bin.stl", name);
  rc_error_clear(&err);
  st = rc_mesh_io_write(m, tmp_path(file), RC_MESHIO_AUTO, &err);
  RC_CHECK(st == RC_OK, "%s: write binary STL: %s", name, err.message);
  size_t n = 0;
  unsigned char *raw = slurp(tmp_path(file), &n);
  RC_CHECK(n == 84 + 50 * m->nfacet, "%s: binary STL has %zu bytes, want %zu", name, n,
           84 + 50 * m->nfacet);
  free(raw);
  rc_error_clear(&err);
  st = rc_mesh_io_read(&got, tmp_path(file), RC_MESHIO_AUTO, 0, &err);
  RC_CHECK(st == RC_OK && got, "%s: read binary STL: %s", name, err.message);
  if (got) {
    compare_stl(file, m, got, 1);
  }
  rc_mesh_destroy(&got);

  snprintf(file, sizeof file, "%s_ascii.stl", name);
  rc_error_clear(&err);
  st = rc_mesh_io_write(m, tmp_path(file), RC_MESHIO_STL_ASCII, &err);
  RC_CHECK(st == RC_OK, "%s: write ASCII STL: %s", name, err.message);
  rc_error_clear(&err);
  st = rc_mesh_io_read(&got, tmp_path(file), RC_MESHIO_AUTO, 0, &err);
  RC_CHECK(st == RC_OK && got, "%s: read ASCII STL: %s", name, err.message);
  if (got) {
    compare_stl(file, m, got, 0);
  }
  rc_mesh_destroy(&got);
}

/* ------------------------------------------------------------ bad input */

/* Read `path` and expect failure `want` at `line` with `needle` in the message. */
static void expect_fail(const char *path, rc_mesh_io_format fmt, size_t max_facets, rc_status want,
                        long line, const char *needle) {
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = NULL;
  rc_status st = rc_mesh_io_read(&m, path, fmt, max_facets, &err);
  RC_CHECK(st == want && err.status == want, "%s: status %d (want %d): %s", path, (int)st,
           (int)want, err.message);
  RC_CHECK(m == NULL, "%s: mesh returned on failure", path);
  RC_CHECK(strcmp(err.file, path) == 0, "%s: error names file '%s'", path, err.file);
  RC_CHECK(err.line == line, "%s: error at line %ld, want %ld (%s)", path, err.line, line,
           err.message);
  RC_CHECK(strstr(err.message, needle) != NULL, "%s: message '%s' lacks '%s'", path, err.message,
           needle);
  rc_mesh_destroy(&m);
}

/* The lines joined with newlines (malloc'ed); line i of the array is file line i + 1. */
static char *join_lines(const char *const *lines, size_t n) {
  size_t len = 1;
  for (size_t i = 0; i < n; i++) {
    len += strlen(lines[i]) + 1;
  }
  char *s = malloc(len);
  s[0] = '\0';
  for (size_t i = 0; i < n; i++) {
    strcat(s, lines[i]);
    strcat(s, "\n");
  }
  return s;
}

static void test_obj_features(void) {
  const char *text = "# comment\r\n"
                     "mtllib foo.mtl\r\n"
                     "o thing\r\n"
                     "v 0 0 0\r\n"
                     "v 1 0 0 1.0\r\n"
                     "  v\t1 1 0\r\n"
                     "v 0 1 0\r\n"
                     "v 0.5 1.5e0 0\r\n"
                     "vt 0 0\r\nvn 0 0 1\r\nvp 0.5\r\n"
                     "g grp\r\ns 1\r\nusemtl red\r\n"
                     "\r\n"
                     "f 1/1/1 2/1/1 3/1/1\r\n"
                     "f 1//1 3//1 4//1\r\n"
                     "f -5/1 -4/1 -3/1 -2/1 -1/1\r\n"
                     "l 1 2\r\n"
                     "frobnicate 1 2 3\r\n"
                     "f 2 3 5";
  const uint32_t want[6][3] = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {1, 2, 4}};
  char path[600];
  snprintf(path, sizeof path, "%s", tmp_path("features.obj"));
  write_text(path, text);
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = NULL;
  rc_status st = rc_mesh_io_read(&m, path, RC_MESHIO_AUTO, 0, &err);
  RC_CHECK(st == RC_OK && m, "features.obj: %s", err.message);
  if (m == NULL) {
    return;
  }
  RC_CHECK(m->nvert == 5 && m->nfacet == 6, "features.obj: %zu vertices, %zu facets (want 5, 6)",
           m->nvert, m->nfacet);
  for (size_t f = 0; f < 6 && f < m->nfacet; f++) {
    RC_CHECK(m->tri[3 * f] == want[f][0] && m->tri[3 * f + 1] == want[f][1] &&
                 m->tri[3 * f + 2] == want[f][2],
             "facet %zu is (%u %u %u), want (%u %u %u)", f, m->tri[3 * f], m->tri[3 * f + 1],
             m->tri[3 * f + 2], want[f][0], want[f][1], want[f][2]);
  }
  RC_CHECK(m->nvert == 5 && m->vert[3 * 4 + 1] == 1.5 && m->vert[3 * 2] == 1.0,
           "features.obj: coordinates");
  /* facet 0 is the unit right triangle in z = 0: area 1/2, normal +z */
  RC_CHECK_CLOSE(m->area[0], 0.5, 1e-15, 0.0, "area of facet 0");
  RC_CHECK_CLOSE(m->normal[2], 1.0, 1e-15, 0.0, "normal z of facet 0");
  check_import_layout("features.obj", m);
  rc_mesh_destroy(&m);
}

/* A UTF-8 byte-order mark before the first statement is not part of it. */
static void test_bom(void) {
  const char *files[2][2] = {{"bom.obj", "\xef\xbb\xbfv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
                             {"bom.stl", "\xef\xbb\xbfsolid b\nfacet normal 0 0 1\nouter loop\n"
                                         "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                                         "endfacet\nendsolid b\n"}};
  for (int i = 0; i < 2; i++) {
    write_text(tmp_path(files[i][0]), files[i][1]);
    rc_error err;
    rc_error_clear(&err);
    rc_mesh *m = NULL;
    rc_status st = rc_mesh_io_read(&m, tmp_path(files[i][0]), RC_MESHIO_AUTO, 0, &err);
    RC_CHECK(st == RC_OK && m && m->nfacet == 1 && m->nvert == 3, "%s: %s", files[i][0],
             err.message);
    rc_mesh_destroy(&m);
  }
}

static void test_obj_errors(void) {
  char text[2048] = "";
  for (int i = 0; i < 12; i++) {
    char line[64];
    snprintf(line, sizeof line, "v %d 0 0\n", i);
    strcat(text, line);
  }
  char buf[4096];
  /* line 13 */
  snprintf(buf, sizeof buf, "%sf 1 2 17\n", text);
  write_text(tmp_path("range.obj"), buf);
  expect_fail(tmp_path("range.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 13,
              "face index 17 but only 12 vertices so far");
  snprintf(buf, sizeof buf, "%sf 1 2 3\nf -13 1 2\n", text);
  write_text(tmp_path("negrange.obj"), buf);
  expect_fail(tmp_path("negrange.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 14,
              "face index -13 but only 12 vertices so far");
  snprintf(buf, sizeof buf, "%sf 1 0 3\n", text);
  write_text(tmp_path("zero.obj"), buf);
  expect_fail(tmp_path("zero.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 13, "face index 0");
  /* a face that refers to a vertex defined later */
  write_text(tmp_path("later.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");
  expect_fail(tmp_path("later.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 3,
              "face index 3 but only 2 vertices so far");

  write_text(tmp_path("twovert.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
  expect_fail(tmp_path("twovert.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 5, "2 vertices");
  write_text(tmp_path("abc.obj"), "# x\nv 1 2 abc\n");
  expect_fail(tmp_path("abc.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 2, "'abc'");
  write_text(tmp_path("nan.obj"), "v 0 0 0\n\n\nv nan 0 0\n");
  expect_fail(tmp_path("nan.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 4, "non-finite");
  write_text(tmp_path("inf.obj"), "v 0 0 1e999\n");
  expect_fail(tmp_path("inf.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 1, "non-finite");
  /* finite coordinates whose facet area overflows (found by tests/fuzz/fuzz_mesh):
   * |e1 x e2| with edges of 1e200 m is 1e400 m^2 */
  write_text(tmp_path("huge.obj"), "v 0 0 0\nv 1e200 0 0\nv 0 1e200 0\n# big\nf 1 2 3\n");
  expect_fail(tmp_path("huge.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 5, "area overflows");
  write_text(tmp_path("huge.stl"), "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                   "vertex 1e200 0 0\nvertex 0 1e200 0\nendloop\nendfacet\n"
                                   "endsolid s\n");
  expect_fail(tmp_path("huge.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 2, "area overflows");
  write_text(tmp_path("short.obj"), "v 0 0 0\nv 1 2\n");
  expect_fail(tmp_path("short.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 2, "2 coordinates");
  write_text(tmp_path("badidx.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n");
  expect_fail(tmp_path("badidx.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 4, "'3x'");
  /* a truncated file: the last face lost its third vertex */
  write_text(tmp_path("trunc.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2");
  expect_fail(tmp_path("trunc.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 5, "2 vertices");
  const char garbage[] = "v 0 0 0\nv 1\0\x01\x02 0 0\nf 1 2 3\n";
  write_bytes(tmp_path("garbage.obj"), garbage, sizeof garbage - 1);
  expect_fail(tmp_path("garbage.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 2, "not a text OBJ file");
  write_text(tmp_path("nofaces.obj"), "# only vertices\nv 0 0 0\nv 1 0 0\n");
  expect_fail(tmp_path("nofaces.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "no facets in mesh");
  write_text(tmp_path("empty.obj"), "");
  expect_fail(tmp_path("empty.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "empty");
  /* limit: 2 facets allowed, the 3rd (the quad's second triangle, line 6) fails */
  write_text(tmp_path("limit.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 4\n"
                                    "f 1 2 3\n");
  expect_fail(tmp_path("limit.obj"), RC_MESHIO_AUTO, 2, RC_ERR_LIMIT, 6, "2 facets");
}

static void test_missing_and_dir(void) {
  const char *dir = tmp_path("adir.obj");
  RC_CHECK(mkdir(dir, 0700) == 0, "mkdir %s", dir);
  expect_fail(dir, RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "directory");
  const char *dir2 = tmp_path("adir.stl");
  RC_CHECK(mkdir(dir2, 0700) == 0, "mkdir %s", dir2);
  expect_fail(dir2, RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "directory");
  expect_fail(tmp_path("missing.obj"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "cannot open");
  expect_fail(tmp_path("missing.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "cannot open");
  write_text(tmp_path("mesh.ply"), "ply\n");
  expect_fail(tmp_path("mesh.ply"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, ".obj or .stl");
}

static void put_u32le(unsigned char *p, uint32_t u) {
  for (int i = 0; i < 4; i++) {
    p[i] = (unsigned char)(u >> (8 * i));
  }
}

static void test_stl_binary_errors(void) {
  rc_mesh *t = make_tetra();
  rc_error err;
  rc_error_clear(&err);
  char good[600];
  snprintf(good, sizeof good, "%s", tmp_path("tetra.stl"));
  RC_CHECK(rc_mesh_io_write(t, good, RC_MESHIO_STL_BINARY, &err) == RC_OK, "write: %s",
           err.message);
  size_t n = 0;
  unsigned char *b = slurp(good, &n);
  RC_CHECK(b != NULL && n == 84 + 4 * 50, "tetra.stl has %zu bytes", n);
  if (b == NULL || n != 284) {
    free(b);
    rc_mesh_destroy(&t);
    return;
  }
  /* truncated: 17 bytes missing */
  write_bytes(tmp_path("trunc.stl"), b, n - 17);
  expect_fail(tmp_path("trunc.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0,
              "header says 4 triangles (284 bytes), file has 267 bytes");
  expect_fail(tmp_path("trunc.stl"), RC_MESHIO_STL_BINARY, 0, RC_ERR_INPUT, 0, "truncated");
  write_bytes(tmp_path("tiny.stl"), b, 40);
  expect_fail(tmp_path("tiny.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "file has 40 bytes");
  write_text(tmp_path("empty.stl"), "");
  expect_fail(tmp_path("empty.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "empty");

  /* NaN in triangle 2, second vertex, y: byte 84 + 50*2 + 12 + 12*1 + 4*1 */
  unsigned char *c = malloc(n);
  memcpy(c, b, n);
  float nanf_ = NAN;
  uint32_t u;
  memcpy(&u, &nanf_, sizeof u);
  put_u32le(c + 212, u);
  write_bytes(tmp_path("nan.stl"), c, n);
  expect_fail(tmp_path("nan.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0,
              "triangle 2 (vertex 2) at byte offset 212");
  float inf_ = INFINITY;
  memcpy(c, b, n);
  memcpy(&u, &inf_, sizeof u);
  put_u32le(c + 84 + 50 * 3 + 12 + 24 + 8, u);
  write_bytes(tmp_path("inf.stl"), c, n);
  expect_fail(tmp_path("inf.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "byte offset 278");

  /* header claims 4e9 triangles, file has only the header */
  memcpy(c, b, 84);
  put_u32le(c + 80, 4000000000u);
  write_bytes(tmp_path("huge.stl"), c, 84);
  expect_fail(tmp_path("huge.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0,
              "header says 4000000000 triangles (200000000084 bytes), file has 84 bytes");
  /* zero triangles */
  memcpy(c, b, 84);
  put_u32le(c + 80, 0);
  write_bytes(tmp_path("zero.stl"), c, 84);
  expect_fail(tmp_path("zero.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "no facets in mesh");
  /* facet limit */
  expect_fail(good, RC_MESHIO_AUTO, 3, RC_ERR_LIMIT, 0, "4 triangles");

  /* a binary STL whose header starts with "solid" is still binary */
  memcpy(c, b, n);
  memcpy(c, "solid tetra", 11);
  write_bytes(tmp_path("solidhdr.stl"), c, n);
  rc_mesh *m = NULL;
  rc_error_clear(&err);
  rc_status st = rc_mesh_io_read(&m, tmp_path("solidhdr.stl"), RC_MESHIO_AUTO, 0, &err);
  RC_CHECK(st == RC_OK && m, "solidhdr.stl: %s", err.message);
  if (m) {
    compare_stl("solidhdr.stl", t, m, 1);
  }
  rc_mesh_destroy(&m);
  /* ... and, truncated, is reported as a binary STL, not as bad ASCII */
  write_bytes(tmp_path("solidtrunc.stl"), c, n - 50);
  expect_fail(tmp_path("solidtrunc.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0,
              "truncated or corrupt binary STL");
  free(c);
  free(b);
  rc_mesh_destroy(&t);
}

static const char *const facet_a[] = {
    "  facet normal 0 0 -1", "    outer loop", "      vertex 0 0 0", "      vertex 1 0 0",
    "      vertex 0 1 0",    "    endloop",    "  endfacet"};

static void test_stl_ascii(void) {
  /* two facets sharing the edge (1,0,0)-(0,1,0); the first stored normal
   * disagrees with its winding (which gives +z) and must be ignored */
  const char *const lines[] = {"solid two",          facet_a[0],   facet_a[1],     facet_a[2],
                               facet_a[3],           facet_a[4],   facet_a[5],     facet_a[6],
                               "FACET NORMAL 0 0 1", "OUTER LOOP", "VERTEX 1 0 0", "VERTEX 1 1 0.5",
                               "VERTEX 0 1 0",       "ENDLOOP",    "ENDFACET",     "endsolid two"};
  char *s = join_lines(lines, sizeof lines / sizeof lines[0]);
  write_text(tmp_path("two.stl"), s);
  free(s);
  rc_error err;
  rc_error_clear(&err);
  rc_mesh *m = NULL;
  rc_status st = rc_mesh_io_read(&m, tmp_path("two.stl"), RC_MESHIO_AUTO, 0, &err);
  RC_CHECK(st == RC_OK && m, "two.stl: %s", err.message);
  if (m) {
    RC_CHECK(m->nfacet == 2 && m->nvert == 4, "two.stl: %zu facets, %zu vertices (want 2, 4)",
             m->nfacet, m->nvert);
    RC_CHECK(m->nfacet == 2 && m->normal[2] == 1.0, "two.stl: front from the winding, nz %g",
             m->normal[2]);
    RC_CHECK(m->nfacet == 2 && m->tri[3] == m->tri[1] && m->tri[5] == m->tri[2],
             "two.stl: shared vertices welded");
  }
  rc_mesh_destroy(&m);
  expect_fail(tmp_path("two.stl"), RC_MESHIO_AUTO, 1, RC_ERR_LIMIT, 9, "1 facets");

  /* missing endloop in the second facet: the error is at its endfacet */
  const char *const noend[] = {"solid x",  facet_a[0], facet_a[1], facet_a[2], facet_a[3],
                               facet_a[4], facet_a[5], facet_a[6], facet_a[0], facet_a[1],
                               facet_a[2], facet_a[3], facet_a[4], facet_a[6], "endsolid x"};
  s = join_lines(noend, sizeof noend / sizeof noend[0]);
  write_text(tmp_path("noendloop.stl"), s);
  free(s);
  expect_fail(tmp_path("noendloop.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 14,
              "expected 'vertex' or 'endloop', got 'endfacet'");

  /* a facet with 2 vertices: error at its endloop (line 6) */
  const char *const two[] = {"solid x",  facet_a[0], facet_a[1], facet_a[2],
                             facet_a[3], facet_a[5], facet_a[6], "endsolid x"};
  s = join_lines(two, sizeof two / sizeof two[0]);
  write_text(tmp_path("twovert.stl"), s);
  free(s);
  expect_fail(tmp_path("twovert.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 6,
              "facet of line 2 has 2 vertices");

  /* a bad number on line 4 */
  const char *const badnum[] = {"solid x",  facet_a[0], facet_a[1], "vertex 0 0 0x", facet_a[3],
                                facet_a[4], facet_a[5], facet_a[6], "endsolid x"};
  s = join_lines(badnum, sizeof badnum / sizeof badnum[0]);
  write_text(tmp_path("badnum.stl"), s);
  free(s);
  expect_fail(tmp_path("badnum.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 4, "'0x'");

  /* non-finite vertex on line 5 */
  const char *const nanv[] = {"solid x",  facet_a[0], facet_a[1], facet_a[2],  "vertex 1 nan 0",
                              facet_a[4], facet_a[5], facet_a[6], "endsolid x"};
  s = join_lines(nanv, sizeof nanv / sizeof nanv[0]);
  write_text(tmp_path("nanv.stl"), s);
  free(s);
  expect_fail(tmp_path("nanv.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 5, "non-finite");

  /* truncated inside a facet: the file ends after line 4, the facet opened on line 2 */
  const char *const trunc[] = {"solid x", facet_a[0], facet_a[1], facet_a[2]};
  s = join_lines(trunc, sizeof trunc / sizeof trunc[0]);
  write_text(tmp_path("trunc_ascii.stl"), s);
  free(s);
  expect_fail(tmp_path("trunc_ascii.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 2,
              "truncated file: the facet is incomplete, the file ends after line 4");

  /* truncated between facets: no endsolid for the solid of line 1 (file ends at line 8) */
  const char *const noendsolid[] = {"solid x",  facet_a[0], facet_a[1], facet_a[2],
                                    facet_a[3], facet_a[4], facet_a[5], facet_a[6]};
  s = join_lines(noendsolid, sizeof noendsolid / sizeof noendsolid[0]);
  write_text(tmp_path("noendsolid.stl"), s);
  free(s);
  expect_fail(tmp_path("noendsolid.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 1,
              "no 'endsolid', the file ends after line 8");

  /* four vertices in a loop: error at the 4th vertex (line 7) */
  const char *const four[] = {"solid x",      facet_a[0], facet_a[1], facet_a[2], facet_a[3],
                              "vertex 2 2 2", facet_a[4], facet_a[5], facet_a[6], "endsolid x"};
  s = join_lines(four, sizeof four / sizeof four[0]);
  write_text(tmp_path("four.stl"), s);
  free(s);
  expect_fail(tmp_path("four.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 7, "more than 3 vertices");

  /* an empty solid */
  write_text(tmp_path("nofacet.stl"), "solid x\nendsolid x\n");
  expect_fail(tmp_path("nofacet.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0, "no facets in mesh");
  /* neither binary nor ASCII */
  char junk[200];
  memset(junk, 'q', sizeof junk);
  write_bytes(tmp_path("junk.stl"), junk, sizeof junk);
  expect_fail(tmp_path("junk.stl"), RC_MESHIO_AUTO, 0, RC_ERR_INPUT, 0,
              "truncated or corrupt binary STL");
  /* forced ASCII on binary content: not text, at line 1 */
  const char bin[] = "solid \x01\x02\x03\n";
  write_bytes(tmp_path("forced.stl"), bin, sizeof bin - 1);
  expect_fail(tmp_path("forced.stl"), RC_MESHIO_STL_ASCII, 0, RC_ERR_INPUT, 1,
              "not a text STL file");
}

/* Count files in the temporary folder whose name contains `part`. */
static int count_files(const char *part) {
  DIR *d = opendir(tmpdir);
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d)) != NULL) {
    n += strstr(e->d_name, part) != NULL;
  }
  if (d) {
    closedir(d);
  }
  return n;
}

static void test_write_failures(void) {
  rc_mesh *t = make_tetra();
  rc_error err;
  char path[600];
  snprintf(path, sizeof path, "%s", tmp_path("keep.stl"));
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_io_write(t, path, RC_MESHIO_AUTO, &err) == RC_OK, "keep.stl: %s", err.message);
  size_t n0 = 0, n1 = 0;
  unsigned char *before = slurp(path, &n0);
  /* a vertex beyond the float range: STL cannot store it, the old file stays */
  rc_mesh *big = make_tetra();
  big->vert[3 * 3 + 2] = 1e300;
  rc_error_clear(&err);
  rc_status st = rc_mesh_io_write(big, path, RC_MESHIO_AUTO, &err);
  RC_CHECK(st == RC_ERR_INPUT, "1e300 in STL: status %d (%s)", (int)st, err.message);
  RC_CHECK(strstr(err.message, "1e+300") != NULL, "message '%s' lacks the value", err.message);
  unsigned char *after = slurp(path, &n1);
  RC_CHECK(before && after && n0 == n1 && memcmp(before, after, n0) == 0,
           "keep.stl changed by a failed write");
  free(before);
  free(after);
  /* ... but OBJ can */
  rc_error_clear(&err);
  RC_CHECK(rc_mesh_io_write(big, tmp_path("big.obj"), RC_MESHIO_AUTO, &err) == RC_OK, "big.obj: %s",
           err.message);
  RC_CHECK(count_files(".tmp.") == 0, "temporary files left behind");
  /* a folder that does not exist */
  char nodir[600];
  snprintf(nodir, sizeof nodir, "%s/no/such/dir/x.obj", tmpdir);
  rc_error_clear(&err);
  st = rc_mesh_io_write(t, nodir, RC_MESHIO_AUTO, &err);
  RC_CHECK(st == RC_ERR_IO, "write into a missing folder: status %d (%s)", (int)st, err.message);
  rc_error_clear(&err);
  st = rc_mesh_io_write(t, tmp_path("x.ply"), RC_MESHIO_AUTO, &err);
  RC_CHECK(st == RC_ERR_INPUT, "unknown extension: status %d", (int)st);
  rc_mesh_destroy(&big);
  rc_mesh_destroy(&t);
}

static void remove_tmpdir(void) {
  DIR *d = opendir(tmpdir);
  struct dirent *e;
  while (d && (e = readdir(d)) != NULL) {
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
      remove(tmp_path(e->d_name));
    }
  }
  if (d) {
    closedir(d);
  }
  remove(tmpdir);
}

int main(void) {
  const char *base = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/rc_mesh_io_XXXXXX", base && base[0] ? base : "/tmp");
  if (mkdtemp(tmpdir) == NULL) {
    fprintf(stderr, "mkdtemp failed for %s\n", tmpdir);
    return 1;
  }
  rc_mesh *tetra = make_tetra();
  rc_mesh *grid = make_grid(15, 12);
  rc_mesh *rnd = make_random(150, 250);
  rc_mesh *cube = make_cube();
  RC_CHECK(grid->nfacet == 360 && grid->nvert == 208, "grid %zu facets", grid->nfacet);
  round_trip("tetra", tetra);
  round_trip("grid", grid);
  round_trip("random", rnd);
  round_trip("cube", cube);
  test_obj_features();
  test_bom();
  test_obj_errors();
  test_missing_and_dir();
  test_stl_binary_errors();
  test_stl_ascii();
  test_write_failures();
  rc_mesh_destroy(&tetra);
  rc_mesh_destroy(&grid);
  rc_mesh_destroy(&rnd);
  rc_mesh_destroy(&cube);
  remove_tmpdir();
  return rc_test_summary("meshio");
}
