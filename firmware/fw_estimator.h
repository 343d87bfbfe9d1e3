/* fw_estimator.h - joint state from hip encoders and IMU, stance leg bookkeeping and stance swap */
/* SPDX-License-Identifier: MIT */
#ifndef FW_ESTIMATOR_H
#define FW_ESTIMATOR_H

#include <stdbool.h>
#include <stdint.h>

#include "../hal/hal.h"
#include "../model/fx.h"
#include "gait.h"

typedef struct {
    /* stance_leg .. swaps in the order of fw_telemetry_t's stance_leg .. stance_swaps
     * (fw_step copies them as one block; static assertions in fw.c) */
    int32_t stance_leg;       /* HAL_LEG_A or HAL_LEG_B */
    q2_29_t q_rad[3];         /* (theta1, theta2, theta3) */
    q5_26_t dq_rad_s[3];
    q1_30_t s;                /* phase of q (clamped) */
    uint32_t swaps;
    uint32_t contact_ticks;   /* consecutive ticks the swing foot's switch read true */
} fw_est_t;

/* Start with the given stance leg, counters zero. */
void fw_est_init(fw_est_t *est, int32_t stance_leg);

/* The stance leg to start walking on: the only foot in contact, else (both or neither)
 * the leg with the larger encoder angle phi (its foot is further forward). */
int32_t fw_est_pick_stance(const hal_sensors_t *sensors);

/*
 * theta1 = theta3 - phi_st, theta2 = theta3 - phi_sw (wrapped to [-pi, pi)), rates
 * likewise (docs/controller.md, Sensing). Then the swap rule (docs/firmware.md), which
 * needs s >= swap_phase_min and either
 *   - the two switches agree that support changed: swing foot's closed AND stance foot's
 *     open in this tick (a landing: the rigid impact lifts the old stance foot at once):
 *     swap on this first tick; or
 *   - the swing foot's switch has read true for debounce_ticks consecutive ticks (the
 *     fallback when the stance foot's switch stays closed).
 * On a swap the legs exchange roles and q, dq, s are recomputed with the new labels.
 * Returns true on a swap. Sensors must have been checked valid by the caller. (fw_step's
 * IDLE path starts from fw_est_pick_stance, whose stance foot is never the only open one,
 * so with debounce_ticks = UINT32_MAX it never swaps.)
 */
bool fw_est_update(fw_est_t *est, const gait_fx_t *gait, const hal_sensors_t *sensors,
                   uint32_t debounce_ticks, q1_30_t swap_phase_min);

#endif /* FW_ESTIMATOR_H */
