/* fw_estimator.c - joint state from hip encoders and IMU, stance leg bookkeeping and stance swap */
/* SPDX-License-Identifier: MIT */
#include "fw_estimator.h"

#include "ctl.h"

void fw_est_init(fw_est_t *est, int32_t stance_leg)
{
    est->stance_leg = (stance_leg == HAL_LEG_B) ? HAL_LEG_B : HAL_LEG_A;
    est->contact_ticks = 0;
    est->swaps = 0;
    for (int i = 0; i < 3; i++) {
        est->q_rad[i] = 0;
        est->dq_rad_s[i] = 0;
    }
    est->s = 0;
}

int32_t fw_est_pick_stance(const hal_sensors_t *sensors)
{
    bool a = sensors->foot_contact[HAL_LEG_A], b = sensors->foot_contact[HAL_LEG_B];
    if (a && !b) return HAL_LEG_A;
    if (b && !a) return HAL_LEG_B;
    /* phi = theta3 - theta_leg: the larger phi, the smaller theta_leg, the further
     * forward that foot is relative to the hip: the leg just landed, the new stance. */
    return (sensors->hip[HAL_LEG_B].angle_rad > sensors->hip[HAL_LEG_A].angle_rad) ? HAL_LEG_B : HAL_LEG_A;
}

/* theta_leg = theta3 - phi wrapped to [-pi, pi); exact when no wrap is needed (the
 * usual case: one 32-bit subtraction without overflow and one unsigned range compare),
 * else wrapped through Q3.28 (one LSB of Q2.29 lost). */
static q2_29_t leg_angle(q2_29_t theta3_rad, q2_29_t phi_rad)
{
    int32_t d32;
    if (!__builtin_sub_overflow(theta3_rad, phi_rad, &d32) &&
        (uint32_t)d32 + (uint32_t)FX_PI_Q2_29 < 2u * (uint32_t)FX_PI_Q2_29)
        return d32; /* d in [-pi, pi) */
    const int64_t d = ((int64_t)theta3_rad - (int64_t)phi_rad); /* Q2.29, |d| < 8 */
    return fx_wrap_pi_q3_28((int32_t)ctl_round_shift64(d, 1u));
}

/* fx_sub (saturating a - b) without the call: the overflow flag of one 32-bit subtraction;
 * on overflow the true difference has a's sign */
static inline int32_t sub_sat(int32_t a, int32_t b)
{
    int32_t d;
    if (__builtin_sub_overflow(a, b, &d)) return a < 0 ? INT32_MIN : INT32_MAX;
    return d;
}

/* An empty asm that hides a value's range from the optimiser (no instruction), so that the
 * product below stays one SMULL (GCC 12 otherwise may widen an operand it knows bounds of). */
#define OPAQUE(x) __asm__("" : "+r"(x))

/* s = ctl_phase(gait, theta1) (ctl_bezier.c), the same value without its two calls:
 * prod = (theta1 - theta1_plus) ds/dtheta1 (Q.55, < 2^63 - 2^32 for any int32 inputs, so
 * prod + 2^24 cannot overflow); for prod > 0 the half-up rounding equals
 * ctl_round_shift64's ties-away one. The difference is formed in 32 bits when it fits
 * (theta1 in [-pi, pi) and a theta1_plus inside Q2.29's range leave it within +-4 rad in
 * practice: one SMULL), else in 64 bits. */
/* prod (Q.55) -> s: clamped to [0, 1], rounded half up */
static inline q1_30_t phase_of(int64_t prod)
{
    if (prod <= 0) return 0;
    const int64_t s = (prod + ((int64_t)1 << 24)) >> 25;
    return s > (int64_t)FX_ONE_Q1_30 ? FX_ONE_Q1_30 : (q1_30_t)s;
}

/* the difference beyond int32 (never near the gait). |d| < 2^32: d = dh 2^16
 * + dl, |dh| <= 2^16, 0 <= dl < 2^16, two SMULLs (exact; 0 < ds < 2^31 for a validated
 * gait, so |dh ds 2^16| < 2^63) */
static inline __attribute__((always_inline)) q1_30_t phase_wide(const gait_fx_t *gait, q2_29_t theta1_rad)
{
    const int64_t d = (int64_t)theta1_rad - (int64_t)gait->theta1_plus_rad;
    int32_t dh = (int32_t)(d >> 16), dl = (int32_t)(d & 0xFFFF), ds = gait->ds_dtheta1_per_rad;
    OPAQUE(dh);
    OPAQUE(dl);
    OPAQUE(ds);
    return phase_of((int64_t)dh * (int64_t)ds * 65536 + (int64_t)dl * (int64_t)ds);
}

static inline __attribute__((always_inline)) q1_30_t phase(const gait_fx_t *gait, q2_29_t theta1_rad)
{
    int32_t d32, ds = gait->ds_dtheta1_per_rad;
    if (__builtin_expect(__builtin_sub_overflow(theta1_rad, gait->theta1_plus_rad, &d32), 0))
        return phase_wide(gait, theta1_rad);
    OPAQUE(d32);
    OPAQUE(ds);
    return phase_of((int64_t)d32 * (int64_t)ds);
}

static void relabel(fw_est_t *est, const gait_fx_t *gait, const hal_sensors_t *sn)
{
    int32_t st = est->stance_leg, sw = 1 - est->stance_leg;
    q2_29_t th3 = sn->imu_pitch.angle_rad;
    q5_26_t dth3 = sn->imu_pitch.rate_rad_s;
    est->q_rad[0] = leg_angle(th3, sn->hip[st].angle_rad);   /* theta1 = theta3 - phi_st */
    est->q_rad[1] = leg_angle(th3, sn->hip[sw].angle_rad);   /* theta2 = theta3 - phi_sw */
    est->q_rad[2] = th3;
    est->dq_rad_s[0] = sub_sat(dth3, sn->hip[st].rate_rad_s);
    est->dq_rad_s[1] = sub_sat(dth3, sn->hip[sw].rate_rad_s);
    est->dq_rad_s[2] = dth3;
    est->s = phase(gait, est->q_rad[0]);
}

/* Swap now: the swing foot's switch closed while the stance foot's opened in the same tick
 * (both switches say the legs exchanged support: a rigid impact lifts the old stance foot at
 * once), or the swing switch has read closed for debounce_ticks (e.g. a switch that reads the
 * landing late); either needs s >= swap_phase_min. The mid-stance graze (stance foot still
 * down, s ~ 0.5) and a single noisy reading (stance foot still down) wait for the debounce. */
static bool landed(const fw_est_t *est, const hal_sensors_t *sn, uint32_t debounce_ticks,
                   q1_30_t swap_phase_min)
{
    if (est->s < swap_phase_min) return false;
    bool exchanged = sn->foot_contact[1 - est->stance_leg] && !sn->foot_contact[est->stance_leg];
    return exchanged || est->contact_ticks >= debounce_ticks;
}

bool fw_est_update(fw_est_t *est, const gait_fx_t *gait, const hal_sensors_t *sensors,
                   uint32_t debounce_ticks, q1_30_t swap_phase_min)
{
    relabel(est, gait, sensors);
    int32_t sw = 1 - est->stance_leg;
    if (sensors->foot_contact[sw]) {
        if (est->contact_ticks < UINT32_MAX) est->contact_ticks++;
    } else {
        est->contact_ticks = 0;
    }
    if (!landed(est, sensors, debounce_ticks, swap_phase_min)) return false;
    /* the swing foot has landed: it becomes the stance leg (the impact relabelling) */
    est->stance_leg = sw;
    est->contact_ticks = 0;
    if (est->swaps < UINT32_MAX) est->swaps++;
    /* relabel with the new labels: theta1 and theta2 (and their rates) exchange places,
     * exactly the values relabel() would compute (same inputs, same functions); s anew */
    const q2_29_t q0 = est->q_rad[0];
    const q5_26_t dq0 = est->dq_rad_s[0];
    est->q_rad[0] = est->q_rad[1];
    est->q_rad[1] = q0;
    est->dq_rad_s[0] = est->dq_rad_s[1];
    est->dq_rad_s[1] = dq0;
    est->s = phase(gait, est->q_rad[0]);
    return true;
}
