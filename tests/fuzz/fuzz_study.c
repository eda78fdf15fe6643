/*
 * fuzz_study.c -- libFuzzer harness: the input is a study file, written to
 * the harness's private folder (fuzz_common.h) and read with
 * rc_study_file_read; a study that reads gets its targets resolved against
 * the fixed scene tests/fuzz/data/scene.xml (read once; paper: targets need
 * none), then a sampler (rc_study_sampler_create) of its distributions and
 * correlations draws at most FUZZ_MAX_SAMPLES samples of each stream,
 * and every value is checked: not NaN, inside [min, max] (the truncation
 * interval, or the support of uniform and triangular), and the target's
 * range check (rc_scene_target_check) either accepts it or says why.  Failures
 * must carry a message and never be RC_ERR_INTERNAL.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "scene/rc_scene.h"
#include "study/rc_study_file.h"
#include "scene/rc_target.h"
#include "study/rc_sample.h"

/* Samples drawn per stream and input (the file may ask for billions). */
#define FUZZ_MAX_SAMPLES 8

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static rc_scene *fixed_scene;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_status st = rc_scene_read(&fixed_scene, RC_FUZZ_DATA "/scene.xml", &err);
  FUZZ_ASSERT(st == RC_OK, "the fixed scene: %s:%ld: %s", err.file, err.line, err.message);
  return 0;
}

/* Resolve and range-check the targets, sample and check the values. */
static void sample_study(const rc_study_file *f) {
  rc_error err;
  memset(&err, 0, sizeof err);
  size_t d = f->nparam;
  rc_scene_target *targets = calloc(d, sizeof *targets);
  rc_study_dist *dists = calloc(d, sizeof *dists);
  double *corr = f->ncorr ? calloc(d * d, sizeof *corr) : NULL;
  double *x = calloc(d, sizeof *x);
  rc_study_sampler *sampler = NULL;
  FUZZ_ASSERT(targets && dists && x && (corr || !f->ncorr), "out of memory for %zu parameters", d);
  int targets_ok = 1;
  for (size_t i = 0; i < d; i++) {
    dists[i] = f->params[i].dist;
    rc_status st = rc_scene_target_parse(&targets[i], fixed_scene, f->params[i].target, f->file,
                                         f->params[i].line, &err);
    if (st != RC_OK) {
      fuzz_check_failure(st, &err);
      targets_ok = 0;
    }
  }
  for (size_t i = 0; corr && i < d; i++) {
    corr[i * d + i] = 1.0;
  }
  for (size_t k = 0; k < f->ncorr; k++) {
    FUZZ_ASSERT(f->corr[k].a < d && f->corr[k].b < d && f->corr[k].a != f->corr[k].b,
                "correlation %zu: parameters %zu and %zu of %zu", k, f->corr[k].a, f->corr[k].b, d);
    corr[f->corr[k].a * d + f->corr[k].b] = corr[f->corr[k].b * d + f->corr[k].a] = f->corr[k].rho;
  }
  /* the reader checked positive definiteness: the sampler must agree */
  rc_status st = rc_study_sampler_create(&sampler, dists, d, corr, f->seed, &err);
  FUZZ_ASSERT(st == RC_OK, "sampler of a valid study file: %s", err.message);
  uint64_t n = f->samples < FUZZ_MAX_SAMPLES ? f->samples : FUZZ_MAX_SAMPLES;
  for (uint32_t stream = 0; stream < 2; stream++) {
    for (uint64_t k = 0; k < n; k++) {
      rc_study_sampler_draw(sampler, stream, k, (uint32_t)k, x);
      for (size_t i = 0; i < d; i++) {
        const rc_study_dist *q = &dists[i];
        FUZZ_ASSERT(!isnan(x[i]) && x[i] >= q->min && x[i] <= q->max,
                    "parameter %zu (kind %d) sample %llu: %.17g outside [%.17g, %.17g]", i,
                    (int)q->kind, (unsigned long long)k, x[i], q->min, q->max);
        if (targets_ok && targets[i].kind != RC_TARGET_PAPER) {
          st = rc_scene_target_check(&targets[i], fixed_scene, x[i], f->file, f->params[i].line,
                                     &err);
          if (st != RC_OK) {
            fuzz_check_failure(st, &err);
          }
        }
      }
    }
  }
  rc_study_sampler_destroy(&sampler);
  free(x);
  free(corr);
  free(dists);
  free(targets);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[512];
  fuzz_write(path, sizeof path, "study.xml", data, size);
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_study_file *f = NULL;
  rc_status st = rc_study_file_read(&f, path, &err);
  if (st != RC_OK) {
    FUZZ_ASSERT(f == NULL, "a failed read returned a study");
    fuzz_check_failure(st, &err);
    return 0;
  }
  FUZZ_ASSERT(f->nparam >= 1 && f->samples > 0, "%zu parameters, %llu samples", f->nparam,
              (unsigned long long)f->samples);
  sample_study(f);
  rc_study_file_destroy(&f);
  return 0;
}
