/* can_imu.h - the torso IMU's CAN frame (pitch, pitch rate, counter, CRC-8), defined by this project */
/* SPDX-License-Identifier: MIT */
#ifndef CAN_IMU_H
#define CAN_IMU_H

#include <stdbool.h>
#include <stdint.h>

#include "model/fx.h"
#include "hal/can/can_proto.h"

/*
 * ID CAN_CFG_ID_IMU (0x080), DLC 8, sent once per control tick (docs/can.md):
 *   b0..b2  pitch theta3, int24 big-endian two's complement, LSB 2^-21 rad (+-4 rad)
 *           = the q2_29 value >> 8 (rounded)
 *   b3..b5  pitch rate, int24 big-endian, LSB 2^-18 rad/s (+-32 rad/s) = q5_26 >> 8
 *   b6      counter (bits 7..4, +1 mod 16 per frame) | status (bits 3..0):
 *           bit 0 CAN_IMU_STATUS_INVALID (the IMU has no trustworthy value),
 *           bit 1 foot contact switch of leg A, bit 2 of leg B (the torso node reads
 *           the two switches), bit 3 CAN_IMU_STATUS_CONTACT_VALID
 *   b7      CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF, no reflection) over
 *           the ID as two bytes (id >> 8, id & 0xFF) then b0..b6: a frame copied
 *           under another ID fails the check.
 */
#define CAN_IMU_STATUS_INVALID 0x1u
#define CAN_IMU_STATUS_CONTACT_A 0x2u
#define CAN_IMU_STATUS_CONTACT_B 0x4u
#define CAN_IMU_STATUS_CONTACT_VALID 0x8u

typedef struct {
    q2_29_t pitch_rad;
    q5_26_t pitch_rate_rad_s;
    uint8_t counter; /* 0..15 */
    uint8_t status;  /* CAN_IMU_STATUS_* */
} can_imu_msg_t;

/* CRC-8/SAE-J1850 of n bytes (check value of "123456789" is 0x4B). */
uint8_t can_imu_crc8(const uint8_t *bytes, unsigned n);

/* Fill f (ID, DLC 8, payload, CRC). counter is taken mod 16, status's low 4 bits. */
void can_imu_pack(const can_imu_msg_t *m, can_frame8_t *f);

/* Check and decode. Returns CAN_PROTO_OK, CAN_PROTO_EID (ID or flags), CAN_PROTO_EDLC,
 * CAN_PROTO_ECRC. Does not look at the counter (can_imu_rx does). */
can_proto_err_t can_imu_unpack(const can_frame8_t *f, can_imu_msg_t *m);

/* The receiver's counter tracking. */
typedef struct {
    bool have_last;
    uint8_t last_counter;
    uint32_t gaps;    /* frames lost, counted from counter jumps */
    uint32_t repeats; /* frames rejected because the counter did not move */
} can_imu_rx_t;

/* Unpack and track the counter: a repeated counter is CAN_PROTO_ESTALE (rejected). */
can_proto_err_t can_imu_rx(can_imu_rx_t *rx, const can_frame8_t *f, can_imu_msg_t *m);

#endif /* CAN_IMU_H */
