/* fw_estimator.c - joint state from hip encoders and IMU, stance leg bookkeeping and stance swap */
/* SPDX-License-Identifier: MIT */
#include "firmware/fw_estimator.h"

#include "firmware/ctl.h"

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

q2_29_t fw_est_leg_angle_wrap(q2_29_t theta3_rad, q2_29_t phi_rad)
{
    const int64_t d = ((int64_t)theta3_rad - (int64_t)phi_rad); /* Q2.29, |d| < 8 */
    return fx_wrap_pi_q3_28((int32_t)ctl_round_shift64(d, 1u));
}

/* |d| < 2^32: d = dh 2^16 + dl, |dh| <= 2^16, 0 <= dl < 2^16, two SMULLs (exact; 0 < ds <
 * 2^31 for a validated gait, so |dh ds 2^16| < 2^63); sum = prod + 2^24 as
 * fw_est_phase_of_sum wants it (prod < 2^63 - 2^32: no overflow) */
q1_30_t fw_est_phase_wide(q2_29_t theta1_rad, q2_29_t theta1_plus_rad, q5_26_t ds_dtheta1_per_rad)
{
    const int64_t d = (int64_t)theta1_rad - (int64_t)theta1_plus_rad;
    int32_t dh = (int32_t)(d >> 16), dl = (int32_t)(d & 0xFFFF), ds = ds_dtheta1_per_rad;
    FW_EST_OPAQUE(dh);
    FW_EST_OPAQUE(dl);
    FW_EST_OPAQUE(ds);
    return fw_est_phase_of_sum((int64_t)dh * (int64_t)ds * 65536 + (int64_t)dl * (int64_t)ds + ((int64_t)1 << 24));
}

bool fw_est_update(fw_est_t *est, const gait_fx_t *gait, const hal_sensors_t *sensors,
                   uint32_t debounce_ticks, q1_30_t swap_phase_min)
{
    return fw_est_update_inline(est, gait, sensors, &debounce_ticks, &swap_phase_min, NULL);
}

int64_t fw_est_swap_theta1_min(const gait_fx_t *gait, q1_30_t swap_phase_min)
{
    if (fw_est_phase(gait, INT32_MAX) < swap_phase_min) return (int64_t)INT32_MAX + 1;
    int64_t lo = INT32_MIN, hi = INT32_MAX; /* phase(hi) >= min; the answer in [lo, hi] */
    for (int i = 0; i < 33 && lo < hi; i++) {
        const int64_t mid = lo + (hi - lo) / 2;
        if (fw_est_phase(gait, (q2_29_t)mid) >= swap_phase_min) hi = mid;
        else lo = mid + 1;
    }
    return hi;
}
