/* wdt_test.c - MCU image (MPS2 AN385, Cortex-M3): the watchdog stays quiet while the loop runs and trips when it stops coming round */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/semihost.h"

/*
 * hal_init at 1 kHz, the watchdog at WDT_TEST_TIMEOUT_US; 30 ticks through hal_wait_next_tick
 * (each kicks it): no trip. Then the loop "hangs": a busy wait that never calls
 * hal_wait_next_tick, printing a mark each millisecond after the last kick. The watchdog's
 * NMI must come during the millisecond after the timeout: the fault handler turns the drives
 * off and exits 102 naming the watchdog, so the last mark printed is "hang 4 ms" (tests/
 * check_mcu_hal.sh). Exit 1: no trip within 20 ms.
 */
#define WDT_TEST_TIMEOUT_US 5000u

int main(void)
{
    if (hal_init(1000u) != HAL_OK)
        return 2;
    hal_mcu_watchdog_start(WDT_TEST_TIMEOUT_US);
    for (unsigned k = 0; k < 30u; k++)
        if (hal_wait_next_tick() != HAL_OK)
            return 2;
    const uint64_t kicked_us = hal_time_now_us();
    semihost_puts("wdt: 30 ticks kicked, no trip; the loop stops now\n");
    uint32_t mark = 0;
    for (uint32_t i = 0; i < 100000000u; i++) {
        const uint64_t dt = hal_time_now_us() - kicked_us;
        if (dt >= 20000u)
            break;
        if (dt >= (uint64_t)(mark + 1u) * 1000u) {
            mark++;
            semihost_puts("wdt: hang ");
            semihost_put_u32(mark);
            semihost_puts(" ms\n");
        }
    }
    semihost_puts("wdt: FAIL: no watchdog trip within 20 ms\n");
    return 1;
}
