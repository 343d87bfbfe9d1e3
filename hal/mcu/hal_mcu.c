/* hal_mcu.c - the MCU backend of hal.h: control tick (mcu_tick.h: SysTick or CLINT), time, sensor snapshot, torque latch, faults */
/* SPDX-License-Identifier: MIT */
#include "hal_mcu.h"

#include "mcu_board.h"
#include "mcu_regs.h"
#include "mcu_tick.h"
#include "semihost.h"

static volatile uint32_t s_ticks;  /* written by hal_mcu_on_tick (the timer interrupt) only */
static uint32_t s_seen;            /* tick count at the last hal_wait_next_tick return */
static uint32_t s_missed;          /* ticks that came before hal_wait_next_tick was called */
static uint32_t s_tick_limit;      /* 0 = unlimited */
static uint32_t s_period_us;
static uint64_t s_last_now_us;     /* for the never-decreasing guarantee */
static bool s_started;
static bool s_enabled;
static bool s_have_sensors;
static hal_sensors_t s_sensors;
static q9_22_t s_torque_nm[HAL_NLEGS];
static uint32_t s_faults;
static hal_fault_t s_last_fault;

void hal_mcu_on_tick(void)
{
    s_ticks = s_ticks + 1u;
}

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
    s_enabled = false;
    s_torque_nm[HAL_LEG_A] = 0;
    s_torque_nm[HAL_LEG_B] = 0;
    mcu_tick_start(tick_period_us);
    s_started = true;
    mcu_irq_enable();
    return HAL_OK;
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
    return rc;
}

hal_err_t hal_read_sensors(hal_sensors_t *out)
{
    if (out == 0)
        return HAL_ERR_ARG;
    if (s_have_sensors) {
        *out = s_sensors;
        return HAL_OK;
    }
    const hal_channel_t none = {0, 0, 0u, false};
    out->hip[HAL_LEG_A] = none;
    out->hip[HAL_LEG_B] = none;
    out->imu_pitch = none;
    out->foot_contact[HAL_LEG_A] = false;
    out->foot_contact[HAL_LEG_B] = false;
    out->contact_valid = false;
    out->drive_fault[HAL_LEG_A] = 0u;
    out->drive_fault[HAL_LEG_B] = 0u;
    return HAL_OK;
}

hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (torque_nm == 0)
        return HAL_ERR_ARG;
    if (!s_enabled)
        return HAL_ERR_STATE;
    s_torque_nm[HAL_LEG_A] = torque_nm[HAL_LEG_A];
    s_torque_nm[HAL_LEG_B] = torque_nm[HAL_LEG_B];
    return HAL_OK;
}

hal_err_t hal_drives_enable(bool enable)
{
    s_enabled = enable;
    if (!enable) {
        s_torque_nm[HAL_LEG_A] = 0;
        s_torque_nm[HAL_LEG_B] = 0;
        mcu_board_drives_off();
    }
    return HAL_OK;
}

void hal_report_fault(const hal_fault_t *fault)
{
    if (fault == 0)
        return;
    s_faults++;
    s_last_fault = *fault;
}

void hal_mcu_set_sensors(const hal_sensors_t *sensors)
{
    if (sensors == 0)
        return;
    s_sensors = *sensors;
    s_have_sensors = true;
}

#ifdef MCU_EMULATED
void hal_mcu_stub_sensors(void)
{
    const q2_29_t th1 = -FX_Q2_29(0.39269908169872414), th2 = FX_Q2_29(0.39269908169872414);
    const q2_29_t th3 = FX_Q2_29(0.49647);
    const hal_sensors_t sn = {
        .hip = {{th3 - th1, 0, 0u, true}, {th3 - th2, 0, 0u, true}},
        .imu_pitch = {th3, 0, 0u, true},
        .foot_contact = {true, true},
        .contact_valid = true,
        .drive_fault = {0u, 0u},
    };
    hal_mcu_set_sensors(&sn);
}
#endif

void hal_mcu_get_torques(q9_22_t torque_nm[HAL_NLEGS])
{
    torque_nm[HAL_LEG_A] = s_torque_nm[HAL_LEG_A];
    torque_nm[HAL_LEG_B] = s_torque_nm[HAL_LEG_B];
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
