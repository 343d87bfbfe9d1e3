/* can_policy.c - validation, newest reply per drive, stale/degrade/safe fault policy (pure, unit-tested) */
/* SPDX-License-Identifier: MIT */
#include "hal/can/can_policy.h"

#include "hal/can/can_config.h"

void can_policy_config_default(can_policy_config_t *cfg)
{
    cfg->drive_id[0] = CAN_CFG_ID_DRIVE_A;
    cfg->drive_id[1] = CAN_CFG_ID_DRIVE_B;
    cfg->dir[0] = CAN_CFG_DIR_A;
    cfg->dir[1] = CAN_CFG_DIR_B;
    cfg->zero_rad[0] = (q2_29_t)((int64_t)CAN_CFG_ZERO_A_URAD * 536870912 / 1000000); /* urad -> q2_29 */
    cfg->zero_rad[1] = (q2_29_t)((int64_t)CAN_CFG_ZERO_B_URAD * 536870912 / 1000000);
    cfg->master_id = CAN_CFG_ID_MASTER;
    cfg->stale_degrade_ticks = CAN_CFG_STALE_DEGRADE_TICKS;
    cfg->safe_after_us = CAN_CFG_SAFE_AFTER_US;
}

void can_policy_init(can_policy_t *p, const can_policy_config_t *cfg, uint64_t now_us)
{
    *p = (can_policy_t){0};
    p->cfg = *cfg;
    p->start_us = now_us;
}

can_proto_err_t can_policy_rx(can_policy_t *p, const can_frame8_t *f, uint64_t rx_us)
{
    p->st.rx_frames++;
    if ((f->id & CAN_PROTO_SFF_MASK) == p->cfg.master_id) {
        unsigned i = 0;
        can_proto_err_t e = can_proto_check_reply(f, p->cfg.master_id, p->cfg.drive_id, CAN_POLICY_NDRIVES, &i);
        if (e == CAN_PROTO_EDLC) p->st.bad_dlc++;
        if (e == CAN_PROTO_EID) p->st.bad_id++;
        if (e == CAN_PROTO_EDRIVE) p->st.bad_drive++;
        if (e != CAN_PROTO_OK) return e;
        can_proto_unpack_reply(&CAN_PROTO_JOINT_RANGES[i], f->data, &p->last[i]);
        p->have[i] = p->fresh[i] = true;
        p->last_rx_us[i] = rx_us;
        p->st.rx_replies++;
        return CAN_PROTO_OK;
    }
    if ((f->id & CAN_PROTO_SFF_MASK) == CAN_CFG_ID_IMU) {
        can_proto_err_t e = can_imu_rx(&p->imu_rx, f, &p->imu);
        if (e == CAN_PROTO_EDLC) p->st.bad_dlc++;
        if (e == CAN_PROTO_EID) p->st.bad_id++;
        if (e == CAN_PROTO_ECRC) p->st.bad_crc++;
        if (e == CAN_PROTO_ESTALE) p->st.imu_repeat++;
        if (e != CAN_PROTO_OK) return e;
        p->have_imu = p->imu_fresh = true;
        p->imu_rx_us = rx_us;
        p->st.rx_imu++;
        return CAN_PROTO_OK;
    }
    for (unsigned i = 0; i < CAN_POLICY_NDRIVES; i++) {
        if ((f->id & CAN_PROTO_SFF_MASK) == p->cfg.drive_id[i]) {
            p->st.spoofed_cmd++; /* another node commands our drive (the host never sees its own) */
            return CAN_PROTO_EID;
        }
    }
    p->st.bad_id++;
    return CAN_PROTO_EID;
}

void can_policy_go_safe(can_policy_t *p, can_policy_cause_t cause)
{
    if (p->mode != CAN_POLICY_SAFE) {
        p->mode = CAN_POLICY_SAFE;
        p->cause = cause;
        p->st.safe_events++;
    }
    p->want_motor = false;
    p->entered = false;
}

void can_policy_error_frame(can_policy_t *p, uint32_t can_id)
{
    p->st.err_frames++;
    if (can_id & CAN_POLICY_ERR_BUSOFF) can_policy_go_safe(p, CAN_POLICY_CAUSE_BUS_OFF);
}

void can_policy_end_tick(can_policy_t *p, uint64_t now_us)
{
    bool all_fresh = true, degrade = false;
    for (unsigned i = 0; i < CAN_POLICY_NDRIVES; i++) {
        if (p->fresh[i]) {
            p->miss_run[i] = 0;
            if (p->last[i].fault != CAN_FAULT_NONE) can_policy_go_safe(p, CAN_POLICY_CAUSE_DRIVE_FAULT);
        } else {
            all_fresh = false;
            p->miss_run[i]++;
            p->st.missed[i]++;
        }
        if (p->miss_run[i] >= p->cfg.stale_degrade_ticks) degrade = true;
        uint64_t since = p->have[i] ? p->last_rx_us[i] : p->start_us;
        if (now_us > since && now_us - since > p->cfg.safe_after_us) can_policy_go_safe(p, CAN_POLICY_CAUSE_NO_REPLY);
        p->fresh[i] = false;
    }
    if (!p->imu_fresh) p->st.imu_missed++;
    p->imu_fresh = false;
    if (p->mode == CAN_POLICY_SAFE) return;
    if (degrade && p->mode == CAN_POLICY_OK) {
        p->mode = CAN_POLICY_DEGRADED;
        p->st.degrade_events++;
    } else if (all_fresh && p->mode == CAN_POLICY_DEGRADED) {
        p->mode = CAN_POLICY_OK;
    }
}

bool can_policy_set_motor(can_policy_t *p, bool on, uint64_t now_us)
{
    if (!on) {
        if (p->want_motor && p->entered) p->off_exit = true;
        p->want_motor = false;
        p->entered = false;
        return true;
    }
    if (p->mode == CAN_POLICY_SAFE) return false;
    if (!p->want_motor) {
        p->off_exit = false;
        p->want_motor = true;
        p->entered = false;
        p->start_us = now_us;
    }
    return true;
}

void can_policy_reenable(can_policy_t *p, uint64_t now_us)
{
    p->mode = CAN_POLICY_OK;
    p->cause = CAN_POLICY_CAUSE_NONE;
    p->start_us = now_us;
    p->sent_zero = false;
    for (unsigned i = 0; i < CAN_POLICY_NDRIVES; i++) {
        p->miss_run[i] = 0;
        if (p->have[i]) p->last_rx_us[i] = now_us; /* the 20 ms count restarts */
    }
}

can_policy_tx_t can_policy_next_tx(can_policy_t *p)
{
    if (p->mode == CAN_POLICY_SAFE) {
        p->sent_zero = false;
        return CAN_POLICY_TX_EXIT;
    }
    if (!p->want_motor && p->off_exit) {
        p->sent_zero = false;
        return CAN_POLICY_TX_EXIT;
    }
    if (!p->want_motor || !p->sent_zero) {
        p->sent_zero = true; /* a zero command before enter (drives that remember) */
        return CAN_POLICY_TX_ZERO;
    }
    if (!p->entered) {
        p->entered = true;
        return CAN_POLICY_TX_ENTER;
    }
    return p->mode == CAN_POLICY_DEGRADED ? CAN_POLICY_TX_ZERO : CAN_POLICY_TX_TORQUE;
}

/* dir * x for dir = +-1, saturated (-INT32_MIN) */
static int32_t mount_sign(int8_t dir, int32_t x)
{
    if (dir >= 0) return x;
    return x == INT32_MIN ? INT32_MAX : -x;
}

/* dir * p + zero, wrapped to [-pi, pi) (p from can_proto_pos_to_q2_29: in [-pi, pi); |zero| < pi) */
static q2_29_t mount_angle(int8_t dir, q2_29_t zero, q2_29_t p)
{
    int64_t a = (int64_t)mount_sign(dir, p) + zero; /* |a| < 2 pi */
    if (a >= (int64_t)FX_PI_Q2_29) a -= 2 * (int64_t)FX_PI_Q2_29;
    else if (a < -(int64_t)FX_PI_Q2_29) a += 2 * (int64_t)FX_PI_Q2_29;
    return (q2_29_t)a;
}

void can_policy_tx_frame(const can_policy_t *p, can_policy_tx_t kind, unsigned i, q9_22_t torque_nm, can_frame8_t *f)
{
    uint8_t id = p->cfg.drive_id[i < CAN_POLICY_NDRIVES ? i : 0];
    const can_ranges_t *r = &CAN_PROTO_JOINT_RANGES[i < CAN_POLICY_NDRIVES ? i : 0];
    switch (kind) {
    case CAN_POLICY_TX_ENTER: can_proto_special_frame(CAN_SPECIAL_ENTER, id, f); break;
    case CAN_POLICY_TX_EXIT: can_proto_special_frame(CAN_SPECIAL_EXIT, id, f); break;
    case CAN_POLICY_TX_TORQUE:
        can_proto_torque_frame(r, id, mount_sign(p->cfg.dir[i < CAN_POLICY_NDRIVES ? i : 0], torque_nm), f);
        break;
    case CAN_POLICY_TX_ZERO:
    default: can_proto_torque_frame(r, id, 0, f); break;
    }
}

static void fill_channel(hal_channel_t *ch, bool have, q2_29_t a, q5_26_t w, uint64_t now_us, uint64_t rx_us, bool ok)
{
    ch->angle_rad = a;
    ch->rate_rad_s = w;
    uint64_t age = now_us - rx_us;
    ch->age_us = have && now_us >= rx_us ? (uint32_t)(age > UINT32_MAX ? UINT32_MAX : age) : UINT32_MAX;
    ch->valid = have && ok;
}

void can_policy_sensors(const can_policy_t *p, uint64_t now_us, uint32_t period_us, hal_sensors_t *out)
{
    *out = (hal_sensors_t){0};
    for (unsigned i = 0; i < HAL_NLEGS && i < CAN_POLICY_NDRIVES; i++) {
        const can_reply_t *r = &p->last[i];
        const int8_t dir = p->cfg.dir[i];
        fill_channel(&out->hip[i], p->have[i], mount_angle(dir, p->cfg.zero_rad[i], can_proto_pos_to_q2_29(r->p_rad)),
                     mount_sign(dir, can_proto_rate_to_q5_26(r->v_rad_s)), now_us, p->last_rx_us[i],
                     p->miss_run[i] < p->cfg.stale_degrade_ticks);
        out->drive_fault[i] = p->have[i] ? r->fault : 0u;
    }
    const can_imu_msg_t *m = &p->imu;
    uint64_t imu_age = now_us - p->imu_rx_us;
    bool imu_ok = !(m->status & CAN_IMU_STATUS_INVALID) && now_us >= p->imu_rx_us &&
                  imu_age <= (uint64_t)p->cfg.stale_degrade_ticks * period_us;
    fill_channel(&out->imu_pitch, p->have_imu, m->pitch_rad, m->pitch_rate_rad_s, now_us, p->imu_rx_us, imu_ok);
    out->foot_contact[HAL_LEG_A] = (m->status & CAN_IMU_STATUS_CONTACT_A) != 0;
    out->foot_contact[HAL_LEG_B] = (m->status & CAN_IMU_STATUS_CONTACT_B) != 0;
    out->contact_valid = out->imu_pitch.valid && (m->status & CAN_IMU_STATUS_CONTACT_VALID) != 0;
}

const char *can_policy_mode_name(can_policy_mode_t m)
{
    switch (m) {
    case CAN_POLICY_OK: return "ok";
    case CAN_POLICY_DEGRADED: return "degraded";
    case CAN_POLICY_SAFE: return "safe";
    default: return "?";
    }
}

const char *can_policy_cause_name(can_policy_cause_t c)
{
    switch (c) {
    case CAN_POLICY_CAUSE_NONE: return "none";
    case CAN_POLICY_CAUSE_NO_REPLY: return "no reply";
    case CAN_POLICY_CAUSE_BUS_OFF: return "bus-off";
    case CAN_POLICY_CAUSE_DRIVE_FAULT: return "drive fault";
    case CAN_POLICY_CAUSE_IO: return "I/O error";
    default: return "?";
    }
}
