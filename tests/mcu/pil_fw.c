/* pil_fw.c - MCU PIL image: a recorded walk replayed through fw_init + fw_step, every torque and the final telemetry compared bit for bit, the telemetry's copies of the estimate and the law's outputs checked every WALK tick */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/mcu/hal_mcu.h"
#include "host_sim/pil_fw_replay.h"
#include "host_sim/pil_vectors.h"
#include "hal/mcu/semihost.h"

/*
 * The trace (build/mcu/gen/pil_fw_vec.c, biped-pilgen fw) holds per tick the sensors and
 * now_us the firmware read in the host simulator and the torques the x86-64 build of fw_step
 * returned. Here the same fw_step, built for this core, gets the same inputs; the commands
 * (FW_CMD_WALK) come at the same ticks. Any difference is a portability bug.
 */
#define PIL_MAX_REPORTS 5u

static fw_t g_fw; /* static: fw_t is large for a 2 KiB stack */

static void report(uint32_t k, const q9_22_t got[2], int32_t st, const pil_fw_vec_t *v)
{
    semihost_puts("pil fw: MISMATCH at vector ");
    semihost_put_u32(k);
    semihost_puts(": target ");
    semihost_put_i32(got[0]);
    semihost_puts(" ");
    semihost_put_i32(got[1]);
    semihost_puts(" (state ");
    semihost_put_i32(st);
    semihost_puts(") host ");
    semihost_put_i32(v->torque_nm[0]);
    semihost_puts(" ");
    semihost_put_i32(v->torque_nm[1]);
    semihost_puts("\n");
}

/* The telemetry's copies of the estimate and of the law's outputs (fw.c: blocks of words, LDM /
 * STM on Thumb-2) on a WALK tick, field by field against the estimate and the law run once more
 * on it (ctl_law_fast is a pure function of the preparation and the state). 1: a copy differs. */
static uint32_t check_copies(void)
{
    const fw_est_t *e = &g_fw.est;
    const fw_telemetry_t *t = &g_fw.tel;
    uint32_t bad = t->stance_leg != e->stance_leg || t->s != e->s || t->stance_swaps != e->swaps;
    for (int i = 0; i < 3; i++) bad |= t->q_rad[i] != e->q_rad[i] || t->dq_rad_s[i] != e->dq_rad_s[i];
    ctl_trig_t tr;
    ctl_trig(e->q_rad, &tr);
    ctl_out_t o;
    (void)ctl_law_fast(&g_fw.prep, &e->x, &tr, &o);
    for (int k = 0; k < 2; k++) bad |= t->y_rad[k] != o.y_rad[k] || t->dy_rad_s[k] != o.dy_rad_s[k];
    return bad | (t->det_lglfh != o.det_lglfh);
}

static uint32_t check_final(void)
{
    fw_telemetry_t t;
    fw_get_telemetry(&g_fw, &t);
    semihost_puts("pil fw: final state ");
    semihost_puts(fw_state_name(t.state));
    semihost_puts(", stance swaps ");
    semihost_put_u32(t.stance_swaps);
    semihost_puts(", fault ");
    semihost_puts(fw_fault_name(t.fault_code));
    semihost_puts(", ticks ");
    semihost_put_u32(t.ticks);
    semihost_puts("\n");
    if ((int32_t)t.state == pil_fw_final.state && t.stance_swaps == pil_fw_final.stance_swaps &&
        t.fault_code == pil_fw_final.fault_code && t.ticks == pil_fw_final.ticks)
        return 0u;
    semihost_puts("pil fw: MISMATCH in the final telemetry: host state ");
    semihost_put_i32(pil_fw_final.state);
    semihost_puts(", stance swaps ");
    semihost_put_u32(pil_fw_final.stance_swaps);
    semihost_puts(", fault ");
    semihost_put_u32(pil_fw_final.fault_code);
    semihost_puts(", ticks ");
    semihost_put_u32(pil_fw_final.ticks);
    semihost_puts("\n");
    return 1u;
}

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK) {
        semihost_puts("pil fw: fw_init failed\n");
        return 2;
    }
    uint32_t mismatches = 0, walk = 0;
    for (uint32_t k = 0; k < pil_fw_count; k++) {
        const pil_fw_vec_t *v = &pil_fw_vec[k];
        hal_sensors_t sn;
        if (pil_fw_inputs(&g_fw, v, &sn) != FW_OK) {
            semihost_puts("pil fw: FW_CMD_WALK refused\n");
            return 2;
        }
        q9_22_t tau[HAL_NLEGS];
        const fw_state_t st = fw_step(&g_fw, &sn, (uint64_t)v->now_us, tau);
        walk += st == FW_STATE_WALK;
        if (tau[HAL_LEG_A] != v->torque_nm[0] || tau[HAL_LEG_B] != v->torque_nm[1]) {
            if (mismatches < PIL_MAX_REPORTS)
                report(k, tau, (int32_t)st, v);
            mismatches++;
        } else if (st == FW_STATE_WALK && check_copies() != 0u) {
            if (mismatches < PIL_MAX_REPORTS) {
                semihost_puts("pil fw: MISMATCH at vector ");
                semihost_put_u32(k);
                semihost_puts(": the telemetry's copy of the estimate or the outputs\n");
            }
            mismatches++;
        }
    }
    const uint32_t final_bad = check_final() + (walk != pil_fw_final.walk_ticks);
    semihost_puts("pil fw: ");
    semihost_put_u32(walk);
    semihost_puts(" ticks in WALK\n");
#if defined(__riscv)
    semihost_puts("pil fw: stack peak ");
    semihost_put_u32(hal_mcu_stack_peak_bytes());
    semihost_puts(" B\n");
#endif
    semihost_puts("pil fw: ");
    semihost_put_u32(pil_fw_count);
    semihost_puts(" vectors, ");
    semihost_put_u32(mismatches);
    semihost_puts(" mismatches\n");
    return mismatches == 0u && final_bad == 0u && pil_fw_count > 0u ? 0 : 1;
}
