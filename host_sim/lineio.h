/* lineio.h - line-oriented numeric input for the host commands: one record per line, errors name the line */
/* SPDX-License-Identifier: MIT */
#ifndef LINEIO_H
#define LINEIO_H

#include <stddef.h>
#include <stdio.h>

/*
 * A record is one line of numbers separated by blanks (spaces, tabs; a trailing CR is
 * ignored). Blank lines and lines whose first non-blank character is '#' are skipped.
 * Every field must be a whole number token for strtod (decimal or hex, C locale) and
 * finite; "1.5x", "nan", "inf", "1,2" are errors. Lines longer than LINEIO_MAX_LINE
 * bytes are consumed and reported as errors.
 */

#define LINEIO_MAX_LINE 4096   /* bytes per line, newline included */
#define LINEIO_MAX_FIELDS 32   /* numbers per record */
#define LINEIO_WHY_LEN 160     /* room for an error explanation */

typedef enum {
    LINEIO_OK = 0,          /* a record was parsed */
    LINEIO_SKIP = 1,        /* blank or comment line (lineio_parse only) */
    LINEIO_EOF = 2,         /* no more input (lineio_next only) */
    LINEIO_ECOUNT = -2,     /* wrong number of fields */
    LINEIO_ENUMBER = -3,    /* a field is not a number */
    LINEIO_ENONFINITE = -4, /* a field is NaN or infinite, or overflows a double */
    LINEIO_ETOOLONG = -5,   /* the line exceeds LINEIO_MAX_LINE */
    LINEIO_EIO = -6         /* read error on the stream */
} lineio_status_t;

/*
 * Parse one line (no need for the newline) into between n_min and n_max numbers
 * (n_max <= LINEIO_MAX_FIELDS); *n_got receives the count. On error, why (if not NULL)
 * receives a message such as "field 3 \"1.5x\" is not a number" or
 * "expected 6 numbers, got 5". Returns LINEIO_OK, LINEIO_SKIP or an error.
 */
lineio_status_t lineio_parse(const char *line, double *out, size_t n_min, size_t n_max, size_t *n_got, char *why,
                             size_t why_len);

/* A reader over a stream; line_no is the number (1-based) of the last line read. */
typedef struct {
    FILE *in;
    long line_no;
    char buf[LINEIO_MAX_LINE];
} lineio_reader_t;

void lineio_init(lineio_reader_t *r, FILE *in);

/*
 * Read lines until a record or an error: skips blank and comment lines, returns
 * LINEIO_OK (record in out, count in *n_got), an error (why filled, r->line_no names the
 * line; the caller may continue with the next call), or LINEIO_EOF.
 */
lineio_status_t lineio_next(lineio_reader_t *r, double *out, size_t n_min, size_t n_max, size_t *n_got, char *why,
                            size_t why_len);

/* Print n numbers with %.17g separated by single spaces, then a newline. */
void lineio_print(FILE *out, const double *v, size_t n);

#endif /* LINEIO_H */
