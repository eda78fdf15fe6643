/*
 * rc_run.h -- the whole `recoil` command line as one library function, so
 * that the program (main.c) and in-process tests run the same code.
 */
#ifndef RC_RUN_H
#define RC_RUN_H

/*
 * Run `recoil argv[1] ...` (argv[0] is the program name, ignored): the
 * subcommand's output on stdout, its error as one line on stderr.  Returns
 * the process exit status: 0, 2 for bad input or usage, 1 for other
 * failures (also when writing standard output failed: stdout is flushed
 * before returning).  Reentrant in sequence: a test may call it many times
 * in one process (not from two threads at once).
 */
int rc_cli_run(int argc, char **argv);

#endif /* RC_RUN_H */
