/* bench_ref.c - MCU bench image: the float/double twin controller (host_sim/ref_ctl.c) per step, for the icount plugin */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "tests/mcu/bench_mark.h"
#include "host_sim/ref_ctl.h"
#include "hal/mcu/semihost.h"

/*
 * The same control step as fw_step's law (HZD, PD 100/20, saturation at 65 N m) in ref_real_t:
 * float on the M4F (-DREF_CTL_FLOAT, hardware FPv4-SP), double on the M3 (libgcc soft float).
 * Window 0 is empty; windows 1..N one ref_ctl_step each, on walking-range states.
 */
#define BENCH_N 8u
#define R(x) ((ref_real_t)(x))
static const ref_real_t k_q_rad[BENCH_N][3] = {
    {R(0.20), R(-0.20), R(0.10)}, {R(-0.25), R(0.22), R(0.05)}, {R(0.05), R(-0.05), R(-0.10)},
    {R(0.30), R(-0.35), R(0.20)}, {R(-0.10), R(0.40), R(0.00)}, {R(0.00), R(0.00), R(0.30)},
    {R(0.45), R(-0.45), R(-0.25)}, {R(-0.40), R(0.10), R(0.15)}};
static const ref_real_t k_dq_rad_s[BENCH_N][3] = {
    {R(-1.2), R(2.0), R(0.1)}, {R(-0.8), R(1.5), R(-0.3)}, {R(-1.5), R(0.5), R(0.4)}, {R(-0.5), R(3.0), R(-0.2)},
    {R(-2.0), R(-1.0), R(0.0)}, {R(-0.1), R(0.0), R(0.0)}, {R(-1.0), R(4.0), R(1.0)}, {R(-1.8), R(-2.5), R(-0.6)}};

/* A symmetric walking gait of degree 5: torso leaning forward 0.1 rad, swing leg from
 * -theta1_plus to -theta1_minus (values of the order of the book gait; the cost of a step
 * does not depend on them). */
static const ref_gait_t k_gait = {
    5,
    {{R(0.10), R(0.10), R(0.12), R(0.12), R(0.10), R(0.10), R(0.0)},
     {R(0.28), R(0.20), R(0.05), R(-0.05), R(-0.20), R(-0.28), R(0.0)}},
    R(-0.28),
    R(0.28),
};

static volatile ref_real_t g_sink;

int main(void)
{
    ref_ctl_cfg_t cfg;
    ref_ctl_cfg_default(&cfg);
    bench_begin();
    bench_end();
    for (uint32_t k = 0; k < BENCH_N; k++) {
        ref_real_t u[2];
        bench_begin();
        const int rc = ref_ctl_step(&k_gait, &cfg, k_q_rad[k], k_dq_rad_s[k], u, 0);
        bench_end();
        g_sink = u[0] + u[1] + (ref_real_t)rc;
    }
    semihost_puts("bench ref: 8 windows\n");
    return 0;
}
