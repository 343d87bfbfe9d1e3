/* app_loop.c - the chip's control loop step: fw_run's tick plus the operator's commands from the drive link (link_can.c) */
/* SPDX-License-Identifier: MIT */
#include "firmware/app/app_loop.h"

#include "hal/can/can_config.h"
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_link.h"

static uint32_t s_applied, s_refused;

static void operator_command(fw_t *fw, uint8_t code)
{
    fw_err_t e = FW_ECMD;
    switch (code) {
    case CAN_CFG_OP_WALK: e = fw_command(fw, FW_CMD_WALK); break;
    case CAN_CFG_OP_STOP: e = fw_command(fw, FW_CMD_STOP); break;
    case CAN_CFG_OP_REENABLE:
        hal_mcu_link_reenable();
        e = fw_command(fw, FW_CMD_REENABLE);
        break;
    default: break;
    }
    if (e == FW_OK)
        s_applied++;
    else
        s_refused++;
}

hal_err_t app_loop_once(fw_t *fw)
{
    const hal_err_t e = fw_loop_once(fw);
    uint8_t code;
    if ((e == HAL_OK || e == HAL_ERR_TIMEOUT) && hal_mcu_take_command(&code))
        operator_command(fw, code);
    return e;
}

void app_loop_counts(uint32_t *applied, uint32_t *refused)
{
    *applied = s_applied;
    *refused = s_refused;
}
