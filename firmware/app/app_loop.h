/* app_loop.h - the chip's control loop step: fw_run's tick plus the operator's commands from the drive link (link_can.c) */
/* SPDX-License-Identifier: MIT */
#ifndef APP_LOOP_H
#define APP_LOOP_H

#include <stdint.h>

#include "firmware/fw.h"

/*
 * One pass of the loop the chip runs (firmware/app/app_main.c, and tests/mcu/pil_link.c, which
 * replays a recorded bus through it): fw_loop_once (hal_wait_next_tick, fw_tick), then the newest
 * operator command the link received (CAN ID CAN_CFG_ID_OPERATOR, hal/can/can_config.h):
 * WALK and STOP go to fw_command; REENABLE clears the link's SAFE latch and then the
 * firmware's FAULT latch. A command the firmware's state does not take (WALK while INIT, say)
 * is refused and counted, not queued: the operator sends it again.
 * Returns the wait's result (HAL_OK, HAL_ERR_TIMEOUT for a late tick, HAL_ERR_STOP at a
 * tick limit, or the error).
 */
hal_err_t app_loop_once(fw_t *fw);
/* Operator commands applied and refused so far. */
void app_loop_counts(uint32_t *applied, uint32_t *refused);

#endif /* APP_LOOP_H */
