/* csvread.c - read a comma-separated log with a header row, by column name, in bounded memory */
/* SPDX-License-Identifier: MIT */
#include "host_sim/csvread.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/infile.h"
#include "host_sim/lineio.h"

void csvr_fail(csvr_t *r, const char *fmt, ...)
{
    int n = snprintf(r->err, sizeof r->err, "%s:%lu: ", r->path, r->line);
    if (n < 0 || (size_t)n >= sizeof r->err) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->err + n, sizeof r->err - (size_t)n, fmt, ap);
    va_end(ap);
}

/* Read one line into buf (without newline/CR): 1 ok, 0 EOF, -1 error. Read a byte at a time
 * (not fgets), so that a NUL byte anywhere in a line, the last one included, is seen and
 * named, never taken for the line's end. */
static int read_line(csvr_t *r, char *buf)
{
    size_t n = 0;
    int c = EOF, nul = 0;
    while ((c = getc(r->f)) != EOF && c != '\n') {
        if (n + 1 >= CSVR_MAX_LINE - 1) {
            r->line++;
            csvr_fail(r, "line longer than %d bytes", CSVR_MAX_LINE - 2);
            return -1;
        }
        if (c == '\0') nul = 1;
        buf[n++] = (char)c;
    }
    if (c == EOF && ferror(r->f)) {
        snprintf(r->err, sizeof r->err, "%s:%lu: read error: %s", r->path, r->line + 1, strerror(errno));
        return -1;
    }
    if (c == EOF && n == 0) return 0;
    r->line++;
    buf[n] = '\0';
    if (nul) {
        csvr_fail(r, "NUL byte in the line");
        return -1;
    }
    if (n > 0 && buf[n - 1] == '\r') buf[--n] = '\0';
    return 1;
}

/* Split s at commas into out[]; returns the field count, or -1 if more than CSVR_MAX_COLS. */
static int split(char *s, const char **out)
{
    int n = 0;
    for (;;) {
        if (n >= CSVR_MAX_COLS) return -1;
        out[n++] = s;
        char *c = strchr(s, ',');
        if (c == NULL) return n;
        *c = '\0';
        s = c + 1;
    }
}

int csvr_open(csvr_t *r, const char *path)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    char why[120];
    r->f = infile_open(path, why, sizeof why);
    if (r->f == NULL) {
        snprintf(r->err, sizeof r->err, "%s: %s", path, why);
        return -1;
    }
    int rc = read_line(r, r->head);
    if (rc == 0) snprintf(r->err, sizeof r->err, "%s: empty file (no header row)", path);
    if (rc <= 0) return -1;
    r->ncols = split(r->head, r->name);
    if (r->ncols < 0) {
        csvr_fail(r, "header has more than %d columns", CSVR_MAX_COLS);
        return -1;
    }
    for (int i = 0; i < r->ncols; i++) {
        if (r->name[i][0] == '\0') {
            csvr_fail(r, "header: column %d has no name (is this a CSV log with a header row?)", i + 1);
            return -1;
        }
    }
    return 0;
}

void csvr_close(csvr_t *r)
{
    if (r->f != NULL) fclose(r->f);
    r->f = NULL;
}

int csvr_col(const csvr_t *r, const char *name)
{
    for (int i = 0; i < r->ncols; i++)
        if (strcmp(r->name[i], name) == 0) return i;
    return -1;
}

int csvr_next(csvr_t *r)
{
    for (;;) {
        int rc = read_line(r, r->buf);
        if (rc <= 0) return rc;
        if (r->buf[0] == '\0') continue; /* blank line */
        int n = split(r->buf, r->field);
        if (n != r->ncols) {
            csvr_fail(r, "%s%d fields, the header has %d", n < 0 ? "more than " : "", n < 0 ? CSVR_MAX_COLS : n,
                      r->ncols);
            return -1;
        }
        return 1;
    }
}

const char *csvr_text(const csvr_t *r, int col) { return col >= 0 && col < r->ncols ? r->field[col] : ""; }

int csvr_num(csvr_t *r, int col, double *out)
{
    *out = (double)NAN;
    if (col < 0 || col >= r->ncols) return 0;
    const char *s = r->field[col];
    if (s[0] == '\0') return 0;
    double v = 0.0;
    const lineio_status_t st = lineio_number(s, &v);
    if (st != LINEIO_OK) {
        char q[48];
        csvr_fail(r, "column '%s' (field %d): '%s' is not a %snumber", r->name[col], col + 1, lineio_quote(q, sizeof q, s),
                  st == LINEIO_ENONFINITE ? "finite " : "");
        return -1;
    }
    *out = v;
    return 0;
}
