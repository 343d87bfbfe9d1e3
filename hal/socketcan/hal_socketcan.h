/* hal_socketcan.h - what the SocketCAN backend adds to hal.h: interface choice, lockstep, explicit re-enable, stats */
/* SPDX-License-Identifier: MIT */
#ifndef HAL_SOCKETCAN_H
#define HAL_SOCKETCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/can/can_policy.h"

typedef struct {
    const char *ifname;           /* e.g. "vcan0", "can0" */
    bool lockstep;                /* time advances one period per tick; wait for the tick's frames */
    uint32_t lockstep_timeout_ms; /* real time to wait for a tick's frames in lockstep (then: missed) */
    bool verbose;                 /* log policy transitions to stderr */
} hal_socketcan_config_t;

/* Call before hal_init(). Defaults: "vcan0", wall clock, 200 ms, quiet. */
void hal_socketcan_configure(const hal_socketcan_config_t *cfg);
/* The explicit re-enable after a safe state (an operator action). */
void hal_socketcan_reenable(void);
/* hal_take_command: the newest valid operator frame (CAN ID CAN_CFG_ID_OPERATOR, can_config.h)
 * received and not yet taken; REENABLE calls hal_socketcan_reenable first. Such frames never
 * reach the policy; malformed ones are counted and ignored: */
void hal_socketcan_operator_counts(uint32_t *frames, uint32_t *bad);
/* The operator's command from the program (biped-fwcan --reenable-at): hal_take_command hands it
 * out next, as if its frame had come (not counted as a frame). */
void hal_socketcan_queue_command(hal_cmd_t cmd);
/* The policy state and counters (read-only). */
const can_policy_t *hal_socketcan_policy(void);
/* How the ticks went (since hal_init). */
typedef struct {
    uint64_t ticks;             /* hal_wait_next_tick calls */
    uint32_t late;              /* wall clock: the tick's due time had passed before the wait
                                 * (hal_wait_next_tick returned HAL_ERR_TIMEOUT) */
    uint32_t lockstep_timeouts; /* lockstep: the tick's IMU frame did not come within the timeout */
    uint32_t wake_max_us;       /* wall clock: the latest wake-up after a tick's due time (the
                                 * jitter; a late tick counts how late it was) */
    uint64_t wake_sum_us;       /* their sum: the mean is wake_sum_us / ticks */
} hal_socketcan_timing_t;
void hal_socketcan_timing(hal_socketcan_timing_t *out);

/* Send exit motor mode to every drive and close the socket. */
void hal_socketcan_shutdown(void);

#endif /* HAL_SOCKETCAN_H */
