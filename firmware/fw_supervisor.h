/* fw_supervisor.h - the supervisor's checks, each returning a fault code (FW_FAULT_NONE when healthy) */
/* SPDX-License-Identifier: MIT */
#ifndef FW_SUPERVISOR_H
#define FW_SUPERVISOR_H

#include <stdbool.h>
#include <stdint.h>

#include "fw.h"

/* valid flags, angle range [-pi, pi), age (stale), drive fault codes. */
uint32_t fw_sup_check_sensors(const fw_config_t *cfg, const hal_sensors_t *sensors);
/* The missed-tick flag and the time stamp step since the previous call; updates the
 * stored time stamp and clears the flag. */
uint32_t fw_sup_check_time(fw_t *fw, uint64_t now_us);
/* Torso pitch and hip height (q estimated). */
uint32_t fw_sup_check_fall(const fw_config_t *cfg, const q2_29_t q_rad[3]);
/* The same with cos(theta1) (Q1.30) already computed by the caller. */
uint32_t fw_sup_check_fall_cos(const fw_config_t *cfg, const q2_29_t q_rad[3], q1_30_t cos_theta1);
/* Count a (non-)saturated tick; FW_FAULT_TORQUE_LIMIT after too many in a row. */
uint32_t fw_sup_check_torque(fw_t *fw, bool saturated);

#endif /* FW_SUPERVISOR_H */
