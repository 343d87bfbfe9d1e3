/* bench_fw.c - MCU bench image: fw_step per tick of the recorded walk inside bench windows, WALK ticks tagged, for the icount plugin */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "bench_mark.h"
#include "fw.h"
#include "gaits.h"
#include "pil_fw_replay.h"
#include "pil_vectors.h"
#include "semihost.h"

/*
 * Window 0 is empty (marker overhead, subtracted by tests/mcu/bench.sh); window k+1 is
 * fw_step on tick k of the PIL trace (the same inputs as pil_fw, so every branch the walk
 * takes - INIT, IDLE, WALK, stance swaps - is measured). After a window whose tick ended in
 * WALK, bench_tag() tells the plugin so (icount tag <window>).
 */
static fw_t g_fw;
static volatile int32_t g_sink;

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK)
        return 2;
    bench_begin();
    bench_end();
    for (uint32_t k = 0; k < pil_fw_count; k++) {
        const pil_fw_vec_t *v = &pil_fw_vec[k];
        if ((v->flags & PIL_FW_CMD_WALK) != 0u)
            (void)fw_command(&g_fw, FW_CMD_WALK);
        hal_sensors_t sn;
        pil_fw_unpack(v, &sn);
        q9_22_t tau[HAL_NLEGS];
        const uint64_t now_us = v->now_us;
        bench_begin();
        const fw_state_t st = fw_step(&g_fw, &sn, now_us, tau);
        bench_end();
        if (st == FW_STATE_WALK)
            bench_tag();
        g_sink = tau[0] ^ tau[1];
    }
    semihost_puts("bench fw: ");
    semihost_put_u32(pil_fw_count);
    semihost_puts(" windows\n");
    return 0;
}
