/* can_proto.c - the motor-drive CAN protocol: eq S1/S2 scaling, packing, special frames, validation */
/* SPDX-License-Identifier: MIT */
#include "hal/can/can_proto.h"

#include "hal/can/can_config.h"

#define BITS_P 16u
#define BITS_V 12u
#define BITS_K 12u
#define BITS_T 12u
#define RAW12_MAX 0xFFFu
#define RAW16_MAX 0xFFFFu
#define T_RAW_ALIAS_MIN 0xFFCu /* ...FC, FD, FE alias the special frames, FF is all-max */

#define ROBOT_RANGES                                                                                    \
    {                                                                                                   \
        .p_min_rad = FX_Q5_26(CAN_CFG_P_MIN_RAD), .p_max_rad = FX_Q5_26(CAN_CFG_P_MAX_RAD),               \
        .v_min_rad_s = FX_Q6_25(CAN_CFG_V_MIN_RAD_S), .v_max_rad_s = FX_Q6_25(CAN_CFG_V_MAX_RAD_S),       \
        .kp_min_nm_per_rad = FX_Q16_15(CAN_CFG_KP_MIN_NM_PER_RAD),                                       \
        .kp_max_nm_per_rad = FX_Q16_15(CAN_CFG_KP_MAX_NM_PER_RAD),                                       \
        .kd_min_nm_s_per_rad = FX_Q16_15(CAN_CFG_KD_MIN_NM_S_PER_RAD),                                   \
        .kd_max_nm_s_per_rad = FX_Q16_15(CAN_CFG_KD_MAX_NM_S_PER_RAD),                                   \
        .t_min_nm = FX_Q9_22(CAN_CFG_T_MIN_NM), .t_max_nm = FX_Q9_22(CAN_CFG_T_MAX_NM),                   \
    }
const can_ranges_t CAN_PROTO_JOINT_RANGES[2] = {ROBOT_RANGES, ROBOT_RANGES};

static int32_t sat32(int64_t x)
{
    if (x > INT32_MAX) return INT32_MAX;
    if (x < INT32_MIN) return INT32_MIN;
    return (int32_t)x;
}

/* Eq S1. Scaling: (x - lo) < 2^33 times (2^bits - 1) < 2^16 fits in 49 bits; the
 * unsigned division of non-negative integers is the floor. */
uint32_t can_proto_to_raw(int32_t x, int32_t lo, int32_t hi, unsigned bits)
{
    if (lo >= hi || bits == 0u || bits > 16u) return 0u;
    if (x < lo) x = lo;
    if (x > hi) x = hi;
    uint64_t full = (1u << bits) - 1u;
    uint64_t num = (uint64_t)((int64_t)x - (int64_t)lo) * full;
    return (uint32_t)(num / (uint64_t)((int64_t)hi - (int64_t)lo));
}

/* Eq S2. Scaling: raw (< 2^16) times span (< 2^33) times 2 < 2^50; rounded to nearest
 * (half up) by adding full before dividing by 2 full. The result lies in [lo, hi]. */
int32_t can_proto_from_raw(uint32_t raw, int32_t lo, int32_t hi, unsigned bits)
{
    if (lo >= hi || bits == 0u || bits > 16u) return lo;
    uint64_t full = (1u << bits) - 1u;
    if (raw > full) raw = (uint32_t)full;
    uint64_t span = (uint64_t)((int64_t)hi - (int64_t)lo);
    uint64_t off = ((uint64_t)raw * span * 2u + full) / (2u * full);
    return sat32((int64_t)lo + (int64_t)off);
}

void can_proto_cmd_to_raw(const can_ranges_t *r, const can_cmd_t *cmd, can_cmd_raw_t *raw)
{
    raw->p = (uint16_t)can_proto_to_raw(cmd->p_des_rad, r->p_min_rad, r->p_max_rad, BITS_P);
    raw->v = (uint16_t)can_proto_to_raw(cmd->v_des_rad_s, r->v_min_rad_s, r->v_max_rad_s, BITS_V);
    raw->kp = (uint16_t)can_proto_to_raw(cmd->kp_nm_per_rad, r->kp_min_nm_per_rad, r->kp_max_nm_per_rad, BITS_K);
    raw->kd = (uint16_t)can_proto_to_raw(cmd->kd_nm_s_per_rad, r->kd_min_nm_s_per_rad, r->kd_max_nm_s_per_rad,
                                         BITS_K);
    raw->t = (uint16_t)can_proto_to_raw(cmd->t_ff_nm, r->t_min_nm, r->t_max_nm, BITS_T);
}

void can_proto_cmd_from_raw(const can_ranges_t *r, const can_cmd_raw_t *raw, can_cmd_t *cmd)
{
    cmd->p_des_rad = can_proto_from_raw(raw->p, r->p_min_rad, r->p_max_rad, BITS_P);
    cmd->v_des_rad_s = can_proto_from_raw(raw->v, r->v_min_rad_s, r->v_max_rad_s, BITS_V);
    cmd->kp_nm_per_rad = can_proto_from_raw(raw->kp, r->kp_min_nm_per_rad, r->kp_max_nm_per_rad, BITS_K);
    cmd->kd_nm_s_per_rad = can_proto_from_raw(raw->kd, r->kd_min_nm_s_per_rad, r->kd_max_nm_s_per_rad, BITS_K);
    cmd->t_ff_nm = can_proto_from_raw(raw->t, r->t_min_nm, r->t_max_nm, BITS_T);
}

/* b0 = p[15:8], b1 = p[7:0], b2 = v[11:4], b3 = v[3:0]<<4 | kp[11:8], b4 = kp[7:0],
 * b5 = kd[11:4], b6 = kd[3:0]<<4 | t[11:8], b7 = t[7:0]. */
void can_proto_pack_cmd_raw(const can_cmd_raw_t *raw, uint8_t data[8])
{
    uint32_t v = raw->v & RAW12_MAX, kp = raw->kp & RAW12_MAX, kd = raw->kd & RAW12_MAX;
    uint32_t t = raw->t & RAW12_MAX;
    if (raw->p == RAW16_MAX && v == RAW12_MAX && kp == RAW12_MAX && kd == RAW12_MAX && t >= T_RAW_ALIAS_MIN)
        t = T_RAW_ALIAS_MIN - 1u; /* never the all-maximum pattern nor a special-frame alias */
    data[0] = (uint8_t)(raw->p >> 8);
    data[1] = (uint8_t)(raw->p & 0xFFu);
    data[2] = (uint8_t)(v >> 4);
    data[3] = (uint8_t)(((v & 0xFu) << 4) | (kp >> 8));
    data[4] = (uint8_t)(kp & 0xFFu);
    data[5] = (uint8_t)(kd >> 4);
    data[6] = (uint8_t)(((kd & 0xFu) << 4) | (t >> 8));
    data[7] = (uint8_t)(t & 0xFFu);
}

void can_proto_unpack_cmd_raw(const uint8_t data[8], can_cmd_raw_t *raw)
{
    raw->p = (uint16_t)(((uint32_t)data[0] << 8) | data[1]);
    raw->v = (uint16_t)(((uint32_t)data[2] << 4) | ((uint32_t)data[3] >> 4));
    raw->kp = (uint16_t)((((uint32_t)data[3] & 0xFu) << 8) | data[4]);
    raw->kd = (uint16_t)(((uint32_t)data[5] << 4) | ((uint32_t)data[6] >> 4));
    raw->t = (uint16_t)((((uint32_t)data[6] & 0xFu) << 8) | data[7]);
}

void can_proto_pack_cmd(const can_ranges_t *r, const can_cmd_t *cmd, uint8_t data[8])
{
    can_cmd_raw_t raw;
    can_proto_cmd_to_raw(r, cmd, &raw);
    can_proto_pack_cmd_raw(&raw, data);
}

void can_proto_unpack_cmd(const can_ranges_t *r, const uint8_t data[8], can_cmd_t *cmd)
{
    can_cmd_raw_t raw;
    can_proto_unpack_cmd_raw(data, &raw);
    can_proto_cmd_from_raw(r, &raw, cmd);
}

void can_proto_torque_frame(const can_ranges_t *r, uint8_t drive_id, q9_22_t t_nm, can_frame8_t *f)
{
    const can_cmd_t cmd = {.p_des_rad = 0, .v_des_rad_s = 0, .kp_nm_per_rad = 0, .kd_nm_s_per_rad = 0,
                           .t_ff_nm = t_nm};
    f->id = drive_id;
    f->dlc = 8u;
    can_proto_pack_cmd(r, &cmd, f->data);
}

void can_proto_make_special(can_special_t kind, uint8_t data[8])
{
    static const uint8_t last[4] = {0x00u, 0xFCu, 0xFDu, 0xFEu};
    if (kind != CAN_SPECIAL_ENTER && kind != CAN_SPECIAL_EXIT && kind != CAN_SPECIAL_ZERO) return;
    for (unsigned i = 0; i < 7u; i++) data[i] = 0xFFu;
    data[7] = last[kind];
}

void can_proto_special_frame(can_special_t kind, uint8_t drive_id, can_frame8_t *f)
{
    f->id = drive_id;
    f->dlc = 8u;
    for (unsigned i = 0; i < 8u; i++) f->data[i] = 0u;
    can_proto_make_special(kind, f->data);
}

can_special_t can_proto_special_kind(const uint8_t data[8])
{
    for (unsigned i = 0; i < 7u; i++)
        if (data[i] != 0xFFu) return CAN_SPECIAL_NONE;
    switch (data[7]) {
    case 0xFCu: return CAN_SPECIAL_ENTER;
    case 0xFDu: return CAN_SPECIAL_EXIT;
    case 0xFEu: return CAN_SPECIAL_ZERO;
    default: return CAN_SPECIAL_NONE;
    }
}

void can_proto_reply_to_raw(const can_ranges_t *r, const can_reply_t *rep, can_reply_raw_t *raw)
{
    raw->drive_id = rep->drive_id;
    raw->p = (uint16_t)can_proto_to_raw(rep->p_rad, r->p_min_rad, r->p_max_rad, BITS_P);
    raw->v = (uint16_t)can_proto_to_raw(rep->v_rad_s, r->v_min_rad_s, r->v_max_rad_s, BITS_V);
    raw->t = (uint16_t)can_proto_to_raw(rep->t_nm, r->t_min_nm, r->t_max_nm, BITS_T);
    raw->temp_c = rep->temp_c;
    raw->fault = rep->fault;
}

void can_proto_reply_from_raw(const can_ranges_t *r, const can_reply_raw_t *raw, can_reply_t *rep)
{
    rep->drive_id = raw->drive_id;
    rep->p_rad = can_proto_from_raw(raw->p, r->p_min_rad, r->p_max_rad, BITS_P);
    rep->v_rad_s = can_proto_from_raw(raw->v, r->v_min_rad_s, r->v_max_rad_s, BITS_V);
    rep->t_nm = can_proto_from_raw(raw->t, r->t_min_nm, r->t_max_nm, BITS_T);
    rep->temp_c = raw->temp_c;
    rep->fault = raw->fault;
}

/* b0 id; b1..b2 p16; b3 v[11:4]; b4 v[3:0]<<4 | t[11:8]; b5 t[7:0]; b6 temp; b7 fault. */
void can_proto_pack_reply_raw(const can_reply_raw_t *raw, uint8_t data[8])
{
    uint32_t v = raw->v & RAW12_MAX, t = raw->t & RAW12_MAX;
    data[0] = raw->drive_id;
    data[1] = (uint8_t)(raw->p >> 8);
    data[2] = (uint8_t)(raw->p & 0xFFu);
    data[3] = (uint8_t)(v >> 4);
    data[4] = (uint8_t)(((v & 0xFu) << 4) | (t >> 8));
    data[5] = (uint8_t)(t & 0xFFu);
    data[6] = raw->temp_c;
    data[7] = raw->fault;
}

void can_proto_unpack_reply_raw(const uint8_t data[8], can_reply_raw_t *raw)
{
    raw->drive_id = data[0];
    raw->p = (uint16_t)(((uint32_t)data[1] << 8) | data[2]);
    raw->v = (uint16_t)(((uint32_t)data[3] << 4) | ((uint32_t)data[4] >> 4));
    raw->t = (uint16_t)((((uint32_t)data[4] & 0xFu) << 8) | data[5]);
    raw->temp_c = data[6];
    raw->fault = data[7];
}

void can_proto_pack_reply(const can_ranges_t *r, const can_reply_t *rep, uint8_t data[8])
{
    can_reply_raw_t raw;
    can_proto_reply_to_raw(r, rep, &raw);
    can_proto_pack_reply_raw(&raw, data);
}

void can_proto_unpack_reply(const can_ranges_t *r, const uint8_t data[8], can_reply_t *rep)
{
    can_reply_raw_t raw;
    can_proto_unpack_reply_raw(data, &raw);
    can_proto_reply_from_raw(r, &raw, rep);
}

static bool is_std_id(uint32_t id, uint32_t want)
{
    return (id & (CAN_PROTO_FLAG_EFF | CAN_PROTO_FLAG_RTR | CAN_PROTO_FLAG_ERR)) == 0u && id == want;
}

can_proto_err_t can_proto_check_reply(const can_frame8_t *f, uint32_t master_id, const uint8_t *drive_ids,
                                      unsigned n, unsigned *index)
{
    if (!is_std_id(f->id, master_id)) return CAN_PROTO_EID;
    if (f->dlc != 8u) return CAN_PROTO_EDLC;
    for (unsigned i = 0; i < n && i < 127u; i++) {
        if (drive_ids[i] == f->data[0]) {
            *index = i;
            return CAN_PROTO_OK;
        }
    }
    return CAN_PROTO_EDRIVE;
}

can_proto_err_t can_proto_check_cmd(const can_frame8_t *f, uint8_t drive_id)
{
    if (!is_std_id(f->id, drive_id)) return CAN_PROTO_EID;
    if (f->dlc != 8u) return CAN_PROTO_EDLC;
    return CAN_PROTO_OK;
}

/* 2 pi in q5_26 = 421657428.3 (rounded); pi = 210828714.2. Wrapping by whole turns:
 * at most 2 subtractions for |p| <= 12.5 rad, at most 6 for any q5_26. */
#define TWO_PI_Q5_26 421657428
#define PI_Q5_26 210828714

q2_29_t can_proto_pos_to_q2_29(q5_26_t p_rad)
{
    int64_t p = p_rad;
    for (unsigned i = 0; i < 8u && p >= PI_Q5_26; i++) p -= TWO_PI_Q5_26;
    for (unsigned i = 0; i < 8u && p < -PI_Q5_26; i++) p += TWO_PI_Q5_26;
    return sat32(p * 8); /* |p| <= pi: fits q2_29 */
}

q5_26_t can_proto_rate_to_q5_26(q6_25_t v_rad_s)
{
    return sat32((int64_t)v_rad_s * 2);
}

q5_26_t can_proto_pos_from_q2_29(q2_29_t p_rad)
{
    int64_t p = p_rad;
    return (q5_26_t)((p + (p >= 0 ? 4 : -4)) / 8); /* round to nearest, ties away from zero */
}

q6_25_t can_proto_rate_from_q5_26(q5_26_t v_rad_s)
{
    int64_t v = v_rad_s;
    return (q6_25_t)((v + (v >= 0 ? 1 : -1)) / 2);
}

can_proto_err_t can_proto_operator_decode(const can_frame8_t *f, uint8_t *code)
{
    if (f->id != CAN_CFG_ID_OPERATOR) return CAN_PROTO_EID; /* also rejects EFF/RTR/ERR flags */
    if (f->dlc != 2u) return CAN_PROTO_EDLC;
    const uint8_t c = f->data[0], check = (uint8_t)(c ^ 0xFFu);
    if (check != f->data[1] || c < CAN_CFG_OP_WALK || c > CAN_CFG_OP_REENABLE) return CAN_PROTO_ECRC;
    *code = c;
    return CAN_PROTO_OK;
}

void can_proto_operator_frame(uint8_t code, can_frame8_t *f)
{
    f->id = CAN_CFG_ID_OPERATOR;
    f->dlc = 2u;
    for (unsigned i = 0; i < 8u; i++) f->data[i] = 0u;
    f->data[0] = code;
    f->data[1] = (uint8_t)(code ^ 0xFFu);
}
