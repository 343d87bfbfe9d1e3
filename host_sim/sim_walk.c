/* sim_walk.c - the closed loop of biped-sim: the fixed-point firmware (fw_tick) on the lockstep sim HAL, start-up, injection */
/* SPDX-License-Identifier: MIT */
#include "host_sim/sim_walk.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "firmware/gaits.h"
#include "model/model_fx.h"

const char SIM_INJECT_KINDS[] = "imu-invalid imu-stale hip-a-invalid hip-a-stale hip-b-invalid hip-b-stale "
                                "contact-invalid contact-stale drive-a drive-b deadline";

void sim_walk_cfg_default(sim_walk_cfg_t *c)
{
    memset(c, 0, sizeof *c);
    hal_sim_config_default(&c->sim);
    c->tick_us = 1000u;
    c->sim.tick_sync = HAL_SIM_TICK_CONTACT; /* biped-sim's default: the period-one orbit (docs/walking.md) */
    c->fw = fw_config_default();
    c->gait = GAIT_DEFAULT;
    c->fw_model = c->sim.plant.model;
}

typedef struct {
    const char *name;
    sim_inj_kind_t kind;
    hal_sim_channel_t ch;
    hal_sim_sensor_fault_t mode;
    int leg;
} inj_name_t;

static const inj_name_t INJ_NAMES[] = {
    {"imu-invalid", SIM_INJ_SENSOR, HAL_SIM_CH_IMU, HAL_SIM_SENSOR_INVALID, 0},
    {"imu-stale", SIM_INJ_SENSOR, HAL_SIM_CH_IMU, HAL_SIM_SENSOR_STALE, 0},
    {"hip-a-invalid", SIM_INJ_SENSOR, HAL_SIM_CH_HIP_A, HAL_SIM_SENSOR_INVALID, 0},
    {"hip-a-stale", SIM_INJ_SENSOR, HAL_SIM_CH_HIP_A, HAL_SIM_SENSOR_STALE, 0},
    {"hip-b-invalid", SIM_INJ_SENSOR, HAL_SIM_CH_HIP_B, HAL_SIM_SENSOR_INVALID, 0},
    {"hip-b-stale", SIM_INJ_SENSOR, HAL_SIM_CH_HIP_B, HAL_SIM_SENSOR_STALE, 0},
    {"contact-invalid", SIM_INJ_SENSOR, HAL_SIM_CH_CONTACT, HAL_SIM_SENSOR_INVALID, 0},
    {"contact-stale", SIM_INJ_SENSOR, HAL_SIM_CH_CONTACT, HAL_SIM_SENSOR_STALE, 0},
    {"drive-a", SIM_INJ_DRIVE, HAL_SIM_CH_HIP_A, HAL_SIM_SENSOR_OK, HAL_LEG_A},
    {"drive-b", SIM_INJ_DRIVE, HAL_SIM_CH_HIP_A, HAL_SIM_SENSOR_OK, HAL_LEG_B},
    {"deadline", SIM_INJ_DEADLINE, HAL_SIM_CH_HIP_A, HAL_SIM_SENSOR_OK, 0},
};

int sim_inject_parse(const char *text, sim_inject_t *out)
{
    if (text == NULL) return -1;
    const char *at = strchr(text, '@');
    if (at == NULL || at[1] == '\0') return -1;
    size_t n = (size_t)(at - text);
    for (size_t i = 0; i < sizeof INJ_NAMES / sizeof INJ_NAMES[0]; i++) {
        const inj_name_t *k = &INJ_NAMES[i];
        if (strlen(k->name) != n || strncmp(k->name, text, n) != 0) continue;
        unsigned long long t = 0;
        const char *p = at + 1;
        for (int d = 0; *p != '\0'; p++, d++) {
            if (*p < '0' || *p > '9' || d >= 12) return -1;
            t = t * 10u + (unsigned long long)(*p - '0');
        }
        if (t == 0) return -1; /* tick 0 is the start-up */
        out->kind = k->kind, out->ch = k->ch, out->mode = k->mode, out->leg = k->leg, out->tick = t;
        return 0;
    }
    return -1;
}

static int inject(const sim_inject_t *in)
{
    hal_err_t e = HAL_ERR_ARG;
    switch (in->kind) {
    case SIM_INJ_SENSOR: e = hal_sim_inject_sensor(in->ch, in->mode, in->tick); break;
    case SIM_INJ_DRIVE: e = hal_sim_inject_drive_fault(in->leg, SIM_INJ_DRIVE_CODE, in->tick); break;
    case SIM_INJ_DEADLINE: e = hal_sim_inject_missed_deadline(in->tick, 2u); break;
    }
    return e == HAL_OK ? 0 : -1;
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The wall-clock time of the firmware's part of a pass (fw_tick, the command), and the step
 * at which a fault latched. */
static void note_pass(sim_walk_t *w, bool was_fault, double dt)
{
    fw_telemetry_t t;
    w->fw_wall_sum_s += dt;
    if (dt > w->fw_wall_max_s) w->fw_wall_max_s = dt;
    w->ticks++;
    fw_get_telemetry(&w->fw, &t);
    if (t.state == FW_STATE_FAULT && !was_fault) w->fault_step = plant_impact_count(hal_sim_plant()) + 1u;
}

static bool in_fault(const sim_walk_t *w)
{
    fw_telemetry_t t;
    fw_get_telemetry(&w->fw, &t);
    return t.state == FW_STATE_FAULT;
}

/* Tick 0 (no wait: the state at t = 0 is the start). */
static void timed_tick(sim_walk_t *w)
{
    const bool was_fault = in_fault(w);
    const double t0 = wall_s();
    (void)fw_tick(&w->fw);
    note_pass(w, was_fault, wall_s() - t0);
}

/* The firmware's model parameters from p: the host conversion, then fw_set_model_params.
 * 0, or -1 with the limit hit in err. */
static int set_model(fw_t *fw, const model_params_t *p, char *err, size_t errlen)
{
    model_fx_params_t mp;
    char why[200];
    if (model_fx_params_explain(p, &mp, why, sizeof why) != MODEL_FX_OK) {
        snprintf(err, errlen, "the model parameters cannot be represented in the firmware's formats: %s", why);
        return -1;
    }
    fw_model_check_t c = FW_MCHK_OK;
    fw_err_t fe = fw_set_model_params_check(fw, &mp, &c);
    if (fe != FW_OK) {
        snprintf(err, errlen, "fw_set_model_params refused the model parameters: %s", fw_model_check_text(c));
        return -1;
    }
    return 0;
}

int sim_walk_model_check(const model_params_t *p, const fw_config_t *cfg, const gait_fx_t *gait, char *why,
                         size_t whylen)
{
    static fw_t fw; /* large; host only, one caller at a time */
    fw_err_t fe = fw_init(&fw, cfg, gait);
    if (fe != FW_OK) {
        snprintf(why, whylen, "fw_init: %s", fw_strerror(fe));
        return -1;
    }
    return set_model(&fw, p, why, whylen);
}

static int model_accept(const model_params_t *p, void *ctx)
{
    const sim_walk_cfg_t *c = ctx;
    char why[300];
    return sim_walk_model_check(p, &c->fw, &c->gait, why, sizeof why) == 0;
}

int sim_walk_model_range(const sim_walk_cfg_t *cfg, const model_params_t *p, model_param_t k, double *lo, double *hi)
{
    sim_walk_cfg_t c = *cfg;
    c.fw.tick_us = cfg->tick_us;
    return model_param_range(p, k, model_accept, &c, lo, hi);
}

int sim_walk_start(sim_walk_t *w, const sim_walk_cfg_t *cfg, char *err, size_t errlen)
{
    memset(w, 0, sizeof *w);
    w->cfg = *cfg;
    w->cfg.fw.tick_us = cfg->tick_us;
    if (hal_sim_configure(&w->cfg.sim) != HAL_OK) {
        snprintf(err, errlen, "%s", hal_sim_error_text());
        return -1;
    }
    for (unsigned i = 0; i < cfg->n_inj && i < SIM_WALK_MAX_INJ; i++) {
        if (inject(&cfg->inj[i]) != 0) {
            snprintf(err, errlen, "fault injection %u refused by hal_sim%s", i + 1,
                     cfg->sim.can_wire ? " (with the CAN wire only deadline injections apply)" : "");
            return -1;
        }
    }
    if (hal_init(cfg->tick_us) != HAL_OK) {
        snprintf(err, errlen, "%s", hal_sim_error_text());
        return -1;
    }
    fw_err_t fe = fw_init(&w->fw, &w->cfg.fw, &w->cfg.gait);
    if (fe != FW_OK) {
        snprintf(err, errlen, "fw_init: %s", fw_strerror(fe));
        return -1;
    }
    if (cfg->fw_model_set && set_model(&w->fw, &cfg->fw_model, err, errlen) != 0) return -1;
    if (cfg->sim.can_wire) return 0; /* the first readings cross the wire at tick 1 (sim_walk_tick) */
    timed_tick(w); /* tick 0: INIT -> IDLE */
    w->walk_cmd_ok = fw_command(&w->fw, FW_CMD_WALK) == FW_OK;
    if (w->walk_cmd_ok) timed_tick(w); /* tick 0 again, now WALK: torque from t = 0 */
    return 0;
}

int sim_walk_tick(sim_walk_t *w)
{
    const bool was_fault = in_fault(w);
    const double t0 = wall_s();
    const hal_err_t e = fw_loop_once(&w->fw); /* on a wait error the drives are off */
    if (e != HAL_OK && e != HAL_ERR_TIMEOUT) {
        if (e == HAL_ERR_STOP) (void)hal_drives_enable(false); /* the run is over: drives off, as fw_run ends */
        return e == HAL_ERR_STOP ? 1 : -1;
    }
    note_pass(w, was_fault, wall_s() - t0 - hal_sim_wait_wall_s());
    if (w->cfg.sim.can_wire && !w->walk_cmd_ok) { /* as biped-fwcan: WALK once IDLE, from the next tick */
        fw_telemetry_t t;
        fw_get_telemetry(&w->fw, &t);
        if (t.state == FW_STATE_IDLE) w->walk_cmd_ok = fw_command(&w->fw, FW_CMD_WALK) == FW_OK;
    }
    return 0;
}

void sim_walk_cols(const sim_walk_t *w, sim_ctl_cols_t *c)
{
    fw_telemetry_t t;
    fw_get_telemetry(&w->fw, &t);
    c->s = ldexp((double)t.s, -FX_F_Q1_30);
    for (int k = 0; k < 2; k++) {
        c->y[k] = ldexp((double)t.y_rad[k], -FX_F_Q2_29);
        c->dy[k] = ldexp((double)t.dy_rad_s[k], -FX_F_Q5_26);
        c->u[k] = ldexp((double)t.u_nm[k], -FX_F_Q9_22);
    }
    c->mode = (int)t.state;
    c->fault = (int64_t)t.fault_code;
    c->stance = (int)t.stance_leg;
    c->compute_us = (int64_t)t.last_compute_us;
}

void sim_walk_log(const sim_walk_t *w, sim_report_t *rep, bool with_ctl)
{
    sim_tick_info_t ti;
    memset(&ti, 0, sizeof ti);
    ti.tick = hal_sim_tick();
    ti.t_s = 1e-6 * (double)hal_time_now_us();
    hal_sim_applied_torque(ti.tau_nm);
    ti.faults_total = hal_sim_fault_count();
    const hal_fault_t *f = ti.faults_total > 0 ? hal_sim_fault_get(ti.faults_total - 1) : NULL;
    ti.last_fault_code = f != NULL ? f->code : 0;
    sim_ctl_cols_t cols;
    sim_ctl_cols_clear(&cols);
    if (with_ctl) sim_walk_cols(w, &cols);
    sim_report_tick(rep, hal_sim_plant(), &ti, &cols);
}
