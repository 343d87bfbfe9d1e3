/* can_bxcan.c - the drive link's frame transport on the STM32F405: mcu_can.h over bxCAN1 (bxcan.c); hardware only, the emulator stubs CAN */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/bxcan.h"
#include "hal/mcu/mcu_can.h"

/*
 * NOT TESTED BY THE EMULATOR (bxcan.h): QEMU's netduinoplus2 has no CAN. What runs under
 * QEMU is the drive link above this file (link_can.c + hal/can/can_policy.c), fed from a
 * recorded bus by tests/mcu/pil_link.c. This file only converts frames and status.
 * mcu_board_init() (board_stm32f405.c) brings CAN1 up early with the four IDs; here
 * mcu_can_init reports how that went.
 */
static bool s_overrun;

mcu_can_err_t mcu_can_init(void) { return bxcan_init_result() == BXCAN_OK ? MCU_CAN_OK : MCU_CAN_ERROR; }

mcu_can_err_t mcu_can_send(const can_frame8_t *f)
{
    bxcan_frame_t b = {f->id, f->dlc, {0}};
    for (unsigned k = 0; k < 8u; k++)
        b.data[k] = f->data[k];
    switch (bxcan_send(&b)) {
    case BXCAN_OK: return MCU_CAN_OK;
    case BXCAN_EFULL: return MCU_CAN_FULL;
    case BXCAN_EBUSOFF: return MCU_CAN_BUSOFF;
    case BXCAN_ETIMEOUT:
    case BXCAN_EEMPTY:
    case BXCAN_EARG:
    default: return MCU_CAN_ERROR;
    }
}

mcu_can_err_t mcu_can_receive(can_frame8_t *f)
{
    bxcan_frame_t b;
    bool over = false;
    const bxcan_err_t r = bxcan_receive(&b, &over);
    if (over)
        s_overrun = true;
    if (r == BXCAN_EEMPTY)
        return MCU_CAN_NONE;
    if (r != BXCAN_OK)
        return MCU_CAN_ERROR;
    f->id = b.id; /* the filter passes standard data frames only: no flags */
    f->dlc = b.dlc;
    for (unsigned k = 0; k < 8u; k++)
        f->data[k] = k < b.dlc ? b.data[k] : 0u;
    return MCU_CAN_OK;
}

bool mcu_can_take_overrun(void)
{
    const bool o = s_overrun;
    s_overrun = false;
    return o;
}

bool mcu_can_bus_off(void) { return bxcan_bus_off(); }
