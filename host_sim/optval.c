/* optval.c - the biped-* commands' option values: a number in a range, a whole number, one of two words */
/* SPDX-License-Identifier: MIT */
#include "host_sim/optval.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/lineio.h"

int optval_bad(const char *prog, const char *opt, const char *val, const char *want)
{
    char q[96];
    fprintf(stderr, "%s: %s: '%s' is not %s (try --help)\n", prog, opt, val ? lineio_quote(q, sizeof q, val) : "(missing)",
            want);
    return 2;
}

/* A limit for the message: whole numbers in full, others to 15 digits (not 0.10000000000000001). */
static void limit_text(char *buf, size_t n, double v)
{
    if (v == floor(v) && fabs(v) < 1e17) snprintf(buf, n, "%.0f", v);
    else snprintf(buf, n, "%.15g", v);
}

/* "a number in [LO, HI]" or "a whole number in [LO, HI]". */
static void want_range(char *buf, size_t n, const char *what, double lo, double hi)
{
    char a[32], b[32];
    limit_text(a, sizeof a, lo);
    limit_text(b, sizeof b, hi);
    snprintf(buf, n, "%s in [%s, %s]", what, a, b);
}

int optval_num(const char *prog, const char *opt, const char *val, double lo, double hi, double *out)
{
    char want[96];
    want_range(want, sizeof want, "a number", lo, hi);
    double v = 0.0;
    if (val == NULL || lineio_number(val, &v) != LINEIO_OK || !(v >= lo && v <= hi))
        return optval_bad(prog, opt, val, want);
    *out = v;
    return 0;
}

int optval_whole(const char *prog, const char *opt, const char *val, double lo, double hi, double *out)
{
    char want[96];
    want_range(want, sizeof want, "a whole number", lo, hi);
    double v = 0.0;
    if (val == NULL || lineio_number(val, &v) != LINEIO_OK || !(v >= lo && v <= hi) || v != floor(v))
        return optval_bad(prog, opt, val, want);
    *out = v;
    return 0;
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
    char q[96];
    fprintf(stderr, "%s: unknown option '%s' (argument %d; try --help)\n", prog, lineio_quote(q, sizeof q, opt), argi);
    return 2;
}

/* The _or_exit style: "PROG: OPT 'S': expected WANT" and exit(2). */
static void bad_or_exit(const char *prog, const char *opt, const char *s, const char *want)
{
    char q[96];
    fprintf(stderr, "%s: %s '%s': expected %s\n", prog, opt, s ? lineio_quote(q, sizeof q, s) : "(missing)", want);
    exit(2);
}

double optval_num_or_exit(const char *prog, const char *opt, const char *s, double lo, double hi)
{
    char want[96];
    want_range(want, sizeof want, "a number", lo, hi);
    double x = 0.0;
    if (s == NULL || lineio_number(s, &x) != LINEIO_OK || !(x >= lo && x <= hi)) bad_or_exit(prog, opt, s, want);
    return x;
}

double optval_whole_or_exit(const char *prog, const char *opt, const char *s, double lo, double hi)
{
    char want[96];
    want_range(want, sizeof want, "a whole number", lo, hi);
    double x = 0.0;
    if (s == NULL || lineio_number(s, &x) != LINEIO_OK || !(x >= lo && x <= hi) || x != floor(x))
        bad_or_exit(prog, opt, s, want);
    return x;
}
