/* test_walk.c - the closed loop through hal/sim: initial state on the orbit, contact switch vs impact rule, fixed vs double torques, faults end to end */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "host_sim/gait_io.h"
#include "model/model.h"
#include "host_sim/ref_ctl.h"
#include "host_sim/sim_init.h"
#include "host_sim/sim_walk.h"

static sim_walk_t W; /* large: static */

static void load(const char *name, sim_gait_t *g)
{
    char err[300];
    if (sim_gait_load(name, g, err, sizeof err) != 0) fail_msg("%s", err);
}

/* A walk configuration for a gait: its initial state, rule, g (fw model too when g given). */
static void walk_cfg(sim_walk_cfg_t *c, const sim_gait_t *g, plant_rule_t rule, double g_m_s2)
{
    char err[300];
    sim_walk_cfg_default(c);
    c->gait = g->fx;
    c->sim.plant.rule = rule;
    c->sim.plant.theta1d_rad = g->g.theta1_minus_rad;
    if (g_m_s2 > 0.0) {
        c->sim.plant.model.g_m_s2 = g_m_s2;
        c->fw_model = c->sim.plant.model;
        c->fw_model_set = true;
    }
    if (sim_init_state(g, &c->sim.plant.model, &c->sim.init, NULL, err, sizeof err) != 0) fail_msg("%s", err);
    c->sim.max_duration_s = 0.0;
}

static double fx_d(int32_t v, int frac) { return ldexp((double)v, -frac); }

/* The default gait's initial state is on its orbit: after the impact map it lies on the
 * constraint surface (y = 0, dy = 0 by ref_ctl, an independent evaluation of h) because the
 * gait is hybrid invariant, and before it the swing foot is on the ground in front. */
static void test_initial_state_is_on_the_orbit(void **st)
{
    (void)st;
    sim_gait_t g;
    load("default", &g);
    double q[3], dq[3];
    char err[300];
    assert_int_equal(sim_init_pre_impact(&g, &MODEL_PARAMS_DEFAULT, q, dq, err, sizeof err), 0);
    double z = MODEL_PARAMS_DEFAULT.r_m * (cos(q[0]) - cos(q[1])); /* foot height */
    double x = MODEL_PARAMS_DEFAULT.r_m * (sin(q[0]) - sin(q[1]));
    assert_true(fabs(z) < 1e-8 && x > 0.5); /* Q2.29 rounding of alpha: ~1e-9 rad */
    plant_state_t s;
    double dth = 0.0;
    assert_int_equal(sim_init_state(&g, &MODEL_PARAMS_DEFAULT, &s, &dth, err, sizeof err), 0);
    /* the gait file's fact (g = 9.81) and the zero dynamics of the compiled-in copy agree */
    sim_gait_t file;
    load("host_sim/gaits/default.gait", &file);
    assert_true(fabs(dth - file.g.dtheta1_minus_rad_s) < 1e-5 * file.g.dtheta1_minus_rad_s);
    ref_gait_t rg;
    ref_ctl_cfg_t rc;
    ref_ctl_out_t out;
    double u[2];
    gait_to_ref(&g.g, &rg);
    ref_ctl_cfg_default(&rc);
    ref_ctl_step(&rg, &rc, s.q_rad, s.dq_rad_s, u, &out);
    /* invariance residual of the committed gait is ~1e-9 (docs/gait.md); 1e-6 allows the rounding */
    for (int k = 0; k < 2; k++) {
        assert_true(fabs(out.y_rad[k]) < 1e-6);
        assert_true(fabs(out.dy_rad_s[k]) < 1e-5);
    }
    assert_true(out.s < 1e-6 && s.stance_leg == PLANT_LEG_A && s.dq_rad_s[0] > 0.0);
}

/* Run until the plant's first impact + 5 ticks; return the tick of the impact (first tick at
 * or after it) and the tick at which the firmware's stance leg changed (0 if never). */
static void first_swap(hal_sim_contact_t sw, uint64_t *impact_tick, uint64_t *swap_tick, double *s_at_swap)
{
    sim_gait_t g;
    load("book", &g);
    sim_walk_cfg_t c;
    walk_cfg(&c, &g, PLANT_RULE_THETA, 9.8);
    c.sim.contact_switch = sw;
    c.sim.max_steps = 2;
    char err[300];
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    *impact_tick = *swap_tick = 0;
    while (sim_walk_tick(&W) == 0) {
        fw_telemetry_t t;
        fw_get_telemetry(&W.fw, &t);
        if (*impact_tick == 0 && plant_impact_count(hal_sim_plant()) >= 1) *impact_tick = hal_sim_tick();
        if (*swap_tick == 0 && t.stance_swaps >= 1) {
            *swap_tick = hal_sim_tick(); /* the plant's phase then (before its impact: its labels) */
            *s_at_swap = (hal_sim_plant()->s.q_rad[0] - g.g.theta1_plus_rad) /
                         (g.g.theta1_minus_rad - g.g.theta1_plus_rad);
        }
        if (*impact_tick != 0 && hal_sim_tick() > *impact_tick + 5) break;
    }
}

/* Theta rule: the book gait's swing foot is below the ground from s ~ 0.77 on. The switch
 * model that follows the rule (AUTO = IMPACT here) closes only at the rule's impact, so the
 * firmware swaps on the first tick that sees it (the old stance foot's switch opens in that
 * same tick), never before. The height switch (HAL_SIM_CONTACT_HEIGHT) makes it swap
 * before the impact (asserted below): that is why the theta rule uses the switch model that
 * follows the rule. */
static void test_theta_rule_contact_switch_follows_the_impact(void **st)
{
    (void)st;
    uint64_t imp = 0, swp = 0;
    double s = 0.0;
    first_swap(HAL_SIM_CONTACT_AUTO, &imp, &swp, &s);
    assert_true(imp > 1000 && imp < 1200); /* the book gait's first step lasts ~1.1 s */
    assert_int_equal(swp, imp); /* both switches agree (new stance closed, old open): at once */
    first_swap(HAL_SIM_CONTACT_HEIGHT, &imp, &swp, &s);
    print_message("height switch: firmware swap at tick %llu, s = %.3f; plant impact at tick %llu\n",
                  (unsigned long long)swp, s, (unsigned long long)imp);
    assert_true(swp > 0 && swp < imp && s >= 0.75 && s < 1.0);
}

/* Fixed point vs double over a whole step of the closed loop: at every tick, ref_ctl (the
 * double implementation of the same law) at the firmware's own estimated state gives the
 * firmware's torque within 2e-4 N m (the bound of the controller tests over 500 states near
 * the gait; the measured figure is printed). Both saturate at 65 N m. */
static void closed_loop_vs_double(fw_ctl_t law, ref_law_t rlaw)
{
    sim_gait_t g;
    load("default", &g);
    sim_walk_cfg_t c;
    walk_cfg(&c, &g, PLANT_RULE_CONTACT, 0.0);
    c.fw.controller = law;
    c.sim.max_steps = 2; /* the first step, its impact, into the second */
    char err[300];
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    ref_gait_t rg;
    ref_ctl_cfg_t rc;
    gait_to_ref(&g.g, &rg);
    ref_ctl_cfg_default(&rc);
    rc.law = rlaw;
    double worst = 0.0;
    unsigned n = 0;
    do {
        fw_telemetry_t t;
        fw_get_telemetry(&W.fw, &t);
        assert_int_equal(t.state, FW_STATE_WALK);
        double q[3], dq[3], u[2];
        for (int i = 0; i < 3; i++) q[i] = fx_d(t.q_rad[i], FX_F_Q2_29), dq[i] = fx_d(t.dq_rad_s[i], FX_F_Q5_26);
        ref_ctl_step(&rg, &rc, q, dq, u, NULL);
        for (int k = 0; k < 2; k++) worst = fmax(worst, fabs(u[k] - fx_d(t.u_nm[k], FX_F_Q9_22)));
        n++;
    } while (sim_walk_tick(&W) == 0);
    print_message("%s: max |u_fx - u_ref| = %.3g N m over %u ticks\n", law == FW_CTL_HZD ? "hzd" : "ctc", worst, n);
    assert_true(n > 1000);
    assert_true(worst < 2e-4);
}

static void test_fixed_vs_double_torque_hzd(void **st)
{
    (void)st;
    closed_loop_vs_double(FW_CTL_HZD, REF_LAW_HZD);
}

static void test_fixed_vs_double_torque_ctc(void **st)
{
    (void)st;
    closed_loop_vs_double(FW_CTL_CTC, REF_LAW_CTC);
}

/* One injected fault during a walk; expected fault code and the tick the firmware must
 * latch it at (from the documented rules of hal/sim and the supervisor). */
static void fault_case(const char *spec, uint32_t code, uint64_t tick)
{
    sim_gait_t g;
    load("default", &g);
    sim_walk_cfg_t c;
    walk_cfg(&c, &g, PLANT_RULE_CONTACT, 0.0);
    c.sim.max_steps = 3;
    c.sim.max_duration_s = 3.0;
    assert_int_equal(sim_inject_parse(spec, &c.inj[0]), 0);
    c.n_inj = 1;
    char err[300];
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    bool off_after = true;
    while (sim_walk_tick(&W) == 0) {
        if (hal_sim_tick() > tick) {
            double tau[2];
            hal_sim_applied_torque(tau);
            off_after = off_after && !hal_sim_drives_enabled() && tau[0] == 0.0 && tau[1] == 0.0;
        }
    }
    fw_telemetry_t t;
    fw_get_telemetry(&W.fw, &t);
    assert_int_equal(t.state, FW_STATE_FAULT);
    assert_int_equal(t.fault_code, code);
    assert_int_equal(t.fault_time_us, tick * 1000u);
    assert_true(off_after && !hal_sim_drives_enabled());
    assert_int_equal(hal_sim_fault_count(), 1u); /* reported once */
    const hal_fault_t *f = hal_sim_fault_get(0);
    assert_non_null(f);
    assert_int_equal(f->code, code);
    assert_int_equal(f->time_us, tick * 1000u);
    assert_true(plant_impact_count(hal_sim_plant()) < 3u); /* limp, it does not walk on */
}

static void test_injected_faults_end_in_the_safe_state(void **st)
{
    (void)st;
    fault_case("imu-invalid@300", FW_FAULT_SENSOR_INVALID, 300); /* valid = false at once */
    fault_case("hip-b-invalid@300", FW_FAULT_SENSOR_INVALID, 300);
    fault_case("contact-invalid@300", FW_FAULT_SENSOR_INVALID, 300);
    /* stale: age grows 1000 us a tick from 300; > 3 ticks (3000 us) first at tick 303 */
    fault_case("imu-stale@300", FW_FAULT_SENSOR_STALE, 303);
    fault_case("hip-a-stale@300", FW_FAULT_SENSOR_STALE, 303);
    fault_case("drive-a@300", FW_FAULT_DRIVE, 300);
    /* deadline: the wait that would make tick 300 makes tick 302 and returns TIMEOUT */
    fault_case("deadline@300", FW_FAULT_DEADLINE, 302);
}

/* Zero gains with a 40 % slower start: the walker falls, the plant says how; a fall is the
 * end of the run (HAL_SIM_FELL), not a walked step count. */
static void test_fall_is_detected(void **st)
{
    (void)st;
    sim_gait_t g;
    load("default", &g);
    sim_walk_cfg_t c;
    walk_cfg(&c, &g, PLANT_RULE_CONTACT, 0.0);
    char err[300];
    assert_int_equal(sim_init_state_scaled(&g, &c.sim.plant.model, 0.6, &c.sim.init, err, sizeof err), 0);
    c.fw.kp_per_s2 = 0;
    c.fw.kd_per_s = 0;
    c.sim.max_steps = 5;
    c.sim.max_duration_s = 10.0;
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    while (sim_walk_tick(&W) == 0) {
    }
    assert_int_equal(hal_sim_stop_reason(), HAL_SIM_FELL);
    assert_true(strlen(plant_fall_message(hal_sim_plant())) > 10);
    assert_true(plant_impact_count(hal_sim_plant()) < 5u);
}

static void test_inject_parse(void **st)
{
    (void)st;
    sim_inject_t in;
    assert_int_equal(sim_inject_parse("drive-b@42", &in), 0);
    assert_true(in.kind == SIM_INJ_DRIVE && in.leg == HAL_LEG_B && in.tick == 42u);
    assert_int_equal(sim_inject_parse("hip-a-stale@7", &in), 0);
    assert_true(in.kind == SIM_INJ_SENSOR && in.ch == HAL_SIM_CH_HIP_A && in.mode == HAL_SIM_SENSOR_STALE);
    const char *bad[] = {"drive-b", "drive-b@", "drive-b@0", "drive@5", "imu-invalid@5x", "@5", "imu-invalid@1234567890123"};
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) assert_int_equal(sim_inject_parse(bad[i], &in), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_initial_state_is_on_the_orbit),
        cmocka_unit_test(test_theta_rule_contact_switch_follows_the_impact),
        cmocka_unit_test(test_fixed_vs_double_torque_hzd),
        cmocka_unit_test(test_fixed_vs_double_torque_ctc),
        cmocka_unit_test(test_injected_faults_end_in_the_safe_state),
        cmocka_unit_test(test_fall_is_detected),
        cmocka_unit_test(test_inject_parse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
