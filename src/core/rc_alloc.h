/*
 * rc_alloc.h -- the one allocator of recoil, with a caller-supplied hook.
 *
 * Every allocation recoil makes itself goes through rc_malloc, rc_calloc
 * and rc_realloc and is released with rc_free (never the libc functions
 * directly: scripts/check-fences refuses them in src/).  By default they
 * are libc's.  rc_alloc_set installs another allocator, in the style of
 * Lua's lua_Alloc: one function
 *
 *     void *fn(void *ud, void *ptr, size_t nsize)
 *
 * that frees ptr when nsize == 0 (returning NULL), allocates when ptr is
 * NULL, and reallocates otherwise, returning NULL on failure with ptr left
 * untouched.  The tests of out-of-memory paths (tests/core/test_alloc.c)
 * install one that fails the k-th allocation.
 *
 * Contract:
 *   - rc_malloc(0) and rc_calloc with a zero count return a valid unique
 *     pointer or NULL, as libc may; rc_free(NULL) does nothing.
 *   - rc_calloc(n, size) returns zeroed memory and fails (NULL) when
 *     n * size overflows size_t.
 *   - rc_realloc(p, 0) frees p and returns NULL.
 *   - The hook is process-global: install it before any thread of recoil
 *     starts, and restore the default (rc_alloc_set(NULL, NULL)) when done.
 *     Memory must be freed by the allocator that gave it.
 * Third-party libraries (libxml2, Embree, CHOLMOD, SUNDIALS) allocate with
 * their own allocators; their failures reach us as their error codes.
 */
#ifndef RC_ALLOC_H
#define RC_ALLOC_H

#include <stddef.h>

/* Lua-style allocation function: see above. */
typedef void *(*rc_alloc_fn)(void *ud, void *ptr, size_t nsize);

/* Install fn with its user data ud (fn NULL: libc's allocator again). */
void rc_alloc_set(rc_alloc_fn fn, void *ud);

void *rc_malloc(size_t n);
void *rc_calloc(size_t n, size_t size);
void *rc_realloc(void *p, size_t n);
void rc_free(void *p);

/* Bytes of the last request that failed on the calling thread (0 if none
 * has): for out-of-memory messages raised far from the request itself
 * ("... (%zu bytes)"); SIZE_MAX for a calloc whose size overflows. */
size_t rc_alloc_failed_bytes(void);

#endif /* RC_ALLOC_H */
