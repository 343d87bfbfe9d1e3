/* test_lineio.c - the line parser of the host commands: records, skips, every error kind, line numbers */
/* SPDX-License-Identifier: MIT */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "lineio.h"

static void test_parse_accepts_blank_separated_numbers(void **state)
{
    (void)state;
    double v[8];
    size_t n = 0;
    char why[LINEIO_WHY_LEN];
    assert_int_equal(lineio_parse("  1 -2.5\t3e2 0x1p-1 -0 \r", v, 5, 5, &n, why, sizeof why), LINEIO_OK);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_accepts_blank_separated_numbers),
        cmocka_unit_test(test_parse_skips_blank_and_comment_lines),
        cmocka_unit_test(test_parse_names_each_error),
        cmocka_unit_test(test_reader_numbers_lines_and_continues_after_errors),
        cmocka_unit_test(test_reader_rejects_long_lines_and_nul_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
