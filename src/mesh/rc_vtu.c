/*
 * rc_vtu.c -- VTK XML UnstructuredGrid writer (see rc_vtu.h).
 *
 * Layout of the file (VTK XML format, version 0.1, ASCII data):
 *   Points     Float64 x 3      the mesh's nvert vertices
 *   Cells      connectivity Int64 (3 per facet, m->tri), offsets Int64
 *              (3, 6, ..., 3 nfacet), types UInt8 (5 = VTK_TRIANGLE)
 *   CellData   part_id Int32, area Float64, normal Float64 x 3,
 *              active_sides Int32 (RC_SIDE_*), front_material Int32,
 *              back_material Int32, then each extra field as Float64 with
 *              its ncomp components, in the order given.
 * Real numbers are printed with %.17g (they read back bit-identical), one
 * tuple per line.  Everything is validated before the output is opened;
 * the output goes to a temporary file renamed into place by rc_outfile, so a
 * failure never leaves a half-written .vtu.
 */
#include "rc_vtu.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../core/rc_io.h"

/* VTK cell type of a linear triangle. */
#define VTU_TRIANGLE 5

/* Names of the built-in cell-data arrays (extra fields may not reuse them). */
static const char *const builtin_names[] = {"part_id",      "area",           "normal",
                                            "active_sides", "front_material", "back_material"};

/* Write s with the XML attribute metacharacters escaped. */
static void put_xml_attr(FILE *fp, const char *s) {
  for (; *s; s++) {
    switch (*s) {
    case '&':
      fputs("&amp;", fp);
      break;
    case '<':
      fputs("&lt;", fp);
      break;
    case '>':
      fputs("&gt;", fp);
      break;
    case '"':
      fputs("&quot;", fp);
      break;
    default:
      fputc(*s, fp);
    }
  }
}

static void begin_array(FILE *fp, const char *type, const char *name, int ncomp) {
  fprintf(fp, "        <DataArray type=\"%s\"", type);
  if (name) {
    fputs(" Name=\"", fp);
    put_xml_attr(fp, name);
    fputs("\"", fp);
  }
  if (ncomp > 1) {
    fprintf(fp, " NumberOfComponents=\"%d\"", ncomp);
  }
  fputs(" format=\"ascii\">\n", fp);
}

static void end_array(FILE *fp) {
  fputs("        </DataArray>\n", fp);
}

/* Doubles as tuples of ncomp, one tuple per line. */
static void put_reals(FILE *fp, const double *v, size_t ntuple, int ncomp) {
  for (size_t i = 0; i < ntuple; i++) {
    fputs("         ", fp);
    for (int c = 0; c < ncomp; c++) {
      fprintf(fp, " %.17g", v[(size_t)ncomp * i + (size_t)c]);
    }
    fputc('\n', fp);
  }
}

static void put_ints_u32(FILE *fp, const uint32_t *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
    fprintf(fp, "%s%lu%s", i % 16 == 0 ? "          " : " ", (unsigned long)v[i],
            i % 16 == 15 || i + 1 == n ? "\n" : "");
  }
}

/* Return 1 if all n values are finite, else 0 and the first bad index. */
static int all_finite(const double *v, size_t n, size_t *bad) {
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(v[i])) {
      *bad = i;
      return 0;
    }
  }
  return 1;
}

static int fits_int32(const uint32_t *v, size_t n, size_t *bad) {
  for (size_t i = 0; i < n; i++) {
    if (v[i] > (uint32_t)INT32_MAX) {
      *bad = i;
      return 0;
    }
  }
  return 1;
}

/* Everything that would make the file wrong or unreadable by VTK: fields
 * that are malformed, reuse a name, or hold non-finite values (VTK's ASCII
 * parser cannot read nan/inf), and attributes beyond Int32. */
static rc_status validate(const rc_mesh *m, const char *path, const rc_mesh_vtu_field *fields,
                          size_t nfields, rc_error *err) {
  rc_status status = RC_OK;
  size_t bad = 0;
  if (!all_finite(m->vert, 3 * m->nvert, &bad)) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "vertex %zu has a non-finite coordinate (%g)", bad / 3,
            m->vert[bad]);
  }
  if (!all_finite(m->area, m->nfacet, &bad) || !all_finite(m->normal, 3 * m->nfacet, &bad)) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "facet %zu has a non-finite area or normal", bad);
  }
  if (!fits_int32(m->part, m->nfacet, &bad) || !fits_int32(m->mat_front, m->nfacet, &bad) ||
      !fits_int32(m->mat_back, m->nfacet, &bad)) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "facet %zu has a part or material index beyond Int32", bad);
  }
  for (size_t i = 0; i < nfields; i++) {
    const rc_mesh_vtu_field *fl = &fields[i];
    if (fl->name == NULL || fl->name[0] == '\0') {
      RC_FAIL(RC_ERR_INPUT, path, 0, "extra field %zu has no name", i);
    }
    if (fl->ncomp != 1 && fl->ncomp != 3) {
      RC_FAIL(RC_ERR_INPUT, path, 0, "field '%s' has %d components (need 1 or 3)", fl->name,
              fl->ncomp);
    }
    if (fl->data == NULL && m->nfacet > 0) {
      RC_FAIL(RC_ERR_INPUT, path, 0, "field '%s' has no data", fl->name);
    }
    for (size_t b = 0; b < sizeof builtin_names / sizeof builtin_names[0]; b++) {
      if (strcmp(fl->name, builtin_names[b]) == 0) {
        RC_FAIL(RC_ERR_INPUT, path, 0, "field '%s' has the name of a built-in cell array",
                fl->name);
      }
    }
    for (size_t j = 0; j < i; j++) {
      if (fields[j].name && strcmp(fl->name, fields[j].name) == 0) {
        RC_FAIL(RC_ERR_INPUT, path, 0, "two extra fields are named '%s'", fl->name);
      }
    }
    if (m->nfacet > 0 && !all_finite(fl->data, (size_t)fl->ncomp * m->nfacet, &bad)) {
      RC_FAIL(RC_ERR_INPUT, path, 0, "field '%s' is not finite at facet %zu (%g)", fl->name,
              bad / (size_t)fl->ncomp, fl->data[bad]);
    }
  }
cleanup:
  return status;
}

/*
 * Write m and the extra fields to path as described at the top of this file.
 * Failure: RC_ERR_INPUT (invalid field, non-finite value; nothing written),
 * RC_ERR_IO (cannot create or complete the file; an existing file at path
 * is left as it was), RC_ERR_NOMEM.
 */
rc_status rc_mesh_vtu_write(const rc_mesh *m, const char *path, const rc_mesh_vtu_field *fields,
                            size_t nfields, rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of = {NULL, NULL, NULL};
  RC_TRY(validate(m, path, fields, nfields, err));
  RC_TRY(rc_outfile_open(&of, path, err));
  FILE *fp = of.fp;
  size_t nf = m->nfacet;
  fputs("<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <UnstructuredGrid>\n",
        fp);
  fprintf(fp, "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", m->nvert, nf);

  fputs("      <Points>\n", fp);
  begin_array(fp, "Float64", NULL, 3);
  put_reals(fp, m->vert, m->nvert, 3);
  end_array(fp);
  fputs("      </Points>\n", fp);

  fputs("      <Cells>\n", fp);
  begin_array(fp, "Int64", "connectivity", 1);
  for (size_t f = 0; f < nf; f++) {
    fprintf(fp, "          %lu %lu %lu\n", (unsigned long)m->tri[3 * f],
            (unsigned long)m->tri[3 * f + 1], (unsigned long)m->tri[3 * f + 2]);
  }
  end_array(fp);
  begin_array(fp, "Int64", "offsets", 1);
  for (size_t f = 0; f < nf; f++) {
    fprintf(fp, "%s%zu%s", f % 16 == 0 ? "          " : " ", 3 * (f + 1),
            f % 16 == 15 || f + 1 == nf ? "\n" : "");
  }
  end_array(fp);
  begin_array(fp, "UInt8", "types", 1);
  for (size_t f = 0; f < nf; f++) {
    fprintf(fp, "%s%d%s", f % 16 == 0 ? "          " : " ", VTU_TRIANGLE,
            f % 16 == 15 || f + 1 == nf ? "\n" : "");
  }
  end_array(fp);
  fputs("      </Cells>\n", fp);

  fputs("      <CellData>\n", fp);
  begin_array(fp, "Int32", "part_id", 1);
  put_ints_u32(fp, m->part, nf);
  end_array(fp);
  begin_array(fp, "Float64", "area", 1);
  put_reals(fp, m->area, nf, 1);
  end_array(fp);
  begin_array(fp, "Float64", "normal", 3);
  put_reals(fp, m->normal, nf, 3);
  end_array(fp);
  begin_array(fp, "Int32", "active_sides", 1);
  for (size_t f = 0; f < nf; f++) {
    fprintf(fp, "%s%d%s", f % 16 == 0 ? "          " : " ", (int)m->sides[f],
            f % 16 == 15 || f + 1 == nf ? "\n" : "");
  }
  end_array(fp);
  begin_array(fp, "Int32", "front_material", 1);
  put_ints_u32(fp, m->mat_front, nf);
  end_array(fp);
  begin_array(fp, "Int32", "back_material", 1);
  put_ints_u32(fp, m->mat_back, nf);
  end_array(fp);
  for (size_t i = 0; i < nfields; i++) {
    begin_array(fp, "Float64", fields[i].name, fields[i].ncomp);
    put_reals(fp, fields[i].data, nf, fields[i].ncomp);
    end_array(fp);
  }
  fputs("      </CellData>\n"
        "    </Piece>\n"
        "  </UnstructuredGrid>\n"
        "</VTKFile>\n",
        fp);
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  rc_outfile_abort(&of);
  return status;
}

void rc_mesh_vtu_frame_name(char *buf, size_t n, const char *prefix, size_t i) {
  snprintf(buf, n, "%s_%06zu.vtu", prefix, i);
}

rc_status rc_mesh_vtu_write_pvd(const char *prefix, const double *times, size_t nframe,
                                char *pvd_path, size_t n, rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of = {NULL, NULL, NULL};
  char path[4096];
  snprintf(path, sizeof path, "%s.pvd", prefix);
  if (pvd_path != NULL) {
    snprintf(pvd_path, n, "%s", path);
  }
  RC_TRY(rc_outfile_open(&of, path, err));
  fprintf(of.fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                 "byte_order=\"LittleEndian\">\n  <Collection>\n");
  for (size_t i = 0; i < nframe; i++) {
    char name[4096];
    rc_mesh_vtu_frame_name(name, sizeof name, prefix, i);
    const char *base = strrchr(name, '/');
    fprintf(of.fp, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"", times[i]);
    put_xml_attr(of.fp, base ? base + 1 : name);
    fprintf(of.fp, "\"/>\n");
  }
  fprintf(of.fp, "  </Collection>\n</VTKFile>\n");
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  rc_outfile_abort(&of);
  return status;
}
