/* hal.h - the whole hardware contract between the firmware and a backend (sim, socketcan, mcu, null): time, sensors, torques, drives, faults, the operator's commands */
/* SPDX-License-Identifier: MIT */
#ifndef HAL_H
#define HAL_H

#include <stdbool.h>
#include <stdint.h>

#include "model/fx.h"

/*
 * Exactly one backend is linked into each program (hal/sim, hal/socketcan, hal/mcu,
 * hal/null); nothing in firmware/ or model/ knows which. Time comes only from here:
 * hal_time_now_us() and hal_wait_next_tick(). In the lockstep simulator, simulated time
 * advances only inside hal_wait_next_tick().
 *
 * Joints. Two hip motors, one per leg: HAL_LEG_A (index 0) and HAL_LEG_B (index 1).
 * Which leg is the stance leg is the firmware's business (it alternates every step).
 * Sign convention (the model's, see model/model.h): for leg i the hip encoder reads
 * phi_i = theta3 - theta_leg_i (torso angle minus leg angle, both absolute from the
 * upward vertical, positive toward the walking direction), and a positive motor torque
 * tau_i drives phi_i up (it pushes the torso forward and the leg back). With leg A in
 * stance, the model's u1 = tau_A and u2 = tau_B.
 *
 * Units and formats cross this header already converted: rad in q2_29_t, rad/s in
 * q5_26_t, N m in q9_22_t, time in microseconds. Raw encoder counts, CAN scaling and
 * the like stay inside the backend.
 */

#define HAL_LEG_A 0
#define HAL_LEG_B 1
#define HAL_NLEGS 2

typedef enum {
    HAL_OK = 0,
    HAL_ERR_UNSUPPORTED = -2, /* the backend has no such function (hal/null) */
    HAL_ERR_IO = -3,          /* an I/O or system call failed (backend logs the detail) */
    HAL_ERR_TIMEOUT = -4,     /* a reply or a tick did not come in time */
    HAL_ERR_STOP = -5,        /* the backend asks the loop to end (simulation over) */
    HAL_ERR_ARG = -6,         /* an argument out of its documented range */
    HAL_ERR_STATE = -7        /* called in the wrong state (e.g. torque while disabled) */
} hal_err_t;

/* One measured channel: a position (angle) and its rate. */
typedef struct {
    q2_29_t angle_rad;   /* wrapped to [-pi, pi) */
    q5_26_t rate_rad_s;
    uint32_t age_us;     /* time since the value was measured (0 = this tick) */
    bool valid;          /* false: the backend has no trustworthy value (never use it) */
} hal_channel_t;

typedef struct {
    hal_channel_t hip[HAL_NLEGS]; /* phi_i = theta3 - theta_leg_i and its rate */
    hal_channel_t imu_pitch;      /* theta3 (torso pitch, from the upward vertical) and rate */
    bool foot_contact[HAL_NLEGS]; /* foot contact switch per leg (true = touching) */
    bool contact_valid;           /* false: the contact switches cannot be trusted */
    uint32_t drive_fault[HAL_NLEGS]; /* 0 = none, else the drive's own fault code */
} hal_sensors_t;

/* The operator's commands (the values of the CAN operator frame's code, hal/can/can_config.h). */
typedef enum {
    HAL_CMD_NONE = 0,    /* nothing new */
    HAL_CMD_WALK = 1,    /* IDLE -> WALK */
    HAL_CMD_STOP = 2,    /* WALK -> IDLE */
    HAL_CMD_REENABLE = 3 /* FAULT -> INIT; the backend has cleared its own latches first */
} hal_cmd_t;

/* Faults the firmware reports to the backend (logged by the sim, latched on the MCU). */
typedef struct {
    uint32_t code;    /* firmware fault code (firmware/fw_fault.h) */
    uint64_t time_us; /* when it was detected */
} hal_fault_t;

/* Start the backend at a control period (us, 100 .. 100000). Drives start disabled. */
hal_err_t hal_init(uint32_t tick_period_us);

/* Monotonic time since hal_init (us). Never decreases. */
uint64_t hal_time_now_us(void);

/* Block until the next control tick. Lockstep backends advance the world here by one
 * period (with the torques last written held constant). Returns HAL_OK, or
 * HAL_ERR_STOP when the run is over, or HAL_ERR_TIMEOUT when the tick came late (the
 * deadline of the previous tick was missed; the tick still happened). */
hal_err_t hal_wait_next_tick(void);

/* Latest sensor values (never blocks). */
hal_err_t hal_read_sensors(hal_sensors_t *out);

/* Command both hip torques (N m). Applied until the next call. HAL_ERR_STATE while the
 * drives are disabled. */
hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS]);

/* Enable (motor mode) or disable (torque off, drives limp) both drives. */
hal_err_t hal_drives_enable(bool enable);

/* Tell the backend about a fault (it logs, records, may stop). Never blocks. */
void hal_report_fault(const hal_fault_t *fault);

/* The newest operator command the backend has received and not yet handed out, HAL_CMD_NONE
 * when there is none (never blocks; a command is handed out once). Where commands come from is
 * the backend's: the operator frame on the CAN bus (hal/socketcan, hal/mcu's CAN link), a
 * schedule (hal/sim), none (hal/null, hal/mcu's snapshot link). Before it hands out
 * HAL_CMD_REENABLE the backend clears its own safe state (a CAN link's SAFE latch), so the
 * drives can be enabled again. fw_loop_once passes it to fw_command. */
hal_cmd_t hal_take_command(void);

#endif /* HAL_H */
