/* bench_qddot.c - MCU bench image: model_fx_qddot inside bench_begin/bench_end windows, for the icount plugin */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "tests/mcu/bench_mark.h"
#include "model/model_fx.h"
#include "hal/mcu/semihost.h"

/* Window 0 is empty (the marker overhead, subtracted by tests/mcu/bench.sh); windows 1..N
 * each hold one model_fx_qddot call on a state in the walking range (stance leg, swing leg,
 * torso angles; rates; hip torques). Constants only: no generated table, so the image's size
 * is the control path's. */
#define BENCH_N 8u
static const q2_29_t k_q_rad[BENCH_N][3] = {
    {FX_Q2_29(0.20), FX_Q2_29(-0.20), FX_Q2_29(0.10)}, {FX_Q2_29(-0.25), FX_Q2_29(0.22), FX_Q2_29(0.05)},
    {FX_Q2_29(0.05), FX_Q2_29(-0.05), FX_Q2_29(-0.10)}, {FX_Q2_29(0.30), FX_Q2_29(-0.35), FX_Q2_29(0.20)},
    {FX_Q2_29(-0.10), FX_Q2_29(0.40), FX_Q2_29(0.00)}, {FX_Q2_29(0.00), FX_Q2_29(0.00), FX_Q2_29(0.30)},
    {FX_Q2_29(0.45), FX_Q2_29(-0.45), FX_Q2_29(-0.25)}, {FX_Q2_29(-0.40), FX_Q2_29(0.10), FX_Q2_29(0.15)}};
static const q5_26_t k_dq_rad_s[BENCH_N][3] = {
    {FX_Q5_26(-1.2), FX_Q5_26(2.0), FX_Q5_26(0.1)}, {FX_Q5_26(-0.8), FX_Q5_26(1.5), FX_Q5_26(-0.3)},
    {FX_Q5_26(-1.5), FX_Q5_26(0.5), FX_Q5_26(0.4)}, {FX_Q5_26(-0.5), FX_Q5_26(3.0), FX_Q5_26(-0.2)},
    {FX_Q5_26(-2.0), FX_Q5_26(-1.0), FX_Q5_26(0.0)}, {FX_Q5_26(0.0), FX_Q5_26(0.0), FX_Q5_26(0.0)},
    {FX_Q5_26(-1.0), FX_Q5_26(4.0), FX_Q5_26(1.0)}, {FX_Q5_26(-1.8), FX_Q5_26(-2.5), FX_Q5_26(-0.6)}};
static const q9_22_t k_u_nm[BENCH_N][2] = {
    {FX_Q9_22(10.0), FX_Q9_22(-5.0)}, {FX_Q9_22(-20.0), FX_Q9_22(12.0)}, {FX_Q9_22(0.0), FX_Q9_22(0.0)},
    {FX_Q9_22(40.0), FX_Q9_22(-30.0)}, {FX_Q9_22(-65.0), FX_Q9_22(65.0)}, {FX_Q9_22(5.0), FX_Q9_22(5.0)},
    {FX_Q9_22(-3.0), FX_Q9_22(25.0)}, {FX_Q9_22(15.0), FX_Q9_22(-45.0)}};

static volatile int32_t g_sink;

int main(void)
{
    bench_begin();
    bench_end();
    for (uint32_t k = 0; k < BENCH_N; k++) {
        q8_23_t ddq[3];
        bench_begin();
        const model_fx_err_t rc = model_fx_qddot(&MODEL_FX_PARAMS_DEFAULT, k_q_rad[k], k_dq_rad_s[k], k_u_nm[k], ddq);
        bench_end();
        g_sink = ddq[0] ^ ddq[1] ^ ddq[2] ^ (int32_t)rc;
    }
    semihost_puts("bench qddot: ");
    semihost_put_u32(BENCH_N);
    semihost_puts(" windows\n");
    return 0;
}
