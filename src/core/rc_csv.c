/*
 * rc_csv.c -- RFC 4180 CSV fields (rc_csv.h).
 */
#include "rc_csv.h"

#include <string.h>

static int needs_quotes(const char *s) {
  size_t n = strlen(s);
  return strpbrk(s, ",\"\r\n") != NULL ||
         (n > 0 && (s[0] == ' ' || s[0] == '\t' || s[n - 1] == ' ' || s[n - 1] == '\t'));
}

static void quoted(FILE *fp, const char *s) {
  for (; *s; s++) {
    if (*s == '"') {
      fputc('"', fp);
    }
    fputc(*s, fp);
  }
}

void rc_csv_field(FILE *fp, const char *s) {
  rc_csv_field2(fp, "", s);
}

void rc_csv_field2(FILE *fp, const char *prefix, const char *s) {
  if (!needs_quotes(prefix) && !needs_quotes(s)) {
    fputs(prefix, fp);
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  quoted(fp, prefix);
  quoted(fp, s);
  fputc('"', fp);
}

int rc_csv_record(char **s, char **fields, int maxf, long *lines) {
  char *r = *s, *w;
  int nf = 0;
  for (;;) {
    w = r;
    if (nf < maxf) {
      fields[nf] = w;
    }
    nf++;
    if (*r == '"') {
      r++;
      for (;;) {
        if (*r == '\0') {
          return -1; /* no closing quote */
        }
        if (*r == '"') {
          if (r[1] == '"') {
            *w++ = '"';
            r += 2;
            continue;
          }
          r++;
          break;
        }
        if (*r == '\n') {
          (*lines)++;
        }
        *w++ = *r++;
      }
      if (*r == '\r' && r[1] == '\n') {
        r++;
      }
      if (*r != ',' && *r != '\n' && *r != '\0') {
        return -1; /* text after the closing quote */
      }
    } else {
      char *start = w;
      while (*r != ',' && *r != '\n' && *r != '\0') {
        *w++ = *r++;
      }
      if (*r != ',' && w > start && w[-1] == '\r') {
        w--; /* CRLF line end */
      }
    }
    char end = *r;
    *w = '\0';
    if (end == ',') {
      r++;
      continue;
    }
    if (end == '\n') {
      (*lines)++;
      r++;
    }
    *s = r;
    return nf;
  }
}
