/* mcu_can.h - the frame transport under link_can.c: classical 11-bit frames in and out, never blocking (can_bxcan.c on the STM32F405) */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_CAN_H
#define MCU_CAN_H

#include <stdbool.h>

#include "hal/can/can_proto.h"

typedef enum {
    MCU_CAN_OK = 0,      /* sent / received one frame */
    MCU_CAN_NONE = 1,    /* receive: nothing waiting */
    MCU_CAN_FULL = 2,    /* send: no room; the frame is dropped (never retried within the tick) */
    MCU_CAN_BUSOFF = 3,  /* send: the controller is bus-off */
    MCU_CAN_ERROR = 4    /* the transport failed */
} mcu_can_err_t;

/* Start the controller accepting exactly the standard data frames with the IDs the drive
 * link reads: replies (master ID), the IMU frame, operator commands, and the two drives'
 * command IDs (only another node can send those: counted as spoofed). MCU_CAN_OK or
 * MCU_CAN_ERROR. */
mcu_can_err_t mcu_can_init(void);
mcu_can_err_t mcu_can_send(const can_frame8_t *f);
mcu_can_err_t mcu_can_receive(can_frame8_t *f);
/* Since the last call: frames were lost because the receive queue overflowed. */
bool mcu_can_take_overrun(void);
/* The controller is bus-off now. */
bool mcu_can_bus_off(void);

#endif /* MCU_CAN_H */
