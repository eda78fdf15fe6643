/*
 * rc_meshio.c -- Wavefront OBJ and STL (ASCII and binary) import and export
 * (see rc_meshio.h for the contract).
 *
 * Reading works on the whole file in memory (rc_read_file gives a buffer of
 * `size` bytes followed by a NUL).  Text formats are checked up front for
 * bytes that cannot occur in text (NUL and other control characters except
 * tab, CR, LF, VT, FF), so that the parsers may call strtod/strtol directly
 * on the buffer: a number never spans whitespace and every token is followed
 * by whitespace or the final NUL.  A leading UTF-8 byte-order mark is
 * skipped.  Every error names the file and the 1-based line of the offending
 * token; a file that ends inside an ASCII STL facet (or solid) is reported at
 * the line where that facet (solid) begins, the message giving the last line.
 * Binary STL errors are at line 0 with the byte offset in the message.
 *
 * The mesh built is one part (part 0, material 0, both sides active).  OBJ
 * keeps its vertex list as is (also vertices no face uses); STL vertices are
 * welded when their three coordinates are bit-identical, using an
 * open-addressing hash table (linear probing, load factor <= 1/2, slots hold
 * vertex indices into the mesh, UINT32_MAX = empty), so welding is O(n).
 * The facet limit is checked before each facet is added, so that the error
 * carries FILE:LINE; a binary STL header is checked against the file size
 * before anything is allocated.
 *
 * Writing goes through rc_outfile (temporary file, then rename); the mesh is
 * validated before the file is opened, so a mesh that cannot be written
 * leaves no file behind.
 */
#include "rc_meshio.h"
#include "../core/rc_alloc.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_io.h"
#include "../core/rc_num.h"
#include "../scene/rc_scene.h"

/* Longest part of an offending token quoted in an error message. */
#define TOKEN_QUOTE_MAX 64

/* ---------------------------------------------------------------- helpers */

static int is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/* A byte that does not occur in a text file: control characters other than
 * whitespace, and DEL.  Bytes >= 0x80 are accepted (UTF-8 names, comments). */
static int is_nontext(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\r' && c != '\n' && c != '\v' && c != '\f') || c == 0x7f;
}

/* First non-text byte of data[0, size): returns 1 and its 1-based line. */
static int find_nontext(const char *data, size_t size, long *line, size_t *offset) {
  long ln = 1;
  for (size_t i = 0; i < size; i++) {
    unsigned char c = (unsigned char)data[i];
    if (c == '\n') {
      ln++;
    } else if (is_nontext(c)) {
      *line = ln;
      *offset = i;
      return 1;
    }
  }
  return 0;
}

/* Length of a UTF-8 byte-order mark at the start of a text file (0 or 3). */
static size_t bom_length(const char *data, size_t size) {
  return size >= 3 && (unsigned char)data[0] == 0xef && (unsigned char)data[1] == 0xbb &&
                 (unsigned char)data[2] == 0xbf
             ? 3
             : 0;
}

/* Case-insensitive comparison of the token [s, s + n) with the keyword kw. */
static int tok_is(const char *s, size_t n, const char *kw) {
  size_t k = strlen(kw);
  if (n != k) {
    return 0;
  }
  for (size_t i = 0; i < n; i++) {
    char a = s[i], b = kw[i];
    if (a >= 'A' && a <= 'Z') {
      a = (char)(a - 'A' + 'a');
    }
    if (a != b) {
      return 0;
    }
  }
  return 1;
}

/* Quote length of a token in messages. */
static int quote_len(size_t n) {
  return (int)(n < TOKEN_QUOTE_MAX ? n : TOKEN_QUOTE_MAX);
}

/* Parse the token [s, s + n) as a whole decimal floating-point number
 * (rc_strtod: decimal only, including nan and inf). Returns 1 on success. The caller
 * guarantees that s[n] is whitespace or the terminating NUL. */
static int parse_double(const char *s, size_t n, double *out) {
  char *end = NULL;
  if (n == 0 || is_space(s[0])) {
    return 0;
  }
  double v = rc_strtod(s, &end);
  if (end != s + n) {
    return 0;
  }
  *out = v;
  return 1;
}

/* Parse an optionally signed decimal integer at [s, e); *stop receives the
 * first character after it. Returns 1 if at least one digit was read and
 * the value fits in a long. */
static int parse_long(const char *s, const char *e, long *out, const char **stop) {
  const char *d = s;
  if (d < e && (*d == '+' || *d == '-')) {
    d++;
  }
  if (d >= e || *d < '0' || *d > '9') {
    return 0;
  }
  char *end = NULL;
  long v = strtol(s, &end, 10);
  if (end > e || v == LONG_MAX || v == LONG_MIN) {
    return 0;
  }
  *out = v;
  *stop = end;
  return 1;
}

static int has_extension(const char *path, const char *ext) {
  const char *slash = strrchr(path, '/');
  const char *dot = strrchr(path, '.');
  if (dot == NULL || (slash != NULL && dot < slash)) {
    return 0;
  }
  return tok_is(dot + 1, strlen(dot + 1), ext);
}

/* Little-endian decoding and encoding, byte by byte (no aliasing). */
static uint32_t get_le32(const unsigned char *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static float get_le_float(const unsigned char *p) {
  uint32_t u = get_le32(p);
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

static void put_le32(unsigned char *p, uint32_t u) {
  p[0] = (unsigned char)(u & 0xffu);
  p[1] = (unsigned char)((u >> 8) & 0xffu);
  p[2] = (unsigned char)((u >> 16) & 0xffu);
  p[3] = (unsigned char)((u >> 24) & 0xffu);
}

static void put_le_float(unsigned char *p, float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  put_le32(p, u);
}

/* Start the one-part mesh that every reader fills. */
static rc_status new_import_mesh(rc_mesh **out, size_t max_facets, rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_mesh_create(out, max_facets, err));
  RC_TRY(rc_mesh_begin_part(*out, err));
  rc_mesh_set_attributes(*out, 0, 0, 0, RC_SIDE_BOTH);
cleanup:
  return status;
}

/* ----------------------------------------------------------------- welding */

typedef struct weld_table {
  uint32_t *slot; /* cap entries: vertex index, or UINT32_MAX when empty */
  size_t cap;     /* power of two */
  size_t count;   /* occupied slots */
} weld_table;

static uint64_t double_bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

/* Hash of the bit patterns of three doubles (splitmix64 finaliser). */
static uint64_t weld_hash(const double *p) {
  uint64_t h = double_bits(p[0]) * 0x9e3779b97f4a7c15ull;
  h ^= double_bits(p[1]) + 0xbf58476d1ce4e5b9ull + (h << 6) + (h >> 2);
  h ^= double_bits(p[2]) + 0x94d049bb133111ebull + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

/* Resize the table to new_cap slots and re-insert the mesh's vertices
 * (every vertex of an STL mesh is in the table). */
static rc_status weld_rehash(weld_table *w, const rc_mesh *m, size_t new_cap, rc_error *err) {
  rc_status status = RC_OK;
  uint32_t *s = rc_malloc(new_cap * sizeof *s);
  RC_CHECK_ALLOC(s, new_cap * sizeof *s);
  memset(s, 0xff, new_cap * sizeof *s);
  for (size_t v = 0; v < m->nvert; v++) {
    size_t i = (size_t)weld_hash(m->vert + 3 * v) & (new_cap - 1);
    while (s[i] != UINT32_MAX) {
      i = (i + 1) & (new_cap - 1);
    }
    s[i] = (uint32_t)v;
  }
  rc_free(w->slot);
  w->slot = s;
  w->cap = new_cap;
  w->count = m->nvert;
cleanup:
  return status;
}

/* Index of the vertex with exactly these coordinates, adding it if new. */
static rc_status weld_vertex(weld_table *w, rc_mesh *m, const double *p, uint32_t *index,
                             rc_error *err) {
  rc_status status = RC_OK;
  if (2 * (w->count + 1) > w->cap) {
    RC_TRY(weld_rehash(w, m, w->cap ? 2 * w->cap : 1024, err));
  }
  size_t i = (size_t)weld_hash(p) & (w->cap - 1);
  while (w->slot[i] != UINT32_MAX) {
    const double *q = m->vert + 3 * (size_t)w->slot[i];
    if (double_bits(q[0]) == double_bits(p[0]) && double_bits(q[1]) == double_bits(p[1]) &&
        double_bits(q[2]) == double_bits(p[2])) {
      *index = w->slot[i];
      goto cleanup;
    }
    i = (i + 1) & (w->cap - 1);
  }
  RC_TRY(rc_mesh_add_vertex(m, rc_v3(p[0], p[1], p[2]), index, err));
  w->slot[i] = *index;
  w->count++;
cleanup:
  return status;
}

/* --------------------------------------------------------------------- OBJ */

/* Resolve one OBJ face-vertex token ("i", "i/t", "i//n", "i/t/n") to a
 * 0-based vertex index. */
static rc_status obj_face_index(const char *s, size_t n, size_t nvert, uint32_t *index,
                                const char *path, long line, rc_error *err) {
  rc_status status = RC_OK;
  const char *e = s + n, *stop = NULL;
  long v = 0, t = 0;
  if (!parse_long(s, e, &v, &stop)) {
    RC_FAIL(RC_ERR_INPUT, path, line, "bad face vertex '%.*s': expected an integer index",
            quote_len(n), s);
  }
  /* optional /t, //n, /t/n: each part empty or an integer */
  for (int part = 0; part < 2 && stop < e; part++) {
    if (*stop != '/') {
      break;
    }
    stop++;
    if (stop < e && *stop != '/') {
      if (!parse_long(stop, e, &t, &stop)) {
        RC_FAIL(RC_ERR_INPUT, path, line, "bad face vertex '%.*s': expected i, i/t, i//n or i/t/n",
                quote_len(n), s);
      }
    }
  }
  if (stop != e) {
    RC_FAIL(RC_ERR_INPUT, path, line, "bad face vertex '%.*s': expected i, i/t, i//n or i/t/n",
            quote_len(n), s);
  }
  if (v == 0) {
    RC_FAIL(RC_ERR_INPUT, path, line, "face index 0 (OBJ indices start at 1)");
  }
  if (v > 0 && (unsigned long)v <= nvert) {
    *index = (uint32_t)(v - 1);
  } else if (v < 0 && (unsigned long)(-v) <= nvert) {
    *index = (uint32_t)(nvert - (size_t)(-v));
  } else {
    RC_FAIL(RC_ERR_INPUT, path, line, "face index %ld but only %zu vertices so far", v, nvert);
  }
cleanup:
  return status;
}

/* rc_mesh_add_facet of (a, b, c), refused at path:line when the facet's
 * area overflows to infinity: finite coordinates beyond about 1e154 m give
 * edge cross products whose squares overflow.  (Binary STL stores floats,
 * |x| <= 3.4e38, whose areas stay finite.) */
static rc_status add_text_facet(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c, const char *path,
                                long line, rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_mesh_add_facet(m, a, b, c, err));
  if (!isfinite(m->area[m->nfacet - 1])) {
    RC_FAIL(RC_ERR_INPUT, path, line,
            "the facet's area overflows to %g m^2 (coordinates too large)", m->area[m->nfacet - 1]);
  }
cleanup:
  return status;
}

static rc_status read_obj(rc_mesh *m, const char *data, size_t size, const char *path,
                          rc_error *err) {
  rc_status status = RC_OK;
  uint32_t *poly = NULL; /* vertex indices of the current face (workspace) */
  size_t poly_cap = 0;
  long line = 0;
  size_t bad_offset = 0;
  if (find_nontext(data, size, &line, &bad_offset)) {
    RC_FAIL(RC_ERR_INPUT, path, line, "not a text OBJ file (byte 0x%02x at offset %zu)",
            (unsigned)(unsigned char)data[bad_offset], bad_offset);
  }
  const char *p = data + bom_length(data, size), *end = data + size;
  line = 0;
  while (p < end) {
    const char *eol = memchr(p, '\n', (size_t)(end - p));
    if (eol == NULL) {
      eol = end;
    }
    line++;
    const char *s = p;
    p = eol < end ? eol + 1 : end;
    while (s < eol && is_space(*s)) {
      s++;
    }
    const char *kw = s;
    while (s < eol && !is_space(*s)) {
      s++;
    }
    size_t kwlen = (size_t)(s - kw);
    int is_v = kwlen == 1 && kw[0] == 'v';
    int is_f = kwlen == 1 && kw[0] == 'f';
    if (!is_v && !is_f) {
      continue; /* blank, comment, vt/vn/vp/g/o/s/usemtl/mtllib/l, unknown */
    }
    double xyz[4] = {0, 0, 0, 1};
    size_t ntok = 0;
    while (1) {
      while (s < eol && is_space(*s)) {
        s++;
      }
      if (s >= eol) {
        break;
      }
      const char *tok = s;
      while (s < eol && !is_space(*s)) {
        s++;
      }
      size_t n = (size_t)(s - tok);
      if (is_v) {
        double x = 0.0;
        if (!parse_double(tok, n, &x)) {
          RC_FAIL(RC_ERR_INPUT, path, line, "cannot parse vertex coordinate '%.*s'", quote_len(n),
                  tok);
        }
        if (!isfinite(x)) {
          RC_FAIL(RC_ERR_INPUT, path, line, "non-finite vertex coordinate '%.*s'", quote_len(n),
                  tok);
        }
        if (ntok < 4) {
          xyz[ntok] = x;
        }
      } else {
        if (ntok >= poly_cap) {
          size_t cap = poly_cap ? 2 * poly_cap : 16;
          uint32_t *q = rc_realloc(poly, cap * sizeof *q);
          RC_CHECK_ALLOC(q, cap * sizeof *q);
          poly = q;
          poly_cap = cap;
        }
        RC_TRY(obj_face_index(tok, n, m->nvert, &poly[ntok], path, line, err));
      }
      ntok++;
    }
    if (is_v) {
      /* x y z [w]; further values (vertex colours) are parsed but ignored */
      if (ntok < 3) {
        RC_FAIL(RC_ERR_INPUT, path, line, "vertex with %zu coordinates (need 3)", ntok);
      }
      RC_TRY(rc_mesh_add_vertex(m, rc_v3(xyz[0], xyz[1], xyz[2]), NULL, err));
    } else {
      if (ntok < 3) {
        RC_FAIL(RC_ERR_INPUT, path, line, "face with %zu vertices (need at least 3)", ntok);
      }
      for (size_t k = 1; k + 1 < ntok; k++) {
        if (m->nfacet >= m->max_facets) {
          RC_FAIL(RC_ERR_LIMIT, path, line, "more than %zu facets (the facet limit)",
                  m->max_facets);
        }
        RC_TRY(add_text_facet(m, poly[0], poly[k], poly[k + 1], path, line, err));
      }
    }
  }
  if (m->nfacet == 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "no facets in mesh file (%zu vertices, %ld lines)", m->nvert,
            line);
  }
cleanup:
  rc_free(poly);
  return status;
}

/* ------------------------------------------------------------- binary STL */

#define STL_HEADER 84u
#define STL_RECORD 50u

static rc_status read_stl_binary(rc_mesh *m, const char *data, size_t size, const char *path,
                                 rc_error *err) {
  rc_status status = RC_OK;
  weld_table w = {NULL, 0, 0};
  const unsigned char *b = (const unsigned char *)data;
  if (size < STL_HEADER) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "truncated or corrupt binary STL: file has %zu bytes, less than the %u-byte header",
            size, STL_HEADER);
  }
  uint32_t n = get_le32(b + 80);
  unsigned long long want = STL_HEADER + (unsigned long long)STL_RECORD * n;
  if ((unsigned long long)size != want) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "truncated or corrupt binary STL: header says %lu triangles (%llu bytes), file has "
            "%zu bytes",
            (unsigned long)n, want, size);
  }
  if (n == 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "no facets in mesh file (binary STL with 0 triangles)");
  }
  if ((size_t)n > m->max_facets) {
    RC_FAIL(RC_ERR_LIMIT, path, 0, "binary STL has %lu triangles, more than the limit of %zu",
            (unsigned long)n, m->max_facets);
  }
  RC_TRY(rc_mesh_reserve(m, 0, n, err));
  for (size_t t = 0; t < n; t++) {
    size_t off = STL_HEADER + STL_RECORD * t;
    uint32_t idx[3];
    for (size_t k = 0; k < 3; k++) {
      double p[3];
      for (size_t d = 0; d < 3; d++) {
        size_t at = off + 12 + 12 * k + 4 * d;
        float f = get_le_float(b + at);
        if (!isfinite(f)) {
          RC_FAIL(RC_ERR_INPUT, path, 0,
                  "non-finite coordinate %g in triangle %zu (vertex %zu) at byte offset %zu",
                  (double)f, t, k + 1, at);
        }
        p[d] = (double)f;
      }
      RC_TRY(weld_vertex(&w, m, p, &idx[k], err));
    }
    RC_TRY(rc_mesh_add_facet(m, idx[0], idx[1], idx[2], err));
  }
cleanup:
  rc_free(w.slot);
  return status;
}

/* -------------------------------------------------------------- ASCII STL */

typedef struct stl_lexer {
  const char *p, *end;
  long line;     /* line of the read position */
  long tok_line; /* line of the last token returned */
  const char *path;
} stl_lexer;

/* Next whitespace-separated token; returns 0 at end of file. */
static int lex_next(stl_lexer *lx, const char **tok, size_t *n) {
  while (lx->p < lx->end && is_space(*lx->p)) {
    if (*lx->p == '\n') {
      lx->line++;
    }
    lx->p++;
  }
  if (lx->p >= lx->end) {
    return 0;
  }
  *tok = lx->p;
  while (lx->p < lx->end && !is_space(*lx->p)) {
    lx->p++;
  }
  *n = (size_t)(lx->p - *tok);
  lx->tok_line = lx->line;
  return 1;
}

/* Skip to the end of the current line (solid/endsolid names). */
static void lex_skip_line(stl_lexer *lx) {
  while (lx->p < lx->end && *lx->p != '\n') {
    lx->p++;
  }
}

/* Read the next token and require it to be keyword kw. */
static rc_status lex_expect(stl_lexer *lx, const char *kw, long facet_line, rc_error *err) {
  rc_status status = RC_OK;
  const char *tok = NULL;
  size_t n = 0;
  if (!lex_next(lx, &tok, &n)) {
    RC_FAIL(RC_ERR_INPUT, lx->path, facet_line,
            "truncated file: the facet is incomplete, the file ends after line %ld where '%s' "
            "was expected",
            lx->tok_line, kw);
  }
  if (!tok_is(tok, n, kw)) {
    RC_FAIL(RC_ERR_INPUT, lx->path, lx->tok_line, "expected '%s', got '%.*s'", kw, quote_len(n),
            tok);
  }
cleanup:
  return status;
}

/* Read three numbers (what: "vertex" or "normal"); finite if required. */
static rc_status lex_numbers(stl_lexer *lx, double *xyz, int finite, const char *what,
                             long facet_line, rc_error *err) {
  rc_status status = RC_OK;
  for (int d = 0; d < 3; d++) {
    const char *tok = NULL;
    size_t n = 0;
    if (!lex_next(lx, &tok, &n)) {
      RC_FAIL(RC_ERR_INPUT, lx->path, facet_line,
              "truncated file: the facet is incomplete, the file ends after line %ld inside a %s",
              lx->tok_line, what);
    }
    if (!parse_double(tok, n, &xyz[d])) {
      RC_FAIL(RC_ERR_INPUT, lx->path, lx->tok_line, "cannot parse %s coordinate '%.*s'", what,
              quote_len(n), tok);
    }
    if (finite && !isfinite(xyz[d])) {
      RC_FAIL(RC_ERR_INPUT, lx->path, lx->tok_line, "non-finite %s coordinate '%.*s'", what,
              quote_len(n), tok);
    }
  }
cleanup:
  return status;
}

static rc_status read_stl_ascii(rc_mesh *m, const char *data, size_t size, const char *path,
                                rc_error *err) {
  rc_status status = RC_OK;
  weld_table w = {NULL, 0, 0};
  long line = 0;
  size_t bad_offset = 0;
  if (find_nontext(data, size, &line, &bad_offset)) {
    RC_FAIL(RC_ERR_INPUT, path, line, "not a text STL file (byte 0x%02x at offset %zu)",
            (unsigned)(unsigned char)data[bad_offset], bad_offset);
  }
  stl_lexer lx = {data + bom_length(data, size), data + size, 1, 1, path};
  const char *tok = NULL;
  size_t n = 0;
  if (!lex_next(&lx, &tok, &n) || !tok_is(tok, n, "solid")) {
    RC_FAIL(RC_ERR_INPUT, path, lx.tok_line, "ASCII STL must start with 'solid'");
  }
  lex_skip_line(&lx);
  int in_solid = 1;
  long solid_line = lx.tok_line;
  while (lex_next(&lx, &tok, &n)) {
    if (!in_solid) {
      if (!tok_is(tok, n, "solid")) {
        RC_FAIL(RC_ERR_INPUT, path, lx.tok_line, "expected 'solid' or end of file, got '%.*s'",
                quote_len(n), tok);
      }
      lex_skip_line(&lx);
      in_solid = 1;
      solid_line = lx.tok_line;
      continue;
    }
    if (tok_is(tok, n, "endsolid")) {
      lex_skip_line(&lx);
      in_solid = 0;
      continue;
    }
    if (!tok_is(tok, n, "facet")) {
      RC_FAIL(RC_ERR_INPUT, path, lx.tok_line, "expected 'facet' or 'endsolid', got '%.*s'",
              quote_len(n), tok);
    }
    long facet_line = lx.tok_line;
    if (m->nfacet >= m->max_facets) {
      RC_FAIL(RC_ERR_LIMIT, path, facet_line, "more than %zu facets (the facet limit)",
              m->max_facets);
    }
    double normal[3], v[3][3];
    RC_TRY(lex_expect(&lx, "normal", facet_line, err));
    RC_TRY(lex_numbers(&lx, normal, 0, "normal", facet_line, err)); /* ignored */
    RC_TRY(lex_expect(&lx, "outer", facet_line, err));
    RC_TRY(lex_expect(&lx, "loop", facet_line, err));
    int nv = 0;
    while (1) {
      if (!lex_next(&lx, &tok, &n)) {
        RC_FAIL(RC_ERR_INPUT, path, facet_line,
                "truncated file: the facet is incomplete, the file ends after line %ld where "
                "'vertex' or 'endloop' was expected",
                lx.tok_line);
      }
      if (tok_is(tok, n, "endloop")) {
        break;
      }
      if (!tok_is(tok, n, "vertex")) {
        RC_FAIL(RC_ERR_INPUT, path, lx.tok_line, "expected 'vertex' or 'endloop', got '%.*s'",
                quote_len(n), tok);
      }
      if (nv == 3) {
        RC_FAIL(RC_ERR_INPUT, path, lx.tok_line,
                "facet of line %ld has more than 3 vertices (missing 'endloop'?)", facet_line);
      }
      RC_TRY(lex_numbers(&lx, v[nv], 1, "vertex", facet_line, err));
      nv++;
    }
    if (nv != 3) {
      RC_FAIL(RC_ERR_INPUT, path, lx.tok_line, "facet of line %ld has %d vertices (need 3)",
              facet_line, nv);
    }
    RC_TRY(lex_expect(&lx, "endfacet", facet_line, err));
    uint32_t idx[3];
    for (int k = 0; k < 3; k++) {
      RC_TRY(weld_vertex(&w, m, v[k], &idx[k], err));
    }
    RC_TRY(add_text_facet(m, idx[0], idx[1], idx[2], path, facet_line, err));
  }
  if (in_solid) {
    RC_FAIL(RC_ERR_INPUT, path, solid_line,
            "truncated file: the solid has no 'endsolid', the file ends after line %ld",
            lx.tok_line);
  }
  if (m->nfacet == 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "no facets in mesh file (ASCII STL without facets)");
  }
cleanup:
  rc_free(w.slot);
  return status;
}

/* Does the buffer start with "solid" after optional whitespace? */
static int starts_with_solid(const char *data, size_t size) {
  size_t i = bom_length(data, size);
  while (i < size && is_space(data[i])) {
    i++;
  }
  return size - i >= 5 && tok_is(data + i, 5, "solid");
}

/* Tell binary from ASCII STL: binary when the size matches the header's
 * triangle count, else ASCII when the text starts with "solid", else the
 * binary reader reports the size mismatch. */
static rc_status read_stl_auto(rc_mesh *m, const char *data, size_t size, const char *path,
                               rc_error *err) {
  if (size >= STL_HEADER) {
    uint32_t n = get_le32((const unsigned char *)data + 80);
    if ((unsigned long long)size == STL_HEADER + (unsigned long long)STL_RECORD * n) {
      return read_stl_binary(m, data, size, path, err);
    }
  }
  long line = 0;
  size_t off = 0;
  if (starts_with_solid(data, size) && !find_nontext(data, size, &line, &off)) {
    return read_stl_ascii(m, data, size, path, err);
  }
  return read_stl_binary(m, data, size, path, err);
}

/*
 * Read a mesh file into a new one-part mesh (*out, owned by the caller;
 * NULL on failure).  format AUTO: ".obj" (any case) is OBJ, ".stl" is STL
 * with binary told from ASCII by content (read_stl_auto), anything else is
 * RC_ERR_INPUT.  max_facets 0 means RC_MESH_DEFAULT_MAX_FACETS.
 * Failure: RC_ERR_INPUT with FILE:LINE (missing file, directory, empty file,
 * not text, unparsable or non-finite number, bad face index, short face or
 * facet, truncated file, no facets), RC_ERR_LIMIT (FILE:LINE of the facet
 * that crosses max_facets; line 0 for binary STL), RC_ERR_NOMEM, RC_ERR_IO.
 */
rc_status rc_mesh_io_read(rc_mesh **out, const char *path, rc_mesh_io_format format,
                          size_t max_facets, rc_error *err) {
  rc_status status = RC_OK;
  char *data = NULL;
  size_t size = 0;
  rc_mesh *m = NULL;
  *out = NULL;
  if (format == RC_MESHIO_AUTO) {
    if (has_extension(path, "obj")) {
      format = RC_MESHIO_OBJ;
    } else if (!has_extension(path, "stl")) {
      RC_FAIL(RC_ERR_INPUT, path, 0,
              "cannot tell the mesh format of '%s': expected the extension .obj or .stl", path);
    }
  }
  RC_TRY(rc_read_file_max(&data, &size, path, RC_IO_MAX_MESH, err));
  if (size == 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "empty mesh file (0 bytes)");
  }
  RC_TRY(new_import_mesh(&m, max_facets, err));
  switch (format) {
  case RC_MESHIO_OBJ:
    RC_TRY(read_obj(m, data, size, path, err));
    break;
  case RC_MESHIO_STL_ASCII:
    RC_TRY(read_stl_ascii(m, data, size, path, err));
    break;
  case RC_MESHIO_STL_BINARY:
    RC_TRY(read_stl_binary(m, data, size, path, err));
    break;
  case RC_MESHIO_AUTO:
    RC_TRY(read_stl_auto(m, data, size, path, err));
    break;
  default:
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "unknown mesh format %d", (int)format);
  }
  RC_TRY(rc_mesh_end_parts(m, err));
  *out = m;
  m = NULL;
cleanup:
  rc_mesh_destroy(&m);
  rc_free(data);
  return status;
}

/* ---------------------------------------------------------------- writers */

/* Check that every vertex a facet uses can be written: finite, and for STL
 * within the float range |x| <= FLT_MAX (converting a larger double to float
 * would be undefined behaviour). */
static rc_status check_writable(const rc_mesh *m, int as_float, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  if (m->nfacet == 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "cannot write a mesh without facets");
  }
  if (as_float && m->nfacet > (size_t)UINT32_MAX) {
    RC_FAIL(RC_ERR_LIMIT, path, 0, "%zu facets do not fit in a binary STL (limit %lu)", m->nfacet,
            (unsigned long)UINT32_MAX);
  }
  for (size_t i = 0; i < 3 * m->nfacet; i++) {
    const double *v = m->vert + 3 * (size_t)m->tri[i];
    for (int d = 0; d < 3; d++) {
      if (!isfinite(v[d]) || (as_float && fabs(v[d]) > (double)FLT_MAX)) {
        RC_FAIL(RC_ERR_INPUT, path, 0,
                "vertex %lu of facet %zu has coordinate %g, which %s cannot store",
                (unsigned long)m->tri[i], i / 3, v[d], as_float ? "STL (float)" : "OBJ");
      }
    }
  }
cleanup:
  return status;
}

static void write_obj(const rc_mesh *m, FILE *fp) {
  fprintf(fp, "# recoil mesh: %zu vertices, %zu facets\n", m->nvert, m->nfacet);
  for (size_t v = 0; v < m->nvert; v++) {
    const double *p = m->vert + 3 * v;
    fprintf(fp, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
  }
  for (size_t f = 0; f < m->nfacet; f++) {
    const uint32_t *t = m->tri + 3 * f;
    fprintf(fp, "f %lu %lu %lu\n", (unsigned long)t[0] + 1, (unsigned long)t[1] + 1,
            (unsigned long)t[2] + 1);
  }
}

static void write_stl_binary(const rc_mesh *m, FILE *fp) {
  unsigned char header[STL_HEADER];
  memset(header, ' ', 80);
  const char *title = "recoil binary STL";
  memcpy(header, title, strlen(title));
  put_le32(header + 80, (uint32_t)m->nfacet);
  fwrite(header, 1, sizeof header, fp);
  for (size_t f = 0; f < m->nfacet; f++) {
    unsigned char rec[STL_RECORD];
    for (int d = 0; d < 3; d++) {
      put_le_float(rec + 4 * d, (float)m->normal[3 * f + (size_t)d]);
    }
    for (size_t k = 0; k < 3; k++) {
      const double *p = m->vert + 3 * (size_t)m->tri[3 * f + k];
      for (size_t d = 0; d < 3; d++) {
        put_le_float(rec + 12 + 12 * k + 4 * d, (float)p[d]);
      }
    }
    rec[48] = 0;
    rec[49] = 0;
    fwrite(rec, 1, sizeof rec, fp);
  }
}

static void write_stl_ascii(const rc_mesh *m, FILE *fp) {
  fprintf(fp, "solid recoil\n");
  for (size_t f = 0; f < m->nfacet; f++) {
    const double *nv = m->normal + 3 * f;
    fprintf(fp, "  facet normal %.9g %.9g %.9g\n    outer loop\n", (double)(float)nv[0],
            (double)(float)nv[1], (double)(float)nv[2]);
    for (size_t k = 0; k < 3; k++) {
      const double *p = m->vert + 3 * (size_t)m->tri[3 * f + k];
      fprintf(fp, "      vertex %.9g %.9g %.9g\n", (double)(float)p[0], (double)(float)p[1],
              (double)(float)p[2]);
    }
    fprintf(fp, "    endloop\n  endfacet\n");
  }
  fprintf(fp, "endsolid recoil\n");
}

/*
 * Write m's geometry to path.  OBJ: a comment line, every vertex as
 * "v %.17g %.17g %.17g" (reads back bit-identical), every facet as
 * "f a b c" (1-based).  Binary STL: 80-byte header (not starting with
 * "solid"), uint32 count, per facet the float normal, 3 float vertices and
 * a zero attribute word, all little-endian.  ASCII STL: each value rounded
 * to float and printed with "%.9g" (reads back as the same float).
 * Failure, before anything is written: RC_ERR_INPUT for an unknown
 * extension (AUTO), a mesh without facets, a non-finite coordinate, or (STL)
 * |coordinate| > FLT_MAX; RC_ERR_LIMIT for more than 2^32-1 facets in STL.
 * RC_ERR_IO when the file cannot be created or completed; an existing file
 * at path is then left untouched.
 */
rc_status rc_mesh_io_write(const rc_mesh *m, const char *path, rc_mesh_io_format format,
                           rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of = {NULL, NULL, NULL};
  if (format == RC_MESHIO_AUTO) {
    if (has_extension(path, "obj")) {
      format = RC_MESHIO_OBJ;
    } else if (has_extension(path, "stl")) {
      format = RC_MESHIO_STL_BINARY;
    } else {
      RC_FAIL(RC_ERR_INPUT, path, 0,
              "cannot tell the mesh format of '%s': expected the extension .obj or .stl", path);
    }
  }
  if (format != RC_MESHIO_OBJ && format != RC_MESHIO_STL_ASCII && format != RC_MESHIO_STL_BINARY) {
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "unknown mesh format %d", (int)format);
  }
  RC_TRY(check_writable(m, format != RC_MESHIO_OBJ, path, err));
  RC_TRY(rc_outfile_open(&of, path, err));
  if (format == RC_MESHIO_OBJ) {
    write_obj(m, of.fp);
  } else if (format == RC_MESHIO_STL_BINARY) {
    write_stl_binary(m, of.fp);
  } else {
    write_stl_ascii(m, of.fp);
  }
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  rc_outfile_abort(&of);
  return status;
}
