/* optval.h - the biped-* commands' option values: a number in a range, a whole number, one of two words */
/* SPDX-License-Identifier: MIT */
#ifndef OPTVAL_H
#define OPTVAL_H

/*
 * biped-sim's and biped-plot's style: a bad value prints "PROG: OPT: 'VAL' is not WANT (try --help)"
 * to stderr ('(missing)' for a NULL val; control bytes in VAL shown as \xNN) and returns the
 * bad-argument exit status 2; a good one returns 0 with *out set. prog is the command's name.
 */
int optval_bad(const char *prog, const char *opt, const char *val, const char *want);
/* val is a number in [lo, hi]: the whole string in lineio_number's syntax (decimal; no hex, no
 * blanks, no "inf"/"nan", not empty). */
int optval_num(const char *prog, const char *opt, const char *val, double lo, double hi, double *out);
/* val is a whole number in [lo, hi] (same syntax; "1e3" is whole, "1.5" is not). */
int optval_whole(const char *prog, const char *opt, const char *val, double lo, double hi, double *out);
/* val is the word a (*out = 0) or b (*out = 1). */
int optval_choice(const char *prog, const char *opt, const char *val, const char *a, const char *b, int *out);
/* "PROG: unknown option 'OPT' (argument I; try --help)"; returns 2. */
int optval_unknown(const char *prog, const char *opt, int argi);

/* biped-gait's and biped-stability's style: s is a number in [lo, hi] (the syntax above),
 * else "PROG: OPT 'S': expected a number in [LO, HI]" on stderr and exit(2). Returns the number. */
double optval_num_or_exit(const char *prog, const char *opt, const char *s, double lo, double hi);
/* The same for a whole number ("expected a whole number in [LO, HI]"). */
double optval_whole_or_exit(const char *prog, const char *opt, const char *s, double lo, double hi);

#endif
