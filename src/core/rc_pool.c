/*
 * rc_pool.c -- threads for rc_pool_run (see rc_pool.h): one pthread a
 * worker; the caller waits on a condition variable, waking every period_s
 * seconds for its tick.
 */
#include "rc_pool.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "rc_alloc.h"

typedef struct pool_state {
  pthread_mutex_t mu;
  pthread_cond_t cv;
  int running;
  rc_pool_work work;
  void *ctx;
} pool_state;

typedef struct pool_arg {
  pool_state *st;
  int w;
} pool_arg;

static void *pool_main(void *p) {
  pool_arg *a = p;
  a->st->work(a->st->ctx, a->w);
  pthread_mutex_lock(&a->st->mu);
  a->st->running--;
  pthread_cond_signal(&a->st->cv);
  pthread_mutex_unlock(&a->st->mu);
  return NULL;
}

int rc_pool_threads(int threads) {
  if (threads > 0) {
    return threads;
  }
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 && n < 1 << 20 ? (int)n : 1;
}

rc_status rc_pool_run(int *started, int nworkers, rc_pool_work work, void *ctx, double period_s,
                      rc_pool_tick tick, void *tick_ctx, rc_error *err) {
  rc_status status = RC_OK;
  pool_state st;
  int mu_ok = 0, cv_ok = 0, nstart = 0;
  pthread_t *tid = NULL;
  pool_arg *args = NULL;
  pthread_condattr_t ca;
  int ca_ok = 0;
  if (started != NULL) {
    *started = 0;
  }
  if (nworkers < 1) {
    nworkers = 1;
  }
  memset(&st, 0, sizeof st);
  st.work = work;
  st.ctx = ctx;
  tid = rc_calloc((size_t)nworkers, sizeof *tid);
  RC_CHECK_ALLOC(tid, (size_t)nworkers * sizeof *tid);
  args = rc_calloc((size_t)nworkers, sizeof *args);
  RC_CHECK_ALLOC(args, (size_t)nworkers * sizeof *args);
  if (pthread_mutex_init(&st.mu, NULL) != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "pthread_mutex_init failed");
  }
  mu_ok = 1;
  ca_ok = pthread_condattr_init(&ca) == 0;
  if (ca_ok) {
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  }
  if (pthread_cond_init(&st.cv, ca_ok ? &ca : NULL) != 0) {
    RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "pthread_cond_init failed");
  }
  cv_ok = 1;
  pthread_mutex_lock(&st.mu);
  for (int w = 0; w < nworkers; w++) {
    args[w].st = &st;
    args[w].w = w;
    st.running++;
    int rc = pthread_create(&tid[w], NULL, pool_main, &args[w]);
    if (rc != 0) {
      st.running--;
      if (nstart == 0) {
        pthread_mutex_unlock(&st.mu);
        RC_FAIL(RC_ERR_LIBRARY, NULL, 0, "cannot start a thread (1 of %d): %s", nworkers,
                strerror(rc));
      }
      break;
    }
    nstart++;
  }
  while (st.running > 0) {
    if (tick == NULL || !(period_s > 0.0)) {
      pthread_cond_wait(&st.cv, &st.mu);
      continue;
    }
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    double t = (double)ts.tv_nsec * 1e-9 + period_s;
    ts.tv_sec += (time_t)floor(t);
    ts.tv_nsec = (long)((t - floor(t)) * 1e9);
    if (pthread_cond_timedwait(&st.cv, &st.mu, &ts) == ETIMEDOUT && st.running > 0) {
      pthread_mutex_unlock(&st.mu);
      tick(tick_ctx);
      pthread_mutex_lock(&st.mu);
    }
  }
  pthread_mutex_unlock(&st.mu);
  for (int w = 0; w < nstart; w++) {
    pthread_join(tid[w], NULL);
  }
  if (started != NULL) {
    *started = nstart;
  }
cleanup:
  if (cv_ok) {
    pthread_cond_destroy(&st.cv);
  }
  if (ca_ok) {
    pthread_condattr_destroy(&ca);
  }
  if (mu_ok) {
    pthread_mutex_destroy(&st.mu);
  }
  rc_free(args);
  rc_free(tid);
  return status;
}
