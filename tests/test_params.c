/* test_params.c - parameter validation rejects every non-positive or non-finite field with its own code; the fixed-point limits are named and ranged */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "model/model.h"
#include "model/model_fx.h"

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

/* The conversion names the constant, its value and the format it does not fit; on success
 * it gives exactly model_fx_params_from's constants (the same arithmetic). */
static void test_fx_conversion_names_the_limit(void **state)
{
    (void)state;
    model_fx_params_t a, b;
    char why[200];
    model_params_t p = MODEL_PARAMS_DEFAULT;
    assert_int_equal(model_fx_params_explain(&p, &a, why, sizeof why), MODEL_FX_OK);
    assert_string_equal(why, "");
    assert_int_equal(model_fx_params_from(&p, &b), MODEL_FX_OK);
    assert_memory_equal(&a, &b, sizeof a);
    assert_memory_equal(&a, &MODEL_FX_PARAMS_DEFAULT, sizeof a);
    p.g_m_s2 = 20.0; /* g1c = 20 * 32.5 = 650 N m */
    assert_int_equal(model_fx_params_explain(&p, &a, why, sizeof why), MODEL_FX_EPARAM);
    assert_non_null(strstr(why, "g1c = g (2 MH + 3 m + 2 MT) r / 2 = 650 N m is outside Q9.22's range [-512, 512)"));
    p = MODEL_PARAMS_DEFAULT;
    p.m_kg = 100.0; /* d11 = (125 + 25) kg m^2 */
    assert_int_equal(model_fx_params_explain(&p, &a, why, sizeof why), MODEL_FX_EPARAM);
    assert_non_null(strstr(why, "d11 = (5/4 m + MH + MT) r^2 = 150 kg m^2 is outside Q6.25's range [-64, 64)"));
    p = MODEL_PARAMS_DEFAULT;
    p.m_kg = 0.2; /* d22 = 0.05 < 1/16: 1 / d22 = 20 does not fit Q4.27 */
    assert_int_equal(model_fx_params_explain(&p, &a, why, sizeof why), MODEL_FX_EPARAM);
    assert_non_null(strstr(why, "1 / d22 = 4 / (m r^2) = 20 1/(kg m^2) is outside Q4.27's range [-16, 16)"));
    p.m_kg = -1.0;
    assert_int_equal(model_fx_params_explain(&p, &a, why, sizeof why), MODEL_FX_EPARAM);
    assert_string_equal(why, model_strerror(MODEL_EPARAM_M));
    assert_int_equal(model_fx_params_explain(&p, &a, NULL, 0), MODEL_FX_EPARAM);
}

static int fx_accepts(const model_params_t *p, void *ctx)
{
    model_fx_params_t fx;
    (void)ctx;
    return model_fx_params_from(p, &fx) == MODEL_FX_OK;
}

/* The range of g with the default masses ends where g1c = g 32.5 N m/(m/s^2) rounds to 512 N m
 * in Q9.22 (15.7538 m/s^2, within 2^-23 / 32.5 of 512 / 32.5), exactly at the conversion's edge; m's lower end is d22 = 1/16
 * (m = 0.25 kg); a value outside every accepted interval gives the lowest one. */
static void test_param_range_is_the_conversion_edge(void **state)
{
    (void)state;
    double lo, hi;
    assert_int_equal(model_param_range(&MODEL_PARAMS_DEFAULT, MODEL_PARAM_G, fx_accepts, NULL, &lo, &hi), 0);
    assert_true(hi < 512.0 / 32.5 && hi > 512.0 / 32.5 - 1e-8);
    model_params_t p = MODEL_PARAMS_DEFAULT;
    p.g_m_s2 = hi;
    assert_true(fx_accepts(&p, NULL));
    p.g_m_s2 = hi * (1.0 + 1e-11);
    assert_false(fx_accepts(&p, NULL));
    assert_true(lo < 1e-6);
    assert_int_equal(model_param_range(&MODEL_PARAMS_DEFAULT, MODEL_PARAM_M, fx_accepts, NULL, &lo, &hi), 0);
    assert_true(fabs(lo - 0.25) < 1e-9 && hi > 5.0);
    p = MODEL_PARAMS_DEFAULT;
    p.g_m_s2 = 100.0; /* refused: the search starts from the lowest accepted g */
    assert_int_equal(model_param_range(&p, MODEL_PARAM_G, fx_accepts, NULL, &lo, &hi), 0);
    assert_true(hi < 512.0 / 32.5 && hi > 512.0 / 32.5 - 1e-8);
    p.m_kg = 1000.0; /* d11 >= 64 for any l: no l works */
    assert_int_equal(model_param_range(&p, MODEL_PARAM_L, fx_accepts, NULL, &lo, &hi), -1);
    assert_int_equal(model_param_range(&p, MODEL_NPARAMS, fx_accepts, NULL, &lo, &hi), -1);
    for (int k = 0; k < MODEL_NPARAMS; k++) {
        assert_string_not_equal(model_param_name((model_param_t)k), "?");
        assert_non_null(model_param_ref(&p, (model_param_t)k));
    }
}

/* fw_set_model_params_check names the check each kind of bad constant fails, and refuses
 * exactly what fw_set_model_params refuses. */
static void test_fw_model_check_names_the_check(void **state)
{
    (void)state;
    static fw_t fw;
    const fw_config_t cfg = fw_config_default();
    assert_int_equal(fw_init(&fw, &cfg, &GAIT_DEFAULT), FW_OK);
    fw_model_check_t c = FW_MCHK_NULL;
    assert_int_equal(fw_set_model_params_check(&fw, &MODEL_FX_PARAMS_DEFAULT, &c), FW_OK);
    assert_int_equal(c, FW_MCHK_OK);
    struct {
        model_fx_params_t m;
        fw_model_check_t want;
    } cases[5];
    for (int i = 0; i < 5; i++) cases[i].m = MODEL_FX_PARAMS_DEFAULT;
    cases[0].m.d22 = 0, cases[0].want = FW_MCHK_INERTIA;
    cases[1].m.g2c = -1, cases[1].want = FW_MCHK_GRAVITY;
    cases[2].m.p0 = cases[2].m.p12 + cases[2].m.p13, cases[2].want = FW_MCHK_DET;
    cases[3].m.inv_d33 += cases[3].m.inv_d33 / 100, cases[3].want = FW_MCHK_CONSIST;
    cases[4].m.g1c = INT32_MAX, cases[4].want = FW_MCHK_G_RANGE; /* above CTL_G_MAX: ctl_prepare refuses */
    for (int i = 0; i < 5; i++) {
        c = FW_MCHK_OK;
        assert_int_equal(fw_set_model_params_check(&fw, &cases[i].m, &c), FW_EMODEL);
        assert_int_equal(c, cases[i].want);
        assert_int_equal(fw_set_model_params(&fw, &cases[i].m), FW_EMODEL);
    }
    assert_int_equal(fw_set_model_params_check(NULL, &MODEL_FX_PARAMS_DEFAULT, &c), FW_ENULL);
    assert_int_equal(c, FW_MCHK_NULL);
    for (int k = FW_MCHK_OK; k <= FW_MCHK_LAW; k++)
        assert_string_not_equal(fw_model_check_text((fw_model_check_t)k), "unknown check");
    assert_non_null(strstr(fw_model_check_text(FW_MCHK_G_RANGE), "CTL_G_MAX"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_valid),
        cmocka_unit_test(test_each_bad_field_has_its_code),
        cmocka_unit_test(test_boundaries_and_first_bad_field),
        cmocka_unit_test(test_every_code_has_a_message),
        cmocka_unit_test(test_fx_conversion_names_the_limit),
        cmocka_unit_test(test_param_range_is_the_conversion_edge),
        cmocka_unit_test(test_fw_model_check_names_the_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
