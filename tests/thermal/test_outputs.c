/*
 * test_outputs.c -- what `recoil transient` used to compute itself, now in
 * the library (issue 13), against values computed here:
 *  - rc_thermal_output_times: the grid t0 + i dt with the end always last,
 *    for intervals that divide the duration (in floating point or not) and
 *    one that does not; the refusal beyond RC_THERMAL_MAX_OUTPUTS;
 *  - rc_thermal_check_capacity: rho c t of every free part (thickness from
 *    the part or its material), fixed parts exempt, the message at the
 *    part's line naming what is not given;
 *  - rc_mesh_vtu_write_pvd: the ParaView collection parsed back (times to the
 *    bit, the frames' base names, XML escaping);
 *  - rc_thermal_initial_state: a uniform start keeps the fixed facets, a
 *    state file reads back bit-identical;
 *  - the series of a short transient (rc_thermal_series_*): one CSV row and
 *    one frame per output time at those times, internal_W = the scene's
 *    power, the collection listing exactly the frames; the accelerations
 *    F / m (rc_thermal_acceleration).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_test.h"
#include "model_fixture.h"
#include "mesh/rc_vtu.h"
#include "thermal/rc_thermal.h"
#include "thermal/rc_thermal_output.h"

/* The grid as the user guide states it: t0 + i dt while i dt <= duration (within a relative
 * 1e-12), then the end t0 + duration: replacing the last time when i dt reached it, else
 * added. */
static size_t reference_times(double t0, double duration, double dt, double *out, size_t cap) {
  size_t n = 0;
  for (size_t i = 0; n < cap; i++) {
    double s = (double)i * dt;
    if (s > duration * (1.0 + 1e-12)) {
      break;
    }
    out[n++] = t0 + s;
  }
  if (fabs(out[n - 1] - (t0 + duration)) <= 1e-12 * duration) {
    out[n - 1] = t0 + duration;
  } else {
    out[n++] = t0 + duration;
  }
  return n;
}

static void test_output_times(void) {
  const struct {
    double t0, duration, dt;
    size_t n;
  } cases[] = {
      {0.0, 1000.0, 250.0, 5},   /* divides: 0 250 500 750 1000 */
      {100.0, 1000.0, 300.0, 5}, /* does not: 100 400 700 1000, then 1100 */
      {0.0, 1.0, 0.1, 11},       /* 0.1 is inexact in binary */
      {5.0, 0.3, 0.1, 4},        /* 3 x 0.1 > 0.3 by one ulp: the end replaces it */
      {0.0, 7.0, 10.0, 2},       /* the interval is longer than the run */
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    rc_error err;
    rc_error_clear(&err);
    double *t = NULL, want[64];
    size_t n = 0;
    rc_status st =
        rc_thermal_output_times(cases[c].t0, cases[c].duration, cases[c].dt, &t, &n, &err);
    size_t nw = reference_times(cases[c].t0, cases[c].duration, cases[c].dt, want, 64);
    RC_CHECK(st == RC_OK && n == nw && n == cases[c].n, "grid %zu: %zu times, want %zu (%s)", c, n,
             cases[c].n, err.message);
    for (size_t i = 0; st == RC_OK && i < n && i < nw; i++) {
      RC_CHECK(t[i] == want[i], "grid %zu time %zu: %.17g, want %.17g", c, i, t[i], want[i]);
    }
    RC_CHECK(st == RC_OK && n > 0 && t[n - 1] == cases[c].t0 + cases[c].duration,
             "grid %zu ends at t0 + duration exactly", c);
    free(t);
  }
  rc_error err;
  rc_error_clear(&err);
  double *t = NULL;
  size_t n = 7;
  rc_status st = rc_thermal_output_times(0.0, 1e9, 1e-3, &t, &n, &err);
  RC_CHECK(st == RC_ERR_USAGE && t == NULL && n == 0 && strstr(err.message, "more than 10000000"),
           "too many outputs refused: %d %s", (int)st, err.message);
  printf("output times: 5 grids as stated; 1e12 outputs refused: %s\n", err.message);
}

/* rc_thermal_check_capacity on a scene text; returns the status, the message in err. */
static rc_status capacity_of(const char *xml, rc_error *err) {
  rc_scene *sc = NULL;
  rc_error_clear(err);
  rc_status st = rc_scene_read(&sc, write_scene("capacity.xml", xml), err);
  if (st == RC_OK) {
    st = rc_thermal_check_capacity(sc, err);
  } else {
    fprintf(stderr, "scene: %s\n", err->message);
    st = RC_ERR_INTERNAL;
  }
  rc_scene_destroy(&sc);
  return st;
}

static void test_capacity(void) {
  rc_error err;
  const char *ok = "<scene><material name='al' emissivity='0.8' density='2700' "
                   "specific-heat='900' thickness='0.002'/>\n"
                   " <part name='a' material='al' power='1'><rectangle size='1 1'/></part>\n"
                   "</scene>\n";
  RC_CHECK(capacity_of(ok, &err) == RC_OK, "rho c t given: %s", err.message);
  /* the part's thickness stands in for the material's */
  const char *part_t = "<scene><material name='al' emissivity='0.8' density='2700' "
                       "specific-heat='900'/>\n"
                       " <part name='a' material='al' thickness='0.001' power='1'>"
                       "<rectangle size='1 1'/></part>\n"
                       "</scene>\n";
  RC_CHECK(capacity_of(part_t, &err) == RC_OK, "thickness from the part: %s", err.message);
  /* a fixed part needs none; the free one on line 3 has no specific heat */
  const char *nospec = "<scene><material name='al' emissivity='0.8' density='2700' "
                       "thickness='0.002'/>\n"
                       " <part name='hot' material='al' temperature='300'><rectangle size='1 1'/>"
                       "</part>\n"
                       " <part name='cold' material='al' translate='0 0 1'><rectangle size='1 1'/>"
                       "</part>\n"
                       "</scene>\n";
  rc_status st = capacity_of(nospec, &err);
  RC_CHECK(st == RC_ERR_INPUT && err.line == 3 && strstr(err.message, "part 'cold'") &&
               strstr(err.message, "specific-heat not given") &&
               strstr(err.message, "density 2700 kg/m^3") &&
               strstr(err.message, "thickness 0.002 m"),
           "no specific heat: %d line %ld %s", (int)st, err.line, err.message);
  printf("capacity: %s\n", err.message);
  const char *fixed = "<scene><material name='al' emissivity='0.8'/>\n"
                      " <part name='hot' material='al' temperature='300'><rectangle size='1 1'/>"
                      "</part>\n"
                      "</scene>\n";
  RC_CHECK(capacity_of(fixed, &err) == RC_OK, "fixed parts are exempt: %s", err.message);
  const char *nothick = "<scene><material name='al' emissivity='0.8' density='2700' "
                        "specific-heat='900'/>\n"
                        " <part name='a' material='al' power='1'><rectangle size='1 1'/></part>\n"
                        "</scene>\n";
  st = capacity_of(nothick, &err);
  RC_CHECK(st == RC_ERR_INPUT && err.line == 2 && strstr(err.message, "thickness not given"),
           "no thickness: %d line %ld %s", (int)st, err.line, err.message);
}

/* The DataSet entries of a .pvd: timestep and file of each, in order (a small parser of
 * its own: attributes in any order, the file unescaped). */
static size_t parse_pvd(const char *path, double *times, char (*files)[256], size_t cap,
                        int *valid) {
  FILE *fp = fopen(path, "r");
  *valid = 0;
  if (fp == NULL) {
    return 0;
  }
  char buf[65536];
  size_t len = fread(buf, 1, sizeof buf - 1, fp);
  fclose(fp);
  buf[len] = '\0';
  *valid = strncmp(buf, "<?xml", 5) == 0 && strstr(buf, "<VTKFile type=\"Collection\"") &&
           strstr(buf, "</Collection>\n</VTKFile>\n");
  size_t n = 0;
  for (char *p = strstr(buf, "<DataSet "); p && n < cap; p = strstr(p + 1, "<DataSet ")) {
    char *ts = strstr(p, "timestep=\""), *fl = strstr(p, "file=\""), *end = strstr(p, "/>");
    if (!ts || !fl || !end || ts > end || fl > end) {
      *valid = 0;
      break;
    }
    times[n] = strtod(ts + 10, NULL);
    size_t k = 0;
    for (char *q = fl + 6; *q != '"' && k + 1 < sizeof files[n]; q++) {
      if (strncmp(q, "&amp;", 5) == 0) {
        files[n][k++] = '&';
        q += 4;
      } else {
        files[n][k++] = *q;
      }
    }
    files[n][k] = '\0';
    n++;
  }
  return n;
}

static void test_pvd(void) {
  rc_error err;
  rc_error_clear(&err);
  char prefix[600], path[700], back[700];
  snprintf(prefix, sizeof prefix, "%s/a&b", tmpdir);
  const double times[] = {0.0, 0.1, 1e9 / 3.0, 86400.0};
  rc_status st = rc_mesh_vtu_write_pvd(prefix, times, 4, back, sizeof back, &err);
  snprintf(path, sizeof path, "%s.pvd", prefix);
  RC_CHECK(st == RC_OK && strcmp(back, path) == 0, "pvd written at %s: %s", back, err.message);
  double t[8];
  char files[8][256];
  int valid = 0;
  size_t n = parse_pvd(path, t, files, 8, &valid);
  RC_CHECK(valid && n == 4, "pvd: %zu data sets, valid %d", n, valid);
  for (size_t i = 0; i < n && i < 4; i++) {
    char want[64];
    snprintf(want, sizeof want, "a&b_%06zu.vtu", i);
    RC_CHECK(t[i] == times[i], "pvd time %zu: %.17g, want %.17g", i, t[i], times[i]);
    RC_CHECK(strcmp(files[i], want) == 0, "pvd file %zu: '%s', want '%s'", i, files[i], want);
  }
  char name[64];
  rc_mesh_vtu_frame_name(name, sizeof name, "x/run", 1234567);
  RC_CHECK(strcmp(name, "x/run_1234567.vtu") == 0, "frame name past 6 digits: %s", name);
  unlink(path);
  /* a folder that does not exist: RC_ERR_IO, nothing written */
  snprintf(prefix, sizeof prefix, "%s/missing/run", tmpdir);
  rc_error_clear(&err);
  st = rc_mesh_vtu_write_pvd(prefix, times, 4, NULL, 0, &err);
  RC_CHECK(st == RC_ERR_IO, "pvd in a missing folder: %d %s", (int)st, err.message);
  printf("pvd: 4 data sets read back (times to the bit, names escaped)\n");
}

/* A free plate (10 W, rho c t = 2700 x 900 x 0.002) facing a fixed one at 300 K. */
static const char *PLATES =
    "<scene><material name='al' emissivity='0.8' density='2700' specific-heat='900' "
    "thickness='0.002'/>\n"
    " <spacecraft mass='10'/>\n"
    " <part name='hot' material='al' temperature='300'><rectangle size='1 1' divisions='2 2'/>"
    "</part>\n"
    " <part name='plate' material='al' power='10' translate='0 0 0.5'>"
    "<rectangle size='1 1' divisions='2 2'/></part>\n"
    "</scene>\n";

static void test_initial_and_series(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  rc_status st = fixture_open(&fx, "plates.xml", PLATES, 16, NULL, &err);
  RC_CHECK(st == RC_OK, "plates: %s", err.message);
  if (st != RC_OK) {
    fixture_close(&fx);
    return;
  }
  rc_thermal *th = fx.th;
  size_t nf = th->nfacet;
  double *T = calloc(nf, sizeof *T), *T2 = calloc(nf, sizeof *T2), *times = NULL;
  st = rc_thermal_initial_state(th, 0.0, 250.0, NULL, T, NULL, &err);
  size_t nfixed = 0;
  for (size_t f = 0; st == RC_OK && f < nf; f++) {
    int fixed = fx.scene->parts[fx.model->mesh->part[f]].temperature == 300.0;
    nfixed += (size_t)fixed;
    RC_CHECK(T[f] == (fixed ? 300.0 : 250.0), "uniform start, facet %zu: %g K", f, T[f]);
  }
  RC_CHECK(st == RC_OK && nfixed > 0 && nfixed < nf, "uniform start: %s (%zu fixed)", err.message,
           nfixed);
  /* the series of 100 s every 40 s */
  size_t ntimes = 0;
  st = rc_thermal_output_times(0.0, 100.0, 40.0, &times, &ntimes, &err);
  char prefix[600], csv[700], state[700], pvd[700];
  snprintf(prefix, sizeof prefix, "%s/run", tmpdir);
  snprintf(csv, sizeof csv, "%s/run.csv", tmpdir);
  snprintf(state, sizeof state, "%s/run.state", tmpdir);
  snprintf(pvd, sizeof pvd, "%s/run.pvd", tmpdir);
  rc_thermal_series s;
  memset(&s, 0, sizeof s);
  if (st == RC_OK) {
    st = rc_thermal_series_init(&s, th, fx.scene, 0, ntimes, prefix, &err);
  }
  if (st == RC_OK) {
    st = rc_thermal_transient(th, T, 0.0, times, ntimes, rc_thermal_series_output, &s, NULL, &err);
  }
  if (st == RC_OK) {
    st = rc_thermal_series_write(&s, csv, state, &err);
  }
  RC_CHECK(st == RC_OK && ntimes == 4 && s.nrow == 4 && s.nvtu == 4, "series: %zu rows, %s", s.nrow,
           err.message);
  /* the CSV: a header and one row per output time, at those times, internal_W = 10 W */
  FILE *fp = fopen(csv, "r");
  char line[4096];
  size_t rows = 0;
  int ok_csv = fp && fgets(line, sizeof line, fp) && strncmp(line, "time_s,force_x_N", 16) == 0;
  size_t col_internal = 1 + 6 + 3;
  while (fp && fgets(line, sizeof line, fp)) {
    double v[32];
    size_t k = 0;
    for (char *p = line; k < 32;) {
      char *end;
      v[k++] = strtod(p, &end);
      if (*end != ',') {
        break;
      }
      p = end + 1;
    }
    ok_csv &= rows < ntimes && v[0] == times[rows] && k == s.ncol;
    RC_CHECK_CLOSE(v[col_internal], 10.0, 1e-12, 0.0, "internal_W of a row");
    rows++;
  }
  if (fp) {
    fclose(fp);
  }
  RC_CHECK(ok_csv && rows == ntimes, "CSV: %zu rows at the output times", rows);
  /* the collection lists exactly the frames, which exist */
  double pt[8];
  char files[8][256];
  int valid = 0;
  size_t n = parse_pvd(pvd, pt, files, 8, &valid);
  RC_CHECK(valid && n == ntimes, "series pvd: %zu data sets", n);
  for (size_t i = 0; i < n && i < ntimes; i++) {
    char fr[900];
    snprintf(fr, sizeof fr, "%s/%s", tmpdir, files[i]);
    RC_CHECK(pt[i] == times[i] && access(fr, R_OK) == 0, "frame %zu at %.17g: %s", i, pt[i], fr);
  }
  /* the state at the last time reads back bit-identical as an initial state */
  st = rc_thermal_initial_state(th, 100.0, 0.0, state, T2, NULL, &err);
  int same = st == RC_OK;
  for (size_t f = 0; same && f < nf; f++) {
    same = T2[f] == s.state[f];
  }
  RC_CHECK(same, "state file read back bit-identical: %s", err.message);
  /* the accelerations of the last books: F / 10 kg (the scene's mass), NAN with force_only */
  double acc[3], aerr[3], sacc[3];
  rc_thermal_acceleration(th, &s.last, 0, acc, aerr, sacc);
  for (int d = 0; d < 3; d++) {
    RC_CHECK(acc[d] == s.last.ir.force[d] / 10.0 && aerr[d] == s.last.ir.force_err[d] / 10.0 &&
                 sacc[d] == th->solar.force[d] / 10.0,
             "acceleration %d: %g m/s^2", d, acc[d]);
  }
  rc_thermal_acceleration(th, &s.last, 1, acc, NULL, sacc);
  RC_CHECK(isnan(acc[0]) && isnan(acc[2]) && isnan(sacc[1]), "force_only: no acceleration");
  printf("series: %zu rows, %zu frames, the collection and the state read back\n", rows, n);
  rc_thermal_series_remove(&s);
  RC_CHECK(access(pvd, F_OK) != 0 && access(csv, F_OK) != 0 && access(state, F_OK) != 0,
           "rc_thermal_series_remove deletes what the series wrote");
  rc_thermal_series_free(&s);
  free(T);
  free(T2);
  free(times);
  fixture_close(&fx);
}

int main(int argc, char **argv) {
  (void)argc;
  (void)argv;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/rc_thermal_outputs_XXXXXX");
  if (mkdtemp(tmpdir) == NULL) {
    fprintf(stderr, "cannot create a temporary folder\n");
    return 1;
  }
  test_output_times();
  test_capacity();
  test_pvd();
  test_initial_and_series();
  const char *names[] = {"capacity.xml", "plates.xml"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    char p[600];
    snprintf(p, sizeof p, "%s/%s", tmpdir, names[i]);
    unlink(p);
  }
  rmdir(tmpdir);
  return rc_test_summary("thermal_outputs");
}
