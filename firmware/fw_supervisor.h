/* fw_supervisor.h - the supervisor's checks, each returning a fault code (FW_FAULT_NONE when healthy) */
/* SPDX-License-Identifier: MIT */
#ifndef FW_SUPERVISOR_H
#define FW_SUPERVISOR_H

#include <stdbool.h>
#include <stdint.h>

#include "firmware/fw.h"

/* The two checks fw_step runs every tick, inline (a call would be a tenth of their cost). */

/* a in [-pi, pi): one unsigned compare (fw_estimator.h) */
static inline bool fw_sup_angle_ok(q2_29_t a) { return fw_est_angle_in_range(a); }

static inline bool fw_sup_channel_ok(const hal_channel_t *c) { return c->valid && fw_sup_angle_ok(c->angle_rad); }

/* x in [-lim, lim] as one unsigned compare: x + lim in [0, 2 lim] modulo 2^32. Exact for
 * 0 < lim < 2^31: in range the sum is 0 .. 2 lim < 2^32; below -lim it is in
 * [2^31 + lim, 2^32), above lim in (2 lim, 2^31 + lim), both above 2 lim. */
static inline bool fw_sup_in_sym_range(int32_t x, int32_t lim)
{
    return (uint32_t)x + (uint32_t)lim <= 2u * (uint32_t)lim;
}

/* Valid flags, angle range [-pi, pi), age (stale), drive fault codes. Invalid (any
 * channel, or the contact switches) outranks stale (any channel), which outranks a drive
 * fault. The healthy tick's cost: one compare and branch per flag, angle and age.
 * Stale: age_us > stale_limit_ticks * tick_us, the product formed once (fw_init) as
 * fw_t.stale_limit_us, saturated at UINT32_MAX: the same decision for every uint32 age
 * (a product beyond UINT32_MAX is exceeded by no age, nor is UINT32_MAX); the three ages
 * compared one by one instead of their maximum (max > L exactly when one of them is). */
static inline uint32_t fw_sup_check_sensors(const fw_t *fw, const hal_sensors_t *sensors)
{
    const hal_channel_t *a = &sensors->hip[HAL_LEG_A], *b = &sensors->hip[HAL_LEG_B], *p = &sensors->imu_pitch;
    /* the four flags and-ed (one branch), then the angles */
    if (!(a->valid & b->valid & p->valid & sensors->contact_valid)) return FW_FAULT_SENSOR_INVALID;
    if (!(fw_sup_angle_ok(a->angle_rad) && fw_sup_angle_ok(b->angle_rad) && fw_sup_angle_ok(p->angle_rad)))
        return FW_FAULT_SENSOR_INVALID;
    const uint32_t stale_us = fw->stale_limit_us;
    if (a->age_us > stale_us || b->age_us > stale_us || p->age_us > stale_us) return FW_FAULT_SENSOR_STALE;
    if ((sensors->drive_fault[HAL_LEG_A] | sensors->drive_fault[HAL_LEG_B]) != 0u) return FW_FAULT_DRIVE;
    return FW_FAULT_NONE;
}

/* The missed-tick flag and the time stamp step since the previous call (none at the first
 * call); updates the stored time stamp and clears the flag. A deadline miss: the time went
 * back (now_us < last), or 2 (now_us - last) > 3 tick_us, that product in uint64_t (so it
 * is 2 x the step modulo 2^63 that counts). Made from one 64-bit subtraction: its borrow is
 * now_us < last; else with x = the step mod 2^63 (its bit 63 cleared), 2 x > 3 tick_us
 * exactly when x > floor(3 tick_us / 2) = fw_t.step_limit_us (integers: 2 x > T iff
 * x > floor(T / 2)); tick_us <= 100000 (validated), so that limit fits 32 bits. */
static inline uint32_t fw_sup_check_time(fw_t *fw, uint64_t now_us)
{
    uint32_t f = fw->missed_tick ? FW_FAULT_DEADLINE : FW_FAULT_NONE;
    if (fw->have_last_now) {
        const uint64_t last_us = fw->last_now_us, step_us = now_us - last_us;
        const uint32_t step_hi = (uint32_t)(step_us >> 32) & 0x7FFFFFFFu; /* bits 32..62 */
        if (now_us < last_us || step_hi != 0u || (uint32_t)step_us > fw->step_limit_us) f = FW_FAULT_DEADLINE;
    }
    fw->missed_tick = false;
    fw->last_now_us = now_us;
    fw->have_last_now = true;
    return f;
}

/* Torso pitch and hip height (q estimated), with cos(theta1) (Q1.30) already computed by the caller. Inline (every WALK
 * tick): |theta3| > limit as one unsigned compare (fw_sup_in_sym_range: 0 < limit <= pi
 * < 2^31 in Q2.29; the same answer as fx_abs, which saturates INT32_MIN, against the
 * limit). */
static inline uint32_t fw_sup_check_fall_cos(const fw_config_t *cfg, const q2_29_t q_rad[3], q1_30_t cos_theta1)
{
    if (!fw_sup_in_sym_range(q_rad[2], cfg->pitch_limit_rad)) return FW_FAULT_FALL_PITCH;
    /* hip height r cos(theta1) below ratio * r */
    if (cos_theta1 < cfg->hip_height_min_ratio) return FW_FAULT_FALL_HEIGHT;
    return FW_FAULT_NONE;
}
/* Count a (non-)saturated tick; FW_FAULT_TORQUE_LIMIT after too many in a row. Inline
 * (every WALK tick). */
static inline uint32_t fw_sup_check_torque(fw_t *fw, bool saturated)
{
    if (!saturated) {
        fw->sat_run_ticks = 0;
        return FW_FAULT_NONE;
    }
    if (fw->tel.saturated_ticks < UINT32_MAX) fw->tel.saturated_ticks++;
    if (fw->sat_run_ticks < UINT32_MAX) fw->sat_run_ticks++;
    return (fw->sat_run_ticks > fw->cfg.torque_limit_ticks) ? FW_FAULT_TORQUE_LIMIT : FW_FAULT_NONE;
}

#endif /* FW_SUPERVISOR_H */
