/* ctl_ctc.c - joint-space computed torque: the HZD law without the Coriolis/centrifugal term */
/* SPDX-License-Identifier: MIT */
#include "ctl.h"

/*
 * docs/controller.md, "Joint-space computed torque": the same desired trajectory, inertia
 * and gravity feed-forward plus PD, u = (Lg Lf h)^-1 (v - Lf^2 h |_{C dq = 0}). The bias
 * vector is G alone, obtained as model_fx_bias at dq = 0 (C(q, 0) 0 = 0, eq 4).
 */
ctl_err_t ctl_ctc(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    static const q5_26_t zero_rate[3] = {0, 0, 0};
    q9_22_t g_nm[3];
    if (model_fx_bias(model, q_rad, zero_rate, g_nm) != MODEL_FX_OK) { /* G(q), eq (5) */
        out->u_nm[0] = 0;
        out->u_nm[1] = 0;
        return CTL_ENUMERIC;
    }
    return ctl_linearise(gait, model, gains, q_rad, dq_rad_s, g_nm, out);
}
