/*
 * rc_thermal_state.c -- the state of a thermal model as a file, and the
 * initial state of a transient (rc_thermal.h).  Contract: a state file is a
 * CSV `facet,part,temperature_K` with one line per facet in mesh order
 * (17 significant digits: it reads back bit-identical); loading it, or
 * setting a uniform start, writes every facet of T (nfacet) while the
 * fixed facets keep their part's temperature.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "../core/rc_ksum.h"
#include "rc_thermal_blanket.h"
#include "../core/rc_csv.h"
#include "../core/rc_io.h"
#include "../core/rc_num.h"

rc_status rc_thermal_save_state(const rc_thermal *th, const double *T, const char *path,
                                rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of;
  memset(&of, 0, sizeof of);
  RC_TRY(rc_outfile_open(&of, path, err));
  fprintf(of.fp, "facet,part,temperature_K\n");
  for (size_t f = 0; f < th->nfacet; f++) {
    fprintf(of.fp, "%zu,", f);
    rc_csv_field(of.fp, th->scene->parts[th->mesh->part[f]].name); /* RFC 4180 quoting */
    fprintf(of.fp, ",%.17g\n", T[f]);
  }
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  rc_outfile_abort(&of);
  return status;
}

rc_status rc_thermal_load_state(const rc_thermal *th, double *T, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  char *data = NULL;
  size_t size = 0;
  RC_TRY(rc_read_file(&data, &size, path, err));
  char *s = data, *fld[3];
  long line = 1, next_line = 1;
  int nf = rc_csv_record(&s, fld, 3, &next_line);
  if (nf != 3 || strcmp(fld[0], "facet") != 0 || strcmp(fld[1], "part") != 0 ||
      strcmp(fld[2], "temperature_K") != 0) {
    RC_FAIL(RC_ERR_INPUT, path, 1,
            "not a state file: the first line must be 'facet,part,temperature_K'");
  }
  size_t f = 0;
  while (*s != '\0') {
    line = next_line;
    nf = rc_csv_record(&s, fld, 3, &next_line);
    if (nf == 1 && fld[0][0] == '\0') {
      continue; /* an empty line */
    }
    if (nf < 0) {
      RC_FAIL(RC_ERR_INPUT, path, line,
              "malformed quoted field (RFC 4180: a field in double quotes, \"\" for a quote)");
    }
    if (nf != 3) {
      RC_FAIL(RC_ERR_INPUT, path, line, "expected 'facet,part,temperature_K', got %d fields", nf);
    }
    char *end = NULL;
    errno = 0;
    unsigned long long idx = strtoull(fld[0], &end, 10);
    if (end == fld[0] || *end != '\0' || errno != 0 || idx != f) {
      RC_FAIL(RC_ERR_INPUT, path, line, "facet index '%.40s' where facet %zu was expected", fld[0],
              f);
    }
    if (f >= th->nfacet) {
      RC_FAIL(RC_ERR_INPUT, path, line, "more facets than the scene's %zu", th->nfacet);
    }
    const char *pname = th->scene->parts[th->mesh->part[f]].name;
    if (strcmp(fld[1], pname) != 0) {
      RC_FAIL(RC_ERR_INPUT, path, line, "facet %zu belongs to part '%s', the file says '%.80s'", f,
              pname, fld[1]);
    }
    double v = rc_strtod(fld[2], &end);
    if (end == fld[2] || *end != '\0' || !isfinite(v) || !(v > 0.0) || errno == ERANGE) {
      RC_FAIL(RC_ERR_INPUT, path, line, "temperature '%.40s' of facet %zu is not a number > 0 K",
              fld[2], f);
    }
    T[f] = th->unknown[f] < 0 && th->mesh->area[f] > 0.0 ? th->T[f] : v;
    f++;
  }
  if (f != th->nfacet) {
    RC_FAIL(RC_ERR_INPUT, path, line, "the file has %zu facets, the scene %zu", f, th->nfacet);
  }
cleanup:
  rc_free(data);
  return status;
}

rc_status rc_thermal_initial_state(rc_thermal *th, double t0, double T_uniform,
                                   const char *state_file, double *T, rc_thermal_steady_report *rep,
                                   rc_error *err) {
  rc_status status = RC_OK;
  rc_thermal_set_time(th, t0);
  if (T_uniform > 0.0) {
    for (size_t f = 0; f < th->nfacet; f++) {
      T[f] = th->unknown[f] < 0 && th->mesh->area[f] > 0.0 ? th->T[f] : T_uniform;
    }
  } else if (state_file != NULL) {
    RC_TRY(rc_thermal_load_state(th, T, state_file, err));
  } else {
    rc_thermal_steady_report r;
    RC_TRY(rc_thermal_steady(th, T, 0, rep ? rep : &r, err));
  }
cleanup:
  return status;
}
