/* fuzz_optval.c - libFuzzer: the biped-* option values (every function of optval.h) on arbitrary strings */
/* SPDX-License-Identifier: MIT */
#include "tests/fuzz/fuzz_util.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>

#include "host_sim/lineio.h"
#include "host_sim/optval.h"

/*
 * Input: VAL, or VAL NUL A NUL B (the two words of optval_choice; else a few fixed pairs).
 * Every function gets VAL with each range of RANGES (those the commands use, and wider).
 * Invariants, for every call:
 *  - accepted (0): *out is finite, in [lo, hi] (whole for optval_whole), the value strtod
 *    reads from the whole of VAL, and nothing is printed;
 *  - refused (2): *out untouched, and the message "PROG: OPT: 'VAL' is not ..." is printed,
 *    VAL as lineio_quote shows it (control bytes escaped; no control byte in any message);
 *  - a plain finite decimal in range (no sign but '-', no blanks, no hex) is accepted;
 *  - optval_num_or_exit returns the accepted value or prints "PROG: OPT 'VAL': expected a
 *    number in [LO, HI]" and exits with 2 (exit is caught: linked with --wrap=exit).
 * stderr is pointed at a memory buffer while the functions run, to read what they print.
 */

static const char PROG[] = "biped-fuzz";
static const char OPT[] = "--opt";

static const struct {
    double lo, hi;
} RANGES[] = {
    {-1e9, 1e9}, {1.0, 1e6},   {1e-3, 100.0}, {0.0, 100.0},   {0.0, 0.0},           {1e-16, 1e-2},
    {-0.5, 0.5}, {100, 100000}, {0, 9007199254740992.0}, {-1.7976931348623157e308, 1.7976931348623157e308},
};
#define N_RANGES (sizeof RANGES / sizeof RANGES[0])

static const char *const WORDS[][2] = {{"on", "off"}, {"fixed", "float"}, {"A", "B"}, {"same", "same"}};

/* --- what the functions print, and their exit ------------------------------------------- */
#define MSG_MAX (3 * FUZZ_TEXT_MAX)
static char msg[MSG_MAX + 1];
static size_t msg_len;
static FILE *msg_file;
static FILE *real_stderr;

static void capture_begin(void)
{
    if (msg_file == NULL) {
        msg_file = fmemopen(msg, sizeof msg, "w");
        FUZZ_CHECK(msg_file != NULL);
    }
    rewind(msg_file);
    real_stderr = stderr;
    fuzz_report_stream = real_stderr;
    stderr = msg_file;
}

static void capture_end(void)
{
    fflush(msg_file);
    const long n = ftell(msg_file);
    stderr = real_stderr;
    FUZZ_CHECK(n >= 0 && (size_t)n < sizeof msg);
    msg_len = (size_t)n;
    msg[msg_len] = '\0';
}

/* exit() from optval_num_or_exit comes here (the link wraps exit) and returns to the caller of catch_exit */
static jmp_buf exit_jump;
static volatile int exit_armed, exit_status;
void __real_exit(int status) __attribute__((noreturn));
void __wrap_exit(int status) __attribute__((noreturn));
void __wrap_exit(int status)
{
    if (exit_armed) {
        exit_armed = 0;
        exit_status = status;
        longjmp(exit_jump, 1);
    }
    __real_exit(status);
}

/* --- checks --------------------------------------------------------------------------------- */
/* The message printed is "PROG: OPT: 'VAL' is not " + something + " (try --help)\n". */
/* Whether text starts with val as a message shows it, followed by after: lineio_quote's escaping
 * (control bytes as \xNN, a backslash doubled), either whole or cut and ended with "...". */
static int shows_value_then(const char *text, const char *val, const char *after)
{
    static char q[4 * 2048 + 8];
    lineio_quote(q, sizeof q, val);
    const size_t ql = strlen(q), al = strlen(after);
    if (memcmp(text, q, ql) == 0 && strncmp(text + ql, after, al) == 0) return 1;
    for (size_t k = ql; k-- > 0;) /* a cut: a prefix of the quoting, then "..." */
        if (memcmp(text, q, k) == 0 && strncmp(text + k, "...", 3) == 0 && strncmp(text + k + 3, after, al) == 0) return 1;
    return 0;
}

/* no control byte but the final newline (0x7f is printed as it is, as terminals ignore it) */
static int printable(void)
{
    for (size_t i = 0; i + 1 < msg_len; i++)
        if ((unsigned char)msg[i] < 0x20) return 0;
    return msg_len > 0 && msg[msg_len - 1] == '\n';
}

static void check_bad_msg(const char *val)
{
    char head[128];
    snprintf(head, sizeof head, "%s: %s: '", PROG, OPT);
    FUZZ_CHECK(fuzz_starts(msg, head)); /* the value is escaped (below); optval_choice's words are the program's */
    const char *v = val ? val : "(missing)";
    const size_t hl = strlen(head);
    FUZZ_CHECK(val == NULL ? fuzz_starts(msg + hl, v) && fuzz_starts(msg + hl + strlen(v), "' is not ")
                           : shows_value_then(msg + hl, val, "' is not "));
    FUZZ_CHECK(msg_len >= 14 && strcmp(msg + msg_len - 14, " (try --help)\n") == 0);
}

/* strtod of the whole string, finite; in *v */
static int whole_number(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && isfinite(*v);
}

/* a plain decimal (fuzz_util.h, sign '-' only), finite: the numbers every command must take */
static int plain_decimal(const char *s, double *v)
{
    if (!fuzz_plain_decimal(s, strlen(s), 0)) return 0;
    errno = 0;
    *v = strtod(s, NULL);
    return errno == 0 && isfinite(*v);
}

static const double UNTOUCHED = -7.25e77;

static void check_num(const char *val, double lo, double hi)
{
    double out = UNTOUCHED, v = 0.0;
    capture_begin();
    const int rc = optval_num(PROG, OPT, val, lo, hi, &out);
    capture_end();
    if (rc == 0) {
        FUZZ_CHECK(val != NULL && msg_len == 0 && isfinite(out) && out >= lo && out <= hi);
        FUZZ_CHECK(whole_number(val, &v) && memcmp(&v, &out, sizeof v) == 0);
    } else {
        FUZZ_CHECK(rc == 2 && memcmp(&out, &UNTOUCHED, sizeof out) == 0);
        check_bad_msg(val);
        FUZZ_CHECK(strstr(msg, "' is not a number in [") != NULL);
    }
    if (val != NULL && plain_decimal(val, &v) && v >= lo && v <= hi) FUZZ_CHECK(rc == 0);
}

static void check_whole(const char *val, double lo, double hi)
{
    double out = UNTOUCHED, v = 0.0;
    capture_begin();
    const int rc = optval_whole(PROG, OPT, val, lo, hi, &out);
    capture_end();
    if (rc == 0) {
        FUZZ_CHECK(val != NULL && msg_len == 0 && isfinite(out) && out >= lo && out <= hi && out == floor(out));
        FUZZ_CHECK(whole_number(val, &v) && memcmp(&v, &out, sizeof v) == 0);
    } else {
        FUZZ_CHECK(rc == 2);
        FUZZ_CHECK(memcmp(&out, &UNTOUCHED, sizeof out) == 0); /* a refusal leaves the output alone */
        check_bad_msg(val);
        FUZZ_CHECK(strstr(msg, "' is not a whole number in [") != NULL);
    }
    if (val != NULL && plain_decimal(val, &v) && v >= lo && v <= hi && v == floor(v)) FUZZ_CHECK(rc == 0);
}

static void check_choice(const char *val, const char *a, const char *b)
{
    int out = -77;
    capture_begin();
    const int rc = optval_choice(PROG, OPT, val, a, b, &out);
    capture_end();
    const int is_a = val != NULL && strcmp(val, a) == 0, is_b = val != NULL && strcmp(val, b) == 0;
    if (rc == 0) {
        FUZZ_CHECK(msg_len == 0 && ((out == 0 && is_a) || (out == 1 && is_b && !is_a)));
    } else {
        FUZZ_CHECK(rc == 2 && out == -77 && !is_a && !is_b);
        check_bad_msg(val);
    }
}

static void check_or_exit(const char *val, double lo, double hi)
{
    volatile double got = UNTOUCHED;
    volatile int jumped = 0;
    exit_status = -1;
    capture_begin();
    if (setjmp(exit_jump) == 0) {
        exit_armed = 1;
        got = optval_num_or_exit(PROG, OPT, val, lo, hi);
        exit_armed = 0;
    } else {
        jumped = 1;
    }
    capture_end();
    double v = 0.0;
    const double out = got;
    if (jumped == 0) {
        FUZZ_CHECK(msg_len == 0 && isfinite(out) && out >= lo && out <= hi);
        char *end;
        v = strtod(val, &end);
        FUZZ_CHECK(end != val && *end == '\0' && memcmp(&v, &out, sizeof v) == 0);
    } else {
        FUZZ_CHECK(exit_status == 2);
        char head[96];
        snprintf(head, sizeof head, "%s: %s '", PROG, OPT);
        const size_t hl = strlen(head);
        FUZZ_CHECK(fuzz_starts(msg, head) && printable() && shows_value_then(msg + hl, val, "': expected a number in ["));
    }
    if (plain_decimal(val, &v) && v >= lo && v <= hi) FUZZ_CHECK(jumped == 0);
}

static void check_unknown(const char *val, int argi)
{
    capture_begin();
    const int rc = optval_unknown(PROG, val, argi);
    capture_end();
    char head[64], tail[64];
    snprintf(head, sizeof head, "%s: unknown option '", PROG);
    snprintf(tail, sizeof tail, "' (argument %d; try --help)\n", argi);
    const size_t hl = strlen(head), tl = strlen(tail);
    FUZZ_CHECK(rc == 2 && fuzz_starts(msg, head) && printable() && msg_len >= hl + tl);
    FUZZ_CHECK(strcmp(msg + msg_len - tl, tail) == 0 && shows_value_then(msg + hl, val, tail));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > FUZZ_TEXT_MAX) return 0;
    const char *val = fuzz_text(data, size);
    const size_t vl = strlen(val);
    for (size_t i = 0; i < N_RANGES; i++) {
        check_num(val, RANGES[i].lo, RANGES[i].hi);
        check_whole(val, RANGES[i].lo, RANGES[i].hi);
        check_or_exit(val, RANGES[i].lo, RANGES[i].hi);
    }
    if (vl == 0) { /* an option given without its value */
        check_num(NULL, 0.0, 1.0);
        check_whole(NULL, 0.0, 1.0);
        check_choice(NULL, "on", "off");
    }
    /* VAL NUL A NUL B: the two words from the input (fuzz_text keeps every byte, NUL-terminated) */
    if (vl + 1 < size) {
        const char *a = val + vl + 1;
        const size_t al = strlen(a);
        if ((size_t)(a - val) + al + 1 < size) check_choice(val, a, a + al + 1);
    }
    for (size_t i = 0; i < sizeof WORDS / sizeof WORDS[0]; i++) check_choice(val, WORDS[i][0], WORDS[i][1]);
    check_choice(val, val, "other");
    check_unknown(val, (int)(size % 100));
    return 0;
}
