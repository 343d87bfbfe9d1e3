/* fw_fault.h - the firmware's fault codes (hal_fault_t.code), one per detected cause */
/* SPDX-License-Identifier: MIT */
#ifndef FW_FAULT_H
#define FW_FAULT_H

/*
 * A fault moves the firmware to FW_STATE_FAULT: drives disabled (torque off), latched
 * until FW_CMD_REENABLE. The cause and the time are recorded (fw_telemetry_t) and
 * reported once through hal_report_fault(). The first cause detected in a tick wins;
 * checks run in the order listed here (docs/firmware.md).
 *
 * Codes are stable numbers (logged by backends, latched on the MCU): never renumber.
 */
#define FW_FAULT_NONE 0u
/* A sensor channel (hip encoder, IMU, contact switches) reported valid = false, an
 * angle outside [-pi, pi), or hal_read_sensors() failed. */
#define FW_FAULT_SENSOR_INVALID 1u
/* A channel's age_us exceeded stale_limit_ticks * tick_us. */
#define FW_FAULT_SENSOR_STALE 2u
/* A drive reported a non-zero fault code. */
#define FW_FAULT_DRIVE 3u
/* Missed deadline: hal_wait_next_tick() returned HAL_ERR_TIMEOUT, or now_us advanced by
 * more than 1.5 tick periods since the previous step (a tick was skipped), or went back. */
#define FW_FAULT_DEADLINE 4u
/* Fall: |torso pitch theta3| beyond pitch_limit_rad (WALK only). */
#define FW_FAULT_FALL_PITCH 5u
/* Fall: hip height estimate r cos(theta1) below hip_height_min_ratio * r (WALK only). */
#define FW_FAULT_FALL_HEIGHT 6u
/* |det Lg Lf h| < 0.1: the decoupling matrix is (nearly) singular (WALK only). */
#define FW_FAULT_SINGULAR 7u
/* A torque stayed saturated at u_max for more than torque_limit_ticks consecutive ticks. */
#define FW_FAULT_TORQUE_LIMIT 8u
/* A fixed-point model intermediate saturated: the computed torque cannot be trusted. */
#define FW_FAULT_NUMERIC 9u

#define FW_FAULT_COUNT 10u

#endif /* FW_FAULT_H */
