/* can_mem.h - the in-process CAN transport: a bounded frame queue, and torques/readings through the wire's quantisation */
/* SPDX-License-Identifier: MIT */
#ifndef CAN_MEM_H
#define CAN_MEM_H

#include <stdbool.h>
#include <stdint.h>

#include "can_proto.h"

/*
 * A FIFO of frames with a fixed capacity (no allocation). A push into a full queue
 * drops the frame and counts it, as a full SocketCAN transmit queue does (ENOBUFS).
 * hal/sim uses it (or just the helpers below) so a simulated run sees the same
 * quantisation as a run over the wire.
 */
#define CAN_MEM_CAP 32u

typedef struct {
    can_frame8_t q[CAN_MEM_CAP];
    unsigned head, count;
    uint32_t pushed, dropped;
} can_mem_queue_t;

void can_mem_init(can_mem_queue_t *q);
/* false (and dropped++) when full. */
bool can_mem_push(can_mem_queue_t *q, const can_frame8_t *f);
/* false when empty. */
bool can_mem_pop(can_mem_queue_t *q, can_frame8_t *f);
unsigned can_mem_count(const can_mem_queue_t *q);

/* The torque a drive applies for a pure torque command of t_nm: packed with kp = kd =
 * 0 and decoded as the drive does (eq S1 then S2). ranges NULL = the robot's. */
q9_22_t can_mem_torque_through_wire(const can_ranges_t *ranges, q9_22_t t_nm);

/* What the host reads back for a joint at (angle, rate, torque): encoded in a reply
 * and decoded, then converted to hal.h's formats (angle wrapped, rate saturated). */
void can_mem_reading_through_wire(const can_ranges_t *ranges, q2_29_t angle_rad, q5_26_t rate_rad_s, q9_22_t t_nm,
                                  q2_29_t *angle_out_rad, q5_26_t *rate_out_rad_s, q9_22_t *t_out_nm);

#endif /* CAN_MEM_H */
