/*
 * rc_study.c -- the study driver (rc_study.h): checks and redraws, the
 * worker pool, progress, checkpoints, and the statistics in index order.
 *
 * The worker pool runs items 0 .. n-1 (indices into the list of pending
 * groups, ascending) on T threads.  Invariants: `next` only grows and is
 * changed under the mutex; a failure at item i is recorded under the mutex
 * only if i is below the lowest failing item so far (`fail_item`), and no
 * chunk is claimed once `next` has passed `fail_item`, so every item below
 * the final `fail_item` has been run: the error returned is that of the
 * lowest failing item whatever T is.  Items of a chunk that succeeded are
 * marked done (the `done` callback) under the mutex once the chunk (or the
 * part before its failure) is finished, after their results were stored.
 */
#include "rc_study.h"
#include "../core/rc_alloc.h"

#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../core/rc_io.h"
#include "../core/rc_progress.h"

#define CKPT_MAGIC "RCSTCKP1"
#define CKPT_ORDER 0x0102030405060708ULL
#define CKPT_VERSION 1ULL
#define CKPT_NFIELD 18 /* uint64 fields after the magic and the byte-order word */

uint64_t rc_study_fnv1a(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

void rc_study_options_default(rc_study_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->threads = 0;
  opt->max_attempts = 1000;
  opt->chunk = 0;
  opt->checkpoint = NULL;
  opt->checkpoint_interval = 5.0;
  opt->progress = 0;
  opt->progress_period = 0.2;
  opt->rank = 0;
  opt->nranks = 1;
}

int rc_study_default_threads(int share) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  if (n < 1) {
    n = 1;
  }
  if (share < 1) {
    share = 1;
  }
  n /= share;
  return n < 1 ? 1 : (int)(n > 4096 ? 4096 : n);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Replace err's message by "prefix: message" (err keeps its file and line). */
static void prefix_error(rc_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void prefix_error(rc_error *err, const char *fmt, ...) {
  char pre[256], msg[RC_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(pre, sizeof pre, fmt, ap);
  va_end(ap);
  size_t lp = strlen(pre), lm = strnlen(err->message, sizeof err->message);
  if (lp + 2 >= sizeof msg) {
    lp = sizeof msg - 3;
  }
  if (lp + 2 + lm >= sizeof msg) {
    lm = sizeof msg - 3 - lp;
  }
  memcpy(msg, pre, lp);
  memcpy(msg + lp, ": ", 2);
  memcpy(msg + lp + 2, err->message, lm);
  msg[lp + 2 + lm] = '\0';
  memcpy(err->message, msg, sizeof msg);
}

/* ------------------------------------------------------------ blocks */

rc_status rc_study_block_init(rc_study_block *b, const rc_study_problem *p, uint64_t lo,
                              uint64_t hi, rc_error *err) {
  rc_status status = RC_OK;
  memset(b, 0, sizeof *b);
  if (lo > hi || hi > p->nsample) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "study block [%llu, %llu) is not inside [0, %llu)",
            (unsigned long long)lo, (unsigned long long)hi, (unsigned long long)p->nsample);
  }
  b->nsample = p->nsample;
  b->lo = lo;
  b->hi = hi;
  b->nparam = p->file->nparam;
  b->noutput = rc_study_setup_noutput(p->setup);
  b->rows = p->sobol ? b->nparam + 2 : 1;
  b->vrows = p->sobol ? 2 : 1;
  size_t n = (size_t)(hi - lo), m = n > 0 ? n : 1;
  b->attempt = rc_calloc(m, sizeof *b->attempt);
  b->values = rc_calloc(m * b->vrows * b->nparam, sizeof *b->values);
  b->outputs = rc_calloc(m * b->rows * (b->noutput > 0 ? b->noutput : 1), sizeof *b->outputs);
  b->done = rc_calloc(m, 1);
  RC_CHECK_ALLOC(b->attempt && b->values && b->outputs && b->done ? b : NULL,
                 m * (b->vrows * b->nparam + b->rows * b->noutput) * sizeof(double));
cleanup:
  if (status != RC_OK) {
    rc_study_block_free(b);
  }
  return status;
}

void rc_study_block_free(rc_study_block *b) {
  rc_free(b->attempt);
  rc_free(b->values);
  rc_free(b->outputs);
  rc_free(b->done);
  memset(b, 0, sizeof *b);
}

void rc_study_column(const rc_study_block *b, size_t r, size_t o, double *x) {
  size_t n = (size_t)(b->hi - b->lo);
  for (size_t k = 0; k < n; k++) {
    x[k] = b->outputs[(k * b->rows + r) * b->noutput + o];
  }
}

/* ------------------------------------------------------------ checks */

/* partner[i]: the parameter holding the other reflectance of the same
 * material (or paper surface) as parameter i, (size_t)-1 if none. */
static void find_partners(const rc_study_problem *p, size_t *partner) {
  size_t d = p->file->nparam;
  for (size_t i = 0; i < d; i++) {
    partner[i] = (size_t)-1;
    const rc_target *a = &p->targets[i];
    for (size_t j = 0; j < d; j++) {
      const rc_target *c = &p->targets[j];
      if (j == i) {
        continue;
      }
      int mat = (a->kind == RC_TARGET_DIFFUSE && c->kind == RC_TARGET_SPECULAR) ||
                (a->kind == RC_TARGET_SPECULAR && c->kind == RC_TARGET_DIFFUSE);
      int pap = a->kind == RC_TARGET_PAPER && c->kind == RC_TARGET_PAPER &&
                ((a->index == RC_PAPER_KD1 && c->index == RC_PAPER_KS1) ||
                 (a->index == RC_PAPER_KS1 && c->index == RC_PAPER_KD1) ||
                 (a->index == RC_PAPER_KD5 && c->index == RC_PAPER_KS5) ||
                 (a->index == RC_PAPER_KS5 && c->index == RC_PAPER_KD5));
      if ((mat && a->index == c->index) || pap) {
        partner[i] = j;
      }
    }
  }
}

/*
 * Check one row x (nparam values): rc_target_check for each parameter; a
 * reflectance whose partner is also a parameter is checked as the pair
 * (each in [0, 1], their sum <= 1; the sum at the later parameter's line).
 * Failure: RC_ERR_INPUT at the parameter's FILE:LINE.
 */
static rc_status check_row(const rc_study_problem *p, const size_t *partner, const double *x,
                           rc_error *err) {
  const rc_study_file *f = p->file;
  for (size_t i = 0; i < f->nparam; i++) {
    const rc_study_param *par = &f->params[i];
    if (!isfinite(x[i])) {
      return rc_error_set(err, RC_ERR_INPUT, f->file, par->line, "%s = %g is not finite",
                          par->target, x[i]);
    }
    if (partner[i] == (size_t)-1) {
      rc_status st = rc_target_check(&p->targets[i], p->scene, x[i], f->file, par->line, err);
      if (st != RC_OK) {
        return st;
      }
      continue;
    }
    if (!(x[i] >= 0.0 && x[i] <= 1.0)) {
      return rc_error_set(err, RC_ERR_INPUT, f->file, par->line,
                          "%s = %.17g is outside [0, 1] (a reflectance)", par->target, x[i]);
    }
    size_t j = partner[i];
    if (j < i && !(x[i] + x[j] <= 1.0)) {
      return rc_error_set(err, RC_ERR_INPUT, f->file, par->line,
                          "%s + %s = %.17g + %.17g > 1 (diffuse plus specular reflectance)",
                          f->params[j].target, par->target, x[j], x[i]);
    }
  }
  return RC_OK;
}

/* Row r of a group from its value rows A (and B): 0 A, 1 B, 2 + i A_B^i. */
static void group_row(size_t d, const double *A, const double *B, size_t r, double *x) {
  if (r == 0) {
    memcpy(x, A, d * sizeof *x);
  } else if (r == 1) {
    memcpy(x, B, d * sizeof *x);
  } else {
    memcpy(x, A, d * sizeof *x);
    x[r - 2] = B[r - 2];
  }
}

static const char *row_label(size_t rows, size_t r, char *buf, size_t n) {
  if (rows == 1) {
    buf[0] = '\0';
  } else if (r < 2) {
    snprintf(buf, n, ", Saltelli row %s", r == 0 ? "A" : "B");
  } else {
    snprintf(buf, n, ", Saltelli row A_B^%zu", r - 1);
  }
  return buf;
}

/* ------------------------------------------------------------ worker pool */

/*
 * The numerical libraries' own threads.  A sample's factorisation calls
 * CHOLMOD and, through it, BLAS; OpenBLAS (pthread build) serialises calls
 * from several threads on its one thread pool, and CHOLMOD's OpenMP regions
 * would start T x cores threads.  The workers therefore run them on one
 * thread each: openblas_set_num_threads(1) for the run (restored
 * afterwards), omp_set_num_threads(1) in each worker (a per-thread
 * setting) -- with one worker too, since a multi-threaded BLAS need not
 * round like a single-threaded one, and the outputs must not depend on T.  Looked up at run time
 * (dlsym), so nothing depends on which BLAS or OpenMP is linked; absent functions are skipped.
 */
typedef void (*lib_fn)(void);
static lib_fn lib_function(const char *name) {
  lib_fn f = NULL;
  void *h = dlopen(NULL, RTLD_LAZY);
  if (h != NULL) {
    void *sym = dlsym(h, name);
    memcpy(&f, &sym, sizeof f); /* POSIX: a data pointer to a function pointer */
    dlclose(h);
  }
  return f;
}

typedef rc_status (*pool_item_fn)(void *ctx, int thread, uint64_t item, rc_error *err);
typedef void (*pool_done_fn)(void *ctx, uint64_t item);
typedef void (*pool_snapshot_fn)(void *ctx);                         /* under the mutex */
typedef int (*pool_monitor_fn)(void *ctx, int final, rc_error *err); /* nonzero: abort */

typedef struct pool {
  pthread_mutex_t mu;
  pthread_cond_t cv;
  uint64_t n, next, chunk;
  int running;
  int abort;
  uint64_t fail_item; /* UINT64_MAX: none */
  rc_status fail_status;
  rc_error fail_err;
  pool_item_fn fn;
  pool_done_fn done;  /* may be NULL; called under mu */
  int one_lib_thread; /* workers run the numerical libraries on one thread */
  void *ctx;
} pool;

typedef struct pool_arg {
  pool *pl;
  int thread;
} pool_arg;

static void *pool_worker(void *arg) {
  pool_arg *pa = arg;
  pool *pl = pa->pl;
  rc_error e;
  if (pl->one_lib_thread) {
    void (*omp_set)(int) = (void (*)(int))lib_function("omp_set_num_threads");
    if (omp_set != NULL) {
      omp_set(1); /* this thread's OpenMP regions (CHOLMOD) on one thread */
    }
  }
  for (;;) {
    pthread_mutex_lock(&pl->mu);
    if (pl->abort || pl->next >= pl->n || pl->next > pl->fail_item) {
      pthread_mutex_unlock(&pl->mu);
      break;
    }
    uint64_t a = pl->next, b = a + pl->chunk < pl->n ? a + pl->chunk : pl->n;
    pl->next = b;
    pthread_mutex_unlock(&pl->mu);
    uint64_t end = b;
    for (uint64_t i = a; i < b; i++) {
      rc_error_clear(&e);
      rc_status st = pl->fn(pl->ctx, pa->thread, i, &e);
      if (st != RC_OK) {
        pthread_mutex_lock(&pl->mu);
        if (i < pl->fail_item) {
          pl->fail_item = i;
          pl->fail_status = st;
          pl->fail_err = e;
        }
        pthread_mutex_unlock(&pl->mu);
        end = i;
        break;
      }
    }
    if (pl->done != NULL && end > a) {
      pthread_mutex_lock(&pl->mu);
      for (uint64_t i = a; i < end; i++) {
        pl->done(pl->ctx, i);
      }
      pthread_mutex_unlock(&pl->mu);
    }
    if (end < b) {
      break;
    }
  }
  pthread_mutex_lock(&pl->mu);
  pl->running--;
  pthread_cond_signal(&pl->cv);
  pthread_mutex_unlock(&pl->mu);
  return NULL;
}

/*
 * Run items [0, n) on nthreads workers in chunks of `chunk`; the calling
 * thread calls snapshot (under the pool's mutex, so that it sees what the
 * done callbacks wrote) and then monitor (no lock held; may be NULL) every
 * `period` seconds and once at the end (final = 1).  Returns the lowest failing item's error, else
 * the monitor's, else RC_OK.
 */
static rc_status pool_run(uint64_t n, int nthreads, uint64_t chunk, pool_item_fn fn,
                          pool_done_fn done, void *ctx, pool_snapshot_fn snapshot,
                          pool_monitor_fn monitor, void *mctx, double period, rc_error *err) {
  rc_status status = RC_OK;
  pool pl;
  memset(&pl, 0, sizeof pl);
  pthread_t *tid = NULL;
  pool_arg *args = NULL;
  int started = 0, mu_ok = 0, cv_ok = 0;
  rc_error merr;
  rc_error_clear(&merr);
  rc_status mstatus = RC_OK;
  void (*blas_set)(int) = NULL;
  int (*blas_get)(void) = NULL;
  int blas_before = 0;
  if (n == 0) {
    return RC_OK;
  }
  if ((uint64_t)nthreads > n) {
    nthreads = (int)n;
  }
  if (nthreads < 1) {
    nthreads = 1;
  }
  pl.n = n;
  pl.chunk = chunk > 0 ? chunk : 1;
  pl.fail_item = UINT64_MAX;
  pl.fn = fn;
  pl.done = done;
  pl.ctx = ctx;
  pl.running = 0;
  pl.one_lib_thread = 1; /* also on one worker: the same arithmetic for any T */
  if (pl.one_lib_thread) {
    blas_set = (void (*)(int))lib_function("openblas_set_num_threads");
    blas_get = (int (*)(void))lib_function("openblas_get_num_threads");
    if (blas_set != NULL && blas_get != NULL) {
      blas_before = blas_get();
      blas_set(1);
    }
  }
  if (pthread_mutex_init(&pl.mu, NULL) != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "pthread_mutex_init failed");
  }
  mu_ok = 1;
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  int cr = pthread_cond_init(&pl.cv, &ca);
  pthread_condattr_destroy(&ca);
  if (cr != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "pthread_cond_init failed");
  }
  cv_ok = 1;
  tid = rc_calloc((size_t)nthreads, sizeof *tid);
  args = rc_calloc((size_t)nthreads, sizeof *args);
  RC_CHECK_ALLOC(tid && args ? tid : NULL, (size_t)nthreads * (sizeof *tid + sizeof *args));
  for (int t = 0; t < nthreads; t++) {
    args[t].pl = &pl;
    args[t].thread = t;
    pthread_mutex_lock(&pl.mu);
    pl.running++;
    pthread_mutex_unlock(&pl.mu);
    int rc = pthread_create(&tid[t], NULL, pool_worker, &args[t]);
    if (rc != 0) {
      pthread_mutex_lock(&pl.mu);
      pl.running--;
      pl.abort = 1;
      pthread_mutex_unlock(&pl.mu);
      mstatus =
          rc_error_set(&merr, RC_ERR_LIBRARY, NULL, 0, "cannot start study thread %d of %d: %s",
                       t + 1, nthreads, strerror(rc));
      break;
    }
    started++;
  }
  pthread_mutex_lock(&pl.mu);
  while (pl.running > 0) {
    if (monitor == NULL || !(period > 0)) {
      pthread_cond_wait(&pl.cv, &pl.mu);
      continue;
    }
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    double t = (double)ts.tv_nsec * 1e-9 + period;
    ts.tv_sec += (time_t)t;
    ts.tv_nsec = (long)((t - floor(t)) * 1e9);
    int w = pthread_cond_timedwait(&pl.cv, &pl.mu, &ts);
    if (w == ETIMEDOUT && pl.running > 0 && mstatus == RC_OK) {
      if (snapshot != NULL) {
        snapshot(mctx);
      }
      pthread_mutex_unlock(&pl.mu);
      rc_error e;
      rc_error_clear(&e);
      int stop = monitor(mctx, 0, &e);
      pthread_mutex_lock(&pl.mu);
      if (stop) {
        pl.abort = 1;
        mstatus = e.status != RC_OK ? e.status : RC_ERR_INTERNAL;
        merr = e;
      }
    }
  }
  pthread_mutex_unlock(&pl.mu);
  for (int t = 0; t < started; t++) {
    pthread_join(tid[t], NULL);
  }
  if (monitor != NULL) {
    rc_error e;
    rc_error_clear(&e);
    if (snapshot != NULL) {
      snapshot(mctx); /* every worker has been joined: no lock needed */
    }
    monitor(mctx, 1, &e);
  }
  if (pl.fail_item != UINT64_MAX) {
    *err = pl.fail_err;
    status = pl.fail_status;
  } else if (mstatus != RC_OK) {
    *err = merr;
    status = mstatus;
  }
cleanup:
  if (blas_set != NULL && blas_get != NULL && blas_before > 0) {
    blas_set(blas_before);
  }
  if (cv_ok) {
    pthread_cond_destroy(&pl.cv);
  }
  if (mu_ok) {
    pthread_mutex_destroy(&pl.mu);
  }
  rc_free(tid);
  rc_free(args);
  return status;
}

/* ------------------------------------------------------------ checkpoints */

typedef struct ckpt_writer {
  FILE *fp;
  uint64_t h;
} ckpt_writer;

static void ck_put(ckpt_writer *w, const void *data, size_t n) {
  w->h = rc_study_fnv1a(w->h, data, n);
  fwrite(data, 1, n, w->fp);
}

static void ck_u64(ckpt_writer *w, uint64_t v) {
  ck_put(w, &v, sizeof v);
}

/* The done flags may be a snapshot (flags, ndone) of a running block. */
static rc_status save_impl(const rc_study_block *b, const unsigned char *flags, uint64_t ndone,
                           const rc_study_problem *p, const rc_study_options *opt, const char *path,
                           rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of = {0};
  RC_TRY(rc_outfile_open(&of, path, err));
  ckpt_writer w = {of.fp, RC_STUDY_FNV_OFFSET};
  const char *spath = p->file->file ? p->file->file : "";
  size_t slen = strlen(spath);
  ck_put(&w, CKPT_MAGIC, 8);
  ck_u64(&w, CKPT_ORDER);
  uint64_t fields[CKPT_NFIELD] = {CKPT_VERSION,
                                  p->file->hash,
                                  p->scene_hash,
                                  p->options_hash,
                                  p->seed,
                                  p->nsample,
                                  (uint64_t)p->mode,
                                  (uint64_t)(p->sobol != 0),
                                  b->nparam,
                                  b->noutput,
                                  b->rows,
                                  b->vrows,
                                  (uint64_t)opt->rank,
                                  (uint64_t)opt->nranks,
                                  b->lo,
                                  b->hi,
                                  ndone,
                                  slen};
  for (int i = 0; i < CKPT_NFIELD; i++) {
    ck_u64(&w, fields[i]);
  }
  ck_put(&w, spath, slen);
  size_t n = (size_t)(b->hi - b->lo);
  ck_put(&w, flags, n);
  for (size_t k = 0; k < n; k++) {
    if (!flags[k]) {
      continue;
    }
    ck_put(&w, &b->attempt[k], sizeof b->attempt[k]);
    ck_put(&w, b->values + k * b->vrows * b->nparam, b->vrows * b->nparam * sizeof(double));
    ck_put(&w, b->outputs + k * b->rows * b->noutput, b->rows * b->noutput * sizeof(double));
  }
  uint64_t h = w.h;
  fwrite(&h, sizeof h, 1, of.fp);
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  if (status != RC_OK) {
    rc_outfile_abort(&of);
  }
  return status;
}

rc_status rc_study_block_save(const rc_study_block *b, const rc_study_problem *p,
                              const rc_study_options *opt, const char *path, rc_error *err) {
  return save_impl(b, b->done, b->ndone, p, opt, path, err);
}

typedef struct ckpt_reader {
  const unsigned char *data;
  size_t size, pos;
} ckpt_reader;

static int ck_get(ckpt_reader *r, void *out, size_t n) {
  if (r->size - r->pos < n) {
    return 0;
  }
  memcpy(out, r->data + r->pos, n);
  r->pos += n;
  return 1;
}

rc_status rc_study_block_load(rc_study_block *b, const rc_study_problem *p,
                              const rc_study_options *opt, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  char *data = NULL;
  size_t size = 0;
  RC_TRY(rc_read_file(&data, &size, path, err));
  ckpt_reader r = {(const unsigned char *)data, size, 0};
  char magic[8];
  uint64_t order = 0, f[CKPT_NFIELD];
  if (!ck_get(&r, magic, 8) || memcmp(magic, CKPT_MAGIC, 8) != 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "not a recoil study checkpoint (no RCSTCKP1 header)");
  }
  if (!ck_get(&r, &order, 8) || order != CKPT_ORDER) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint written on a machine of another byte order (or corrupt)");
  }
  for (int i = 0; i < CKPT_NFIELD; i++) {
    if (!ck_get(&r, &f[i], 8)) {
      RC_FAIL(RC_ERR_INPUT, path, 0, "truncated checkpoint (%zu bytes)", size);
    }
  }
  uint64_t stored = 0;
  memcpy(&stored, data + size - 8, 8); /* size > 8: the fields were read */
  if (rc_study_fnv1a(RC_STUDY_FNV_OFFSET, data, size - 8) != stored) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "truncated or corrupt checkpoint (%zu bytes; hash mismatch)",
            size);
  }
  if (f[0] != CKPT_VERSION) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "checkpoint format version %llu, this recoil reads %llu",
            (unsigned long long)f[0], (unsigned long long)CKPT_VERSION);
  }
  uint64_t slen = f[17];
  if (slen > 65536 || r.size - r.pos < slen) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "truncated or corrupt checkpoint (study path length %llu)",
            (unsigned long long)slen);
  }
  char spath[65537];
  memcpy(spath, r.data + r.pos, (size_t)slen);
  spath[slen] = '\0';
  r.pos += (size_t)slen;
  if (f[1] != p->file->hash) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of another study: written for %s (hash %016llx), this is %s "
            "(hash %016llx)",
            spath, (unsigned long long)f[1], p->file->file, (unsigned long long)p->file->hash);
  }
  if (f[2] != p->scene_hash) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of another scene: the scene file changed since it was written (hash "
            "%016llx, now %016llx)",
            (unsigned long long)f[2], (unsigned long long)p->scene_hash);
  }
  if (f[3] != p->options_hash) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint written with other options (rays, ray seed, bounces, outputs, ...): "
            "resume with the options of the interrupted run");
  }
  if (f[4] != p->seed) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "checkpoint of seed %llu, this run has seed %llu",
            (unsigned long long)f[4], (unsigned long long)p->seed);
  }
  if (f[5] != p->nsample) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "checkpoint of %llu samples, this run has %llu",
            (unsigned long long)f[5], (unsigned long long)p->nsample);
  }
  if (f[6] != (uint64_t)p->mode || f[7] != (uint64_t)(p->sobol != 0)) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of another mode (mode %llu, sobol %llu; this run: mode %d, sobol %d)",
            (unsigned long long)f[6], (unsigned long long)f[7], (int)p->mode, p->sobol != 0);
  }
  if (f[8] != b->nparam || f[9] != b->noutput || f[10] != b->rows || f[11] != b->vrows) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of %llu parameters and %llu outputs, this run has %zu and %zu",
            (unsigned long long)f[8], (unsigned long long)f[9], b->nparam, b->noutput);
  }
  if (f[13] != (uint64_t)opt->nranks || f[12] != (uint64_t)opt->rank || f[14] != b->lo ||
      f[15] != b->hi) {
    char how[64] = "without mpirun";
    if (f[13] > 1) {
      snprintf(how, sizeof how, "under mpirun -n %llu", (unsigned long long)f[13]);
    }
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint written by process %llu of %llu (samples [%llu, %llu)); this is process "
            "%d of %d (samples [%llu, %llu)): resume it %s",
            (unsigned long long)f[12] + 1, (unsigned long long)f[13], (unsigned long long)f[14],
            (unsigned long long)f[15], opt->rank + 1, opt->nranks, (unsigned long long)b->lo,
            (unsigned long long)b->hi, how);
  }
  size_t n = (size_t)(b->hi - b->lo);
  size_t per = sizeof(uint32_t) + (b->vrows * b->nparam + b->rows * b->noutput) * sizeof(double);
  if (f[16] > n || r.size - r.pos < n + 8 || (r.size - r.pos - n - 8) != f[16] * per) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "truncated or corrupt checkpoint (%zu bytes for %llu samples)",
            size, (unsigned long long)f[16]);
  }
  const unsigned char *flags = r.data + r.pos;
  r.pos += n;
  uint64_t count = 0;
  for (size_t k = 0; k < n; k++) {
    count += flags[k] != 0;
  }
  if (count != f[16]) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "corrupt checkpoint (%llu done flags, header says %llu)",
            (unsigned long long)count, (unsigned long long)f[16]);
  }
  for (size_t k = 0; k < n; k++) {
    b->done[k] = 0;
  }
  b->ndone = 0;
  for (size_t k = 0; k < n; k++) {
    if (!flags[k]) {
      continue;
    }
    ck_get(&r, &b->attempt[k], sizeof b->attempt[k]);
    ck_get(&r, b->values + k * b->vrows * b->nparam, b->vrows * b->nparam * sizeof(double));
    ck_get(&r, b->outputs + k * b->rows * b->noutput, b->rows * b->noutput * sizeof(double));
    b->done[k] = 1;
    b->ndone++;
  }
  b->nresumed = b->ndone;
cleanup:
  rc_free(data);
  return status;
}

/* ------------------------------------------------------------ the run */

typedef struct run_ctx {
  rc_study_block *b;
  const rc_study_problem *p;
  const rc_study_options *opt;
  uint64_t *pending; /* block-relative indices of the groups to do, ascending */
  size_t *partner;
  double *work; /* per thread: 3 rows of nparam (A, B, a row) */
  rc_study_eval **ev;
  /* monitor */
  uint64_t ndone_start, snap_ndone;
  double t_start, t_ckpt, t_progress;
  unsigned char *snapshot;
  int progress_drawn;
} run_ctx;

static rc_status draw_item(void *vctx, int thread, uint64_t item, rc_error *err) {
  run_ctx *c = vctx;
  rc_study_block *b = c->b;
  const rc_study_problem *p = c->p;
  size_t d = b->nparam;
  double *A = c->work + (size_t)thread * 3 * d, *B = A + d, *x = B + d;
  uint64_t kb = c->pending[item], k = b->lo + kb;
  uint32_t maxa = c->opt->max_attempts > 0 ? c->opt->max_attempts : 1;
  rc_error e;
  char lab[64];
  for (uint32_t a = 0; a < maxa; a++) {
    rc_sampler_draw(p->sampler, 0, k, a, A);
    if (p->sobol) {
      rc_sampler_draw(p->sampler, 1, k, a, B);
    }
    rc_status st = RC_OK;
    size_t r = 0;
    for (r = 0; r < b->rows && st == RC_OK; r++) {
      group_row(d, A, B, r, x);
      rc_error_clear(&e);
      st = check_row(p, c->partner, x, &e);
    }
    if (st == RC_OK) {
      b->attempt[kb] = a;
      memcpy(b->values + kb * b->vrows * d, A, d * sizeof *A);
      if (p->sobol) {
        memcpy(b->values + (kb * b->vrows + 1) * d, B, d * sizeof *B);
      }
      return RC_OK;
    }
    if (p->file->invalid == RC_STUDY_INVALID_ERROR) {
      *err = e;
      prefix_error(err, "sample %llu%s (invalid=\"error\"; invalid=\"reject\" redraws it)",
                   (unsigned long long)k, row_label(b->rows, r - 1, lab, sizeof lab));
      return e.status;
    }
    if (a + 1 == maxa) {
      *err = e;
      prefix_error(err,
                   "sample %llu: all %u draws rejected (the distributions put too little "
                   "probability on physical values); the last one%s",
                   (unsigned long long)k, maxa, row_label(b->rows, r - 1, lab, sizeof lab));
      return e.status;
    }
  }
  return RC_OK;
}

static rc_status eval_item(void *vctx, int thread, uint64_t item, rc_error *err) {
  run_ctx *c = vctx;
  rc_study_block *b = c->b;
  size_t d = b->nparam;
  double *x = c->work + (size_t)thread * 3 * d;
  uint64_t kb = c->pending[item];
  const double *A = b->values + kb * b->vrows * d, *B = b->vrows > 1 ? A + d : A;
  char lab[64];
  for (size_t r = 0; r < b->rows; r++) {
    group_row(d, A, B, r, x);
    rc_status st =
        rc_study_eval_run(c->ev[thread], x, b->outputs + (kb * b->rows + r) * b->noutput, err);
    if (st != RC_OK) {
      prefix_error(err, "sample %llu%s", (unsigned long long)(b->lo + kb),
                   row_label(b->rows, r, lab, sizeof lab));
      return st;
    }
  }
  return RC_OK;
}

static void eval_done(void *vctx, uint64_t item) {
  run_ctx *c = vctx;
  c->b->done[c->pending[item]] = 1;
  c->b->ndone++;
}

/* Under the pool's mutex: copy the done flags and count for the monitor. */
static void run_snapshot(void *vctx) {
  run_ctx *c = vctx;
  memcpy(c->snapshot, c->b->done, (size_t)(c->b->hi - c->b->lo));
  c->snap_ndone = c->b->ndone;
}

/* The calling thread, every period (no lock held): the progress bar and
 * the periodic checkpoint, from the snapshot. Nonzero: stop the run. */
static int run_monitor(void *vctx, int final, rc_error *err) {
  run_ctx *c = vctx;
  rc_study_block *b = c->b;
  const rc_study_options *opt = c->opt;
  double t = now_s();
  size_t n = (size_t)(b->hi - b->lo);
  uint64_t ndone = c->snap_ndone;
  int stop = 0;
  if (!final && opt->checkpoint != NULL && opt->checkpoint_interval > 0 &&
      t - c->t_ckpt >= opt->checkpoint_interval) {
    rc_status st = save_impl(b, c->snapshot, ndone, c->p, opt, opt->checkpoint, err);
    c->t_ckpt = now_s();
    if (st != RC_OK) {
      stop = 1;
    }
  }
  if (opt->progress && (final || t - c->t_progress >= opt->progress_period * 0.999)) {
    c->t_progress = t;
    double el = t - c->t_start, got = (double)(ndone - c->ndone_start);
    double rate = el > 0 ? got / el : 0.0;
    double left = (double)(n - ndone);
    char eta[32], bar[33];
    rc_progress_fmt_time(eta, sizeof eta, rate > 0 ? left / rate : (double)NAN);
    rc_progress_bar(bar, n > 0 ? (double)ndone / (double)n : 1.0);
    char who[48] = "";
    if (opt->nranks > 1) {
      snprintf(who, sizeof who, " (process %d of %d)", opt->rank + 1, opt->nranks);
    }
    fprintf(stderr, "\rstudy%s [%s] %llu/%llu samples %5.1f %%  %.3g/s  ETA %s\033[K", who, bar,
            (unsigned long long)ndone, (unsigned long long)n,
            n > 0 ? 100.0 * (double)ndone / (double)n : 100.0, rate, eta);
    if (final) {
      fprintf(stderr, "\n");
    }
    fflush(stderr);
    c->progress_drawn = 1;
  }
  return stop;
}

rc_status rc_study_block_run(rc_study_block *b, const rc_study_problem *p,
                             const rc_study_options *opt, rc_error *err) {
  rc_status status = RC_OK;
  run_ctx c;
  memset(&c, 0, sizeof c);
  c.b = b;
  c.p = p;
  c.opt = opt;
  size_t n = (size_t)(b->hi - b->lo), d = b->nparam, npend = 0;
  int T = opt->threads > 0 ? opt->threads : rc_study_default_threads(1);
  double t0 = now_s();
  c.pending = rc_malloc((n > 0 ? n : 1) * sizeof *c.pending);
  c.partner = rc_malloc((d > 0 ? d : 1) * sizeof *c.partner);
  c.work = rc_malloc((size_t)T * 3 * (d > 0 ? d : 1) * sizeof *c.work);
  c.snapshot = rc_malloc(n > 0 ? n : 1);
  RC_CHECK_ALLOC(c.pending && c.partner && c.work && c.snapshot ? c.work : NULL,
                 n * 9 + (size_t)T * 24 * d);
  for (size_t k = 0; k < n; k++) {
    if (!b->done[k]) {
      c.pending[npend++] = k;
    }
  }
  if (npend == 0) {
    b->seconds = 0.0;
    goto cleanup;
  }
  if ((uint64_t)T > npend) {
    T = (int)npend;
  }
  uint64_t chunk = opt->chunk;
  if (chunk == 0) {
    chunk = npend / (16 * (uint64_t)T);
    chunk = chunk < 1 ? 1 : chunk > 256 ? 256 : chunk;
  }
  find_partners(p, c.partner);
  /* 1. draw and check every pending group (no evaluation) */
  RC_TRY(pool_run(npend, T, chunk * 16, draw_item, NULL, &c, NULL, NULL, NULL, 0.0, err));
  /* 2. evaluate */
  c.ev = rc_calloc((size_t)T, sizeof *c.ev);
  RC_CHECK_ALLOC(c.ev, (size_t)T * sizeof *c.ev);
  for (int t = 0; t < T; t++) {
    RC_TRY(rc_study_eval_create(&c.ev[t], p->setup, err));
  }
  c.ndone_start = b->ndone;
  c.t_start = c.t_ckpt = now_s();
  c.t_progress = c.t_start - 1e9;
  int want_monitor = opt->progress || (opt->checkpoint != NULL && opt->checkpoint_interval > 0);
  double period = opt->progress_period > 0 ? opt->progress_period : 0.2;
  if (opt->checkpoint != NULL && opt->checkpoint_interval > 0 &&
      opt->checkpoint_interval < period) {
    period = opt->checkpoint_interval;
  }
  RC_TRY(pool_run(npend, T, chunk, eval_item, eval_done, &c, run_snapshot,
                  want_monitor ? run_monitor : NULL, &c, period, err));
cleanup:
  b->seconds = now_s() - t0;
  if (c.ev != NULL) {
    for (int t = 0; t < T; t++) {
      rc_study_eval_destroy(&c.ev[t]);
    }
  }
  rc_free(c.ev);
  rc_free(c.pending);
  rc_free(c.partner);
  rc_free(c.work);
  rc_free(c.snapshot);
  return status;
}

/* ------------------------------------------------------------ statistics */

rc_status rc_study_summarize(const rc_study_block *b, const rc_study_problem *p, rc_summary *out,
                             rc_error *err) {
  rc_status status = RC_OK;
  size_t n = (size_t)(b->hi - b->lo);
  double *x = rc_malloc((n > 0 ? n : 1) * sizeof *x);
  RC_CHECK_ALLOC(x, n * sizeof *x);
  for (size_t o = 0; o < b->noutput; o++) {
    rc_study_column(b, 0, o, x);
    status = rc_summary_compute(&out[o], x, n, err);
    if (status != RC_OK) {
      prefix_error(err, "output %s", rc_study_setup_output_name(p->setup, o));
      goto cleanup;
    }
  }
cleanup:
  rc_free(x);
  return status;
}

rc_status rc_study_sobol(const rc_study_block *b, double *S1, double *ST, double *S1_err,
                         double *ST_err, int *constant, rc_error *err) {
  rc_status status = RC_OK;
  size_t n = (size_t)(b->hi - b->lo), d = b->nparam;
  double *fA = NULL, *fB = NULL, *fAB = NULL;
  if (b->rows != d + 2 || b->vrows != 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "Sobol' indices need a study run with --sobol");
  }
  if (n < 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "Sobol' indices need at least 2 samples, got %zu", n);
  }
  fA = rc_malloc(n * sizeof *fA);
  fB = rc_malloc(n * sizeof *fB);
  fAB = rc_malloc(n * d * sizeof *fAB);
  RC_CHECK_ALLOC(fA && fB && fAB ? fA : NULL, n * (d + 2) * sizeof(double));
  for (size_t o = 0; o < b->noutput; o++) {
    rc_study_column(b, 0, o, fA);
    rc_study_column(b, 1, o, fB);
    int same = 1;
    for (size_t k = 0; k < n && same; k++) {
      same = fA[k] == fA[0] && fB[k] == fA[0];
    }
    constant[o] = same;
    if (same) {
      for (size_t i = 0; i < d; i++) {
        S1[o * d + i] = ST[o * d + i] = S1_err[o * d + i] = ST_err[o * d + i] = NAN;
      }
      continue;
    }
    for (size_t i = 0; i < d; i++) {
      rc_study_column(b, 2 + i, o, fAB + i * n);
    }
    RC_TRY(rc_sobol_indices(S1 + o * d, ST + o * d, S1_err + o * d, ST_err + o * d, fA, fB, fAB, n,
                            d, err));
  }
cleanup:
  rc_free(fA);
  rc_free(fB);
  rc_free(fAB);
  return status;
}

size_t rc_study_convergence(const double *x, size_t n, size_t npoint, size_t *count, double *mean,
                            double *std, double *merr) {
  if (n < 2 || npoint < 2) {
    return 0;
  }
  size_t j = 0, next = 2;
  double m = 0.0, m2 = 0.0, ln = log((double)n / 2.0);
  for (size_t k = 1; k <= n; k++) {
    double delta = x[k - 1] - m;
    m += delta / (double)k;
    m2 += delta * (x[k - 1] - m);
    if (k == next || k == n) {
      double s = sqrt(m2 / (double)(k - 1));
      count[j] = k;
      mean[j] = m;
      std[j] = s;
      merr[j] = s / sqrt((double)k);
      j++;
      if (k == n || j == npoint) {
        break;
      }
      /* the next point: 2 (n / 2)^(j / (npoint - 1)), at least k + 1 */
      double t = 2.0 * exp(ln * (double)j / (double)(npoint - 1));
      size_t nx = (size_t)llround(t);
      next = nx > k ? nx : k + 1;
      if (next > n) {
        next = n;
      }
    }
  }
  return j;
}

/* ------------------------------------------------------------ tornado */

typedef struct rows_ctx {
  const double *rows; /* nrow x d */
  double *out;        /* nrow x noutput */
  size_t d, noutput;
  int exact;
  rc_study_eval **ev;
} rows_ctx;

static rc_status rows_item(void *vctx, int thread, uint64_t item, rc_error *err) {
  rows_ctx *c = vctx;
  const double *x = c->rows + item * c->d;
  double *y = c->out + item * c->noutput;
  return c->exact ? rc_study_eval_run_exact(c->ev[thread], x, y, err)
                  : rc_study_eval_run(c->ev[thread], x, y, err);
}

rc_status rc_study_evaluate_rows(const rc_study_setup *setup, const double *rows, size_t nrow,
                                 size_t d, int threads, int exact, double *out, rc_error *err) {
  rc_status status = RC_OK;
  int T = threads > 0 ? threads : 1;
  if ((size_t)T > nrow) {
    T = nrow > 0 ? (int)nrow : 1;
  }
  rc_study_eval **ev = rc_calloc((size_t)T, sizeof *ev);
  RC_CHECK_ALLOC(ev, (size_t)T * sizeof *ev);
  for (int t = 0; t < T; t++) {
    RC_TRY(rc_study_eval_create(&ev[t], setup, err));
  }
  rows_ctx c = {rows, out, d, rc_study_setup_noutput(setup), exact, ev};
  RC_TRY(pool_run(nrow, T, 1, rows_item, NULL, &c, NULL, NULL, NULL, 0.0, err));
cleanup:
  if (ev != NULL) {
    for (int t = 0; t < T; t++) {
      rc_study_eval_destroy(&ev[t]);
    }
  }
  rc_free(ev);
  return status;
}

typedef struct tornado_ctx {
  const rc_study_problem *p;
  const double *rows; /* (2d + 1) x d */
  double *out;        /* (2d + 1) x noutput */
  size_t noutput;
  rc_study_eval **ev;
} tornado_ctx;

static rc_status tornado_item(void *vctx, int thread, uint64_t item, rc_error *err) {
  tornado_ctx *c = vctx;
  size_t d = c->p->file->nparam;
  rc_status st =
      rc_study_eval_run(c->ev[thread], c->rows + item * d, c->out + item * c->noutput, err);
  if (st != RC_OK) {
    prefix_error(err, "tornado row %llu", (unsigned long long)item);
  }
  return st;
}

rc_status rc_study_tornado(const rc_study_problem *p, int threads, double q_lo, double q_hi,
                           double *base, double *x_lo, double *x_hi, double *f_lo, double *f_hi,
                           rc_error *err) {
  rc_status status = RC_OK;
  size_t d = p->file->nparam, no = rc_study_setup_noutput(p->setup), nrow = 2 * d + 1;
  double *rows = NULL, *out = NULL;
  size_t *partner = NULL;
  rc_study_eval **ev = NULL;
  int T = threads > 0 ? threads : rc_study_default_threads(1);
  if ((size_t)T > nrow) {
    T = (int)nrow;
  }
  if (!(q_lo > 0.0 && q_lo < q_hi && q_hi < 1.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "tornado quantiles %g and %g: need 0 < low < high < 1", q_lo,
            q_hi);
  }
  rows = rc_malloc(nrow * d * sizeof *rows);
  out = rc_malloc(nrow * (no > 0 ? no : 1) * sizeof *out);
  partner = rc_malloc(d * sizeof *partner);
  ev = rc_calloc((size_t)T, sizeof *ev);
  RC_CHECK_ALLOC(rows && out && partner && ev ? rows : NULL, nrow * (d + no) * sizeof(double));
  find_partners(p, partner);
  for (size_t i = 0; i < d; i++) {
    const rc_dist *di = &p->file->params[i].dist;
    rows[i] = rc_dist_quantile(di, 0.5);
    x_lo[i] = rc_dist_quantile(di, q_lo);
    x_hi[i] = rc_dist_quantile(di, q_hi);
  }
  for (size_t r = 1; r < nrow; r++) {
    memcpy(rows + r * d, rows, d * sizeof *rows);
    size_t i = (r - 1) / 2;
    rows[r * d + i] = (r - 1) % 2 == 0 ? x_lo[i] : x_hi[i];
  }
  for (size_t r = 0; r < nrow; r++) {
    status = check_row(p, partner, rows + r * d, err);
    if (status != RC_OK) {
      if (r == 0) {
        prefix_error(err, "tornado: the medians");
      } else {
        prefix_error(err, "tornado: parameter %zu at its %g quantile", (r - 1) / 2 + 1,
                     (r - 1) % 2 == 0 ? q_lo : q_hi);
      }
      goto cleanup;
    }
  }
  for (int t = 0; t < T; t++) {
    RC_TRY(rc_study_eval_create(&ev[t], p->setup, err));
  }
  tornado_ctx c = {p, rows, out, no, ev};
  RC_TRY(pool_run(nrow, T, 1, tornado_item, NULL, &c, NULL, NULL, NULL, 0.0, err));
  memcpy(base, out, no * sizeof *out);
  for (size_t i = 0; i < d; i++) {
    memcpy(f_lo + i * no, out + (1 + 2 * i) * no, no * sizeof *out);
    memcpy(f_hi + i * no, out + (2 + 2 * i) * no, no * sizeof *out);
  }
cleanup:
  if (ev != NULL) {
    for (int t = 0; t < T; t++) {
      rc_study_eval_destroy(&ev[t]);
    }
  }
  rc_free(ev);
  rc_free(rows);
  rc_free(out);
  rc_free(partner);
  return status;
}
