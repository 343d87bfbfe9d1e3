/* csvread.h - read a comma-separated log with a header row, by column name, in bounded memory */
/* SPDX-License-Identifier: MIT */
#ifndef CSVREAD_H
#define CSVREAD_H

#include <stddef.h>
#include <stdio.h>

/*
 * One header row of column names, then one record per line, fields separated by ','.
 * No quoting (the biped logs never need it). A trailing CR is ignored; blank lines are skipped.
 * The file must be a regular file (infile_open).
 * A record must have exactly as many fields as the header. Lines longer than CSVR_MAX_LINE
 * bytes are errors. Memory: the reader is one fixed-size struct, no allocation.
 */
#define CSVR_MAX_LINE 8192  /* bytes per line, newline included */
#define CSVR_MAX_COLS 256   /* columns in the header */
#define CSVR_ERR_LEN 400    /* room for a message: "file:line: what" */

typedef struct {
    FILE *f;
    const char *path;
    unsigned long line;            /* 1-based number of the line last read (the header is line 1) */
    int ncols;
    char head[CSVR_MAX_LINE];      /* the header line, split in place */
    const char *name[CSVR_MAX_COLS];
    char buf[CSVR_MAX_LINE];       /* the current record, split in place */
    const char *field[CSVR_MAX_COLS];
    char err[CSVR_ERR_LEN];
} csvr_t;

/* Open path and read the header. Returns 0, or -1 with r->err set ("cannot open", "not a regular
 * file", "empty file", ...). */
int csvr_open(csvr_t *r, const char *path);
void csvr_close(csvr_t *r);

/* Index of the column called name, or -1. */
int csvr_col(const csvr_t *r, const char *name);

/* Read the next record: 1 = a record, 0 = end of file, -1 = error (r->err names file:line). */
int csvr_next(csvr_t *r);

/* Field col of the current record as a number (lineio_number's syntax: decimal, nothing around it):
 * 0 ok (*out = NaN for an empty cell, or col < 0), -1 not a number or not finite ("inf", "nan",
 * 1e999) (r->err: "file:line: column 'name' (field k): 'text' is not a [finite ]number"). */
int csvr_num(csvr_t *r, int col, double *out);

/* The raw text of field col ("" when col < 0). */
const char *csvr_text(const csvr_t *r, int col);

/* Format "file:line: " + message into r->err (for errors the caller detects). */
void csvr_fail(csvr_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif /* CSVREAD_H */
