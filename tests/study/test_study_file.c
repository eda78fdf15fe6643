/*
 * test_study_file.c -- reading study files: a full valid file field by
 * field, defaults, paper mode without a scene, the scene path resolved
 * against the study's folder, the FNV-1a 64 hash (computed here), and bad
 * files, each checked for RC_ERR_INPUT, the FILE:LINE it names and the text
 * of its message.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rc_test.h"
#include "study/rc_study_file.h"

static char dir[256];

static const char *write_case(const char *name, const char *text) {
  static char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
  return path;
}

/* FNV-1a 64 (Fowler, Noll, Vo): offset basis 14695981039346656037,
 * prime 1099511628211. */
static uint64_t t_fnv(const char *s) {
  uint64_t h = 14695981039346656037u;
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    h ^= *p;
    h *= 1099511628211u;
  }
  return h;
}

static const char *full =
    "<?xml version=\"1.0\"?>\n"
    "<study scene=\"../geometry/box.xml\" mode=\"thermal\" samples=\"100000\" seed=\"42\"\n"
    "       invalid=\"reject\">\n"
    "  <parameter target=\"material:kapton/diffuse\" distribution=\"normal\" mean=\"0.6\"\n"
    "             sigma=\"0.1\"/>\n"
    "  <parameter target=\"material:kapton/specular\" name=\"ks\" distribution=\"uniform\"\n"
    "             min=\"0\" max=\"0.2\"/>\n"
    "  <parameter target=\"part:top/power\" distribution=\"lognormal\" mean=\"50\" sigma=\"10\"\n"
    "             min=\"20\"/>\n"
    "  <parameter target=\"part:bottom/power\" distribution=\"triangular\" min=\"0\" mode=\"100\"\n"
    "             max=\"242\"/>\n"
    "  <parameter target=\"material:white/diffuse\" distribution=\"normal\" mean=\"0.5\"\n"
    "             sigma=\"0.2\" min=\"0\" max=\"1\"/>\n"
    "  <correlation a=\"1\" b=\"2\" rho=\"-0.3\"/>\n"
    "  <output name=\"acceleration_z_m_s2\"/>\n"
    "  <correlation a=\"5\" b=\"3\" rho=\"0.5\"/>\n"
    "  <output name=\"temperature_K:top\"/>\n"
    "</study>\n";

static void test_full(void) {
  const char *path = write_case("full.xml", full);
  rc_study_file *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_study_file_read(&s, path, &err);
  RC_CHECK(st == RC_OK, "read: %s:%ld: %s", err.file, err.line, err.message);
  if (st != RC_OK) {
    return;
  }
  char want_scene[600];
  snprintf(want_scene, sizeof want_scene, "%s/../geometry/box.xml", dir);
  RC_CHECK(strcmp(s->scene, want_scene) == 0, "scene %s, want %s", s->scene, want_scene);
  RC_CHECK(strcmp(s->file, path) == 0, "file %s", s->file);
  RC_CHECK(strcmp(s->mode, "thermal") == 0, "mode %s", s->mode);
  RC_CHECK(s->samples == 100000 && s->seed == 42, "samples %llu seed %llu",
           (unsigned long long)s->samples, (unsigned long long)s->seed);
  RC_CHECK(s->invalid == RC_STUDY_INVALID_REJECT, "invalid = reject");
  /* libxml2 numbers an element by the line that ends its start tag */
  RC_CHECK(s->scene_line == 3, "study line %ld", s->scene_line);
  RC_CHECK(s->nparam == 5 && s->ncorr == 2 && s->noutput == 2, "counts %zu %zu %zu", s->nparam,
           s->ncorr, s->noutput);
  if (s->nparam == 5 && s->ncorr == 2 && s->noutput == 2) {
    const rc_study_param *p = s->params;
    RC_CHECK(strcmp(p[0].target, "material:kapton/diffuse") == 0 &&
                 strcmp(p[0].name, p[0].target) == 0,
             "name defaults to the target: %s", p[0].name);
    RC_CHECK(strcmp(p[1].name, "ks") == 0, "name attribute: %s", p[1].name);
    RC_CHECK(p[0].line == 5 && p[1].line == 7 && p[4].line == 13, "lines %ld %ld %ld", p[0].line,
             p[1].line, p[4].line);
    RC_CHECK(p[0].dist.kind == RC_DIST_NORMAL && p[0].dist.mean == 0.6 && p[0].dist.sigma == 0.1 &&
                 isinf(p[0].dist.min) && p[0].dist.min < 0 && isinf(p[0].dist.max) &&
                 isnan(p[0].dist.mode),
             "normal untruncated");
    RC_CHECK(p[1].dist.kind == RC_DIST_UNIFORM && p[1].dist.min == 0 && p[1].dist.max == 0.2 &&
                 isnan(p[1].dist.mean) && isnan(p[1].dist.sigma),
             "uniform");
    RC_CHECK(p[2].dist.kind == RC_DIST_LOGNORMAL && p[2].dist.mean == 50 && p[2].dist.sigma == 10 &&
                 p[2].dist.min == 20 && isinf(p[2].dist.max),
             "lognormal truncated below");
    RC_CHECK(p[3].dist.kind == RC_DIST_TRIANGULAR && p[3].dist.min == 0 && p[3].dist.mode == 100 &&
                 p[3].dist.max == 242,
             "triangular");
    RC_CHECK(p[4].dist.min == 0 && p[4].dist.max == 1, "normal truncated to [0, 1]");
    RC_CHECK(s->corr[0].a == 0 && s->corr[0].b == 1 && s->corr[0].rho == -0.3 &&
                 s->corr[0].line == 14,
             "correlation 1: %zu %zu %g line %ld", s->corr[0].a, s->corr[0].b, s->corr[0].rho,
             s->corr[0].line);
    RC_CHECK(s->corr[1].a == 4 && s->corr[1].b == 2 && s->corr[1].rho == 0.5, "correlation 2");
    RC_CHECK(strcmp(s->outputs[0].name, "acceleration_z_m_s2") == 0 &&
                 strcmp(s->outputs[1].name, "temperature_K:top") == 0 && s->outputs[1].line == 17,
             "outputs");
  }
  RC_CHECK(s->hash == t_fnv(full), "hash %llx, want %llx", (unsigned long long)s->hash,
           (unsigned long long)t_fnv(full));
  RC_CHECK(t_fnv("a") == 0xaf63dc4c8601ec8cu, "FNV-1a test vector of \"a\"");
  rc_study_file_destroy(&s);
  RC_CHECK(s == NULL, "destroy clears the pointer");

  /* one byte more: another hash */
  char *other = malloc(strlen(full) + 2);
  snprintf(other, strlen(full) + 2, "%s ", full);
  path = write_case("full2.xml", other);
  rc_error_clear(&err);
  st = rc_study_file_read(&s, path, &err);
  RC_CHECK(st == RC_OK && s->hash == t_fnv(other) && s->hash != t_fnv(full), "hash changes");
  rc_study_file_destroy(&s);
  free(other);
}

static void test_defaults(void) {
  const char *text = "<study mode=\"paper\">\n"
                     "  <parameter target=\"paper:kd1\" distribution=\"normal\" mean=\"0.6\" "
                     "sigma=\"0.1\"/>\n"
                     "</study>\n";
  const char *path = write_case("paper.xml", text);
  rc_study_file *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_study_file_read(&s, path, &err);
  RC_CHECK(st == RC_OK, "read: %s:%ld: %s", err.file, err.line, err.message);
  if (st == RC_OK) {
    RC_CHECK(s->scene == NULL, "paper mode: no scene");
    RC_CHECK(s->samples == 1000 && s->seed == 1, "defaults samples 1000 seed 1");
    RC_CHECK(s->invalid == RC_STUDY_INVALID_ERROR, "default invalid = error");
    RC_CHECK(s->noutput == 0 && s->ncorr == 0 && s->corr == NULL, "no outputs, no correlations");
  }
  rc_study_file_destroy(&s);
  /* absolute scene path kept as is; seed 0 and the largest seed */
  text = "<study scene=\"/abs/scene.xml\" mode=\"emission\" seed=\"18446744073709551615\">\n"
         "  <parameter target=\"part:a/power\" distribution=\"uniform\" min=\" 1 \" max=\"2\"/>\n"
         "</study>\n";
  path = write_case("abs.xml", text);
  rc_error_clear(&err);
  st = rc_study_file_read(&s, path, &err);
  RC_CHECK(st == RC_OK, "read: %s:%ld: %s", err.file, err.line, err.message);
  if (st == RC_OK) {
    RC_CHECK(strcmp(s->scene, "/abs/scene.xml") == 0, "absolute scene %s", s->scene);
    RC_CHECK(s->seed == UINT64_MAX, "seed 2^64 - 1");
    RC_CHECK(s->params[0].dist.min == 1, "white space around a number");
  }
  rc_study_file_destroy(&s);
}

typedef struct bad_case {
  const char *name;
  long line;
  const char *text; /* expected in the message */
  const char *body; /* the <study> children, starting on line 2 */
  const char *root; /* attributes of <study>; NULL = a valid default */
} bad_case;

#define P1 "  <parameter target=\"t:a\" distribution=\"uniform\" min=\"0\" max=\"1\"/>\n"
#define P2 "  <parameter target=\"t:b\" distribution=\"uniform\" min=\"0\" max=\"1\"/>\n"
#define P3 "  <parameter target=\"t:c\" distribution=\"uniform\" min=\"0\" max=\"1\"/>\n"

static const bad_case bad_cases[] = {
    {"sigma-zero", 2, "sigma must be > 0, got 0",
     "  <parameter target=\"t:a\" distribution=\"normal\" mean=\"0.6\" sigma=\"0\"/>\n", NULL},
    {"sigma-negative", 3, "sigma must be > 0, got -0.1",
     P1 "  <parameter target=\"t:b\" distribution=\"lognormal\" mean=\"1\" sigma=\"-0.1\"/>\n",
     NULL},
    {"min-ge-max", 2, "min 0.2 must be < max 0.1",
     "  <parameter target=\"t:a\" distribution=\"uniform\" min=\"0.2\" max=\"0.1\"/>\n", NULL},
    {"truncation-min-eq-max", 2, "min 0.5 must be < max 0.5",
     "  <parameter target=\"t:a\" distribution=\"normal\" mean=\"0\" sigma=\"1\" min=\"0.5\" "
     "max=\"0.5\"/>\n",
     NULL},
    {"unknown-distribution", 2, "distribution=\"gamma\" on <parameter>: expected normal|uniform",
     "  <parameter target=\"t:a\" distribution=\"gamma\" mean=\"1\" sigma=\"1\"/>\n", NULL},
    {"unknown-attribute", 3, "unknown attribute 'stddev' on <parameter>",
     P1 "  <parameter target=\"t:b\" distribution=\"normal\" mean=\"1\" stddev=\"1\"/>\n", NULL},
    {"unknown-element", 3, "unknown element <sample> in <study>", P1 "  <sample n=\"3\"/>\n", NULL},
    {"not-positive-definite", 6, "not positive definite",
     P1 P2 P3 "  <correlation a=\"1\" b=\"2\" rho=\"0.9\"/>\n"
              "  <correlation a=\"1\" b=\"3\" rho=\"0.9\"/>\n"
              "  <correlation a=\"2\" b=\"3\" rho=\"-0.9\"/>\n",
     NULL},
    {"correlation-range", 4, "a=\"3\" on <correlation>: expected an integer in [1, 2]",
     P1 P2 "  <correlation a=\"3\" b=\"1\" rho=\"0.1\"/>\n", NULL},
    {"correlation-self", 4, "with itself", P1 P2 "  <correlation a=\"2\" b=\"2\" rho=\"0.1\"/>\n",
     NULL},
    {"correlation-rho-one", 4, "rho=1 on <correlation>: must be in (-1, 1)",
     P1 P2 "  <correlation a=\"1\" b=\"2\" rho=\"1\"/>\n", NULL},
    {"correlation-twice", 5, "given twice (first at line 4)",
     P1 P2 "  <correlation a=\"1\" b=\"2\" rho=\"0.1\"/>\n"
           "  <correlation a=\"2\" b=\"1\" rho=\"0.2\"/>\n",
     NULL},
    {"duplicate-target", 3, "target 't:a' is sampled twice (first at line 2)", P1 P1, NULL},
    {"uniform-with-sigma", 2, "a uniform distribution takes no 'sigma'",
     "  <parameter target=\"t:a\" distribution=\"uniform\" min=\"0\" max=\"1\" sigma=\"1\"/>\n",
     NULL},
    {"normal-without-sigma", 2, "a normal distribution needs the attribute 'sigma'",
     "  <parameter target=\"t:a\" distribution=\"normal\" mean=\"1\"/>\n", NULL},
    {"triangular-mode", 2, "min 0 <= mode 2 <= max 1",
     "  <parameter target=\"t:a\" distribution=\"triangular\" min=\"0\" mode=\"2\" max=\"1\"/>\n",
     NULL},
    {"no-probability", 2, "holds no probability",
     "  <parameter target=\"t:a\" distribution=\"normal\" mean=\"0\" sigma=\"1\" min=\"40\" "
     "max=\"50\"/>\n",
     NULL},
    {"lognormal-mean", 2, "lognormal distribution: mean must be > 0, got -1",
     "  <parameter target=\"t:a\" distribution=\"lognormal\" mean=\"-1\" sigma=\"1\"/>\n", NULL},
    {"not-a-number", 2, "mean=\"0.6x\" on <parameter>: not a number",
     "  <parameter target=\"t:a\" distribution=\"normal\" mean=\"0.6x\" sigma=\"1\"/>\n", NULL},
    {"not-finite", 2, "not a finite number",
     "  <parameter target=\"t:a\" distribution=\"normal\" mean=\"inf\" sigma=\"1\"/>\n", NULL},
    {"no-parameter", 1, "", "  <output name=\"force_x_N\"/>\n", NULL},
    {"duplicate-output", 4, "output 'force_x_N' is listed twice",
     P1 "  <output name=\"force_x_N\"/>\n  <output name=\"force_x_N\"/>\n", NULL},
    {"samples-zero", 1, "samples=\"0\" on <study>: expected an integer in [1, ", P1,
     "scene=\"s.xml\" mode=\"emission\" samples=\"0\""},
    {"samples-fraction", 1, "samples=\"1.5\" on <study>", P1,
     "scene=\"s.xml\" mode=\"emission\" samples=\"1.5\""},
    {"seed-negative", 1, "seed=\"-1\" on <study>", P1,
     "scene=\"s.xml\" mode=\"emission\" seed=\"-1\""},
    {"mode-missing", 1, "<study> needs the attribute 'mode'", P1, "scene=\"s.xml\""},
    {"mode-unknown", 1, "mode=\"fast\" on <study>: expected emission|thermal|paper", P1,
     "scene=\"s.xml\" mode=\"fast\""},
    {"scene-missing", 1, "<study mode=\"thermal\"> needs the attribute 'scene'", P1,
     "mode=\"thermal\""},
    {"invalid-unknown", 1, "invalid=\"clamp\" on <study>: expected error|reject", P1,
     "scene=\"s.xml\" mode=\"thermal\" invalid=\"clamp\""},
};

static void test_bad(void) {
  char text[4096];
  for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
    const bad_case *c = &bad_cases[i];
    snprintf(text, sizeof text, "<study %s>\n%s</study>\n",
             c->root ? c->root : "scene=\"s.xml\" mode=\"emission\"", c->body);
    char name[128];
    snprintf(name, sizeof name, "%s.xml", c->name);
    const char *path = write_case(name, text);
    rc_study_file *s = NULL;
    rc_error err;
    rc_error_clear(&err);
    rc_status st = rc_study_file_read(&s, path, &err);
    printf("%-24s %s:%ld: %s\n", c->name,
           strrchr(err.file, '/') ? strrchr(err.file, '/') + 1 : err.file, err.line, err.message);
    RC_CHECK(st == RC_ERR_INPUT && s == NULL, "%s: status %d", c->name, (int)st);
    RC_CHECK(strcmp(err.file, path) == 0 && err.line == c->line, "%s: at %s:%ld, want line %ld",
             c->name, err.file, err.line, c->line);
    RC_CHECK(strstr(err.message, c->text) != NULL, "%s: message '%s' lacks '%s'", c->name,
             err.message, c->text);
    rc_study_file_destroy(&s);
  }
  /* not XML, another root, an empty file, a missing file */
  struct {
    const char *name, *body, *text;
    long line;
  } raw[] = {
      {"malformed.xml", "<study mode=\"paper\">\n  <parameter\n</study>\n", "", 3},
      {"root.xml", "<scene/>\n", "root element is <scene>, expected <study>", 1},
      {"empty.xml", "", "empty file", 1},
  };
  for (size_t i = 0; i < sizeof raw / sizeof raw[0]; i++) {
    const char *path = write_case(raw[i].name, raw[i].body);
    rc_study_file *s = NULL;
    rc_error err;
    rc_error_clear(&err);
    rc_status st = rc_study_file_read(&s, path, &err);
    RC_CHECK(st == RC_ERR_INPUT && s == NULL && err.line == raw[i].line &&
                 strstr(err.message, raw[i].text) != NULL,
             "%s: status %d line %ld: %s", raw[i].name, (int)st, err.line, err.message);
  }
  rc_study_file *s = NULL;
  rc_error err;
  rc_error_clear(&err);
  char missing[512];
  snprintf(missing, sizeof missing, "%s/no-such-study.xml", dir);
  RC_CHECK(rc_study_file_read(&s, missing, &err) == RC_ERR_INPUT && s == NULL, "missing file: %s",
           err.message);
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/recoil-test-study-%ld", (long)getpid());
  mkdir(dir, 0700);
  test_full();
  test_defaults();
  test_bad();
  int rc = rc_test_summary("study_file");
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) {
    fprintf(stderr, "could not remove %s\n", dir);
  }
  return rc;
}
