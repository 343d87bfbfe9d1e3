/* test_fw_names.c - the text of every firmware state, fault code and error code: distinct, and a value out of range named as unknown */
/* SPDX-License-Identifier: MIT */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/fw.h"

/* each name non-empty and different from the others and from the unknown text */
static void distinct(const char *const *names, size_t n, const char *unknown)
{
    for (size_t i = 0; i < n; i++) {
        assert_non_null(names[i]);
        assert_true(names[i][0] != '\0');
        assert_string_not_equal(names[i], unknown);
        for (size_t j = 0; j < i; j++) assert_string_not_equal(names[i], names[j]);
    }
}

static void test_state_names(void **state)
{
    (void)state;
    const char *n[4] = {fw_state_name(FW_STATE_INIT), fw_state_name(FW_STATE_IDLE), fw_state_name(FW_STATE_WALK),
                        fw_state_name(FW_STATE_FAULT)};
    assert_string_equal(n[0], "init");
    assert_string_equal(n[2], "walk");
    assert_string_equal(n[3], "fault");
    distinct(n, 4, "unknown state");
    assert_string_equal(fw_state_name((fw_state_t)4), "unknown state");
}

static void test_fault_names(void **state)
{
    (void)state;
    const char *n[FW_FAULT_COUNT];
    for (uint32_t c = 0; c < FW_FAULT_COUNT; c++) n[c] = fw_fault_name(c);
    distinct(n, FW_FAULT_COUNT, "unknown fault");
    assert_string_equal(fw_fault_name(FW_FAULT_NONE), "none");
    assert_string_equal(fw_fault_name(FW_FAULT_DEADLINE), "deadline");
    assert_string_equal(fw_fault_name(FW_FAULT_NUMERIC), "numeric");
    assert_string_equal(fw_fault_name(FW_FAULT_COUNT), "unknown fault");
    assert_string_equal(fw_fault_name(UINT32_MAX), "unknown fault");
}

static void test_strerror(void **state)
{
    (void)state;
    /* every fw_err_t: FW_OK and FW_ENULL .. FW_EGAITRANGE (-2 .. -14) */
    const fw_err_t all[] = {FW_OK,     FW_ENULL,     FW_ETICK,  FW_ECTL,  FW_EGAIN, FW_EUMAX, FW_EDEBOUNCE, FW_ELIMIT,
                            FW_EGAIT, FW_EGAITRANGE, FW_ESTATE, FW_ECMD, FW_EHAL,  FW_EMODEL};
    const size_t n = sizeof all / sizeof all[0];
    const char *s[sizeof all / sizeof all[0]];
    for (size_t i = 0; i < n; i++) s[i] = fw_strerror(all[i]);
    distinct(s, n, "unknown firmware error");
    assert_string_equal(fw_strerror(FW_OK), "ok");
    /* the range texts name the accepted ranges (fw_config_t) */
    assert_non_null(strstr(fw_strerror(FW_ETICK), "[100, 100000]"));
    assert_non_null(strstr(fw_strerror(FW_EUMAX), "(0, 500]"));
    assert_non_null(strstr(fw_strerror(FW_EDEBOUNCE), "[1, 100]"));
    assert_string_equal(fw_strerror((fw_err_t)-1), "unknown firmware error");
    assert_string_equal(fw_strerror((fw_err_t)-15), "unknown firmware error");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_state_names),
        cmocka_unit_test(test_fault_names),
        cmocka_unit_test(test_strerror),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
