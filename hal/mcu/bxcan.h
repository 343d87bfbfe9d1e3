/* bxcan.h - register-level driver for the STM32F405 bxCAN1 (1 Mbit/s, filters, TX mailboxes, FIFO0) - hardware only */
/* SPDX-License-Identifier: MIT */
#ifndef BXCAN_H
#define BXCAN_H

#include <stdbool.h>
#include <stdint.h>

/*
 * NOT TESTED BY THE EMULATOR. QEMU's netduinoplus2 models CAN1/CAN2 as unimplemented stubs
 * (reads 0, writes ignored), so nothing in `make test` exercises this driver: it is compiled
 * warning-free for the M4F (make firmware) and that is all. Its first run is on a real
 * STM32F405 with a transceiver on PB8 (CAN1_RX) / PB9 (CAN1_TX). See docs/mcu.md.
 *
 * What it does (RM0090 chapter 32, register names as there):
 *  - bxcan_init(): clocks GPIOB and CAN1, PB8/PB9 to AF9, leaves sleep, enters init mode,
 *    bit timing for 1 Mbit/s at APB1 = 42 MHz (BRP 3, BS1 11 tq, BS2 2 tq, SJW 1: 14 tq,
 *    sample point 85.7 %), automatic bus-off recovery, TX in request order (TXFP), no
 *    automatic retransmission (NART: a late command is worse than a lost one, per the drive
 *    protocol), two filter banks in 16-bit list mode accepting exactly the standard data frames
 *    with eight given IDs into FIFO0, then normal mode. Every wait is bounded (BXCAN_WAIT_LIMIT).
 *  - bxcan_send(): one classical frame (11-bit ID, DLC <= 8) into a free transmit mailbox;
 *    never waits; BXCAN_EFULL when all three are busy.
 *  - bxcan_receive(): pops one frame from FIFO0 if there is one; never waits.
 * Protocol (IDs, payloads): docs/can.md, "The drive protocol" and "Frames".
 */


typedef enum {
    BXCAN_OK = 0,
    BXCAN_ETIMEOUT = -2, /* the peripheral did not acknowledge init/normal mode */
    BXCAN_EFULL = -3,    /* no free transmit mailbox */
    BXCAN_EEMPTY = -4,   /* FIFO0 has no frame */
    BXCAN_EARG = -5,     /* ID > 0x7FF or DLC > 8 or NULL */
    BXCAN_EBUSOFF = -6   /* the controller is bus-off (recovers by itself: ABOM) */
} bxcan_err_t;

typedef struct {
    uint32_t id;      /* 11-bit standard ID */
    uint8_t dlc;      /* 0..8 */
    uint8_t data[8];
} bxcan_frame_t;

#define BXCAN_NFILTER_IDS 8u /* two 16-bit list-mode banks */
/* Initialise CAN1 at 1 Mbit/s accepting only standard data frames with one of the eight IDs
 * rx_ids (repeat an ID to use fewer). Returns BXCAN_OK, BXCAN_EARG, BXCAN_ETIMEOUT. */
bxcan_err_t bxcan_init(const uint32_t rx_ids[BXCAN_NFILTER_IDS]);
/* What the last bxcan_init returned (BXCAN_ETIMEOUT before any). */
bxcan_err_t bxcan_init_result(void);
/* The controller is bus-off (ESR.BOFF; it recovers by itself, ABOM). */
bool bxcan_bus_off(void);
/* Queue one frame. BXCAN_OK, BXCAN_EARG, BXCAN_EFULL, BXCAN_EBUSOFF. Never blocks. */
bxcan_err_t bxcan_send(const bxcan_frame_t *frame);
/* Take one frame from FIFO0. BXCAN_OK, BXCAN_EEMPTY, BXCAN_EARG. Never blocks.
 * *overrun is set true when the FIFO overflowed since the last call (frames were lost). */
bxcan_err_t bxcan_receive(bxcan_frame_t *frame, bool *overrun);
/* The drive protocol's "exit motor mode" frame (FF.. FD) to one drive; errors ignored
 * (used on the fault path). */
void bxcan_send_exit_motor_mode(uint32_t drive_id);
/* Transmit and receive error counters (ESR.TEC, ESR.REC) for diagnostics. */
void bxcan_error_counters(uint32_t *tec, uint32_t *rec);

#endif /* BXCAN_H */
