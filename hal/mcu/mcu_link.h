/* mcu_link.h - where hal_mcu.c's sensors come from and its torques go: a snapshot (link_none.c) or the CAN drive link (link_can.c), chosen at link time */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_LINK_H
#define MCU_LINK_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/hal.h"
#include "hal/can/can_policy.h"

/*
 * hal_mcu.c owns the tick and the time; one link file per image owns the data:
 *   link_none.c  a sensor snapshot set by the image (hal_mcu_set_sensors: the PIL images,
 *                the emulated control image's stub) and a torque latch (hal_mcu_get_torques);
 *   link_can.c   the drive link: hal/can/can_policy.c (the same policy, frames and fault
 *                handling as hal/socketcan and hal/sim's CAN wire) over a frame transport
 *                (mcu_can.h: can_bxcan.c on the STM32F405, a recorded bus in tests/mcu/pil_link.c).
 * The link's clock is the tick grid: t_us = ticks * period, the instants hal/sim's CAN wire
 * and hal/socketcan in lockstep use (frames are exchanged once per tick).
 */

/* hal_init, at t = 0. HAL_ERR_IO when the transport does not come up. */
hal_err_t mcu_link_init(uint32_t period_us);
/* hal_wait_next_tick, before it waits: the drives are polled if nothing was sent this tick. */
void mcu_link_before_wait(void);
/* hal_wait_next_tick, after the tick: what arrived during the tick that began at rx_us is
 * taken in, and the link's tick ends at now_us. */
void mcu_link_after_tick(uint64_t rx_us, uint64_t now_us);
/* hal_read_sensors / hal_write_torques / hal_drives_enable at the tick instant now_us. */
void mcu_link_sensors(uint64_t now_us, hal_sensors_t *out);
hal_err_t mcu_link_write(const q9_22_t torque_nm[HAL_NLEGS]);
hal_err_t mcu_link_enable(bool enable, uint64_t now_us);
/* link_can.c only: the drive link's policy (mode, cause, counters), for reports and tests. */
const can_policy_t *hal_mcu_link_policy(void);
/* hal_take_command: link_none.c has no commands; link_can.c the newest valid operator frame
 * (CAN_CFG_ID_OPERATOR, hal/can/can_config.h) received and not yet taken, and before it hands
 * out HAL_CMD_REENABLE the policy's explicit re-enable after SAFE. */
hal_cmd_t mcu_link_take_command(void);
/* link_can.c only: the operator frames so far and the malformed ones among them. */
void hal_mcu_operator_counts(uint32_t *frames, uint32_t *bad);

#endif /* MCU_LINK_H */
