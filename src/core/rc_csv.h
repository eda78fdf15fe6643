/*
 * rc_csv.h -- CSV fields as RFC 4180 writes them: a field holding a comma,
 * a double quote, a CR or LF, or leading/trailing blanks is enclosed in
 * double quotes, with each " inside doubled; every other field is written
 * as is.  The reader takes back exactly what the writer wrote (names of
 * parts and parameters may hold any of these characters).
 */
#ifndef RC_CSV_H
#define RC_CSV_H

#include <stdio.h>

/* Write s as one CSV field (quoted when needed). */
void rc_csv_field(FILE *fp, const char *s);

/* Write prefix followed by s as one CSV field. */
void rc_csv_field2(FILE *fp, const char *prefix, const char *s);

/*
 * Parse one record at *s, in place: each field is unquoted into the buffer
 * and NUL-terminated, fields[k] points at it (at most maxf fields; extra
 * fields are counted but not stored).  The record ends at an unquoted LF
 * (a CR before it is dropped) or at the end of the text; *s is advanced
 * past it and *lines increased by the LFs consumed (quoted fields may span
 * lines).  Returns the number of fields (1 for an empty line), or -1 for a
 * malformed quoted field (text after the closing quote, or no closing
 * quote).
 */
int rc_csv_record(char **s, char **fields, int maxf, long *lines);

#endif /* RC_CSV_H */
