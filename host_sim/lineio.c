/* lineio.c - line-oriented numeric input for the host commands: parsing, skipping, line-numbered errors */
/* SPDX-License-Identifier: MIT */
#include "lineio.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

static void say(char *why, size_t why_len, const char *fmt, ...)
{
    if (why == NULL || why_len == 0) return;
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(why, why_len, fmt, ap);
    va_end(ap);
}

/* Copy token [s, e) into tok (truncated with "..." for messages). */
static void token_text(const char *s, const char *e, char *tok, size_t tok_len)
{
    size_t n = (size_t)(e - s);
    if (n + 1 > tok_len) {
        memcpy(tok, s, tok_len - 4);
        memcpy(tok + tok_len - 4, "...", 4);
        return;
    }
    memcpy(tok, s, n);
    tok[n] = '\0';
}

/* Parse the token [s, e) as one finite double. */
static lineio_status_t parse_token(const char *s, const char *e, size_t field, double *out, char *why,
                                   size_t why_len)
{
    char tok[64], text[40];
    token_text(s, e, text, sizeof text);
    if ((size_t)(e - s) >= sizeof tok) {
        say(why, why_len, "field %zu \"%s\" is not a number (too long)", field, text);
        return LINEIO_ENUMBER;
    }
    memcpy(tok, s, (size_t)(e - s));
    tok[e - s] = '\0';
    char *end = NULL;
    errno = 0;
    const double v = strtod(tok, &end);
    if (end == tok || *end != '\0') {
        say(why, why_len, "field %zu \"%s\" is not a number", field, text);
        return LINEIO_ENUMBER;
    }
    if (!isfinite(v)) {
        say(why, why_len, "field %zu \"%s\" is not finite", field, text);
        return LINEIO_ENONFINITE;
    }
    *out = v; /* underflow (errno ERANGE with a tiny value) is accepted */
    return LINEIO_OK;
}

lineio_status_t lineio_parse(const char *line, double *out, size_t n_min, size_t n_max, size_t *n_got, char *why,
                             size_t why_len)
{
    size_t n = 0;
    const char *s = line;
    if (n_max > LINEIO_MAX_FIELDS) n_max = LINEIO_MAX_FIELDS;
    *n_got = 0;
    while (is_blank(*s)) s++;
    if (*s == '\0' || *s == '#') return LINEIO_SKIP;
    while (*s != '\0') {
        const char *e = s;
        while (*e != '\0' && !is_blank(*e)) e++;
        double extra; /* fields past n_max are still checked, so junk is named as junk */
        const lineio_status_t st = parse_token(s, e, n + 1, n < n_max ? &out[n] : &extra, why, why_len);
        if (st != LINEIO_OK) return st;
        n++;
        s = e;
        while (is_blank(*s)) s++;
    }
    if (n < n_min || n > n_max) {
        if (n_min == n_max)
            say(why, why_len, "expected %zu numbers, got %zu", n_min, n);
        else
            say(why, why_len, "expected %zu to %zu numbers, got %zu", n_min, n_max, n);
        return LINEIO_ECOUNT;
    }
    *n_got = n;
    return LINEIO_OK;
}

void lineio_init(lineio_reader_t *r, FILE *in)
{
    r->in = in;
    r->line_no = 0;
    r->buf[0] = '\0';
}

/* Read one physical line into r->buf (newline dropped). 1 = got a line, 0 = EOF,
 * -1 = too long, -2 = read error, -3 = a NUL byte in the line; the rest of a bad line
 * is always consumed, so reading can go on with the next line. */
static int read_line(lineio_reader_t *r)
{
    size_t n = 0;
    int c, too_long = 0, nul = 0;
    while ((c = getc(r->in)) != EOF && c != '\n') {
        if (c == '\0') nul = 1;
        if (n + 1 < sizeof r->buf)
            r->buf[n++] = (char)c;
        else
            too_long = 1;
    }
    r->buf[n] = '\0';
    if (c == EOF && ferror(r->in)) return -2;
    if (c == EOF && n == 0 && !too_long && !nul) return 0;
    r->line_no++;
    if (too_long) return -1;
    if (nul) return -3;
    return 1;
}

lineio_status_t lineio_next(lineio_reader_t *r, double *out, size_t n_min, size_t n_max, size_t *n_got, char *why,
                            size_t why_len)
{
    for (;;) {
        const int got = read_line(r);
        if (got == 0) return LINEIO_EOF;
        if (got == -2) {
            say(why, why_len, "read error");
            return LINEIO_EIO;
        }
        if (got == -1) {
            say(why, why_len, "line longer than %d bytes", LINEIO_MAX_LINE - 1);
            return LINEIO_ETOOLONG;
        }
        if (got == -3) {
            say(why, why_len, "line contains a NUL byte");
            return LINEIO_ENUMBER;
        }
        const lineio_status_t st = lineio_parse(r->buf, out, n_min, n_max, n_got, why, why_len);
        if (st != LINEIO_SKIP) return st;
    }
}

void lineio_print(FILE *out, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) fprintf(out, i == 0 ? "%.17g" : " %.17g", v[i]);
    fputc('\n', out);
}
