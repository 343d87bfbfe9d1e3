/* fw_loop.c - the HAL-facing side of the firmware: one timed tick, the operator's commands, the one loop around them */
/* SPDX-License-Identifier: MIT */
#include "firmware/fw.h"

fw_err_t fw_tick(fw_t *fw)
{
    fw_err_t rc = FW_OK;
    uint64_t t0_us = hal_time_now_us();
    hal_sensors_t sn = {0}; /* all valid = false: a failed read becomes a sensor fault */
    if (hal_read_sensors(&sn) != HAL_OK) {
        hal_sensors_t none = {0};
        sn = none;
        rc = FW_EHAL;
    }
    q9_22_t tau_nm[HAL_NLEGS];
    (void)fw_step(fw, &sn, t0_us, tau_nm);
    bool want = fw_drives_wanted(fw);
    if (want != fw->drives_on) {
        if (hal_drives_enable(want) == HAL_OK) fw->drives_on = want;
        else rc = FW_EHAL; /* retried next tick */
    }
    if (want && fw->drives_on && hal_write_torques(tau_nm) != HAL_OK) rc = FW_EHAL;
    if (fw->tel.state == FW_STATE_FAULT && !fw->fault_reported) {
        hal_fault_t f = {.code = fw->tel.fault_code, .time_us = fw->tel.fault_time_us};
        hal_report_fault(&f);
        fw->fault_reported = true;
    }
    if (rc != FW_OK && fw->tel.hal_errors < UINT32_MAX) fw->tel.hal_errors++;
    uint64_t t1_us = hal_time_now_us();
    uint64_t dt_us = (t1_us > t0_us) ? t1_us - t0_us : 0u;
    fw_note_compute_us(fw, dt_us > UINT32_MAX ? UINT32_MAX : (uint32_t)dt_us);
    return rc;
}

/* The operator's command: hal.h's code to fw_command's (REENABLE: the backend has cleared its
 * own latches already), counted. */
static void operator_command(fw_t *fw, hal_cmd_t c)
{
    fw_err_t e = FW_ECMD;
    switch (c) {
    case HAL_CMD_WALK: e = fw_command(fw, FW_CMD_WALK); break;
    case HAL_CMD_STOP: e = fw_command(fw, FW_CMD_STOP); break;
    case HAL_CMD_REENABLE: e = fw_command(fw, FW_CMD_REENABLE); break;
    case HAL_CMD_NONE: return;
    }
    if (e == FW_OK) {
        if (fw->cmds_applied < UINT32_MAX) fw->cmds_applied++;
    } else if (fw->cmds_refused < UINT32_MAX) {
        fw->cmds_refused++;
    }
}

void fw_command_counts(const fw_t *fw, uint32_t *applied, uint32_t *refused)
{
    *applied = fw->cmds_applied;
    *refused = fw->cmds_refused;
}

hal_err_t fw_loop_once(fw_t *fw)
{
    const hal_err_t e = hal_wait_next_tick();
    if (e == HAL_ERR_STOP) return e;
    if (e == HAL_ERR_TIMEOUT) {
        fw_notify_missed_tick(fw);
    } else if (e != HAL_OK) {
        (void)hal_drives_enable(false);
        fw->drives_on = false;
        return e;
    }
    (void)fw_tick(fw);
    operator_command(fw, hal_take_command());
    return e;
}

fw_err_t fw_run(fw_t *fw)
{
    for (;;) { /* the control loop: ends only when the backend says stop */
        const hal_err_t e = fw_loop_once(fw);
        if (e == HAL_ERR_STOP) break;
        if (e != HAL_OK && e != HAL_ERR_TIMEOUT) return FW_EHAL;
    }
    (void)hal_drives_enable(false);
    fw->drives_on = false;
    return FW_OK;
}
