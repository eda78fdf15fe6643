/*
 * rc_num.h -- the one number parser of every input (scene, study and mesh
 * files, saved states, command-line values), so that they all accept the
 * same numbers.
 */
#ifndef RC_NUM_H
#define RC_NUM_H

/*
 * strtod(3) restricted to decimal numbers: the C syntax of a decimal
 * floating-point constant with optional sign and leading white space, and
 * inf/nan (which callers refuse as not finite).  Hexadecimal forms
 * (`0x1p-1074`) are not numbers here (*end = s, return 0).  errno is set
 * to ERANGE (and cleared otherwise) when the value overflows, underflows
 * to zero from nonzero digits, or is subnormal (0 < |x| < DBL_MIN: strtod
 * flags `1e-320` but not the exact `0x1p-1074`; here both are refused
 * alike).  end may be NULL.
 */
double rc_strtod(const char *s, char **end);

#endif /* RC_NUM_H */
