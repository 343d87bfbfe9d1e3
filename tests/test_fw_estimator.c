/* test_fw_estimator.c - the estimator's stance-swap rule: a landing swaps on its first tick, the graze and noise never do */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/fw.h"
#include "firmware/ctl.h"
#include "firmware/fw_estimator.h"
#include "firmware/gaits.h"

/*
 * Sensors of a walker standing on leg A at phase s of GAIT_DEFAULT: theta3 = 0, stance
 * angle theta1 = theta1+ + s (theta1- - theta1+), the swing leg mirrored (theta2 = -theta1,
 * the legs' geometry at a landing of this symmetric gait). Encoders phi_i = theta3 - theta_i.
 * The switches are set by each case. Angles are exact Q2.29 conversions.
 */
static hal_sensors_t at_phase(double s, bool contact_a, bool contact_b)
{
    double th_p = ldexp((double)GAIT_DEFAULT.theta1_plus_rad, -FX_F_Q2_29);
    double th_m = ldexp((double)GAIT_DEFAULT.theta1_minus_rad, -FX_F_Q2_29);
    double th1 = th_p + s * (th_m - th_p);
    hal_sensors_t sn;
    memset(&sn, 0, sizeof sn);
    sn.hip[HAL_LEG_A].angle_rad = (q2_29_t)lround(ldexp(-th1, FX_F_Q2_29));
    sn.hip[HAL_LEG_B].angle_rad = (q2_29_t)lround(ldexp(th1, FX_F_Q2_29));
    sn.hip[0].valid = sn.hip[1].valid = sn.imu_pitch.valid = true;
    sn.contact_valid = true;
    sn.foot_contact[HAL_LEG_A] = contact_a;
    sn.foot_contact[HAL_LEG_B] = contact_b;
    return sn;
}

/* Feed n ticks of (contact A, contact B) at phase s, stance A, debounce 2, swap_phase_min
 * 0.75 (fw_config_default). Returns the tick (1-based) of the first swap, 0 if none. */
static int first_swap(double s, const bool *a, const bool *b, int n, uint32_t debounce)
{
    fw_config_t c = fw_config_default();
    fw_est_t est;
    fw_est_init(&est, HAL_LEG_A);
    for (int i = 0; i < n; i++) {
        hal_sensors_t sn = at_phase(s, a[i], b[i]);
        if (fw_est_update(&est, &GAIT_DEFAULT, &sn, debounce, c.swap_phase_min)) {
            assert_int_equal(est.stance_leg, HAL_LEG_B);
            assert_int_equal(est.swaps, 1u);
            return i + 1;
        }
        assert_int_equal(est.stance_leg, HAL_LEG_A);
    }
    return 0;
}

#define N 20
static const bool ON[N] = {true, true, true, true, true, true, true, true, true, true,
                           true, true, true, true, true, true, true, true, true, true};
static const bool OFF[N] = {false};

static void test_landing_swaps_on_the_first_tick(void **st)
{
    (void)st;
    /* the swing foot's switch closes and the stance foot's opens in the same tick, late in
     * the step: the legs exchanged support; swap at once, whatever the debounce */
    assert_int_equal(first_swap(0.99, OFF, ON, N, 2u), 1);
    assert_int_equal(first_swap(0.99, OFF, ON, N, 100u), 1);
    assert_int_equal(first_swap(0.75, OFF, ON, N, 2u), 1); /* the gate is inclusive */
    /* after the swap the labels are the new ones: theta1 is the old swing leg (mirror
     * image of the old stance leg at s = 0.99), so s restarts near 0 (0.01 +- rounding) */
    fw_est_t est;
    fw_est_init(&est, HAL_LEG_A);
    hal_sensors_t sn = at_phase(0.99, false, true);
    assert_true(fw_est_update(&est, &GAIT_DEFAULT, &sn, 2u, FX_Q1_30(0.75)));
    assert_true(fabs(ldexp((double)est.s, -FX_F_Q1_30) - 0.01) < 1e-6);
    assert_int_equal(est.contact_ticks, 0u);
}

static void test_graze_never_swaps(void **st)
{
    (void)st;
    /* mid-stance graze: the swing foot touches (s ~ 0.5) while the stance foot stays down */
    assert_int_equal(first_swap(0.5, ON, ON, N, 2u), 0);
    /* even if the stance switch also bounced open there: the phase gate (s < 0.75) holds */
    assert_int_equal(first_swap(0.5, OFF, ON, N, 2u), 0);
    assert_int_equal(first_swap(0.74, OFF, ON, N, 2u), 0);
}

static void test_noise_does_not_swap(void **st)
{
    (void)st;
    const bool one[3] = {false, true, false};
    const bool chatter[12] = {true, false, true, false, true, false, true, false, true, false, true, false};
    /* late in the step, stance foot down: a single true reading or a chattering swing
     * switch is not a landing */
    assert_int_equal(first_swap(0.9, ON, one, 3, 2u), 0);
    assert_int_equal(first_swap(0.9, ON, chatter, 12, 2u), 0);
    /* the stance switch alone opening (a bounce) with the swing foot in the air */
    assert_int_equal(first_swap(0.9, OFF, OFF, N, 2u), 0);
    assert_int_equal(first_swap(0.9, chatter, OFF, 12, 2u), 0);
}

static void test_debounce_fallback_when_the_stance_switch_stays_closed(void **st)
{
    (void)st;
    /* both feet read closed (a stance switch that lags the lift-off): the debounce decides */
    assert_int_equal(first_swap(0.9, ON, ON, N, 2u), 2);
    assert_int_equal(first_swap(0.9, ON, ON, N, 5u), 5);
    assert_int_equal(first_swap(0.9, ON, ON, N, 1u), 1);
}

/* fw_est_update's s (its own phase code: a 32-bit difference and one multiply-accumulate,
 * the clamps from the high word, the wide fallback) against ctl_phase for the same theta1,
 * and theta1, theta2 and the rates against their definitions: every Q2.29 value near both
 * ends of the step and near the thresholds where the rounded s leaves 0 and reaches 1, a
 * coarse sweep of [-pi, pi), and a gait whose theta1_plus leaves theta1 - theta1_plus
 * beyond int32 (the wide path) */
static void expect_phase_of(const gait_fx_t *g, q2_29_t th1)
{
    hal_sensors_t sn;
    memset(&sn, 0, sizeof sn);
    sn.imu_pitch.angle_rad = th1; /* theta3 = theta1, phi_st = 0: theta1 = theta3 */
    sn.imu_pitch.rate_rad_s = 12345;
    sn.hip[HAL_LEG_B].angle_rad = -7; /* theta2 = theta3 + 7 LSB (wrapped) */
    sn.hip[HAL_LEG_B].rate_rad_s = INT32_MIN;
    fw_est_t est;
    fw_est_init(&est, HAL_LEG_A);
    assert_false(fw_est_update(&est, g, &sn, 2u, FX_ONE_Q1_30));
    assert_int_equal(est.q_rad[0], th1);
    assert_int_equal(est.s, ctl_phase(g, th1));
    assert_int_equal(est.dq_rad_s[0], 12345);
    assert_int_equal(est.dq_rad_s[1], INT32_MAX); /* saturated */
    if ((int64_t)th1 + 7 < (int64_t)FX_PI_Q2_29) assert_int_equal(est.q_rad[1], th1 + 7);
}

static void test_phase_matches_ctl_phase(void **st)
{
    (void)st;
    const gait_fx_t *g = &GAIT_DEFAULT;
    const int64_t tp = g->theta1_plus_rad, ds = g->ds_dtheta1_per_rad;
    /* theta1 where the rounded s turns 1 LSB (prod = 2^24) and 1 (prod = 2^55 - 2^24) */
    const int64_t th_lo = tp + ((int64_t)1 << 24) / ds, th_hi = tp + (((int64_t)1 << 55) - ((int64_t)1 << 24)) / ds;
    const int64_t centres[] = {tp, th_lo, th_hi, g->theta1_minus_rad};
    for (size_t c = 0; c < sizeof centres / sizeof centres[0]; c++)
        for (int64_t d = -3000; d <= 3000; d++) expect_phase_of(g, (q2_29_t)(centres[c] + d));
    for (int64_t th = -(int64_t)FX_PI_Q2_29; th < (int64_t)FX_PI_Q2_29; th += 99991) expect_phase_of(g, (q2_29_t)th);
    expect_phase_of(g, (q2_29_t)(-(int64_t)FX_PI_Q2_29));
    expect_phase_of(g, (q2_29_t)(FX_PI_Q2_29 - 1));
    /* the wide path: theta1_plus near -4 rad (Q2.29's end) and theta1 up to pi, s = 1 */
    gait_fx_t w = *g;
    w.theta1_plus_rad = INT32_MIN + 5;
    w.theta1_minus_rad = INT32_MIN + 5 + (int32_t)FX_Q2_29(0.4);
    w.ds_dtheta1_per_rad = FX_Q5_26(2.5);
    for (int64_t th = -(int64_t)FX_PI_Q2_29; th < (int64_t)FX_PI_Q2_29; th += 49999) expect_phase_of(&w, (q2_29_t)th);
    w.theta1_plus_rad = INT32_MAX - 5; /* theta1 - theta1_plus below INT32_MIN: s = 0 */
    for (int64_t th = -(int64_t)FX_PI_Q2_29; th < (int64_t)FX_PI_Q2_29; th += 49999) expect_phase_of(&w, (q2_29_t)th);
}

/* fw_est_swap_theta1_min: the least theta1 whose phase reaches swap_phase_min, so that the
 * WALK path's angle test decides exactly as the phase test: phase(thr) >= min > phase(thr - 1)
 * for several thresholds and gaits (ctl_phase as the reference phase); a phase never reached
 * (min above what any theta1 gives) yields INT32_MAX + 1. */
static void test_swap_threshold_is_exact(void **state)
{
    (void)state;
    const gait_fx_t *gaits[2] = {&GAIT_DEFAULT, &GAIT_BOOK};
    const q1_30_t mins[6] = {1, FX_Q1_30(0.25), FX_Q1_30(0.5), FX_Q1_30(0.75), FX_ONE_Q1_30 - 1, FX_ONE_Q1_30};
    for (int gi = 0; gi < 2; gi++)
        for (int i = 0; i < 6; i++) {
            const int64_t thr = fw_est_swap_theta1_min(gaits[gi], mins[i]);
            assert_true(thr > INT32_MIN && thr <= INT32_MAX);
            assert_true(ctl_phase(gaits[gi], (q2_29_t)thr) >= mins[i]);
            assert_true(ctl_phase(gaits[gi], (q2_29_t)(thr - 1)) < mins[i]);
        }
    gait_fx_t slow = GAIT_DEFAULT;
    slow.ds_dtheta1_per_rad = 1; /* 2^-26 per rad: s stays near 0 over all of Q2.29 */
    assert_true(fw_est_swap_theta1_min(&slow, FX_Q1_30(0.75)) == (int64_t)INT32_MAX + 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_landing_swaps_on_the_first_tick),
        cmocka_unit_test(test_graze_never_swaps),
        cmocka_unit_test(test_noise_does_not_swap),
        cmocka_unit_test(test_debounce_fallback_when_the_stance_switch_stays_closed),
        cmocka_unit_test(test_phase_matches_ctl_phase),
        cmocka_unit_test(test_swap_threshold_is_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
