/*
 * test_parsers.c -- the small parsers and tables of the issue-14 fixes,
 * against cases written out here:
 *   - rc_csv: round trip of fields with commas, quotes, CR/LF and edge
 *     blanks through rc_csv_field and rc_csv_record; CRLF line ends, empty
 *     fields, malformed quoted fields refused, line counting;
 *   - rc_strtod: decimal numbers parsed as strtod does, hexadecimal forms
 *     refused, subnormals and underflow flagged ERANGE, normals not;
 *   - rc_scene_names: 100 000 names stored and found (and absent ones not),
 *     replacement keeps the count.
 */
#include <errno.h>
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/rc_csv.h"
#include "core/rc_num.h"
#include "rc_test.h"
#include "scene/rc_names.h"

static void test_csv(void) {
  const char *fields[] = {"plain", "a, b", "say \"hi\"", "two\nlines", " edge ", "", "cr\rx"};
  size_t n = sizeof fields / sizeof fields[0];
  char buf[512];
  FILE *fp = fmemopen(buf, sizeof buf, "w");
  RC_CHECK(fp != NULL, "fmemopen");
  if (fp == NULL) {
    return;
  }
  for (size_t i = 0; i < n; i++) {
    if (i) {
      fputc(',', fp);
    }
    rc_csv_field(fp, fields[i]);
  }
  fputs("\r\nnext,row\n", fp);
  fclose(fp);
  RC_CHECK(strstr(buf, "\"a, b\"") && strstr(buf, "\"say \"\"hi\"\"\"") && strstr(buf, "plain,"),
           "quoting as RFC 4180: %s", buf);
  char *s = buf, *got[16];
  long lines = 1;
  int nf = rc_csv_record(&s, got, 16, &lines);
  RC_CHECK(nf == (int)n, "%d fields, want %zu", nf, n);
  for (size_t i = 0; nf == (int)n && i < n; i++) {
    RC_CHECK(strcmp(got[i], fields[i]) == 0, "field %zu: '%s', want '%s'", i, got[i], fields[i]);
  }
  RC_CHECK(lines == 3, "the quoted newline and the CRLF counted: line %ld, want 3", lines);
  nf = rc_csv_record(&s, got, 16, &lines);
  RC_CHECK(nf == 2 && strcmp(got[0], "next") == 0 && strcmp(got[1], "row") == 0 && *s == '\0',
           "second record: %d fields", nf);
  const char *bad[] = {"\"open", "\"a\"b,c", "x,\"y\"z\n"};
  for (size_t i = 0; i < 3; i++) {
    char t[32];
    snprintf(t, sizeof t, "%s", bad[i]);
    char *p = t;
    RC_CHECK(rc_csv_record(&p, got, 16, &lines) == -1, "malformed '%s' refused", bad[i]);
  }
  char e[] = "\n";
  char *p = e;
  nf = rc_csv_record(&p, got, 16, &lines);
  RC_CHECK(nf == 1 && got[0][0] == '\0', "an empty line is one empty field");
}

static void test_strtod(void) {
  struct {
    const char *text;
    double want;
    int erange, parsed;
  } cases[] = {
      {"1.5", 1.5, 0, 1},
      {"-2e3", -2000.0, 0, 1},
      {"  7", 7.0, 0, 1},
      {"0", 0.0, 0, 1},
      {"2.2250738585072014e-308", DBL_MIN, 0, 1},
      {"1e-320", 0, 1, 1},
      {"4.9e-324", 0, 1, 1},
      {"1e-400", 0, 1, 1},
      {"1e400", 0, 1, 1},
      {"0x1p-1074", 0, 0, 0},
      {"-0X10", 0, 0, 0},
      {"+0x1.8p1", 0, 0, 0},
      {"abc", 0, 0, 0},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char *end = NULL;
    double v = rc_strtod(cases[i].text, &end);
    int e = errno;
    int parsed = end != cases[i].text;
    RC_CHECK(parsed == cases[i].parsed, "'%s': parsed %d, want %d", cases[i].text, parsed,
             cases[i].parsed);
    if (parsed) {
      RC_CHECK((e == ERANGE) == cases[i].erange, "'%s': ERANGE %d, want %d", cases[i].text,
               e == ERANGE, cases[i].erange);
      if (!cases[i].erange) {
        RC_CHECK(v == cases[i].want, "'%s': %.17g, want %.17g", cases[i].text, v, cases[i].want);
      }
    }
  }
}

static void test_names(void) {
  enum { N = 100000 };
  char(*keys)[16] = malloc(N * sizeof *keys);
  RC_CHECK(keys != NULL, "alloc");
  if (keys == NULL) {
    return;
  }
  rc_scene_names t;
  memset(&t, 0, sizeof t);
  RC_CHECK(rc_scene_names_get(&t, "x") == (size_t)-1, "empty table");
  int ok = 1;
  for (size_t i = 0; i < N; i++) {
    snprintf(keys[i], sizeof keys[i], "part-%zu", i);
    ok &= rc_scene_names_put(&t, keys[i], i);
  }
  RC_CHECK(ok && t.n == N, "%zu names stored", t.n);
  size_t wrong = 0;
  for (size_t i = 0; i < N; i++) {
    wrong += rc_scene_names_get(&t, keys[i]) != i;
  }
  RC_CHECK(wrong == 0, "%zu names found at the wrong index", wrong);
  RC_CHECK(rc_scene_names_get(&t, "part-100000") == (size_t)-1 &&
               rc_scene_names_get(&t, "") == (size_t)-1,
           "absent names not found");
  RC_CHECK(rc_scene_names_put(&t, keys[5], 42) && rc_scene_names_get(&t, keys[5]) == 42 && t.n == N,
           "replacement");
  rc_scene_names_free(&t);
  free(keys);
}

int main(void) {
  test_csv();
  test_strtod();
  test_names();
  return rc_test_summary("parsers");
}
