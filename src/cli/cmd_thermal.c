/*
 * cmd_thermal.c -- `recoil solve --mode thermal` and `recoil transient`
 * (being written).
 */
#include <stdio.h>

#include "rc_cli.h"

int rc_cmd_solve_thermal(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "recoil: solve: --mode thermal is not available yet\n");
  return 2;
}
