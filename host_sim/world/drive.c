/* drive.c - the motor-drive model: state machine, one reply per frame, torque law, timeout, faults, temperature */
/* SPDX-License-Identifier: MIT */
#include "host_sim/world/drive.h"

#include <math.h>
#include <string.h>

#include "hal/can/can_config.h"

void drive_config_default(drive_config_t *cfg, uint8_t id)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->id = id;
    cfg->master_id = CAN_CFG_ID_MASTER;
    cfg->ranges = CAN_PROTO_JOINT_RANGES[0];
    cfg->timeout_us = CAN_CFG_DRIVE_TIMEOUT_US;
    cfg->timeout_mode = DRIVE_TIMEOUT_LIMP;
    cfg->damp_kd_nm_s_per_rad = 1.0;
    cfg->temp_ambient_c = 25.0;
    cfg->temp_limit_c = 90.0;
    cfg->temp_tau_s = 60.0;
    cfg->temp_c_per_nm2_s = 1e-3;
}

void drive_init(drive_t *d, const drive_config_t *cfg)
{
    memset(d, 0, sizeof *d);
    d->cfg = *cfg;
    d->state = DRIVE_REST;
    d->temp_c = cfg->temp_ambient_c;
}

void drive_set_measured(drive_t *d, double theta_rad, double omega_rad_s)
{
    d->theta_rad = theta_rad;
    d->omega_rad_s = omega_rad_s;
}

static int32_t to_q(double x, int f)
{
    double v = nearbyint(ldexp(x, f));
    if (v > 2147483647.0) return INT32_MAX;
    if (v < -2147483648.0) return INT32_MIN;
    return (int32_t)v;
}

static void build_reply(const drive_t *d, can_frame8_t *reply)
{
    double t = d->temp_c < 0 ? 0 : (d->temp_c > 255 ? 255 : d->temp_c);
    can_reply_t r = {.drive_id = d->cfg.id,
                     .p_rad = to_q(d->theta_rad - d->zero_offset_rad, FX_F_Q5_26),
                     .v_rad_s = to_q(d->omega_rad_s, 25),
                     .t_nm = to_q(d->tau_nm, FX_F_Q9_22),
                     .temp_c = (uint8_t)nearbyint(t),
                     .fault = d->state == DRIVE_FAULT ? d->fault : CAN_FAULT_NONE};
    reply->id = d->cfg.master_id;
    reply->dlc = 8u;
    can_proto_pack_reply(&d->cfg.ranges, &r, reply->data);
}

static void enter_fault(drive_t *d, uint8_t code)
{
    d->state = DRIVE_FAULT;
    d->fault = code;
    d->tau_nm = 0.0;
}

static void act_on_special(drive_t *d, can_special_t kind, uint64_t now_us)
{
    switch (kind) {
    case CAN_SPECIAL_ENTER:
        if (d->state == DRIVE_REST) {
            d->state = DRIVE_MOTOR;
            memset(&d->cmd, 0, sizeof d->cmd);
            d->last_cmd_us = now_us;
            d->timed_out = false;
        }
        break;
    case CAN_SPECIAL_EXIT:
        if (d->state == DRIVE_FAULT && d->injected_fault != 0u) break; /* cause persists */
        if (d->state == DRIVE_FAULT && d->fault == CAN_FAULT_OVERTEMP && d->temp_c > d->cfg.temp_limit_c - 10.0)
            break; /* 10 C hysteresis before the over-temperature fault clears */
        d->state = DRIVE_REST;
        d->fault = CAN_FAULT_NONE;
        d->tau_nm = 0.0;
        d->timed_out = false;
        break;
    case CAN_SPECIAL_ZERO:
        if (d->state == DRIVE_REST) d->zero_offset_rad = d->theta_rad; /* only at rest, as real drives */
        break;
    case CAN_SPECIAL_NONE:
    default:
        break;
    }
}

bool drive_on_frame(drive_t *d, const can_frame8_t *in, uint64_t now_us, can_frame8_t *reply)
{
    if ((in->id & CAN_PROTO_SFF_MASK) != d->cfg.id) return false; /* not for us */
    d->n_rx++;
    if (can_proto_check_cmd(in, d->cfg.id) != CAN_PROTO_OK) {
        d->n_ignored++;
        return false;
    }
    build_reply(d, reply); /* the state before this frame */
    d->n_replies++;
    can_special_t kind = can_proto_special_kind(in->data);
    if (kind != CAN_SPECIAL_NONE) {
        act_on_special(d, kind, now_us);
        return true;
    }
    if (d->state == DRIVE_MOTOR) {
        can_proto_unpack_cmd(&d->cfg.ranges, in->data, &d->cmd);
        d->last_cmd_us = now_us;
        d->n_applied++;
        if (d->cfg.timeout_mode == DRIVE_TIMEOUT_LIMP) d->timed_out = false; /* LIMP resumes */
    }
    return true;
}

static double clamp_t(const drive_t *d, double t)
{
    double lo = ldexp(d->cfg.ranges.t_min_nm, -FX_F_Q9_22), hi = ldexp(d->cfg.ranges.t_max_nm, -FX_F_Q9_22);
    return t < lo ? lo : (t > hi ? hi : t);
}

double drive_torque_nm(drive_t *d, uint64_t now_us)
{
    if (d->scheduled_fault != CAN_FAULT_NONE && now_us >= d->scheduled_fault_us) {
        const uint8_t code = d->scheduled_fault;
        d->scheduled_fault = CAN_FAULT_NONE;
        drive_inject_fault(d, code);
    }
    if (d->state != DRIVE_MOTOR) {
        d->tau_nm = 0.0;
        return 0.0;
    }
    if (d->cfg.timeout_us != 0u && !d->timed_out && now_us - d->last_cmd_us > d->cfg.timeout_us) {
        d->n_timeouts++;
        if (d->cfg.timeout_mode == DRIVE_TIMEOUT_DISARM) {
            enter_fault(d, CAN_FAULT_TIMEOUT);
            return 0.0;
        }
        d->timed_out = true;
    }
    double tau;
    if (d->timed_out) {
        tau = d->cfg.timeout_mode == DRIVE_TIMEOUT_DAMP ? -d->cfg.damp_kd_nm_s_per_rad * d->omega_rad_s : 0.0;
    } else {
        double p = ldexp(d->cmd.p_des_rad, -FX_F_Q5_26), v = ldexp(d->cmd.v_des_rad_s, -25);
        double kp = ldexp(d->cmd.kp_nm_per_rad, -FX_F_Q16_15), kd = ldexp(d->cmd.kd_nm_s_per_rad, -FX_F_Q16_15);
        double t_ff = ldexp(d->cmd.t_ff_nm, -FX_F_Q9_22);
        double theta = d->theta_rad - d->zero_offset_rad;
        tau = kp * (p - theta) + kd * (v - d->omega_rad_s) + t_ff; /* the drive's torque law */
    }
    d->tau_nm = clamp_t(d, tau);
    return d->tau_nm;
}

void drive_step_thermal(drive_t *d, double dt_s)
{
    const drive_config_t *c = &d->cfg;
    if (c->temp_tau_s > 0)
        d->temp_c += dt_s * ((c->temp_ambient_c - d->temp_c) / c->temp_tau_s + c->temp_c_per_nm2_s * d->tau_nm * d->tau_nm);
    if (d->temp_c > c->temp_limit_c && d->state != DRIVE_FAULT) enter_fault(d, CAN_FAULT_OVERTEMP);
}

void drive_inject_fault(drive_t *d, uint8_t code)
{
    if (code == CAN_FAULT_NONE) return;
    d->injected_fault = code;
    enter_fault(d, code);
}

void drive_schedule_fault(drive_t *d, uint64_t at_us, uint8_t code)
{
    d->scheduled_fault = code;
    d->scheduled_fault_us = at_us;
}

void drive_clear_injected(drive_t *d)
{
    d->injected_fault = 0u;
}

const char *drive_state_name(drive_state_t s)
{
    switch (s) {
    case DRIVE_REST: return "REST";
    case DRIVE_MOTOR: return "MOTOR";
    case DRIVE_FAULT: return "FAULT";
    default: return "?";
    }
}
