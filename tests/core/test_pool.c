/*
 * test_pool.c -- the thread pool of src/core/rc_pool.h.
 *
 *   - every item is claimed exactly once, for 1 to 8 workers;
 *   - a result combined in item order is bit-identical for any worker
 *     count (a floating-point sum whose value depends on the order);
 *   - a worker that cannot be started (pthread_create interposed below,
 *     failing from its n-th call on) leaves the work to those that ran:
 *     RC_OK, *started the count that ran, every item done; when not one
 *     starts, RC_ERR_LIBRARY with nothing run;
 *   - the caller's tick runs while the workers do;
 *   - an allocation failure in the pool is RC_ERR_NOMEM;
 *   - rc_pool_threads: a positive request as is, 0 the processors (>= 1).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/rc_alloc.h"
#include "core/rc_pool.h"
#include "rc_test.h"

/* --- pthread_create interposed: calls number fail_from and later fail */
static atomic_int ncreate, fail_from;

int pthread_create(pthread_t *t, const pthread_attr_t *attr, void *(*fn)(void *), void *arg) {
  typedef int (*create_fn)(pthread_t *, const pthread_attr_t *, void *(*)(void *), void *);
  static create_fn real = NULL;
  if (real == NULL) {
    *(void **)&real = dlsym(RTLD_NEXT, "pthread_create");
  }
  int n = atomic_fetch_add(&ncreate, 1) + 1;
  int from = atomic_load(&fail_from);
  if ((from > 0 && n >= from) || real == NULL) {
    return EAGAIN;
  }
  return real(t, attr, fn, arg);
}

#define NITEM 2000

typedef struct work_ctx {
  atomic_size_t next;
  atomic_int claimed[NITEM];
  double value[NITEM];
  atomic_int workers_seen;
  int slow; /* 1: sleep a little per item (the tick test) */
} work_ctx;

static void work(void *vctx, int w) {
  work_ctx *c = vctx;
  (void)w;
  atomic_fetch_add(&c->workers_seen, 1);
  for (size_t i; (i = rc_pool_claim(&c->next)) < NITEM;) {
    atomic_fetch_add(&c->claimed[i], 1);
    /* a value per item: 1/(i+1) times a scale that spans magnitudes */
    c->value[i] = (1.0 / (double)(i + 1)) * (i % 7 == 0 ? 1e16 : 1.0);
    if (c->slow) {
      struct timespec ts = {0, 200000};
      nanosleep(&ts, NULL);
    }
  }
}

static void reset(work_ctx *c) {
  memset(c, 0, sizeof *c);
  atomic_init(&c->next, 0);
}

/* The sum in item order (order-dependent in floating point). */
static double ordered_sum(const work_ctx *c) {
  double s = 0.0;
  for (size_t i = 0; i < NITEM; i++) {
    s += c->value[i];
  }
  return s;
}

static int all_once(work_ctx *c) {
  for (size_t i = 0; i < NITEM; i++) {
    if (atomic_load(&c->claimed[i]) != 1) {
      return 0;
    }
  }
  return 1;
}

static void test_thread_counts(void) {
  static work_ctx c;
  double ref = 0.0;
  for (int nw = 1; nw <= 8; nw++) {
    reset(&c);
    rc_error err;
    rc_error_clear(&err);
    int started = -1;
    rc_status st = rc_pool_run(&started, nw, work, &c, 0.0, NULL, NULL, &err);
    RC_CHECK(st == RC_OK && started == nw, "%d workers: status %d, started %d", nw, st, started);
    RC_CHECK(all_once(&c), "%d workers: every item claimed exactly once", nw);
    double s = ordered_sum(&c);
    if (nw == 1) {
      ref = s;
    }
    RC_CHECK(memcmp(&s, &ref, sizeof s) == 0, "%d workers: sum %.17g, 1 worker %.17g", nw, s, ref);
  }
  reset(&c);
  int started = -1;
  RC_CHECK(rc_pool_run(&started, 0, work, &c, 0.0, NULL, NULL, NULL) == RC_OK && started == 1 &&
               all_once(&c),
           "0 workers asked: one runs (started %d)", started);
}

static void test_start_failure(void) {
  static work_ctx c;
  for (int from = 2; from <= 4; from++) {
    reset(&c);
    atomic_store(&ncreate, 0);
    atomic_store(&fail_from, from);
    rc_error err;
    rc_error_clear(&err);
    int started = -1;
    rc_status st = rc_pool_run(&started, 4, work, &c, 0.0, NULL, NULL, &err);
    atomic_store(&fail_from, 0);
    RC_CHECK(st == RC_OK && started == from - 1 && atomic_load(&c.workers_seen) == from - 1,
             "thread %d of 4 cannot start: status %d, started %d, ran %d", from, st, started,
             atomic_load(&c.workers_seen));
    RC_CHECK(all_once(&c), "thread %d of 4 cannot start: every item done once", from);
  }
  reset(&c);
  atomic_store(&ncreate, 0);
  atomic_store(&fail_from, 1);
  rc_error err;
  rc_error_clear(&err);
  int started = -1;
  rc_status st = rc_pool_run(&started, 3, work, &c, 0.0, NULL, NULL, &err);
  atomic_store(&fail_from, 0);
  RC_CHECK(st == RC_ERR_LIBRARY && err.status == RC_ERR_LIBRARY && started == 0 &&
               atomic_load(&c.next) == 0 && strstr(err.message, "cannot start a thread") != NULL,
           "no thread starts: status %d, started %d, message '%s'", st, started, err.message);
}

static void tick(void *vn) {
  atomic_fetch_add((atomic_int *)vn, 1);
}

static void test_tick(void) {
  static work_ctx c;
  reset(&c);
  c.slow = 1; /* 2000 x 0.2 ms on 2 workers: about 0.2 s */
  atomic_int nt;
  atomic_init(&nt, 0);
  RC_CHECK(rc_pool_run(NULL, 2, work, &c, 0.01, tick, &nt, NULL) == RC_OK && all_once(&c),
           "slow work with a tick: done");
  RC_CHECK(atomic_load(&nt) >= 2, "tick every 0.01 s ran %d times during ~0.2 s of work",
           atomic_load(&nt));
}

static void *fail_all(void *ud, void *ptr, size_t nsize) {
  (void)ud;
  if (nsize == 0) {
    free(ptr);
  }
  return NULL;
}

static void test_nomem(void) {
  static work_ctx c;
  reset(&c);
  rc_error err;
  rc_error_clear(&err);
  rc_alloc_set(fail_all, NULL);
  rc_status st = rc_pool_run(NULL, 2, work, &c, 0.0, NULL, NULL, &err);
  rc_alloc_set(NULL, NULL);
  RC_CHECK(st == RC_ERR_NOMEM && atomic_load(&c.next) == 0 &&
               strstr(err.message, "out of memory allocating 16 bytes") != NULL,
           "no memory: status %d, message '%s'", st, err.message);
}

int main(void) {
  RC_CHECK(rc_pool_threads(3) == 3 && rc_pool_threads(0) >= 1 && rc_pool_threads(-2) >= 1,
           "rc_pool_threads");
  test_thread_counts();
  test_start_failure();
  test_tick();
  test_nomem();
  return rc_test_summary("pool");
}
