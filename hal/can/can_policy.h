/* can_policy.h - the drive link's pure logic every CAN backend runs (hal/socketcan, hal/mcu, hal/sim's wire): frame validation, newest reply per drive, the fault policy */
/* SPDX-License-Identifier: MIT */
#ifndef CAN_POLICY_H
#define CAN_POLICY_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/hal.h"
#include "hal/can/can_imu.h"
#include "hal/can/can_proto.h"

/*
 * No OS calls: hal_socketcan.c feeds it frames and time, tests drive it directly.
 *
 * Per tick: can_policy_rx() for every drained frame (validated: DLC, ID, b0; the
 * newest reply per drive is kept), then can_policy_end_tick(). The fault policy
 * (docs/can.md):
 *  - a drive with no reply this tick: its last value is reused and marked stale;
 *  - CAN_CFG_STALE_DEGRADE_TICKS (3) in a row for any drive: DEGRADED (zero torque sent);
 *    leaves DEGRADED when every drive answers again;
 *  - no reply from a drive for more than CAN_CFG_SAFE_AFTER_US (20 ms), bus-off, or a
 *    non-zero fault code in a reply: SAFE: exit motor mode to every drive, latched
 *    until can_policy_reenable() (an explicit operator action).
 * The IMU frame's loss is handled the same way for its value (stale, age) but it only
 * invalidates the reading; the torque policy follows the drives.
 * A disable (can_policy_set_motor false) after motor mode was entered sends exit motor
 * mode to every drive each tick (the drives keep answering, so readings stay fresh).
 *
 * Pure and integer-only (it lives in firmware/ so the MCU, hal/socketcan and the
 * in-process transport hal/sim/hal_sim_wire.c all run the same policy).
 */
typedef enum { CAN_POLICY_OK = 0, CAN_POLICY_DEGRADED = 1, CAN_POLICY_SAFE = 2 } can_policy_mode_t;
typedef enum {
    CAN_POLICY_CAUSE_NONE = 0,
    CAN_POLICY_CAUSE_NO_REPLY = 1,
    CAN_POLICY_CAUSE_BUS_OFF = 2,
    CAN_POLICY_CAUSE_DRIVE_FAULT = 3,
    CAN_POLICY_CAUSE_IO = 4
} can_policy_cause_t;

/* What to send to each drive this tick. */
typedef enum { CAN_POLICY_TX_ZERO = 0, CAN_POLICY_TX_ENTER = 1, CAN_POLICY_TX_TORQUE = 2, CAN_POLICY_TX_EXIT = 3 } can_policy_tx_t;

#define CAN_POLICY_NDRIVES 2

typedef struct {
    uint8_t drive_id[CAN_POLICY_NDRIVES];
    /* mounting (hal/can/can_config.h): phi = dir p_drive + zero, joint torque = dir t_drive */
    int8_t dir[CAN_POLICY_NDRIVES];             /* +1 or -1 */
    q2_29_t zero_rad[CAN_POLICY_NDRIVES];       /* |zero| < pi */
    uint32_t master_id;
    uint32_t stale_degrade_ticks;
    uint32_t safe_after_us;
} can_policy_config_t;

typedef struct {
    uint32_t rx_frames, rx_replies, rx_imu;
    uint32_t bad_dlc, bad_id, bad_drive, bad_crc, imu_repeat, err_frames;
    uint32_t spoofed_cmd; /* a frame with one of our drives' command IDs from another node */
    uint32_t missed[CAN_POLICY_NDRIVES], imu_missed;
    uint32_t tx_frames, tx_dropped; /* dropped: ENOBUFS / EAGAIN, never retried */
    uint32_t degrade_events, safe_events;
} can_policy_stats_t;

typedef struct {
    can_policy_config_t cfg;
    can_policy_mode_t mode;
    can_policy_cause_t cause;
    bool want_motor;     /* the firmware asked for motor mode */
    bool entered;        /* enter has been sent since want_motor */
    bool sent_zero;      /* a zero command has gone out since the last exit/enable */
    bool off_exit;       /* disabled after motor mode: poll with exit motor mode */
    bool have[CAN_POLICY_NDRIVES], fresh[CAN_POLICY_NDRIVES];
    can_reply_t last[CAN_POLICY_NDRIVES];
    uint64_t last_rx_us[CAN_POLICY_NDRIVES];
    uint32_t miss_run[CAN_POLICY_NDRIVES];
    uint64_t start_us;   /* when counting began (enable or init) */
    can_imu_rx_t imu_rx;
    can_imu_msg_t imu;
    bool have_imu, imu_fresh;
    uint64_t imu_rx_us;
    can_policy_stats_t st;
} can_policy_t;

void can_policy_config_default(can_policy_config_t *cfg);
void can_policy_init(can_policy_t *p, const can_policy_config_t *cfg, uint64_t now_us);

/* One received frame (from the socket, flags included). Returns CAN_PROTO_OK if it was
 * used, else the reason it was counted and ignored. Error frames (CAN_PROTO_FLAG_ERR)
 * go to can_policy_error_frame() instead. */
can_proto_err_t can_policy_rx(can_policy_t *p, const can_frame8_t *f, uint64_t rx_us);

/* Error frame classes (linux/can/error.h: CAN_ERR_BUSOFF 0x40, CAN_ERR_CRTL 0x04,
 * CAN_ERR_RESTARTED 0x100). Bus-off -> SAFE; the others are counted. */
#define CAN_POLICY_ERR_CRTL 0x004u
#define CAN_POLICY_ERR_BUSOFF 0x040u
#define CAN_POLICY_ERR_RESTARTED 0x100u
void can_policy_error_frame(can_policy_t *p, uint32_t can_id);

/* After the drain: staleness, degrade, safe state. */
void can_policy_end_tick(can_policy_t *p, uint64_t now_us);

/* Go SAFE now for a cause (e.g. a send that failed hard). */
void can_policy_go_safe(can_policy_t *p, can_policy_cause_t cause);

/* The firmware's enable/disable. Enabling while SAFE is refused (returns false). */
bool can_policy_set_motor(can_policy_t *p, bool on, uint64_t now_us);
/* The explicit re-enable: clears the SAFE latch (drives stay off until set_motor). */
void can_policy_reenable(can_policy_t *p, uint64_t now_us);

/* What goes to every drive this tick (the same kind for all drives), and note it. */
can_policy_tx_t can_policy_next_tx(can_policy_t *p);

/* The frame for drive i (0, 1) of a tick of the given kind; torque_nm used by TORQUE. */
void can_policy_tx_frame(const can_policy_t *p, can_policy_tx_t kind, unsigned i, q9_22_t torque_nm, can_frame8_t *f);

/* hal.h's sensor view at now_us (the tick period decides the IMU's staleness): hips
 * from the newest replies (valid while fewer than stale_degrade_ticks misses in a row),
 * age = now - receive time; IMU pitch and contacts from the IMU frame (valid while its
 * status says so and it is at most stale_degrade_ticks periods old); drive fault codes. */
void can_policy_sensors(const can_policy_t *p, uint64_t now_us, uint32_t period_us, hal_sensors_t *out);

const char *can_policy_mode_name(can_policy_mode_t m);
const char *can_policy_cause_name(can_policy_cause_t c);

#endif /* CAN_POLICY_H */
