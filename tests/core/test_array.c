/*
 * test_array.c -- the growing array of src/core/rc_array.h.
 *
 *   - rc_array_capacity(n) is the least power of two >= n (1 for 0);
 *   - appending N elements one at a time keeps every element and asks the
 *     allocator only about log2(N) + 1 times (counted through the hook);
 *   - a failed reserve returns 0 and leaves the array and its contents as
 *     they were.
 */
#include <stdint.h>
#include <stdlib.h>

#include "core/rc_array.h"
#include "rc_test.h"

static long nreq;
static int fail_next;

static void *count_fn(void *ud, void *ptr, size_t nsize) {
  (void)ud;
  if (nsize == 0) {
    free(ptr);
    return NULL;
  }
  nreq++;
  if (fail_next) {
    fail_next = 0;
    return NULL;
  }
  return realloc(ptr, nsize);
}

int main(void) {
  const size_t caps[][2] = {{0, 1}, {1, 1}, {2, 2}, {3, 4}, {5, 8}, {64, 64}, {65, 128}};
  for (size_t i = 0; i < sizeof caps / sizeof caps[0]; i++) {
    RC_CHECK(rc_array_capacity(caps[i][0]) == caps[i][1], "capacity(%zu) = %zu, want %zu",
             caps[i][0], rc_array_capacity(caps[i][0]), caps[i][1]);
  }
  rc_alloc_set(count_fn, NULL);
  const size_t N = 100000;
  uint32_t *a = NULL;
  int ok = 1;
  for (size_t n = 0; n < N && ok; n++) {
    ok = rc_array_reserve((void **)&a, n, n + 1, sizeof *a);
    if (ok) {
      a[n] = (uint32_t)(n * 2654435761u);
    }
  }
  int same = ok;
  for (size_t n = 0; same && n < N; n++) {
    same = a[n] == (uint32_t)(n * 2654435761u);
  }
  RC_CHECK(same, "100000 appends keep every element");
  RC_CHECK(nreq <= 18, "100000 appends: %ld allocation requests (want <= log2 N + 1 = 18)", nreq);

  /* a failing growth: 0 returned, array untouched */
  uint32_t *before = a;
  fail_next = 1;
  int r = rc_array_reserve((void **)&a, N, 2 * N + 5, sizeof *a);
  RC_CHECK(r == 0 && a == before && a[N - 1] == (uint32_t)((N - 1) * 2654435761u),
           "failed reserve: returns %d, array kept", r);
  /* within capacity: no request */
  long req0 = nreq;
  RC_CHECK(rc_array_reserve((void **)&a, N, 131072, sizeof *a) == 1 && nreq == req0,
           "reserve within capacity: no allocation");
  rc_free(a);
  rc_alloc_set(NULL, NULL);
  return rc_test_summary("array");
}
