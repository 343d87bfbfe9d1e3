/* fuzz_lineio.c - libFuzzer: biped-model's line parser (lineio_parse, lineio_next over a stream, lineio_print round trip) */
/* SPDX-License-Identifier: MIT */
#include "tests/fuzz/fuzz_util.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>

#include "host_sim/lineio.h"

/*
 * Input: the bytes of a biped-model input stream, read twice with lineio_next and each line
 * parsed with a few field-count limits and message buffers (biped-model's 6 and 8 numbers,
 * a range, limits past LINEIO_MAX_FIELDS; no buffer, 1, 7 and LINEIO_WHY_LEN bytes). Invariants:
 *  - lineio_parse: a record has n_min..min(n_max, LINEIO_MAX_FIELDS) fields, each the whole
 *    of a blank-separated token, finite, equal to strtod of the token; nothing is written
 *    past the fields it may fill nor past why_len; SKIP only for a blank or '#' line; an
 *    error names the count (ECOUNT, and then the count is out of range) or the first bad
 *    field (ENUMBER, ENONFINITE), and a record of plain finite decimals in range is never
 *    refused.
 *  - a record printed with lineio_print parses back to the same bits.
 *  - lineio_next gives, line by line, what lineio_parse gives for that line (skipping blank
 *    and comment lines), ETOOLONG for a line of LINEIO_MAX_LINE bytes or more, an error for
 *    a line with a NUL byte, line_no the number of the line, then EOF.
 */

#define OUT_ROOM (LINEIO_MAX_FIELDS + 8)
#define WHY_ROOM (LINEIO_WHY_LEN + 16)
#define CANARY 0x7f /* the byte the output buffers are filled with */

typedef struct {
    size_t n_min, n_max; /* fields asked for */
    size_t why_len;      /* 0: why is NULL */
} cfg_t;

static const cfg_t CFGS[] = {
    {8, 8, LINEIO_WHY_LEN}, {6, 6, 7}, {0, LINEIO_MAX_FIELDS + 5, LINEIO_WHY_LEN}, {2, 4, 1}, {1, 3, 0},
};
#define N_CFGS (sizeof CFGS / sizeof CFGS[0])

typedef struct {
    lineio_status_t st;
    size_t n_got;
    double out[OUT_ROOM];
    char why[WHY_ROOM];
} result_t;

/* n bytes at p are all still CANARY */
static int untouched(const void *p, size_t n)
{
    static unsigned char ref[OUT_ROOM * sizeof(double) + WHY_ROOM];
    if (ref[0] != CANARY) memset(ref, CANARY, sizeof ref);
    return n <= sizeof ref && memcmp(p, ref, n) == 0;
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

/* A line's blank-separated tokens. */
typedef struct {
    size_t n;
    const char *s[LINEIO_MAX_LINE / 2 + 1];
    size_t len[LINEIO_MAX_LINE / 2 + 1];
} tokens_t;

static void tokenize(const char *line, tokens_t *t)
{
    t->n = 0;
    for (const char *p = line;;) {
        while (is_blank(*p)) p++;
        if (*p == '\0' || t->n == sizeof t->s / sizeof t->s[0]) return;
        const char *e = p;
        while (*e != '\0' && !is_blank(*e)) e++;
        t->s[t->n] = p;
        t->len[t->n++] = (size_t)(e - p);
        p = e;
    }
}

/* strtod of the whole token (into *v); 0 if strtod stops early or the token is too long to matter. */
static int strtod_whole(const char *s, size_t len, double *v, int *erange)
{
    char tok[128];
    if (len >= sizeof tok) return 0;
    memcpy(tok, s, len);
    tok[len] = '\0';
    char *end;
    errno = 0;
    *v = strtod(tok, &end);
    *erange = errno == ERANGE;
    return end == tok + len && len > 0;
}

/* a plain decimal (fuzz_util.h), sign + or - */
static int plain_decimal(const char *s, size_t len) { return fuzz_plain_decimal(s, len, 1); }

/* A token lineio must accept: plain decimal, finite, not under/overflowing. */
static int good_token(const char *s, size_t len)
{
    double v;
    int erange;
    return plain_decimal(s, len) && strtod_whole(s, len, &v, &erange) && isfinite(v) && !erange;
}

static void run_parse(const char *line, const cfg_t *c, result_t *r)
{
    memset(r->out, CANARY, sizeof r->out);
    memset(r->why, CANARY, sizeof r->why);
    r->n_got = 12345;
    r->st = lineio_parse(line, r->out, c->n_min, c->n_max, &r->n_got, c->why_len ? r->why : NULL, c->why_len);
}

/* The invariants of one lineio_parse result. */
static void check_parse(const char *line, const cfg_t *c, const result_t *r)
{
    const size_t cap = c->n_max < LINEIO_MAX_FIELDS ? c->n_max : LINEIO_MAX_FIELDS;
    FUZZ_CHECK(untouched(r->out + cap, (OUT_ROOM - cap) * sizeof r->out[0]));
    FUZZ_CHECK(untouched(r->why + c->why_len, sizeof r->why - c->why_len));
    const int full_why = c->why_len == LINEIO_WHY_LEN;
    static tokens_t t;
    tokenize(line, &t);
    const size_t ntok = t.n;
    const char *first = line;
    while (is_blank(*first)) first++;
    switch (r->st) {
    case LINEIO_OK:
        FUZZ_CHECK(r->n_got == ntok && ntok >= c->n_min && ntok <= cap);
        for (size_t i = 0; i < ntok; i++) {
            double v;
            int erange;
            FUZZ_CHECK(strtod_whole(t.s[i], t.len[i], &v, &erange));
            FUZZ_CHECK(isfinite(r->out[i]) && memcmp(&v, &r->out[i], sizeof v) == 0);
        }
        break;
    case LINEIO_SKIP:
        FUZZ_CHECK(*first == '\0' || *first == '#');
        FUZZ_CHECK(r->n_got == 0);
        break;
    case LINEIO_ECOUNT: {
        FUZZ_CHECK(*first != '\0' && *first != '#' && r->n_got == 0);
        FUZZ_CHECK(ntok < c->n_min || ntok > cap);
        if (full_why) {
            char got[40];
            snprintf(got, sizeof got, "got %zu", ntok);
            FUZZ_CHECK(strstr(r->why, got) != NULL);
        }
        break;
    }
    case LINEIO_ENUMBER:
    case LINEIO_ENONFINITE: {
        FUZZ_CHECK(*first != '\0' && *first != '#' && r->n_got == 0);
        if (c->why_len > 0) FUZZ_CHECK(memchr(r->why, '\0', c->why_len) != NULL && (c->why_len == 1 || r->why[0] != '\0'));
        /* some field is not a plain finite decimal; with the whole message, the one named is the first such */
        size_t bad = ntok;
        for (size_t i = 0; i < ntok && bad == ntok; i++)
            if (!good_token(t.s[i], t.len[i])) bad = i;
        FUZZ_CHECK(bad < ntok);
        if (full_why) {
            unsigned long field = 0;
            FUZZ_CHECK(sscanf(r->why, "field %lu ", &field) == 1);
            FUZZ_CHECK(field >= 1 && field <= ntok);
            FUZZ_CHECK(!good_token(t.s[field - 1], t.len[field - 1]));
            for (size_t i = 0; i + 1 < field; i++) {
                double v;
                int erange;
                FUZZ_CHECK(strtod_whole(t.s[i], t.len[i], &v, &erange) && isfinite(v));
            }
        }
        break;
    }
    case LINEIO_EOF:
    case LINEIO_ETOOLONG:
    case LINEIO_EIO:
    default:
        FUZZ_CHECK(r->st == LINEIO_OK); /* lineio_parse returns none of these */
        break;
    }
    if (r->st < 0 && c->why_len > 0) FUZZ_CHECK(memchr(r->why, '\0', c->why_len) != NULL);
    /* a record of plain finite decimals, as many as asked for, is never refused */
    if (ntok > 0 && *first != '#' && ntok >= c->n_min && ntok <= cap) {
        int all_good = 1;
        for (size_t i = 0; i < ntok && all_good; i++) all_good = good_token(t.s[i], t.len[i]);
        if (all_good) FUZZ_CHECK(r->st == LINEIO_OK);
    }
}

/* A record printed with lineio_print parses back to the same bits. */
static void check_print(const result_t *r)
{
    static char text[LINEIO_MAX_FIELDS * 32 + 8];
    static FILE *f; /* kept open: no allocation per call */
    if (f == NULL) f = fmemopen(text, sizeof text, "w");
    FUZZ_CHECK(f != NULL);
    rewind(f);
    lineio_print(f, r->out, r->n_got);
    FUZZ_CHECK(fflush(f) == 0 && !ferror(f));
    const long len = ftell(f);
    FUZZ_CHECK(len > 0 && (size_t)len < sizeof text && text[len - 1] == '\n');
    text[len] = '\0';
    double back[LINEIO_MAX_FIELDS];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    FUZZ_CHECK(lineio_parse(text, back, r->n_got, r->n_got, &n, why, sizeof why) == (r->n_got ? LINEIO_OK : LINEIO_SKIP));
    FUZZ_CHECK(n == r->n_got && memcmp(back, r->out, n * sizeof back[0]) == 0);
}

/* lineio_next over the whole input against a line-by-line model. */
static void check_stream(FILE *f, const uint8_t *data, size_t size, const cfg_t *c, int every_cfg)
{
    static char line[LINEIO_MAX_LINE + 1];
    rewind(f);
    static lineio_reader_t rd;
    lineio_init(&rd, f);
    size_t off = 0;
    long line_no = 0;
    for (size_t rec = 0; rec <= size + 1; rec++) {
        /* the model: the next line that is not skipped, and what reading it must give */
        result_t want;
        int expect_eof = 0, nul_line = 0;
        for (;;) {
            if (off >= size) {
                expect_eof = 1;
                break;
            }
            const uint8_t *nl = memchr(data + off, '\n', size - off);
            const size_t len = nl ? (size_t)(nl - (data + off)) : size - off;
            const int has_nul = memchr(data + off, '\0', len) != NULL;
            line_no++;
            want.n_got = 0;
            nul_line = 0;
            if (len >= LINEIO_MAX_LINE) {
                want.st = LINEIO_ETOOLONG;
            } else if (has_nul) {
                want.st = LINEIO_ENUMBER;
                nul_line = 1;
            } else {
                memcpy(line, data + off, len);
                line[len] = '\0';
                run_parse(line, c, &want);
                for (size_t k = 0; every_cfg && k < N_CFGS; k++) { /* the line's checks, once */
                    static result_t other;
                    const result_t *res = &want;
                    if (&CFGS[k] != c) {
                        run_parse(line, &CFGS[k], &other);
                        res = &other;
                    }
                    check_parse(line, &CFGS[k], res);
                    if (res->st == LINEIO_OK) check_print(res);
                }
            }
            off += len + (nl ? 1 : 0);
            if (want.st != LINEIO_SKIP) break;
        }
        result_t got;
        memset(got.out, CANARY, sizeof got.out);
        memset(got.why, CANARY, sizeof got.why);
        got.n_got = 0;
        got.st = lineio_next(&rd, got.out, c->n_min, c->n_max, &got.n_got, c->why_len ? got.why : NULL, c->why_len);
        if (expect_eof) {
            FUZZ_CHECK(got.st == LINEIO_EOF);
            break;
        }
        FUZZ_CHECK(got.st == want.st && rd.line_no == line_no);
        FUZZ_CHECK(untouched(got.why + c->why_len, sizeof got.why - c->why_len));
        if (got.st < 0 && c->why_len > 0) FUZZ_CHECK(memchr(got.why, '\0', c->why_len) != NULL);
        if (got.st == LINEIO_ETOOLONG && c->why_len == LINEIO_WHY_LEN) FUZZ_CHECK(strstr(got.why, "longer than") != NULL);
        if (nul_line) {
            if (c->why_len == LINEIO_WHY_LEN) FUZZ_CHECK(strstr(got.why, "NUL") != NULL);
        } else if (got.st == LINEIO_OK) {
            FUZZ_CHECK(got.n_got == want.n_got && memcmp(got.out, want.out, sizeof got.out) == 0);
        } else if (got.st != LINEIO_ETOOLONG && c->why_len > 0) {
            FUZZ_CHECK(strcmp(got.why, want.why) == 0);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = size ? fmemopen((void *)(uintptr_t)data, size, "r") : fopen("/dev/null", "r");
    FUZZ_CHECK(f != NULL);
    /* the stream twice (the reading does not depend on the limits); every line checked with every CFGS in the first */
    check_stream(f, data, size, &CFGS[0], 1);
    check_stream(f, data, size, &CFGS[1], 0);
    fclose(f);
    return 0;
}
