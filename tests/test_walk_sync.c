/* test_walk_sync.c - the touchdown-synchronous tick, the first-tick stance swap in the closed loop, the table's peaks and clearance vs the zero dynamics, fw_set_model_params */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "host_sim/gait_zd.h"
#include "firmware/gaits.h"
#include "model/model_fx.h"
#include "host_sim/sim_init.h"
#include "host_sim/sim_report.h"
#include "host_sim/sim_walk.h"

static sim_walk_t W; /* large: static */

static void default_cfg(sim_walk_cfg_t *c, sim_gait_t *g, hal_sim_tick_t tick, uint32_t steps)
{
    char err[300];
    if (sim_gait_load("default", g, err, sizeof err) != 0) fail_msg("%s", err);
    sim_walk_cfg_default(c);
    c->gait = g->fx;
    c->sim.tick_sync = tick;
    c->sim.max_steps = steps;
    c->sim.max_duration_s = 0.0;
    if (sim_init_state(g, &c->sim.plant.model, &c->sim.init, NULL, err, sizeof err) != 0) fail_msg("%s", err);
}

/* With TICK_CONTACT every tick is one period long except the one in which the swing foot
 * lands: it ends at the plant's located touchdown (hal time within 1 us: floored to the us,
 * + the 1 ns margin), is shorter than the period, and the next tick is one period after it.
 * The firmware swaps stance on that very tick (both switches agree), never saturates, and
 * never flags the short tick as a missed deadline. With TICK_FREE the swap is also on the
 * first tick that sees the landing (the tick containing it). */
static void run_ticks(hal_sim_tick_t mode)
{
    sim_gait_t g;
    sim_walk_cfg_t c;
    default_cfg(&c, &g, mode, 4); /* the 4th impact ends the run (its tick is not returned) */
    char err[300];
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    uint64_t prev_us = hal_time_now_us();
    uint32_t seen = 0, short_ticks = 0;
    while (sim_walk_tick(&W) == 0) {
        uint64_t now = hal_time_now_us(), d = now - prev_us;
        prev_us = now;
        uint32_t n = plant_impact_count(hal_sim_plant());
        fw_telemetry_t t;
        fw_get_telemetry(&W.fw, &t);
        assert_int_equal(t.state, FW_STATE_WALK);
        assert_int_equal(t.stance_leg, hal_sim_plant()->s.stance_leg); /* swapped at once */
        if (n > seen) {
            const plant_impact_t *im = plant_impact_get(hal_sim_plant(), n - 1);
            if (mode == HAL_SIM_TICK_CONTACT) {
                assert_true(d < 1000u);
                assert_true(fabs((double)now - 1e6 * im->t_s) <= 1.0);
                short_ticks++;
            }
            seen = n;
        } else {
            assert_true(d == 1000u || (mode == HAL_SIM_TICK_CONTACT && d == 999u)); /* floor of us */
        }
        assert_int_equal(t.saturated_ticks, 0u);
    }
    uint32_t synced = 0, missed = 0;
    hal_sim_sync_stats(&synced, &missed);
    assert_int_equal(seen, 3u);
    assert_int_equal(plant_impact_count(hal_sim_plant()), 4u);
    assert_int_equal(synced, mode == HAL_SIM_TICK_CONTACT ? 4u : 0u);
    assert_int_equal(missed, 0u);
    assert_int_equal(short_ticks, mode == HAL_SIM_TICK_CONTACT ? 3u : 0u);
}

static void test_contact_tick_ends_at_touchdown(void **st)
{
    (void)st;
    run_ticks(HAL_SIM_TICK_CONTACT);
}

static void test_free_tick_swaps_on_the_first_tick(void **st)
{
    (void)st;
    run_ticks(HAL_SIM_TICK_FREE);
}

/* The table (sim_report) of a 6-step walk with the synchronous tick against the gait
 * tool's zero-dynamics figures (gait_zd_analyse, continuous time, y = 0): peak |u1|, |u2|
 * within 10 % (the closed loop at 1 kHz with PD on a small y is not on the exact zero
 * dynamics; measured within ~3 %), clearance within 0.5 mm (same definition; the plant's
 * state sampled per tick with interpolated window edges, vs the tool's 1000 intervals). */
static void test_table_peaks_and_clearance_vs_zero_dynamics(void **st)
{
    (void)st;
    sim_gait_t g;
    sim_walk_cfg_t c;
    default_cfg(&c, &g, HAL_SIM_TICK_CONTACT, 6);
    gait_zd_t zd;
    assert_int_equal(gait_zd_analyse(&g.g, &c.sim.plant.model, 1000, &zd), 0);
    assert_true(zd.ok);
    FILE *out = tmpfile();
    assert_non_null(out);
    char err[300];
    sim_report_t rep;
    assert_int_equal(sim_report_open(&rep, NULL, out, false, err, sizeof err), 0);
    sim_report_set_phase(&rep, g.g.theta1_plus_rad, g.g.theta1_minus_rad);
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    sim_walk_log(&W, &rep, true);
    while (sim_walk_tick(&W) == 0) sim_walk_log(&W, &rep, true);
    sim_walk_log(&W, &rep, true); /* the tick that ended the run (as biped-sim does) */
    rewind(out);
    char line[256];
    unsigned rows = 0;
    while (fgets(line, sizeof line, out) != NULL) {
        unsigned k;
        double t, len, T, v, u1, u2, dke, clr;
        if (sscanf(line, "%u %lf %lf %lf %lf %lf %lf %lf %lf", &k, &t, &len, &T, &v, &u1, &u2, &dke, &clr) != 9)
            continue;
        rows++;
        if (k < 3) continue; /* step 1 from the start, step 2 settling */
        print_message("step %u: |u1|pk %.2f |u2|pk %.2f (zd %.2f %.2f), clearance %.2f mm (zd %.2f)\n", k, u1, u2,
                      zd.peak_u_nm[0], zd.peak_u_nm[1], clr, 1e3 * zd.min_clearance_m);
        assert_true(fabs(u1 - zd.peak_u_nm[0]) < 0.1 * zd.peak_u_nm[0]);
        assert_true(fabs(u2 - zd.peak_u_nm[1]) < 0.1 * zd.peak_u_nm[1]);
        assert_true(fabs(clr - 1e3 * zd.min_clearance_m) < 0.5);
    }
    assert_int_equal(rows, 6u);
    assert_int_equal(sim_report_close(&rep, err, sizeof err), 0);
    fclose(out);
}

/* The clearance sampler against an analytic profile z(s) = 0.01 + 0.1 (s - 0.5)^2, whose
 * minimum over [0.1, 0.4] U [0.6, 0.9] is 0.011 m at s = 0.4 and 0.6 (and 0.01 at s = 0.5,
 * outside): samples every 0.07 (no sample on an edge), so the edges come from linear
 * interpolation, which over-reads a convex z by at most ds^2 / 8 * z'' = 1.2e-4 m. */
static void test_clearance_sampler(void **st)
{
    (void)st;
    sim_report_t r;
    memset(&r, 0, sizeof r);
    sim_report_set_phase(&r, -0.3, 0.3);
    for (double s = 0.0; s <= 1.0; s += 0.07) sim_report_clearance_sample(&r, s, 0.01 + 0.1 * (s - 0.5) * (s - 0.5));
    sim_report_clearance_sample(&r, 1.0, 0.0); /* the landing touch: outside */
    assert_true(r.clr_min_m >= 0.011 && r.clr_min_m < 0.011 + 1.2e-4);
    sim_report_clearance_reset(&r);
    assert_true(isinf(r.clr_min_m));
}

/* fw_set_model_params: the host conversion at another g is accepted and changes the
 * gravity terms in proportion (g1c ratio 9.8 / 9.81 within 1 LSB); inconsistent or
 * unphysical parameters are refused with FW_EMODEL and leave the model as it was; never
 * while walking. */
static void test_fw_set_model_params(void **st)
{
    (void)st;
    fw_t fw;
    fw_config_t c = fw_config_default();
    assert_int_equal(fw_init(&fw, &c, &GAIT_DEFAULT), FW_OK);
    assert_int_equal(fw_set_model_params(&fw, &MODEL_FX_PARAMS_DEFAULT), FW_OK);
    model_params_t mp = MODEL_PARAMS_DEFAULT;
    mp.g_m_s2 = 9.8;
    model_fx_params_t m98;
    assert_int_equal(model_fx_params_from(&mp, &m98), MODEL_FX_OK);
    assert_int_equal(fw_set_model_params(&fw, &m98), FW_OK);
    double want = (double)MODEL_FX_PARAMS_DEFAULT.g1c * 9.8 / 9.81;
    assert_true(fabs((double)fw.model.g1c - want) <= 1.0);
    /* the law fw_step runs (ctl_law_fast on fw.prep) now uses g = 9.8: its torques equal the
     * stateless law's with m98 bit for bit, and differ from those with the default model
     * (gravity feed-forward changes by ~0.1 %, far above the LSB) */
    {
        const q2_29_t q[3] = {(q2_29_t)lrint(ldexp(0.1, 29)), (q2_29_t)lrint(ldexp(-0.1, 29)),
                              (q2_29_t)lrint(ldexp(0.3, 29))};
        const q5_26_t dq[3] = {(q5_26_t)lrint(ldexp(1.2, 26)), (q5_26_t)lrint(ldexp(-1.5, 26)),
                               (q5_26_t)lrint(ldexp(0.2, 26))};
        ctl_trig_t t;
        ctl_trig(q, &t);
        ctl_out_t fast, ref98, ref981;
        const ctl_state_t x = ctl_state(q, dq, ctl_phase(&fw.gait, q[0]));
        assert_int_equal(ctl_law_fast(&fw.prep, &x, &t, &fast), CTL_OK);
        assert_int_equal(ctl_hzd(&fw.gait, &m98, &fw.gains, q, dq, &ref98), CTL_OK);
        assert_int_equal(ctl_hzd(&fw.gait, &MODEL_FX_PARAMS_DEFAULT, &fw.gains, q, dq, &ref981), CTL_OK);
        for (int k = 0; k < 2; k++) assert_int_equal(fast.u_nm[k], ref98.u_nm[k]);
        assert_true(fast.u_nm[0] != ref981.u_nm[0] || fast.u_nm[1] != ref981.u_nm[1]);
    }
    ctl_prep_t prep98;
    memcpy(&prep98, &fw.prep, sizeof prep98);
    model_fx_params_t bad[5] = {m98, m98, m98, m98, m98};
    bad[0].d22 = -bad[0].d22;
    bad[1].inv_d22 += bad[1].inv_d22 / 100; /* 1 % off 1 / d22 */
    bad[2].p0 = bad[2].p12 + bad[2].p13;    /* det D = 0 with the legs and torso aligned */
    bad[3].r13 -= bad[3].r13 / 50;
    bad[4].g1c = INT32_MAX; /* physical in sign, beyond the fast law's G (ctl.h: CTL_G_MAX) */
    for (int i = 0; i < 5; i++) {
        assert_int_equal(fw_set_model_params(&fw, &bad[i]), FW_EMODEL);
        assert_memory_equal(&fw.model, &m98, sizeof m98);
        assert_memory_equal(&fw.prep, &prep98, sizeof prep98); /* the law's constants too */
    }
    assert_int_equal(fw_set_model_params(NULL, &m98), FW_ENULL);
    assert_int_equal(fw_set_model_params(&fw, NULL), FW_ENULL);
    fw.tel.state = FW_STATE_WALK;
    assert_int_equal(fw_set_model_params(&fw, &MODEL_FX_PARAMS_DEFAULT), FW_ESTATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_contact_tick_ends_at_touchdown),
        cmocka_unit_test(test_free_tick_swaps_on_the_first_tick),
        cmocka_unit_test(test_table_peaks_and_clearance_vs_zero_dynamics),
        cmocka_unit_test(test_clearance_sampler),
        cmocka_unit_test(test_fw_set_model_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
