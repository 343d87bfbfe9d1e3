/* bench_fw.c - MCU bench image: fw_step per tick of the recorded walk inside bench windows, WALK ticks tagged, for the icount plugin */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "tests/mcu/bench_mark.h"
#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "host_sim/pil_fw_replay.h"
#include "host_sim/pil_vectors.h"
#include "hal/mcu/semihost.h"

/*
 * Window 0 is empty (marker overhead, subtracted by tests/mcu/bench.sh); window k+1 is
 * fw_step on tick k of the PIL trace (the same inputs as pil_fw, so every branch the walk
 * takes - INIT, IDLE, WALK, stance swaps - is measured). After a window whose tick ended in
 * WALK, bench_tag() tells the plugin so (icount tag <window>).
 *
 * RISC-V: minstret is also read around each window (outside the markers). Under -icount
 * shift=0 it counts retired instructions exactly, so the image prints its own count of the WALK
 * ticks (empty window subtracted) - an independent check of the plugin's (check_mcu_rv32.sh).
 */
static fw_t g_fw;
static volatile int32_t g_sink;

#if defined(__riscv)
static inline uint32_t minstret_now(void)
{
    uint32_t v;
    __asm__ volatile("csrr %0, minstret" : "=r"(v)::"memory");
    return v;
}
#endif

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK)
        return 2;
#if defined(__riscv)
    const uint32_t e0 = minstret_now();
#endif
    bench_begin();
    bench_end();
#if defined(__riscv)
    const uint32_t empty_insns = minstret_now() - e0;
    uint32_t walk_n = 0, walk_max = 0;
    uint64_t walk_sum = 0;
#endif
    for (uint32_t k = 0; k < pil_fw_count; k++) {
        const pil_fw_vec_t *v = &pil_fw_vec[k];
        hal_sensors_t sn;
        (void)pil_fw_inputs(&g_fw, v, &sn);
        q9_22_t tau[HAL_NLEGS];
        const uint64_t now_us = v->now_us;
#if defined(__riscv)
        const uint32_t i0 = minstret_now();
#endif
        bench_begin();
        const fw_state_t st = fw_step(&g_fw, &sn, now_us, tau);
        bench_end();
#if defined(__riscv)
        const uint32_t insns = minstret_now() - i0 - empty_insns;
#endif
        if (st == FW_STATE_WALK) {
            bench_tag();
#if defined(__riscv)
            walk_n++;
            walk_sum += insns;
            if (insns > walk_max)
                walk_max = insns;
#endif
        }
        g_sink = tau[0] ^ tau[1];
    }
#if defined(__riscv)
    semihost_puts("bench fw: minstret WALK ticks ");
    semihost_put_u32(walk_n);
    semihost_puts(" max ");
    semihost_put_u32(walk_max);
    semihost_puts(" sum ");
    semihost_put_u64(walk_sum);
    semihost_puts("\n");
#endif
    semihost_puts("bench fw: ");
    semihost_put_u32(pil_fw_count);
    semihost_puts(" windows\n");
    return 0;
}
