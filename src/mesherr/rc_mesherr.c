/*
 * rc_mesherr.c -- Richardson estimate of the discretisation error
 * (rc_mesherr.h; docs/theory.md, section 11, Eqs. R1-R5).
 */
#include "rc_mesherr.h"
#include "../core/rc_alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rc_mesherr_options_default(rc_mesherr_options *opt) {
  opt->levels = 2;
  opt->ratio = 2.0;
}

const char *rc_mesherr_kind_name(rc_mesherr_kind kind) {
  switch (kind) {
  case RC_MESHERR_FORMAL:
    return "formal";
  case RC_MESHERR_OBSERVED:
    return "observed";
  case RC_MESHERR_FALLBACK:
    return "formal-fallback";
  case RC_MESHERR_UNRESOLVED:
    return "unresolved";
  case RC_MESHERR_NONE:
    break;
  }
  return "none";
}

/* sigma of a difference of two levels (independent ray noise); 0 if unknown. */
static double diff_sigma(double s1, double s2) {
  double a = isfinite(s1) ? s1 : 0.0, b = isfinite(s2) ? s2 : 0.0;
  return sqrt(a * a + b * b);
}

/* Observed order (Eq. R3): p with r^p = d32 / d21, if that p lies in
 * [RC_MESHERR_MIN_ORDER, RC_MESHERR_MAX_ORDER]; NAN otherwise. */
static double observed_order(double d21, double d32, double r) {
  double q = d32 / d21;
  if (!(q > 0.0) || !isfinite(q)) {
    return (double)NAN;
  }
  double p = log(q) / log(r);
  return p >= RC_MESHERR_MIN_ORDER && p <= RC_MESHERR_MAX_ORDER ? p : (double)NAN;
}

void rc_mesherr_richardson(const double *f, const double *sigma, int nlevels, double ratio,
                           rc_mesherr_estimate *out) {
  out->error = out->bound = out->extrapolated = out->order = NAN;
  out->kind = RC_MESHERR_NONE;
  for (int k = 0; k < nlevels; k++) {
    if (!isfinite(f[k])) {
      return;
    }
  }
  double p = RC_MESHERR_FORMAL_ORDER;
  double d21 = f[1] - f[0], s21 = diff_sigma(sigma[0], sigma[1]);
  if (fabs(d21) < RC_MESHERR_RESOLVE_SIGMAS * s21) {
    /* (Eq. R4): the difference is ray noise; only a bound */
    out->kind = RC_MESHERR_UNRESOLVED;
    out->order = p;
    out->bound = (fabs(d21) + RC_MESHERR_RESOLVE_SIGMAS * s21) / fabs(pow(ratio, p) - 1.0);
    return;
  }
  out->kind = RC_MESHERR_FORMAL;
  if (nlevels >= 3) {
    double d32 = f[2] - f[1], s32 = diff_sigma(sigma[1], sigma[2]);
    double po = fabs(d32) >= RC_MESHERR_RESOLVE_SIGMAS * s32 ? observed_order(d21, d32, ratio)
                                                             : (double)NAN;
    if (isfinite(po)) {
      p = po;
      out->kind = RC_MESHERR_OBSERVED;
    } else {
      out->kind = RC_MESHERR_FALLBACK;
    }
  }
  out->order = p;
  out->error = d21 / (pow(ratio, p) - 1.0); /* (Eq. R2) */
  out->bound = fabs(out->error);
  out->extrapolated = f[0] - out->error; /* (Eq. R5) */
}

rc_status rc_mesherr_check_scene(const rc_scene *scene, rc_error *err) {
  for (size_t p = 0; p < scene->nparts; p++) {
    const rc_scene_part *pt = &scene->parts[p];
    for (size_t k = 0; k < pt->nprims; k++) {
      if (pt->prims[k].kind == RC_PRIM_MESH) {
        return rc_error_set(err, RC_ERR_INPUT, scene->file, pt->prims[k].line,
                            "--mesh-error: part %s is a mesh file and cannot be coarsened",
                            pt->name);
      }
    }
  }
  return RC_OK;
}

/* An explicit count n (0: not given) at edge-length factor s. */
static int scale_count(int n, double s, int lo) {
  if (n == 0) {
    return 0;
  }
  double v = floor((double)n / s + 0.5);
  if (v > 1e9) {
    v = 1e9; /* the facet limit refuses it later */
  }
  return v < lo ? lo : (int)v;
}

/* A count that could not follow the factor s: n1 at the scene's mesh, n at
 * s; rounding moves a count by less than 1, so more is a lower limit. */
static int held(int n1, int n, double s) {
  return n1 > 0 && (double)n > (double)n1 / s + 1.0;
}

size_t rc_mesherr_scale_scene(rc_scene *scene, double s) {
  size_t nheld = 0;
  for (size_t p = 0; p < scene->nparts; p++) {
    for (size_t k = 0; k < scene->parts[p].nprims; k++) {
      rc_scene_primitive *pr = &scene->parts[p].prims[k];
      if (pr->kind == RC_PRIM_MESH) {
        continue;
      }
      rc_mesh_tess_resolution r0, r1;
      rc_mesh_tess_resolve(&r0, pr);
      pr->max_edge *= s;
      int lo_seg = pr->kind == RC_PRIM_PRISM ? 1 : 3;
      pr->segments = scale_count(pr->segments, s, lo_seg);
      for (int d = 0; d < 3; d++) {
        int lo = pr->kind == RC_PRIM_SPHERE && d == 0 ? 2 : 1;
        pr->divisions[d] = scale_count(pr->divisions[d], s, lo);
      }
      pr->rings = scale_count(pr->rings, s, 1);
      rc_mesh_tess_resolve(&r1, pr);
      int h = held(r0.segments, r1.segments, s) || held(r0.rings, r1.rings, s);
      for (int d = 0; d < 3; d++) {
        h = h || held(r0.divisions[d], r1.divisions[d], s);
      }
      nheld += (size_t)h;
    }
  }
  return nheld;
}

/* The options of a coarse level: no files, nothing per face or per path. */
static void level_options(rc_model_options *mo, const rc_model_options *fine) {
  *mo = *fine;
  mo->load = NULL;
  mo->save = NULL;
  mo->trace.record_paths = 0;
  mo->trace.face_momentum = 0;
}

static void set_acceleration(const rc_scene *scene, double *value, double *sigma) {
  for (int d = 0; d < 3; d++) {
    value[3 + d] = value[d] / scene->mass; /* NAN without a mass */
    sigma[3 + d] = sigma[d] / scene->mass;
  }
}

void rc_mesherr_emission_values(const rc_model_force *f, const rc_scene *scene, int force_only,
                                double *value, double *sigma) {
  for (int d = 0; d < 3; d++) {
    value[d] = f->books.force[d];
    sigma[d] = f->books.force_err[d];
  }
  set_acceleration(scene, value, sigma);
  if (force_only) {
    for (int d = 0; d < 3; d++) {
      value[3 + d] = (double)NAN;
    }
  }
}

rc_status rc_mesherr_solve_emission(const rc_scene *scene, const rc_model_options *fine,
                                    double *value, double *sigma, size_t *nfacet, rc_error *err) {
  rc_status status = RC_OK;
  rc_model *model = NULL;
  rc_model_force f;
  memset(&f, 0, sizeof f);
  rc_model_options mo;
  level_options(&mo, fine);
  RC_TRY(rc_model_create(&model, scene, &mo, err));
  rc_model_force_options fo;
  rc_model_force_options_default(&fo);
  fo.per_watt = 0; /* the scene's powers only */
  RC_TRY(rc_model_force_per_watt(&f, model, &fo, err));
  rc_mesherr_emission_values(&f, scene, 0, value, sigma);
  *nfacet = model->mesh->nfacet;
cleanup:
  rc_model_force_free(&f);
  rc_model_destroy(&model);
  return status;
}

void rc_mesherr_thermal_values(const rc_thermal_books *b, const rc_scene *scene, int force_only,
                               double *value, double *sigma) {
  for (int d = 0; d < 3; d++) {
    value[d] = b->ir.force[d];
    sigma[d] = b->ir.force_err[d];
  }
  set_acceleration(scene, value, sigma);
  if (force_only) {
    for (int d = 0; d < 3; d++) {
      value[3 + d] = (double)NAN;
    }
  }
  for (size_t p = 0; p < scene->nparts; p++) {
    value[6 + p] = b->parts[p].T_mean;
    sigma[6 + p] = NAN; /* the temperatures' ray noise is not known */
  }
}

rc_status rc_mesherr_solve_thermal(const rc_scene *scene, const rc_model_options *fine,
                                   const rc_thermal_options *to, double *value, double *sigma,
                                   size_t *nfacet, rc_error *err) {
  rc_status status = RC_OK;
  rc_model *model = NULL;
  rc_thermal *th = NULL;
  double *T = NULL;
  rc_thermal_books books;
  memset(&books, 0, sizeof books);
  rc_model_options mo;
  level_options(&mo, fine);
  RC_TRY(rc_model_create(&model, scene, &mo, err));
  RC_TRY(rc_thermal_create(&th, model, to, err));
  T = rc_calloc(th->nfacet ? th->nfacet : 1, sizeof *T);
  RC_CHECK_ALLOC(T, (th->nfacet ? th->nfacet : 1) * sizeof *T);
  RC_TRY(rc_thermal_steady(th, T, 0, NULL, err));
  RC_TRY(rc_thermal_books_compute(&books, th, T, 0, 0, err));
  RC_TRY(rc_thermal_books_errors(&books, th, err));
  rc_mesherr_thermal_values(&books, scene, 0, value, sigma);
  *nfacet = th->nfacet;
cleanup:
  rc_thermal_books_free(&books);
  rc_free(T);
  rc_thermal_destroy(&th);
  rc_model_destroy(&model);
  return status;
}

rc_status rc_mesherr_options_check(const rc_mesherr_options *opt, rc_error *err) {
  if (opt->levels < 2 || opt->levels > RC_MESHERR_MAX_LEVELS) {
    return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "--mesh-levels must be 2 or 3, got %d",
                        opt->levels);
  }
  if (!(opt->ratio > 0.0) || opt->ratio == 1.0 || !isfinite(opt->ratio)) {
    return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "--mesh-ratio must be > 0 and not 1, got %g",
                        opt->ratio);
  }
  return RC_OK;
}

void rc_mesherr_result_free(rc_mesherr_result *res) {
  for (int k = 0; k < RC_MESHERR_MAX_LEVELS; k++) {
    rc_free(res->value[k]);
    rc_free(res->sigma[k]);
  }
  rc_free(res->est);
  memset(res, 0, sizeof *res);
}

rc_status rc_mesherr_run(rc_mesherr_result *out, const rc_mesherr_options *opt, size_t nq,
                         const double *value1, const double *sigma1, size_t nfacet1,
                         rc_mesherr_level_fn solve, void *ctx, rc_error *err) {
  rc_status status = RC_OK;
  memset(out, 0, sizeof *out);
  RC_TRY(rc_mesherr_options_check(opt, err));
  out->levels = opt->levels;
  out->ratio = opt->ratio;
  out->nq = nq;
  for (int k = 0; k < opt->levels; k++) {
    out->value[k] = rc_calloc(nq ? nq : 1, sizeof(double));
    out->sigma[k] = rc_calloc(nq ? nq : 1, sizeof(double));
    RC_CHECK_ALLOC(out->value[k] && out->sigma[k] ? out->value[k] : NULL,
                   2 * (nq ? nq : 1) * sizeof(double));
    out->scale[k] = pow(opt->ratio, k);
  }
  out->est = rc_calloc(nq ? nq : 1, sizeof *out->est);
  RC_CHECK_ALLOC(out->est, (nq ? nq : 1) * sizeof *out->est);
  memcpy(out->value[0], value1, nq * sizeof *value1);
  memcpy(out->sigma[0], sigma1, nq * sizeof *sigma1);
  out->nfacet[0] = nfacet1;
  for (int k = 1; k < opt->levels; k++) {
    status = solve(ctx, out->scale[k], out->value[k], out->sigma[k], &out->nfacet[k], &out->held[k],
                   err);
    if (status != RC_OK) {
      /* say which mesh failed (e.g. a steady state that does not converge there) */
      char msg[RC_ERROR_MSG_MAX];
      snprintf(msg, sizeof msg, "--mesh-error, edge length x %g: %.900s", out->scale[k],
               err->message);
      memcpy(err->message, msg, sizeof msg);
      goto cleanup;
    }
  }
  for (size_t q = 0; q < nq; q++) {
    double f[RC_MESHERR_MAX_LEVELS], s[RC_MESHERR_MAX_LEVELS];
    for (int k = 0; k < opt->levels; k++) {
      f[k] = out->value[k][q];
      s[k] = out->sigma[k][q];
    }
    rc_mesherr_richardson(f, s, opt->levels, opt->ratio, &out->est[q]);
  }
cleanup:
  if (status != RC_OK) {
    rc_mesherr_result_free(out);
  }
  return status;
}
