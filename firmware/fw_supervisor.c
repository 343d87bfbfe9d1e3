/* fw_supervisor.c - the supervisor's out-of-line checks: fall (own trig), torque limit (the per-tick ones are inline in fw_supervisor.h) */
/* SPDX-License-Identifier: MIT */
#include "fw_supervisor.h"

#include <stddef.h>

uint32_t fw_sup_check_fall(const fw_config_t *cfg, const q2_29_t q_rad[3])
{
    q1_30_t c = 0;
    fx_sincos_q2_29(q_rad[0], NULL, &c);
    return fw_sup_check_fall_cos(cfg, q_rad, c);
}

uint32_t fw_sup_check_torque(fw_t *fw, bool saturated)
{
    if (!saturated) {
        fw->sat_run_ticks = 0;
        return FW_FAULT_NONE;
    }
    if (fw->tel.saturated_ticks < UINT32_MAX) fw->tel.saturated_ticks++;
    if (fw->sat_run_ticks < UINT32_MAX) fw->sat_run_ticks++;
    return (fw->sat_run_ticks > fw->cfg.torque_limit_ticks) ? FW_FAULT_TORQUE_LIMIT : FW_FAULT_NONE;
}
