/*
 * cmd_study.c -- `recoil study STUDY`: a sensitivity study (Monte Carlo,
 * optionally Saltelli's Sobol' scheme and a one-at-a-time tornado) on
 * threads and, under mpirun, on several processes.
 *
 * The command runs in phases; every phase ends with rc_mpi_agree, so that
 * when any process fails all of them stop at the same point and rank 0
 * prints the first failing process's message (on one process the agreement
 * is the status itself):
 *   A. options, the study file, the output files opened (rank 0);
 *   B. the scene, targets, sampler and evaluator setup (every process
 *      traces the same rays: same seed), the block of this process, resume;
 *   C. the samples of the block (rc_study_block_run) and the final
 *      checkpoint (or the removal of the default one);
 *   D. the gather of all blocks to rank 0 (rc_mpi_gather);
 *   E. rank 0: statistics in index order, Sobol' indices, tornado, then the
 *      output files (written to temporaries, renamed only when all are
 *      complete) and stdout.
 * Plots are drawn by gnuplot (data and script in a temporary folder; the
 * PNG written to the output's temporary path).  The study's sampling seed
 * is --seed; the rays' seed, --seed of the other commands, is --ray-seed
 * here.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "../core/rc_csv.h"
#include "../core/rc_alloc.h"
#include "../core/rc_io.h"
#include "../study/rc_study_file.h"
#include "../study/rc_mpi.h"
#include "../study/rc_study.h"
#include "rc_cli.h"
#include "rc_json.h"

extern char **environ;

/* Tornado quantile levels (the issue's 2.5 % and 97.5 %). */
#define STUDY_TORNADO_LOW 0.025
#define STUDY_TORNADO_HIGH 0.975
#define STUDY_CONVERGENCE_POINTS 200

enum { OUT_CSV = 0, OUT_HIST, OUT_CONV, OUT_TORNADO, OUT_COUNT };

typedef struct study_cli {
  rc_mpi mpi;
  /* options */
  uint64_t samples, seed;
  int threads, sobol, json, progress, help;
  size_t bins, max_attempts;
  double ckpt_interval;
  const char *out_path[OUT_COUNT];
  const char *plot_output, *checkpoint, *resume;
  rc_model_options mo;
  rc_thermal_options to;
  rc_cli_scene_options so;
  int has_samples, has_seed;
  /* state */
  const char *study_path;
  rc_study_file *file;
  rc_scene *scene;
  rc_study_mode mode;
  rc_target *targets;
  rc_sampler *sampler;
  rc_study_setup *setup;
  rc_study_problem prob;
  rc_study_options sopt;
  size_t nuser;                /* outputs reported (the setup may hold more: closures) */
  size_t closure_e, closure_m; /* setup output indices of the closures, (size_t)-1 */
  char **out_names;            /* nout names asked of the setup (owned) */
  long *out_lines;
  size_t nout;
  char *ckpt_path;   /* this process's checkpoint file (owned), NULL: none */
  char *resume_path; /* this process's file of --resume (owned), NULL: none */
  int ckpt_default;  /* 1: the default path (removed after success) */
  rc_study_block mine, all;
  int have_all;
  rc_outfile of[OUT_COUNT];
  double setup_seconds, run_seconds;
  uint64_t computed;
  /* surrogate check (theory S1): exact re-evaluation of the first samples */
  size_t ncheck;
  double *check_max, *check_rms; /* nout each: max |surrogate - exact|, RMS */
} study_cli;

static int has_option(int argc, char **argv, const char *name) {
  size_t n = strlen(name);
  for (int i = 1; i < argc; i++) {
    if (strncmp(argv[i], "--", 2) == 0 && strncmp(argv[i] + 2, name, n) == 0 &&
        (argv[i][2 + n] == '\0' || argv[i][2 + n] == '=')) {
      return 1;
    }
    if (strcmp(argv[i], "--") == 0) {
      break;
    }
  }
  return 0;
}

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = rc_malloc(n);
  if (d) {
    memcpy(d, s, n);
  }
  return d;
}

static const char *out_name(const study_cli *c, size_t o) {
  return c->out_names[o];
}

/* ------------------------------------------------------------ phase A */

static rc_status phase_options(study_cli *c, int argc, char **argv, rc_error *err) {
  rc_status status = RC_OK;
  rc_cli_option opts[] = {
      {"samples", RC_CLI_U64, &c->samples, "N", "number of samples (default: the study file's)"},
      {"seed", RC_CLI_U64, &c->seed, "S",
       "seed of the parameter samples (default: the study file's; the rays' seed is --ray-seed)"},
      {"sobol", RC_CLI_FLAG, &c->sobol, NULL,
       "Sobol' indices by Saltelli's scheme (N (d + 2) evaluations) and a one-at-a-time tornado"},
      {"json", RC_CLI_FLAG, &c->json, NULL, "print the summary as JSON"},
      {"csv", RC_CLI_STRING, &c->out_path[OUT_CSV], "FILE",
       "write the samples: sample, the parameter values, the outputs (17 digits)"},
      {"histogram", RC_CLI_STRING, &c->out_path[OUT_HIST], "FILE.png",
       "histogram of the plotted output with the normal of the same mean and sigma (gnuplot)"},
      {"convergence", RC_CLI_STRING, &c->out_path[OUT_CONV], "FILE.png",
       "running mean +- 2 mean errors and running std of the plotted output vs samples"},
      {"tornado", RC_CLI_STRING, &c->out_path[OUT_TORNADO], "FILE.png",
       "one-at-a-time swings of the plotted output (each parameter at its 2.5 % and 97.5 % "
       "quantiles, the others at their medians)"},
      {"plot-output", RC_CLI_STRING, &c->plot_output, "NAME",
       "output of the plots (default acceleration_z_m_s2 when present, else the first)"},
      {"bins", RC_CLI_SIZE, &c->bins, "N", "histogram bins (default " RC_CLI_DEFAULT ")"},
      {"checkpoint", RC_CLI_STRING, &c->checkpoint, "FILE",
       "checkpoint file, kept after the run (default: STUDY.ckpt next to --csv or in the "
       "current folder, removed after a successful run; .rankR appended under MPI)"},
      {"checkpoint-interval", RC_CLI_DOUBLE, &c->ckpt_interval, "S",
       "seconds between checkpoints, 0 = none (default " RC_CLI_DEFAULT ")"},
      {"resume", RC_CLI_STRING, &c->resume, "FILE",
       "continue the run that wrote checkpoint FILE (same study, options and process count)"},
      {"progress", RC_CLI_FLAG, &c->progress, NULL,
       "progress bar on stderr even when it is not a terminal"},
      {"max-attempts", RC_CLI_SIZE, &c->max_attempts, "N",
       "invalid=\"reject\": most draws of one sample (default " RC_CLI_DEFAULT ")"},
      {"max-newton", RC_CLI_SIZE, &c->to.steady.max_newton, "N",
       "thermal mode: most Newton iterations of a sample's steady solve (default " RC_CLI_DEFAULT
       ")"},
      {"heat-tolerance", RC_CLI_DOUBLE, &c->to.steady.heat_tolerance, "R",
       "thermal mode: relative heat residual of a steady solve (default " RC_CLI_DEFAULT ")"},
      RC_CLI_MODEL_OPTIONS(c->mo),
      RC_CLI_SCENE_OPTIONS(c->so),
  };
  size_t nopts = sizeof opts / sizeof opts[0];
  /* The model options' --seed (rays) is --ray-seed here; their --threads
   * runs the samples too. */
  for (size_t k = 0; k < nopts; k++) {
    if (opts[k].value == &c->mo.trace.seed) {
      opts[k].name = "ray-seed";
      opts[k].help = "seed of the scrambled ray sequences (default " RC_CLI_DEFAULT ")";
    } else if (opts[k].value == &c->mo.trace.threads) {
      opts[k].value = &c->threads;
      opts[k].help = "worker threads of the samples and the ray tracing, 0 = all cores shared "
                     "by the processes on this machine (default " RC_CLI_DEFAULT ")";
    }
  }
  char *pos[1];
  size_t npos = 0;
  RC_TRY(rc_cli_parse(argc, argv, opts, nopts, pos, 1, &npos, &c->help, err));
  if (c->help) {
    if (c->mpi.rank == 0) {
      rc_cli_print_help(rc_cli_find(argv[0]), opts, nopts);
    }
    goto cleanup;
  }
  if (npos != 1) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: expected one STUDY file (see recoil study --help)");
  }
  c->study_path = pos[0];
  c->has_samples = has_option(argc, argv, "samples");
  c->has_seed = has_option(argc, argv, "seed");
  if (c->has_samples && c->samples < 2) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --samples must be at least 2, got %llu",
            (unsigned long long)c->samples);
  }
  if (c->mo.trace.rays == 0) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --rays must be at least 1");
  }
  if (c->threads < 0 || c->threads > 4096) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --threads must be in [0, 4096], got %d", c->threads);
  }
  if (c->bins < 2 || c->bins > 100000) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --bins must be in [2, 100000], got %zu", c->bins);
  }
  if (c->max_attempts < 1 || c->max_attempts > UINT32_MAX) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --max-attempts must be in [1, %u], got %zu", UINT32_MAX,
            c->max_attempts);
  }
  if (c->to.steady.max_newton < 1) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --max-newton must be at least 1");
  }
  if (!(c->to.steady.heat_tolerance > 0.0 && c->to.steady.heat_tolerance < 1.0)) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --heat-tolerance must be in (0, 1), got %g",
            c->to.steady.heat_tolerance);
  }
  if (!(c->ckpt_interval >= 0.0)) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --checkpoint-interval must be >= 0 s, got %g",
            c->ckpt_interval);
  }
cleanup:
  return status;
}

static rc_status phase_study_file(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_study_file_read(&c->file, c->study_path, err));
  if (!c->has_samples) {
    c->samples = c->file->samples;
    if (c->samples < 2) {
      RC_FAIL(RC_ERR_INPUT, c->file->file, c->file->scene_line,
              "samples=\"%llu\": a study needs at least 2 samples for its statistics",
              (unsigned long long)c->samples);
    }
  }
  if (!c->has_seed) {
    c->seed = c->file->seed;
  }
  RC_TRY(rc_study_mode_parse(&c->mode, c->file->mode, c->file->file, c->file->scene_line, err));
  if (c->mode != RC_STUDY_PAPER && c->file->scene == NULL) {
    RC_FAIL(RC_ERR_INPUT, c->file->file, c->file->scene_line,
            "mode=\"%s\" needs a scene=\"...\" attribute", c->file->mode);
  }
cleanup:
  return status;
}

/* Rank 0: open the output files now (temporaries), so that a bad path
 * fails before any ray is traced. */
static rc_status phase_open_outputs(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  if (c->mpi.rank != 0) {
    return RC_OK;
  }
  for (int k = 0; k < OUT_COUNT; k++) {
    if (c->out_path[k] != NULL) {
      RC_TRY(rc_outfile_open(&c->of[k], c->out_path[k], err));
    }
  }
cleanup:
  return status;
}

/* ------------------------------------------------------------ phase B */

static rc_status hash_file(const char *path, uint64_t *h, rc_error *err) {
  char *data = NULL;
  size_t size = 0;
  rc_status status = rc_read_file(&data, &size, path, err);
  if (status == RC_OK) {
    *h = rc_study_fnv1a(RC_STUDY_FNV_OFFSET, data, size);
  }
  rc_free(data);
  return status;
}

static rc_status add_output(study_cli *c, const char *name, long line, rc_error *err) {
  rc_status status = RC_OK;
  c->out_names[c->nout] = dup_str(name);
  RC_CHECK_ALLOC(c->out_names[c->nout], strlen(name) + 1);
  c->out_lines[c->nout] = line;
  c->nout++;
cleanup:
  return status;
}

/* *out = FILE, or FILE.rankR under MPI (this process's file). */
static rc_status rank_path(const study_cli *c, const char *base, char **out, rc_error *err) {
  rc_status status = RC_OK;
  size_t n = strlen(base) + 32;
  *out = rc_malloc(n);
  RC_CHECK_ALLOC(*out, n);
  if (c->mpi.size > 1) {
    snprintf(*out, n, "%s.rank%d", base, c->mpi.rank);
  } else {
    snprintf(*out, n, "%s", base);
  }
cleanup:
  return status;
}

/* The checkpoint files of this process: written (--checkpoint, else the
 * --resume file, else the default) and read (--resume). */
static rc_status checkpoint_path(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  const char *base = c->checkpoint ? c->checkpoint : c->resume;
  char *def = NULL;
  if (base == NULL) {
    if (!(c->ckpt_interval > 0)) {
      goto cleanup;
    }
    /* STUDY.ckpt (the study's file name without .xml) next to --csv or here */
    const char *s = strrchr(c->study_path, '/');
    s = s ? s + 1 : c->study_path;
    size_t ls = strlen(s);
    if (ls > 4 && strcmp(s + ls - 4, ".xml") == 0) {
      ls -= 4;
    }
    const char *csv = c->out_path[OUT_CSV];
    const char *slash = csv ? strrchr(csv, '/') : NULL;
    size_t ld = slash ? (size_t)(slash - csv) + 1 : 0;
    def = rc_malloc(ld + ls + 8);
    RC_CHECK_ALLOC(def, ld + ls + 8);
    if (ld > 0) {
      memcpy(def, csv, ld);
    }
    memcpy(def + ld, s, ls);
    memcpy(def + ld + ls, ".ckpt", 6);
    base = def;
    c->ckpt_default = 1;
  }
  RC_TRY(rank_path(c, base, &c->ckpt_path, err));
  if (c->resume != NULL) {
    RC_TRY(rank_path(c, c->resume, &c->resume_path, err));
  }
cleanup:
  rc_free(def);
  return status;
}

static rc_status phase_setup(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  rc_study_file *f = c->file;
  size_t d = f->nparam;
  rc_dist *dists = NULL;
  double *corr = NULL, *tv = NULL;
  uint64_t scene_hash = 0;
  if (c->mode != RC_STUDY_PAPER) {
    RC_TRY(rc_cli_read_scene(&c->scene, f->scene, &c->so, err));
    RC_TRY(hash_file(f->scene, &scene_hash, err));
  }
  c->targets = rc_calloc(d, sizeof *c->targets);
  dists = rc_calloc(d, sizeof *dists);
  tv = rc_calloc(d, sizeof *tv);
  RC_CHECK_ALLOC(c->targets && dists && tv ? tv : NULL, d * (sizeof *dists + 64));
  for (size_t i = 0; i < d; i++) {
    RC_TRY(rc_target_parse(&c->targets[i], c->scene, f->params[i].target, f->file,
                           f->params[i].line, err));
    dists[i] = f->params[i].dist;
    tv[i] = rc_dist_quantile(&dists[i], 0.5);
  }
  if (f->ncorr > 0) {
    corr = rc_calloc(d * d, sizeof *corr);
    RC_CHECK_ALLOC(corr, d * d * sizeof *corr);
    for (size_t i = 0; i < d; i++) {
      corr[i * d + i] = 1.0;
    }
    for (size_t k = 0; k < f->ncorr; k++) {
      corr[f->corr[k].a * d + f->corr[k].b] = f->corr[k].rho;
      corr[f->corr[k].b * d + f->corr[k].a] = f->corr[k].rho;
    }
  }
  RC_TRY(rc_sampler_create(&c->sampler, dists, d, corr, c->seed, err));
  /* outputs: the file's (or the default three), then the closures */
  size_t cap = f->noutput + 5;
  c->out_names = rc_calloc(cap, sizeof *c->out_names);
  c->out_lines = rc_calloc(cap, sizeof *c->out_lines);
  RC_CHECK_ALLOC(c->out_names && c->out_lines ? c->out_lines : NULL, cap * 16);
  if (f->noutput == 0) {
    static const char *const def[3] = {"acceleration_x_m_s2", "acceleration_y_m_s2",
                                       "acceleration_z_m_s2"};
    for (int k = 0; k < 3; k++) {
      RC_TRY(add_output(c, def[k], f->scene_line, err));
    }
  }
  for (size_t k = 0; k < f->noutput; k++) {
    RC_TRY(add_output(c, f->outputs[k].name, f->outputs[k].line, err));
  }
  c->nuser = c->nout;
  c->closure_e = c->closure_m = (size_t)-1;
  if (c->mode != RC_STUDY_PAPER) {
    static const char *const books[2] = {"closure_energy", "closure_momentum"};
    int specular = 0; /* a reweighted channel has no momentum closure (rc_study_eval.c) */
    for (size_t i = 0; i < d; i++) {
      specular |= c->targets[i].kind == RC_TARGET_SPECULAR;
    }
    for (int b = 0; b < 2 - specular; b++) {
      size_t at = (size_t)-1;
      for (size_t k = 0; k < c->nout; k++) {
        if (strcmp(c->out_names[k], books[b]) == 0) {
          at = k;
        }
      }
      if (at == (size_t)-1) {
        at = c->nout;
        RC_TRY(add_output(c, books[b], f->scene_line, err));
      }
      *(b == 0 ? &c->closure_e : &c->closure_m) = at;
    }
  }
  if (c->plot_output != NULL) {
    size_t k = 0;
    while (k < c->nuser && strcmp(c->out_names[k], c->plot_output) != 0) {
      k++;
    }
    if (k == c->nuser) {
      RC_FAIL(RC_ERR_USAGE, NULL, 0, "study: --plot-output '%s' is not an output of %s",
              c->plot_output, f->file);
    }
  }
  c->mo.trace.threads = c->threads;
  RC_TRY(rc_study_setup_create(&c->setup, c->scene, c->mode, c->targets, tv, d,
                               (const char *const *)c->out_names, c->out_lines, c->nout, f->file,
                               &c->mo, &c->to, err));
  if (f->surrogate) {
    /* (S1)-(S2): the Taylor model about the distributions' means, steps of
     * one standard deviation */
    double *center = rc_malloc(d * sizeof *center), *step = rc_malloc(d * sizeof *step);
    if (center == NULL || step == NULL) {
      rc_free(center);
      rc_free(step);
      RC_CHECK_ALLOC(NULL, 16 * d);
    }
    for (size_t i = 0; i < d; i++) {
      rc_dist_moments(&f->params[i].dist, &center[i], &step[i]);
    }
    /* the design's exact solves on the study's threads, then the fit */
    double *pts = NULL, *y = NULL;
    size_t np = 0;
    status = rc_study_surrogate_design(c->setup, f->surrogate, center, step, &pts, &np, err);
    if (status == RC_OK) {
      y = rc_malloc((np * c->nout > 0 ? np * c->nout : 1) * sizeof *y);
      status = y ? RC_OK : rc_error_set(err, RC_ERR_NOMEM, NULL, 0, "out of memory");
    }
    if (status == RC_OK) {
      /* each MPI rank evaluates its block of the design rows, then all
       * gather them (every row's result is deterministic: the same fit on
       * every rank and for any process count) */
      uint64_t lo, hi;
      rc_mpi_block(np, c->mpi.rank, c->mpi.size, &lo, &hi);
      int T = c->threads > 0 ? c->threads : rc_study_default_threads(c->mpi.local_size);
      status = rc_study_evaluate_rows(c->setup, pts + lo * d, (size_t)(hi - lo), d, T, 1,
                                      y + lo * c->nout, err);
      status = rc_mpi_agree(&c->mpi, status, err);
    }
    if (status == RC_OK) {
      status = rc_mpi_allgather_rows(&c->mpi, y, np, c->nout, err);
    }
    if (status == RC_OK) {
      status = rc_study_surrogate_fit(c->setup, f->surrogate, y, np, err);
    }
    rc_free(pts);
    rc_free(y);
    rc_free(center);
    rc_free(step);
    if (status != RC_OK && err->file[0] == '\0') {
      char msg[RC_ERROR_MSG_MAX];
      snprintf(msg, sizeof msg, "%s", err->message);
      rc_error_clear(err);
      rc_error_set(err, status, f->file, f->scene_line, "surrogate: %s", msg);
    }
    RC_TRY(status);
  }
  /* what makes the outputs of a sample: hashed into checkpoints */
  char opt_text[512];
  snprintf(opt_text, sizeof opt_text,
           "rays=%zu ray-seed=%llu max-bounces=%d cutoff=%.17g tolerance=%.17g no-specular=%d "
           "max-facets=%zu max-newton=%zu heat-tolerance=%.17g load=%s",
           c->mo.trace.rays, (unsigned long long)c->mo.trace.seed, c->mo.trace.max_bounces,
           c->mo.trace.cutoff, c->mo.trace.tolerance, c->mo.no_specular, c->mo.tess.max_facets,
           c->to.steady.max_newton, c->to.steady.heat_tolerance, c->mo.load ? c->mo.load : "");
  uint64_t oh = rc_study_fnv1a(RC_STUDY_FNV_OFFSET, opt_text, strlen(opt_text));
  oh = rc_study_fnv1a(oh, &c->so.max_edge, sizeof c->so.max_edge);
  oh = rc_study_fnv1a(oh, &c->so.mesh_scale, sizeof c->so.mesh_scale);
  for (size_t k = 0; k < c->so.set.n; k++) {
    oh = rc_study_fnv1a(oh, c->so.set.items[k], strlen(c->so.set.items[k]) + 1);
  }
  for (size_t k = 0; k < c->nout; k++) {
    oh = rc_study_fnv1a(oh, c->out_names[k], strlen(c->out_names[k]) + 1);
  }
  c->prob.file = f;
  c->prob.targets = c->targets;
  c->prob.scene = c->scene;
  c->prob.sampler = c->sampler;
  c->prob.setup = c->setup;
  c->prob.mode = c->mode;
  c->prob.nsample = c->samples;
  c->prob.seed = c->seed;
  c->prob.sobol = c->sobol;
  c->prob.scene_hash = scene_hash;
  c->prob.options_hash = oh;
  /* this process's block and checkpoint */
  uint64_t lo, hi;
  rc_mpi_block(c->samples, c->mpi.rank, c->mpi.size, &lo, &hi);
  RC_TRY(rc_study_block_init(&c->mine, &c->prob, lo, hi, err));
  RC_TRY(checkpoint_path(c, err));
  rc_study_options_default(&c->sopt);
  c->sopt.threads = c->threads;
  c->sopt.max_attempts = (uint32_t)c->max_attempts;
  c->sopt.checkpoint = c->ckpt_interval > 0 ? c->ckpt_path : NULL;
  c->sopt.checkpoint_interval = c->ckpt_interval;
  c->sopt.progress = c->mpi.rank == 0 && (c->progress || isatty(STDERR_FILENO));
  c->sopt.rank = c->mpi.rank;
  c->sopt.nranks = c->mpi.size;
  if (c->resume != NULL) {
    status = rc_study_block_load(&c->mine, &c->prob, &c->sopt, c->resume_path, err);
    if (status != RC_OK && c->mpi.size == 1 && access(c->resume_path, F_OK) != 0) {
      size_t n = strlen(c->resume_path) + 16;
      char *r0 = rc_malloc(n);
      RC_CHECK_ALLOC(r0, n);
      snprintf(r0, n, "%s.rank0", c->resume_path);
      int mpi_files = access(r0, F_OK) == 0;
      rc_free(r0);
      if (mpi_files) {
        rc_error_clear(err);
        RC_FAIL(RC_ERR_INPUT, c->resume_path, 0,
                "no such checkpoint, but %s.rank0 exists: it was written by an MPI run; resume "
                "it with the same mpirun -n",
                c->resume_path);
      }
    }
    RC_TRY(status);
  }
cleanup:
  rc_free(dists);
  rc_free(corr);
  rc_free(tv);
  return status;
}

/* ------------------------------------------------------------ phase C */

static rc_status phase_run(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  c->sopt.threads = c->threads > 0 ? c->threads : rc_study_default_threads(c->mpi.local_size);
  RC_TRY(rc_study_block_run(&c->mine, &c->prob, &c->sopt, err));
  if (c->ckpt_path != NULL) {
    if (c->ckpt_default) {
      unlink(c->ckpt_path);
    } else {
      RC_TRY(rc_study_block_save(&c->mine, &c->prob, &c->sopt, c->ckpt_path, err));
    }
  }
cleanup:
  return status;
}

/* ------------------------------------------------------------ phase E */

/* Surrogate check: the first ncheck = min(check-samples, N) samples (row A)
 * evaluated again exactly (rc_study_eval_run_exact, one eval on this
 * thread): per output the largest and the RMS |surrogate - exact|. */
static rc_status surrogate_check(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  const rc_study_block *b = &c->all;
  size_t no = c->nout, d = b->nparam;
  double *y = NULL, *xs = NULL, *ye = NULL;
  c->ncheck = (size_t)(c->file->check_samples < b->nsample ? c->file->check_samples : b->nsample);
  c->check_max = rc_calloc(no ? no : 1, sizeof(double));
  c->check_rms = rc_calloc(no ? no : 1, sizeof(double));
  y = rc_malloc((no ? no : 1) * sizeof *y);
  RC_CHECK_ALLOC(c->check_max && c->check_rms && y ? y : NULL, 24 * no);
  if (c->ncheck == 0) {
    goto cleanup;
  }
  /* the check rows (row A of the first groups) evaluated exactly, in parallel */
  xs = rc_malloc(c->ncheck * d * sizeof *xs);
  ye = rc_malloc(c->ncheck * no * sizeof *ye);
  RC_CHECK_ALLOC(xs && ye ? xs : NULL, c->ncheck * (d + no) * sizeof(double));
  for (size_t k = 0; k < c->ncheck; k++) {
    memcpy(xs + k * d, b->values + k * b->vrows * d, d * sizeof *xs);
  }
  RC_TRY(rc_study_evaluate_rows(c->setup, xs, c->ncheck, d, c->sopt.threads, 1, ye, err));
  for (size_t k = 0; k < c->ncheck; k++) {
    const double *ys = b->outputs + k * b->rows * no;
    memcpy(y, ye + k * no, no * sizeof *y);
    for (size_t o = 0; o < no; o++) {
      double e = fabs(ys[o] - y[o]);
      c->check_max[o] = fmax(c->check_max[o], e);
      c->check_rms[o] += e * e;
    }
  }
  for (size_t o = 0; o < no; o++) {
    c->check_rms[o] = sqrt(c->check_rms[o] / (double)c->ncheck);
  }
cleanup:
  rc_free(xs);
  rc_free(ye);
  rc_free(y);
  return status;
}

static void describe_dist(char *buf, size_t n, const rc_dist *d) {
  char tr[96] = "";
  switch (d->kind) {
  case RC_DIST_NORMAL:
  case RC_DIST_LOGNORMAL:
    if (isfinite(d->min) || isfinite(d->max)) {
      snprintf(tr, sizeof tr, ", truncated to [%g, %g]", d->min, d->max);
    }
    snprintf(buf, n, "%s(mean %g, sigma %g%s)", d->kind == RC_DIST_NORMAL ? "normal" : "lognormal",
             d->mean, d->sigma, tr);
    break;
  case RC_DIST_UNIFORM:
    snprintf(buf, n, "uniform[%g, %g]", d->min, d->max);
    break;
  case RC_DIST_TRIANGULAR:
    snprintf(buf, n, "triangular(%g, %g, %g)", d->min, d->mode, d->max);
    break;
  }
}

static const char *dist_kind_name(rc_dist_kind k) {
  switch (k) {
  case RC_DIST_NORMAL:
    return "normal";
  case RC_DIST_UNIFORM:
    return "uniform";
  case RC_DIST_LOGNORMAL:
    return "lognormal";
  case RC_DIST_TRIANGULAR:
    return "triangular";
  }
  return "?";
}

static const char *mode_name(rc_study_mode m) {
  return m == RC_STUDY_EMISSION ? "emission" : m == RC_STUDY_THERMAL ? "thermal" : "paper";
}

/* A string for a gnuplot single-quoted literal ('' stands for '). */
static void gp_quote(FILE *fp, const char *s) {
  fputc('\'', fp);
  for (; *s; s++) {
    if (*s == '\'') {
      fputc('\'', fp);
    }
    fputc(*s, fp);
  }
  fputc('\'', fp);
}

/* A label for gnuplot's enhanced text, to be written as a single-quoted
 * literal by gp_quote (no backquote or macro substitution happens there):
 * enhanced-text specials '\\' '_' '^' '{' '}' '@' '&' '~' get a backslash,
 * control characters (newline included) become spaces.  No user string
 * reaches a gnuplot script any other way. */
static void gp_label(char *buf, size_t n, const char *s) {
  size_t j = 0;
  for (; *s && j + 3 < n; s++) {
    unsigned char ch = (unsigned char)*s;
    if (strchr("\\_^{}@&~", *s)) {
      buf[j++] = '\\';
    }
    buf[j++] = (ch < 0x20 || ch == 0x7f) ? ' ' : *s;
  }
  buf[j] = '\0';
}

/* gp_quote of gp_label(s), followed by SUFFIX (a literal of ours, quoted too). */
static void gp_text(FILE *fp, const char *s, const char *suffix) {
  char lab[512];
  gp_label(lab, sizeof lab, s);
  if (suffix != NULL) {
    size_t l = strlen(lab);
    snprintf(lab + l, sizeof lab - l, "%s", suffix);
  }
  gp_quote(fp, lab);
}

typedef struct plot_dir {
  char dir[512];
  char files[6][600];
  int nfiles;
} plot_dir;

static rc_status plot_dir_open(plot_dir *pd, rc_error *err) {
  const char *tmp = getenv("TMPDIR");
  if (tmp == NULL || tmp[0] == '\0') {
    tmp = "/tmp";
  }
  snprintf(pd->dir, sizeof pd->dir, "%s/recoil-study-XXXXXX", tmp);
  pd->nfiles = 0;
  if (mkdtemp(pd->dir) == NULL) {
    return rc_error_set(err, RC_ERR_IO, pd->dir, 0, "cannot create a temporary folder: %s",
                        strerror(errno));
  }
  return RC_OK;
}

static FILE *plot_file(plot_dir *pd, const char *name, rc_error *err) {
  if (pd->nfiles >= 6) {
    rc_error_set(err, RC_ERR_INTERNAL, NULL, 0, "too many plot files");
    return NULL;
  }
  char *p = pd->files[pd->nfiles], buf[sizeof pd->files[0]];
  snprintf(buf, sizeof buf, "%s/%s", pd->dir, name);
  memcpy(p, buf, sizeof buf);
  FILE *fp = fopen(p, "w");
  if (fp == NULL) {
    rc_error_set(err, RC_ERR_IO, p, 0, "cannot write: %s", strerror(errno));
    return NULL;
  }
  pd->nfiles++;
  return fp;
}

static void plot_dir_close(plot_dir *pd) {
  for (int i = 0; i < pd->nfiles; i++) {
    unlink(pd->files[i]);
  }
  char p[600];
  snprintf(p, sizeof p, "%s/gnuplot.err", pd->dir);
  unlink(p);
  rmdir(pd->dir);
}

/* Run `gnuplot SCRIPT` (PATH search); its stderr to DIR/gnuplot.err. */
static rc_status run_gnuplot(plot_dir *pd, const char *script, const char *target, rc_error *err) {
  char errpath[600];
  snprintf(errpath, sizeof errpath, "%s/gnuplot.err", pd->dir);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, errpath, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  char *args[3] = {"gnuplot", (char *)script, NULL};
  pid_t pid;
  int rc = posix_spawnp(&pid, "gnuplot", &fa, NULL, args, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    return rc_error_set(err, RC_ERR_IO, target, 0,
                        "cannot run gnuplot (%s): install it (scripts/install-deps installs "
                        "gnuplot-nox) or leave out the plot options",
                        strerror(rc));
  }
  int ws = 0;
  while (waitpid(pid, &ws, 0) < 0) {
    if (errno != EINTR) {
      return rc_error_set(err, RC_ERR_IO, target, 0, "waiting for gnuplot: %s", strerror(errno));
    }
  }
  if (WIFEXITED(ws) && WEXITSTATUS(ws) == 127) {
    return rc_error_set(err, RC_ERR_IO, target, 0,
                        "gnuplot not found: install it (scripts/install-deps installs "
                        "gnuplot-nox) or leave out the plot options");
  }
  if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0) {
    char line[300] = "";
    FILE *fp = fopen(errpath, "r");
    if (fp) {
      while (fgets(line, sizeof line, fp)) {
        if (strstr(line, "rror") || strstr(line, "line")) {
          break;
        }
      }
      fclose(fp);
    }
    line[strcspn(line, "\n")] = '\0';
    return rc_error_set(err, RC_ERR_IO, target, 0, "gnuplot failed (status %d): %s",
                        WIFEXITED(ws) ? WEXITSTATUS(ws) : -1, line);
  }
  return RC_OK;
}

static void gp_terminal(FILE *fp, const char *tmp_target, int w, int h) {
  fprintf(fp,
          "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size %d,%d "
          "enhanced font 'sans,10' } else { set terminal png size %d,%d }\nset output ",
          w, h, w, h);
  gp_quote(fp, tmp_target);
  fprintf(fp, "\n");
}

static rc_status plot_histogram(study_cli *c, const double *x, size_t n, const rc_summary *s,
                                const char *name, const char *target, rc_error *err) {
  rc_status status = RC_OK;
  plot_dir pd;
  size_t *counts = NULL;
  FILE *fp = NULL;
  RC_TRY(plot_dir_open(&pd, err));
  if (!(s->max > s->min)) {
    RC_FAIL(RC_ERR_INPUT, c->file->file, 0,
            "output %s is constant (%.17g) over the samples: no histogram", name, s->min);
  }
  counts = rc_calloc(c->bins, sizeof *counts);
  RC_CHECK_ALLOC(counts, c->bins * sizeof *counts);
  rc_stats_histogram(counts, c->bins, s->min, s->max, x, n);
  double w = (s->max - s->min) / (double)c->bins;
  fp = plot_file(&pd, "hist.dat", err);
  if (fp == NULL) {
    RC_FAIL(err->status, NULL, 0, "%s", "");
  }
  for (size_t b = 0; b < c->bins; b++) {
    fprintf(fp, "%.17g %.17g\n", s->min + ((double)b + 0.5) * w,
            (double)counts[b] / ((double)n * w));
  }
  fclose(fp);
  fp = plot_file(&pd, "hist.gp", err);
  if (fp == NULL) {
    RC_FAIL(err->status, NULL, 0, "%s", "");
  }
  char suffix[160];
  snprintf(suffix, sizeof suffix, ": %zu samples, mean %.4g, std %.4g", n, s->mean, s->std);
  gp_terminal(fp, c->of[OUT_HIST].tmp_path, 900, 600);
  double lo = fmin(s->min, s->mean - 4 * s->std), hi = fmax(s->max, s->mean + 4 * s->std);
  fprintf(fp,
          "mu = %.17g\nsg = %.17g\nf(x) = exp(-0.5 * ((x - mu) / sg)**2) / (sg * sqrt(2 * pi))\n"
          "set title ",
          s->mean, s->std);
  gp_text(fp, name, suffix);
  fprintf(fp, "\nset xlabel ");
  gp_text(fp, name, NULL);
  fprintf(fp,
          "\nset ylabel 'probability density'\nset xrange [%.17g:%.17g]\nset samples 400\n"
          "set style fill solid 0.5 border -1\nset boxwidth %.17g absolute\nset key top right\n"
          "set format x '%%.3g'\nplot ",
          lo, hi, w);
  gp_quote(fp, pd.files[0]);
  fprintf(fp,
          " using 1:2 with boxes lc rgb '#4060a0' title 'samples', \\\n"
          "  f(x) with lines lw 2 lc rgb '#c03020' title 'normal of the same mean and sigma'\n");
  fclose(fp);
  fp = NULL;
  RC_TRY(run_gnuplot(&pd, pd.files[1], target, err));
cleanup:
  if (fp) {
    fclose(fp);
  }
  rc_free(counts);
  plot_dir_close(&pd);
  return status;
}

static rc_status plot_convergence(study_cli *c, const double *x, size_t n, const char *name,
                                  const char *target, rc_error *err) {
  rc_status status = RC_OK;
  plot_dir pd;
  FILE *fp = NULL;
  size_t np = STUDY_CONVERGENCE_POINTS;
  size_t *cnt = rc_malloc(np * sizeof *cnt);
  double *mean = rc_malloc(np * sizeof *mean), *sd = rc_malloc(np * sizeof *sd),
         *me = rc_malloc(np * sizeof *me);
  RC_TRY(plot_dir_open(&pd, err));
  RC_CHECK_ALLOC(cnt && mean && sd && me ? mean : NULL, np * 32);
  size_t m = rc_study_convergence(x, n, np, cnt, mean, sd, me);
  fp = plot_file(&pd, "conv.dat", err);
  if (fp == NULL) {
    RC_FAIL(err->status, NULL, 0, "%s", "");
  }
  for (size_t j = 0; j < m; j++) {
    fprintf(fp, "%zu %.17g %.17g %.17g\n", cnt[j], mean[j], sd[j], me[j]);
  }
  fclose(fp);
  fp = plot_file(&pd, "conv.gp", err);
  if (fp == NULL) {
    RC_FAIL(err->status, NULL, 0, "%s", "");
  }
  gp_terminal(fp, c->of[OUT_CONV].tmp_path, 900, 800);
  fprintf(fp, "set multiplot layout 2,1 title ");
  gp_text(fp, name, ": convergence with the sample count");
  fprintf(fp, "\nset logscale x\nset format y '%%.4g'\nset key top right\n"
              "set ylabel 'running mean'\nplot ");
  gp_quote(fp, pd.files[0]);
  fprintf(fp, " using 1:($2 - 2 * $4):($2 + 2 * $4) with filledcurves "
              "fs solid 0.3 lc rgb '#80a0d0' title 'mean +- 2 mean errors', \\\n"
              "  '' using 1:2 with lines lw 2 lc rgb '#203070' title 'mean'\n"
              "set xlabel 'samples'\nset ylabel 'running standard deviation'\nplot ");
  gp_quote(fp, pd.files[0]);
  fprintf(fp, " using 1:3 with lines lw 2 lc rgb '#c03020' title 'std'\nunset multiplot\n");
  fclose(fp);
  fp = NULL;
  RC_TRY(run_gnuplot(&pd, pd.files[1], target, err));
cleanup:
  if (fp) {
    fclose(fp);
  }
  rc_free(cnt);
  rc_free(mean);
  rc_free(sd);
  rc_free(me);
  plot_dir_close(&pd);
  return status;
}

typedef struct tornado_res {
  double *base, *xlo, *xhi, *flo, *fhi;
} tornado_res;

static rc_status plot_tornado(study_cli *c, const tornado_res *t, size_t o, const char *target,
                              rc_error *err) {
  rc_status status = RC_OK;
  plot_dir pd;
  FILE *fp = NULL;
  size_t d = c->file->nparam, no = c->nout;
  size_t *order = rc_malloc(d * sizeof *order);
  RC_TRY(plot_dir_open(&pd, err));
  RC_CHECK_ALLOC(order, d * sizeof *order);
  /* ascending swing, so that the largest bar is on top */
  for (size_t i = 0; i < d; i++) {
    order[i] = i;
  }
  for (size_t i = 1; i < d; i++) {
    for (size_t j = i; j > 0; j--) {
      size_t a = order[j - 1], b = order[j];
      double sa = fabs(t->fhi[a * no + o] - t->flo[a * no + o]);
      double sb = fabs(t->fhi[b * no + o] - t->flo[b * no + o]);
      if (sa > sb) {
        order[j - 1] = b;
        order[j] = a;
      }
    }
  }
  fp = plot_file(&pd, "tornado.dat", err);
  if (fp == NULL) {
    RC_FAIL(err->status, NULL, 0, "%s", "");
  }
  for (size_t r = 0; r < d; r++) {
    size_t i = order[r];
    fprintf(fp, "%zu %.17g %.17g\n", r, t->flo[i * no + o] - t->base[o],
            t->fhi[i * no + o] - t->base[o]);
  }
  fclose(fp);
  fp = plot_file(&pd, "tornado.gp", err);
  if (fp == NULL) {
    RC_FAIL(err->status, NULL, 0, "%s", "");
  }
  char suffix[200];
  gp_terminal(fp, c->of[OUT_TORNADO].tmp_path, 900, 150 + 50 * (int)d);
  snprintf(suffix, sizeof suffix,
           ": one at a time, each parameter at its %g and %g quantiles, the others at their "
           "medians",
           STUDY_TORNADO_LOW, STUDY_TORNADO_HIGH);
  fprintf(fp, "set title ");
  gp_text(fp, out_name(c, o), suffix);
  fprintf(fp, "\nset xlabel 'change of ' . ");
  snprintf(suffix, sizeof suffix, " from %.6g (all at their medians)", t->base[o]);
  gp_text(fp, out_name(c, o), suffix);
  /* the parameter names as tic labels, each a quoted literal of the script */
  fprintf(fp, "\nset ytics scale 0 (");
  for (size_t r = 0; r < d; r++) {
    gp_text(fp, c->file->params[order[r]].name, NULL);
    fprintf(fp, " %zu%s", r, r + 1 < d ? ", " : "");
  }
  fprintf(fp,
          ")\nset yrange [-0.7:%zu - 0.3]\nset format x '%%.3g'\n"
          "set style fill solid 0.7 border -1\nset key bottom right\nset xzeroaxis\nplot ",
          d);
  gp_quote(fp, pd.files[0]);
  fprintf(fp, " using ($2 / 2):1:(abs($2) / 2):(0.35) with boxxyerror "
              "lc rgb '#4060a0' title 'low quantile', \\\n"
              "  '' using ($3 / 2):1:(abs($3) / 2):(0.35) with boxxyerror lc rgb '#c03020' "
              "title 'high quantile'\n");
  fclose(fp);
  fp = NULL;
  RC_TRY(run_gnuplot(&pd, pd.files[1], target, err));
cleanup:
  if (fp) {
    fclose(fp);
  }
  rc_free(order);
  plot_dir_close(&pd);
  return status;
}

static void write_csv(study_cli *c, FILE *fp) {
  const rc_study_block *b = &c->all;
  size_t d = b->nparam;
  fprintf(fp, "sample");
  for (size_t i = 0; i < d; i++) {
    fputc(',', fp);
    rc_csv_field(fp, c->file->params[i].name); /* RFC 4180 quoting */
  }
  for (size_t o = 0; o < c->nuser; o++) {
    fputc(',', fp);
    rc_csv_field(fp, out_name(c, o));
  }
  fprintf(fp, "\n");
  for (uint64_t k = 0; k < b->hi; k++) {
    fprintf(fp, "%llu", (unsigned long long)k);
    const double *v = b->values + k * b->vrows * d;
    for (size_t i = 0; i < d; i++) {
      fprintf(fp, ",%.17g", v[i]);
    }
    const double *y = b->outputs + k * b->rows * b->noutput;
    for (size_t o = 0; o < c->nuser; o++) {
      fprintf(fp, ",%.17g", y[o]);
    }
    fprintf(fp, "\n");
  }
}

static void json_summary(rc_json *j, const rc_summary *s) {
  rc_json_object_begin(j);
  rc_json_kv_number(j, "mean", s->mean);
  rc_json_kv_number(j, "std", s->std);
  rc_json_kv_number(j, "mean_error", s->mean_error);
  rc_json_kv_number(j, "std_error", s->std_error);
  rc_json_kv_number(j, "min", s->min);
  rc_json_kv_number(j, "max", s->max);
  rc_json_key(j, "interval_2sigma");
  rc_json_array_begin(j);
  rc_json_number(j, s->mean - 2 * s->std);
  rc_json_number(j, s->mean + 2 * s->std);
  rc_json_array_end(j);
  char key[32];
  rc_json_key(j, "quantiles");
  rc_json_object_begin(j);
  for (int q = 0; q < RC_STATS_NQ; q++) {
    snprintf(key, sizeof key, "%g", rc_stats_qlevels[q]);
    rc_json_kv_number(j, key, s->q[q]);
  }
  rc_json_object_end(j);
  rc_json_key(j, "quantile_errors");
  rc_json_object_begin(j);
  for (int q = 0; q < RC_STATS_NQ; q++) {
    snprintf(key, sizeof key, "%g", rc_stats_qlevels[q]);
    rc_json_kv_number(j, key, s->q_error[q]);
  }
  rc_json_object_end(j);
  rc_json_kv_integer(j, "n", (long long)s->n);
  rc_json_object_end(j);
}

static double column_max(const rc_study_block *b, size_t o) {
  double m = 0.0;
  size_t n = (size_t)(b->hi - b->lo);
  for (size_t k = 0; k < n * b->rows; k++) {
    double v = b->outputs[k * b->noutput + o];
    m = v > m ? v : m;
  }
  return m;
}

static rc_status phase_report(study_cli *c, rc_error *err) {
  rc_status status = RC_OK;
  const rc_study_block *b = &c->all;
  size_t d = b->nparam, no = c->nout, nu = c->nuser, n = (size_t)b->nsample;
  rc_summary *sum = NULL;
  double *S1 = NULL, *ST = NULL, *S1e = NULL, *STe = NULL, *x = NULL;
  int *constant = NULL;
  tornado_res t = {0};
  int want_tornado = c->sobol || c->out_path[OUT_TORNADO] != NULL;
  sum = rc_calloc(no, sizeof *sum);
  x = rc_malloc(n * sizeof *x);
  RC_CHECK_ALLOC(sum && x ? x : NULL, no * sizeof *sum + n * 8);
  RC_TRY(rc_study_summarize(b, &c->prob, sum, err));
  if (c->file->surrogate) {
    RC_TRY(surrogate_check(c, err));
  }
  if (c->sobol) {
    S1 = rc_malloc(no * d * sizeof *S1);
    ST = rc_malloc(no * d * sizeof *ST);
    S1e = rc_malloc(no * d * sizeof *S1e);
    STe = rc_malloc(no * d * sizeof *STe);
    constant = rc_calloc(no, sizeof *constant);
    RC_CHECK_ALLOC(S1 && ST && S1e && STe && constant ? S1 : NULL, no * d * 32 + no * 4);
    RC_TRY(rc_study_sobol(b, S1, ST, S1e, STe, constant, err));
  }
  if (want_tornado) {
    t.base = rc_malloc(no * sizeof(double));
    t.xlo = rc_malloc(d * sizeof(double));
    t.xhi = rc_malloc(d * sizeof(double));
    t.flo = rc_malloc(d * no * sizeof(double));
    t.fhi = rc_malloc(d * no * sizeof(double));
    RC_CHECK_ALLOC(t.base && t.xlo && t.xhi && t.flo && t.fhi ? t.base : NULL, d * no * 32);
    RC_TRY(rc_study_tornado(&c->prob, c->sopt.threads, STUDY_TORNADO_LOW, STUDY_TORNADO_HIGH,
                            t.base, t.xlo, t.xhi, t.flo, t.fhi, err));
  }
  /* the plotted output */
  size_t po = 0;
  for (size_t o = 0; o < nu; o++) {
    if (c->plot_output ? strcmp(out_name(c, o), c->plot_output) == 0
                       : strcmp(out_name(c, o), "acceleration_z_m_s2") == 0) {
      po = o;
      break;
    }
  }
  rc_study_column(b, 0, po, x);
  if (c->of[OUT_CSV].fp != NULL) {
    write_csv(c, c->of[OUT_CSV].fp);
  }
  if (c->of[OUT_HIST].fp != NULL) {
    RC_TRY(plot_histogram(c, x, n, &sum[po], out_name(c, po), c->out_path[OUT_HIST], err));
  }
  if (c->of[OUT_CONV].fp != NULL) {
    RC_TRY(plot_convergence(c, x, n, out_name(c, po), c->out_path[OUT_CONV], err));
  }
  if (c->of[OUT_TORNADO].fp != NULL) {
    RC_TRY(plot_tornado(c, &t, po, c->out_path[OUT_TORNADO], err));
  }
  for (int k = 0; k < OUT_COUNT; k++) {
    if (c->of[k].fp != NULL) {
      RC_TRY(rc_outfile_commit(&c->of[k], err));
    }
  }
  double rate = c->run_seconds > 0 ? (double)c->computed / c->run_seconds : 0.0;
  double emax = c->closure_e != (size_t)-1 ? column_max(b, c->closure_e) : (double)NAN;
  double mmax = c->closure_m != (size_t)-1 ? column_max(b, c->closure_m) : (double)NAN;
  if (c->json) {
    rc_json j;
    rc_json_init(&j, stdout);
    rc_json_object_begin(&j);
    rc_json_kv_integer(&j, "samples", (long long)n);
    if (c->seed <= (uint64_t)LLONG_MAX) {
      rc_json_kv_integer(&j, "seed", (long long)c->seed);
    } else {
      rc_json_kv_number(&j, "seed", (double)c->seed); /* beyond the writer's integers */
    }
    rc_json_kv_string(&j, "mode", mode_name(c->mode));
    rc_json_kv_string(&j, "study", c->file->file);
    rc_json_kv_integer(&j, "evaluations", (long long)(n * b->rows));
    long long rejected = 0;
    for (size_t k = 0; k < n; k++) {
      rejected += b->attempt[k];
    }
    rc_json_kv_integer(&j, "rejected_draws", rejected);
    rc_json_kv_integer(&j, "resumed", (long long)b->nresumed);
    rc_json_kv_integer(&j, "processes", c->mpi.size);
    rc_json_kv_integer(&j, "threads", c->sopt.threads);
    rc_json_kv_number(&j, "setup_seconds", c->setup_seconds);
    rc_json_kv_number(&j, "seconds", c->run_seconds);
    rc_json_kv_number(&j, "rate_samples_per_s", rate);
    if (c->file->surrogate) {
      rc_json_key(&j, "surrogate");
      rc_json_object_begin(&j);
      rc_json_kv_string(&j, "order", c->file->surrogate == 1 ? "linear" : "quadratic");
      rc_json_kv_integer(&j, "design_evaluations",
                         (long long)rc_study_setup_surrogate_evaluations(c->setup));
      rc_json_kv_integer(&j, "check_samples", (long long)c->ncheck);
      rc_json_key(&j, "max_abs_error");
      rc_json_object_begin(&j);
      for (size_t o = 0; o < nu; o++) {
        rc_json_kv_number(&j, out_name(c, o), c->ncheck ? c->check_max[o] : (double)NAN);
      }
      rc_json_object_end(&j);
      rc_json_key(&j, "rms_error");
      rc_json_object_begin(&j);
      for (size_t o = 0; o < nu; o++) {
        rc_json_kv_number(&j, out_name(c, o), c->ncheck ? c->check_rms[o] : (double)NAN);
      }
      rc_json_object_end(&j);
      rc_json_object_end(&j);
    }
    rc_json_key(&j, "parameters");
    rc_json_array_begin(&j);
    for (size_t i = 0; i < d; i++) {
      const rc_study_param *pp = &c->file->params[i];
      rc_json_object_begin(&j);
      rc_json_kv_string(&j, "name", pp->name);
      rc_json_kv_string(&j, "target", pp->target);
      rc_json_kv_string(&j, "distribution", dist_kind_name(pp->dist.kind));
      rc_json_object_end(&j);
    }
    rc_json_array_end(&j);
    rc_json_key(&j, "outputs");
    rc_json_object_begin(&j);
    for (size_t o = 0; o < nu; o++) {
      rc_json_key(&j, out_name(c, o));
      json_summary(&j, &sum[o]);
    }
    rc_json_object_end(&j);
    if (c->mode != RC_STUDY_PAPER) {
      rc_json_key(&j, "closure_max");
      rc_json_object_begin(&j);
      rc_json_kv_number(&j, "energy", emax);
      rc_json_kv_number(&j, "momentum", mmax);
      rc_json_object_end(&j);
    }
    if (c->sobol) {
      rc_json_key(&j, "sobol");
      rc_json_object_begin(&j);
      for (size_t o = 0; o < nu; o++) {
        rc_json_key(&j, out_name(c, o));
        rc_json_object_begin(&j);
        for (size_t i = 0; i < d; i++) {
          rc_json_key(&j, c->file->params[i].name);
          rc_json_object_begin(&j);
          rc_json_kv_number(&j, "first", S1[o * d + i]);
          rc_json_kv_number(&j, "first_error", S1e[o * d + i]);
          rc_json_kv_number(&j, "total", ST[o * d + i]);
          rc_json_kv_number(&j, "total_error", STe[o * d + i]);
          rc_json_object_end(&j);
        }
        rc_json_object_end(&j);
      }
      rc_json_object_end(&j);
    }
    if (want_tornado) {
      rc_json_key(&j, "tornado");
      rc_json_object_begin(&j);
      rc_json_kv_number(&j, "low_quantile", STUDY_TORNADO_LOW);
      rc_json_kv_number(&j, "high_quantile", STUDY_TORNADO_HIGH);
      rc_json_key(&j, "outputs");
      rc_json_object_begin(&j);
      for (size_t o = 0; o < nu; o++) {
        rc_json_key(&j, out_name(c, o));
        rc_json_object_begin(&j);
        rc_json_kv_number(&j, "baseline", t.base[o]);
        rc_json_key(&j, "parameters");
        rc_json_object_begin(&j);
        for (size_t i = 0; i < d; i++) {
          rc_json_key(&j, c->file->params[i].name);
          rc_json_object_begin(&j);
          rc_json_kv_number(&j, "low_value", t.xlo[i]);
          rc_json_kv_number(&j, "high_value", t.xhi[i]);
          rc_json_kv_number(&j, "output_low", t.flo[i * no + o]);
          rc_json_kv_number(&j, "output_high", t.fhi[i * no + o]);
          rc_json_kv_number(&j, "swing", fabs(t.fhi[i * no + o] - t.flo[i * no + o]));
          rc_json_object_end(&j);
        }
        rc_json_object_end(&j);
        rc_json_object_end(&j);
      }
      rc_json_object_end(&j);
      rc_json_object_end(&j);
    }
    rc_json_object_end(&j);
    rc_json_end(&j);
  } else {
    printf("study %s: %s mode, %llu samples (seed %llu), %zu parameters, %zu evaluations\n",
           c->file->file, mode_name(c->mode), (unsigned long long)n, (unsigned long long)c->seed, d,
           n * b->rows);
    const rc_model *model = rc_study_setup_model(c->setup);
    if (model != NULL) {
      printf("model: %zu facets, %zu rays per face (ray seed %llu), set up in %.3g s\n",
             model->mesh->nfacet, model->trace->rays, (unsigned long long)c->mo.trace.seed,
             c->setup_seconds);
    }
    printf("run: %d thread%s x %d process%s, %.3g s, %.4g samples/s", c->sopt.threads,
           c->sopt.threads == 1 ? "" : "s", c->mpi.size, c->mpi.size == 1 ? "" : "es",
           c->run_seconds, rate);
    if (b->nresumed > 0) {
      printf(" (%llu samples resumed from the checkpoint)", (unsigned long long)b->nresumed);
    }
    if (c->file->surrogate) {
      printf("\nsurrogate: %s Taylor model (docs/theory.md S1) from %zu exact solves; checked "
             "against %zu exact samples:\n",
             c->file->surrogate == 1 ? "linear" : "quadratic",
             rc_study_setup_surrogate_evaluations(c->setup), c->ncheck);
      for (size_t o = 0; o < nu && c->ncheck; o++) {
        printf("  %-28s max |error| %.3e, RMS %.3e (%.2g std of the output)\n", out_name(c, o),
               c->check_max[o], c->check_rms[o],
               sum[o].std > 0 ? c->check_max[o] / sum[o].std : (double)NAN);
      }
    }
    printf("\n\nparameters:\n");
    for (size_t i = 0; i < d; i++) {
      char desc[200];
      describe_dist(desc, sizeof desc, &c->file->params[i].dist);
      const rc_study_param *pp = &c->file->params[i];
      printf("  %-24s %-40s %s\n", pp->name, strcmp(pp->name, pp->target) ? pp->target : "", desc);
    }
    for (size_t o = 0; o < nu; o++) {
      const rc_summary *s = &sum[o];
      printf("\n%s (n = %zu)\n", out_name(c, o), s->n);
      printf("  mean             % .9e +- %.3e (mean error)\n", s->mean, s->mean_error);
      printf("  std              % .9e +- %.3e\n", s->std, s->std_error);
      printf("  2-sigma interval [% .6e, % .6e]\n", s->mean - 2 * s->std, s->mean + 2 * s->std);
      for (int q = 0; q < RC_STATS_NQ; q++) {
        printf("  quantile %-7g % .9e +- %.3e\n", rc_stats_qlevels[q], s->q[q], s->q_error[q]);
      }
      printf("  min, max         % .9e, % .9e\n", s->min, s->max);
    }
    if (c->mode != RC_STUDY_PAPER) {
      char mm[96] = "n/a (a specular parameter: reweighted paths carry no part momenta)";
      if (!isnan(mmax)) {
        snprintf(mm, sizeof mm, "%.3e", mmax);
      }
      printf("\nbooks: largest closure over the %zu evaluations: energy %.3e, momentum %s\n",
             n * b->rows, emax, mm);
    }
    if (c->sobol) {
      for (size_t o = 0; o < nu; o++) {
        printf("\nSobol' indices of %s (Saltelli's scheme, N = %zu):\n", out_name(c, o), n);
        if (constant[o]) {
          printf("  (constant output: no indices)\n");
          continue;
        }
        printf("  %-24s %-24s %s\n", "parameter", "first order S1", "total ST");
        for (size_t i = 0; i < d; i++) {
          char a[64], e[64];
          snprintf(a, sizeof a, "%.4f +- %.4f", S1[o * d + i], S1e[o * d + i]);
          snprintf(e, sizeof e, "%.4f +- %.4f", ST[o * d + i], STe[o * d + i]);
          printf("  %-24s %-24s %s\n", c->file->params[i].name, a, e);
        }
      }
    }
    if (want_tornado) {
      for (size_t o = 0; o < nu; o++) {
        printf("\ntornado of %s (each parameter at its %g and %g quantiles, the others at their "
               "medians; baseline % .6e):\n",
               out_name(c, o), STUDY_TORNADO_LOW, STUDY_TORNADO_HIGH, t.base[o]);
        printf("  %-24s %14s %14s %15s %15s %12s\n", "parameter", "low value", "high value",
               "output low", "output high", "swing");
        for (size_t i = 0; i < d; i++) {
          printf("  %-24s %14.6g %14.6g % 15.6e % 15.6e %12.4e\n", c->file->params[i].name,
                 t.xlo[i], t.xhi[i], t.flo[i * no + o], t.fhi[i * no + o],
                 fabs(t.fhi[i * no + o] - t.flo[i * no + o]));
        }
      }
    }
  }
cleanup:
  rc_free(sum);
  rc_free(x);
  rc_free(S1);
  rc_free(ST);
  rc_free(S1e);
  rc_free(STe);
  rc_free(constant);
  rc_free(t.base);
  rc_free(t.xlo);
  rc_free(t.xhi);
  rc_free(t.flo);
  rc_free(t.fhi);
  return status;
}

/* ------------------------------------------------------------ the command */

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rc_cmd_study(int argc, char **argv) {
  rc_status status = RC_OK;
  rc_error e, *err = &e;
  rc_error_clear(err);
  study_cli *c = rc_calloc(1, sizeof *c);
  if (c == NULL) {
    fprintf(stderr, "recoil: out of memory\n");
    return 1;
  }
  c->bins = 50;
  rc_study_options sd; /* the library's defaults of --max-attempts, --checkpoint-interval */
  rc_study_options_default(&sd);
  c->max_attempts = sd.max_attempts;
  c->ckpt_interval = sd.checkpoint_interval;
  rc_model_options_default(&c->mo);
  rc_thermal_options_default(&c->to);
  rc_cli_scene_options_default(&c->so);
  c->threads = c->mo.trace.threads;
  status = rc_mpi_init(&c->mpi, &argc, &argv, err);
  if (status != RC_OK) {
    goto cleanup;
  }
  /* A: options, study file, output files */
  status = phase_options(c, argc, argv, err);
  if (status == RC_OK && !c->help) {
    status = phase_study_file(c, err);
  }
  if (status == RC_OK && !c->help) {
    status = phase_open_outputs(c, err);
  }
  status = rc_mpi_agree(&c->mpi, status, err);
  if (status != RC_OK || c->help) {
    goto cleanup;
  }
  /* B: the model, the block, resume */
  double t0 = wall_s();
  status = phase_setup(c, err);
  status = rc_mpi_agree(&c->mpi, status, err);
  if (status != RC_OK) {
    goto cleanup;
  }
  c->setup_seconds = rc_mpi_max(&c->mpi, wall_s() - t0);
  /* C: the samples */
  rc_mpi_barrier(&c->mpi);
  double t1 = wall_s();
  uint64_t before = c->mine.ndone;
  status = phase_run(c, err);
  status = rc_mpi_agree(&c->mpi, status, err);
  if (status != RC_OK) {
    goto cleanup;
  }
  /* D: gather */
  status = rc_mpi_gather(&c->mpi, &c->prob, &c->mine, &c->all, err);
  if (status != RC_OK) {
    goto cleanup;
  }
  c->run_seconds = rc_mpi_max(&c->mpi, wall_s() - t1);
  c->computed = c->mpi.rank == 0 ? c->samples - c->all.nresumed : c->mine.ndone - before;
  /* E: rank 0 reports */
  if (c->mpi.rank == 0) {
    status = phase_report(c, err);
  }
  status = rc_mpi_agree(&c->mpi, status, err);
cleanup:
  for (int k = 0; k < OUT_COUNT; k++) {
    rc_outfile_abort(&c->of[k]);
  }
  rc_study_block_free(&c->mine);
  rc_study_block_free(&c->all);
  rc_free(c->ckpt_path);
  rc_free(c->check_max);
  rc_free(c->check_rms);
  rc_free(c->resume_path);
  if (c->out_names) {
    for (size_t k = 0; k < c->nout; k++) {
      rc_free(c->out_names[k]);
    }
  }
  rc_free(c->out_names);
  rc_free(c->out_lines);
  rc_study_setup_destroy(&c->setup);
  rc_sampler_destroy(&c->sampler);
  rc_free(c->targets);
  rc_scene_destroy(&c->scene);
  rc_study_file_destroy(&c->file);
  /* rank 0 prints the error before MPI_Finalize: the other ranks leave
   * (with a non-zero status, on which mpirun ends the job) only after it
   * has been written */
  int code = 0;
  if (status != RC_OK) {
    code = c->mpi.rank == 0 ? rc_cli_report(err) : rc_status_exit_code(status);
    fflush(stderr);
  }
  rc_mpi_finalize(&c->mpi);
  rc_free(c);
  return code;
}
