/* can_mem.h - the in-process CAN transport: a bounded frame queue, and torques/readings through the wire's quantisation */
/* SPDX-License-Identifier: MIT */
#ifndef CAN_MEM_H
#define CAN_MEM_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can/can_proto.h"
#include "host_sim/world/drive.h"
#include "host_sim/world/plant.h"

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

/*
 * The far end of the bus around a plant: the two hip drives (drive.h, HAL_LEG_A = drive
 * 0 = CAN_CFG_ID_DRIVE_A) and the torso node (IMU and foot switches, can_imu.h). One
 * code for biped-drives (SocketCAN) and hal/sim/hal_sim_wire.c (in memory), so both
 * transports see the same drives, the same quantisation and the same IMU frames.
 *
 * Per tick, in this order (docs/can.md):
 *   can_mem_far_on_frame() for each frame from the host (a drive answers from the state
 *   BEFORE the frame, measured from the plant: phi_i = theta3 - theta_leg_i);
 *   can_mem_far_imu() once (the plant's state at the start of the tick);
 *   can_mem_far_torques() (what the drives apply over the tick), then plant_step().
 * Contacts: the stance foot's switch is closed, the swing foot's when its height is
 * <= contact_threshold_m (1 mm, hal_sim's HEIGHT model).
 */
typedef struct {
    drive_t drv[2];
    uint8_t imu_counter;
    double contact_threshold_m;
    uint32_t n_imu;
    /* mounting (hal/can/can_config.h): drive i measures dir (phi_i - zero) and puts
     * dir t_drive on the joint */
    int dir[2];
    double zero_rad[2];
} can_mem_far_t;

/* cfg NULL: drive_config_default for CAN_CFG_ID_DRIVE_A and _B. The mounting from
 * can_config.h (CAN_CFG_DIR_*, CAN_CFG_ZERO_*_URAD). */
void can_mem_far_init(can_mem_far_t *f, const drive_config_t cfg[2]);
/* Another mounting for drive i (dir +1 or -1, |zero| < pi): as it is built into the robot. */
void can_mem_far_set_mount(can_mem_far_t *f, int i, int dir, double zero_rad);
/* The joint angle/rate drive i measures (hip angle phi_i, rad, rad/s). */
void can_mem_far_measure(const plant_t *p, int i, double *phi_rad, double *dphi_rad_s);
/* One frame from the host at now_us. Returns the index of the drive that replies (and
 * *reply), or -1 (no reply). */
int can_mem_far_on_frame(can_mem_far_t *f, const plant_t *p, const can_frame8_t *in, uint64_t now_us,
                         can_frame8_t *reply);
/* The IMU frame for the plant's current state (counter advanced). */
void can_mem_far_imu(can_mem_far_t *f, const plant_t *p, can_frame8_t *out);
/* The torque per physical leg the drives apply over the tick from now_us; advances
 * their temperature by dt_s. */
void can_mem_far_torques(can_mem_far_t *f, const plant_t *p, uint64_t now_us, double dt_s, double tau_nm[2]);

#endif /* CAN_MEM_H */
