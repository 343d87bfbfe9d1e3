/* test_can_wire.c - the in-process CAN transport (hal/sim/hal_sim_wire.c) against the plant read directly and eqs S1/S2 */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hal/can/can_config.h"
#include "hal/sim/hal_sim_wire.h"

static plant_t g_plant;
static hal_sim_wire_t g_w;
static uint64_t g_tick;

/* A standing-ish start: the plant's own validation accepts it; torques small. */
static void setup_world(void)
{
    plant_config_t pc;
    plant_config_default(&pc);
    plant_state_t s0;
    memset(&s0, 0, sizeof s0);
    s0.q_rad[0] = 0.05, s0.q_rad[1] = -0.05, s0.q_rad[2] = 0.1;
    assert_int_equal(plant_init(&g_plant, &pc, &s0), PLANT_OK);
    hal_sim_wire_init(&g_w, CAN_CFG_TICK_US, 0, NULL);
    g_tick = 0;
}

/* One backend tick as hal_sim does it with the wire on; returns the applied torques. */
static void tick(double tau[2])
{
    uint64_t t = g_tick * CAN_CFG_TICK_US;
    hal_sim_wire_exchange(&g_w, &g_plant, t, tau);
    (void)plant_step(&g_plant, 1e-3, tau);
    g_tick++;
    hal_sim_wire_receive(&g_w, t, g_tick * CAN_CFG_TICK_US);
}

/* Eq S1 then S2 for the torque field, in double (independent of can_proto's integers). */
static double t_through_wire(double t_nm)
{
    double raw = floor((t_nm + 65.0) * 4095.0 / 130.0);
    return raw * 130.0 / 4095.0 - 65.0;
}

static void test_enable_sequence_and_quantised_torque(void **st)
{
    (void)st;
    setup_world();
    double tau[2];
    const q9_22_t cmd[2] = {(q9_22_t)lrint(ldexp(10.3, 22)), (q9_22_t)lrint(ldexp(-7.77, 22))};
    assert_int_equal(hal_sim_wire_write(&g_w, cmd), HAL_ERR_STATE); /* disabled */
    tick(tau); /* a zero poll: drives at rest */
    assert_true(tau[0] == 0.0 && tau[1] == 0.0);
    assert_int_equal(hal_sim_wire_enable(&g_w, true, g_tick * 1000u), HAL_OK);
    for (int k = 0; k < 2; k++) { /* enter (zero already went out), then the first torque */
        assert_int_equal(hal_sim_wire_write(&g_w, cmd), HAL_OK);
        tick(tau);
    }
    assert_int_equal(g_w.far.drv[0].state, DRIVE_MOTOR);
    /* exact: the drive's torque is the decoded 12-bit value (kp = kd = 0); 1e-6 covers q9_22 rounding */
    assert_true(fabs(tau[0] - t_through_wire(10.3)) < 1e-6);
    assert_true(fabs(tau[1] - t_through_wire(-7.77)) < 1e-6);
    assert_true(fabs(tau[0] - 10.3) <= 130.0 / 4095.0);
    /* 2 frames to the drives, 2 replies, 1 IMU frame per tick */
    assert_int_equal(g_w.frames_on_bus, 3u * 5u);
}

static void test_readings_are_one_tick_late_and_quantised(void **st)
{
    (void)st;
    setup_world();
    double tau[2];
    assert_int_equal(hal_sim_wire_enable(&g_w, true, 0), HAL_OK);
    for (int k = 0; k < 30; k++) {
        double phi_before[2], w_before[2];
        for (int i = 0; i < 2; i++) can_mem_far_measure(&g_plant, i, &phi_before[i], &w_before[i]);
        double th3 = g_plant.s.q_rad[2], dth3 = g_plant.s.dq_rad_s[2];
        const q9_22_t z[2] = {0, 0};
        (void)hal_sim_wire_write(&g_w, z);
        tick(tau);
        hal_sensors_t s;
        hal_sim_wire_sensors(&g_w, g_tick * 1000u, &s);
        for (int i = 0; i < 2; i++) {
            assert_true(s.hip[i].valid);
            assert_int_equal(s.hip[i].age_us, 1000u); /* the replies of the tick before */
            /* position LSB 25/65535 rad (16 bits over +-12.5), rate LSB 100/4095 rad/s: floor, so < 1 LSB + rounding */
            assert_true(fabs(ldexp(s.hip[i].angle_rad, -29) - phi_before[i]) <= 25.0 / 65535 + 1e-8);
            assert_true(fabs(ldexp(s.hip[i].rate_rad_s, -26) - w_before[i]) <= 100.0 / 4095 + 1e-6);
        }
        /* IMU: rounded to 2^-21 rad and 2^-18 rad/s (half an LSB) */
        assert_true(fabs(ldexp(s.imu_pitch.angle_rad, -29) - th3) <= ldexp(1, -22) + 1e-9);
        assert_true(fabs(ldexp(s.imu_pitch.rate_rad_s, -26) - dth3) <= ldexp(1, -19) + 1e-9);
        assert_true(s.contact_valid && s.foot_contact[HAL_LEG_A]);
    }
}

static void test_drive_fault_goes_safe_and_exits(void **st)
{
    (void)st;
    setup_world();
    double tau[2];
    assert_int_equal(hal_sim_wire_enable(&g_w, true, 0), HAL_OK);
    const q9_22_t z[2] = {0, 0};
    for (int k = 0; k < 5; k++) { (void)hal_sim_wire_write(&g_w, z); tick(tau); }
    drive_inject_fault(&g_w.far.drv[1], CAN_FAULT_OVERCURRENT);
    (void)hal_sim_wire_write(&g_w, z);
    tick(tau);
    assert_int_equal(g_w.pol.mode, CAN_POLICY_SAFE);
    hal_sensors_t s;
    hal_sim_wire_sensors(&g_w, g_tick * 1000u, &s);
    assert_int_equal(s.drive_fault[1], CAN_FAULT_OVERCURRENT);
    assert_int_equal(hal_sim_wire_write(&g_w, z), HAL_ERR_STATE);
    assert_int_equal(hal_sim_wire_enable(&g_w, true, g_tick * 1000u), HAL_ERR_STATE); /* latched */
    tick(tau); /* exit motor mode goes out */
    assert_int_equal(g_w.far.drv[0].state, DRIVE_REST);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_enable_sequence_and_quantised_torque),
        cmocka_unit_test(test_readings_are_one_tick_late_and_quantised),
        cmocka_unit_test(test_drive_fault_goes_safe_and_exits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
