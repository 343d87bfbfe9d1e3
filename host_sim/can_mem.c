/* can_mem.c - the in-process CAN frame queue and the through-the-wire helpers */
/* SPDX-License-Identifier: MIT */
#include "can_mem.h"

#include <string.h>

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
