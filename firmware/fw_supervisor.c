/* fw_supervisor.c - the supervisor's out-of-line check: the fall check with its own trig (the per-tick checks are inline in fw_supervisor.h) */
/* SPDX-License-Identifier: MIT */
#include "firmware/fw_supervisor.h"

#include <stddef.h>

uint32_t fw_sup_check_fall(const fw_config_t *cfg, const q2_29_t q_rad[3])
{
    q1_30_t c = 0;
    fx_sincos_q2_29(q_rad[0], NULL, &c);
    return fw_sup_check_fall_cos(cfg, q_rad, c);
}
