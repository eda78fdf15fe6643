/*
 * rc_scene.c -- reading scene XML into an rc_scene.
 *
 * Reading goes in four passes over one libxml2 tree, each reporting the
 * first problem as FILE:LINE:
 *   1. well-formedness (libxml2 parser, network and entity expansion off);
 *   2. names: every element's attributes against the attribute table that is
 *      derived from the embedded RELAX NG schema itself (unknown attribute,
 *      missing required attribute, enumerated value) -- this gives specific
 *      messages where RELAX NG says only "failed to validate attributes";
 *   3. RELAX NG validation against the same schema (structure);
 *   4. values: numbers, ranges, references between materials and parts.
 * Passes 1 to 3 are the XML stage, src/xml (rc_xml.h, the only user of
 * libxml2, also used by the study reader); pass 4 is this file, which walks
 * the tree through rc_xml.h's opaque handles.  Material libraries named
 * by <materials file=...> go through the same passes.  The schema (table
 * and compiled RELAX NG) is built once per process (rc_xml_schema_shared);
 * the only other global state is libxml2's error hook, which is set and
 * restored around each parse.
 */
#include "rc_scene.h"
#include "../core/rc_alloc.h"
#include "../core/rc_num.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../core/rc_array.h"
#include "rc_names.h"
#include "../xml/rc_xml.h"

extern const char rc_scene_schema_rng[];

const char *rc_scene_schema_text(void) {
  return rc_scene_schema_rng;
}

const char *rc_scene_xml_version(void) {
  return rc_xml_version();
}

/* ------------------------------------------------------------------ */
/* small helpers                                                        */

/* Append one element of `size` bytes (copied from elem) to the array *arr
 * of *n elements (rc_array_reserve: amortised O(1)). 0 on allocation
 * failure (unchanged). */
static int append(void *arr, size_t *n, const void *elem, size_t size) {
  void **a = arr;
  if (!rc_array_reserve(a, *n, *n + 1, size)) {
    return 0;
  }
  memcpy((char *)*a + *n * size, elem, size);
  (*n)++;
  return 1;
}

/* ------------------------------------------------------------------ */
/* numbers                                                              */

typedef struct reader {
  rc_scene *scene;
  const char *file; /* file being read (scene or library) */
  rc_error *err;
  const rc_xml_schema *schema; /* the embedded scene schema (rc_xml_schema_shared) */
  int depth;                   /* library nesting */
  rc_names part_index;         /* part name -> index (borrowed keys: the parts' names) */
  rc_names mat_index;          /* material name -> index */
  rc_names src_index;          /* pointlike source name -> index */
} reader;

/* Parse up to `max` finite numbers from the attribute text. Returns count in
 * *n. Any non-number or non-finite token is an error naming the attribute. */
static rc_status parse_numbers(reader *r, const rc_xml_node *node, const char *attr,
                               const char *text, double *out, size_t max, size_t *n) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  const char *p = text;
  size_t k = 0;
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == ',') {
      p++;
    }
    if (*p == '\0') {
      break;
    }
    char *end = NULL;
    errno = 0;
    double v = rc_strtod(p, &end);
    if (end == p) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
              "%s=\"%s\" on <%s>: '%.20s' is not a number", attr, text, rc_xml_name(node), p);
    }
    if (!isfinite(v)) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
              "%s=\"%s\" on <%s>: %.*s is not a finite number", attr, text, rc_xml_name(node),
              (int)(end - p), p);
    }
    if (errno == ERANGE) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
              "%s=\"%s\" on <%s>: %.*s is out of range (a nonzero magnitude must lie in "
              "[2.2250738585072014e-308, 1.7976931348623157e308])",
              attr, text, rc_xml_name(node), (int)(end - p), p);
    }
    if (k >= max) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node), "%s=\"%s\" on <%s>: more than %zu numbers",
              attr, text, rc_xml_name(node), max);
    }
    out[k++] = v;
    p = end;
  }
  *n = k;
cleanup:
  return status;
}

enum { ANY = 0, POSITIVE = 1, NONNEG = 2, UNIT = 3 };

static const char *constraint_text(int c) {
  switch (c) {
  case POSITIVE:
    return "> 0";
  case NONNEG:
    return ">= 0";
  case UNIT:
    return "in [0, 1]";
  default:
    return "";
  }
}

/* Read `count` numbers (exactly) from attribute attr, each satisfying
 * constraint c. *present = 0 (values untouched) when the attribute is absent
 * and not required. */
static rc_status get_numbers(reader *r, const rc_xml_node *node, const char *attr, double *out,
                             size_t count, int c, int required, int *present) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  char *text = NULL;
  RC_TRY(rc_xml_attr_copy(node, attr, &text, err));
  if (present) {
    *present = text != NULL;
  }
  if (text == NULL) {
    if (required) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node), "<%s> needs the attribute '%s'",
              rc_xml_name(node), attr);
    }
    goto cleanup;
  }
  double v[16];
  size_t n = 0;
  RC_TRY(parse_numbers(r, node, attr, text, v, count < 16 ? count : 16, &n));
  if (n != count) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
            "%s=\"%s\" on <%s>: expected %zu number%s, got %zu", attr, text, rc_xml_name(node),
            count, count == 1 ? "" : "s", n);
  }
  for (size_t i = 0; i < n; i++) {
    int bad = (c == POSITIVE && !(v[i] > 0)) || (c == NONNEG && !(v[i] >= 0)) ||
              (c == UNIT && !(v[i] >= 0 && v[i] <= 1));
    if (bad) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node), "%s=\"%s\" on <%s>: must be %s, got %g",
              attr, text, rc_xml_name(node), constraint_text(c), v[i]);
    }
    out[i] = v[i];
  }
cleanup:
  rc_free(text);
  return status;
}

static rc_status get_double(reader *r, const rc_xml_node *node, const char *attr, double *out,
                            int c, int required) {
  return get_numbers(r, node, attr, out, 1, c, required, NULL);
}

/* Resolution counts: integers in [lo, RC_SCENE_MAX_COUNT]; 1 to `max` of them. */
#define RC_SCENE_MAX_COUNT 100000000
static rc_status get_counts(reader *r, const rc_xml_node *node, const char *attr, int *out,
                            size_t min, size_t max, int lo) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  char *text = NULL;
  RC_TRY(rc_xml_attr_copy(node, attr, &text, err));
  if (text == NULL) {
    goto cleanup;
  }
  double v[16];
  size_t n = 0;
  RC_TRY(parse_numbers(r, node, attr, text, v, max, &n));
  if (n < min || n > max) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
            "%s=\"%s\" on <%s>: expected %zu to %zu integers", attr, text, rc_xml_name(node), min,
            max);
  }
  for (size_t i = 0; i < n; i++) {
    if (v[i] != floor(v[i]) || v[i] < lo || v[i] > RC_SCENE_MAX_COUNT) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
              "%s=\"%s\" on <%s>: %g is not an integer in [%d, %d]", attr, text, rc_xml_name(node),
              v[i], lo, RC_SCENE_MAX_COUNT);
    }
    out[i] = (int)v[i];
  }
  for (size_t i = n; i < max; i++) {
    out[i] = out[n - 1]; /* "n" alone means the same count in every direction */
  }
cleanup:
  rc_free(text);
  return status;
}

/* rotate="ax ay az deg" then translate="x y z", composed as T * R. */
static rc_status get_placement(reader *r, const rc_xml_node *node, rc_xform *x) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  double rot[4] = {0, 0, 1, 0}, tr[3] = {0, 0, 0};
  int has_rot = 0;
  RC_TRY(get_numbers(r, node, "rotate", rot, 4, ANY, 0, &has_rot));
  RC_TRY(get_numbers(r, node, "translate", tr, 3, ANY, 0, NULL));
  if (has_rot && rot[0] == 0 && rot[1] == 0 && rot[2] == 0) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node),
            "rotate on <%s>: the axis (0 0 0) has no direction", rc_xml_name(node));
  }
  rc_xform R = rc_xform_rotation(rc_v3(rot[0], rot[1], rot[2]), rot[3]);
  rc_xform T = rc_xform_translation(rc_v3(tr[0], tr[1], tr[2]));
  *x = rc_xform_compose(&T, &R);
cleanup:
  return status;
}

/* ------------------------------------------------------------------ */
/* materials                                                            */

static rc_status read_document(reader *r, const char *path, const char *mem, size_t mem_size,
                               const char *root_name, rc_xml_doc **doc_out);

static rc_status add_material(reader *r, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_scene *s = r->scene;
  rc_material m;
  memset(&m, 0, sizeof m);
  m.line = rc_xml_line(node);
  RC_TRY(rc_xml_attr_copy(node, "name", &m.name, err));
  RC_CHECK_ALLOC(m.name, 1); /* required by the schema */
  m.file = rc_xml_strdup(r->file);
  RC_CHECK_ALLOC(m.file, strlen(r->file) + 1);
  if (m.name[0] == '\0') {
    RC_FAIL(RC_ERR_INPUT, r->file, m.line, "<material> has an empty name");
  }
  size_t prev = rc_names_get(&r->mat_index, m.name);
  if (prev != (size_t)-1) {
    RC_FAIL(RC_ERR_INPUT, r->file, m.line, "material '%s' is defined twice (first at %s:%ld)",
            m.name, s->materials[prev].file, s->materials[prev].line);
  }
  double d = NAN, sp = NAN, e = NAN;
  int hd = 0, hs = 0, he = 0;
  RC_TRY(get_numbers(r, node, "diffuse", &d, 1, UNIT, 0, &hd));
  RC_TRY(get_numbers(r, node, "specular", &sp, 1, UNIT, 0, &hs));
  RC_TRY(get_numbers(r, node, "emissivity", &e, 1, UNIT, 0, &he));
  if (!hd && !hs && !he) {
    RC_FAIL(RC_ERR_INPUT, r->file, m.line,
            "material '%s' needs its infrared optics: diffuse and specular, or emissivity", m.name);
  }
  /* Opaque grey surface: emissivity = absorptance = 1 - diffuse - specular
   * (docs/theory.md, Eq. 1). Missing members follow from the others; a
   * missing specular with nothing to derive it from is 0. */
  const double tol = 1e-9;
  if (hd && hs && he) {
    if (fabs(1.0 - d - sp - e) > tol) {
      RC_FAIL(RC_ERR_INPUT, r->file, m.line,
              "material '%s': diffuse %g + specular %g + emissivity %g = %.12g, not 1", m.name, d,
              sp, e, d + sp + e);
    }
  } else if (hd && hs) {
    e = 1.0 - d - sp;
  } else if (he && hs) {
    d = 1.0 - e - sp;
  } else if (hd && he) {
    sp = 1.0 - d - e;
  } else if (he) {
    sp = 0.0;
    d = 1.0 - e;
  } else if (hd) {
    sp = 0.0;
    e = 1.0 - d;
  } else {
    d = 0.0;
    e = 1.0 - sp;
  }
  if (d < -tol || sp < -tol || e < -tol) {
    RC_FAIL(RC_ERR_INPUT, r->file, m.line,
            "material '%s': diffuse %g + specular %g exceeds 1 (emissivity would be %g)", m.name, d,
            sp, e);
  }
  m.diffuse = d < 0 ? 0 : d;
  m.specular = sp < 0 ? 0 : sp;
  m.emissivity = e < 0 ? 0 : e;
  m.phong = RC_MATERIAL_DEFAULT_PHONG;
  m.solar_absorptance = m.emissivity;
  m.conductivity = m.density = m.specific_heat = m.thickness = NAN;
  RC_TRY(get_double(r, node, "phong", &m.phong, POSITIVE, 0));
  RC_TRY(get_double(r, node, "solar-absorptance", &m.solar_absorptance, UNIT, 0));
  RC_TRY(get_double(r, node, "conductivity", &m.conductivity, NONNEG, 0));
  RC_TRY(get_double(r, node, "density", &m.density, POSITIVE, 0));
  RC_TRY(get_double(r, node, "specific-heat", &m.specific_heat, POSITIVE, 0));
  RC_TRY(get_double(r, node, "thickness", &m.thickness, POSITIVE, 0));
  if (!append(&s->materials, &s->nmaterials, &m, sizeof m)) {
    RC_CHECK_ALLOC(NULL, (s->nmaterials + 1) * sizeof m);
  }
  memset(&m, 0, sizeof m);
  RC_CHECK_ALLOC(
      rc_names_put(&r->mat_index, s->materials[s->nmaterials - 1].name, s->nmaterials - 1) ? s
                                                                                           : NULL,
      64);
cleanup:
  rc_free(m.name);
  rc_free(m.file);
  return status;
}

static rc_status read_library(reader *r, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_xml_doc *doc = NULL;
  char *rel = NULL;
  char *path = NULL;
  const char *outer = r->file;
  RC_TRY(rc_xml_attr_copy(node, "file", &rel, err));
  RC_CHECK_ALLOC(rel, 1); /* required by the schema */
  path = rc_xml_path_beside(r->file, rel);
  RC_CHECK_ALLOC(path, strlen(rel) + 1);
  struct stat st;
  if (stat(path, &st) != 0) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node), "material library '%s' not found (%s)", rel,
            path);
  }
  if (S_ISDIR(st.st_mode)) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node), "material library '%s' is a directory", rel);
  }
  RC_TRY(read_document(r, path, NULL, 0, "materials", &doc));
  r->file = path;
  for (const rc_xml_node *n = rc_xml_first(rc_xml_root(doc)); n; n = rc_xml_next(n)) {
    if (rc_xml_is(n, "material")) {
      RC_TRY(add_material(r, n));
    }
  }
cleanup:
  r->file = outer;
  if (doc) {
    rc_xml_doc_free(doc);
  }
  rc_free(rel);
  rc_free(path);
  return status;
}

/* ------------------------------------------------------------------ */
/* parts and primitives                                                 */

static const struct {
  const char *name;
  rc_prim_kind kind;
} prim_names[] = {
    {"rectangle", RC_PRIM_RECTANGLE},   {"disk", RC_PRIM_DISK},
    {"polygon", RC_PRIM_POLYGON},       {"box", RC_PRIM_BOX},
    {"cylinder", RC_PRIM_CYLINDER},     {"cone", RC_PRIM_CONE},
    {"prism", RC_PRIM_PRISM},           {"sphere", RC_PRIM_SPHERE},
    {"paraboloid", RC_PRIM_PARABOLOID}, {"mesh", RC_PRIM_MESH},
};

static int caps_value(const rc_xml_node *node) {
  /* the tree's own text: nothing to allocate, so absent is never out of memory */
  const char *c = rc_xml_attr_text(node, "caps");
  int v = RC_CAPS_NONE;
  if (c) {
    v = strcmp(c, "both") == 0     ? RC_CAPS_BOTH
        : strcmp(c, "top") == 0    ? RC_CAPS_TOP
        : strcmp(c, "bottom") == 0 ? RC_CAPS_BOTTOM
                                   : RC_CAPS_NONE;
  }
  return v;
}

static rc_status read_primitive(reader *r, rc_part *part, const rc_xml_node *node,
                                rc_prim_kind kind, double part_max_edge) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_primitive p;
  memset(&p, 0, sizeof p);
  p.kind = kind;
  p.line = rc_xml_line(node);
  p.file = r->scene->file;
  p.max_edge = part_max_edge;
  p.scale = 1.0;
  RC_TRY(get_double(r, node, "max-edge", &p.max_edge, POSITIVE, 0));
  rc_xform local;
  RC_TRY(get_placement(r, node, &local));
  p.xform = rc_xform_compose(&part->xform, &local);
  RC_TRY(get_counts(r, node, "segments", &p.segments, 1, 1, 3));
  RC_TRY(get_counts(r, node, "rings", &p.rings, 1, 1, 1));
  switch (kind) {
  case RC_PRIM_RECTANGLE:
    RC_TRY(get_numbers(r, node, "size", p.size, 2, POSITIVE, 1, NULL));
    RC_TRY(get_counts(r, node, "divisions", p.divisions, 1, 2, 1));
    break;
  case RC_PRIM_BOX:
    RC_TRY(get_numbers(r, node, "size", p.size, 3, POSITIVE, 1, NULL));
    RC_TRY(get_counts(r, node, "divisions", p.divisions, 1, 3, 1));
    p.closed = 1;
    break;
  case RC_PRIM_DISK:
    RC_TRY(get_double(r, node, "radius", &p.radius, POSITIVE, 1));
    RC_TRY(get_double(r, node, "inner-radius", &p.inner_radius, NONNEG, 0));
    if (p.inner_radius >= p.radius) {
      RC_FAIL(RC_ERR_INPUT, r->file, p.line, "<disk>: inner-radius %g must be below radius %g",
              p.inner_radius, p.radius);
    }
    break;
  case RC_PRIM_POLYGON: {
    char *text = NULL;
    double *pts = NULL;
    size_t n = 0;
    RC_TRY(rc_xml_attr_copy(node, "points", &text, err));
    RC_CHECK_ALLOC(text, 1); /* required by the schema */
    size_t cap = strlen(text) / 2 + 3;
    pts = rc_malloc(cap * sizeof *pts);
    if (pts == NULL) {
      rc_free(text);
      RC_CHECK_ALLOC(pts, cap * sizeof *pts);
    }
    status = parse_numbers(r, node, "points", text, pts, cap, &n);
    rc_free(text);
    p.points = pts;
    if (status != RC_OK) {
      goto cleanup;
    }
    if (n % 3 != 0) {
      RC_FAIL(RC_ERR_INPUT, r->file, p.line,
              "<polygon> points: %zu numbers is not a list of x y z triples", n);
    }
    p.npoints = n / 3;
    if (p.npoints < 3) {
      RC_FAIL(RC_ERR_INPUT, r->file, p.line, "<polygon> needs at least 3 points, got %zu",
              p.npoints);
    }
    break;
  }
  case RC_PRIM_CYLINDER:
    RC_TRY(get_double(r, node, "radius", &p.radius, POSITIVE, 1));
    RC_TRY(get_double(r, node, "length", &p.length, POSITIVE, 1));
    RC_TRY(get_counts(r, node, "divisions", p.divisions, 1, 1, 1));
    p.caps = caps_value(node);
    p.closed = p.caps == RC_CAPS_BOTH;
    break;
  case RC_PRIM_CONE:
    RC_TRY(get_double(r, node, "radius", &p.radius, NONNEG, 1));
    RC_TRY(get_double(r, node, "top-radius", &p.top_radius, NONNEG, 1));
    RC_TRY(get_double(r, node, "length", &p.length, POSITIVE, 1));
    RC_TRY(get_counts(r, node, "divisions", p.divisions, 1, 1, 1));
    if (p.radius == 0 && p.top_radius == 0) {
      RC_FAIL(RC_ERR_INPUT, r->file, p.line, "<cone>: radius and top-radius are both 0");
    }
    p.caps = caps_value(node);
    p.closed = p.caps == RC_CAPS_BOTH || (p.radius == 0 && (p.caps & RC_CAPS_TOP)) ||
               (p.top_radius == 0 && (p.caps & RC_CAPS_BOTTOM));
    break;
  case RC_PRIM_PRISM: {
    double ns = 0;
    RC_TRY(get_double(r, node, "sides", &ns, POSITIVE, 1));
    if (ns != floor(ns) || ns < 3 || ns > 100000) {
      RC_FAIL(RC_ERR_INPUT, r->file, p.line, "<prism> sides=\"%g\": expected an integer >= 3", ns);
    }
    p.nsides = (int)ns;
    RC_TRY(get_double(r, node, "radius", &p.radius, POSITIVE, 1));
    RC_TRY(get_double(r, node, "length", &p.length, POSITIVE, 1));
    RC_TRY(get_counts(r, node, "divisions", p.divisions, 1, 1, 1));
    p.caps = caps_value(node);
    p.closed = p.caps == RC_CAPS_BOTH;
    break;
  }
  case RC_PRIM_SPHERE:
    RC_TRY(get_double(r, node, "radius", &p.radius, POSITIVE, 1));
    RC_TRY(get_counts(r, node, "divisions", p.divisions, 1, 1, 2));
    p.closed = 1;
    break;
  case RC_PRIM_PARABOLOID:
    RC_TRY(get_double(r, node, "diameter", &p.diameter, POSITIVE, 1));
    RC_TRY(get_double(r, node, "focal-length", &p.focal_length, POSITIVE, 1));
    break;
  case RC_PRIM_MESH: {
    char *rel = NULL;
    RC_TRY(rc_xml_attr_copy(node, "file", &rel, err));
    RC_CHECK_ALLOC(rel, 1); /* required by the schema */
    p.mesh_file = rc_xml_path_beside(r->scene->file, rel);
    if (p.mesh_file == NULL) {
      rc_free(rel);
      RC_CHECK_ALLOC(p.mesh_file, 1);
    }
    struct stat st;
    int missing = stat(p.mesh_file, &st) != 0, dir = !missing && S_ISDIR(st.st_mode);
    if (missing || dir) {
      rc_error_set(err, RC_ERR_INPUT, r->file, p.line, "mesh file '%s' %s (%s)", rel,
                   missing ? "not found" : "is a directory", p.mesh_file);
      rc_free(rel);
      status = RC_ERR_INPUT;
      goto cleanup;
    }
    rc_free(rel);
    RC_TRY(get_double(r, node, "scale", &p.scale, POSITIVE, 0));
    break;
  }
  default:
    RC_FAIL(RC_ERR_INTERNAL, r->file, p.line, "unhandled primitive kind %d", (int)kind);
  }
  if (!append(&part->prims, &part->nprims, &p, sizeof p)) {
    RC_CHECK_ALLOC(NULL, (part->nprims + 1) * sizeof p);
  }
  memset(&p, 0, sizeof p);
cleanup:
  rc_free(p.points);
  rc_free(p.mesh_file);
  return status;
}

/* <power half-life="s"><point time="s" power="W"/>...</power> */
static rc_status read_power(reader *r, rc_part *part, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  part->power_line = rc_xml_line(node);
  RC_TRY(get_double(r, node, "half-life", &part->half_life, POSITIVE, 0));
  size_t n = 0, nt = 0;
  for (const rc_xml_node *c = rc_xml_first(node); c; c = rc_xml_next(c)) {
    n += rc_xml_is(c, "point");
    nt += rc_xml_is(c, "term");
  }
  if (nt > 0) {
    /* Eq. 19b: W(t) = sum_k W_k 2^(-t / T_k) */
    part->terms = rc_calloc(nt, sizeof *part->terms);
    RC_CHECK_ALLOC(part->terms, nt * sizeof *part->terms);
    for (const rc_xml_node *c = rc_xml_first(node); c; c = rc_xml_next(c)) {
      if (rc_xml_is(c, "term")) {
        rc_power_term *tm = &part->terms[part->nterms++];
        RC_TRY(get_double(r, c, "power", &tm->power, ANY, 1));
        RC_TRY(get_double(r, c, "half-life", &tm->half_life, POSITIVE, 1));
      }
    }
    double w0 = rc_part_power_at(part, 0.0);
    if (!(w0 >= 0.0)) {
      RC_FAIL(RC_ERR_INPUT, r->file, part->power_line,
              "power of part '%s' is negative at t = 0: the terms sum to %g W", part->name, w0);
    }
  }
  if (n == 0) {
    goto cleanup;
  }
  part->schedule = rc_calloc(n, sizeof *part->schedule);
  RC_CHECK_ALLOC(part->schedule, n * sizeof *part->schedule);
  for (const rc_xml_node *c = rc_xml_first(node); c; c = rc_xml_next(c)) {
    if (!rc_xml_is(c, "point")) {
      continue;
    }
    rc_power_point *pt = &part->schedule[part->nschedule];
    RC_TRY(get_double(r, c, "time", &pt->time, ANY, 1));
    RC_TRY(get_double(r, c, "power", &pt->power, NONNEG, 1));
    if (part->nschedule > 0 && !(pt->time > part->schedule[part->nschedule - 1].time)) {
      RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(c),
              "power schedule of part '%s' is not increasing in time: %g s after %g s", part->name,
              pt->time, part->schedule[part->nschedule - 1].time);
    }
    part->nschedule++;
  }
cleanup:
  return status;
}

double rc_part_power_at(const rc_part *part, double t) {
  double w = isnan(part->power) ? 0.0 : part->power;
  if (part->nterms > 0) {
    /* Eq. 19b */
    w = 0.0;
    for (size_t k = 0; k < part->nterms; k++) {
      w += part->terms[k].power * exp2(-t / part->terms[k].half_life);
    }
  } else if (part->nschedule > 0) {
    const rc_power_point *p = part->schedule;
    size_t n = part->nschedule;
    if (t <= p[0].time) {
      w = p[0].power;
    } else if (t >= p[n - 1].time) {
      w = p[n - 1].power;
    } else {
      size_t k = 1;
      while (p[k].time < t) {
        k++;
      }
      double u = (t - p[k - 1].time) / (p[k].time - p[k - 1].time);
      w = p[k - 1].power + u * (p[k].power - p[k - 1].power);
    }
  }
  /* Eq. 19: exponential decay W(t) = W_base(t) 2^(-t / T_half) */
  if (!isnan(part->half_life)) {
    w *= exp2(-t / part->half_life);
  }
  return w;
}

/* Material names of parts are resolved after the whole scene is read (a
 * part may name a material defined further down). */
typedef struct pending_refs {
  char **material;
  char **back;
  size_t n; /* entries filled */
} pending_refs;

/*
 * <blanket inner="front|back" epsilon-star | layers + layer-emissivity
 * conductance areal-capacity>: eps* given, or from N shields of emissivity e
 * between the inner and outer layers, all N + 1 gaps between surfaces of
 * emissivity e (docs/theory.md 9.8, (H18)):
 *   eps* = 1 / ((N + 1) (2 / e - 1)).
 */
static rc_status read_blanket(reader *r, rc_part *part, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  long line = rc_xml_line(node);
  char *inner = NULL;
  if (part->blanket_line != 0) {
    RC_FAIL(RC_ERR_INPUT, r->file, line, "part '%s' has a second <blanket> (first at line %ld)",
            part->name, part->blanket_line);
  }
  part->blanket_line = line;
  RC_TRY(rc_xml_attr_copy(node, "inner", &inner, err));
  if (inner == NULL || (strcmp(inner, "front") != 0 && strcmp(inner, "back") != 0)) {
    RC_FAIL(RC_ERR_INPUT, r->file, line, "<blanket> needs inner=\"front\" or inner=\"back\"");
  }
  part->blanket_inner = strcmp(inner, "front") == 0 ? RC_SIDE_FRONT : RC_SIDE_BACK;
  int has_eps = 0, has_n = 0, has_e = 0;
  double eps = NAN, n = NAN, e = NAN;
  RC_TRY(get_numbers(r, node, "epsilon-star", &eps, 1, ANY, 0, &has_eps));
  RC_TRY(get_numbers(r, node, "layers", &n, 1, ANY, 0, &has_n));
  RC_TRY(get_numbers(r, node, "layer-emissivity", &e, 1, ANY, 0, &has_e));
  if (has_eps == (has_n || has_e) || has_n != has_e) {
    RC_FAIL(RC_ERR_INPUT, r->file, line,
            "<blanket> needs either epsilon-star or both layers and layer-emissivity");
  }
  if (has_eps && !(eps > 0.0 && eps <= 1.0)) {
    RC_FAIL(RC_ERR_INPUT, r->file, line, "<blanket> epsilon-star=\"%g\": must be in (0, 1]", eps);
  }
  if (has_n) {
    if (!(n >= 1.0 && n <= 1e6 && n == floor(n))) {
      RC_FAIL(RC_ERR_INPUT, r->file, line, "<blanket> layers=\"%g\": must be an integer >= 1", n);
    }
    if (!(e > 0.0 && e <= 1.0)) {
      RC_FAIL(RC_ERR_INPUT, r->file, line, "<blanket> layer-emissivity=\"%g\": must be in (0, 1]",
              e);
    }
    part->blanket_layers = (int)n;
    part->blanket_layer_emissivity = e;
    eps = 1.0 / ((n + 1.0) * (2.0 / e - 1.0)); /* (H18) */
  }
  part->blanket_epsilon = eps;
  part->blanket_conductance = part->blanket_capacity = 0.0;
  RC_TRY(get_double(r, node, "conductance", &part->blanket_conductance, NONNEG, 0));
  RC_TRY(get_double(r, node, "areal-capacity", &part->blanket_capacity, NONNEG, 0));
  if (!isfinite(part->blanket_conductance) || !isfinite(part->blanket_capacity)) {
    RC_FAIL(RC_ERR_INPUT, r->file, line, "<blanket> conductance and areal-capacity must be finite");
  }
cleanup:
  rc_free(inner);
  return status;
}

static rc_status read_part(reader *r, const rc_xml_node *node, pending_refs *refs) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_scene *s = r->scene;
  rc_part part;
  memset(&part, 0, sizeof part);
  char *mat = NULL, *back = NULL, *sides = NULL;
  part.line = rc_xml_line(node);
  RC_TRY(rc_xml_attr_copy(node, "name", &part.name, err));
  RC_CHECK_ALLOC(part.name, 1); /* required by the schema */
  if (part.name[0] == '\0') {
    RC_FAIL(RC_ERR_INPUT, r->file, part.line, "<part> has an empty name");
  }
  size_t prev = rc_names_get(&r->part_index, part.name);
  if (prev != (size_t)-1) {
    RC_FAIL(RC_ERR_INPUT, r->file, part.line, "duplicate part name '%s' (first at line %ld)",
            part.name, s->parts[prev].line);
  }
  RC_TRY(rc_xml_attr_copy(node, "material", &mat, err));
  RC_TRY(rc_xml_attr_copy(node, "back-material", &back, err));
  RC_TRY(rc_xml_attr_copy(node, "sides", &sides, err));
  part.sides = sides == NULL                 ? 0
               : strcmp(sides, "front") == 0 ? RC_SIDE_FRONT
               : strcmp(sides, "back") == 0  ? RC_SIDE_BACK
               : strcmp(sides, "none") == 0  ? RC_SIDE_NONE
                                             : RC_SIDE_BOTH;
  part.power = part.temperature = part.thickness = NAN;
  RC_TRY(get_double(r, node, "power", &part.power, NONNEG, 0));
  RC_TRY(get_double(r, node, "temperature", &part.temperature, POSITIVE, 0));
  RC_TRY(get_double(r, node, "thickness", &part.thickness, POSITIVE, 0));
  RC_TRY(get_placement(r, node, &part.xform));
  double max_edge = s->max_edge;
  RC_TRY(get_double(r, node, "max-edge", &max_edge, POSITIVE, 0));
  part.half_life = NAN;
  part.blanket_epsilon = part.blanket_layer_emissivity = NAN;
  for (const rc_xml_node *n = rc_xml_first(node); n; n = rc_xml_next(n)) {
    if (rc_xml_is(n, "power")) {
      RC_TRY(read_power(r, &part, n));
      continue;
    }
    if (rc_xml_is(n, "blanket")) {
      RC_TRY(read_blanket(r, &part, n));
      continue;
    }
    if (!rc_xml_is(n, NULL)) {
      continue;
    }
    for (size_t k = 0; k < sizeof prim_names / sizeof prim_names[0]; k++) {
      if (strcmp(rc_xml_name(n), prim_names[k].name) == 0) {
        RC_TRY(read_primitive(r, &part, n, prim_names[k].kind, max_edge));
      }
    }
  }
  size_t np = s->nparts;
  void *a = s->parts, *m1 = refs->material, *m2 = refs->back;
  int ok = rc_array_reserve(&a, np, np + 1, sizeof *s->parts);
  s->parts = a;
  ok = ok && rc_array_reserve(&m1, np, np + 1, sizeof *refs->material);
  refs->material = m1;
  ok = ok && rc_array_reserve(&m2, np, np + 1, sizeof *refs->back);
  refs->back = m2;
  RC_CHECK_ALLOC(ok ? a : NULL, (np + 1) * sizeof *s->parts);
  RC_CHECK_ALLOC(rc_names_put(&r->part_index, part.name, s->nparts) ? a : NULL, 64);
  refs->material[s->nparts] = mat;
  refs->back[s->nparts] = back;
  refs->n = s->nparts + 1;
  mat = back = NULL;
  s->parts[s->nparts++] = part;
  memset(&part, 0, sizeof part);
cleanup:
  rc_free(mat);
  rc_free(back);
  rc_free(sides);
  rc_free(part.name);
  for (size_t i = 0; i < part.nprims; i++) {
    rc_free(part.prims[i].points);
    rc_free(part.prims[i].mesh_file);
  }
  rc_free(part.prims);
  rc_free(part.schedule);
  rc_free(part.terms);
  return status;
}

/* What the schema leaves to the reader (scene.rng: no <interleave>, which
 * libxml2 validates in quadratic time): each of <spacecraft>,
 * <environment>, <mesh-size> and <pointlike> at most once, and at least one
 * <part>. */
static rc_status check_scene_children(reader *r, const rc_xml_node *root) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  static const char *const once[] = {"spacecraft", "environment", "mesh-size", "pointlike"};
  long first[4] = {0, 0, 0, 0};
  size_t nparts = 0;
  for (const rc_xml_node *n = rc_xml_first(root); n; n = rc_xml_next(n)) {
    nparts += rc_xml_is(n, "part");
    for (int k = 0; k < 4; k++) {
      if (!rc_xml_is(n, once[k])) {
        continue;
      }
      if (first[k] > 0) {
        RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(n),
                "a second <%s> (the first is at line %ld): give it once", once[k], first[k]);
      }
      first[k] = rc_xml_line(n);
    }
  }
  if (nparts == 0) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(root), "the scene has no <part>");
  }
cleanup:
  return status;
}

/* Parse `path`, check its names and schema, and require root `root_name`. */
static rc_status read_document(reader *r, const char *path, const char *mem, size_t mem_size,
                               const char *root_name, rc_xml_doc **doc_out) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_xml_doc *doc = NULL;
  *doc_out = NULL;
  RC_TRY(rc_xml_read(&doc, path, mem, mem_size, err));
  RC_TRY(rc_xml_check(r->schema, doc, root_name, path, err));
  *doc_out = doc;
  doc = NULL;
cleanup:
  if (doc) {
    rc_xml_doc_free(doc);
  }
  return status;
}

size_t rc_scene_find_part(const rc_scene *scene, const char *name) {
  for (size_t i = 0; i < scene->nparts; i++) {
    if (strcmp(scene->parts[i].name, name) == 0) {
      return i;
    }
  }
  return (size_t)-1;
}

size_t rc_scene_find_material(const rc_scene *scene, const char *name) {
  for (size_t i = 0; i < scene->nmaterials; i++) {
    if (strcmp(scene->materials[i].name, name) == 0) {
      return i;
    }
  }
  return (size_t)-1;
}

/* Index of the part named by attribute `attr`, or an error naming it. */
static rc_status part_ref(reader *r, const rc_xml_node *node, const char *attr, size_t *out) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  char *name = NULL;
  RC_TRY(rc_xml_attr_copy(node, attr, &name, err));
  RC_CHECK_ALLOC(name, 1); /* required by the schema */
  *out = rc_names_get(&r->part_index, name);
  if (*out == (size_t)-1) {
    RC_FAIL(RC_ERR_INPUT, r->file, rc_xml_line(node), "<%s> %s=\"%s\": no part of that name",
            rc_xml_name(node), attr, name);
  }
cleanup:
  rc_free(name);
  return status;
}

static rc_status read_conductor(reader *r, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_scene *s = r->scene;
  rc_conductor c;
  c.line = rc_xml_line(node);
  RC_TRY(part_ref(r, node, "from", &c.from));
  RC_TRY(part_ref(r, node, "to", &c.to));
  RC_TRY(get_double(r, node, "conductance", &c.conductance, NONNEG, 1));
  if (c.from == c.to) {
    RC_FAIL(RC_ERR_INPUT, r->file, c.line, "<conductor> connects part '%s' to itself",
            s->parts[c.from].name);
  }
  if (!append(&s->conductors, &s->nconductors, &c, sizeof c)) {
    RC_CHECK_ALLOC(NULL, (s->nconductors + 1) * sizeof c);
  }
cleanup:
  return status;
}

static rc_pl_type pl_type(const rc_xml_node *node) {
  /* the tree's own text: nothing to allocate, so absent is never out of memory */
  const char *t = rc_xml_attr_text(node, "type");
  rc_pl_type v = RC_PL_ISOTROPIC;
  if (t && strcmp(t, "lambertian") == 0) {
    v = RC_PL_LAMBERTIAN;
  } else if (t && strcmp(t, "cylindrical") == 0) {
    v = RC_PL_CYLINDRICAL;
  }
  return v;
}

static rc_status read_pl_source(reader *r, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_scene *s = r->scene;
  rc_pl_source src;
  memset(&src, 0, sizeof src);
  src.line = rc_xml_line(node);
  src.part = (size_t)-1;
  src.type = pl_type(node);
  RC_TRY(rc_xml_attr_copy(node, "name", &src.name, err));
  RC_CHECK_ALLOC(src.name, 1); /* required by the schema */
  RC_TRY(get_double(r, node, "power", &src.power, ANY, 1));
  if (!(src.power > 0)) {
    RC_FAIL(RC_ERR_INPUT, r->file, src.line, "source '%s': power must be > 0 W, got %g", src.name,
            src.power);
  }
  int has_pos = 0, has_n = 0, has_from = 0, has_to = 0;
  RC_TRY(get_numbers(r, node, "position", &src.position.x, 3, ANY, 0, &has_pos));
  RC_TRY(get_numbers(r, node, "normal", &src.normal.x, 3, ANY, 0, &has_n));
  RC_TRY(get_numbers(r, node, "from", &src.from.x, 3, ANY, 0, &has_from));
  RC_TRY(get_numbers(r, node, "to", &src.to.x, 3, ANY, 0, &has_to));
  if (src.type != RC_PL_CYLINDRICAL && !has_pos) {
    RC_FAIL(RC_ERR_INPUT, r->file, src.line, "source '%s' needs a position", src.name);
  }
  if (src.type == RC_PL_LAMBERTIAN) {
    if (!has_n || rc_v3_norm(src.normal) == 0) {
      RC_FAIL(RC_ERR_INPUT, r->file, src.line,
              "lambertian source '%s' needs a nonzero normal (got %g %g %g)", src.name,
              src.normal.x, src.normal.y, src.normal.z);
    }
    src.normal = rc_v3_normalize(src.normal);
  }
  if (src.type == RC_PL_CYLINDRICAL) {
    if (!has_from || !has_to) {
      RC_FAIL(RC_ERR_INPUT, r->file, src.line, "cylindrical source '%s' needs from and to",
              src.name);
    }
    if (rc_v3_norm(rc_v3_sub(src.to, src.from)) == 0) {
      RC_FAIL(RC_ERR_INPUT, r->file, src.line,
              "cylindrical source '%s': from = to = (%g %g %g), the line has no length", src.name,
              src.from.x, src.from.y, src.from.z);
    }
  }
  if (rc_xml_has_attr(node, "part")) {
    RC_TRY(part_ref(r, node, "part", &src.part));
  }
  size_t prev = rc_names_get(&r->src_index, src.name);
  if (prev != (size_t)-1) {
    RC_FAIL(RC_ERR_INPUT, r->file, src.line, "duplicate source name '%s' (first at line %ld)",
            src.name, s->pl_sources[prev].line);
  }
  if (!append(&s->pl_sources, &s->npl_sources, &src, sizeof src)) {
    RC_CHECK_ALLOC(NULL, (s->npl_sources + 1) * sizeof src);
  }
  src.name = NULL;
  RC_CHECK_ALLOC(
      rc_names_put(&r->src_index, s->pl_sources[s->npl_sources - 1].name, s->npl_sources - 1)
          ? s
          : NULL,
      64);
cleanup:
  rc_free(src.name);
  return status;
}

static rc_status read_pl_generator(reader *r, const rc_xml_node *node) {
  rc_status status = RC_OK;
  rc_error *err = r->err;
  rc_scene *s = r->scene;
  rc_pl_generator g;
  memset(&g, 0, sizeof g);
  g.line = rc_xml_line(node);
  g.type = pl_type(node);
  RC_TRY(part_ref(r, node, "part", &g.part));
  RC_TRY(rc_xml_attr_copy(node, "name", &g.name, err));
  if (g.name == NULL) {
    g.name = rc_xml_strdup(s->parts[g.part].name);
    RC_CHECK_ALLOC(g.name, strlen(s->parts[g.part].name) + 1);
  }
  RC_TRY(get_double(r, node, "power", &g.power, ANY, 1));
  if (!(g.power > 0)) {
    RC_FAIL(RC_ERR_INPUT, r->file, g.line, "<sources> for part '%s': power must be > 0 W, got %g",
            s->parts[g.part].name, g.power);
  }
  g.at_centroids = rc_xml_attr_text(node, "at") != NULL;
  RC_TRY(get_counts(r, node, "rings", &g.rings, 1, 1, 1));
  RC_TRY(get_counts(r, node, "per-ring", &g.per_ring, 1, 1, 1));
  if (!g.at_centroids && g.rings == 0 && g.type != RC_PL_CYLINDRICAL) {
    RC_FAIL(RC_ERR_INPUT, r->file, g.line,
            "<sources> for part '%s' needs at=\"facet-centroids\" or rings (and per-ring)",
            s->parts[g.part].name);
  }
  if (g.rings > 0 && g.per_ring == 0) {
    g.per_ring = g.type == RC_PL_LAMBERTIAN ? 6 : 1;
  }
  if (!append(&s->pl_generators, &s->npl_generators, &g, sizeof g)) {
    RC_CHECK_ALLOC(NULL, (s->npl_generators + 1) * sizeof g);
  }
  g.name = NULL;
cleanup:
  rc_free(g.name);
  return status;
}

rc_status rc_scene_read(rc_scene **out, const char *path, rc_error *err) {
  return rc_scene_read_memory(out, path, NULL, 0, err);
}

rc_status rc_scene_read_memory(rc_scene **out, const char *path, const char *text, size_t size,
                               rc_error *err) {
  rc_status status = RC_OK;
  rc_scene *s = NULL;
  rc_xml_doc *doc = NULL;
  pending_refs refs = {NULL, NULL, 0};
  reader r;
  memset(&r, 0, sizeof r);
  *out = NULL;
  s = rc_calloc(1, sizeof *s);
  RC_CHECK_ALLOC(s, sizeof *s);
  s->file = rc_xml_strdup(path);
  RC_CHECK_ALLOC(s->file, strlen(path) + 1);
  s->mass = NAN;
  s->sink_temperature = 2.7;
  s->max_edge = RC_SCENE_DEFAULT_MAX_EDGE;
  r.scene = s;
  r.file = s->file;
  r.err = err;
  RC_TRY(rc_xml_schema_shared(&r.schema, rc_scene_schema_rng, "scene", err));
  RC_TRY(read_document(&r, path, text, size, "scene", &doc));
  const rc_xml_node *root = rc_xml_root(doc);
  RC_TRY(check_scene_children(&r, root));

  /* Scene-wide settings first: parts depend on mesh-size. */
  for (const rc_xml_node *n = rc_xml_first(root); n; n = rc_xml_next(n)) {
    if (rc_xml_is(n, "mesh-size")) {
      RC_TRY(get_double(&r, n, "max-edge", &s->max_edge, POSITIVE, 1));
    } else if (rc_xml_is(n, "spacecraft")) {
      double c[3] = {0, 0, 0};
      RC_TRY(get_double(&r, n, "mass", &s->mass, POSITIVE, 0));
      RC_TRY(get_numbers(&r, n, "center-of-mass", c, 3, ANY, 0, NULL));
      RC_TRY(get_double(&r, n, "epoch", &s->epoch, NONNEG, 0));
      s->center_of_mass = rc_v3(c[0], c[1], c[2]);
    } else if (rc_xml_is(n, "environment")) {
      RC_TRY(get_double(&r, n, "sink-temperature", &s->sink_temperature, NONNEG, 0));
      for (const rc_xml_node *c = rc_xml_first(n); c; c = rc_xml_next(c)) {
        if (rc_xml_is(c, "sun")) {
          double d[3];
          RC_TRY(get_numbers(&r, c, "direction", d, 3, ANY, 1, NULL));
          RC_TRY(get_double(&r, c, "flux", &s->sun_flux, NONNEG, 1));
          rc_vec3 v = rc_v3(d[0], d[1], d[2]);
          if (rc_v3_norm(v) == 0) {
            RC_FAIL(RC_ERR_INPUT, s->file, rc_xml_line(c),
                    "<sun> direction (0 0 0) has no direction");
          }
          s->sun_direction = rc_v3_normalize(v);
          s->has_sun = 1;
        }
      }
    }
  }
  for (const rc_xml_node *n = rc_xml_first(root); n; n = rc_xml_next(n)) {
    if (rc_xml_is(n, "materials")) {
      RC_TRY(read_library(&r, n));
    } else if (rc_xml_is(n, "material")) {
      RC_TRY(add_material(&r, n));
    }
  }
  for (const rc_xml_node *n = rc_xml_first(root); n; n = rc_xml_next(n)) {
    if (rc_xml_is(n, "part")) {
      RC_TRY(read_part(&r, n, &refs));
    }
  }
  for (size_t i = 0; i < s->nparts; i++) {
    rc_part *p = &s->parts[i];
    const char *names[2] = {refs.material[i], refs.back[i] ? refs.back[i] : refs.material[i]};
    size_t *slots[2] = {&p->material, &p->back_material};
    for (int k = 0; k < 2; k++) {
      size_t m = rc_names_get(&r.mat_index, names[k]);
      if (m == (size_t)-1) {
        RC_FAIL(RC_ERR_INPUT, s->file, p->line, "part '%s': unknown %s '%s'", p->name,
                k ? "back-material" : "material", names[k]);
      }
      *slots[k] = m;
    }
  }
  for (const rc_xml_node *n = rc_xml_first(root); n; n = rc_xml_next(n)) {
    if (rc_xml_is(n, "conductor")) {
      RC_TRY(read_conductor(&r, n));
    } else if (rc_xml_is(n, "pointlike")) {
      s->has_pointlike = 1;
      for (const rc_xml_node *c = rc_xml_first(n); c; c = rc_xml_next(c)) {
        if (rc_xml_is(c, "source")) {
          RC_TRY(read_pl_source(&r, c));
        } else if (rc_xml_is(c, "sources")) {
          RC_TRY(read_pl_generator(&r, c));
        }
      }
    }
  }
  *out = s;
  s = NULL;
cleanup:
  for (size_t i = 0; i < refs.n; i++) {
    rc_free(refs.material[i]);
    rc_free(refs.back[i]);
  }
  rc_free(refs.material);
  rc_free(refs.back);
  if (doc) {
    rc_xml_doc_free(doc);
  }
  rc_names_free(&r.part_index);
  rc_names_free(&r.mat_index);
  rc_names_free(&r.src_index);
  rc_scene_destroy(&s);
  return status;
}

void rc_scene_destroy(rc_scene **scene) {
  if (scene == NULL || *scene == NULL) {
    return;
  }
  rc_scene *s = *scene;
  for (size_t i = 0; i < s->nmaterials; i++) {
    rc_free(s->materials[i].name);
    rc_free(s->materials[i].file);
  }
  rc_free(s->materials);
  for (size_t i = 0; i < s->nparts; i++) {
    for (size_t k = 0; k < s->parts[i].nprims; k++) {
      rc_free(s->parts[i].prims[k].points);
      rc_free(s->parts[i].prims[k].mesh_file);
    }
    rc_free(s->parts[i].prims);
    rc_free(s->parts[i].name);
    rc_free(s->parts[i].schedule);
    rc_free(s->parts[i].terms);
  }
  rc_free(s->parts);
  rc_free(s->conductors);
  for (size_t i = 0; i < s->npl_sources; i++) {
    rc_free(s->pl_sources[i].name);
  }
  rc_free(s->pl_sources);
  for (size_t i = 0; i < s->npl_generators; i++) {
    rc_free(s->pl_generators[i].name);
  }
  rc_free(s->pl_generators);
  rc_free(s->file);
  rc_free(s);
  *scene = NULL;
}
