/* lineio.h - line-oriented numeric input for the host commands: one record per line, errors name the line */
/* SPDX-License-Identifier: MIT */
#ifndef LINEIO_H
#define LINEIO_H

#include <stddef.h>
#include <stdio.h>

/*
 * A record is one line of numbers separated by blanks (spaces, tabs; a trailing CR is
 * ignored). Blank lines and lines whose first non-blank character is '#' are skipped.
 * Every field must be one decimal number as lineio_number takes it and finite; "1.5x",
 * "0x10", "nan", "inf", "1,2" are errors. Lines longer than LINEIO_MAX_LINE bytes are
 * consumed and reported as errors; a line of more than LINEIO_MAX_SKIP bytes ends the input.
 */

#define LINEIO_MAX_LINE 4096   /* bytes per line, newline included */
#define LINEIO_MAX_FIELDS 32   /* numbers per record */
#define LINEIO_WHY_LEN 160     /* room for an error explanation */
#define LINEIO_MAX_SKIP (1L << 20) /* bytes of an over-long line read before giving up (LINEIO_EIO) */

typedef enum {
    LINEIO_OK = 0,          /* a record was parsed */
    LINEIO_SKIP = 1,        /* blank or comment line (lineio_parse only) */
    LINEIO_EOF = 2,         /* no more input (lineio_next only) */
    LINEIO_ECOUNT = -2,     /* wrong number of fields */
    LINEIO_ENUMBER = -3,    /* a field is not a number */
    LINEIO_ENONFINITE = -4, /* a field is NaN or infinite, or overflows a double */
    LINEIO_ETOOLONG = -5,   /* the line exceeds LINEIO_MAX_LINE */
    LINEIO_EIO = -6         /* read error on the stream, or a line too long to skip: stop reading */
} lineio_status_t;

/*
 * The one number syntax of the host commands (options, input lines, CSV cells, gait files):
 * an optional sign, decimal digits with an optional '.', an optional exponent (e or E, optional
 * sign, digits), and nothing else: no blanks around it, no hex ("0x10"), no "inf"/"nan", not
 * empty. Returns LINEIO_OK with *out set, LINEIO_ENUMBER for any other text, LINEIO_ENONFINITE
 * for "inf", "infinity", "nan" (any case, signed) and for a number that overflows a double
 * (underflow to zero or a subnormal is accepted). *out is untouched on error.
 */
lineio_status_t lineio_number(const char *s, double *out);

/*
 * Copy src into dst (size n >= 8) for an error message: bytes outside printable ASCII become
 * \xNN and a backslash becomes \\, so a message never carries control bytes to a terminal;
 * cut with "..." when it does not fit. Returns dst.
 */
char *lineio_quote(char *dst, size_t n, const char *src);

/*
 * Parse one line (no need for the newline) into between n_min and n_max numbers
 * (n_max <= LINEIO_MAX_FIELDS); *n_got receives the count. On error, why (if not NULL)
 * receives a message such as "field 3 \"1.5x\" is not a number" or
 * "expected 6 numbers, got 5". Returns LINEIO_OK, LINEIO_SKIP or an error.
 */
lineio_status_t lineio_parse(const char *line, double *out, size_t n_min, size_t n_max, size_t *n_got, char *why,
                             size_t why_len);

/* A reader over a stream; line_no is the number (1-based) of the last line read (at a read
 * error: of the line being read). */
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
