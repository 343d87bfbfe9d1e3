/* drive.h - one motor drive's behaviour on the CAN protocol: REST/MOTOR/FAULT, torque law, timeout, faults, heat */
/* SPDX-License-Identifier: MIT */
#ifndef DRIVE_H
#define DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can/can_proto.h"

/*
 * The one drive model every transport uses (SocketCAN in biped-drives, the in-memory
 * queue of host_sim/world/can_mem.h, the unit tests). It reproduces what the protocol says a
 * real drive does (docs/can.md):
 *  - exactly one reply per accepted frame (a standard-ID frame with our ID and DLC 8),
 *    built from the state BEFORE the frame is acted on; special frames are answered
 *    too. Frames with another ID are not for us (no reply); our ID with DLC != 8 or an
 *    EFF/RTR flag is counted and ignored (no reply).
 *  - REST --enter--> MOTOR --exit--> REST. In REST commands are answered, not applied.
 *    A fault (FAULT state) switches torque off and is latched until exit (-> REST, the
 *    code cleared unless its cause persists) then enter. Enter clears the command
 *    (this drive does not "remember" the last command across enter).
 *  - torque law tau = kp (p_des - theta) + kd (v_des - omega) + t_ff, with the command
 *    as decoded from the wire (quantised), clamped to the torque range.
 *  - command timeout (default CAN_CFG_DRIVE_TIMEOUT_US = 25 ms): LIMP zeroes kp, kd and
 *    t (resumes on the next command); DAMP latches pure damping -kd_damp omega until
 *    exit; DISARM latches FAULT with CAN_FAULT_TIMEOUT.
 *  - temperature: dT/dt = (T_amb - T)/tau_th + c tau^2; over temp_limit_c -> FAULT
 *    CAN_FAULT_OVERTEMP.
 * Values here are double (host only); what crosses the wire goes through can_proto.
 */

typedef enum { DRIVE_REST = 0, DRIVE_MOTOR = 1, DRIVE_FAULT = 2 } drive_state_t;
typedef enum { DRIVE_TIMEOUT_LIMP = 0, DRIVE_TIMEOUT_DAMP = 1, DRIVE_TIMEOUT_DISARM = 2 } drive_timeout_mode_t;

typedef struct {
    uint8_t id;                /* 1..0x7F */
    uint32_t master_id;        /* reply ID */
    can_ranges_t ranges;
    uint32_t timeout_us;       /* 0 = no timeout */
    drive_timeout_mode_t timeout_mode;
    double damp_kd_nm_s_per_rad; /* DAMP mode's damping */
    double temp_ambient_c;
    double temp_limit_c;
    double temp_tau_s;           /* thermal time constant */
    double temp_c_per_nm2_s;     /* heating per N m^2 of torque */
} drive_config_t;

typedef struct {
    drive_config_t cfg;
    drive_state_t state;
    uint8_t fault;             /* CAN_FAULT_* shown in b7 */
    uint8_t injected_fault;    /* a persisting injected cause (0 = none) */
    uint8_t scheduled_fault;   /* drive_schedule_fault's code (0 = none pending) */
    uint64_t scheduled_fault_us;
    can_cmd_t cmd;             /* last applied command, as decoded */
    uint64_t last_cmd_us;
    bool timed_out;            /* LIMP active or DAMP latched */
    double zero_offset_rad;    /* set zero: reported p = theta - offset */
    double theta_rad, omega_rad_s; /* measured joint (plant) */
    double tau_nm;             /* torque last computed by drive_torque_nm */
    double temp_c;
    uint32_t n_rx, n_replies, n_ignored, n_applied, n_timeouts;
} drive_t;

/* Defaults: ranges CAN_PROTO_JOINT_RANGES[0], master CAN_CFG_ID_MASTER, timeout
 * CAN_CFG_DRIVE_TIMEOUT_US LIMP, damping 1 N m s/rad, 25 C ambient, limit 90 C,
 * tau_th 60 s, heating 1e-3 C/(N m)^2/s (65 N m for 10 s heats by ~40 C). */
void drive_config_default(drive_config_t *cfg, uint8_t id);
void drive_init(drive_t *d, const drive_config_t *cfg);

/* Feed the measured joint angle and rate (rad, rad/s) before replies and torques. */
void drive_set_measured(drive_t *d, double theta_rad, double omega_rad_s);

/* Handle one received frame at time now_us. Returns true and fills *reply when the
 * frame gets a reply (see above). */
bool drive_on_frame(drive_t *d, const can_frame8_t *in, uint64_t now_us, can_frame8_t *reply);

/* The torque the drive applies now (N m), after the timeout rules; stores tau_nm. */
double drive_torque_nm(drive_t *d, uint64_t now_us);

/* Advance the temperature by dt_s with the current tau_nm; may raise OVERTEMP. */
void drive_step_thermal(drive_t *d, double dt_s);

/* Inject a fault cause (CAN_FAULT_*): FAULT now, and the cause persists (exit does not
 * clear it) until drive_clear_injected(). */
void drive_inject_fault(drive_t *d, uint8_t code);
void drive_clear_injected(drive_t *d);
/* The same injection at a time: the first drive_torque_nm at or after at_us raises it, so the
 * replies of that tick (built before the torques, can_mem.h's order) still show no fault and
 * no torque is applied from that tick on (biped-drives --fault T:D:C on a bus and in-process). */
void drive_schedule_fault(drive_t *d, uint64_t at_us, uint8_t code);

const char *drive_state_name(drive_state_t s);

#endif /* DRIVE_H */
