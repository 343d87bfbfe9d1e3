/* hal_mcu.c - the MCU backend of hal.h: control tick (mcu_tick.h: SysTick or CLINT), time, faults; sensors and torques through the image's link (mcu_link.h) */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/hal_mcu.h"

#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_link.h"
#include "hal/mcu/mcu_regs.h"
#include "hal/mcu/mcu_tick.h"
#include "hal/mcu/semihost.h"

static volatile uint32_t s_ticks;  /* written by hal_mcu_on_tick (the timer interrupt) only */
static uint32_t s_seen;            /* tick count at the last hal_wait_next_tick return */
static uint32_t s_missed;          /* ticks that came before hal_wait_next_tick was called */
static uint32_t s_tick_limit;      /* 0 = unlimited */
static uint32_t s_period_us;
static uint64_t s_last_now_us;     /* for the never-decreasing guarantee */
static bool s_started;
static bool s_wdt_on;
static uint32_t s_faults;
static hal_fault_t s_last_fault;

void hal_mcu_on_tick(void)
{
    s_ticks = s_ticks + 1u;
}

/* the instant tick n began: the link's clock (mcu_link.h) */
static uint64_t tick_us(uint32_t n) { return (uint64_t)n * s_period_us; }

hal_err_t hal_init(uint32_t tick_period_us)
{
    if (tick_period_us < 100u || tick_period_us > 100000u || !mcu_tick_period_ok(tick_period_us))
        return HAL_ERR_ARG;
    mcu_irq_disable();
    s_period_us = tick_period_us;
    s_ticks = 0u;
    s_seen = 0u;
    s_missed = 0u;
    s_last_now_us = 0u;
    const hal_err_t link = mcu_link_init(tick_period_us);
    mcu_tick_start(tick_period_us);
    s_started = true;
    mcu_irq_enable();
    return link;
}

/* Ticks and the timer's phase read as one consistent pair. A tick whose interrupt is still
 * pending (called with interrupts masked) is counted from the pending flag. */
uint64_t hal_time_now_us(void)
{
    if (!s_started)
        return 0u;
    uint32_t t, in_tick_us;
    bool pend;
    unsigned tries = 0;
    do {
        t = s_ticks;
        in_tick_us = mcu_tick_phase_us(&pend);
    } while (t != s_ticks && ++tries < 4u);
    uint64_t now = (uint64_t)t * s_period_us + in_tick_us;
    if (pend && in_tick_us < s_period_us / 2u)
        now += s_period_us; /* wrapped, interrupt not yet taken */
    if (now < s_last_now_us)
        now = s_last_now_us;
    s_last_now_us = now;
    return now;
}

hal_err_t hal_wait_next_tick(void)
{
    if (!s_started)
        return HAL_ERR_STATE;
    if (s_tick_limit != 0u && s_seen >= s_tick_limit)
        return HAL_ERR_STOP;
    hal_err_t rc = HAL_OK;
    const uint32_t began = s_seen; /* the tick whose frames the link takes in below */
    mcu_link_before_wait();
    if (s_ticks != s_seen) {
        rc = HAL_ERR_TIMEOUT; /* the tick came while the previous step still ran */
        s_missed += s_ticks - s_seen;
    } else {
        /* masked check-then-sleep: an interrupt between the test and wfi still wakes it */
        unsigned guard = 0;
        mcu_irq_disable();
        while (s_ticks == s_seen && ++guard < 1000000u) {
            mcu_wfi();        /* wakes on the pending tick even while masked */
            mcu_irq_enable(); /* let the handler run, then test again masked */
            mcu_dsb_isb();
            mcu_irq_disable();
        }
        mcu_irq_enable();
    }
    s_seen = s_ticks;
    if (s_wdt_on)
        mcu_board_wdt_kick(); /* the loop came round: from here, not from the tick interrupt */
    mcu_link_after_tick(tick_us(began), tick_us(s_seen));
    return rc;
}

hal_err_t hal_read_sensors(hal_sensors_t *out)
{
    if (out == 0)
        return HAL_ERR_ARG;
    mcu_link_sensors(tick_us(s_seen), out);
    return HAL_OK;
}

hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (torque_nm == 0)
        return HAL_ERR_ARG;
    return mcu_link_write(torque_nm);
}

hal_err_t hal_drives_enable(bool enable)
{
    return mcu_link_enable(enable, tick_us(s_seen));
}

hal_cmd_t hal_take_command(void)
{
    return mcu_link_take_command();
}

void hal_report_fault(const hal_fault_t *fault)
{
    if (fault == 0)
        return;
    s_faults++;
    s_last_fault = *fault;
}

void hal_mcu_watchdog_start(uint32_t timeout_us)
{
    mcu_board_wdt_start(timeout_us);
    s_wdt_on = true;
}

void hal_mcu_set_tick_limit(uint32_t ticks)
{
    s_tick_limit = ticks;
}

uint32_t hal_mcu_ticks(void)
{
    return s_ticks;
}

uint32_t hal_mcu_missed_ticks(void)
{
    return s_missed;
}

uint32_t hal_mcu_fault_count(void)
{
    (void)s_last_fault;
    return s_faults;
}
