/*
 * main.c -- the `recoil` executable: the command line is rc_cli_run
 * (rc_run.c, in the rc_cli library the tests link too).
 */
#include "rc_run.h"

int main(int argc, char **argv) {
  return rc_cli_run(argc, argv);
}
