/* test_params.c - parameter validation rejects every non-positive or non-finite field with its own code */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "model.h"

static void test_defaults_are_valid(void **state)
{
    (void)state;
    assert_int_equal(model_params_validate(&MODEL_PARAMS_DEFAULT), MODEL_OK);
    assert_true(MODEL_PARAMS_DEFAULT.r_m == 1.0 && MODEL_PARAMS_DEFAULT.g_m_s2 == 9.81);
}

static void test_each_bad_field_has_its_code(void **state)
{
    (void)state;
    const double bad[] = {0.0, -1.0, (double)NAN, (double)INFINITY, -(double)INFINITY};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        model_params_t p = MODEL_PARAMS_DEFAULT;
        p.r_m = bad[i];
        assert_int_equal(model_params_validate(&p), MODEL_EPARAM_R);
        p = MODEL_PARAMS_DEFAULT;
        p.l_m = bad[i];
        assert_int_equal(model_params_validate(&p), MODEL_EPARAM_L);
        p = MODEL_PARAMS_DEFAULT;
        p.m_kg = bad[i];
        assert_int_equal(model_params_validate(&p), MODEL_EPARAM_M);
        p = MODEL_PARAMS_DEFAULT;
        p.mh_kg = bad[i];
        assert_int_equal(model_params_validate(&p), MODEL_EPARAM_MH);
        p = MODEL_PARAMS_DEFAULT;
        p.mt_kg = bad[i];
        assert_int_equal(model_params_validate(&p), MODEL_EPARAM_MT);
        p = MODEL_PARAMS_DEFAULT;
        p.g_m_s2 = bad[i];
        assert_int_equal(model_params_validate(&p), MODEL_EPARAM_G);
    }
    assert_int_equal(model_params_validate(NULL), MODEL_ENULL);
}

/* The boundary is strict: the smallest positive double and large finite values are
 * accepted, -0.0 is refused; the first bad field in declaration order is reported. */
static void test_boundaries_and_first_bad_field(void **state)
{
    (void)state;
    model_params_t p = MODEL_PARAMS_DEFAULT;
    p.r_m = 4.9e-324;
    p.g_m_s2 = 1e300;
    assert_int_equal(model_params_validate(&p), MODEL_OK);
    p.l_m = -0.0;
    assert_int_equal(model_params_validate(&p), MODEL_EPARAM_L);
    p.m_kg = 0.0;
    p.g_m_s2 = (double)NAN;
    assert_int_equal(model_params_validate(&p), MODEL_EPARAM_L);
    p = MODEL_PARAMS_DEFAULT;
    p.mh_kg = -1.0;
    p.mt_kg = -1.0;
    assert_int_equal(model_params_validate(&p), MODEL_EPARAM_MH);
}

static void test_every_code_has_a_message(void **state)
{
    (void)state;
    for (int e = MODEL_EIMPACT; e <= MODEL_OK; e++) {
        if (e == -1) continue;
        assert_true(strcmp(model_strerror((model_err_t)e), "unknown model error") != 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_valid),
        cmocka_unit_test(test_each_bad_field_has_its_code),
        cmocka_unit_test(test_boundaries_and_first_bad_field),
        cmocka_unit_test(test_every_code_has_a_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
