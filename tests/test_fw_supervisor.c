/* test_fw_supervisor.c - state machine, each injected fault, latching, and the stance-swap rule, through a fake HAL */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/hal.h"
#include "model/model.h"
#include "tests/testutil.h"

#define P29 (1.0 / 536870912.0)
#define P26 (8.0 * P29)

/* ---- fake HAL: records what the firmware asked for ---------------------------------- */
static struct {
    hal_sensors_t sensors;
    hal_err_t read_rc;
    uint64_t now_us;
    bool enabled;
    int enable_calls;
    q9_22_t torque_nm[2];
    int writes;
    int writes_while_disabled;
    int faults_reported;
    hal_fault_t last_fault;
    int wait_calls;
    int wait_timeout_at; /* hal_wait_next_tick returns TIMEOUT at this call (1-based) */
    int wait_stop_at;    /* ... and STOP at this one */
} hal;

hal_err_t hal_init(uint32_t tick_period_us) { (void)tick_period_us; return HAL_OK; }
uint64_t hal_time_now_us(void) { return hal.now_us; }
hal_err_t hal_wait_next_tick(void)
{
    hal.wait_calls++;
    if (hal.wait_calls >= hal.wait_stop_at) return HAL_ERR_STOP;
    hal.now_us += 1000u;
    return (hal.wait_calls == hal.wait_timeout_at) ? HAL_ERR_TIMEOUT : HAL_OK;
}
hal_err_t hal_read_sensors(hal_sensors_t *out)
{
    *out = hal.sensors;
    return hal.read_rc;
}
hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (!hal.enabled) {
        hal.writes_while_disabled++;
        return HAL_ERR_STATE;
    }
    hal.torque_nm[0] = torque_nm[0];
    hal.torque_nm[1] = torque_nm[1];
    hal.writes++;
    return HAL_OK;
}
hal_err_t hal_drives_enable(bool enable)
{
    hal.enabled = enable;
    hal.enable_calls++;
    return HAL_OK;
}
void hal_report_fault(const hal_fault_t *fault)
{
    hal.faults_reported++;
    hal.last_fault = *fault;
}

hal_cmd_t hal_take_command(void) { return HAL_CMD_NONE; }

/* ---- helpers -------------------------------------------------------------------------- */
static q2_29_t rad(double x) { return (q2_29_t)lround(x / P29); }
static q5_26_t rps(double x) { return (q5_26_t)lround(x / P26); }

/* Sensors for a model state (theta1 stance, theta2 swing, theta3) with `stance` the
 * stance leg: phi_st = theta3 - theta1, phi_sw = theta3 - theta2 (hal.h convention). */
static hal_sensors_t sensors_for(const double q[3], const double dq[3], int stance)
{
    hal_sensors_t s;
    memset(&s, 0, sizeof s);
    int sw = 1 - stance;
    s.hip[stance].angle_rad = rad(q[2] - q[0]);
    s.hip[stance].rate_rad_s = rps(dq[2] - dq[0]);
    s.hip[sw].angle_rad = rad(q[2] - q[1]);
    s.hip[sw].rate_rad_s = rps(dq[2] - dq[1]);
    s.imu_pitch.angle_rad = rad(q[2]);
    s.imu_pitch.rate_rad_s = rps(dq[2]);
    s.hip[0].valid = s.hip[1].valid = s.imu_pitch.valid = true;
    s.contact_valid = true;
    s.foot_contact[stance] = true;
    return s;
}

/* A state on the book gait at phase s (y = 0, dy = 0), stance rate 1.5 rad/s. */
static void gait_state(double s, double q[3], double dq[3])
{
    const gait_fx_t *g = &GAIT_BOOK;
    ctl_bezier_t b0, b1;
    q1_30_t s_fx = (q1_30_t)lround(s * 1073741824.0);
    ctl_bezier_eval(g->alpha_rad[0], g->degree, s_fx, &b0);
    ctl_bezier_eval(g->alpha_rad[1], g->degree, s_fx, &b1);
    double tp = g->theta1_plus_rad * P29, tm = g->theta1_minus_rad * P29, sp = 1.0 / (tm - tp);
    q[0] = tp + s * (tm - tp);
    q[1] = b1.b_rad * P29;
    q[2] = b0.b_rad * P29;
    dq[0] = 1.5;
    dq[1] = b1.db_ds_rad * P26 * sp * dq[0];
    dq[2] = b0.db_ds_rad * P26 * sp * dq[0];
}

static fw_t fw;
static uint64_t now;

static int setup(void **state)
{
    (void)state;
    memset(&hal, 0, sizeof hal);
    hal.wait_stop_at = 1000000;
    fw_config_t c = fw_config_default();
    assert_int_equal(fw_init(&fw, &c, &GAIT_BOOK), FW_OK);
    now = 0;
    return 0;
}

/* one tick through fw_tick (the fake HAL supplies hal.sensors and the time) */
static void tick(void)
{
    now += 1000u;
    hal.now_us = now;
    (void)fw_tick(&fw);
}

static fw_state_t state_of(void)
{
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    return t.state;
}

static uint32_t cause(void)
{
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    return t.fault_code;
}

/* Go to WALK on the gait at phase s, leg A in stance. */
static void walk_at(double s)
{
    double q[3], dq[3];
    gait_state(s, q, dq);
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    tick();
    assert_int_equal(state_of(), FW_STATE_IDLE);
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_OK);
    tick();
    assert_int_equal(state_of(), FW_STATE_WALK);
}

static void expect_fault(uint32_t code)
{
    assert_int_equal(state_of(), FW_STATE_FAULT);
    assert_int_equal(cause(), code);
    assert_false(hal.enabled);               /* safe state: torque off */
    assert_int_equal(hal.faults_reported, 1); /* reported once, with the cause and time */
    assert_int_equal(hal.last_fault.code, code);
    assert_int_equal(hal.last_fault.time_us, now);
    int reported = hal.faults_reported;
    tick();
    assert_int_equal(hal.faults_reported, reported);
    assert_int_equal(hal.writes_while_disabled, 0);
}

/* ---- tests ------------------------------------------------------------------------------- */
static void test_config_validation_names_each_bad_field(void **state)
{
    (void)state;
    fw_config_t c = fw_config_default();
    assert_int_equal(fw_config_validate(&c), FW_OK);
    c.tick_us = 99;
    assert_int_equal(fw_init(&fw, &c, &GAIT_BOOK), FW_ETICK);
    c = fw_config_default(); c.tick_us = 100001;
    assert_int_equal(fw_config_validate(&c), FW_ETICK);
    c = fw_config_default(); c.controller = (fw_ctl_t)7;
    assert_int_equal(fw_config_validate(&c), FW_ECTL);
    c = fw_config_default(); c.kp_per_s2 = -1;
    assert_int_equal(fw_config_validate(&c), FW_EGAIN);
    c = fw_config_default(); c.kd_per_s = FX_Q16_15(1001.0);
    assert_int_equal(fw_config_validate(&c), FW_EGAIN);
    c = fw_config_default(); c.u_max_nm = 0;
    assert_int_equal(fw_config_validate(&c), FW_EUMAX);
    c = fw_config_default(); c.contact_debounce_ticks = 0;
    assert_int_equal(fw_config_validate(&c), FW_EDEBOUNCE);
    c = fw_config_default(); c.stale_limit_ticks = 0;
    assert_int_equal(fw_config_validate(&c), FW_ELIMIT);
    c = fw_config_default(); c.hip_height_min_ratio = FX_ONE_Q1_30;
    assert_int_equal(fw_config_validate(&c), FW_ELIMIT);
    c = fw_config_default();
    gait_fx_t g = GAIT_BOOK;
    g.degree = 7;
    assert_int_equal(fw_init(&fw, &c, &g), FW_EGAIT);
    g = GAIT_BOOK; g.ds_dtheta1_per_rad = FX_Q5_26(1.3); /* not 1 / (pi/4) = 1.273 */
    assert_int_equal(fw_init(&fw, &c, &g), FW_EGAIT);
    /* a torso curve constant at 0.5 rad but for its first point, 2.05 rad above (elevated to
     * degree 6 the middle point stays 0.5): beyond the fast law's range (ctl_prepare,
     * CTL_MID_SPAN = 2 rad); refused at fw_init, not at the first tick */
    g = GAIT_BOOK;
    for (int i = 0; i <= g.degree; i++) g.alpha_rad[0][i] = FX_Q2_29(0.5);
    g.alpha_rad[0][0] = FX_Q2_29(0.5) + FX_Q2_29(2.05);
    assert_int_equal(fw_init(&fw, &c, &g), FW_EGAITRANGE);
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.state, FW_STATE_FAULT);
    g.alpha_rad[0][0] = FX_Q2_29(0.5) + FX_Q2_29(1.95);
    assert_int_equal(fw_init(&fw, &c, &g), FW_OK);
    g = GAIT_BOOK; g.ds_dtheta1_per_rad = FX_Q5_26(1.3);
    assert_int_equal(fw_init(NULL, &c, &g), FW_ENULL);
    assert_int_equal(fw_init(&fw, NULL, &GAIT_BOOK), FW_ENULL);
    assert_true(strcmp(fw_strerror(FW_EGAIT), "unknown firmware error") != 0);
    assert_true(strcmp(fw_strerror(FW_EGAITRANGE), "unknown firmware error") != 0);
    assert_true(strcmp(fw_strerror(FW_EGAITRANGE), fw_strerror(FW_EGAIT)) != 0);
}

static void test_init_idle_walk_stop_sequence(void **state)
{
    (void)state;
    assert_int_equal(state_of(), FW_STATE_INIT);
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_ESTATE); /* not from INIT */
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    hal.sensors.imu_pitch.valid = false; /* INIT waits for healthy sensors, no fault */
    tick();
    assert_int_equal(state_of(), FW_STATE_INIT);
    assert_false(hal.enabled);
    hal.sensors.imu_pitch.valid = true;
    tick();
    assert_int_equal(state_of(), FW_STATE_IDLE);
    assert_true(hal.enabled); /* IDLE: drives enabled, zero torque */
    assert_int_equal(hal.torque_nm[0], 0);
    assert_int_equal(hal.torque_nm[1], 0);
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_OK);
    tick();
    assert_int_equal(state_of(), FW_STATE_WALK);
    /* on the gait the stance hip holds the torso up: a non-zero torque, within u_max */
    assert_true(hal.torque_nm[HAL_LEG_A] != 0);
    assert_true(labs((long)hal.torque_nm[HAL_LEG_A]) <= FX_Q9_22(65.0));
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.stance_leg, HAL_LEG_A);
    assert_true(fabs(t.s / 1073741824.0 - 0.3) < 1e-6);
    assert_int_equal(fw_command(&fw, FW_CMD_STOP), FW_OK);
    tick();
    assert_int_equal(state_of(), FW_STATE_IDLE);
    assert_int_equal(hal.torque_nm[0], 0);
    assert_int_equal(hal.torque_nm[1], 0);
    assert_int_equal(hal.faults_reported, 0);
    assert_int_equal(fw_command(&fw, FW_CMD_REENABLE), FW_ESTATE);
    assert_int_equal(fw_command(&fw, (fw_cmd_t)9), FW_ECMD);
}

static void test_invalid_sensor_faults(void **state)
{
    (void)state;
    walk_at(0.3);
    hal.sensors.hip[HAL_LEG_B].valid = false;
    tick();
    expect_fault(FW_FAULT_SENSOR_INVALID);
}

static void test_contact_switch_invalid_faults(void **state)
{
    (void)state;
    walk_at(0.3);
    hal.sensors.contact_valid = false;
    tick();
    expect_fault(FW_FAULT_SENSOR_INVALID);
}

static void test_failed_sensor_read_faults(void **state)
{
    (void)state;
    walk_at(0.3);
    hal.read_rc = HAL_ERR_IO;
    tick();
    expect_fault(FW_FAULT_SENSOR_INVALID);
}

static void test_stale_sensor_faults(void **state)
{
    (void)state;
    walk_at(0.3);
    hal.sensors.imu_pitch.age_us = 3000; /* = 3 ticks: still fresh */
    tick();
    assert_int_equal(state_of(), FW_STATE_WALK);
    hal.sensors.imu_pitch.age_us = 3001;
    tick();
    expect_fault(FW_FAULT_SENSOR_STALE);
}

static void test_drive_fault_faults_even_in_idle(void **state)
{
    (void)state;
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    tick();
    assert_int_equal(state_of(), FW_STATE_IDLE);
    hal.sensors.drive_fault[HAL_LEG_B] = 0x21;
    tick();
    expect_fault(FW_FAULT_DRIVE);
}

static void test_fall_pitch_faults(void **state)
{
    (void)state;
    walk_at(0.3);
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    q[2] = 1.05; /* torso beyond the 1.0 rad limit; legs keep their absolute angles */
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    tick();
    expect_fault(FW_FAULT_FALL_PITCH);
}

static void test_fall_height_faults(void **state)
{
    (void)state;
    walk_at(0.3);
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    q[0] = 1.1; /* r cos(1.1) = 0.45 r < r / 2 */
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    tick();
    expect_fault(FW_FAULT_FALL_HEIGHT);
}

static void test_deadline_miss_from_hal_timeout_faults(void **state)
{
    (void)state;
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    hal.wait_timeout_at = 5;
    hal.wait_stop_at = 10;
    assert_int_equal(fw_run(&fw), FW_OK); /* returns on HAL_ERR_STOP */
    now = hal.now_us;
    assert_int_equal(state_of(), FW_STATE_FAULT);
    assert_int_equal(cause(), FW_FAULT_DEADLINE);
    assert_int_equal(hal.last_fault.time_us, 5000u); /* the tick after the late one */
    assert_false(hal.enabled);
    assert_int_equal(hal.faults_reported, 1);
}

static void test_time_stamp_jump_is_a_deadline_miss(void **state)
{
    (void)state;
    walk_at(0.3);
    now += 1000u; /* a tick skipped: the next stamp is 2 periods later */
    tick();
    expect_fault(FW_FAULT_DEADLINE);
}

/* The deadline and stale decisions at their edges, fw_step called directly: a time stamp
 * step of floor(1.5 periods) is on time and one microsecond more is late (an odd tick_us,
 * so that 1.5 periods is not whole), a step back is late, the first call has no step; an
 * age equal to stale_limit_ticks * tick_us is fresh and one more is stale. Both in IDLE
 * and in WALK (fw_step runs the checks on two paths). The step's product 2 (now - last)
 * is formed modulo 2^64, so a jump of exactly 2^63 us reads as on time: kept as it was. */
static fw_state_t step_at(const hal_sensors_t *sn, uint64_t t_us)
{
    q9_22_t tq[2] = {1, 1};
    fw_state_t st = fw_step(&fw, sn, t_us, tq);
    if (st != FW_STATE_WALK) {
        assert_int_equal(tq[0], 0);
        assert_int_equal(tq[1], 0);
    }
    return st;
}

static uint32_t idle_fault_after(uint32_t tick_us, uint64_t t0_us, int64_t step_us, uint32_t age_us)
{
    fw_config_t c = fw_config_default();
    c.tick_us = tick_us;
    assert_int_equal(fw_init(&fw, &c, &GAIT_BOOK), FW_OK);
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    hal_sensors_t sn = sensors_for(q, dq, HAL_LEG_A);
    assert_int_equal(step_at(&sn, t0_us), FW_STATE_IDLE); /* the first call: any time */
    sn.hip[HAL_LEG_B].age_us = age_us;
    if (step_at(&sn, t0_us + (uint64_t)step_us) == FW_STATE_IDLE) return FW_FAULT_NONE;
    return cause();
}

static void test_deadline_and_stale_limits_at_their_edges(void **state)
{
    (void)state;
    const uint64_t t0 = 123456789u;
    /* tick 999 us: 1.5 periods = 1498.5 us; stale limit 3 x 999 = 2997 us */
    assert_int_equal(idle_fault_after(999u, t0, 1498, 0u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(999u, t0, 1499, 0u), FW_FAULT_DEADLINE);
    assert_int_equal(idle_fault_after(999u, t0, 0, 0u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(999u, t0, -1, 0u), FW_FAULT_DEADLINE);
    assert_int_equal(idle_fault_after(999u, 0u, 1498, 0u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(999u, UINT64_MAX - 1498u, 1498, 0u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(999u, t0, INT64_MAX, 0u), FW_FAULT_DEADLINE);
    assert_int_equal(idle_fault_after(999u, t0, INT64_MIN, 0u), FW_FAULT_NONE); /* + 2^63: 2 x step = 0 mod 2^64 */
    assert_int_equal(idle_fault_after(999u, t0, INT64_MIN + 1498, 0u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(999u, t0, INT64_MIN + 1499, 0u), FW_FAULT_DEADLINE);
    assert_int_equal(idle_fault_after(999u, t0, 1000, 2997u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(999u, t0, 1000, 2998u), FW_FAULT_SENSOR_STALE);
    assert_int_equal(idle_fault_after(999u, t0, 1000, UINT32_MAX), FW_FAULT_SENSOR_STALE);
    /* stale outranks the deadline */
    assert_int_equal(idle_fault_after(999u, t0, 5000, 2998u), FW_FAULT_SENSOR_STALE);
    /* tick 100000 us (the largest): 150000 us on time, 150001 late; stale 3e5 */
    assert_int_equal(idle_fault_after(100000u, t0, 150000, 300000u), FW_FAULT_NONE);
    assert_int_equal(idle_fault_after(100000u, t0, 150001, 0u), FW_FAULT_DEADLINE);
    assert_int_equal(idle_fault_after(100000u, t0, 1000, 300001u), FW_FAULT_SENSOR_STALE);
    /* in WALK (tick 1000 us): 1500 us on time, then 1501 late */
    (void)setup(NULL);
    walk_at(0.3);
    double q[3], dq[3];
    gait_state(0.3, q, dq);
    hal_sensors_t sn = sensors_for(q, dq, HAL_LEG_A);
    assert_int_equal(step_at(&sn, now + 1500u), FW_STATE_WALK);
    sn.imu_pitch.age_us = 3000u;
    assert_int_equal(step_at(&sn, now + 3000u), FW_STATE_WALK);
    assert_int_equal(step_at(&sn, now + 4501u), FW_STATE_FAULT);
    assert_int_equal(cause(), FW_FAULT_DEADLINE);
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.fault_time_us, now + 4501u);
    (void)setup(NULL);
    walk_at(0.3);
    assert_int_equal(step_at(&sn, now + 1000u), FW_STATE_WALK);
    sn.hip[HAL_LEG_A].age_us = 3001u;
    assert_int_equal(step_at(&sn, now + 2000u), FW_STATE_FAULT);
    assert_int_equal(cause(), FW_FAULT_SENSOR_STALE);
    (void)setup(NULL);
    walk_at(0.3);
    sn = sensors_for(q, dq, HAL_LEG_A);
    assert_int_equal(step_at(&sn, now - 1u), FW_STATE_FAULT);
    assert_int_equal(cause(), FW_FAULT_DEADLINE);
}

static void test_long_saturation_faults_after_the_limit(void **state)
{
    (void)state;
    fw_config_t c = fw_config_default();
    c.u_max_nm = FX_Q9_22(1.0); /* the gait needs far more: every tick saturates */
    assert_int_equal(fw_init(&fw, &c, &GAIT_BOOK), FW_OK);
    walk_at(0.3); /* first saturated tick */
    for (int i = 1; i < 50; i++) {
        assert_int_equal(state_of(), FW_STATE_WALK);
        assert_true(labs((long)hal.torque_nm[HAL_LEG_A]) <= FX_Q9_22(1.0));
        tick();
    }
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.saturated_ticks, 50u);
    assert_int_equal(state_of(), FW_STATE_WALK); /* 50 in a row is allowed, 51 is not */
    tick();
    expect_fault(FW_FAULT_TORQUE_LIMIT);
}

/* A gait whose decoupling matrix is singular at the book gait's phase-0.5 state:
 * det Lg Lf h = h0 det(r1, r2) + h1 det(r3, r1) + det(r3, r2) (r_i the rows of D^-1 B,
 * from the double model) is linear in H's first column (h0, h1); take the minimum-norm
 * zero and linear Bezier curves with slopes b_k' = -h_k / s' through that state. */
static gait_fx_t singular_gait(double q[3], double dq[3])
{
    gait_fx_t g = GAIT_BOOK;
    gait_state(0.5, q, dq);
    double h[2];
    test_singular_h(q, h);
    double sp = g.ds_dtheta1_per_rad * P26;
    const double mid[2] = {q[2], q[1]};
    g.degree = 3;
    for (int k = 0; k < 2; k++) {
        double slope = -h[k] / sp;
        for (int i = 0; i <= 6; i++) g.alpha_rad[k][i] = (i <= 3) ? rad(mid[k] + slope * (i / 3.0 - 0.5)) : 0;
        dq[k == 0 ? 2 : 1] = slope * sp * dq[0]; /* on the new constraints: dy = 0 */
    }
    return g;
}

static void test_singular_decoupling_matrix_faults(void **state)
{
    (void)state;
    double q[3], dq[3];
    gait_fx_t g = singular_gait(q, dq);
    fw_config_t c = fw_config_default();
    assert_int_equal(fw_init(&fw, &c, &g), FW_OK);
    hal.sensors = sensors_for(q, dq, HAL_LEG_A);
    tick();
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_OK);
    tick();
    expect_fault(FW_FAULT_SINGULAR);
}

static void test_fault_latches_until_reenable(void **state)
{
    (void)state;
    walk_at(0.3);
    hal.sensors.drive_fault[HAL_LEG_A] = 7;
    tick();
    expect_fault(FW_FAULT_DRIVE);
    hal.sensors.drive_fault[HAL_LEG_A] = 0; /* the cause goes away ... */
    for (int i = 0; i < 100; i++) tick();
    assert_int_equal(state_of(), FW_STATE_FAULT); /* ... the fault stays */
    assert_false(hal.enabled);
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_ESTATE);
    assert_int_equal(fw_command(&fw, FW_CMD_STOP), FW_ESTATE);
    assert_int_equal(state_of(), FW_STATE_FAULT);
    assert_int_equal(fw_command(&fw, FW_CMD_REENABLE), FW_OK);
    assert_int_equal(state_of(), FW_STATE_INIT);
    tick();
    assert_int_equal(state_of(), FW_STATE_IDLE);
    assert_true(hal.enabled);
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.fault_code, FW_FAULT_NONE);
    assert_int_equal(t.last_fault_code, FW_FAULT_DRIVE);
}

/* fw_step directly: the swing foot's switch and the phase decide a swap. */
static int32_t stance_after(double s, const bool *contact, int n)
{
    fw_config_t c = fw_config_default();
    assert_int_equal(fw_init(&fw, &c, &GAIT_BOOK), FW_OK);
    double q[3], dq[3];
    gait_state(s, q, dq);
    hal_sensors_t sn = sensors_for(q, dq, HAL_LEG_A);
    q9_22_t tau[2];
    uint64_t t = 1000;
    assert_int_equal(fw_step(&fw, &sn, t, tau), FW_STATE_IDLE);
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_OK);
    for (int i = 0; i < n; i++) {
        sn.foot_contact[HAL_LEG_B] = contact[i]; /* B is the swing leg */
        t += 1000;
        assert_int_equal(fw_step(&fw, &sn, t, tau), FW_STATE_WALK);
        fw_telemetry_t tl;
        fw_get_telemetry(&fw, &tl);
        if (tl.stance_leg != HAL_LEG_A) return tl.stance_leg;
    }
    return HAL_LEG_A;
}

static void test_stance_swap_needs_debounce_and_phase(void **state)
{
    (void)state;
    const bool on[20] = {true, true, true, true, true, true, true, true, true, true,
                         true, true, true, true, true, true, true, true, true, true};
    const bool one[3] = {false, true, false};
    const bool chatter[12] = {true, false, true, false, true, false, true, false, true, false, true, false};
    /* the mid-stance graze (s = 0.5) never swaps, however long the switch reads true */
    assert_int_equal(stance_after(0.5, on, 20), HAL_LEG_A);
    assert_int_equal(stance_after(0.74, on, 20), HAL_LEG_A);
    /* late in the step: one true reading is not enough, nor is a chattering switch */
    assert_int_equal(stance_after(0.8, one, 3), HAL_LEG_A);
    assert_int_equal(stance_after(0.8, chatter, 12), HAL_LEG_A);
    /* two consecutive true readings at s >= 0.75 swap */
    assert_int_equal(stance_after(0.8, on, 2), HAL_LEG_B);
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.stance_swaps, 1u);
    /* after the swap theta1 is the old swing leg: s restarts near 0 (the book gait's
     * swing leg at s = 0.8 is at -0.19 rad, i.e. s of about 0.26 for the new stance) */
    assert_true(t.s < FX_Q1_30(0.5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_config_validation_names_each_bad_field, setup),
        cmocka_unit_test_setup(test_init_idle_walk_stop_sequence, setup),
        cmocka_unit_test_setup(test_invalid_sensor_faults, setup),
        cmocka_unit_test_setup(test_contact_switch_invalid_faults, setup),
        cmocka_unit_test_setup(test_failed_sensor_read_faults, setup),
        cmocka_unit_test_setup(test_stale_sensor_faults, setup),
        cmocka_unit_test_setup(test_drive_fault_faults_even_in_idle, setup),
        cmocka_unit_test_setup(test_fall_pitch_faults, setup),
        cmocka_unit_test_setup(test_fall_height_faults, setup),
        cmocka_unit_test_setup(test_deadline_miss_from_hal_timeout_faults, setup),
        cmocka_unit_test_setup(test_time_stamp_jump_is_a_deadline_miss, setup),
        cmocka_unit_test_setup(test_deadline_and_stale_limits_at_their_edges, setup),
        cmocka_unit_test_setup(test_long_saturation_faults_after_the_limit, setup),
        cmocka_unit_test_setup(test_singular_decoupling_matrix_faults, setup),
        cmocka_unit_test_setup(test_fault_latches_until_reenable, setup),
        cmocka_unit_test_setup(test_stance_swap_needs_debounce_and_phase, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
