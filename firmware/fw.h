/* fw.h - the firmware API: configuration, the pure control step, the timed loop, commands, telemetry */
/* SPDX-License-Identifier: MIT */
#ifndef FW_H
#define FW_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/hal.h"
#include "model/fx.h"
#include "model/model_fx.h"
#include "firmware/ctl.h"
#include "firmware/fw_estimator.h"
#include "firmware/fw_fault.h"
#include "firmware/gait.h"

/*
 * Everything is fixed point (no floating point anywhere in firmware/) and statically
 * sized inside fw_t: no allocation. Formats are those of model/fx.h. The manual of the
 * state machine, the faults and the estimator is docs/firmware.md; the control law is
 * docs/controller.md.
 */

/* Error codes (0 = OK, negative = cause, -1 unused). */
typedef enum {
    FW_OK = 0,
    FW_ENULL = -2,     /* a required pointer is NULL */
    FW_ETICK = -3,     /* tick_us outside [100, 100000] */
    FW_ECTL = -4,      /* controller is not FW_CTL_HZD or FW_CTL_CTC */
    FW_EGAIN = -5,     /* kp_per_s2 outside [0, 10000] or kd_per_s outside [0, 1000] */
    FW_EUMAX = -6,     /* u_max_nm outside (0, 500] */
    FW_EDEBOUNCE = -7, /* contact_debounce_ticks outside [1, 100] */
    FW_ELIMIT = -8,    /* a supervisor limit out of range (see fw_config_t) */
    FW_EGAIT = -9,     /* gait: degree outside [3, 6], theta1_minus <= theta1_plus, or
                          ds_dtheta1 not 1 / (theta1_minus - theta1_plus) within 0.1 % */
    FW_ESTATE = -10,   /* a command not valid in the current state */
    FW_ECMD = -11,     /* unknown command */
    FW_EHAL = -12,     /* a HAL call failed (fw_run: hal_wait_next_tick error) */
    FW_EMODEL = -13,   /* fw_set_model_params: parameters not physical or not consistent */
    FW_EGAITRANGE = -14 /* fw_init: Bezier points beyond the fast law's ranges (ctl.h: CTL_MID_SPAN) */
} fw_err_t;

typedef enum { FW_CTL_HZD = 0, FW_CTL_CTC = 1 } fw_ctl_t;

typedef struct {
    uint32_t tick_us;                /* control period, [100, 100000]; default 1000 */
    fw_ctl_t controller;             /* FW_CTL_HZD (default) or FW_CTL_CTC */
    q16_15_t kp_per_s2;              /* v = -Kp y - Kd dy; [0, 10000], default 100 */
    q16_15_t kd_per_s;               /* [0, 1000], default 20 */
    q9_22_t u_max_nm;                /* torque saturation, (0, 500], default 65 */
    uint32_t contact_debounce_ticks; /* [1, 100], default 2 */
    q1_30_t swap_phase_min;          /* a stance swap needs s >= this; (0, 1], default 0.75 */
    uint32_t torque_limit_ticks;     /* fault after more consecutive saturated ticks; [1, 1e6], 50 */
    uint32_t stale_limit_ticks;      /* fault when age_us > this * tick_us; [1, 1000], default 3 */
    q2_29_t pitch_limit_rad;         /* fall when |theta3| > this; (0, pi], default 1.0 */
    q1_30_t hip_height_min_ratio;    /* fall when cos(theta1) < this; (0, 1), default 0.5 */
} fw_config_t;

typedef enum {
    FW_STATE_INIT = 0,  /* drives disabled, zero torque; -> IDLE at the first healthy tick */
    FW_STATE_IDLE = 1,  /* drives enabled, zero torque; FW_CMD_WALK -> WALK */
    FW_STATE_WALK = 2,  /* the controller runs; FW_CMD_STOP -> IDLE */
    FW_STATE_FAULT = 3  /* drives disabled, zero torque, latched; FW_CMD_REENABLE -> INIT */
} fw_state_t;

typedef enum { FW_CMD_WALK = 0, FW_CMD_STOP = 1, FW_CMD_REENABLE = 2 } fw_cmd_t;

typedef struct {
    fw_state_t state;
    uint32_t fault_code;       /* FW_FAULT_*; the latched cause (NONE unless FAULT) */
    uint64_t fault_time_us;    /* now_us of the tick that latched it */
    uint32_t last_fault_code;  /* the most recent cause, kept across FW_CMD_REENABLE */
    /* stance_leg .. stance_swaps: the estimate, in fw_est_t's order (copied as one block);
     * y_rad, dy_rad_s in ctl_out_t's order (likewise) */
    int32_t stance_leg;        /* HAL_LEG_A or HAL_LEG_B */
    q2_29_t q_rad[3];          /* estimated (theta1, theta2, theta3) */
    q5_26_t dq_rad_s[3];
    q1_30_t s;                 /* phase, [0, 1] */
    uint32_t stance_swaps;
    q2_29_t y_rad[2];          /* outputs (torso, swing) */
    q5_26_t dy_rad_s[2];
    q9_22_t u_nm[2];           /* (u1 stance hip, u2 swing hip) after saturation */
    q5_26_t det_lglfh;         /* det Lg Lf h of the last controlled tick */
    uint32_t ticks;            /* fw_step calls */
    uint32_t saturated_ticks;  /* ticks with any |u_i| clipped at u_max */
    uint32_t overruns;         /* ticks whose compute time exceeded tick_us */
    uint32_t max_compute_us;   /* longest fw_tick compute time */
    uint32_t last_compute_us;
    uint32_t hal_errors;       /* failed hal_* calls in fw_tick */
} fw_telemetry_t;

/* The whole firmware instance (caller-owned, statically allocatable). Read it through
 * fw_get_telemetry(); the fields are private. */
typedef struct {
    fw_config_t cfg;
    gait_fx_t gait;
    model_fx_params_t model;
    ctl_gains_t gains;
    ctl_prep_t prep;       /* gait, model, gains as the per-tick law wants them (fw_init) */
    fw_est_t est;
    fw_telemetry_t tel;
    uint64_t last_now_us;
    bool have_last_now;
    bool missed_tick;      /* set by fw_notify_missed_tick, consumed by fw_step */
    bool fault_reported;   /* hal_report_fault already called for the latched fault */
    bool drives_on;        /* what fw_tick last told the HAL */
    uint32_t sat_run_ticks; /* consecutive saturated ticks */
    /* cfg's limits in the form the per-tick checks compare against (fw_init; cfg is
     * written nowhere else): */
    uint32_t stale_limit_us; /* stale_limit_ticks * tick_us, saturated at UINT32_MAX */
    uint32_t step_limit_us;  /* floor(3 tick_us / 2): a longer time stamp step is a deadline miss */
    int64_t swap_theta1_min; /* the least theta1 with phase >= swap_phase_min (fw_est_swap_theta1_min) */
    uint32_t cmds_applied;   /* operator commands (hal_take_command) fw_command took */
    uint32_t cmds_refused;   /* and refused (not valid in the state then: not queued, sent again) */
} fw_t;

/* The defaults listed in fw_config_t. */
fw_config_t fw_config_default(void);

/* Check cfg (codes FW_ETICK .. FW_ELIMIT) and the gait (FW_EGAIT). FW_ENULL. */
fw_err_t fw_config_validate(const fw_config_t *cfg);
fw_err_t fw_gait_validate(const gait_fx_t *gait);

/* Validate and copy cfg and gait into fw (model parameters: MODEL_FX_PARAMS_DEFAULT),
 * state INIT, counters zero. FW_EGAITRANGE when the gait's Bezier points lie beyond the
 * fast law's ranges (ctl_prepare_hzd / _ctc: ctl.h, CTL_MID_SPAN). On error fw is left in state FAULT
 * with no cause. */
fw_err_t fw_init(fw_t *fw, const fw_config_t *cfg, const gait_fx_t *gait);

/* Replace the model parameters (default MODEL_FX_PARAMS_DEFAULT; e.g. another g, made on
 * the host by model_fx_params_from). Checked: every inertia and gravity term > 0, det D > 0
 * in its worst configuration (p0 > p12 + p13), inv_d22, inv_d33, r12, r13 consistent with
 * d22, d33, d12c, d13c within 0.1 %, and every constant inside the fast law's formats
 * (ctl_prepare_hzd / _ctc, ctl.h). FW_ENULL, FW_EMODEL, FW_ESTATE while WALK (never
 * mid-walk); nothing changes on an error. */
fw_err_t fw_set_model_params(fw_t *fw, const model_fx_params_t *params);

/* The check fw_set_model_params refused parameters on (FW_MCHK_OK: none). */
typedef enum {
    FW_MCHK_OK = 0,
    FW_MCHK_NULL,     /* fw or params NULL (FW_ENULL) */
    FW_MCHK_STATE,    /* the firmware is in WALK (FW_ESTATE) */
    FW_MCHK_INERTIA,  /* d11, d12c, d13c, d22 or d33 <= 0 */
    FW_MCHK_GRAVITY,  /* g1c, g2c or g3c <= 0 */
    FW_MCHK_DET,      /* p0, p12 or p13 <= 0, or p0 <= p12 + p13 (det D not > 0 at c12 = c13 = 1) */
    FW_MCHK_CONSIST,  /* inv_d22, inv_d33, r12 or r13 not consistent with d22, d33, d12c, d13c (0.1 %) */
    FW_MCHK_G_RANGE,  /* g1c, g2c or g3c above CTL_G_MAX (the fast law's G x 4 in 32 bits, ctl.h) */
    FW_MCHK_LAW       /* another constant beyond the fast law's formats (ctl_prepare, ctl.h) */
} fw_model_check_t;

/* fw_set_model_params, and *failed (NULL allowed) = the check that refused (FW_MCHK_OK on
 * FW_OK). The same checks in the same order; host tools use it to say which limit was hit. */
fw_err_t fw_set_model_params_check(fw_t *fw, const model_fx_params_t *params, fw_model_check_t *failed);
/* Text for a check ("the gravity terms g1c, g2c, g3c must be > 0", ...; never NULL). */
const char *fw_model_check_text(fw_model_check_t c);

/*
 * One control step: sensors in, torques out (N m, indexed by HAL_LEG_*). Pure and
 * deterministic: uses only its arguments and fw, never calls the HAL (so recorded
 * sensor traces can be replayed through it). now_us is the tick's time stamp. Returns
 * the state after the step; the drives must be enabled exactly when it is IDLE or WALK
 * (fw_drives_wanted). torque_nm is zero unless WALK. Constant time, never blocks.
 */
fw_state_t fw_step(fw_t *fw, const hal_sensors_t *sensors, uint64_t now_us, q9_22_t torque_nm[HAL_NLEGS]);

/* True in IDLE and WALK. */
bool fw_drives_wanted(const fw_t *fw);

/* Tell the next fw_step that the tick came late (hal_wait_next_tick: HAL_ERR_TIMEOUT). */
void fw_notify_missed_tick(fw_t *fw);

/* Record one tick's compute time (counts an overrun when > tick_us). */
void fw_note_compute_us(fw_t *fw, uint32_t compute_us);

/* FW_CMD_WALK: IDLE -> WALK; FW_CMD_STOP: WALK -> IDLE; FW_CMD_REENABLE: FAULT -> INIT.
 * FW_ESTATE when not valid in the current state (nothing changes), FW_ECMD, FW_ENULL. */
fw_err_t fw_command(fw_t *fw, fw_cmd_t cmd);

/* Copy of the telemetry. */
void fw_get_telemetry(const fw_t *fw, fw_telemetry_t *out);

/* Text for a state, a fault code, an error code (never NULL). */
const char *fw_state_name(fw_state_t s);
const char *fw_fault_name(uint32_t code);
const char *fw_strerror(fw_err_t e);

/*
 * The HAL-facing tick (fw_loop.c): hal_read_sensors, fw_step, then hal_drives_enable on
 * a change, hal_write_torques while enabled, hal_report_fault once per latched fault;
 * the compute time (hal_time_now_us before and after) is recorded. Returns FW_OK or
 * FW_EHAL when a HAL call failed (counted in hal_errors; a failed read is a sensor fault).
 */
fw_err_t fw_tick(fw_t *fw);

/* One pass of the loop every program runs: hal_wait_next_tick, then fw_tick and the newest
 * operator command (hal_take_command: WALK, STOP, REENABLE to fw_command; counted as applied or
 * refused, fw_command_counts) unless the wait said stop or failed. HAL_ERR_TIMEOUT is a missed
 * deadline (noted, a fault) and the tick still runs; on another wait error the drives are
 * turned off. Returns the wait's result. */
hal_err_t fw_loop_once(fw_t *fw);

/* The operator commands fw_loop_once has passed to fw_command since fw_init: taken, refused. */
void fw_command_counts(const fw_t *fw, uint32_t *applied, uint32_t *refused);

/* Loop: fw_loop_once, forever. Returns FW_OK on HAL_ERR_STOP, FW_EHAL on another wait
 * error; the drives are off when it returns. hal_init() is the caller's. */
fw_err_t fw_run(fw_t *fw);

#endif /* FW_H */
