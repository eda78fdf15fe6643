/*
 * test_study_problem.c -- a study's problem built from its file
 * (src/study/rc_study_problem.h) against values computed here.
 *
 *   (a) paper mode, three parameters, two correlations: the correlation
 *       matrix C (the file's 1-based pairs, symmetric, unit diagonal) is
 *       factorised here (Cholesky, C = L L^T) and ten samples are drawn by
 *       the copula written out here, x_j = Q_j(Phi((L n)_j)) with
 *       n_j = Phi^-1(u_j): the problem's sampler gives the same values to
 *       1e-12; outputs without closures in paper mode; no scene hash; the
 *       options hash changes with the rays, a --set item and the outputs,
 *       and not otherwise.
 *   (b) emission mode on a two-part scene: the closures follow the file's
 *       output (closure_energy, closure_momentum; closure_energy only with a
 *       specular target); the scene hash is the FNV-1a 64 of the scene
 *       file's bytes computed here; the surrogate's design has
 *       1 + 2 d (linear) and 1 + 2 d + 2 d (d - 1) (quadratic) rows, and
 *       process r of s evaluates rows [r q + min(r, m), +q + (r < m)) with
 *       q = np / s, m = np mod s (a rank record of 3 processes, MPI not
 *       started).
 *   (c) refusals: --plot-output not an output (RC_ERR_USAGE), a target
 *       naming no part of the scene (RC_ERR_INPUT at the parameter's
 *       FILE:LINE); nothing is left allocated (the problem stays NULL).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_test.h"
#include "study/rc_mpi.h"
#include "study/rc_study.h"
#include "study/rc_study_problem.h"

static char dir[] = "/tmp/test-study-problem-XXXXXX";

static const char *SCENE = "<scene>\n"
                           "  <material name='black' emissivity='0.9'/>\n"
                           "  <material name='shiny' diffuse='0.3' specular='0.4' phong='8'/>\n"
                           "  <spacecraft mass='250' center-of-mass='0.1 -0.05 0.2'/>\n"
                           "  <part name='emitter' material='black' sides='front' power='100'>\n"
                           "    <rectangle size='1 1' divisions='2 2'/></part>\n"
                           "  <part name='mirror' material='shiny' rotate='1 0 0 170'\n"
                           "        translate='0 0.1 0.7'>\n"
                           "    <rectangle size='1.2 1' divisions='2 2'/></part>\n"
                           "</scene>\n";

static void write_file(const char *name, const char *text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  RC_CHECK(fp != NULL, "cannot write %s", path);
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
}

static rc_study_file *read_study(const char *name, const char *text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  write_file(name, text);
  rc_study_file *f = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_study_file_read(&f, path, &err);
  RC_CHECK(st == RC_OK, "study %s: %s", name, err.message);
  return f;
}

static rc_status create(rc_study_problem **p, const rc_study_file *f, const rc_scene *sc,
                        const rc_study_problem_options *po, rc_error *err) {
  rc_error_clear(err);
  return rc_study_problem_create(p, f, sc, po, err);
}

static void options(rc_study_problem_options *po, const rc_study_file *f) {
  rc_study_problem_options_default(po);
  po->samples = f->samples;
  po->seed = f->seed;
  po->threads = 1;
  po->model.trace.rays = 32;
}

static const char *PAPER = "<study mode='paper' samples='50' seed='17' invalid='reject'>\n"
                           "  <parameter name='kd1' target='paper:kd1' distribution='normal'"
                           " mean='0.6' sigma='0.1'/>\n"
                           "  <parameter name='ks1' target='paper:ks1' distribution='uniform'"
                           " min='0' max='0.2'/>\n"
                           "  <parameter name='W_top' target='paper:W_top'"
                           " distribution='triangular' min='0' mode='40' max='94.4'/>\n"
                           "  <correlation a='1' b='3' rho='0.5'/>\n"
                           "  <correlation a='3' b='2' rho='-0.3'/>\n"
                           "  <output name='acceleration_z_m_s2'/>\n"
                           "</study>\n";

static void test_paper(void) {
  rc_study_file *f = read_study("paper.xml", PAPER);
  if (f == NULL) {
    return;
  }
  rc_study_problem_options po;
  options(&po, f);
  rc_study_problem *p = NULL;
  rc_error err;
  rc_status st = create(&p, f, NULL, &po, &err);
  RC_CHECK(st == RC_OK, "paper problem: %s", err.message);
  if (st == RC_OK) {
    RC_CHECK(p->nsample == 50 && p->seed == 17 && p->mode == RC_STUDY_PAPER, "N, seed, mode");
    RC_CHECK(p->nuser == 1 && p->noutput == 1 &&
                 strcmp(p->output_names[0], "acceleration_z_m_s2") == 0,
             "paper outputs: %zu of %zu", p->nuser, p->noutput);
    RC_CHECK(p->closure_energy == (size_t)-1 && p->closure_momentum == (size_t)-1,
             "no closures in paper mode");
    RC_CHECK(p->scene_hash == 0, "paper scene hash %llu", (unsigned long long)p->scene_hash);
    /* C from the file's pairs (1-based), L by Cholesky, written out here */
    double C[9] = {1, 0, 0.5, 0, 1, -0.3, 0.5, -0.3, 1}, L[9] = {0};
    for (int i = 0; i < 3; i++) {
      for (int j = 0; j <= i; j++) {
        double sum = C[3 * i + j];
        for (int k = 0; k < j; k++) {
          sum -= L[3 * i + k] * L[3 * j + k];
        }
        L[3 * i + j] = i == j ? sqrt(sum) : sum / L[3 * j + j];
      }
    }
    double dmax = 0;
    for (uint64_t k = 0; k < 10; k++) {
      double x[3], n[3], want[3];
      rc_study_sampler_draw(p->sampler, 0, k, 0, x);
      for (int j = 0; j < 3; j++) {
        n[j] = rc_study_sample_normal_quantile(rc_study_sample_uniform(17, 0, k, 0, (uint32_t)j));
      }
      for (int j = 0; j < 3; j++) {
        double z = 0;
        for (int i = 0; i <= j; i++) {
          z += L[3 * j + i] * n[i];
        }
        want[j] = rc_study_dist_quantile(&f->params[j].dist, rc_study_sample_normal_cdf(z));
        dmax = fmax(dmax, fabs(x[j] - want[j]) / fmax(1.0, fabs(want[j])));
      }
    }
    RC_CHECK(dmax < 1e-12, "correlated samples differ from the copula by %.3g", dmax);
    /* the options hash: equal for equal options, changed by what changes outputs */
    rc_study_problem *q = NULL;
    uint64_t h0 = p->options_hash;
    st = create(&q, f, NULL, &po, &err);
    RC_CHECK(st == RC_OK && q->options_hash == h0, "same options, another hash");
    rc_study_problem_destroy(&q);
    po.model.trace.rays = 33;
    st = create(&q, f, NULL, &po, &err);
    RC_CHECK(st == RC_OK && q->options_hash != h0, "rays do not change the hash");
    rc_study_problem_destroy(&q);
    po.model.trace.rays = 32;
    const char *set[1] = {"material:x/diffuse=0.2"};
    po.set = set;
    po.nset = 1;
    st = create(&q, f, NULL, &po, &err);
    RC_CHECK(st == RC_OK && q->options_hash != h0, "--set does not change the hash");
    rc_study_problem_destroy(&q);
    po.nset = 0;
    po.threads = 2; /* threads do not change outputs */
    st = create(&q, f, NULL, &po, &err);
    RC_CHECK(st == RC_OK && q->options_hash == h0, "threads change the hash");
    rc_study_problem_destroy(&q);
    /* refusal: --plot-output not an output */
    po.plot_output = "force_x_N";
    st = create(&q, f, NULL, &po, &err);
    RC_CHECK(st == RC_ERR_USAGE && q == NULL && strstr(err.message, "force_x_N") != NULL,
             "plot output: status %d, %s", (int)st, err.message);
  }
  rc_study_problem_destroy(&p);
  rc_study_problem_destroy(&p); /* NULL-safe */
  rc_study_file_destroy(&f);
}

/* FNV-1a 64 written out (Fowler, Noll, Vo). */
static uint64_t fnv1a(const char *s, size_t n) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < n; i++) {
    h = (h ^ (unsigned char)s[i]) * 0x100000001b3ULL;
  }
  return h;
}

/* The block [lo, hi) of process r of s for n rows, written out. */
static void split(uint64_t n, int r, int s, uint64_t *lo, uint64_t *hi) {
  uint64_t q = n / (uint64_t)s, m = n % (uint64_t)s, ur = (uint64_t)r;
  *lo = ur * q + (ur < m ? ur : m);
  *hi = *lo + q + (ur < m ? 1 : 0);
}

static void test_emission(const char *order, int specular) {
  char text[2048];
  snprintf(text, sizeof text,
           "<study mode='emission' scene='scene.xml' samples='20' seed='3' invalid='reject'"
           " surrogate='%s' check-samples='2'>\n"
           "  <parameter name='kd' target='material:shiny/diffuse' distribution='uniform'"
           " min='0.1' max='0.5'/>\n"
           "  <parameter name='P' target='part:emitter/power' distribution='uniform'"
           " min='80' max='120'/>\n"
           "%s"
           "  <output name='acceleration_z_m_s2'/>\n"
           "</study>\n",
           order,
           specular ? "  <parameter name='ks' target='material:shiny/specular'"
                      " distribution='uniform' min='0.3' max='0.5'/>\n"
                    : "");
  rc_study_file *f = read_study("emission.xml", text);
  char path[256];
  snprintf(path, sizeof path, "%s/scene.xml", dir);
  rc_scene *sc = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = f ? rc_scene_read(&sc, path, &err) : RC_ERR_INPUT;
  RC_CHECK(st == RC_OK, "scene: %s", err.message);
  if (st != RC_OK) {
    rc_study_file_destroy(&f);
    return;
  }
  size_t d = specular ? 3 : 2;
  int quadratic = strcmp(order, "quadratic") == 0;
  size_t np = 1 + 2 * d + (quadratic ? 2 * d * (d - 1) : 0);
  rc_study_mpi mpi = {1, 3, 0, 1}; /* process 1 of 3, MPI not started */
  rc_study_problem_options po;
  options(&po, f);
  po.mpi = &mpi;
  rc_study_problem *p = NULL;
  st = create(&p, f, sc, &po, &err);
  RC_CHECK(st == RC_OK, "emission problem (%s): %s", order, err.message);
  if (st == RC_OK) {
    RC_CHECK(p->scene_hash == fnv1a(SCENE, strlen(SCENE)), "scene hash");
    size_t want_out = specular ? 2 : 3;
    RC_CHECK(p->nuser == 1 && p->noutput == want_out, "outputs %zu of %zu, want 1 of %zu", p->nuser,
             p->noutput, want_out);
    RC_CHECK(p->closure_energy == 1 && strcmp(p->output_names[1], "closure_energy") == 0,
             "closure_energy at %zu", p->closure_energy);
    if (specular) {
      RC_CHECK(p->closure_momentum == (size_t)-1, "no momentum closure with a specular target");
    } else {
      RC_CHECK(p->closure_momentum == 2 && strcmp(p->output_names[2], "closure_momentum") == 0,
               "closure_momentum at %zu", p->closure_momentum);
    }
    RC_CHECK(rc_study_setup_noutput(p->setup) == p->noutput, "setup outputs");
    RC_CHECK(rc_study_setup_surrogate_order(p->setup) == (quadratic ? 2 : 1), "order");
    RC_CHECK(rc_study_setup_surrogate_evaluations(p->setup) == np, "%s design: %zu rows, want %zu",
             order, rc_study_setup_surrogate_evaluations(p->setup), np);
    uint64_t lo, hi;
    split(np, 1, 3, &lo, &hi);
    RC_CHECK(p->design_lo == lo && p->design_hi == hi,
             "process 1 of 3 evaluates rows [%llu, %llu), want [%llu, %llu)",
             (unsigned long long)p->design_lo, (unsigned long long)p->design_hi,
             (unsigned long long)lo, (unsigned long long)hi);
  }
  rc_study_problem_destroy(&p);
  rc_scene_destroy(&sc);
  rc_study_file_destroy(&f);
}

static void test_bad_target(void) {
  rc_study_file *f = read_study(
      "bad.xml", "<study mode='emission' scene='scene.xml' samples='20' seed='3'>\n"
                 "  <parameter name='P' target='part:nosuch/power' distribution='uniform'"
                 " min='80' max='120'/>\n"
                 "</study>\n");
  char path[256];
  snprintf(path, sizeof path, "%s/scene.xml", dir);
  rc_scene *sc = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = f ? rc_scene_read(&sc, path, &err) : RC_ERR_INPUT;
  if (st == RC_OK) {
    rc_study_problem_options po;
    options(&po, f);
    rc_study_problem *p = NULL;
    st = create(&p, f, sc, &po, &err);
    RC_CHECK(st == RC_ERR_INPUT && p == NULL && strstr(err.file, "bad.xml") != NULL &&
                 err.line == 2 && strstr(err.message, "nosuch") != NULL,
             "unknown part: status %d, %s:%ld: %s", (int)st, err.file, err.line, err.message);
  }
  rc_scene_destroy(&sc);
  rc_study_file_destroy(&f);
}

int main(void) {
  if (mkdtemp(dir) == NULL) {
    fprintf(stderr, "cannot create %s\n", dir);
    return 1;
  }
  write_file("scene.xml", SCENE);
  test_paper();
  test_emission("linear", 0);
  test_emission("quadratic", 0);
  test_emission("linear", 1);
  test_bad_target();
  const char *names[] = {"paper.xml", "emission.xml", "scene.xml", "bad.xml"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, names[k]);
    unlink(path);
  }
  rmdir(dir);
  return rc_test_summary("study_problem");
}
