/* test_can_drive.c - the drive model: one reply per frame from the state before, REST/MOTOR/FAULT, torque law, timeouts, heat; the memory queue */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hal/can/can_config.h"
#include "host_sim/world/can_mem.h"
#include "host_sim/world/drive.h"

static const double T_LSB_NM = 130.0 / 4095; /* +-65 N m over 12 bits */

static drive_t mk(drive_timeout_mode_t mode)
{
    drive_config_t c;
    drive_config_default(&c, 1);
    c.timeout_mode = mode;
    drive_t d;
    drive_init(&d, &c);
    return d;
}

static bool send_special(drive_t *d, can_special_t k, uint64_t t, can_reply_t *rep)
{
    can_frame8_t f, r;
    can_proto_special_frame(k, d->cfg.id, &f);
    bool got = drive_on_frame(d, &f, t, &r);
    if (got && rep) can_proto_unpack_reply(&d->cfg.ranges, r.data, rep);
    return got;
}

static bool send_cmd(drive_t *d, double p, double v, double kp, double kd, double t_ff, uint64_t t, can_reply_t *rep)
{
    can_cmd_t c = {.p_des_rad = FX_Q5_26(0) + (int32_t)lrint(ldexp(p, 26)), .v_des_rad_s = (int32_t)lrint(ldexp(v, 25)),
                   .kp_nm_per_rad = (int32_t)lrint(ldexp(kp, 15)), .kd_nm_s_per_rad = (int32_t)lrint(ldexp(kd, 15)),
                   .t_ff_nm = (int32_t)lrint(ldexp(t_ff, 22))};
    can_frame8_t f = {.id = d->cfg.id, .dlc = 8}, r;
    can_proto_pack_cmd(&d->cfg.ranges, &c, f.data);
    bool got = drive_on_frame(d, &f, t, &r);
    if (got && rep) can_proto_unpack_reply(&d->cfg.ranges, r.data, rep);
    return got;
}

static double nm(q9_22_t t) { return ldexp(t, -22); }

static void test_rest_answers_but_does_not_apply(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    can_reply_t rep;
    assert_true(send_cmd(&d, 0, 0, 0, 0, 10.0, 0, &rep));
    assert_int_equal(d.state, DRIVE_REST);
    assert_true(drive_torque_nm(&d, 100) == 0.0);
    assert_int_equal(d.n_replies, 1);
    assert_int_equal(rep.drive_id, 1);
}

static void test_reply_reflects_state_before_the_frame(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    can_reply_t rep;
    assert_true(send_special(&d, CAN_SPECIAL_ENTER, 0, &rep));
    assert_int_equal(d.state, DRIVE_MOTOR);
    send_cmd(&d, 0, 0, 0, 0, 20.0, 1000, &rep);
    assert_true(fabs(nm(rep.t_nm)) <= T_LSB_NM); /* torque before the command: 0 */
    drive_torque_nm(&d, 1500);
    send_cmd(&d, 0, 0, 0, 0, -5.0, 2000, &rep);
    assert_true(fabs(nm(rep.t_nm) - 20.0) <= T_LSB_NM); /* the previous command's torque */
    /* Exit is answered with the MOTOR-state torque, then torque is off. */
    drive_torque_nm(&d, 2500);
    send_special(&d, CAN_SPECIAL_EXIT, 3000, &rep);
    assert_true(fabs(nm(rep.t_nm) + 5.0) <= T_LSB_NM);
    assert_int_equal(d.state, DRIVE_REST);
    assert_true(drive_torque_nm(&d, 3100) == 0.0);
}

static void test_torque_law_with_quantised_command(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    send_special(&d, CAN_SPECIAL_ENTER, 0, NULL);
    drive_set_measured(&d, 0.3, -1.0);
    send_cmd(&d, 1.0, 0.5, 20.0, 0.5, 1.5, 100, NULL);
    /* Decoded command values, by eq S1 then S2 in double (independent of the code). */
    double praw = floor((1.0 + 12.5) * 65535 / 25), p = praw * 25 / 65535 - 12.5;
    double vraw = floor((0.5 + 50) * 4095 / 100), v = vraw * 100 / 4095 - 50;
    double kp = floor(20.0 * 4095 / 500) * 500 / 4095, kd = floor(0.5 * 4095 / 5) * 5 / 4095;
    double t = floor((1.5 + 65) * 4095 / 130) * 130 / 4095 - 65;
    double want = kp * (p - 0.3) + kd * (v + 1.0) + t;
    /* Tolerance: the Q formats' rounding of the decoded values (< 1e-7 relative). */
    assert_true(fabs(drive_torque_nm(&d, 200) - want) < 1e-4);
    /* Saturates at the range. */
    send_cmd(&d, 12.5, 0, 500, 0, 65, 300, NULL);
    drive_set_measured(&d, -12.0, 0);
    assert_true(drive_torque_nm(&d, 400) == 65.0);
}

static void test_timeout_limp_resumes(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    send_special(&d, CAN_SPECIAL_ENTER, 0, NULL);
    send_cmd(&d, 0, 0, 0, 0, 10, 1000, NULL);
    assert_true(drive_torque_nm(&d, 1000 + 25000) > 9.9); /* exactly at the limit: still on */
    assert_true(drive_torque_nm(&d, 1000 + 25001) == 0.0);
    assert_int_equal(d.n_timeouts, 1);
    assert_int_equal(d.state, DRIVE_MOTOR);
    send_cmd(&d, 0, 0, 0, 0, 10, 30000, NULL);
    assert_true(drive_torque_nm(&d, 30001) > 9.9);
}

static void test_timeout_damp_and_disarm_latch(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_DAMP);
    send_special(&d, CAN_SPECIAL_ENTER, 0, NULL);
    send_cmd(&d, 0, 0, 0, 0, 10, 0, NULL);
    drive_set_measured(&d, 0, 2.0);
    assert_true(fabs(drive_torque_nm(&d, 30000) + 2.0) < 1e-12); /* -kd_damp omega, kd_damp = 1 */
    send_cmd(&d, 0, 0, 0, 0, 10, 31000, NULL);
    assert_true(fabs(drive_torque_nm(&d, 31001) + 2.0) < 1e-12); /* latched */
    send_special(&d, CAN_SPECIAL_EXIT, 32000, NULL);
    send_special(&d, CAN_SPECIAL_ENTER, 33000, NULL);
    send_cmd(&d, 0, 0, 0, 0, 10, 34000, NULL);
    assert_true(drive_torque_nm(&d, 34001) > 9.9);

    drive_t e = mk(DRIVE_TIMEOUT_DISARM);
    can_reply_t rep;
    send_special(&e, CAN_SPECIAL_ENTER, 0, NULL);
    assert_true(drive_torque_nm(&e, 26000) == 0.0);
    assert_int_equal(e.state, DRIVE_FAULT);
    send_cmd(&e, 0, 0, 0, 0, 10, 27000, &rep);
    assert_int_equal(rep.fault, CAN_FAULT_TIMEOUT);
    assert_true(drive_torque_nm(&e, 27001) == 0.0);
    send_special(&e, CAN_SPECIAL_ENTER, 28000, NULL); /* enter alone does not clear */
    assert_int_equal(e.state, DRIVE_FAULT);
    send_special(&e, CAN_SPECIAL_EXIT, 29000, NULL);
    send_special(&e, CAN_SPECIAL_ENTER, 30000, &rep);
    assert_int_equal(rep.fault, CAN_FAULT_NONE);
    assert_int_equal(e.state, DRIVE_MOTOR);
}

static void test_fault_latched_and_injected_cause_persists(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    can_reply_t rep;
    send_special(&d, CAN_SPECIAL_ENTER, 0, NULL);
    drive_inject_fault(&d, CAN_FAULT_ENCODER);
    send_cmd(&d, 0, 0, 0, 0, 10, 100, &rep);
    assert_int_equal(rep.fault, CAN_FAULT_ENCODER);
    assert_true(drive_torque_nm(&d, 200) == 0.0);
    send_special(&d, CAN_SPECIAL_EXIT, 300, NULL);
    assert_int_equal(d.state, DRIVE_FAULT);
    drive_clear_injected(&d);
    send_special(&d, CAN_SPECIAL_EXIT, 400, NULL);
    send_special(&d, CAN_SPECIAL_ENTER, 500, &rep);
    assert_int_equal(d.state, DRIVE_MOTOR);
}

static void test_overtemperature(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    d.cfg.timeout_us = 0;
    send_special(&d, CAN_SPECIAL_ENTER, 0, NULL);
    send_cmd(&d, 0, 0, 0, 0, 65, 0, NULL);
    /* Heating 1e-3 * 65^2 = 4.2 C/s minus cooling; the limit (90 C) is reached in tens of s. */
    int n = 0;
    for (; n < 200000 && d.state == DRIVE_MOTOR; n++) {
        drive_torque_nm(&d, 1);
        drive_step_thermal(&d, 1e-3);
    }
    assert_int_equal(d.state, DRIVE_FAULT);
    assert_int_equal(d.fault, CAN_FAULT_OVERTEMP);
    /* Closed form: T(t) = Tss + (T0 - Tss) e^(-t/tau), Tss = 25 + 60 * 4.225; t at 90 C. */
    double tss = 25 + 60 * 1e-3 * 65 * 65, t90 = -60 * log((90 - tss) / (25 - tss));
    assert_true(fabs(n * 1e-3 - t90) < 0.05); /* Euler at 1 ms: error well under 50 ms */
}

static void test_frames_not_accepted_get_no_reply(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    can_frame8_t f = {.id = 2, .dlc = 8}, r;
    assert_false(drive_on_frame(&d, &f, 0, &r)); /* other drive's ID */
    f.id = 1;
    f.dlc = 7;
    assert_false(drive_on_frame(&d, &f, 0, &r));
    f.dlc = 8;
    f.id = 1 | CAN_PROTO_FLAG_RTR;
    assert_false(drive_on_frame(&d, &f, 0, &r));
    assert_int_equal(d.n_ignored, 2);
    assert_int_equal(d.n_replies, 0);
}

static void test_set_zero_only_at_rest(void **state)
{
    (void)state;
    drive_t d = mk(DRIVE_TIMEOUT_LIMP);
    can_reply_t rep;
    drive_set_measured(&d, 1.0, 0);
    send_special(&d, CAN_SPECIAL_ZERO, 0, NULL);
    send_cmd(&d, 0, 0, 0, 0, 0, 1, &rep);
    assert_true(fabs(ldexp(rep.p_rad, -26)) <= 25.0 / 65535); /* p = 0 within one wire LSB */
}

static void test_mem_queue_and_wire_helpers(void **state)
{
    (void)state;
    can_mem_queue_t q;
    can_mem_init(&q);
    can_frame8_t f = {.id = 0, .dlc = 8}, g;
    for (unsigned i = 0; i < CAN_MEM_CAP + 3; i++) {
        f.data[0] = (uint8_t)i;
        (void)can_mem_push(&q, &f);
    }
    assert_int_equal(q.dropped, 3);
    for (unsigned i = 0; i < CAN_MEM_CAP; i++) {
        assert_true(can_mem_pop(&q, &g));
        assert_int_equal(g.data[0], i);
    }
    assert_false(can_mem_pop(&q, &g));
    /* Through the wire, a torque comes back floor-quantised: within one LSB below. */
    for (double t = -70; t <= 70; t += 0.37) {
        double back = nm(can_mem_torque_through_wire(NULL, (int32_t)lrint(ldexp(t, 22))));
        double tc = fmin(fmax(t, -65), 65);
        assert_true(back <= tc + 1e-6 && back > tc - T_LSB_NM - 1e-6);
    }
    q2_29_t a;
    q5_26_t w;
    can_mem_reading_through_wire(NULL, FX_Q2_29(0.25), FX_Q5_26(-2.0), 0, &a, &w, NULL);
    assert_true(fabs(ldexp(a, -29) - 0.25) <= 25.0 / 65535 && fabs(ldexp(w, -26) + 2.0) <= 100.0 / 4095);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_answers_but_does_not_apply),
        cmocka_unit_test(test_reply_reflects_state_before_the_frame),
        cmocka_unit_test(test_torque_law_with_quantised_command),
        cmocka_unit_test(test_timeout_limp_resumes),
        cmocka_unit_test(test_timeout_damp_and_disarm_latch),
        cmocka_unit_test(test_fault_latched_and_injected_cause_persists),
        cmocka_unit_test(test_overtemperature),
        cmocka_unit_test(test_frames_not_accepted_get_no_reply),
        cmocka_unit_test(test_set_zero_only_at_rest),
        cmocka_unit_test(test_mem_queue_and_wire_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
