/* optval.c - the biped-* commands' option values: a number in a range, a whole number, one of two words */
/* SPDX-License-Identifier: MIT */
#include "optval.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int optval_bad(const char *prog, const char *opt, const char *val, const char *want)
{
    fprintf(stderr, "%s: %s: '%s' is not %s (try --help)\n", prog, opt, val ? val : "(missing)", want);
    return 2;
}

int optval_num(const char *prog, const char *opt, const char *val, double lo, double hi, double *out)
{
    char want[96];
    snprintf(want, sizeof want, "a number in [%g, %g]", lo, hi);
    if (val == NULL) return optval_bad(prog, opt, val, want);
    char *end = NULL;
    errno = 0;
    double v = strtod(val, &end);
    if (errno != 0 || end == val || *end != '\0' || !(v >= lo && v <= hi)) return optval_bad(prog, opt, val, want);
    *out = v;
    return 0;
}

int optval_whole(const char *prog, const char *opt, const char *val, double lo, double hi, double *out)
{
    int rc = optval_num(prog, opt, val, lo, hi, out);
    if (rc == 0 && *out != floor(*out)) return optval_bad(prog, opt, val, "a whole number");
    return rc;
}

int optval_choice(const char *prog, const char *opt, const char *val, const char *a, const char *b, int *out)
{
    if (val != NULL && strcmp(val, a) == 0) *out = 0;
    else if (val != NULL && strcmp(val, b) == 0) *out = 1;
    else {
        char want[64];
        snprintf(want, sizeof want, "'%s' or '%s'", a, b);
        return optval_bad(prog, opt, val, want);
    }
    return 0;
}

int optval_unknown(const char *prog, const char *opt, int argi)
{
    fprintf(stderr, "%s: unknown option '%s' (argument %d; try --help)\n", prog, opt, argi);
    return 2;
}

double optval_num_or_exit(const char *prog, const char *opt, const char *s, double lo, double hi)
{
    char *e;
    double x = strtod(s, &e);
    if (e == s || *e || !(x >= lo && x <= hi)) {
        fprintf(stderr, "%s: %s '%s': expected a number in [%g, %g]\n", prog, opt, s, lo, hi);
        exit(2);
    }
    return x;
}
