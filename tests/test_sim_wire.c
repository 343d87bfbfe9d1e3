/* test_sim_wire.c - hal/sim with can_wire: biped-sim's loop (sim_walk) over the in-memory CAN frames, against eqs S1/S2 and the plant */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host_sim/world/can_mem.h"
#include "host_sim/sim_walk.h"

/* Torque field LSB (docs/can.md, eq S1: 12 bits over [-65, 65] N m). */
static const double T_LSB_NM = 130.0 / 4095.0;

static void wire_cfg(sim_walk_cfg_t *c, uint32_t steps)
{
    sim_walk_cfg_default(c);
    c->sim.can_wire = true;
    c->sim.tick_sync = HAL_SIM_TICK_FREE;
    c->sim.max_steps = steps;
    c->sim.max_duration_s = 10.0 + 5.0 * steps;
}

/* The walk: 20 steps with the firmware's torques on the 12-bit lattice at every tick, and the
 * readings the firmware gets = the previous tick's plant through the frames (age one period).
 * dir/zero: how the drives are mounted (both ends); the firmware's view (hal.h's phi, the
 * joint torque) must not depend on it. Returns the ticks the 20 steps took. */
static uint64_t walk_checked(const int dir[2], const double zero_rad[2])
{
    sim_walk_cfg_t c;
    wire_cfg(&c, 20);
    for (int i = 0; i < 2; i++) {
        c.sim.wire_dir[i] = dir[i];
        c.sim.wire_zero_rad[i] = zero_rad[i];
    }
    sim_walk_t *w = malloc(sizeof *w);
    assert_non_null(w);
    char err[200];
    assert_int_equal(sim_walk_start(w, &c, err, sizeof err), 0);
    uint64_t nonzero = 0, ticks = 0;
    int t;
    for (;;) {
        const plant_t *p = hal_sim_plant();
        double phi[2], rate[2], th3 = p->s.q_rad[2], dth3 = p->s.dq_rad_s[2];
        for (int i = 0; i < 2; i++) can_mem_far_measure(p, i, &phi[i], &rate[i]);
        if ((t = sim_walk_tick(w)) != 0) break;
        ticks++;
        double tau[2];
        hal_sim_applied_torque(tau);
        for (int i = 0; i < 2; i++) {
            /* exactly 0 while a drive is not in motor mode (the start-up); else on the lattice
             * -65 + k * LSB, k in [0, 4095] (0 N m itself is not on it: 4095 is odd); the drive
             * decodes into q9.22, so within 2^-23 N m */
            if (tau[i] == 0.0) continue;
            double k = (tau[i] + 65.0) / T_LSB_NM;
            assert_true(fabs(k - nearbyint(k)) * T_LSB_NM <= ldexp(1, -23) + 1e-12);
            assert_true(k > -0.5 && k < 4095.5);
            nonzero++;
        }
        hal_sensors_t s;
        assert_int_equal(hal_read_sensors(&s), HAL_OK);
        for (int i = 0; i < 2; i++) {
            assert_true(s.hip[i].valid);
            assert_int_equal(s.hip[i].age_us, 1000u); /* the replies of the tick before */
            /* 16-bit position LSB 25/65535 rad, 12-bit rate LSB 100/4095 rad/s (floor): < 1 LSB + rounding */
            assert_true(fabs(ldexp(s.hip[i].angle_rad, -29) - phi[i]) <= 25.0 / 65535 + 1e-8);
            assert_true(fabs(ldexp(s.hip[i].rate_rad_s, -26) - rate[i]) <= 100.0 / 4095 + 1e-6);
        }
        /* IMU frame: 2^-21 rad and 2^-18 rad/s, rounded twice (to q2.29/q5.26, then to the
         * frame's LSB): on the lattice and within half an LSB plus half a q-format LSB */
        assert_int_equal(s.imu_pitch.angle_rad % (1 << 8), 0);
        assert_int_equal(s.imu_pitch.rate_rad_s % (1 << 8), 0);
        assert_true(fabs(ldexp(s.imu_pitch.angle_rad, -29) - th3) <= ldexp(1, -22) + ldexp(1, -30));
        assert_true(fabs(ldexp(s.imu_pitch.rate_rad_s, -26) - dth3) <= ldexp(1, -19) + ldexp(1, -27));
    }
    assert_int_equal(t, 1);
    assert_int_equal(hal_sim_stop_reason(), HAL_SIM_STEPS_DONE);
    assert_int_equal(plant_impact_count(hal_sim_plant()), 20u);
    assert_true(w->walk_cmd_ok);
    assert_true(nonzero > ticks); /* most ticks carried torque (2 legs per tick) */
    fw_telemetry_t tel;
    fw_get_telemetry(&w->fw, &tel);
    assert_int_equal(tel.state, FW_STATE_WALK);
    assert_int_equal(hal_sim_fault_count(), 0u);
    free(w);
    return ticks;
}

static void test_walks_with_quantised_torque_and_late_readings(void **st)
{
    (void)st;
    const int dir[2] = {1, 1};
    const double zero[2] = {0.0, 0.0};
    (void)walk_checked(dir, zero);
}

/* Drives mounted the other way round and zeroed away from phi = 0 (hal/can/can_config.h's
 * mounting, on both ends): walk_checked's per-tick checks of what the firmware reads (phi within
 * one wire LSB) and what the joints get (the torque lattice) hold for every mounting, and the
 * walk is the same one. With the zeros moved only, the 20 steps take the same ticks to within 5
 * (the lattice falls elsewhere). A reversed drive flips the sign of the wire's floor bias (eq
 * S1 floors both the position and the torque field: the firmware reads phi about half an LSB
 * high instead of low, the joint gets about half a torque LSB more instead of less): measured,
 * each reversed drive shortens the 20 steps by 168 of 15018 ticks (1.1 %), so they are held
 * to within 2 % per reversed drive. */
static void test_mirrored_and_offset_drives_walk_the_same(void **st)
{
    (void)st;
    const int plain[2] = {1, 1}, rev_a[2] = {-1, 1}, rev_b[2] = {1, -1}, rev_ab[2] = {-1, -1};
    const double z0[2] = {0.0, 0.0}, z1[2] = {0.25, -0.4}, z2[2] = {-3.0, 2.9};
    const uint64_t t0 = walk_checked(plain, z0), t_off = walk_checked(plain, z1);
    const uint64_t t_a = walk_checked(rev_a, z1), t_b = walk_checked(rev_b, z2), t_ab = walk_checked(rev_ab, z0);
    print_message("wire: 20 steps in %llu ticks (plain), %llu (zeros moved), %llu (A reversed), %llu (B reversed, "
                  "zeros near pi), %llu (both reversed)\n",
                  (unsigned long long)t0, (unsigned long long)t_off, (unsigned long long)t_a, (unsigned long long)t_b,
                  (unsigned long long)t_ab);
    assert_true(t_off + 5u >= t0 && t_off <= t0 + 5u);
    assert_true(fabs((double)t_a - (double)t0) <= 0.02 * (double)t0);
    assert_true(fabs((double)t_b - (double)t0) <= 0.02 * (double)t0);
    assert_true(fabs((double)t_ab - (double)t0) <= 0.04 * (double)t0);
}

/* The combinations the wire cannot honour are refused, with a reason. */
static void test_wire_refuses_what_it_cannot_do(void **st)
{
    (void)st;
    hal_sim_config_t c;
    hal_sim_config_default(&c);
    assert_false(c.can_wire); /* the default stays ideal */
    c.can_wire = true;
    c.tick_sync = HAL_SIM_TICK_CONTACT;
    assert_int_equal(hal_sim_configure(&c), HAL_ERR_ARG);
    assert_non_null(strstr(hal_sim_error_text(), "tick sync FREE"));
    c.tick_sync = HAL_SIM_TICK_FREE;
    c.imu_noise_rad = 1e-3;
    assert_int_equal(hal_sim_configure(&c), HAL_ERR_ARG);
    c.imu_noise_rad = 0.0;
    c.wire_dir[1] = 0; /* a mounting direction is +1 or -1 */
    assert_int_equal(hal_sim_configure(&c), HAL_ERR_ARG);
    assert_non_null(strstr(hal_sim_error_text(), "direction"));
    c.wire_dir[1] = -1;
    c.wire_zero_rad[0] = 3.2; /* outside (-pi, pi) */
    assert_int_equal(hal_sim_configure(&c), HAL_ERR_ARG);
    assert_non_null(strstr(hal_sim_error_text(), "zero"));
    c.wire_zero_rad[0] = 0.0;
    assert_int_equal(hal_sim_configure(&c), HAL_OK);
    assert_int_equal(hal_sim_inject_sensor(HAL_SIM_CH_IMU, HAL_SIM_SENSOR_STALE, 5), HAL_ERR_ARG);
    assert_int_equal(hal_sim_inject_drive_fault(HAL_LEG_A, 7u, 5), HAL_ERR_ARG);
    assert_int_equal(hal_sim_inject_missed_deadline(5, 2), HAL_OK);
}

/* Drives: refused before the enable, then the wire's enable sequence (a zero command, enter
 * motor mode, torque): the commanded torque reaches the plant in the third tick, quantised
 * (eqs S1/S2). */
static void test_enable_then_torque_through_the_hal(void **st)
{
    (void)st;
    hal_sim_config_t c;
    hal_sim_config_default(&c);
    c.can_wire = true;
    assert_int_equal(hal_sim_configure(&c), HAL_OK);
    assert_int_equal(hal_init(1000u), HAL_OK);
    const q9_22_t cmd[2] = {(q9_22_t)lrint(ldexp(10.3, 22)), (q9_22_t)lrint(ldexp(-7.77, 22))};
    assert_int_equal(hal_write_torques(cmd), HAL_ERR_STATE);
    assert_int_equal(hal_drives_enable(true), HAL_OK);
    double tau[2];
    for (int k = 0; k < 3; k++) {
        assert_int_equal(hal_write_torques(cmd), HAL_OK);
        assert_int_equal(hal_wait_next_tick(), HAL_OK);
        hal_sim_applied_torque(tau);
        if (k < 2) assert_true(tau[0] == 0.0 && tau[1] == 0.0); /* zero, enter: at rest */
    }
    /* independent S1/S2 in double: floor((t + 65) 4095 / 130) * 130 / 4095 - 65; 1e-6 covers q9.22 */
    assert_true(fabs(tau[0] - (floor((10.3 + 65.0) / T_LSB_NM) * T_LSB_NM - 65.0)) < 1e-6);
    assert_true(fabs(tau[1] - (floor((-7.77 + 65.0) / T_LSB_NM) * T_LSB_NM - 65.0)) < 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wire_refuses_what_it_cannot_do),
        cmocka_unit_test(test_enable_then_torque_through_the_hal),
        cmocka_unit_test(test_walks_with_quantised_torque_and_late_readings),
        cmocka_unit_test(test_mirrored_and_offset_drives_walk_the_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
