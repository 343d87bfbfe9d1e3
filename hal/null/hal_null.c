/* hal_null.c - the null backend: every hal.h function exists and does nothing (HAL_ERR_UNSUPPORTED, no command) */
/* SPDX-License-Identifier: MIT */
#include "hal/hal.h"

/* Linking a program against this file proves it uses nothing beyond hal.h (tests/test_hal_null.c
 * links the firmware against it alone); it is also compiled in the no-float check (no floating
 * point anywhere in this file). */

hal_err_t hal_init(uint32_t tick_period_us)
{
    (void)tick_period_us;
    return HAL_ERR_UNSUPPORTED;
}

uint64_t hal_time_now_us(void) { return 0; }

hal_err_t hal_wait_next_tick(void) { return HAL_ERR_UNSUPPORTED; }

hal_err_t hal_read_sensors(hal_sensors_t *out)
{
    (void)out;
    return HAL_ERR_UNSUPPORTED;
}

hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS])
{
    (void)torque_nm;
    return HAL_ERR_UNSUPPORTED;
}

hal_err_t hal_drives_enable(bool enable)
{
    (void)enable;
    return HAL_ERR_UNSUPPORTED;
}

void hal_report_fault(const hal_fault_t *fault) { (void)fault; }

hal_cmd_t hal_take_command(void) { return HAL_CMD_NONE; }
