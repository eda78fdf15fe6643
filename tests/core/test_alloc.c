/*
 * test_alloc.c -- the allocator hook of src/core/rc_alloc.h.
 *
 * A recording hook (every call logged: ptr, nsize) checks the contract:
 *   - rc_malloc, rc_calloc, rc_realloc and rc_free reach the hook, each with
 *     the Lua-style arguments (ptr NULL: allocate; nsize 0: free);
 *   - rc_calloc of a count whose product with the size overflows size_t
 *     fails (NULL) without asking the hook, with and without a hook;
 *   - rc_calloc returns zeroed memory even from a hook that does not zero;
 *   - rc_realloc(p, 0) frees p and returns NULL; rc_realloc(NULL, n) allocates;
 *   - a failing realloc returns NULL and leaves the block intact;
 *   - rc_free(NULL) does nothing (the hook is not called);
 *   - rc_malloc(0) asks the hook for at least one byte (a unique pointer);
 *   - rc_alloc_set(NULL, ...) restores libc's allocator;
 *   - rc_alloc_failed_bytes gives the size of the last failed request (the
 *     out-of-memory messages raised far from it), SIZE_MAX for an
 *     overflowing calloc.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/rc_alloc.h"
#include "rc_test.h"

typedef struct rec_call {
  void *ptr;
  size_t nsize;
  void *ret;
} rec_call;

typedef struct rec_state {
  rec_call calls[64];
  int ncall;
  int fail; /* 1: the next allocation or growth fails */
} rec_state;

static void *rec_alloc(void *ud, void *ptr, size_t nsize) {
  rec_state *s = ud;
  void *ret = NULL;
  if (nsize == 0) {
    free(ptr);
  } else if (s->fail) {
    s->fail = 0;
  } else {
    ret = realloc(ptr, nsize);
    if (ret != NULL && ptr == NULL) {
      memset(ret, 0xA5, nsize); /* not zeroed: rc_calloc must zero */
    }
  }
  if (s->ncall < 64) {
    s->calls[s->ncall++] = (rec_call){ptr, nsize, ret};
  }
  return ret;
}

static void test_hook_calls(void) {
  rec_state s = {0};
  rc_alloc_set(rec_alloc, &s);

  char *p = rc_malloc(10);
  RC_CHECK(p != NULL && s.ncall == 1 && s.calls[0].ptr == NULL && s.calls[0].nsize == 10,
           "rc_malloc(10): one hook call (NULL, 10), got %d calls", s.ncall);

  double *z = rc_calloc(7, sizeof *z);
  int zero = z != NULL;
  for (int i = 0; zero && i < 7; i++) {
    zero = z[i] == 0.0;
  }
  RC_CHECK(zero && s.ncall == 2 && s.calls[1].nsize == 7 * sizeof *z,
           "rc_calloc(7, 8): zeroed, hook asked for 56 bytes (got %zu)", s.calls[1].nsize);

  s.ncall = 0;
  void *big = rc_calloc(SIZE_MAX / 8 + 2, 8);
  RC_CHECK(big == NULL && s.ncall == 0, "calloc overflow: NULL without a hook call (%d calls)",
           s.ncall);
  big = rc_calloc(SIZE_MAX, SIZE_MAX);
  RC_CHECK(big == NULL && s.ncall == 0, "calloc SIZE_MAX x SIZE_MAX: NULL, no hook call");

  s.ncall = 0;
  memcpy(p, "recoil-ok", 10);
  s.fail = 1;
  char *q = rc_realloc(p, 1000);
  RC_CHECK(q == NULL && strcmp(p, "recoil-ok") == 0,
           "a failing realloc returns NULL and keeps the block");
  q = rc_realloc(p, 1000);
  RC_CHECK(q != NULL && strcmp(q, "recoil-ok") == 0 && s.calls[1].ptr == p &&
               s.calls[1].nsize == 1000,
           "realloc keeps the contents and passes (p, 1000) to the hook");

  s.ncall = 0;
  void *r = rc_realloc(q, 0);
  RC_CHECK(r == NULL && s.ncall == 1 && s.calls[0].ptr == q && s.calls[0].nsize == 0,
           "rc_realloc(p, 0): the hook frees p (one call (p, 0)), returns NULL");

  s.ncall = 0;
  r = rc_realloc(NULL, 0);
  RC_CHECK(r == NULL && s.ncall == 0, "rc_realloc(NULL, 0): NULL, no hook call");
  r = rc_realloc(NULL, 24);
  RC_CHECK(r != NULL && s.ncall == 1 && s.calls[0].ptr == NULL && s.calls[0].nsize == 24,
           "rc_realloc(NULL, 24) allocates");
  rc_free(r);

  s.ncall = 0;
  rc_free(NULL);
  RC_CHECK(s.ncall == 0, "rc_free(NULL): no hook call (%d)", s.ncall);

  void *m0 = rc_malloc(0);
  void *c0 = rc_calloc(0, 8);
  RC_CHECK(m0 != NULL && c0 != NULL && m0 != c0 && s.calls[0].nsize >= 1 && s.calls[1].nsize >= 1,
           "rc_malloc(0), rc_calloc(0, 8): unique pointers, at least one byte asked");
  rc_free(m0);
  rc_free(c0);

  s.ncall = 0;
  s.fail = 1;
  RC_CHECK(rc_malloc(100) == NULL && rc_calloc(3, 4) != NULL, "a failing hook gives NULL once");
  rc_free(s.calls[1].ret);
  rc_free(z);

  /* back to libc: the hook is no longer called */
  rc_alloc_set(NULL, &s);
  s.ncall = 0;
  void *d = rc_malloc(32);
  rc_free(d);
  void *e = rc_calloc(SIZE_MAX / 2, 4);
  RC_CHECK(d != NULL && e == NULL && s.ncall == 0,
           "default allocator: no hook call, calloc overflow NULL");
  void *f = rc_realloc(NULL, 16);
  RC_CHECK(f != NULL && rc_realloc(f, 0) == NULL, "default: rc_realloc(p, 0) frees, gives NULL");
  rc_free(NULL);
}

static void test_failed_bytes(void) {
  rec_state s = {0};
  rc_alloc_set(rec_alloc, &s);
  s.fail = 1;
  RC_CHECK(rc_malloc(1234) == NULL && rc_alloc_failed_bytes() == 1234,
           "failed malloc(1234): %zu bytes noted", rc_alloc_failed_bytes());
  s.fail = 1;
  RC_CHECK(rc_calloc(7, 3) == NULL && rc_alloc_failed_bytes() == 21,
           "failed calloc(7, 3): %zu bytes noted", rc_alloc_failed_bytes());
  char *p = rc_malloc(8);
  RC_CHECK(p != NULL && rc_alloc_failed_bytes() == 21, "a success leaves the last failure noted");
  s.fail = 1;
  RC_CHECK(rc_realloc(p, 4096) == NULL && rc_alloc_failed_bytes() == 4096,
           "failed realloc to 4096: %zu bytes noted", rc_alloc_failed_bytes());
  rc_free(p);
  RC_CHECK(rc_calloc(SIZE_MAX / 2, 4) == NULL && rc_alloc_failed_bytes() == SIZE_MAX,
           "overflowing calloc: SIZE_MAX noted (%zu)", rc_alloc_failed_bytes());
  rc_alloc_set(NULL, NULL);
}

int main(void) {
  test_hook_calls();
  test_failed_bytes();
  return rc_test_summary("alloc");
}
