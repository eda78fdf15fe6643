/*
 * rc_num.c -- decimal number parsing (rc_num.h).
 */
#include "rc_num.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

double rc_strtod(const char *s, char **end) {
  const char *p = s;
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == '\f' || *p == '\v') {
    p++;
  }
  if (*p == '+' || *p == '-') {
    p++;
  }
  if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) {
    if (end) {
      *end = (char *)s;
    }
    errno = 0;
    return 0.0;
  }
  char *e = NULL;
  errno = 0;
  double v = strtod(s, &e);
  if (e != s && v != 0.0 && isfinite(v) && fabs(v) < DBL_MIN) {
    errno = ERANGE;
  }
  if (end) {
    *end = e;
  }
  return v;
}
