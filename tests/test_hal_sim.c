/* test_hal_sim.c - the lockstep sim backend: time, sensor signs, leg swap, fault injection, reproducibility, the operator's schedule */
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
#include "hal/hal.h"
#include "hal/sim/hal_sim.h"

static const double PI = 3.14159265358979323846;
#define LSB_Q2_29 (1.0 / 536870912.0)
#define LSB_Q5_26 (1.0 / 67108864.0)

static double ang(const hal_channel_t *c) { return (double)c->angle_rad * LSB_Q2_29; }
static double rate(const hal_channel_t *c) { return (double)c->rate_rad_s * LSB_Q5_26; }

static void start(hal_sim_config_t *c)
{
    assert_int_equal(hal_sim_configure(c), HAL_OK);
    assert_int_equal(hal_init(1000), HAL_OK);
}

static void defaults(hal_sim_config_t *c)
{
    hal_sim_config_default(c);
    c->plant.hip_min_frac = 0.0; /* let the passive walker flop without ending the run */
    c->plant.torso_max_rad = PI;
    c->plant.fall_depth_m = 10.0;
}

/* The operator's schedule reaches the firmware through the one loop: fw_loop_once hands each
 * due command (hal_take_command) to fw_command, after that tick's fw_tick: STOP while walking ->
 * IDLE, REENABLE outside FAULT refused, WALK -> WALK again; a bad schedule entry is refused. */
static void test_scheduled_commands_reach_the_firmware(void **st)
{
    (void)st;
    hal_sim_config_t c;
    hal_sim_config_default(&c);
    assert_int_equal(hal_sim_configure(&c), HAL_OK);
    assert_int_equal(hal_sim_schedule_command(20, HAL_CMD_STOP), HAL_OK);
    assert_int_equal(hal_sim_schedule_command(30, HAL_CMD_REENABLE), HAL_OK);
    assert_int_equal(hal_sim_schedule_command(40, HAL_CMD_WALK), HAL_OK);
    assert_int_equal(hal_sim_schedule_command(39, HAL_CMD_STOP), HAL_ERR_ARG); /* before the previous one */
    assert_int_equal(hal_sim_schedule_command(50, HAL_CMD_NONE), HAL_ERR_ARG);
    assert_int_equal(hal_sim_schedule_command(50, (hal_cmd_t)4), HAL_ERR_ARG);
    assert_int_equal(hal_init(1000), HAL_OK);
    static fw_t fw;
    const fw_config_t fc = fw_config_default();
    assert_int_equal(fw_init(&fw, &fc, &GAIT_DEFAULT), FW_OK);
    (void)fw_tick(&fw); /* tick 0: INIT -> IDLE */
    assert_int_equal(fw_command(&fw, FW_CMD_WALK), FW_OK);
    fw_telemetry_t t;
    for (uint64_t k = 1; k <= 45; k++) {
        assert_int_equal(fw_loop_once(&fw), HAL_OK);
        assert_int_equal(hal_sim_tick(), k);
        fw_get_telemetry(&fw, &t);
        const fw_state_t want = k < 20 ? FW_STATE_WALK : k < 40 ? FW_STATE_IDLE : FW_STATE_WALK;
        if (t.state != want) fail_msg("tick %u: state %s, want %s", (unsigned)k, fw_state_name(t.state), fw_state_name(want));
    }
    uint32_t applied = 0, refused = 0;
    fw_command_counts(&fw, &applied, &refused);
    assert_int_equal(applied, 2); /* STOP, WALK */
    assert_int_equal(refused, 1); /* REENABLE: not in FAULT */
    assert_int_equal(hal_take_command(), HAL_CMD_NONE); /* each handed out once */
}

static void test_time_advances_only_in_wait_next_tick(void **st)
{
    (void)st;
    hal_sim_config_t c;
    defaults(&c);
    start(&c);
    plant_state_t s0 = hal_sim_plant()->s;
    hal_sensors_t a, b;
    assert_int_equal(hal_time_now_us(), 0);
    assert_int_equal(hal_read_sensors(&a), HAL_OK);
    assert_int_equal(hal_drives_enable(true), HAL_OK);
    const q9_22_t tq[2] = {FX_Q9_22(5.0), FX_Q9_22(-3.0)};
    for (int k = 0; k < 10; k++) assert_int_equal(hal_write_torques(tq), HAL_OK);
    assert_int_equal(hal_read_sensors(&b), HAL_OK);
    assert_int_equal(hal_time_now_us(), 0);
    assert_memory_equal(&s0, &hal_sim_plant()->s, sizeof s0); /* nothing moved */
    assert_int_equal(a.imu_pitch.angle_rad, b.imu_pitch.angle_rad);
    assert_int_equal(hal_wait_next_tick(), HAL_OK);
    assert_int_equal(hal_time_now_us(), 1000);
    assert_true(fabs(hal_sim_plant()->s.t_s - 1e-3) < 1e-15);
    double tau[2];
    hal_sim_applied_torque(tau);
    assert_true(tau[0] == 5.0 && tau[1] == -3.0);
}

static void test_torque_refused_while_disabled(void **st)
{
    (void)st;
    hal_sim_config_t c;
    defaults(&c);
    start(&c);
    const q9_22_t tq[2] = {FX_Q9_22(5.0), FX_Q9_22(5.0)};
    assert_int_equal(hal_write_torques(tq), HAL_ERR_STATE);
    assert_int_equal(hal_wait_next_tick(), HAL_OK);
    double tau[2];
    hal_sim_applied_torque(tau);
    assert_true(tau[0] == 0.0 && tau[1] == 0.0);
    assert_int_equal(hal_drives_enable(true), HAL_OK);
    assert_int_equal(hal_write_torques(tq), HAL_OK);
    assert_int_equal(hal_drives_enable(false), HAL_OK);
    assert_int_equal(hal_wait_next_tick(), HAL_OK);
    hal_sim_applied_torque(tau);
    assert_true(tau[0] == 0.0 && tau[1] == 0.0);
}

/* phi_i = theta3 - theta_leg_i per physical leg, within one LSB of the format. */
static void check_signs(void)
{
    const plant_state_t *s = &hal_sim_plant()->s;
    int st = s->stance_leg, sw = 1 - st;
    hal_sensors_t h;
    assert_int_equal(hal_read_sensors(&h), HAL_OK);
    assert_true(fabs(ang(&h.hip[st]) - (s->q_rad[2] - s->q_rad[0])) <= LSB_Q2_29);
    assert_true(fabs(ang(&h.hip[sw]) - (s->q_rad[2] - s->q_rad[1])) <= LSB_Q2_29);
    assert_true(fabs(rate(&h.hip[st]) - (s->dq_rad_s[2] - s->dq_rad_s[0])) <= LSB_Q5_26);
    assert_true(fabs(rate(&h.hip[sw]) - (s->dq_rad_s[2] - s->dq_rad_s[1])) <= LSB_Q5_26);
    assert_true(fabs(ang(&h.imu_pitch) - s->q_rad[2]) <= LSB_Q2_29);
    assert_true(fabs(rate(&h.imu_pitch) - s->dq_rad_s[2]) <= LSB_Q5_26);
    assert_true(h.foot_contact[st] && h.contact_valid);
    assert_true(h.hip[0].valid && h.hip[1].valid && h.imu_pitch.valid && h.hip[0].age_us == 0);
}

static void test_sensors_follow_plant_with_documented_signs(void **st)
{
    (void)st;
    hal_sim_config_t c;
    defaults(&c);
    start(&c);
    check_signs();
    for (int k = 0; k < 50; k++) {
        assert_int_equal(hal_wait_next_tick(), HAL_OK);
        check_signs();
    }
    /* a positive torque on leg A drives phi_A up (hal.h): compare against zero torque */
    double phi_rate[2];
    for (int run = 0; run < 2; run++) {
        start(&c);
        assert_int_equal(hal_drives_enable(true), HAL_OK);
        const q9_22_t tq[2] = {run ? FX_Q9_22(20.0) : 0, 0};
        assert_int_equal(hal_write_torques(tq), HAL_OK);
        for (int k = 0; k < 5; k++) assert_int_equal(hal_wait_next_tick(), HAL_OK);
        hal_sensors_t h;
        assert_int_equal(hal_read_sensors(&h), HAL_OK);
        phi_rate[run] = rate(&h.hip[HAL_LEG_A]);
    }
    assert_true(phi_rate[1] > phi_rate[0] + 0.01);
}

/* Theta rule, stance leg A just short of theta1d: after the impact leg B is the stance
 * leg, its switch is closed, and each physical leg's encoder is continuous (the angles
 * do not jump at an impact, only the labels). */
static void test_legs_swap_physical_roles_at_impact(void **st)
{
    (void)st;
    hal_sim_config_t c;
    defaults(&c);
    c.plant.rule = PLANT_RULE_THETA;
    c.plant.stop_on_invalid = false;
    const double q[3] = {PI / 8 - 0.01, -PI / 8 + 0.05, 0.3}, dq[3] = {1.5, -2.0, -0.4};
    memcpy(c.init.q_rad, q, sizeof q);
    memcpy(c.init.dq_rad_s, dq, sizeof dq);
    start(&c);
    hal_sensors_t before, after;
    int k;
    for (k = 0; k < 50 && plant_impact_count(hal_sim_plant()) == 0; k++) {
        assert_int_equal(hal_read_sensors(&before), HAL_OK);
        assert_int_equal(hal_wait_next_tick(), HAL_OK);
    }
    assert_int_equal(plant_impact_count(hal_sim_plant()), 1);
    assert_int_equal(hal_sim_plant()->s.stance_leg, HAL_LEG_B);
    assert_int_equal(hal_read_sensors(&after), HAL_OK);
    check_signs();
    assert_true(after.foot_contact[HAL_LEG_B]);
    /* one tick at |rate| < 3 rad/s moves an angle < 3e-3 rad; a relabelling bug would
     * jump phi_A by theta1 - theta2 ~ 0.8 rad */
    for (int i = 0; i < 2; i++) assert_true(fabs(ang(&after.hip[i]) - ang(&before.hip[i])) < 5e-3);
}

static void test_injected_faults_appear(void **st)
{
    (void)st;
    hal_sim_config_t c;
    defaults(&c);
    assert_int_equal(hal_sim_configure(&c), HAL_OK);
    assert_int_equal(hal_sim_inject_sensor(HAL_SIM_CH_HIP_A, HAL_SIM_SENSOR_STALE, 3), HAL_OK);
    assert_int_equal(hal_sim_inject_sensor(HAL_SIM_CH_IMU, HAL_SIM_SENSOR_INVALID, 5), HAL_OK);
    assert_int_equal(hal_sim_inject_sensor(HAL_SIM_CH_CONTACT, HAL_SIM_SENSOR_INVALID, 6), HAL_OK);
    assert_int_equal(hal_sim_inject_drive_fault(HAL_LEG_B, 42, 2), HAL_OK);
    assert_int_equal(hal_sim_inject_missed_deadline(7, 3), HAL_OK);
    assert_int_equal(hal_init(1000), HAL_OK);
    assert_int_equal(hal_drives_enable(true), HAL_OK);
    const q9_22_t tq[2] = {FX_Q9_22(1.0), FX_Q9_22(2.0)};
    hal_sensors_t h, at2;
    for (uint64_t tick = 1; tick <= 6; tick++) {
        assert_int_equal(hal_write_torques(tq), HAL_OK);
        assert_int_equal(hal_wait_next_tick(), HAL_OK);
        assert_int_equal(hal_read_sensors(&h), HAL_OK);
        double tau[2];
        hal_sim_applied_torque(tau);
        assert_true(tau[0] == 1.0);
        assert_true(tau[1] == (tick - 1 >= 2 ? 0.0 : 2.0)); /* limp from tick 2 on */
        assert_int_equal(h.drive_fault[HAL_LEG_B], tick >= 2 ? 42 : 0);
        assert_int_equal(h.drive_fault[HAL_LEG_A], 0);
        if (tick == 2) at2 = h;
        if (tick >= 3) { /* stale: frozen at tick 2, valid, age grows */
            assert_int_equal(h.hip[HAL_LEG_A].angle_rad, at2.hip[HAL_LEG_A].angle_rad);
            assert_true(h.hip[HAL_LEG_A].valid);
            assert_int_equal(h.hip[HAL_LEG_A].age_us, (tick - 2) * 1000);
        }
        assert_int_equal(h.hip[HAL_LEG_B].age_us, 0);
        assert_true(h.imu_pitch.valid == (tick < 5));
        if (tick >= 5) assert_int_equal(h.imu_pitch.age_us, (tick - 4) * 1000);
        assert_true(h.contact_valid == (tick < 6));
    }
    /* the wait that makes tick 7 makes tick 10 and says it was late */
    assert_int_equal(hal_wait_next_tick(), HAL_ERR_TIMEOUT);
    assert_int_equal(hal_time_now_us(), 10000);
    assert_int_equal(hal_sim_tick(), 10);
    assert_true(fabs(hal_sim_plant()->s.t_s - 0.010) < 1e-12);
    assert_int_equal(hal_wait_next_tick(), HAL_OK);
    /* firmware-reported faults are logged with their time */
    hal_fault_t f = {.code = 7, .time_us = hal_time_now_us()};
    hal_report_fault(&f);
    assert_int_equal(hal_sim_fault_count(), 1);
    assert_int_equal(hal_sim_fault_get(0)->code, 7);
    assert_int_equal(hal_sim_fault_get(0)->time_us, 11000);
}

static void test_run_stops_at_duration_and_steps(void **st)
{
    (void)st;
    hal_sim_config_t c;
    defaults(&c);
    c.max_duration_s = 0.010;
    start(&c);
    int ok = 0;
    while (hal_wait_next_tick() == HAL_OK) ok++;
    assert_int_equal(ok, 9); /* the 10th tick reaches 10 ms and returns STOP */
    assert_int_equal(hal_sim_stop_reason(), HAL_SIM_DURATION_DONE);
    assert_int_equal(hal_wait_next_tick(), HAL_ERR_STOP);
    assert_int_equal(hal_time_now_us(), 10000);
    /* a fall stops it too (default limits: the passive walker's torso falls) */
    hal_sim_config_default(&c);
    start(&c);
    int n = 0;
    while (n < 5000 && hal_wait_next_tick() == HAL_OK) n++;
    assert_true(n < 5000);
    assert_int_equal(hal_sim_stop_reason(), HAL_SIM_FELL);
    assert_non_null(strstr(hal_sim_stop_text(), "fall"));
    assert_int_equal(hal_init(50), HAL_ERR_ARG);
}

/* Two runs with the same config (noise on, seeded, torque pattern): identical bytes. */
static void run_record(double q_out[3], double dq_out[3], hal_sensors_t *last)
{
    hal_sim_config_t c;
    defaults(&c);
    c.enc_noise_rad = 1e-3;
    c.imu_noise_rad = 1e-3;
    c.imu_rate_noise_rad_s = 1e-2;
    c.seed = 1234;
    start(&c);
    assert_int_equal(hal_drives_enable(true), HAL_OK);
    for (int k = 0; k < 400; k++) {
        hal_sensors_t h;
        assert_int_equal(hal_read_sensors(&h), HAL_OK);
        q9_22_t tq[2] = {-(q9_22_t)(h.hip[0].angle_rad >> 3), (q9_22_t)(h.imu_pitch.rate_rad_s >> 2)};
        assert_int_equal(hal_write_torques(tq), HAL_OK);
        hal_err_t e = hal_wait_next_tick();
        assert_true(e == HAL_OK || e == HAL_ERR_STOP);
    }
    memcpy(q_out, hal_sim_plant()->s.q_rad, 3 * sizeof(double));
    memcpy(dq_out, hal_sim_plant()->s.dq_rad_s, 3 * sizeof(double));
    assert_int_equal(hal_read_sensors(last), HAL_OK);
}

static void test_runs_are_bit_for_bit_reproducible(void **st)
{
    (void)st;
    double q1[3], dq1[3], q2[3], dq2[3];
    hal_sensors_t h1, h2;
    run_record(q1, dq1, &h1);
    run_record(q2, dq2, &h2);
    assert_memory_equal(q1, q2, sizeof q1);
    assert_memory_equal(dq1, dq2, sizeof dq1);
    assert_int_equal(h1.hip[0].angle_rad, h2.hip[0].angle_rad);
    assert_int_equal(h1.imu_pitch.rate_rad_s, h2.imu_pitch.rate_rad_s);
    assert_true(q1[0] != hal_sim_plant()->cfg.theta1d_rad); /* it did move */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_time_advances_only_in_wait_next_tick),
        cmocka_unit_test(test_torque_refused_while_disabled),
        cmocka_unit_test(test_sensors_follow_plant_with_documented_signs),
        cmocka_unit_test(test_legs_swap_physical_roles_at_impact),
        cmocka_unit_test(test_injected_faults_appear),
        cmocka_unit_test(test_run_stops_at_duration_and_steps),
        cmocka_unit_test(test_runs_are_bit_for_bit_reproducible),
        cmocka_unit_test(test_scheduled_commands_reach_the_firmware),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
