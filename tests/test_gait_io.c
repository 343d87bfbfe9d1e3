/* test_gait_io.c - gait files: exact round trip, malformed input gives file:line errors and loads nothing, ranges, what is written is readable, fixed-point conversion */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "host_sim/gait_textbook.h"
#include "host_sim/gait_io.h"

static void test_round_trip_is_exact(void **state)
{
    (void)state;
    gait_t g, back;
    char err[256], path[] = "/tmp/test_gait_io_XXXXXX";
    gait_book(&g);
    g.dtheta1_minus_rad_s = 1.5499;
    g.period_s = 1.0 / 3.0;
    g.facts.delta2 = 0.577;
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(gait_write(path, &g, "round trip\nsecond comment line", err, sizeof err), 0);
    memset(&back, 0x55, sizeof back);
    assert_int_equal(gait_read(path, &back, err, sizeof err), 0);
    remove(path);
    /* %.17g prints every double so that strtod gives back the same bits */
    assert_int_equal(back.degree, 5);
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= 5; i++) assert_true(back.alpha_rad[k][i] == g.alpha_rad[k][i]);
    assert_true(back.theta1_plus_rad == g.theta1_plus_rad && back.theta1_minus_rad == g.theta1_minus_rad);
    assert_true(back.period_s == g.period_s && back.dtheta1_minus_rad_s == 1.5499 && back.facts.delta2 == 0.577);
    assert_string_equal(back.name, "book");
    assert_int_equal(gait_read("/nonexistent/x.gait", &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.gait: cannot open"));
}

#define GOOD_HEAD "degree 3\ntheta1_plus -0.3\ntheta1_minus 0.3\n"
#define GOOD_ALPHA "alpha_torso 0.1 0.2 0.3 0.4\nalpha_swing 0.3 0.1 -0.1 -0.3\n"

static void test_malformed_files_name_the_line(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        const char *expect; /* substring of the message */
    } cases[] = {
        {"# only a comment\n\nfoo 1\n", "t.gait:3: unknown key 'foo'"},
        {"degree 7\n", "t.gait:1: degree must be an integer in 3..6"},
        {"degree 4.5\n", "t.gait:1: degree must be an integer"},
        {"alpha_torso 1 2 3 4\n", "t.gait:1: alpha_torso before 'degree'"},
        {GOOD_HEAD "alpha_torso 0.1 0.2 0.3\n", "t.gait:4: alpha_torso needs 4 numbers (degree 3), got 3"},
        {GOOD_HEAD "alpha_swing 0.1 0.2 zz 0.4\n", "t.gait:4: alpha_swing: 'zz' is not a finite number"},
        {GOOD_HEAD "theta1_plus 0.1\n", "t.gait:4: key 'theta1_plus' given twice"},
        {"degree 3\ntheta1_plus nan\n", "t.gait:2: theta1_plus: 'nan' is not a finite number"},
        {"degree 3\ntheta1_plus 1e999\n", "t.gait:2: theta1_plus: '1e999' is not a finite number"},
        {"degree 3\ntheta1_plus 1 2\n", "t.gait:2: theta1_plus takes exactly one number, got 2"},
        {GOOD_HEAD "alpha_torso 0.1 0.2 0.3 0.4\n", "t.gait: missing required key 'alpha_swing'"},
        {"degree 3\ntheta1_plus 0.3\ntheta1_minus 0.3\n" GOOD_ALPHA, "t.gait:3: theta1_minus - theta1_plus = 0"},
        {GOOD_ALPHA, "t.gait:1: alpha_torso before 'degree'"},
        {GOOD_HEAD GOOD_ALPHA "name has two\n", "t.gait:6: name: one word"},
        {GOOD_HEAD GOOD_ALPHA "name a;b\"c\n", "t.gait:6: name 'a;b\"c' is not 1 to 31 letters, digits or '_'"},
        {GOOD_HEAD GOOD_ALPHA "name abcdefghijabcdefghijabcdefghij12\n", "t.gait:6: name 'abcdefghijabcdefghijabcdefghij12' is not"},
        {GOOD_HEAD GOOD_ALPHA "name \033[2J\n", "t.gait:6: name '\\x1b[2J' is not"},
        /* numbers: decimal only, angles within +-pi, the rate and g fact within their formats */
        {"degree 3\ntheta1_plus 0x1p-2\n", "t.gait:2: theta1_plus: '0x1p-2' is not a finite number"},
        {"degree 3\ntheta1_plus -1e308\n", "t.gait:2: theta1_plus -1e+308 outside [-3.14159, 3.14159] rad"},
        {"degree 3\ntheta1_plus -0.3\ntheta1_minus 3.2\n", "t.gait:3: theta1_minus 3.2 outside [-3.14159, 3.14159] rad"},
        {GOOD_HEAD "alpha_torso 0.1 0.2 4 0.4\n", "t.gait:4: alpha_torso 4 outside [-3.14159, 3.14159] rad"},
        {GOOD_HEAD GOOD_ALPHA "dtheta1_minus 1e6\n", "t.gait:6: dtheta1_minus 1e+06 outside [-32, 32] rad/s"},
        {GOOD_HEAD GOOD_ALPHA "g 1000\n", "t.gait:6: g 1000 outside [0, 100] m/s^2"},
        {GOOD_HEAD GOOD_ALPHA "period inf\n", "t.gait:6: period: 'inf' is not a finite number"},
        {"degree 3\ntheta1_plus \x01\n", "t.gait:2: theta1_plus: '\\x01' is not a finite number"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        gait_t g, before;
        char err[256] = "";
        memset(&g, 0x5a, sizeof g);
        before = g;
        int rc = gait_parse(cases[c].text, "t.gait", &g, err, sizeof err);
        if (rc != -1 || strstr(err, cases[c].expect) == NULL)
            fail_msg("case %zu: rc %d, message '%s', expected '%s'", c, rc, err, cases[c].expect);
        assert_memory_equal(&g, &before, sizeof g); /* loads nothing */
    }
    /* a line longer than the limit, and the good file itself */
    char *big = malloc(3000);
    assert_non_null(big);
    memset(big, ' ', 2999);
    big[2999] = '\0';
    memcpy(big, "degree", 6);
    gait_t g;
    char err[256];
    assert_int_equal(gait_parse(big, "t.gait", &g, err, sizeof err), -1);
    assert_non_null(strstr(err, "t.gait:1: line longer than"));
    free(big);
    assert_int_equal(gait_parse(GOOD_HEAD GOOD_ALPHA "# trailing\n", "t.gait", &g, err, sizeof err), 0);
    assert_true(g.alpha_rad[1][3] == -0.3 && g.degree == 3);
}

/* The writer refuses what its reader would refuse, and reports a failed write. */
static void test_writer_writes_only_what_it_reads(void **state)
{
    (void)state;
    gait_t g;
    char err[256];
    const char *path = "/tmp/test_gait_io_never_written.gait";
    remove(path);
    gait_book(&g);
    snprintf(g.name, sizeof g.name, "a b;c\"d");
    assert_int_equal(gait_write(path, &g, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "not written: name 'a b;c\"d' is not 1 to 31 letters"));
    FILE *f = fopen(path, "r");
    assert_null(f); /* nothing created */
    gait_book(&g);
    g.alpha_rad[1][2] = 4.0;
    assert_int_equal(gait_write(path, &g, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "alpha_swing 4 outside"));
    gait_book(&g);
    g.dtheta1_minus_rad_s = 40.0;
    assert_int_equal(gait_write(path, &g, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "dtheta1_minus 40 outside [-32, 32] rad/s"));
    /* a full device: the failed write is an error naming the file and the reason */
    gait_book(&g);
    assert_int_equal(gait_write("/dev/full", &g, NULL, err, sizeof err), -1);
    assert_string_equal(err, "/dev/full: cannot write: No space left on device");
    assert_int_equal(gait_write_header("/dev/full", &g, "book", "x", "y", err, sizeof err), -1);
    assert_string_equal(err, "/dev/full: cannot write: No space left on device");
    assert_int_equal(gait_name_check("", err, sizeof err), -1);
    assert_int_equal(gait_name_check("abcdefghijabcdefghijabcdefghij1", err, sizeof err), 0); /* 31 */
}

static void on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "test_gait_io: gait_read blocked (FIFO)\n";
    (void)!write(2, msg, sizeof msg - 1);
    _exit(1);
}

/* Only regular files are read: a FIFO would block the open forever, /dev/zero never ends. */
static void test_reader_refuses_what_is_not_a_regular_file(void **state)
{
    (void)state;
    gait_t g;
    char err[256], dir[] = "/tmp/test_gait_io_fifo_XXXXXX", fifo[64];
    assert_non_null(mkdtemp(dir));
    snprintf(fifo, sizeof fifo, "%s/f.gait", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    signal(SIGALRM, on_alarm);
    alarm(20);
    assert_int_equal(gait_read(fifo, &g, err, sizeof err), -1);
    alarm(0);
    assert_non_null(strstr(err, "f.gait: not a regular file (a FIFO)"));
    remove(fifo);
    assert_int_equal(gait_read(dir, &g, err, sizeof err), -1);
    assert_non_null(strstr(err, ": not a regular file (a directory)"));
    rmdir(dir);
    assert_int_equal(gait_read("/dev/zero", &g, err, sizeof err), -1);
    assert_string_equal(err, "/dev/zero: not a regular file (a character device)");
}

static void test_fixed_point_conversion(void **state)
{
    (void)state;
    gait_t g;
    gait_fx_t fx;
    char err[256];
    assert_int_equal(gait_parse(GOOD_HEAD GOOD_ALPHA, "t.gait", &g, err, sizeof err), 0);
    g.alpha_rad[0][0] = 0.5;  /* exactly 2^28 in Q2.29 */
    g.alpha_rad[0][1] = -1.0; /* exactly -2^29 */
    assert_int_equal(gait_to_fx(&g, &fx, err, sizeof err), 0);
    assert_int_equal(fx.alpha_rad[0][0], 1 << 28);
    assert_int_equal(fx.alpha_rad[0][1], -(1 << 29));
    assert_int_equal(fx.alpha_rad[0][4], 0); /* unused entries */
    /* ds/dtheta1 = 1/0.6; Q5.26 within half an LSB of the true value */
    assert_true(fabs(fx.ds_dtheta1_per_rad / 67108864.0 - 1.0 / 0.6) <= 0.5 / 67108864.0);
    assert_int_equal(fx.degree, 3);
    /* the macro the generated headers use agrees with the runtime conversion */
    assert_int_equal(FX_Q2_29(-0.3), fx.theta1_plus_rad);
    g.alpha_rad[1][2] = 3.5; /* beyond +-pi */
    assert_int_equal(gait_to_fx(&g, &fx, err, sizeof err), -1);
    assert_non_null(strstr(err, "outside +-pi"));
}

static void test_header_writer(void **state)
{
    (void)state;
    gait_t g;
    char err[256], path[] = "/tmp/test_gait_hdr_XXXXXX";
    gait_book(&g);
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(gait_write_header(path, &g, "book", "book.gait", "biped-gait --header", err, sizeof err), 0);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char text[8192];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    remove(path);
    assert_non_null(strstr(text, "#define GAIT_BOOK_INIT {"));
    assert_non_null(strstr(text, "GENERATED"));
    assert_non_null(strstr(text, "biped-gait --header"));
    assert_int_equal(gait_write_header(path, &g, "bad name", "x", "y", err, sizeof err), -1);
    /* the command line goes into a C comment: a star-slash or a newline in it must not end it */
    assert_int_equal(gait_write_header(path, &g, "book", "a*/b.gait", "biped-gait --out 'x*/\ny'", err, sizeof err), 0);
    f = fopen(path, "r");
    assert_non_null(f);
    n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    remove(path);
    assert_null(strstr(text, "a*/b"));
    assert_non_null(strstr(text, "Generated from a* /b.gait by: biped-gait --out 'x* /?y'\n"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_is_exact),
        cmocka_unit_test(test_malformed_files_name_the_line),
        cmocka_unit_test(test_writer_writes_only_what_it_reads),
        cmocka_unit_test(test_reader_refuses_what_is_not_a_regular_file),
        cmocka_unit_test(test_fixed_point_conversion),
        cmocka_unit_test(test_header_writer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
