/* fw_supervisor.h - the supervisor's checks, each returning a fault code (FW_FAULT_NONE when healthy) */
/* SPDX-License-Identifier: MIT */
#ifndef FW_SUPERVISOR_H
#define FW_SUPERVISOR_H

#include <stdbool.h>
#include <stdint.h>

#include "fw.h"

/* The two checks fw_step runs every tick, inline (the calls were a tenth of their cost). */

/* a in [-pi, pi): one unsigned compare (a + pi in [0, 2 pi), 2 pi < 2^32) */
static inline bool fw_sup_angle_ok(q2_29_t a)
{
    return (uint32_t)a + (uint32_t)FX_PI_Q2_29 < 2u * (uint32_t)FX_PI_Q2_29;
}

static inline bool fw_sup_channel_ok(const hal_channel_t *c) { return c->valid && fw_sup_angle_ok(c->angle_rad); }

static inline uint32_t fw_sup_max_u32(uint32_t a, uint32_t b) { return a > b ? a : b; }

/* Valid flags, angle range [-pi, pi), age (stale), drive fault codes. Invalid (any
 * channel, or the contact switches) outranks stale (any channel), which outranks a drive
 * fault. Straight-line: the per-tick cost of a healthy tick. */
static inline uint32_t fw_sup_check_sensors(const fw_config_t *cfg, const hal_sensors_t *sensors)
{
    const hal_channel_t *a = &sensors->hip[HAL_LEG_A], *b = &sensors->hip[HAL_LEG_B], *p = &sensors->imu_pitch;
    if (!(fw_sup_channel_ok(a) && fw_sup_channel_ok(b) && fw_sup_channel_ok(p) && sensors->contact_valid))
        return FW_FAULT_SENSOR_INVALID;
    const uint64_t stale_us = (uint64_t)cfg->stale_limit_ticks * (uint64_t)cfg->tick_us;
    if ((uint64_t)fw_sup_max_u32(fw_sup_max_u32(a->age_us, b->age_us), p->age_us) > stale_us)
        return FW_FAULT_SENSOR_STALE;
    if ((sensors->drive_fault[HAL_LEG_A] | sensors->drive_fault[HAL_LEG_B]) != 0u) return FW_FAULT_DRIVE;
    return FW_FAULT_NONE;
}

/* The missed-tick flag and the time stamp step since the previous call; updates the
 * stored time stamp and clears the flag. */
static inline uint32_t fw_sup_check_time(fw_t *fw, uint64_t now_us)
{
    uint32_t f = FW_FAULT_NONE;
    if (fw->missed_tick) f = FW_FAULT_DEADLINE;
    if (fw->have_last_now) {
        /* more than 1.5 periods since the previous step: a tick was skipped; or time went back */
        if (now_us < fw->last_now_us) f = FW_FAULT_DEADLINE;
        else if (2u * (now_us - fw->last_now_us) > 3u * (uint64_t)fw->cfg.tick_us) f = FW_FAULT_DEADLINE;
    }
    fw->missed_tick = false;
    fw->last_now_us = now_us;
    fw->have_last_now = true;
    return f;
}

/* Torso pitch and hip height (q estimated). */
uint32_t fw_sup_check_fall(const fw_config_t *cfg, const q2_29_t q_rad[3]);
/* The same with cos(theta1) (Q1.30) already computed by the caller. Inline (every WALK
 * tick): |theta3| > limit as two compares (0 < limit <= pi, so -limit fits; the same
 * answer as fx_abs, which saturates INT32_MIN). */
static inline uint32_t fw_sup_check_fall_cos(const fw_config_t *cfg, const q2_29_t q_rad[3], q1_30_t cos_theta1)
{
    if (q_rad[2] > cfg->pitch_limit_rad || q_rad[2] < -cfg->pitch_limit_rad) return FW_FAULT_FALL_PITCH;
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
