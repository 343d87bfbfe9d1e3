/* bxcan.c - STM32F405 bxCAN1 driver at register level; hardware only, the emulator stubs CAN (see bxcan.h) */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/bxcan.h"

#include <stddef.h>

#include "hal/mcu/mcu_regs.h"

/* RCC and GPIOB (RM0090 6.3, 8.4) */
#define RCC_AHB1ENR MCU_REG32(0x40023830u)
#define RCC_APB1ENR MCU_REG32(0x40023840u)
#define RCC_AHB1ENR_GPIOBEN (1u << 1)
#define RCC_APB1ENR_CAN1EN (1u << 25)
#define GPIOB_MODER MCU_REG32(0x40020400u)
#define GPIOB_AFRH MCU_REG32(0x40020424u)

/* CAN1 (RM0090 32.9) */
#define CAN1_BASE 0x40006400u
#define CAN_MCR MCU_REG32(CAN1_BASE + 0x000u)
#define CAN_MSR MCU_REG32(CAN1_BASE + 0x004u)
#define CAN_TSR MCU_REG32(CAN1_BASE + 0x008u)
#define CAN_RF0R MCU_REG32(CAN1_BASE + 0x00Cu)
#define CAN_IER MCU_REG32(CAN1_BASE + 0x014u)
#define CAN_ESR MCU_REG32(CAN1_BASE + 0x018u)
#define CAN_BTR MCU_REG32(CAN1_BASE + 0x01Cu)
#define CAN_TIR(n) MCU_REG32(CAN1_BASE + 0x180u + 0x10u * (uint32_t)(n))
#define CAN_TDTR(n) MCU_REG32(CAN1_BASE + 0x184u + 0x10u * (uint32_t)(n))
#define CAN_TDLR(n) MCU_REG32(CAN1_BASE + 0x188u + 0x10u * (uint32_t)(n))
#define CAN_TDHR(n) MCU_REG32(CAN1_BASE + 0x18Cu + 0x10u * (uint32_t)(n))
#define CAN_RI0R MCU_REG32(CAN1_BASE + 0x1B0u)
#define CAN_RDT0R MCU_REG32(CAN1_BASE + 0x1B4u)
#define CAN_RDL0R MCU_REG32(CAN1_BASE + 0x1B8u)
#define CAN_RDH0R MCU_REG32(CAN1_BASE + 0x1BCu)
#define CAN_FMR MCU_REG32(CAN1_BASE + 0x200u)
#define CAN_FM1R MCU_REG32(CAN1_BASE + 0x204u)
#define CAN_FS1R MCU_REG32(CAN1_BASE + 0x20Cu)
#define CAN_FFA1R MCU_REG32(CAN1_BASE + 0x214u)
#define CAN_FA1R MCU_REG32(CAN1_BASE + 0x21Cu)
#define CAN_FR1(b) MCU_REG32(CAN1_BASE + 0x240u + 8u * (uint32_t)(b))
#define CAN_FR2(b) MCU_REG32(CAN1_BASE + 0x244u + 8u * (uint32_t)(b))

#define MCR_INRQ (1u << 0)
#define MCR_SLEEP (1u << 1)
#define MCR_TXFP (1u << 2)
#define MCR_NART (1u << 4)
#define MCR_ABOM (1u << 6)
#define MSR_INAK (1u << 0)
#define MSR_SLAK (1u << 1)
#define TSR_TME_SHIFT 26 /* TME0..2: mailbox empty */
#define TSR_CODE_SHIFT 24 /* index of the next empty mailbox */
#define RF0R_FMP0_MASK 0x3u
#define RF0R_FOVR0 (1u << 4)
#define RF0R_RFOM0 (1u << 5)
#define ESR_BOFF (1u << 2)
#define TIR_TXRQ (1u << 0)
#define XIR_IDE (1u << 2)
#define XIR_RTR (1u << 1)
#define XIR_STID_SHIFT 21
#define FMR_FINIT (1u << 0)

/* 1 Mbit/s from APB1 = 42 MHz: tq = 3 / 42 MHz; 1 + BS1 11 + BS2 2 = 14 tq = 1 us */
#define BXCAN_BRP 3u
#define BXCAN_BS1 11u
#define BXCAN_BS2 2u
#define BXCAN_SJW 1u
#define BXCAN_BTR (((BXCAN_SJW - 1u) << 24) | ((BXCAN_BS2 - 1u) << 20) | ((BXCAN_BS1 - 1u) << 16) | (BXCAN_BRP - 1u))
#define BXCAN_WAIT_LIMIT 100000u /* polls; init mode needs 11 recessive bits = 11 us */

static bxcan_err_t bxcan_wait_msr(uint32_t mask, uint32_t value)
{
    for (uint32_t i = 0; i < BXCAN_WAIT_LIMIT; i++)
        if ((CAN_MSR & mask) == value)
            return BXCAN_OK;
    return BXCAN_ETIMEOUT;
}

static void bxcan_pins_and_clocks(void)
{
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOBEN;
    RCC_APB1ENR |= RCC_APB1ENR_CAN1EN;
    mcu_dsb_isb();
    /* PB8, PB9: alternate function (MODER 0b10), AF9 = CAN1 */
    GPIOB_MODER = (GPIOB_MODER & ~((3u << 16) | (3u << 18))) | (2u << 16) | (2u << 18);
    GPIOB_AFRH = (GPIOB_AFRH & ~0xFFu) | (9u << 0) | (9u << 4);
}

/* Filter banks 0 and 1 in 16-bit list mode: eight exact standard IDs (RM0090 32.7.4, figure
 * 342: a 16-bit filter is STID[10:0] in bits 15:5, RTR bit 4, IDE bit 3, EXID[17:15] bits 2:0;
 * RTR = IDE = 0 selects standard data frames), all to FIFO0. FRx(b) holds filters 4b .. 4b+3. */
#define F16(id) ((uint32_t)(id) << 5)
static void bxcan_filter_list(const uint32_t ids[BXCAN_NFILTER_IDS])
{
    CAN_FMR |= FMR_FINIT;
    CAN_FA1R &= ~3u;
    CAN_FM1R |= 3u;   /* list mode */
    CAN_FS1R &= ~3u;  /* 16-bit scale */
    CAN_FFA1R &= ~3u; /* FIFO0 */
    for (unsigned b = 0; b < 2u; b++) {
        CAN_FR1(b) = F16(ids[4u * b]) | (F16(ids[4u * b + 1u]) << 16);
        CAN_FR2(b) = F16(ids[4u * b + 2u]) | (F16(ids[4u * b + 3u]) << 16);
    }
    CAN_FA1R |= 3u;
    CAN_FMR &= ~FMR_FINIT;
}

static bxcan_err_t s_init_result = BXCAN_ETIMEOUT; /* until bxcan_init has run */

static bxcan_err_t bxcan_init_once(const uint32_t rx_ids[BXCAN_NFILTER_IDS])
{
    if (rx_ids == NULL)
        return BXCAN_EARG;
    for (unsigned k = 0; k < BXCAN_NFILTER_IDS; k++)
        if (rx_ids[k] > 0x7FFu)
            return BXCAN_EARG;
    bxcan_pins_and_clocks();
    CAN_MCR = (CAN_MCR & ~MCR_SLEEP) | MCR_INRQ;
    if (bxcan_wait_msr(MSR_INAK | MSR_SLAK, MSR_INAK) != BXCAN_OK)
        return BXCAN_ETIMEOUT;
    CAN_MCR = MCR_INRQ | MCR_ABOM | MCR_NART | MCR_TXFP;
    CAN_BTR = BXCAN_BTR;  /* normal mode: LBKM = SILM = 0 */
    CAN_IER = 0u;         /* polled: no CAN interrupt is enabled */
    bxcan_filter_list(rx_ids);
    CAN_MCR &= ~MCR_INRQ;
    return bxcan_wait_msr(MSR_INAK, 0u);
}

bxcan_err_t bxcan_init(const uint32_t rx_ids[BXCAN_NFILTER_IDS])
{
    s_init_result = bxcan_init_once(rx_ids);
    return s_init_result;
}

bxcan_err_t bxcan_init_result(void) { return s_init_result; }

bool bxcan_bus_off(void) { return (CAN_ESR & ESR_BOFF) != 0u; }

bxcan_err_t bxcan_send(const bxcan_frame_t *frame)
{
    if (frame == NULL || frame->id > 0x7FFu || frame->dlc > 8u)
        return BXCAN_EARG;
    if ((CAN_ESR & ESR_BOFF) != 0u)
        return BXCAN_EBUSOFF;
    const uint32_t tsr = CAN_TSR;
    if (((tsr >> TSR_TME_SHIFT) & 0x7u) == 0u)
        return BXCAN_EFULL;
    const uint32_t mb = (tsr >> TSR_CODE_SHIFT) & 0x3u;
    const uint8_t *d = frame->data;
    CAN_TDTR(mb) = frame->dlc;
    CAN_TDLR(mb) = (uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16) | ((uint32_t)d[3] << 24);
    CAN_TDHR(mb) = (uint32_t)d[4] | ((uint32_t)d[5] << 8) | ((uint32_t)d[6] << 16) | ((uint32_t)d[7] << 24);
    CAN_TIR(mb) = (frame->id << XIR_STID_SHIFT) | TIR_TXRQ; /* standard data frame, request */
    return BXCAN_OK;
}

bxcan_err_t bxcan_receive(bxcan_frame_t *frame, bool *overrun)
{
    if (frame == NULL || overrun == NULL)
        return BXCAN_EARG;
    const uint32_t rf0r = CAN_RF0R;
    *overrun = (rf0r & RF0R_FOVR0) != 0u;
    if (*overrun)
        CAN_RF0R = RF0R_FOVR0; /* rc_w1 */
    if ((rf0r & RF0R_FMP0_MASK) == 0u)
        return BXCAN_EEMPTY;
    const uint32_t lo = CAN_RDL0R, hi = CAN_RDH0R;
    frame->id = (CAN_RI0R >> XIR_STID_SHIFT) & 0x7FFu;
    frame->dlc = (uint8_t)(CAN_RDT0R & 0xFu);
    if (frame->dlc > 8u)
        frame->dlc = 8u; /* DLC 9..15 mean 8 bytes in classical CAN */
    for (unsigned k = 0; k < 4u; k++) {
        frame->data[k] = (uint8_t)(lo >> (8u * k));
        frame->data[4u + k] = (uint8_t)(hi >> (8u * k));
    }
    CAN_RF0R = RF0R_RFOM0; /* release the FIFO output mailbox */
    return BXCAN_OK;
}

void bxcan_send_exit_motor_mode(uint32_t drive_id)
{
    const bxcan_frame_t f = {drive_id, 8u, {0xFFu, 0xFFu, 0xFFu, 0xFFu, 0xFFu, 0xFFu, 0xFFu, 0xFDu}};
    (void)bxcan_send(&f);
}

void bxcan_error_counters(uint32_t *tec, uint32_t *rec)
{
    const uint32_t esr = CAN_ESR;
    if (tec != NULL)
        *tec = (esr >> 16) & 0xFFu;
    if (rec != NULL)
        *rec = (esr >> 24) & 0xFFu;
}
