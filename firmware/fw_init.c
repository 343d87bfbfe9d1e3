/* fw_init.c - the firmware's set-up: default and validated configuration, the gait's check, fw_init, new model parameters */
/* SPDX-License-Identifier: MIT */
#include "firmware/fw.h"

#include <stddef.h>

/* Run once at start-up (and on new model parameters), not per tick: the MCU builds compile
 * this file for size (linker/mcu.mk). */

fw_config_t fw_config_default(void)
{
    fw_config_t c = {
        .tick_us = 1000u,
        .controller = FW_CTL_HZD,
        .kp_per_s2 = FX_Q16_15(100.0),
        .kd_per_s = FX_Q16_15(20.0),
        .u_max_nm = FX_Q9_22(65.0),
        .contact_debounce_ticks = 2u,
        .swap_phase_min = FX_Q1_30(0.75),
        .torque_limit_ticks = 50u,
        .stale_limit_ticks = 3u,
        .pitch_limit_rad = FX_Q2_29(1.0),
        .hip_height_min_ratio = FX_Q1_30(0.5),
    };
    return c;
}

fw_err_t fw_config_validate(const fw_config_t *c)
{
    if (c == NULL) return FW_ENULL;
    if (c->tick_us < 100u || c->tick_us > 100000u) return FW_ETICK;
    if (c->controller != FW_CTL_HZD && c->controller != FW_CTL_CTC) return FW_ECTL;
    if (c->kp_per_s2 < 0 || c->kp_per_s2 > FX_Q16_15(10000.0)) return FW_EGAIN;
    if (c->kd_per_s < 0 || c->kd_per_s > FX_Q16_15(1000.0)) return FW_EGAIN;
    if (c->u_max_nm <= 0 || c->u_max_nm > FX_Q9_22(500.0)) return FW_EUMAX;
    if (c->contact_debounce_ticks < 1u || c->contact_debounce_ticks > 100u) return FW_EDEBOUNCE;
    if (c->swap_phase_min <= 0 || c->swap_phase_min > FX_ONE_Q1_30) return FW_ELIMIT;
    if (c->torque_limit_ticks < 1u || c->torque_limit_ticks > 1000000u) return FW_ELIMIT;
    if (c->stale_limit_ticks < 1u || c->stale_limit_ticks > 1000u) return FW_ELIMIT;
    if (c->pitch_limit_rad <= 0 || c->pitch_limit_rad > FX_PI_Q2_29) return FW_ELIMIT;
    if (c->hip_height_min_ratio <= 0 || c->hip_height_min_ratio >= FX_ONE_Q1_30) return FW_ELIMIT;
    return FW_OK;
}

fw_err_t fw_gait_validate(const gait_fx_t *g)
{
    if (g == NULL) return FW_ENULL;
    if (g->degree < 3 || g->degree > GAIT_MAX_DEGREE) return FW_EGAIT;
    if (g->theta1_minus_rad <= g->theta1_plus_rad) return FW_EGAIT;
    /* ds_dtheta1 * (theta1_minus - theta1_plus) = 1 within 0.1 %: Q5.26 * Q2.29 = 55 bits */
    int64_t span = (int64_t)g->theta1_minus_rad - (int64_t)g->theta1_plus_rad;
    int64_t one = ctl_round_shift64(span * (int64_t)g->ds_dtheta1_per_rad, 25u); /* Q1.30 */
    int64_t tol = (int64_t)FX_Q1_30(0.001);
    if (one < (int64_t)FX_ONE_Q1_30 - tol || one > (int64_t)FX_ONE_Q1_30 + tol) return FW_EGAIT;
    return FW_OK;
}

/* the law's constants for the configured controller (ctl_law_fast runs what is prepared) */
static void prepare_law(fw_t *fw)
{
    if (fw->cfg.controller == FW_CTL_CTC)
        ctl_prepare_ctc(&fw->gait, &fw->model, &fw->gains, &fw->prep);
    else
        ctl_prepare_hzd(&fw->gait, &fw->model, &fw->gains, &fw->prep);
}

fw_err_t fw_init(fw_t *fw, const fw_config_t *cfg, const gait_fx_t *gait)
{
    if (fw == NULL) return FW_ENULL;
    fw_telemetry_t zero_tel = {0};
    fw->tel = zero_tel;
    fw->tel.state = FW_STATE_FAULT; /* until validated */
    fw_err_t e = fw_config_validate(cfg);
    if (e == FW_OK) e = fw_gait_validate(gait);
    if (e != FW_OK) return e;
    fw->cfg = *cfg;
    fw->gait = *gait;
    fw->model = MODEL_FX_PARAMS_DEFAULT;
    fw->gains.kp_per_s2 = cfg->kp_per_s2;
    fw->gains.kd_per_s = cfg->kd_per_s;
    prepare_law(fw);
    if (fw->prep.bad) return FW_EGAITRANGE; /* beyond the fast law's ranges (ctl.h: CTL_MID_SPAN) */
    fw_est_init(&fw->est, HAL_LEG_A);
    fw->last_now_us = 0;
    fw->have_last_now = false;
    fw->missed_tick = false;
    fw->fault_reported = true; /* nothing to report */
    fw->drives_on = false;
    fw->sat_run_ticks = 0;
    fw->cmds_applied = 0;
    fw->cmds_refused = 0;
    /* the per-tick limits (fw_supervisor.h says why each gives the same decisions) */
    const uint64_t stale_us = (uint64_t)cfg->stale_limit_ticks * (uint64_t)cfg->tick_us;
    fw->stale_limit_us = stale_us > UINT32_MAX ? UINT32_MAX : (uint32_t)stale_us;
    fw->step_limit_us = (uint32_t)((3u * (uint64_t)cfg->tick_us) / 2u);
    fw->swap_theta1_min = fw_est_swap_theta1_min(&fw->gait, cfg->swap_phase_min);
    fw->tel.state = FW_STATE_INIT;
    fw->tel.stance_leg = HAL_LEG_A;
    return FW_OK;
}

/* a * b (formats fa, fb) against c (format fc) within 0.1 % of c; c > 0. */
static bool product_matches(int32_t a, unsigned fa, int32_t b, unsigned fb, int32_t c, unsigned fc)
{
    int64_t ab = ctl_round_shift64((int64_t)a * (int64_t)b, fa + fb - fc); /* |a b| < 2^62 */
    int64_t d = ab - (int64_t)c;
    return (d < 0 ? -d : d) * 1000 <= (int64_t)c;
}

/* *failed = c (when failed is not NULL); returns e */
static fw_err_t refuse(fw_model_check_t *failed, fw_model_check_t c, fw_err_t e)
{
    if (failed != NULL) *failed = c;
    return e;
}

fw_err_t fw_set_model_params_check(fw_t *fw, const model_fx_params_t *m, fw_model_check_t *failed)
{
    if (fw == NULL || m == NULL) return refuse(failed, FW_MCHK_NULL, FW_ENULL);
    if (fw->tel.state == FW_STATE_WALK) return refuse(failed, FW_MCHK_STATE, FW_ESTATE);
    if (m->d11 <= 0 || m->d12c <= 0 || m->d13c <= 0 || m->d22 <= 0 || m->d33 <= 0)
        return refuse(failed, FW_MCHK_INERTIA, FW_EMODEL);
    if (m->g1c <= 0 || m->g2c <= 0 || m->g3c <= 0) return refuse(failed, FW_MCHK_GRAVITY, FW_EMODEL);
    if (m->p0 <= 0 || m->p12 <= 0 || m->p13 <= 0 || (int64_t)m->p0 <= (int64_t)m->p12 + (int64_t)m->p13)
        return refuse(failed, FW_MCHK_DET, FW_EMODEL); /* det D = p0 - p12 c12^2 - p13 c13^2 > 0 at c12 = c13 = 1 */
    if (!product_matches(m->inv_d22, 27u, m->d22, 25u, FX_ONE_Q1_30, 30u) ||
        !product_matches(m->inv_d33, 27u, m->d33, 25u, FX_ONE_Q1_30, 30u) ||
        !product_matches(m->r12, 27u, m->d22, 25u, m->d12c, 25u) ||
        !product_matches(m->r13, 27u, m->d33, 25u, m->d13c, 25u))
        return refuse(failed, FW_MCHK_CONSIST, FW_EMODEL);
    const model_fx_params_t old = fw->model;
    fw->model = *m;
    prepare_law(fw); /* the law's constants come from the model */
    if (fw->prep.bad) { /* a constant beyond the fast law's formats (ctl.h): keep the old model */
        fw->model = old;
        prepare_law(fw);
        /* which of ctl_prepare's limits: its gravity bound, else another of its formats */
        const bool g_big = m->g1c > CTL_G_MAX || m->g2c > CTL_G_MAX || m->g3c > CTL_G_MAX;
        return refuse(failed, g_big ? FW_MCHK_G_RANGE : FW_MCHK_LAW, FW_EMODEL);
    }
    return refuse(failed, FW_MCHK_OK, FW_OK);
}

fw_err_t fw_set_model_params(fw_t *fw, const model_fx_params_t *m) { return fw_set_model_params_check(fw, m, NULL); }

const char *fw_model_check_text(fw_model_check_t c)
{
    switch (c) {
    case FW_MCHK_OK: return "accepted";
    case FW_MCHK_NULL: return "a NULL argument";
    case FW_MCHK_STATE: return "not while walking (state WALK)";
    case FW_MCHK_INERTIA: return "the inertia constants d11, d12c, d13c, d22, d33 must be > 0";
    case FW_MCHK_GRAVITY: return "the gravity terms g1c, g2c, g3c must be > 0";
    case FW_MCHK_DET: return "det D must be > 0 in its worst configuration: p0 > p12 + p13 (and each > 0)";
    case FW_MCHK_CONSIST:
        return "inv_d22, inv_d33, r12, r13 must match 1/d22, 1/d33, d12c/d22, d13c/d33 within 0.1 %";
    case FW_MCHK_G_RANGE:
        return "the gravity terms g1c, g2c, g3c must stay at or below CTL_G_MAX = 511.999999 N m (the fast law's "
               "G x 4 in 32 bits)";
    case FW_MCHK_LAW: return "a constant lies beyond the fast law's formats (ctl_prepare, firmware/ctl.h)";
    }
    return "unknown check";
}
