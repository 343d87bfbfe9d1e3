/* pil_link.c - MCU PIL image for the drive link: a recorded walk's CAN bus replayed through hal_mcu + link_can.c + fw_tick, every frame sent compared bit for bit */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "hal/can/can_config.h"
#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_can.h"
#include "hal/mcu/mcu_link.h"
#include "host_sim/pil_link_vec.h"
#include "hal/mcu/semihost.h"

/*
 * The whole control loop runs as on the chip: SysTick ticks, hal_wait_next_tick (the link's
 * poll, the drain, the policy's end of tick), fw_tick (sensors from the policy, fw_step,
 * torque commands through the policy), FW_CMD_WALK once IDLE (as the recording run). Only the
 * transport under the link (mcu_can.h) is this file: it hands the link the frames the host side
 * received in the recording, drain by drain, and takes every frame the link sends as the next
 * recorded frame of the same drain, which it must equal in ID, DLC and all 8 bytes. A frame
 * sent in the wrong drain, one missing and one too many all count as mismatches; so do a
 * different final telemetry, walk command tick, or policy mode and counters.
 */
#define PIL_MAX_REPORTS 5u

static fw_t g_fw;
static uint32_t s_pos;   /* the next recorded frame */
static uint32_t s_drain; /* drains the link has ended (the tag of the frames due now) */
static uint32_t s_mismatch, s_sent_ok, s_given;

static void report(const char *what, uint32_t k, const can_frame8_t *got)
{
    if (s_mismatch++ >= PIL_MAX_REPORTS)
        return;
    semihost_puts("pil link: MISMATCH (");
    semihost_puts(what);
    semihost_puts(") at recorded frame ");
    semihost_put_u32(k);
    semihost_puts(", drain ");
    semihost_put_u32(s_drain);
    if (got != 0) {
        semihost_puts(": sent id ");
        semihost_put_hex32(got->id);
        semihost_puts(" data ");
        semihost_put_hex32((uint32_t)got->data[0] << 24 | (uint32_t)got->data[1] << 16 | (uint32_t)got->data[2] << 8 |
                           got->data[3]);
        semihost_puts(" ");
        semihost_put_hex32((uint32_t)got->data[4] << 24 | (uint32_t)got->data[5] << 16 | (uint32_t)got->data[6] << 8 |
                           got->data[7]);
    }
    if (k < pil_link_nframes) {
        const pil_link_frame_t *r = &pil_link_frames[k];
        semihost_puts("; recorded id ");
        semihost_put_hex32(r->id);
        semihost_puts(" drain ");
        semihost_put_hex32(r->drain);
    }
    semihost_puts("\n");
}

static int same(const can_frame8_t *f, const pil_link_frame_t *r)
{
    if (f->id != r->id || f->dlc != r->dlc)
        return 0;
    for (unsigned i = 0; i < 8u; i++)
        if (f->data[i] != r->data[i])
            return 0;
    return 1;
}

mcu_can_err_t mcu_can_init(void)
{
    s_pos = 0u;
    s_drain = 0u;
    return MCU_CAN_OK;
}

mcu_can_err_t mcu_can_send(const can_frame8_t *f)
{
    if (s_pos < pil_link_nframes && pil_link_frames[s_pos].drain == s_drain) {
        if (same(f, &pil_link_frames[s_pos]))
            s_sent_ok++;
        else
            report("a different frame", s_pos, f);
        s_pos++;
    } else {
        report("a frame the host did not send here", s_pos, f);
    }
    return MCU_CAN_OK;
}

/* Operator frames the recording does not have (the host issued FW_CMD_WALK itself): at the
 * first drain a malformed one (check byte wrong) and one with DLC 8, which the link must count
 * and ignore, and in the drain after which the host issued WALK the valid WALK frame, which
 * fw_loop_once must apply after that tick's fw_tick, as the host did. */
static uint32_t s_op_given_in; /* the drain the injected frames were last handed out in (+1) */
static unsigned s_op_k;
static int operator_frame(can_frame8_t *f)
{
    if (s_op_given_in != s_drain + 1u) {
        s_op_given_in = s_drain + 1u;
        s_op_k = 0u;
    }
    const int walk_here = pil_link_final.walk_cmd_drain != 0u && s_drain == pil_link_final.walk_cmd_drain - 1u;
    const unsigned nbad = s_drain == 0u ? 2u : 0u, n = nbad + (walk_here ? 1u : 0u);
    if (s_op_k >= n)
        return 0;
    f->id = CAN_CFG_ID_OPERATOR;
    for (unsigned i = 0; i < 8u; i++)
        f->data[i] = 0u;
    f->dlc = 2u;
    f->data[0] = CAN_CFG_OP_WALK;
    f->data[1] = (uint8_t)(CAN_CFG_OP_WALK ^ 0xFFu);
    if (s_op_k == 0u && nbad > 0u)
        f->data[1] ^= 0x10u; /* the check byte wrong */
    else if (s_op_k == 1u && nbad > 0u)
        f->dlc = 8u;         /* the wrong length */
    s_op_k++;
    return 1;
}

mcu_can_err_t mcu_can_receive(can_frame8_t *f)
{
    if (operator_frame(f))
        return MCU_CAN_OK;
    /* frames the host sent in this drain that the link has not: missing */
    while (s_pos < pil_link_nframes && pil_link_frames[s_pos].drain == s_drain) {
        report("a frame the link did not send", s_pos, 0);
        s_pos++;
    }
    if (s_pos < pil_link_nframes && pil_link_frames[s_pos].drain == (PIL_LINK_RX | s_drain)) {
        const pil_link_frame_t *r = &pil_link_frames[s_pos++];
        f->id = r->id;
        f->dlc = r->dlc;
        for (unsigned i = 0; i < 8u; i++)
            f->data[i] = r->data[i];
        s_given++;
        return MCU_CAN_OK;
    }
    s_drain++; /* this drain is over: the link stops on NONE */
    return MCU_CAN_NONE;
}

bool mcu_can_take_overrun(void) { return false; }
bool mcu_can_bus_off(void) { return false; }

static uint32_t differs(const char *what, uint32_t mcu, uint32_t host)
{
    if (mcu == host)
        return 0u;
    semihost_puts("pil link: MISMATCH in ");
    semihost_puts(what);
    semihost_puts(": target ");
    semihost_put_u32(mcu);
    semihost_puts(", host ");
    semihost_put_u32(host);
    semihost_puts("\n");
    return 1u;
}

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK || hal_init(cfg.tick_us) != HAL_OK) {
        semihost_puts("pil link: init failed\n");
        return 2;
    }
    hal_mcu_set_tick_limit(pil_link_ticks);
    uint32_t drains = 0, walk_drain = UINT32_MAX, walk_ticks = 0, late = 0;
    for (;;) { /* the chip's loop (fw_loop_once): the WALK comes as an operator frame */
        const hal_err_t e = fw_loop_once(&g_fw);
        if (e == HAL_ERR_STOP)
            break;
        if (e == HAL_ERR_TIMEOUT) {
            late++;
        } else if (e != HAL_OK) {
            semihost_puts("pil link: hal_wait_next_tick failed\n");
            return 2;
        }
        drains++;
        /* WALK after the pass: either fw_tick ran in WALK (a walking tick, as the host counts
         * them), or the operator's WALK arrived in this pass (fw_tick ran in IDLE) */
        if (g_fw.tel.state == FW_STATE_WALK) {
            if (walk_drain == UINT32_MAX)
                walk_drain = drains;
            else
                walk_ticks++;
        }
    }
    /* the host's last two commands (sent in the last fw_tick) are the last frames */
    uint32_t bad = s_pos != pil_link_nframes;
    if (bad)
        report("frames left over at the end", s_pos, 0);
    const fw_telemetry_t *t = &g_fw.tel;
    const pil_link_final_t *h = &pil_link_final;
    const can_policy_t *pol = hal_mcu_link_policy();
    bad += differs("fw state", (uint32_t)t->state, (uint32_t)h->state);
    bad += differs("stance swaps", t->stance_swaps, h->stance_swaps);
    bad += differs("fault code", t->fault_code, h->fault_code);
    bad += differs("fw ticks", t->ticks, h->fw_ticks);
    bad += differs("ticks in WALK", walk_ticks, h->walk_ticks);
    bad += differs("walk command drain", walk_drain, h->walk_cmd_drain);
    bad += differs("policy mode", (uint32_t)pol->mode, (uint32_t)h->policy_mode);
    bad += differs("frames sent", pol->st.tx_frames, h->tx_frames);
    bad += differs("frames received", pol->st.rx_frames, h->rx_frames);
    bad += differs("replies", pol->st.rx_replies, h->rx_replies);
    bad += differs("IMU frames", pol->st.rx_imu, h->rx_imu);
    bad += differs("late ticks", late, 0u);
    uint32_t op_frames = 0, op_bad = 0, applied = 0, refused = 0;
    hal_mcu_operator_counts(&op_frames, &op_bad);
    fw_command_counts(&g_fw, &applied, &refused);
    bad += differs("operator frames", op_frames, 3u);
    bad += differs("malformed operator frames", op_bad, 2u);
    bad += differs("operator commands applied", applied, 1u);
    bad += differs("operator commands refused", refused, 0u);
    semihost_puts("pil link: ");
    semihost_put_u32(drains);
    semihost_puts(" ticks (");
    semihost_put_u32(walk_ticks);
    semihost_puts(" in WALK, state ");
    semihost_puts(fw_state_name(t->state));
    semihost_puts(", policy ");
    semihost_puts(can_policy_mode_name(pol->mode));
    semihost_puts("), ");
    semihost_put_u32(s_given);
    semihost_puts(" frames received, ");
    semihost_put_u32(s_sent_ok);
    semihost_puts(" sent as recorded, ");
    semihost_put_u32(s_mismatch);
    semihost_puts(" mismatches\n");
#if defined(__riscv)
    semihost_puts("pil link: stack peak ");
    semihost_put_u32(hal_mcu_stack_peak_bytes());
    semihost_puts(" B\n");
#endif
    return s_mismatch == 0u && bad == 0u && pil_link_nframes > 0u ? 0 : 1;
}
