/* test_can_policy.c - the drive link's pure logic (hal/can/can_policy.c): validation, stale -> degrade -> safe, latch, re-enable */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hal/can/can_policy.h"
#include "hal/can/can_config.h"

static can_frame8_t reply(uint8_t drive, uint8_t fault)
{
    can_reply_t r = {.drive_id = drive, .p_rad = 0, .v_rad_s = 0, .t_nm = 0, .temp_c = 30, .fault = fault};
    can_frame8_t f = {.id = CAN_CFG_ID_MASTER, .dlc = 8};
    can_proto_pack_reply(&CAN_PROTO_JOINT_RANGES[0], &r, f.data);
    return f;
}

static can_policy_t fresh_policy(void)
{
    can_policy_config_t c;
    can_policy_config_default(&c);
    can_policy_t p;
    can_policy_init(&p, &c, 0);
    assert_true(can_policy_set_motor(&p, true, 0));
    return p;
}

/* One tick at time t_us: replies from the drives whose bit is set in mask. */
static void tick(can_policy_t *p, uint64_t t_us, unsigned mask)
{
    for (uint8_t i = 0; i < 2; i++) {
        if (!(mask & (1u << i))) continue;
        can_frame8_t f = reply((uint8_t)(i + 1), 0);
        assert_int_equal(can_policy_rx(p, &f, t_us), CAN_PROTO_OK);
    }
    can_policy_end_tick(p, t_us);
}

static void test_sequence_zero_enter_torque(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_ZERO);
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_ENTER);
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_TORQUE);
}

static void test_invalid_frames_are_counted_and_ignored(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    can_frame8_t f = reply(1, 0);
    f.dlc = 7;
    assert_int_equal(can_policy_rx(&p, &f, 0), CAN_PROTO_EDLC);
    f = reply(5, 0);
    assert_int_equal(can_policy_rx(&p, &f, 0), CAN_PROTO_EDRIVE);
    f = reply(1, 0);
    f.id |= CAN_PROTO_FLAG_EFF;
    assert_int_equal(can_policy_rx(&p, &f, 0), CAN_PROTO_EID);
    f.id = 0x123;
    assert_int_equal(can_policy_rx(&p, &f, 0), CAN_PROTO_EID);
    assert_int_equal(p.st.bad_dlc, 1);
    assert_int_equal(p.st.bad_drive, 1);
    assert_int_equal(p.st.bad_id, 2);
    assert_false(p.have[0]);
    /* IMU frame with a flipped bit: bad CRC */
    can_imu_msg_t m = {0};
    can_imu_pack(&m, &f);
    f.data[2] ^= 1;
    assert_int_equal(can_policy_rx(&p, &f, 0), CAN_PROTO_ECRC);
    assert_int_equal(p.st.bad_crc, 1);
}

static void test_newest_reply_per_drive_wins(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    can_reply_t r = {.drive_id = 2, .p_rad = FX_Q5_26(1.0), .temp_c = 30};
    can_frame8_t f = {.id = 0, .dlc = 8};
    can_proto_pack_reply(&CAN_PROTO_JOINT_RANGES[1], &r, f.data);
    can_policy_rx(&p, &f, 10);
    r.p_rad = FX_Q5_26(2.0);
    can_proto_pack_reply(&CAN_PROTO_JOINT_RANGES[1], &r, f.data);
    can_policy_rx(&p, &f, 20);
    assert_true(p.last[1].p_rad > FX_Q5_26(1.99) && p.last[1].p_rad < FX_Q5_26(2.01));
    assert_int_equal(p.last_rx_us[1], 20);
}

static void test_one_miss_is_stale_three_degrade_recover(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    tick(&p, 1000, 3);
    tick(&p, 2000, 1); /* drive B missed once: stale, still OK */
    assert_int_equal(p.mode, CAN_POLICY_OK);
    assert_int_equal(p.miss_run[1], 1);
    tick(&p, 3000, 1);
    assert_int_equal(p.mode, CAN_POLICY_OK);
    tick(&p, 4000, 1); /* third in a row */
    assert_int_equal(p.mode, CAN_POLICY_DEGRADED);
    (void)can_policy_next_tx(&p);
    (void)can_policy_next_tx(&p);
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_ZERO); /* degraded: zero torque */
    tick(&p, 5000, 3);
    assert_int_equal(p.mode, CAN_POLICY_OK);
    assert_int_equal(p.st.degrade_events, 1);
}

static void test_safe_after_20ms_latched_until_reenable(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    tick(&p, 1000, 3);
    uint64_t t = 1000;
    for (int k = 1; k <= 20; k++) tick(&p, t + 1000u * (uint64_t)k, 1); /* B silent 20 ms: not yet */
    assert_int_equal(p.mode, CAN_POLICY_DEGRADED);
    tick(&p, t + 21000, 1); /* 21 ms > 20 ms */
    assert_int_equal(p.mode, CAN_POLICY_SAFE);
    assert_int_equal(p.cause, CAN_POLICY_CAUSE_NO_REPLY);
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_EXIT);
    /* Replies come back: still safe (latched), enabling is refused. */
    for (int k = 0; k < 10; k++) tick(&p, 30000u + 1000u * (unsigned)k, 3);
    assert_int_equal(p.mode, CAN_POLICY_SAFE);
    assert_false(can_policy_set_motor(&p, true, 40000));
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_EXIT);
    can_policy_reenable(&p, 41000);
    assert_int_equal(p.mode, CAN_POLICY_OK);
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_ZERO); /* not in motor mode until asked */
    assert_true(can_policy_set_motor(&p, true, 41000));
    assert_int_equal(can_policy_next_tx(&p), CAN_POLICY_TX_ENTER);
}

static void test_fault_code_and_bus_off_go_safe(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    can_frame8_t f = reply(1, CAN_FAULT_OVERTEMP);
    can_policy_rx(&p, &f, 1000);
    f = reply(2, 0);
    can_policy_rx(&p, &f, 1000);
    can_policy_end_tick(&p, 1000);
    assert_int_equal(p.mode, CAN_POLICY_SAFE);
    assert_int_equal(p.cause, CAN_POLICY_CAUSE_DRIVE_FAULT);
    can_policy_t q = fresh_policy();
    can_policy_error_frame(&q, CAN_POLICY_ERR_CRTL);
    assert_int_equal(q.mode, CAN_POLICY_OK);
    can_policy_error_frame(&q, CAN_POLICY_ERR_BUSOFF);
    assert_int_equal(q.mode, CAN_POLICY_SAFE);
    assert_int_equal(q.cause, CAN_POLICY_CAUSE_BUS_OFF);
    assert_int_equal(q.st.err_frames, 2);
}

static void test_never_heard_drive_goes_safe_after_20ms(void **state)
{
    (void)state;
    can_policy_t p = fresh_policy();
    for (unsigned k = 1; k <= 20; k++) tick(&p, 1000u * (uint64_t)k, 1);
    assert_true(p.mode != CAN_POLICY_SAFE);
    tick(&p, 21000, 1);
    assert_int_equal(p.mode, CAN_POLICY_SAFE);
}

/* The mounting (hal/can/can_config.h): phi = dir p_drive + zero wrapped to [-pi, pi), rates
 * times dir, the torque field dir u. References worked by hand; tolerances one wire LSB
 * (position 25/65535 rad, rate 100/4095 rad/s, torque 130/4095 N m) plus the q-format roundings. */
static void test_mounting_direction_and_zero(void **state)
{
    (void)state;
    can_policy_config_t c;
    can_policy_config_default(&c);
    assert_int_equal(c.dir[0], 1); /* the defaults are the identity */
    assert_int_equal(c.zero_rad[1], 0);
    c.dir[0] = -1;
    c.zero_rad[0] = FX_Q2_29(3.0); /* leg A: reversed, zero near +pi: phi = -p + 3.0 */
    c.dir[1] = -1;
    c.zero_rad[1] = FX_Q2_29(0.3); /* leg B: reversed, phi = -p + 0.3 */
    can_policy_t p;
    can_policy_init(&p, &c, 0);
    assert_true(can_policy_set_motor(&p, true, 0));
    const double pd[2] = {-0.5, -0.2}, vd[2] = {2.0, -1.5};
    for (uint8_t i = 0; i < 2; i++) {
        can_reply_t r = {.drive_id = (uint8_t)(i + 1), .p_rad = FX_Q5_26(pd[i]), .v_rad_s = FX_Q6_25(vd[i]), .temp_c = 30};
        can_frame8_t f = {.id = CAN_CFG_ID_MASTER, .dlc = 8};
        can_proto_pack_reply(&CAN_PROTO_JOINT_RANGES[i], &r, f.data);
        assert_int_equal(can_policy_rx(&p, &f, 100), CAN_PROTO_OK);
    }
    can_policy_end_tick(&p, 100);
    hal_sensors_t s;
    can_policy_sensors(&p, 1100, 1000, &s);
    const double pi = 3.14159265358979323846;
    const double want_phi[2] = {0.5 + 3.0 - 2.0 * pi, 0.2 + 0.3}; /* A: 3.5 rad wraps to -2.7832 */
    const double want_rate[2] = {-2.0, 1.5};
    for (int i = 0; i < 2; i++) {
        assert_true(s.hip[i].valid);
        assert_true(fabs(ldexp(s.hip[i].angle_rad, -29) - want_phi[i]) <= 25.0 / 65535 + 1e-7);
        assert_true(fabs(ldexp(s.hip[i].rate_rad_s, -26) - want_rate[i]) <= 100.0 / 4095 + 1e-6);
    }
    /* torque: the joint's +10 N m goes out as -10 on both reversed drives; a plain one +10 */
    can_policy_config_t plain;
    can_policy_config_default(&plain);
    can_policy_t q;
    can_policy_init(&q, &plain, 0);
    for (unsigned i = 0; i < 2; i++) {
        can_frame8_t f, g;
        can_policy_tx_frame(&p, CAN_POLICY_TX_TORQUE, i, FX_Q9_22(10.0), &f);
        can_policy_tx_frame(&q, CAN_POLICY_TX_TORQUE, i, FX_Q9_22(10.0), &g);
        can_cmd_t cf, cg;
        can_proto_unpack_cmd(&CAN_PROTO_JOINT_RANGES[i], f.data, &cf);
        can_proto_unpack_cmd(&CAN_PROTO_JOINT_RANGES[i], g.data, &cg);
        assert_true(fabs(ldexp(cf.t_ff_nm, -22) + 10.0) <= 130.0 / 4095 + 1e-6);
        assert_true(fabs(ldexp(cg.t_ff_nm, -22) - 10.0) <= 130.0 / 4095 + 1e-6);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sequence_zero_enter_torque),
        cmocka_unit_test(test_invalid_frames_are_counted_and_ignored),
        cmocka_unit_test(test_newest_reply_per_drive_wins),
        cmocka_unit_test(test_one_miss_is_stale_three_degrade_recover),
        cmocka_unit_test(test_safe_after_20ms_latched_until_reenable),
        cmocka_unit_test(test_fault_code_and_bus_off_go_safe),
        cmocka_unit_test(test_never_heard_drive_goes_safe_after_20ms),
        cmocka_unit_test(test_mounting_direction_and_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
