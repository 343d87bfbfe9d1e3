/* outcheck.h - the commands' write checks: flush or close an output and say what could not be written */
/* SPDX-License-Identifier: MIT */
#ifndef OUTCHECK_H
#define OUTCHECK_H

#include <stddef.h>
#include <stdio.h>

/*
 * stdio reports a failed write late (at the flush of a buffer or at fclose) and only once, so
 * every output is checked where it ends: outcheck_close for a file (fclose; stdout and stderr
 * are flushed, not closed), outcheck_exit for stdout at the end of main. A full disk or
 * /dev/full, a closed pipe (EPIPE, when SIGPIPE is ignored), an I/O error: all are failures.
 */

/* Close f (flush only when f is stdout or stderr): 0 when every write to it succeeded, else -1
 * with the reason (strerror, or "an earlier write failed") in why. */
int outcheck_close(FILE *f, char *why, size_t why_len);

/* outcheck_close, and on failure "PROG: cannot write WHAT: REASON" on stderr. 0 or -1. */
int outcheck_report(const char *prog, FILE *f, const char *what);

/* The exit status of a command whose output is stdout: rc when stdout was written completely,
 * else the message "PROG: cannot write standard output: REASON" and rc, or fail_rc when rc is 0. */
int outcheck_exit(const char *prog, int rc, int fail_rc);

#endif /* OUTCHECK_H */
