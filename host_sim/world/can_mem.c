/* can_mem.c - the in-process CAN frame queue and the through-the-wire helpers */
/* SPDX-License-Identifier: MIT */
#include "host_sim/world/can_mem.h"

#include <math.h>
#include <string.h>

#include "hal/can/can_config.h"
#include "hal/can/can_imu.h"

void can_mem_init(can_mem_queue_t *q)
{
    memset(q, 0, sizeof *q);
}

bool can_mem_push(can_mem_queue_t *q, const can_frame8_t *f)
{
    if (q->count >= CAN_MEM_CAP) {
        q->dropped++;
        return false;
    }
    q->q[(q->head + q->count) % CAN_MEM_CAP] = *f;
    q->count++;
    q->pushed++;
    return true;
}

bool can_mem_pop(can_mem_queue_t *q, can_frame8_t *f)
{
    if (q->count == 0u) return false;
    *f = q->q[q->head];
    q->head = (q->head + 1u) % CAN_MEM_CAP;
    q->count--;
    return true;
}

unsigned can_mem_count(const can_mem_queue_t *q)
{
    return q->count;
}

q9_22_t can_mem_torque_through_wire(const can_ranges_t *ranges, q9_22_t t_nm)
{
    const can_ranges_t *r = ranges ? ranges : &CAN_PROTO_JOINT_RANGES[0];
    can_frame8_t f;
    can_cmd_t back;
    can_proto_torque_frame(r, 1u, t_nm, &f);
    can_proto_unpack_cmd(r, f.data, &back);
    return back.t_ff_nm;
}

void can_mem_reading_through_wire(const can_ranges_t *ranges, q2_29_t angle_rad, q5_26_t rate_rad_s, q9_22_t t_nm,
                                  q2_29_t *angle_out_rad, q5_26_t *rate_out_rad_s, q9_22_t *t_out_nm)
{
    const can_ranges_t *r = ranges ? ranges : &CAN_PROTO_JOINT_RANGES[0];
    can_reply_t rep = {.drive_id = 1u, .p_rad = can_proto_pos_from_q2_29(angle_rad),
                       .v_rad_s = can_proto_rate_from_q5_26(rate_rad_s), .t_nm = t_nm, .temp_c = 0u, .fault = 0u};
    uint8_t d[8];
    can_proto_pack_reply(r, &rep, d);
    can_proto_unpack_reply(r, d, &rep);
    if (angle_out_rad) *angle_out_rad = can_proto_pos_to_q2_29(rep.p_rad);
    if (rate_out_rad_s) *rate_out_rad_s = can_proto_rate_to_q5_26(rep.v_rad_s);
    if (t_out_nm) *t_out_nm = rep.t_nm;
}

/* ---- the far end of the bus ------------------------------------------------------- */

void can_mem_far_init(can_mem_far_t *f, const drive_config_t cfg[2])
{
    memset(f, 0, sizeof *f);
    for (int i = 0; i < 2; i++) {
        drive_config_t c;
        if (cfg != NULL) c = cfg[i];
        else drive_config_default(&c, i == 0 ? CAN_CFG_ID_DRIVE_A : CAN_CFG_ID_DRIVE_B);
        drive_init(&f->drv[i], &c);
    }
    f->contact_threshold_m = 1e-3;
    can_mem_far_set_mount(f, 0, CAN_CFG_DIR_A, 1e-6 * CAN_CFG_ZERO_A_URAD);
    can_mem_far_set_mount(f, 1, CAN_CFG_DIR_B, 1e-6 * CAN_CFG_ZERO_B_URAD);
}

void can_mem_far_set_mount(can_mem_far_t *f, int i, int dir, double zero_rad)
{
    f->dir[i] = dir < 0 ? -1 : 1;
    f->zero_rad[i] = zero_rad;
}

void can_mem_far_measure(const plant_t *p, int i, double *phi_rad, double *dphi_rad_s)
{
    const plant_state_t *s = &p->s;
    int k = (i == s->stance_leg) ? 0 : 1; /* model label of physical leg i */
    *phi_rad = s->q_rad[2] - s->q_rad[k];  /* phi_i = theta3 - theta_leg_i */
    *dphi_rad_s = s->dq_rad_s[2] - s->dq_rad_s[k];
}

static void measure_all(can_mem_far_t *f, const plant_t *p)
{
    for (int i = 0; i < 2; i++) {
        double a, w;
        can_mem_far_measure(p, i, &a, &w);
        drive_set_measured(&f->drv[i], f->dir[i] * (a - f->zero_rad[i]), f->dir[i] * w);
    }
}

int can_mem_far_on_frame(can_mem_far_t *f, const plant_t *p, const can_frame8_t *in, uint64_t now_us,
                         can_frame8_t *reply)
{
    measure_all(f, p);
    for (int i = 0; i < 2; i++)
        if (drive_on_frame(&f->drv[i], in, now_us, reply)) return i;
    return -1;
}

static int32_t fx_round_sat(double x, int frac)
{
    double v = ldexp(x, frac);
    if (!(v == v)) return 0;
    if (v >= 2147483647.0) return INT32_MAX;
    if (v <= -2147483648.0) return INT32_MIN;
    return (int32_t)lround(v);
}

void can_mem_far_imu(can_mem_far_t *f, const plant_t *p, can_frame8_t *out)
{
    const double pi = 3.14159265358979323846;
    const plant_state_t *s = &p->s;
    double th3 = s->q_rad[2] - 2.0 * pi * floor((s->q_rad[2] + pi) / (2.0 * pi));
    double xz[2];
    plant_swing_foot(p, xz);
    unsigned st = CAN_IMU_STATUS_CONTACT_VALID;
    st |= s->stance_leg == PLANT_LEG_A ? CAN_IMU_STATUS_CONTACT_A : CAN_IMU_STATUS_CONTACT_B;
    if (xz[1] <= f->contact_threshold_m)
        st |= s->stance_leg == PLANT_LEG_A ? CAN_IMU_STATUS_CONTACT_B : CAN_IMU_STATUS_CONTACT_A;
    can_imu_msg_t m = {.pitch_rad = fx_round_sat(th3, FX_F_Q2_29), .pitch_rate_rad_s = fx_round_sat(s->dq_rad_s[2], FX_F_Q5_26),
                       .counter = f->imu_counter, .status = (uint8_t)st};
    can_imu_pack(&m, out);
    f->imu_counter = (uint8_t)((f->imu_counter + 1u) & 0xFu);
    f->n_imu++;
}

void can_mem_far_torques(can_mem_far_t *f, const plant_t *p, uint64_t now_us, double dt_s, double tau_nm[2])
{
    measure_all(f, p);
    for (int i = 0; i < 2; i++) {
        tau_nm[i] = f->dir[i] * drive_torque_nm(&f->drv[i], now_us);
        drive_step_thermal(&f->drv[i], dt_s);
    }
}
