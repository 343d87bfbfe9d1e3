/* fuzz_optval.c - libFuzzer: the biped-* option values (every function of optval.h) on arbitrary strings */
/* SPDX-License-Identifier: MIT */
#include "fuzz_util.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>

#include "../../host_sim/optval.h"

/*
 * Input: VAL, or VAL NUL A NUL B (the two words of optval_choice; else a few fixed pairs).
 * Every function gets VAL with each range of RANGES (those the commands use, and wider).
 * Invariants, for every call:
 *  - accepted (0): *out is finite, in [lo, hi] (whole for optval_whole), the value strtod
 *    reads from the whole of VAL, and nothing is printed;
 *  - refused (2): *out untouched (optval_whole may set it to an in-range value that is not
 *    whole, as documented), and the message "PROG: OPT: 'VAL' is not ..." is printed;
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
static void check_bad_msg(const char *val)
{
    char head[128];
    snprintf(head, sizeof head, "%s: %s: '", PROG, OPT);
    FUZZ_CHECK(fuzz_starts(msg, head));
    const char *v = val ? val : "(missing)";
    const size_t hl = strlen(head), vl = strlen(v);
    FUZZ_CHECK(msg_len > hl + vl && memcmp(msg + hl, v, vl) == 0);
    FUZZ_CHECK(fuzz_starts(msg + hl + vl, "' is not "));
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

/* [-]digits[.digits][e[+-]digits]: the numbers every command must take */
static int plain_decimal(const char *s, double *v)
{
    size_t i = 0, digits = 0;
    if (strlen(s) > 40) return 0;
    if (s[i] == '-') i++;
    while (isdigit((unsigned char)s[i])) i++, digits++;
    if (s[i] == '.') {
        i++;
        while (isdigit((unsigned char)s[i])) i++, digits++;
    }
    if (digits == 0) return 0;
    if (s[i] == 'e' || s[i] == 'E') {
        i++;
        if (s[i] == '+' || s[i] == '-') i++;
        size_t ed = 0;
        while (isdigit((unsigned char)s[i])) i++, ed++;
        if (ed == 0 || ed > 3) return 0;
    }
    if (s[i] != '\0') return 0;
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
        char want[96];
        snprintf(want, sizeof want, "a number in [%g, %g]", lo, hi);
        FUZZ_CHECK(strstr(msg, want) != NULL);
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
        const int set = memcmp(&out, &UNTOUCHED, sizeof out) != 0;
        if (set) FUZZ_CHECK(isfinite(out) && out >= lo && out <= hi && out != floor(out));
        check_bad_msg(val);
        FUZZ_CHECK(strstr(msg, set ? "a whole number" : "a number in [") != NULL);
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
        const size_t hl = strlen(head), vl = strlen(val);
        FUZZ_CHECK(fuzz_starts(msg, head) && msg_len > hl + vl && memcmp(msg + hl, val, vl) == 0);
        char want[120];
        snprintf(want, sizeof want, "': expected a number in [%g, %g]\n", lo, hi);
        FUZZ_CHECK(strcmp(msg + hl + vl, want) == 0);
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
    const size_t hl = strlen(head), vl = strlen(val);
    FUZZ_CHECK(rc == 2 && fuzz_starts(msg, head) && msg_len > hl + vl && memcmp(msg + hl, val, vl) == 0);
    FUZZ_CHECK(strcmp(msg + hl + vl, tail) == 0);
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
