/* test_lineio.c - the line parser of the host commands: records, skips, every error kind, line numbers, the number syntax */
/* SPDX-License-Identifier: MIT */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host_sim/lineio.h"

static void test_parse_accepts_blank_separated_numbers(void **state)
{
    (void)state;
    double v[8];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    assert_int_equal(lineio_parse("  1 -2.5\t3e2 .5 -0 \r", v, 5, 5, &n, why, sizeof why), LINEIO_OK);
    assert_int_equal(n, 5);
    assert_true(v[0] == 1.0 && v[1] == -2.5 && v[2] == 300.0 && v[3] == 0.5 && v[4] == 0.0);
    assert_int_equal(lineio_parse("1 2", v, 1, 3, &n, why, sizeof why), LINEIO_OK);
    assert_int_equal(n, 2);
}

static void test_parse_skips_blank_and_comment_lines(void **state)
{
    (void)state;
    double v[2];
    size_t n = 9;
    assert_int_equal(lineio_parse("", v, 1, 1, &n, NULL, 0), LINEIO_SKIP);
    assert_int_equal(lineio_parse(" \t\r", v, 1, 1, &n, NULL, 0), LINEIO_SKIP);
    assert_int_equal(lineio_parse("  # 1 2", v, 1, 1, &n, NULL, 0), LINEIO_SKIP);
    assert_int_equal(n, 0);
}

static void test_parse_names_each_error(void **state)
{
    (void)state;
    double v[4];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    assert_int_equal(lineio_parse("1 2", v, 3, 3, &n, why, sizeof why), LINEIO_ECOUNT);
    assert_string_equal(why, "expected 3 numbers, got 2");
    assert_int_equal(lineio_parse("1 2 3 4", v, 3, 3, &n, why, sizeof why), LINEIO_ECOUNT);
    assert_string_equal(why, "expected 3 numbers, got 4");
    assert_int_equal(lineio_parse("1", v, 2, 3, &n, why, sizeof why), LINEIO_ECOUNT);
    assert_string_equal(why, "expected 2 to 3 numbers, got 1");
    assert_int_equal(lineio_parse("1 2x 3", v, 3, 3, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_string_equal(why, "field 2 \"2x\" is not a number");
    assert_int_equal(lineio_parse("1,2 3 4", v, 3, 3, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_int_equal(lineio_parse("1 2 3 # note", v, 3, 3, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_int_equal(lineio_parse("1 inf 3", v, 3, 3, &n, why, sizeof why), LINEIO_ENONFINITE);
    assert_string_equal(why, "field 2 \"inf\" is not finite");
    assert_int_equal(lineio_parse("nan 2 3", v, 3, 3, &n, why, sizeof why), LINEIO_ENONFINITE);
    assert_int_equal(lineio_parse("1 2 -1e999", v, 3, 3, &n, why, sizeof why), LINEIO_ENONFINITE);
    /* hex by accident (strtod takes it): not a number */
    assert_int_equal(lineio_parse("0x10 2 3", v, 3, 3, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_string_equal(why, "field 1 \"0x10\" is not a number");
    /* control bytes are named, not echoed */
    assert_int_equal(lineio_parse("1 \033[2J 3", v, 3, 3, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_string_equal(why, "field 2 \"\\x1b[2J\" is not a number");
    /* a huge token does not overflow anything and is still named (truncated) */
    char big[300];
    memset(big, '7', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    assert_int_equal(lineio_parse(big, v, 1, 1, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_non_null(strstr(why, "..."));
}

static void test_reader_numbers_lines_and_continues_after_errors(void **state)
{
    (void)state;
    static char text[] = "# header\n1 2\n\nbad 2\n3 4\n5\n6 7";
    FILE *f = fmemopen(text, strlen(text), "r");
    assert_non_null(f);
    lineio_reader_t r;
    lineio_init(&r, f);
    double v[2];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_OK);
    assert_true(r.line_no == 2 && v[0] == 1.0 && v[1] == 2.0);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_true(r.line_no == 4);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_OK);
    assert_true(r.line_no == 5 && v[0] == 3.0);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_ECOUNT);
    assert_true(r.line_no == 6);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_OK); /* no final newline */
    assert_true(r.line_no == 7 && v[1] == 7.0);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_EOF);
    fclose(f);
}

static void test_reader_rejects_long_lines_and_nul_bytes(void **state)
{
    (void)state;
    static char text[LINEIO_MAX_LINE + 64];
    memset(text, ' ', LINEIO_MAX_LINE + 10);
    text[0] = '1';
    size_t len = LINEIO_MAX_LINE + 10;
    text[len++] = '\n';
    memcpy(text + len, "1 2\n3\0 4\n5 6\n", 13);
    len += 13;
    FILE *f = fmemopen(text, len, "r");
    assert_non_null(f);
    lineio_reader_t r;
    lineio_init(&r, f);
    double v[2];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_ETOOLONG);
    assert_true(r.line_no == 1);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_OK);
    assert_true(r.line_no == 2 && v[1] == 2.0);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_ENUMBER);
    assert_true(r.line_no == 3);
    assert_string_equal(why, "line contains a NUL byte");
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_OK);
    assert_true(r.line_no == 4 && v[0] == 5.0);
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_EOF);
    fclose(f);
}

static void test_number_syntax(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        lineio_status_t want;
        double value;
    } cases[] = {
        {"0", LINEIO_OK, 0.0},          {"-12", LINEIO_OK, -12.0},     {"+3.5", LINEIO_OK, 3.5},
        {"5.", LINEIO_OK, 5.0},         {".25", LINEIO_OK, 0.25},      {"1e3", LINEIO_OK, 1000.0},
        {"2.5E-1", LINEIO_OK, 0.25},    {"1e-400", LINEIO_OK, 0.0},    {"-0.0e+0", LINEIO_OK, 0.0},
        {"", LINEIO_ENUMBER, 0},        {" 1", LINEIO_ENUMBER, 0},     {"1 ", LINEIO_ENUMBER, 0},
        {"0x10", LINEIO_ENUMBER, 0},    {"0X1p3", LINEIO_ENUMBER, 0},  {"1.5x", LINEIO_ENUMBER, 0},
        {".", LINEIO_ENUMBER, 0},       {"-", LINEIO_ENUMBER, 0},      {"1e", LINEIO_ENUMBER, 0},
        {"1e+", LINEIO_ENUMBER, 0},     {"e5", LINEIO_ENUMBER, 0},     {"--1", LINEIO_ENUMBER, 0},
        {"1,5", LINEIO_ENUMBER, 0},     {"\t2", LINEIO_ENUMBER, 0},    {"nanx", LINEIO_ENUMBER, 0},
        {"inf", LINEIO_ENONFINITE, 0},  {"-Infinity", LINEIO_ENONFINITE, 0}, {"NaN", LINEIO_ENONFINITE, 0},
        {"+nan", LINEIO_ENONFINITE, 0}, {"1e999", LINEIO_ENONFINITE, 0}, {"-1e309", LINEIO_ENONFINITE, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double v = 42.0;
        const lineio_status_t st = lineio_number(cases[i].text, &v);
        if (st != cases[i].want) fail_msg("'%s': status %d, want %d", cases[i].text, st, cases[i].want);
        if (st == LINEIO_OK && v != cases[i].value) fail_msg("'%s': %g, want %g", cases[i].text, v, cases[i].value);
        if (st != LINEIO_OK && v != 42.0) fail_msg("'%s': *out changed on error", cases[i].text);
    }
}

static void test_quote_escapes_and_cuts(void **state)
{
    (void)state;
    char q[16];
    assert_string_equal(lineio_quote(q, sizeof q, "abc"), "abc");
    assert_string_equal(lineio_quote(q, sizeof q, "a\tb\\c\001"), "a\\x09b\\\\c\\x01");
    assert_string_equal(lineio_quote(q, sizeof q, "\xc3\xa9"), "\\xc3\\xa9");
    assert_string_equal(lineio_quote(q, sizeof q, "0123456789abcdef"), "0123456789ab...");
    assert_string_equal(lineio_quote(q, sizeof q, "0123456789abcde"), "0123456789abcde");
    assert_string_equal(lineio_quote(q, sizeof q, "0123456789a\033b"), "0123456789a..."); /* an escape is not split */
}

/* A line with no newline at all (/dev/zero, a binary file) is not read without end. */
static void test_reader_gives_up_on_an_endless_line(void **state)
{
    (void)state;
    const size_t len = (size_t)LINEIO_MAX_SKIP + 100;
    char *text = malloc(len);
    assert_non_null(text);
    memset(text, 'x', len);
    FILE *f = fmemopen(text, len, "r");
    assert_non_null(f);
    lineio_reader_t r;
    lineio_init(&r, f);
    double v[2];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    assert_int_equal(lineio_next(&r, v, 2, 2, &n, why, sizeof why), LINEIO_EIO);
    assert_int_equal(r.line_no, 1);
    assert_non_null(strstr(why, "no end of line"));
    assert_true(ftell(f) <= LINEIO_MAX_SKIP + 1); /* stopped there, not at the end of the input */
    fclose(f);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_accepts_blank_separated_numbers),
        cmocka_unit_test(test_parse_skips_blank_and_comment_lines),
        cmocka_unit_test(test_parse_names_each_error),
        cmocka_unit_test(test_reader_numbers_lines_and_continues_after_errors),
        cmocka_unit_test(test_reader_rejects_long_lines_and_nul_bytes),
        cmocka_unit_test(test_number_syntax),
        cmocka_unit_test(test_quote_escapes_and_cuts),
        cmocka_unit_test(test_reader_gives_up_on_an_endless_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
