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

void rc_alloc_set(rc_alloc_fn fn, void *ud) {
  hook_fn = fn;
  hook_ud = fn ? ud : NULL;
}

void *rc_malloc(size_t n) {
  if (hook_fn == NULL) {
    return malloc(n);
  }
  return hook_fn(hook_ud, NULL, n > 0 ? n : 1);
}

void *rc_calloc(size_t n, size_t size) {
  if (size != 0 && n > SIZE_MAX / size) {
    return NULL; /* the contract, whatever libc's calloc does (ASan aborts) */
  }
  if (hook_fn == NULL) {
    return calloc(n, size);
  }
  size_t bytes = n * size;
  void *p = hook_fn(hook_ud, NULL, bytes > 0 ? bytes : 1);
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
    return realloc(p, n);
  }
  return hook_fn(hook_ud, p, n);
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
