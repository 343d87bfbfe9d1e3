/* bench_slow.c - MCU bench image: fw_step on WALK ticks of the recorded walk with large output errors (the law's wide-numerator path), for the icount plugin */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "tests/mcu/bench_mark.h"
#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "host_sim/pil_fw_replay.h"
#include "host_sim/pil_vectors.h"
#include "hal/mcu/semihost.h"

/*
 * The trace's ticks never take the law's slow paths (bench_fw). This image replays the same
 * trace, and on every 10th tick in WALK it measures fw_step once more on a copy of the
 * firmware (the same state as the real one before that tick) with the sensors moved: the torso
 * 0.45 rad back (pitch - 0.45, inside the 1 rad fall limit) and the swing leg 0.7 rad back of
 * its reference (theta1 kept). The outputs' errors then give |v| near 45 and 70 rad/s^2 and,
 * on most ticks, a Cramer numerator of 64 or more (|u| >= 64 / |det Lg Lf h|), which the law
 * normalises before scaling by 1 / det (div_wide, ctl_fast.c); the torques saturate at
 * u_max. Window 0 is empty (marker overhead); every other window is one such step. After it,
 * outside the window, the law is evaluated again on the copy's estimate and the numerators
 * recomputed from its Lg Lf h and w = v - Lf^2 h (the law's own integers): the window is tagged
 * when they took that path (bench.sh prints the tagged ones), and the image prints how many.
 */
static fw_t g_fw, g_copy;
static volatile int32_t g_sink;

/* v - Lf^2 h saturated to int32, as the law's command() forms w */
static int32_t w_of(const ctl_out_t *o, int k)
{
    const int64_t w = (int64_t)o->v_rad_s2[k] - o->lf2h_rad_s2[k];
    return w > INT32_MAX ? INT32_MAX : w < INT32_MIN ? INT32_MIN : (int32_t)w;
}

/* does the law take its wide-numerator path here? Its Cramer numerators (Q16.47) rounded to
 * Q6.25 do not both fit int32 (ctl_fast.c) */
static bool takes_wide(const ctl_out_t *o)
{
    const int32_t w0 = w_of(o, 0), w1 = w_of(o, 1);
    const int64_t n0 = (int64_t)o->lglfh[1][1] * w0 - (int64_t)o->lglfh[0][1] * w1;
    const int64_t n1 = (int64_t)o->lglfh[0][0] * w1 - (int64_t)o->lglfh[1][0] * w0;
    const int64_t lim = (int64_t)1 << 53; /* |round(n / 2^22)| < 2^31 */
    return !(n0 + ((int64_t)1 << 21) < lim && n0 + ((int64_t)1 << 21) >= -lim && n1 + ((int64_t)1 << 21) < lim &&
             n1 + ((int64_t)1 << 21) >= -lim);
}

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK)
        return 2;
    bench_begin();
    bench_end();
    uint32_t walk = 0, windows = 0, walked = 0, divided = 0;
    for (uint32_t k = 0; k < pil_fw_count; k++) {
        const pil_fw_vec_t *v = &pil_fw_vec[k];
        hal_sensors_t sn;
        (void)pil_fw_inputs(&g_fw, v, &sn);
        q9_22_t tau[HAL_NLEGS];
        if (g_fw.tel.state == FW_STATE_WALK && walk++ % 10u == 0u) {
            g_copy = g_fw;
            hal_sensors_t moved = sn;
            const int32_t st = g_fw.est.stance_leg, sw = 1 - st;
            /* theta3 = pitch, theta1 = pitch - phi_st, theta2 = pitch - phi_sw: the torso
             * 0.45 rad back with theta1 kept (phi_st back too), theta2 0.7 rad back */
            moved.imu_pitch.angle_rad -= FX_Q2_29(0.45);
            moved.hip[st].angle_rad -= FX_Q2_29(0.45);
            moved.hip[sw].angle_rad += FX_Q2_29(0.25);
            bench_begin();
            const fw_state_t st2 = fw_step(&g_copy, &moved, v->now_us, tau);
            bench_end();
            windows++;
            if (st2 == FW_STATE_WALK) {
                walked++;
                ctl_trig_t trig;
                ctl_out_t o;
                ctl_trig(g_copy.est.q_rad, &trig);
                if (ctl_law_fast(&g_copy.prep, &g_copy.est.x, &trig, &o) == CTL_OK &&
                    takes_wide(&o)) {
                    bench_tag();
                    divided++;
                }
            }
            g_sink = tau[0] ^ tau[1];
        }
        (void)fw_step(&g_fw, &sn, v->now_us, tau);
        g_sink = tau[0] ^ tau[1];
    }
    semihost_puts("bench slow: ");
    semihost_put_u32(windows);
    semihost_puts(" windows, ");
    semihost_put_u32(walked);
    semihost_puts(" in WALK, ");
    semihost_put_u32(divided);
    semihost_puts(" of them with a wide numerator\n");
    return 0;
}
