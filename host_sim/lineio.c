/* lineio.c - line-oriented numeric input for the host commands: parsing, skipping, line-numbered errors */
/* SPDX-License-Identifier: MIT */
#include "host_sim/lineio.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

static void say(char *why, size_t why_len, const char *fmt, ...)
{
    if (why == NULL || why_len == 0) return;
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(why, why_len, fmt, ap);
    va_end(ap);
}

/* One byte as message text: itself, \\ or \xNN; returns the length written to piece (size 5). */
static size_t quote_byte(unsigned char c, char piece[5])
{
    if (c == '\\') return (size_t)snprintf(piece, 5, "\\\\");
    if (c < 0x20 || c > 0x7e) return (size_t)snprintf(piece, 5, "\\x%02x", c);
    piece[0] = (char)c, piece[1] = '\0';
    return 1;
}

/* [s, s + len) into dst (size n >= 8) as message text; "..." at the end when cut. */
static char *quote_n(char *dst, size_t n, const char *s, size_t len)
{
    char piece[5];
    size_t full = 0, o = 0;
    for (size_t i = 0; i < len; i++) full += quote_byte((unsigned char)s[i], piece);
    const int cut = full + 1 > n;
    for (size_t i = 0; i < len; i++) {
        const size_t k = quote_byte((unsigned char)s[i], piece);
        if (cut && o + k + 4 > n) break; /* keep room for "..." and the NUL */
        memcpy(dst + o, piece, k);
        o += k;
    }
    if (cut) memcpy(dst + o, "...", 4);
    else dst[o] = '\0';
    return dst;
}

char *lineio_quote(char *dst, size_t n, const char *src) { return quote_n(dst, n, src, strlen(src)); }

/* Whether s is "inf", "infinity" or "nan" (any case), with an optional sign. */
static int nonfinite_word(const char *s)
{
    if (*s == '+' || *s == '-') s++;
    return strcasecmp(s, "inf") == 0 || strcasecmp(s, "infinity") == 0 || strcasecmp(s, "nan") == 0;
}

/* Length of a run of decimal digits at s. */
static size_t digits(const char *s)
{
    size_t n = 0;
    while (s[n] >= '0' && s[n] <= '9') n++;
    return n;
}

lineio_status_t lineio_number(const char *s, double *out)
{
    if (nonfinite_word(s)) return LINEIO_ENONFINITE;
    const char *p = s;
    if (*p == '+' || *p == '-') p++;
    size_t mant = digits(p);
    p += mant;
    if (*p == '.') {
        const size_t frac = digits(p + 1);
        mant += frac;
        p += 1 + frac;
    }
    if (mant == 0) return LINEIO_ENUMBER;
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        if (*q == '+' || *q == '-') q++;
        const size_t ex = digits(q);
        if (ex == 0) return LINEIO_ENUMBER;
        p = q + ex;
    }
    if (*p != '\0') return LINEIO_ENUMBER;
    char *end = NULL;
    errno = 0;
    const double v = strtod(s, &end); /* the syntax above is a subset of strtod's decimal form */
    if (end != p) return LINEIO_ENUMBER;
    if (!isfinite(v)) return LINEIO_ENONFINITE;
    *out = v; /* underflow (errno ERANGE with a tiny value) is accepted */
    return LINEIO_OK;
}

/* Parse the token [s, e) as one finite double. */
static lineio_status_t parse_token(const char *s, const char *e, size_t field, double *out, char *why,
                                   size_t why_len)
{
    char tok[64], text[40];
    quote_n(text, sizeof text, s, (size_t)(e - s));
    if ((size_t)(e - s) >= sizeof tok) {
        say(why, why_len, "field %zu \"%s\" is not a number (too long)", field, text);
        return LINEIO_ENUMBER;
    }
    memcpy(tok, s, (size_t)(e - s));
    tok[e - s] = '\0';
    const lineio_status_t st = lineio_number(tok, out);
    if (st == LINEIO_ENUMBER) say(why, why_len, "field %zu \"%s\" is not a number", field, text);
    if (st == LINEIO_ENONFINITE) say(why, why_len, "field %zu \"%s\" is not finite", field, text);
    return st;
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
 * -1 = too long, -2 = read error, -3 = a NUL byte in the line, -4 = no newline in
 * LINEIO_MAX_SKIP bytes; the rest of a bad line (up to LINEIO_MAX_SKIP bytes) is consumed,
 * so reading can go on with the next line. */
static int read_line(lineio_reader_t *r)
{
    size_t n = 0;
    long total = 0;
    int c, too_long = 0, nul = 0;
    while ((c = getc(r->in)) != EOF && c != '\n') {
        if (++total > LINEIO_MAX_SKIP) {
            r->line_no++;
            return -4;
        }
        if (c == '\0') nul = 1;
        if (n + 1 < sizeof r->buf)
            r->buf[n++] = (char)c;
        else
            too_long = 1;
    }
    r->buf[n] = '\0';
    if (c == EOF && ferror(r->in)) {
        r->line_no++; /* the line being read */
        return -2;
    }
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
        if (got == -4) {
            say(why, why_len, "no end of line in %ld bytes: input abandoned", LINEIO_MAX_SKIP);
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
