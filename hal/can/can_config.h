/* can_config.h - the CAN bus configuration both ends share: IDs, per-joint wire ranges, timeouts */
/* SPDX-License-Identifier: MIT */
#ifndef CAN_CONFIG_H
#define CAN_CONFIG_H

#include "hal/hal.h"

/*
 * One place for everything the host (hal/socketcan) and the drives (host_sim/world/drive.c,
 * or a real drive's own configuration) must agree on. docs/can.md has the frame table.
 *
 * Wire ranges (the drive protocol's per-drive configuration, docs/can.md):
 *   p  +-12.5 rad      16 bits   LSB 25/65535   = 3.81e-4 rad
 *   v  +-50 rad/s      12 bits   LSB 100/4095   = 0.0244 rad/s
 *   kp 0..500 N m/rad  12 bits   LSB 500/4095   = 0.122
 *   kd 0..5 N m s/rad  12 bits   LSB 5/4095     = 1.22e-3
 *   t  +-65 N m        12 bits   LSB 130/4095   = 0.0317 N m
 * The torque range is the AK10-9's peak (+-65 N m), the controller's u_max
 * (docs/controller.md): the book gait needs |u| <= 52 N m, so a torque the controller
 * can ask for is never clipped by the wire, and one LSB is 0.05 % of the range.
 * Both hips use the same ranges (CAN_CFG_JOINT_RANGES, one entry per joint).
 * All bounds must be exact binary fractions so the fixed-point scaling is exact.
 */
#define CAN_CFG_P_MIN_RAD (-12.5)
#define CAN_CFG_P_MAX_RAD 12.5
#define CAN_CFG_V_MIN_RAD_S (-50.0)
#define CAN_CFG_V_MAX_RAD_S 50.0
#define CAN_CFG_KP_MIN_NM_PER_RAD 0.0
#define CAN_CFG_KP_MAX_NM_PER_RAD 500.0
#define CAN_CFG_KD_MIN_NM_S_PER_RAD 0.0
#define CAN_CFG_KD_MAX_NM_S_PER_RAD 5.0
#define CAN_CFG_T_MIN_NM (-65.0)
#define CAN_CFG_T_MAX_NM 65.0

/* 11-bit identifiers. Drives take 1..0x7F; all replies go to the master ID. */
#define CAN_CFG_ID_MASTER 0x000u   /* replies, drive -> host (b0 names the drive) */
#define CAN_CFG_ID_DRIVE_A 0x001u  /* left hip, HAL_LEG_A */
#define CAN_CFG_ID_DRIVE_B 0x002u  /* right hip, HAL_LEG_B */
#define CAN_CFG_ID_IMU 0x080u      /* torso IMU, hal/can/can_imu.h (outside the drive range) */
/* Operator commands to the MCU image (hal/mcu/link_can.c): DLC 2, data {code, code ^ 0xFF}, code
 * CAN_CFG_OP_WALK / _STOP / _REENABLE (FW_CMD_* + 1: an all-zero frame means nothing). */
#define CAN_CFG_ID_OPERATOR 0x100u
#define CAN_CFG_OP_WALK 1u
#define CAN_CFG_OP_STOP 2u
#define CAN_CFG_OP_REENABLE 3u
#define CAN_CFG_NDRIVES 2

/* How each hip drive is mounted (the host's policy and the simulated drives both use it):
 * the hip angle of hal.h is phi = dir * p_drive + zero and the torque on the joint is
 * dir * t_drive, so dir -1 is a drive mounted the other way round (mirror-mounted hips) and
 * zero the hip angle at which the drive reads 0, in microradians (an integer, so that it can
 * be checked here; |zero| < pi). Defaults: +1 and 0, the drive reads phi itself (zero it with
 * the leg along the torso: docs/can.md). */
#define CAN_CFG_DIR_A 1
#define CAN_CFG_DIR_B 1
#define CAN_CFG_ZERO_A_URAD 0
#define CAN_CFG_ZERO_B_URAD 0

/* Control period and the fault policy's limits (hal/can/can_policy.h). */
#define CAN_CFG_TICK_US 1000u
#define CAN_CFG_STALE_DEGRADE_TICKS 3u   /* misses in a row -> degrade (zero torque) */
#define CAN_CFG_SAFE_AFTER_US 20000u     /* no reply for this long -> safe state */
/* Drive side: no valid command for this long -> limp (host_sim/world/drive.h). */
#define CAN_CFG_DRIVE_TIMEOUT_US 25000u

#if CAN_CFG_ID_DRIVE_A == 0 || CAN_CFG_ID_DRIVE_A > 0x7F || CAN_CFG_ID_DRIVE_B == 0 || CAN_CFG_ID_DRIVE_B > 0x7F
#error "drive IDs must be in 1..0x7F"
#endif
#if CAN_CFG_ID_DRIVE_A == CAN_CFG_ID_DRIVE_B
#error "the two drives need different IDs"
#endif
#if CAN_CFG_ID_IMU <= 0x7F || CAN_CFG_ID_IMU > 0x7FF
#error "the IMU ID must be an 11-bit ID outside the drive range"
#endif
_Static_assert(CAN_CFG_OP_WALK == HAL_CMD_WALK && CAN_CFG_OP_STOP == HAL_CMD_STOP && CAN_CFG_OP_REENABLE == HAL_CMD_REENABLE,
               "the operator frame's codes are hal.h's hal_cmd_t");
#if CAN_CFG_ID_OPERATOR <= 0x7F || CAN_CFG_ID_OPERATOR > 0x7FF || CAN_CFG_ID_OPERATOR == CAN_CFG_ID_IMU
#error "the operator ID must be an 11-bit ID outside the drive range, not the IMU's"
#endif
#if (CAN_CFG_DIR_A != 1 && CAN_CFG_DIR_A != -1) || (CAN_CFG_DIR_B != 1 && CAN_CFG_DIR_B != -1)
#error "a drive's direction is +1 or -1"
#endif
#if CAN_CFG_ZERO_A_URAD <= -3141592 || CAN_CFG_ZERO_A_URAD >= 3141592 || CAN_CFG_ZERO_B_URAD <= -3141592 || \
    CAN_CFG_ZERO_B_URAD >= 3141592
#error "a drive's zero must lie inside (-pi, pi)"
#endif
#if CAN_CFG_SAFE_AFTER_US >= CAN_CFG_DRIVE_TIMEOUT_US
#error "the host must give up before the drives time out (the drive timeout is the backstop)"
#endif

#endif /* CAN_CONFIG_H */
