/* fuzz_csvread.c - libFuzzer: the CSV log reader (csvr_open, csvr_next, csvr_col, csvr_num, csvr_text) against a line model */
/* SPDX-License-Identifier: MIT */
#include "tests/fuzz/fuzz_util.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>

#include "host_sim/csvread.h"

/*
 * Input: the bytes of a CSV log file. The reader is checked line by line against a model
 * of the file (lines end at '\n', one trailing CR dropped):
 *  - csvr_open succeeds iff the first line is short enough, has no NUL byte, at most
 *    CSVR_MAX_COLS fields and no empty name; the names joined with ',' give the line back;
 *    csvr_col finds each name's first column, and nothing for a name with a ','.
 *  - csvr_next skips exactly the blank lines, and a record's fields joined with ',' give its
 *    line back; it refuses (with "FILE:LINE: ") only a line that is too long, holds a NUL
 *    byte or has another field count than the header; it ends with 0 after the last line.
 *  - csvr_num gives 0 and a finite value or NaN (NaN for an empty cell); a plain finite
 *    decimal is read as strtod reads it; a refusal names the file, line and column.
 * A NUL byte is refused wherever it is, the last line of a file that does not end in '\n'
 * included.
 */

#define LONGEST (CSVR_MAX_LINE - 2) /* the longest line the reader takes, newline excluded */

typedef struct {
    const uint8_t *s; /* the line, without '\n' and without one trailing CR */
    size_t len;       /* its length before the CR is dropped and the newline */
    size_t text_len;  /* its length after the CR is dropped */
    int has_nl, has_nul;
} mline_t;

/* The model's next line from *off; 0 at the end of the data. */
static int next_line(const uint8_t *data, size_t size, size_t *off, mline_t *l)
{
    if (*off >= size) return 0;
    const uint8_t *p = data + *off;
    const uint8_t *nl = memchr(p, '\n', size - *off);
    l->s = p;
    l->len = nl ? (size_t)(nl - p) : size - *off;
    l->has_nl = nl != NULL;
    l->has_nul = memchr(p, '\0', l->len) != NULL;
    l->text_len = l->len > 0 && p[l->len - 1] == '\r' ? l->len - 1 : l->len;
    *off += l->len + (nl ? 1 : 0);
    return 1;
}

/* A line with a NUL byte is refused wherever the NUL is (the reader reads byte by byte), the
 * unterminated last line included: no line is ever cut short at a NUL. */
static int nul_may_end(const mline_t *l) { (void)l; return 0; }

/* The length of the text the reader should see for this line: text_len; where nul_may_end, the
 * text before the NUL, one trailing CR dropped. */
static size_t seen_len(const mline_t *l)
{
    if (!nul_may_end(l)) return l->text_len;
    size_t n = (size_t)((const uint8_t *)memchr(l->s, '\0', l->len) - l->s);
    if (n > 0 && l->s[n - 1] == '\r') n--;
    return n;
}

/* Fields joined with ',' equal the model line (the reader took a line with a NUL byte only where nul_may_end). */
static void check_join(const char *const *field, int n, const mline_t *l)
{
    FUZZ_CHECK(!l->has_nul || nul_may_end(l));
    const size_t want = seen_len(l);
    size_t pos = 0;
    for (int i = 0; i < n; i++) {
        const size_t fl = strlen(field[i]);
        FUZZ_CHECK(pos + fl <= want && memcmp(l->s + pos, field[i], fl) == 0);
        pos += fl;
        if (i + 1 < n) {
            FUZZ_CHECK(pos < want && l->s[pos] == ',');
            pos++;
        }
    }
    FUZZ_CHECK(pos == want);
}

/* Fields of the model line: its commas + 1. */
static size_t model_fields(const mline_t *l)
{
    size_t n = 1;
    const size_t len = seen_len(l);
    for (size_t i = 0; i < len; i++) n += l->s[i] == ',';
    return n;
}

/* Has the model line an empty field? */
static int model_empty_field(const mline_t *l)
{
    size_t flen = 0;
    const size_t len = seen_len(l);
    for (size_t i = 0; i < len; i++) {
        if (l->s[i] != ',') {
            flen++;
            continue;
        }
        if (flen == 0) return 1;
        flen = 0;
    }
    return flen == 0;
}

/* a plain decimal (fuzz_util.h), sign + or - */
static int plain_decimal(const char *s) { return fuzz_plain_decimal(s, strlen(s), 1); }

static void check_fields(csvr_t *r, const char *path)
{
    char where[96];
    snprintf(where, sizeof where, "%s:%lu: ", path, r->line);
    for (int col = -1; col <= r->ncols; col++) {
        const char *text = csvr_text(r, col);
        double v = 1.0;
        const int rc = csvr_num(r, col, &v);
        if (col < 0 || col == r->ncols) {
            FUZZ_CHECK(rc == 0 && isnan(v) && text[0] == '\0');
            continue;
        }
        FUZZ_CHECK(text == r->field[col]);
        if (rc == 0) {
            FUZZ_CHECK(isfinite(v) || isnan(v));
            if (text[0] == '\0') FUZZ_CHECK(isnan(v));
        } else {
            FUZZ_CHECK(rc == -1 && fuzz_starts(r->err, where));
            char name[CSVR_ERR_LEN];
            snprintf(name, sizeof name, "column '%s'", r->name[col]);
            FUZZ_CHECK(strstr(r->err, name) != NULL || strlen(r->err) == CSVR_ERR_LEN - 1);
        }
        if (plain_decimal(text)) {
            errno = 0;
            const double x = strtod(text, NULL);
            if (errno == 0 && isfinite(x)) FUZZ_CHECK(rc == 0 && memcmp(&x, &v, sizeof x) == 0);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static csvr_t r;
    const char *path = fuzz_file(data, size);
    size_t off = 0;
    mline_t l;
    const int have_head = next_line(data, size, &off, &l);
    const int rc = csvr_open(&r, path);
    FUZZ_CHECK(rc == 0 || rc == -1);
    if (rc != 0) {
        FUZZ_CHECK(fuzz_starts(r.err, path) && r.err[strlen(path)] == ':');
        if (have_head) {
            FUZZ_CHECK(l.len > LONGEST || (l.has_nul && !nul_may_end(&l)) || model_fields(&l) > CSVR_MAX_COLS ||
                       model_empty_field(&l));
        }
        csvr_close(&r);
        return 0;
    }
    FUZZ_CHECK(have_head && l.len <= LONGEST && r.line == 1);
    FUZZ_CHECK(r.ncols >= 1 && r.ncols <= CSVR_MAX_COLS && (size_t)r.ncols == model_fields(&l));
    check_join(r.name, r.ncols, &l);
    for (int i = 0; i < r.ncols; i++) {
        FUZZ_CHECK(r.name[i][0] != '\0' && strchr(r.name[i], ',') == NULL);
        const int c = csvr_col(&r, r.name[i]);
        FUZZ_CHECK(c >= 0 && c <= i && strcmp(r.name[c], r.name[i]) == 0);
        for (int j = 0; j < c; j++) FUZZ_CHECK(strcmp(r.name[j], r.name[i]) != 0);
    }
    FUZZ_CHECK(csvr_col(&r, "no,such") == -1 && csvr_col(&r, "") == -1);

    unsigned long line = 1;
    for (size_t rec = 0; rec <= size; rec++) {
        const int st = csvr_next(&r);
        FUZZ_CHECK(st == 1 || st == 0 || st == -1);
        if (st == 0) {
            /* every line left was blank */
            while (next_line(data, size, &off, &l)) {
                FUZZ_CHECK((!l.has_nul || nul_may_end(&l)) && seen_len(&l) == 0);
                line++;
            }
            FUZZ_CHECK(r.line == line);
            break;
        }
        /* blank lines up to the one read */
        int got_line = 0;
        while (next_line(data, size, &off, &l)) {
            line++;
            if (line == r.line) {
                got_line = 1;
                break;
            }
            FUZZ_CHECK((!l.has_nul || nul_may_end(&l)) && seen_len(&l) == 0);
        }
        FUZZ_CHECK(got_line);
        if (st == -1) {
            char where[96];
            snprintf(where, sizeof where, "%s:%lu: ", path, r.line);
            FUZZ_CHECK(fuzz_starts(r.err, where));
            FUZZ_CHECK(l.len > LONGEST || (l.has_nul && !nul_may_end(&l)) || model_fields(&l) != (size_t)r.ncols);
            break;
        }
        FUZZ_CHECK(l.len <= LONGEST && seen_len(&l) > 0);
        check_join(r.field, r.ncols, &l);
        check_fields(&r, path);
    }
    csvr_close(&r);
    return 0;
}
