/*
 * rc_model.c -- building a solvable model from a scene (rc_model.h).
 */
#include "rc_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void rc_model_options_default(rc_model_options *opt) {
  memset(opt, 0, sizeof *opt);
  rc_tess_options_default(&opt->tess);
  rc_trace_options_default(&opt->trace);
  rc_spd_options_default(&opt->spd);
  opt->symmetrize = 1;
}

rc_status rc_model_create(rc_model **out, const rc_scene *scene, const rc_model_options *opt,
                          rc_error *err) {
  rc_status status = RC_OK;
  rc_model *md = NULL;
  *out = NULL;
  md = calloc(1, sizeof *md);
  RC_CHECK_ALLOC(md, sizeof *md);
  md->scene = scene;
  if (opt) {
    md->opt = *opt;
    if (md->opt.no_specular) {
      md->opt.trace.specular = 0;
    }
  } else {
    rc_model_options_default(&md->opt);
  }
  RC_TRY(rc_tess_scene(&md->mesh, scene, &md->opt.tess, err));
  size_t nactive = 0;
  for (size_t f = 0; f < md->mesh->nfacet; f++) {
    nactive += md->mesh->area[f] > 0 && md->mesh->sides[f] != 0;
  }
  if (nactive == 0) {
    RC_FAIL(RC_ERR_INPUT, scene->file, scene->nparts ? scene->parts[0].line : 0,
            "no face of the scene radiates (every facet is degenerate or has no active side)");
  }
  md->nmat = scene->nmaterials;
  md->diffuse = malloc(md->nmat * sizeof(double));
  md->specular = malloc(md->nmat * sizeof(double));
  md->phong = malloc(md->nmat * sizeof(double));
  RC_CHECK_ALLOC(md->diffuse && md->specular && md->phong ? md : NULL, 24 * md->nmat);
  for (size_t k = 0; k < md->nmat; k++) {
    md->diffuse[k] = scene->materials[k].diffuse;
    md->specular[k] = scene->materials[k].specular;
    md->phong[k] = scene->materials[k].phong;
  }
  if (md->opt.load) {
    uint64_t h = rc_trace_hash(md->mesh, md->specular, md->phong, md->nmat, &md->opt.trace);
    RC_TRY(rc_trace_load(&md->trace, md->opt.load, h, err));
  } else {
    RC_TRY(rc_trace_compute(&md->trace, md->mesh, md->specular, md->phong, md->nmat, &md->opt.trace,
                            err));
    if (md->opt.save) {
      RC_TRY(rc_trace_save(md->trace, md->opt.save, err));
    }
  }
  if (md->opt.symmetrize) {
    for (size_t c = 0; c < md->trace->nchannel; c++) {
      RC_TRY(rc_trace_symmetrize(md->trace, md->mesh, md->specular, md->nmat, (int)c, &md->sym[c],
                                 err));
    }
  }
  RC_TRY(rc_face_optics_create(&md->optics, md->mesh, md->diffuse, md->specular, md->nmat, err));
  *out = md;
  md = NULL;
cleanup:
  rc_model_destroy(&md);
  return status;
}

rc_status rc_model_radiosity(rc_model *md, int which, rc_error *err) {
  int c = which == RC_TRACE_SPECULAR && md->trace->nchannel > 1 ? 1 : 0;
  if (md->rad[c]) {
    return RC_OK;
  }
  return rc_radiosity_create(&md->rad[c], md->mesh, md->trace, c, &md->optics, &md->opt.spd, err);
}

void rc_model_part_area(const rc_model *md, double *area) {
  size_t npart = md->scene->nparts;
  memset(area, 0, npart * sizeof *area);
  for (size_t i = 0; i < md->trace->nface; i++) {
    if (md->trace->active[i]) {
      area[md->mesh->part[i / 2]] += md->mesh->area[i / 2];
    }
  }
}

rc_status rc_model_emission(const rc_model *md, const double *power, double *E, rc_error *err) {
  rc_status status = RC_OK;
  size_t npart = md->scene->nparts;
  double *area = malloc((npart ? npart : 1) * sizeof *area);
  RC_CHECK_ALLOC(area, npart * sizeof *area);
  rc_model_part_area(md, area);
  for (size_t p = 0; p < npart; p++) {
    if (power[p] > 0 && !(area[p] > 0)) {
      RC_FAIL(RC_ERR_INPUT, md->scene->file, md->scene->parts[p].line,
              "part '%s' has power %g W but no face that radiates", md->scene->parts[p].name,
              power[p]);
    }
  }
  for (size_t i = 0; i < md->trace->nface; i++) {
    size_t p = md->mesh->part[i / 2];
    /* uniform Lambertian emission over the part's active area: E = W_p / A_p */
    E[i] = md->trace->active[i] && power[p] > 0 ? power[p] / area[p] : 0.0;
  }
cleanup:
  free(area);
  return status;
}

void rc_model_destroy(rc_model **model) {
  if (model == NULL || *model == NULL) {
    return;
  }
  rc_model *md = *model;
  rc_radiosity_destroy(&md->rad[0]);
  rc_radiosity_destroy(&md->rad[1]);
  rc_face_optics_free(&md->optics);
  rc_trace_destroy(&md->trace);
  rc_mesh_destroy(&md->mesh);
  free(md->diffuse);
  free(md->specular);
  free(md->phong);
  free(md);
  *model = NULL;
}
