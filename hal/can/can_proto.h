/* can_proto.h - the motor-drive CAN protocol in fixed point: command, special frames, reply, validation */
/* SPDX-License-Identifier: MIT */
#ifndef CAN_PROTO_H
#define CAN_PROTO_H

#include <stdbool.h>
#include <stdint.h>

#include "model/fx.h"

/*
 * Classical CAN 2.0A, 8-byte frames (docs/can.md, "The drive protocol"). Pure: no OS,
 * no floating point, no allocation; every function is constant time and cannot fail
 * unless it returns a code.
 *
 * Scaling (eq S1): raw = floor((x - min) (2^bits - 1) / (max - min)) after clamping x
 * to [min, max]; decoding (eq S2): x = raw (max - min) / (2^bits - 1) + min. Here x,
 * min and max are integers in one Q format, so S1 is computed exactly (64-bit product,
 * unsigned division = floor) and S2 is rounded to nearest in that format.
 *
 * Q formats on the wire side (wider than hal.h's, because the wire ranges are):
 *   positions   q5_26_t  [-32, 32) rad      (wire +-12.5; q2_29's +-4 cannot hold it)
 *   rates       q6_25_t  [-64, 64) rad/s    (wire +-50;   q5_26's +-32 cannot)
 *   kp, kd      q16_15_t                    (kp up to 500 N m/rad, kd up to 5 N m s/rad)
 *   torques     q9_22_t  [-512, 512) N m    (the project's torque format)
 * can_proto_pos_to_q2_29() and can_proto_rate_to_q5_26() convert to hal.h's formats.
 */

/* Linux's can_id flag bits (linux/can.h), so frames from SocketCAN pass unchanged. */
#define CAN_PROTO_FLAG_EFF 0x80000000u
#define CAN_PROTO_FLAG_RTR 0x40000000u
#define CAN_PROTO_FLAG_ERR 0x20000000u
#define CAN_PROTO_SFF_MASK 0x000007FFu

typedef struct {
    uint32_t id;      /* 11-bit ID plus the flag bits above */
    uint8_t dlc;      /* 0..8 */
    uint8_t data[8];
} can_frame8_t;

/* Per-drive ranges, each bound in its field's Q format (min < max). */
typedef struct {
    q5_26_t p_min_rad, p_max_rad;
    q6_25_t v_min_rad_s, v_max_rad_s;
    q16_15_t kp_min_nm_per_rad, kp_max_nm_per_rad;
    q16_15_t kd_min_nm_s_per_rad, kd_max_nm_s_per_rad;
    q9_22_t t_min_nm, t_max_nm;
} can_ranges_t;

/* This robot's ranges (hal/can/can_config.h), one per joint (HAL_LEG_A, HAL_LEG_B). */
extern const can_ranges_t CAN_PROTO_JOINT_RANGES[2];

/* A command in physical units. Pure torque control: kp = kd = 0. */
typedef struct {
    q5_26_t p_des_rad;
    q6_25_t v_des_rad_s;
    q16_15_t kp_nm_per_rad;
    q16_15_t kd_nm_s_per_rad;
    q9_22_t t_ff_nm;
} can_cmd_t;

/* The raw integers on the wire (p 16 bits, the rest 12). */
typedef struct {
    uint16_t p, v, kp, kd, t;
} can_cmd_raw_t;

/* A reply in physical units / raw. */
typedef struct {
    uint8_t drive_id;
    q5_26_t p_rad;
    q6_25_t v_rad_s;
    q9_22_t t_nm;
    uint8_t temp_c;
    uint8_t fault; /* CAN_FAULT_* */
} can_reply_t;

typedef struct {
    uint8_t drive_id;
    uint16_t p, v, t; /* 16, 12, 12 bits */
    uint8_t temp_c, fault;
} can_reply_raw_t;

/* Drive fault codes (b7 of a reply). The protocol does not standardise them; these are
 * this project's (docs/can.md). Any non-zero code sends the host to its safe state. */
#define CAN_FAULT_NONE 0u
#define CAN_FAULT_OVERTEMP 1u    /* winding temperature over the limit */
#define CAN_FAULT_OVERCURRENT 2u /* phase current over the limit */
#define CAN_FAULT_VOLTAGE 3u     /* bus voltage out of range */
#define CAN_FAULT_ENCODER 4u     /* position sensor lost */
#define CAN_FAULT_TIMEOUT 5u     /* command timeout, latched variant (host_sim/world/drive.h) */

/* The special frames: FF FF FF FF FF FF FF FC/FD/FE. */
typedef enum {
    CAN_SPECIAL_NONE = 0,
    CAN_SPECIAL_ENTER = 1, /* enter motor mode, ...FC */
    CAN_SPECIAL_EXIT = 2,  /* exit motor mode, ...FD */
    CAN_SPECIAL_ZERO = 3   /* set zero (current position := 0), ...FE */
} can_special_t;

/* Why a received frame was not accepted (0 = accepted). */
typedef enum {
    CAN_PROTO_OK = 0,
    CAN_PROTO_EDLC = -2,   /* DLC is not 8 */
    CAN_PROTO_EID = -3,    /* not the expected ID, or an extended/remote/error frame */
    CAN_PROTO_EDRIVE = -4, /* reply whose b0 names no drive of ours */
    CAN_PROTO_ECRC = -5,   /* IMU frame with a bad CRC (can_imu.h) */
    CAN_PROTO_ESTALE = -6  /* IMU frame repeating the previous counter (can_imu.h) */
} can_proto_err_t;

/* Eq S1 for one field: x (in the same format as lo, hi) to a raw value of `bits`
 * (1..16) bits. Clamps x to [lo, hi]; lo >= hi returns 0. */
uint32_t can_proto_to_raw(int32_t x, int32_t lo, int32_t hi, unsigned bits);
/* Eq S2: raw back to the format of lo, hi, rounded to nearest. raw above 2^bits - 1
 * is taken as 2^bits - 1. */
int32_t can_proto_from_raw(uint32_t raw, int32_t lo, int32_t hi, unsigned bits);

/* Commands. pack clamps to the ranges and never emits the all-maximum pattern or a
 * special-frame alias: with p, v, kp, kd all at their maximum raw, t is clamped to
 * 0xFFB (one raw below the smallest alias 0xFFC). */
void can_proto_cmd_to_raw(const can_ranges_t *r, const can_cmd_t *cmd, can_cmd_raw_t *raw);
void can_proto_cmd_from_raw(const can_ranges_t *r, const can_cmd_raw_t *raw, can_cmd_t *cmd);
void can_proto_pack_cmd_raw(const can_cmd_raw_t *raw, uint8_t data[8]);
void can_proto_unpack_cmd_raw(const uint8_t data[8], can_cmd_raw_t *raw);
void can_proto_pack_cmd(const can_ranges_t *r, const can_cmd_t *cmd, uint8_t data[8]);
void can_proto_unpack_cmd(const can_ranges_t *r, const uint8_t data[8], can_cmd_t *cmd);
/* A pure torque command (kp = kd = p = v = 0) to the given frame for drive_id. */
void can_proto_torque_frame(const can_ranges_t *r, uint8_t drive_id, q9_22_t t_nm, can_frame8_t *f);

/* Special frames. kind NONE makes nothing (data untouched). */
void can_proto_make_special(can_special_t kind, uint8_t data[8]);
void can_proto_special_frame(can_special_t kind, uint8_t drive_id, can_frame8_t *f);
can_special_t can_proto_special_kind(const uint8_t data[8]);

/* Replies (8 bytes, b0 the drive ID). */
void can_proto_reply_to_raw(const can_ranges_t *r, const can_reply_t *rep, can_reply_raw_t *raw);
void can_proto_reply_from_raw(const can_ranges_t *r, const can_reply_raw_t *raw, can_reply_t *rep);
void can_proto_pack_reply_raw(const can_reply_raw_t *raw, uint8_t data[8]);
void can_proto_unpack_reply_raw(const uint8_t data[8], can_reply_raw_t *raw);
void can_proto_pack_reply(const can_ranges_t *r, const can_reply_t *rep, uint8_t data[8]);
void can_proto_unpack_reply(const can_ranges_t *r, const uint8_t data[8], can_reply_t *rep);

/* Validation. A reply: standard (no EFF/RTR/ERR) ID master_id, DLC 8, b0 one of
 * drive_ids[0..n-1]. Returns CAN_PROTO_OK and *index (which drive) or a code. */
can_proto_err_t can_proto_check_reply(const can_frame8_t *f, uint32_t master_id, const uint8_t *drive_ids,
                                      unsigned n, unsigned *index);
/* A command as a drive receives it: standard ID drive_id, DLC 8. */
can_proto_err_t can_proto_check_cmd(const can_frame8_t *f, uint8_t drive_id);
/* An operator command (can_config.h: standard ID CAN_CFG_ID_OPERATOR, DLC 2, {code, code ^
 * 0xFF}, code CAN_CFG_OP_WALK .. _REENABLE): CAN_PROTO_OK and *code, CAN_PROTO_EID for another
 * ID or frame type, CAN_PROTO_EDLC for another length, CAN_PROTO_ECRC for a wrong check byte or
 * an unknown code. */
can_proto_err_t can_proto_operator_decode(const can_frame8_t *f, uint8_t *code);
/* The operator frame for code. */
void can_proto_operator_frame(uint8_t code, can_frame8_t *f);

/* To hal.h's formats: wrap a wire position to [-pi, pi) in q2_29; saturate a wire rate
 * to q5_26 (|v| >= 32 rad/s saturates); q5_26 -> q6_25 and q2_29 -> q5_26 widen. */
q2_29_t can_proto_pos_to_q2_29(q5_26_t p_rad);
q5_26_t can_proto_rate_to_q5_26(q6_25_t v_rad_s);
q5_26_t can_proto_pos_from_q2_29(q2_29_t p_rad);
q6_25_t can_proto_rate_from_q5_26(q5_26_t v_rad_s);

#endif /* CAN_PROTO_H */
