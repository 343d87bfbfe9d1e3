/* fw_estimator.h - joint state from hip encoders and IMU, stance leg bookkeeping and stance swap */
/* SPDX-License-Identifier: MIT */
#ifndef FW_ESTIMATOR_H
#define FW_ESTIMATOR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"
#include "model/fx.h"
#include "firmware/ctl.h"
#include "firmware/gait.h"

typedef struct {
    /* stance_leg .. swaps in the order of fw_telemetry_t's stance_leg .. stance_swaps
     * (fw_step copies them as one block; static assertions in fw.c) */
    int32_t stance_leg;       /* HAL_LEG_A or HAL_LEG_B */
    union {                   /* the law's ctl_state_t, x, and its fields by name */
        ctl_state_t x;
        struct {
            q2_29_t q_rad[3]; /* (theta1, theta2, theta3) */
            q5_26_t dq_rad_s[3];
            q1_30_t s;        /* phase of q (clamped) */
        };
    };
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

/* The least theta1 (Q2.29, as int64) whose phase fw_est_phase is >= swap_phase_min, or
 * INT32_MAX + 1 when none is: the swap rule's phase test as an angle compare (fw_init). A
 * bisection over int32 (32 steps). */
int64_t fw_est_swap_theta1_min(const gait_fx_t *gait, q1_30_t swap_phase_min);

/* ---- fw_est_update's body, inline: fw_step's WALK path runs it without the call (no
 * argument moves, saved registers or reloads of fw's fields); fw_est_update is the same
 * code out of line. The cold paths (a leg angle that wraps, a phase difference beyond
 * int32) stay out of line in fw_estimator.c. ---- */

/* An empty asm that hides a value from the optimiser (no instruction): below, so that the
 * phase product stays one SMULL / SMLAL (GCC 12 otherwise may widen an operand it knows
 * bounds of), and so that pi is one register constant (GCC would load pi and 2 pi - 1). */
#define FW_EST_OPAQUE(x) __asm__("" : "+r"(x))

/* a in [-pi, pi) (Q2.29): one unsigned compare, a + pi in [0, 2 pi) (2 pi < 2^32), with
 * 2 pi = pi << 1 exactly (FX_PI_Q2_29 = 1686629713, 2 x that = 0xC90FDAA2) */
static inline bool fw_est_angle_in_range(q2_29_t a)
{
    uint32_t pi = (uint32_t)FX_PI_Q2_29;
    FW_EST_OPAQUE(pi);
    return (uint32_t)a + pi < (pi << 1);
}

/* theta3 - phi wrapped to [-pi, pi) through Q3.28 (one LSB of Q2.29 lost): the case of
 * fw_est_leg_angle that needs a wrap */
q2_29_t fw_est_leg_angle_wrap(q2_29_t theta3_rad, q2_29_t phi_rad);

/* theta_leg = theta3 - phi wrapped to [-pi, pi); exact when no wrap is needed (the
 * usual case: one 32-bit subtraction without overflow and one unsigned range compare),
 * else fw_est_leg_angle_wrap. */
static inline q2_29_t fw_est_leg_angle(q2_29_t theta3_rad, q2_29_t phi_rad)
{
    int32_t d32;
    if (__builtin_expect(!__builtin_sub_overflow(theta3_rad, phi_rad, &d32) && fw_est_angle_in_range(d32), 1))
        return d32; /* d in [-pi, pi) */
    return fw_est_leg_angle_wrap(theta3_rad, phi_rad);
}

/* fx_sub (saturating a - b) without the call: the overflow flag of one 32-bit subtraction;
 * on overflow the true difference has a's sign */
static inline int32_t fw_est_sub_sat(int32_t a, int32_t b)
{
    int32_t d;
    if (__builtin_sub_overflow(a, b, &d)) return a < 0 ? INT32_MIN : INT32_MAX;
    return d;
}

/*
 * s = ctl_phase(gait, theta1) (ctl_bezier.c), the same value without its two calls:
 * prod = (theta1 - theta1_plus) ds/dtheta1 (Q8.55, < 2^63 - 2^32 for any int32 inputs),
 * s = 0 for prod <= 0, else (prod + 2^24) >> 25 clamped at 1 (for prod > 0 the half-up
 * rounding equals ctl_round_shift64's ties-away one). From sum = prod + 2^24 (one SMLAL;
 * no overflow by the bound above) that is: sum in [0, 2^55) (its high word, unsigned,
 * below 2^23): sum >> 25, in [0, 2^30) (a prod <= 0 lands here only with sum <= 2^24,
 * giving 0, as it must); sum < 0 (so prod < 0): 0; sum >= 2^55 (so prod > 0 and
 * sum >> 25 >= 2^30): 1.
 */
static inline q1_30_t fw_est_phase_of_sum(int64_t sum)
{
    if (__builtin_expect((uint32_t)((uint64_t)sum >> 32) < (1u << 23), 1))
        return (q1_30_t)(uint32_t)((uint64_t)sum >> 25);
    return sum < 0 ? 0 : FX_ONE_Q1_30;
}

/* The phase when theta1 - theta1_plus does not fit int32 (never near the gait) */
q1_30_t fw_est_phase_wide(q2_29_t theta1_rad, q2_29_t theta1_plus_rad, q5_26_t ds_dtheta1_per_rad);

/* The difference is formed in 32 bits when it fits (theta1 in [-pi, pi) and a theta1_plus
 * inside Q2.29's range leave it within +-4 rad in practice: one SMLAL), else
 * fw_est_phase_wide. */
static inline q1_30_t fw_est_phase(const gait_fx_t *gait, q2_29_t theta1_rad)
{
    const q2_29_t tp = gait->theta1_plus_rad;
    int32_t d32, ds = gait->ds_dtheta1_per_rad;
    if (__builtin_expect(__builtin_sub_overflow(theta1_rad, tp, &d32), 0)) return fw_est_phase_wide(theta1_rad, tp, ds);
    FW_EST_OPAQUE(d32);
    FW_EST_OPAQUE(ds);
    return fw_est_phase_of_sum((int64_t)d32 * (int64_t)ds + ((int64_t)1 << 24));
}

/* A channel's angle and rate (adjacent words). On Thumb-2 as one LDRD (GCC forms two
 * loads, one with a register offset, for a channel indexed by the stance leg); the asm's
 * memory operand names what it reads. Elsewhere field by field; the same values. */
static inline void fw_est_read_channel(const hal_channel_t *c, q2_29_t *angle_rad, q5_26_t *rate_rad_s)
{
#if defined(__GNUC__) && defined(__thumb2__)
    _Static_assert(offsetof(hal_channel_t, rate_rad_s) == offsetof(hal_channel_t, angle_rad) + sizeof(q2_29_t),
                   "angle, rate adjacent");
    _Static_assert(offsetof(hal_channel_t, angle_rad) == 0, "angle first");
    q2_29_t a;
    q5_26_t r;
    __asm__("ldrd %0, %1, [%2]" : "=r"(a), "=r"(r) : "r"(c), "m"(*c));
    *angle_rad = a;
    *rate_rad_s = r;
#else
    *angle_rad = c->angle_rad;
    *rate_rad_s = c->rate_rad_s;
#endif
}

/* debounce_ticks and swap_phase_min by pointer: read where the swap rule needs them (fw_step
 * passes its configuration's; as values they would be loaded before the relabel and held in
 * registers or spilled across it) */
/* theta1_min: NULL, or the least theta1 whose phase is >= *swap_phase_min
 * (fw_est_swap_theta1_min; the phase is non-decreasing in theta1, so s >= swap_phase_min
 * exactly when theta1 >= it): then the swap rule tests theta1 and the phase is computed once,
 * for the final labels (the same values) */
static inline __attribute__((always_inline)) bool fw_est_update_inline(fw_est_t *est, const gait_fx_t *gait,
                                                                      const hal_sensors_t *sn,
                                                                      const uint32_t *debounce_ticks,
                                                                      const q1_30_t *swap_phase_min,
                                                                      const int64_t *theta1_min)
{
    /* relabel: theta1 = theta3 - phi_st, theta2 = theta3 - phi_sw, rates likewise, s */
    const int32_t st = est->stance_leg, sw = 1 - st;
    const q2_29_t th3 = sn->imu_pitch.angle_rad;
    const q5_26_t dth3 = sn->imu_pitch.rate_rad_s;
    /* each channel's angle and rate read together (before any call of a cold path) */
    q2_29_t phi_st, phi_sw;
    q5_26_t dphi_st, dphi_sw;
    fw_est_read_channel(&sn->hip[st], &phi_st, &dphi_st);
    fw_est_read_channel(&sn->hip[sw], &phi_sw, &dphi_sw);
    est->dq_rad_s[0] = fw_est_sub_sat(dth3, dphi_st);
    est->dq_rad_s[1] = fw_est_sub_sat(dth3, dphi_sw);
    est->dq_rad_s[2] = dth3;
    est->q_rad[0] = fw_est_leg_angle(th3, phi_st);
    est->q_rad[1] = fw_est_leg_angle(th3, phi_sw);
    est->q_rad[2] = th3;
    if (theta1_min == NULL) est->s = fw_est_phase(gait, est->q_rad[0]);
    /* the swing foot's switch: consecutive closed ticks (saturating) */
    const bool sw_closed = sn->foot_contact[sw];
    if (sw_closed) {
        if (est->contact_ticks < UINT32_MAX) est->contact_ticks++;
    } else {
        est->contact_ticks = 0;
    }
    /* Swap now: the swing foot's switch closed while the stance foot's opened in the same
     * tick (both switches say the legs exchanged support: a rigid impact lifts the old
     * stance foot at once), or the swing switch has read closed for debounce_ticks (e.g. a
     * switch that reads the landing late); either needs s >= swap_phase_min. The
     * mid-stance graze (stance foot still down, s ~ 0.5) and a single noisy reading (stance
     * foot still down) wait for the debounce. */
    if (theta1_min != NULL) {
        if (est->q_rad[0] < *theta1_min ||
            !((sw_closed && !sn->foot_contact[st]) || est->contact_ticks >= *debounce_ticks)) {
            est->s = fw_est_phase(gait, est->q_rad[0]);
            return false;
        }
    } else {
        if (est->s < *swap_phase_min) return false;
        if (!((sw_closed && !sn->foot_contact[st]) || est->contact_ticks >= *debounce_ticks)) return false;
    }
    /* the swing foot has landed: it becomes the stance leg (the impact relabelling) */
    est->stance_leg = sw;
    est->contact_ticks = 0;
    if (est->swaps < UINT32_MAX) est->swaps++;
    /* relabel with the new labels: theta1 and theta2 (and their rates) exchange places,
     * exactly the values the relabel above would compute (same inputs, same functions);
     * s anew */
    const q2_29_t q0 = est->q_rad[0];
    const q5_26_t dq0 = est->dq_rad_s[0];
    est->q_rad[0] = est->q_rad[1];
    est->q_rad[1] = q0;
    est->dq_rad_s[0] = est->dq_rad_s[1];
    est->dq_rad_s[1] = dq0;
    est->s = fw_est_phase(gait, est->q_rad[0]);
    return true;
}

#endif /* FW_ESTIMATOR_H */
