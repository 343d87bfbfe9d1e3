/* test_can_proto.c - the drive protocol against its published test vectors, eq S1/S2 in double, edges, aliases, IMU frame */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hal/can/can_config.h"
#include "hal/can/can_imu.h"
#include "hal/can/can_proto.h"

/* The ranges of the published vectors (docs/can.md, "The drive protocol"): p +-12.5, v +-50,
 * kp 0..500, kd 0..5, t +-18. */
static const can_ranges_t VEC = {
    .p_min_rad = FX_Q5_26(-12.5), .p_max_rad = FX_Q5_26(12.5),
    .v_min_rad_s = FX_Q6_25(-50.0), .v_max_rad_s = FX_Q6_25(50.0),
    .kp_min_nm_per_rad = 0, .kp_max_nm_per_rad = FX_Q16_15(500.0),
    .kd_min_nm_s_per_rad = 0, .kd_max_nm_s_per_rad = FX_Q16_15(5.0),
    .t_min_nm = FX_Q9_22(-18.0), .t_max_nm = FX_Q9_22(18.0),
};

static void expect_bytes(const uint8_t *got, const uint8_t *want)
{
    for (int i = 0; i < 8; i++) {
        if (got[i] != want[i]) print_error("byte %d: got %02X want %02X\n", i, got[i], want[i]);
        assert_int_equal(got[i], want[i]);
    }
}

static void test_published_command_vectors(void **state)
{
    (void)state;
    static const struct {
        double p, v, kp, kd, t;
        uint8_t bytes[8];
    } vec[] = {
        {0, 0, 0, 0, 0, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}},
        {0, 0, 0, 0, 1.5, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x08, 0xAA}},
        {0, 0, 0, 0, -18, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x00, 0x00}},
        {1, 0, 20, 0.5, 0, {0x8A, 0x3C, 0x7F, 0xF0, 0xA3, 0x19, 0x97, 0xFF}},
    };
    for (size_t i = 0; i < sizeof vec / sizeof vec[0]; i++) {
        can_cmd_t c = {.p_des_rad = FX_Q5_26(vec[i].p), .v_des_rad_s = FX_Q6_25(vec[i].v),
                       .kp_nm_per_rad = FX_Q16_15(vec[i].kp), .kd_nm_s_per_rad = FX_Q16_15(vec[i].kd),
                       .t_ff_nm = FX_Q9_22(vec[i].t)};
        uint8_t d[8];
        can_proto_pack_cmd(&VEC, &c, d);
        expect_bytes(d, vec[i].bytes);
    }
}

static void test_published_reply_vector(void **state)
{
    (void)state;
    static const uint8_t want[8] = {0x01, 0x85, 0x1E, 0x7A, 0xD8, 0xAA, 0x28, 0x00};
    can_reply_t r = {.drive_id = 1, .p_rad = FX_Q5_26(0.5), .v_rad_s = FX_Q6_25(-2.0), .t_nm = FX_Q9_22(1.5),
                     .temp_c = 40, .fault = CAN_FAULT_NONE};
    uint8_t d[8];
    can_proto_pack_reply(&VEC, &r, d);
    expect_bytes(d, want);
    /* Decoding gives the quantised values back within one LSB of the wire (eq S2). */
    can_reply_t back;
    can_proto_unpack_reply(&VEC, d, &back);
    assert_int_equal(back.drive_id, 1);
    assert_int_equal(back.temp_c, 40);
    assert_true(fabs(back.p_rad / 67108864.0 - 0.5) <= 25.0 / 65535);
    assert_true(fabs(back.v_rad_s / 33554432.0 + 2.0) <= 100.0 / 4095);
    assert_true(fabs(back.t_nm / 4194304.0 - 1.5) <= 36.0 / 4095);
}

/* Eq S1 evaluated in double, the way the drives' C firmware does it. */
static double ref_raw(double x, double lo, double hi, int bits)
{
    x = fmin(fmax(x, lo), hi);
    return floor((x - lo) * (double)((1 << bits) - 1) / (hi - lo));
}

/* Every field over a grid across and beyond its range, plus the exact edges: the raw
 * value equals the double formula except where the double product lies within 1e-6
 * of an integer (there double rounding decides; ours is exact). Decoding is within
 * half an LSB of the output format of x = raw (max - min)/(2^bits - 1) + min. */
static void check_field(int32_t lo, int32_t hi, int f, int bits)
{
    const double sc = ldexp(1.0, f), dlo = lo / sc, dhi = hi / sc;
    for (int k = -20; k <= 1020; k++) {
        double x = dlo + (dhi - dlo) * k / 1000.0 + 1e-7 * (k % 7);
        int32_t xq = (int32_t)llround(x * sc);
        double xr = xq / sc;
        double want = ref_raw(xr, dlo, dhi, bits);
        double exact = (fmin(fmax(xr, dlo), dhi) - dlo) * ((1 << bits) - 1) / (dhi - dlo);
        uint32_t got = can_proto_to_raw(xq, lo, hi, (unsigned)bits);
        if (fabs(exact - nearbyint(exact)) > 1e-6) assert_int_equal(got, (uint32_t)want);
        assert_true(got <= (uint32_t)((1 << bits) - 1));
    }
    assert_int_equal(can_proto_to_raw(lo, lo, hi, (unsigned)bits), 0);
    assert_int_equal(can_proto_to_raw(hi, lo, hi, (unsigned)bits), (uint32_t)((1 << bits) - 1));
    assert_int_equal(can_proto_to_raw(INT32_MIN, lo, hi, (unsigned)bits), 0);
    assert_int_equal(can_proto_to_raw(INT32_MAX, lo, hi, (unsigned)bits), (uint32_t)((1 << bits) - 1));
    for (uint32_t raw = 0; raw < (1u << bits); raw += (bits == 16 ? 257u : 17u)) {
        double want = raw * (dhi - dlo) / ((1 << bits) - 1) + dlo;
        int32_t got = can_proto_from_raw(raw, lo, hi, (unsigned)bits);
        assert_true(fabs(got / sc - want) <= 0.5 / sc + 1e-12);
        /* Round trip: decoding then encoding gives the same raw (S1 o S2 = id). */
        uint32_t again = can_proto_to_raw(got, lo, hi, (unsigned)bits);
        assert_true(again == raw || (again + 1u == raw && got / sc < want));
    }
    assert_int_equal(can_proto_from_raw(0, lo, hi, (unsigned)bits), lo);
    assert_int_equal(can_proto_from_raw((1u << bits) - 1u, lo, hi, (unsigned)bits), hi);
}

static void test_scaling_matches_double_formula_at_edges(void **state)
{
    (void)state;
    const can_ranges_t *r = &CAN_PROTO_JOINT_RANGES[0];
    check_field(r->p_min_rad, r->p_max_rad, FX_F_Q5_26, 16);
    check_field(r->v_min_rad_s, r->v_max_rad_s, 25, 12);
    check_field(r->kp_min_nm_per_rad, r->kp_max_nm_per_rad, FX_F_Q16_15, 12);
    check_field(r->kd_min_nm_s_per_rad, r->kd_max_nm_s_per_rad, FX_F_Q16_15, 12);
    check_field(r->t_min_nm, r->t_max_nm, FX_F_Q9_22, 12);
    check_field(VEC.t_min_nm, VEC.t_max_nm, FX_F_Q9_22, 12);
}

static void test_robot_torque_range_is_ak10_9(void **state)
{
    (void)state;
    /* +-65 N m: +65 encodes to 0xFFF, -65 to 0, and the gait's 52 N m is not clipped. */
    const can_ranges_t *r = &CAN_PROTO_JOINT_RANGES[1];
    assert_int_equal(can_proto_to_raw(FX_Q9_22(65.0), r->t_min_nm, r->t_max_nm, 12), 0xFFF);
    assert_int_equal(can_proto_to_raw(FX_Q9_22(-65.0), r->t_min_nm, r->t_max_nm, 12), 0);
    assert_true(can_proto_to_raw(FX_Q9_22(52.0), r->t_min_nm, r->t_max_nm, 12) < 0xFFF);
}

static void test_never_emits_all_max_or_special_alias(void **state)
{
    (void)state;
    const can_cmd_t big = {.p_des_rad = INT32_MAX, .v_des_rad_s = INT32_MAX, .kp_nm_per_rad = INT32_MAX,
                           .kd_nm_s_per_rad = INT32_MAX, .t_ff_nm = INT32_MAX};
    uint8_t d[8];
    can_proto_pack_cmd(&VEC, &big, d);
    assert_int_equal(can_proto_special_kind(d), CAN_SPECIAL_NONE);
    static const uint8_t want[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB};
    expect_bytes(d, want);
    for (uint16_t t = 0xFF8; t <= 0xFFF; t++) {
        can_cmd_raw_t raw = {.p = 0xFFFF, .v = 0xFFF, .kp = 0xFFF, .kd = 0xFFF, .t = t};
        can_proto_pack_cmd_raw(&raw, d);
        assert_int_equal(can_proto_special_kind(d), CAN_SPECIAL_NONE);
        assert_true(d[7] != 0xFF);
    }
    /* One field below the maximum: t may be anything. */
    can_cmd_raw_t raw = {.p = 0xFFFE, .v = 0xFFF, .kp = 0xFFF, .kd = 0xFFF, .t = 0xFFF};
    can_proto_pack_cmd_raw(&raw, d);
    assert_int_equal(d[7], 0xFF);
}

static void test_special_frames(void **state)
{
    (void)state;
    static const uint8_t last[] = {0xFC, 0xFD, 0xFE};
    static const can_special_t kind[] = {CAN_SPECIAL_ENTER, CAN_SPECIAL_EXIT, CAN_SPECIAL_ZERO};
    for (int i = 0; i < 3; i++) {
        can_frame8_t f;
        can_proto_special_frame(kind[i], 2, &f);
        uint8_t want[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, last[i]};
        expect_bytes(f.data, want);
        assert_int_equal(f.id, 2);
        assert_int_equal(f.dlc, 8);
        assert_int_equal(can_proto_special_kind(f.data), kind[i]);
        f.data[3] = 0xFE;
        assert_int_equal(can_proto_special_kind(f.data), CAN_SPECIAL_NONE);
    }
    uint8_t ff[8];
    memset(ff, 0xFF, sizeof ff);
    assert_int_equal(can_proto_special_kind(ff), CAN_SPECIAL_NONE);
}

static void test_raw_pack_unpack_is_identity(void **state)
{
    (void)state;
    uint32_t seed = 12345u;
    for (int i = 0; i < 5000; i++) {
        seed = seed * 1103515245u + 12345u;
        can_cmd_raw_t a = {.p = (uint16_t)(seed >> 8), .v = (uint16_t)((seed >> 3) & 0xFFF),
                           .kp = (uint16_t)((seed >> 11) & 0xFFF), .kd = (uint16_t)((seed >> 17) & 0xFFF),
                           .t = (uint16_t)((seed ^ (seed >> 20)) & 0xFFE)}, b;
        uint8_t d[8];
        can_proto_pack_cmd_raw(&a, d);
        can_proto_unpack_cmd_raw(d, &b);
        assert_true(a.p == b.p && a.v == b.v && a.kp == b.kp && a.kd == b.kd && a.t == b.t);
        can_reply_raw_t ra = {.drive_id = (uint8_t)seed, .p = a.p, .v = a.v, .t = a.t, .temp_c = (uint8_t)(seed >> 24),
                              .fault = (uint8_t)(seed >> 16)}, rb;
        can_proto_pack_reply_raw(&ra, d);
        can_proto_unpack_reply_raw(d, &rb);
        assert_true(ra.drive_id == rb.drive_id && ra.p == rb.p && ra.v == rb.v && ra.t == rb.t &&
                    ra.temp_c == rb.temp_c && ra.fault == rb.fault);
    }
}

static void test_validation_of_replies_and_commands(void **state)
{
    (void)state;
    const uint8_t ids[2] = {CAN_CFG_ID_DRIVE_A, CAN_CFG_ID_DRIVE_B};
    can_frame8_t f = {.id = CAN_CFG_ID_MASTER, .dlc = 8, .data = {2, 0x80, 0, 0x80, 0, 0, 30, 0}};
    unsigned idx = 99;
    assert_int_equal(can_proto_check_reply(&f, CAN_CFG_ID_MASTER, ids, 2, &idx), CAN_PROTO_OK);
    assert_int_equal(idx, 1);
    f.data[0] = 3;
    assert_int_equal(can_proto_check_reply(&f, CAN_CFG_ID_MASTER, ids, 2, &idx), CAN_PROTO_EDRIVE);
    f.data[0] = 1;
    f.dlc = 7;
    assert_int_equal(can_proto_check_reply(&f, CAN_CFG_ID_MASTER, ids, 2, &idx), CAN_PROTO_EDLC);
    f.dlc = 8;
    f.id = CAN_CFG_ID_MASTER | CAN_PROTO_FLAG_EFF;
    assert_int_equal(can_proto_check_reply(&f, CAN_CFG_ID_MASTER, ids, 2, &idx), CAN_PROTO_EID);
    f.id = CAN_CFG_ID_MASTER | CAN_PROTO_FLAG_RTR;
    assert_int_equal(can_proto_check_reply(&f, CAN_CFG_ID_MASTER, ids, 2, &idx), CAN_PROTO_EID);
    f.id = 0x003;
    assert_int_equal(can_proto_check_reply(&f, CAN_CFG_ID_MASTER, ids, 2, &idx), CAN_PROTO_EID);
    f.id = 1;
    assert_int_equal(can_proto_check_cmd(&f, 1), CAN_PROTO_OK);
    assert_int_equal(can_proto_check_cmd(&f, 2), CAN_PROTO_EID);
    f.dlc = 0;
    assert_int_equal(can_proto_check_cmd(&f, 1), CAN_PROTO_EDLC);
}

static void test_position_wraps_and_rate_saturates(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846;
    for (double p = -12.5; p <= 12.5; p += 0.0137) {
        double w = p - 2 * pi * floor((p + pi) / (2 * pi)); /* [-pi, pi) */
        double got = can_proto_pos_to_q2_29(FX_Q5_26(p)) / 536870912.0;
        /* 2 pi rounded in q5_26 (error 2^-27) times at most 2 turns, plus the input's LSB */
        assert_true(fabs(got - w) < 4e-8 || fabs(fabs(got - w) - 2 * pi) < 4e-8);
        assert_true(got >= -pi - 1e-8 && got < pi + 1e-8);
    }
    assert_int_equal(can_proto_rate_to_q5_26(FX_Q6_25(-2.0)), FX_Q5_26(-2.0));
    assert_int_equal(can_proto_rate_to_q5_26(FX_Q6_25(50.0)), INT32_MAX);
    assert_int_equal(can_proto_rate_to_q5_26(FX_Q6_25(-50.0)), INT32_MIN);
    assert_int_equal(can_proto_pos_from_q2_29(FX_Q2_29(-1.25)), FX_Q5_26(-1.25));
    assert_int_equal(can_proto_rate_from_q5_26(FX_Q5_26(3.5)), FX_Q6_25(3.5));
}

static void test_imu_crc_check_value_and_round_trip(void **state)
{
    (void)state;
    /* CRC-8/SAE-J1850's catalogued check value (reveng CRC catalogue): "123456789" -> 0x4B. */
    assert_int_equal(can_imu_crc8((const uint8_t *)"123456789", 9), 0x4B);
    can_imu_rx_t rx = {0};
    for (int i = 0; i < 40; i++) {
        double p = -3.9 + 0.2 * i, w = 31.0 - 1.55 * i;
        can_imu_msg_t m = {.pitch_rad = FX_Q2_29(p), .pitch_rate_rad_s = FX_Q5_26(w),
                           .counter = (uint8_t)(i & 15), .status = 0}, out;
        can_frame8_t f;
        can_imu_pack(&m, &f);
        assert_int_equal(f.id, CAN_CFG_ID_IMU);
        assert_int_equal(can_imu_rx(&rx, &f, &out), CAN_PROTO_OK);
        assert_true(fabs(out.pitch_rad / 536870912.0 - p) <= ldexp(1, -22)); /* half the 2^-21 LSB */
        assert_true(fabs(out.pitch_rate_rad_s / 67108864.0 - w) <= ldexp(1, -19));
        /* A repeat of the same frame is rejected as stale. */
        assert_int_equal(can_imu_rx(&rx, &f, &out), CAN_PROTO_ESTALE);
        /* Any single-bit corruption of the payload fails the CRC (CRC-8 detects all 1-bit errors). */
        for (int bit = 0; bit < 64; bit++) {
            can_frame8_t g = f;
            g.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            assert_int_equal(can_imu_unpack(&g, &out), CAN_PROTO_ECRC);
        }
        can_frame8_t g = f;
        g.id = 0x081;
        assert_int_equal(can_imu_unpack(&g, &out), CAN_PROTO_EID);
        g = f;
        g.dlc = 6;
        assert_int_equal(can_imu_unpack(&g, &out), CAN_PROTO_EDLC);
    }
    assert_int_equal(rx.repeats, 40);
    assert_int_equal(rx.gaps, 0);
}

/* Operator frames (can_config.h): {code, code ^ 0xFF} on CAN_CFG_ID_OPERATOR, DLC 2, codes 1..3;
 * everything else is refused with its reason. */
static void test_operator_frames(void **state)
{
    (void)state;
    for (uint8_t c = CAN_CFG_OP_WALK; c <= CAN_CFG_OP_REENABLE; c++) {
        can_frame8_t f;
        can_proto_operator_frame(c, &f);
        assert_int_equal(f.id, 0x100u);
        assert_int_equal(f.dlc, 2);
        assert_int_equal(f.data[1], (uint8_t)~c);
        uint8_t got = 0;
        assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_OK);
        assert_int_equal(got, c);
    }
    can_frame8_t f;
    uint8_t got = 0;
    can_proto_operator_frame(CAN_CFG_OP_WALK, &f); /* 100#01FE */
    f.data[1] = 0xFF;                               /* check byte wrong */
    assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_ECRC);
    can_proto_operator_frame(CAN_CFG_OP_WALK, &f);
    f.dlc = 8;
    assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_EDLC);
    can_proto_operator_frame(CAN_CFG_OP_WALK, &f);
    f.id |= CAN_PROTO_FLAG_EFF;
    assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_EID);
    can_proto_operator_frame(CAN_CFG_OP_WALK, &f);
    f.id = 0x101;
    assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_EID);
    can_proto_operator_frame(0, &f); /* 100#00FF: no such command */
    assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_ECRC);
    can_proto_operator_frame(4, &f);
    assert_int_equal(can_proto_operator_decode(&f, &got), CAN_PROTO_ECRC);
    assert_int_equal(got, 0); /* untouched by every refusal */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_published_command_vectors),
        cmocka_unit_test(test_published_reply_vector),
        cmocka_unit_test(test_scaling_matches_double_formula_at_edges),
        cmocka_unit_test(test_robot_torque_range_is_ak10_9),
        cmocka_unit_test(test_never_emits_all_max_or_special_alias),
        cmocka_unit_test(test_special_frames),
        cmocka_unit_test(test_raw_pack_unpack_is_identity),
        cmocka_unit_test(test_validation_of_replies_and_commands),
        cmocka_unit_test(test_position_wraps_and_rate_saturates),
        cmocka_unit_test(test_imu_crc_check_value_and_round_trip),
        cmocka_unit_test(test_operator_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
