/*
 * rc_alloc.c -- the allocator hook (see rc_alloc.h).  The default goes
 * straight to libc; an installed hook sees every request.
 */
#include "rc_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static rc_alloc_fn hook_fn = NULL;
static void *hook_ud = NULL;
/* bytes of the last request that failed on this thread (rc_alloc_failed_bytes) */
static _Thread_local size_t failed_bytes = 0;

size_t rc_alloc_failed_bytes(void) {
  return failed_bytes;
}

/* p, noting `bytes` as the failed request when p is NULL. */
static void *noted(void *p, size_t bytes) {
  if (p == NULL) {
    failed_bytes = bytes;
  }
  return p;
}

void rc_alloc_set(rc_alloc_fn fn, void *ud) {
  hook_fn = fn;
  hook_ud = fn ? ud : NULL;
}

void *rc_malloc(size_t n) {
  if (hook_fn == NULL) {
    return n > 0 ? noted(malloc(n), n) : malloc(n);
  }
  return noted(hook_fn(hook_ud, NULL, n > 0 ? n : 1), n > 0 ? n : 1);
}

void *rc_calloc(size_t n, size_t size) {
  if (size != 0 && n > SIZE_MAX / size) {
    return noted(NULL, SIZE_MAX); /* the contract, whatever libc's calloc does (ASan aborts) */
  }
  size_t bytes = n * size;
  if (hook_fn == NULL) {
    return bytes > 0 ? noted(calloc(n, size), bytes) : calloc(n, size);
  }
  void *p = noted(hook_fn(hook_ud, NULL, bytes > 0 ? bytes : 1), bytes > 0 ? bytes : 1);
  if (p != NULL) {
    memset(p, 0, bytes);
  }
  return p;
}

void *rc_realloc(void *p, size_t n) {
  if (n == 0) { /* the contract, whatever libc's realloc(p, 0) does */
    rc_free(p);
    return NULL;
  }
  if (hook_fn == NULL) {
    return noted(realloc(p, n), n);
  }
  return noted(hook_fn(hook_ud, p, n), n);
}

void rc_free(void *p) {
  if (p == NULL) {
    return;
  }
  if (hook_fn == NULL) {
    free(p);
    return;
  }
  hook_fn(hook_ud, p, 0);
}
