/* link_ops.c - MCU image: the chip's loop (fw_loop_once, link_can.c) against scripted drives: operator walk / stop / re-enable, a drive fault, malformed frames */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "hal/can/can_config.h"
#include "hal/can/can_imu.h"
#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_can.h"
#include "hal/mcu/mcu_link.h"
#include "hal/mcu/semihost.h"

/*
 * The transport is a pair of drive stand-ins and the torso node, scripted per tick: every
 * command or poll the link sends gets a reply from that drive in the next drain (the robot
 * held still in hal/sim's start pose, the drive's fault code from the script), and every drain
 * carries one IMU frame (both feet down) and the operator frames of the script. The test checks
 * the states the firmware and the link's policy reach, as a user at the bus would see them:
 *   tick 10 walk          -> WALK (torque commands)
 *   tick 30 stop          -> IDLE
 *   ticks 40..59 drive B reports fault 4 (encoder) -> policy SAFE, firmware FAULT, exit motor
 *                            mode to both drives
 *   tick 50 walk          -> refused (FAULT)
 *   tick 62 re-enable     -> policy OK, firmware INIT, then IDLE on valid sensors
 *   tick 80 walk          -> WALK again
 * plus a malformed operator frame (tick 5) that is counted and ignored.
 */
#define OPS_TICKS 100u

static fw_t g_fw;
static uint32_t s_drain;
static can_frame8_t s_replies[4];
static unsigned s_nrep, s_k;
static uint8_t s_imu_counter;
static can_frame8_t s_last_sent[2];
static uint32_t s_sent;

static const q2_29_t TH1 = -FX_Q2_29(0.39269908169872414), TH2 = FX_Q2_29(0.39269908169872414);
static const q2_29_t TH3 = FX_Q2_29(0.49647);

mcu_can_err_t mcu_can_init(void) { return MCU_CAN_OK; }
bool mcu_can_take_overrun(void) { return false; }
bool mcu_can_bus_off(void) { return false; }

mcu_can_err_t mcu_can_send(const can_frame8_t *f)
{
    s_sent++;
    const unsigned i = f->id == CAN_CFG_ID_DRIVE_A ? 0u : f->id == CAN_CFG_ID_DRIVE_B ? 1u : 2u;
    if (i > 1u || s_nrep >= 4u)
        return MCU_CAN_OK;
    s_last_sent[i] = *f;
    const can_reply_t rep = {
        .drive_id = (uint8_t)f->id,
        .p_rad = can_proto_pos_from_q2_29(i == 0u ? TH3 - TH1 : TH3 - TH2),
        .v_rad_s = 0,
        .t_nm = 0,
        .temp_c = 30u,
        .fault = (i == 1u && s_drain >= 40u && s_drain < 60u) ? CAN_FAULT_ENCODER : CAN_FAULT_NONE,
    };
    can_frame8_t *r = &s_replies[s_nrep++];
    r->id = CAN_CFG_ID_MASTER;
    r->dlc = 8u;
    can_proto_pack_reply(&CAN_PROTO_JOINT_RANGES[i], &rep, r->data);
    return MCU_CAN_OK;
}

static void operator_frame(can_frame8_t *f, uint8_t code, uint8_t check)
{
    f->id = CAN_CFG_ID_OPERATOR;
    f->dlc = 2u;
    for (unsigned i = 0; i < 8u; i++)
        f->data[i] = 0u;
    f->data[0] = code;
    f->data[1] = check;
}

static uint8_t op_code(uint32_t drain)
{
    switch (drain) {
    case 10u: case 50u: case 80u: return CAN_CFG_OP_WALK;
    case 30u: return CAN_CFG_OP_STOP;
    case 62u: return CAN_CFG_OP_REENABLE;
    default: return 0u;
    }
}

/* a drain: the replies to what was sent, the IMU frame, the operator's frame; then NONE */
mcu_can_err_t mcu_can_receive(can_frame8_t *f)
{
    if (s_k < s_nrep) {
        *f = s_replies[s_k++];
        return MCU_CAN_OK;
    }
    if (s_k == s_nrep) {
        s_k++;
        const can_imu_msg_t m = {TH3, 0, s_imu_counter++, CAN_IMU_STATUS_CONTACT_A | CAN_IMU_STATUS_CONTACT_B |
                                                             CAN_IMU_STATUS_CONTACT_VALID};
        can_imu_pack(&m, f);
        return MCU_CAN_OK;
    }
    const uint8_t c = op_code(s_drain);
    if (s_k == s_nrep + 1u && (c != 0u || s_drain == 5u)) {
        s_k++;
        if (s_drain == 5u)
            operator_frame(f, CAN_CFG_OP_WALK, CAN_CFG_OP_WALK); /* check byte wrong */
        else
            operator_frame(f, c, (uint8_t)(c ^ 0xFFu));
        return MCU_CAN_OK;
    }
    s_nrep = 0u;
    s_k = 0u;
    s_drain++;
    return MCU_CAN_NONE;
}

static uint32_t s_fails;
static void expect(int ok, const char *what, uint32_t tick, uint32_t got)
{
    if (ok)
        return;
    s_fails++;
    semihost_puts("link ops: FAIL at tick ");
    semihost_put_u32(tick);
    semihost_puts(": ");
    semihost_puts(what);
    semihost_puts(" (got ");
    semihost_put_u32(got);
    semihost_puts(")\n");
}

static int is_exit(const can_frame8_t *f)
{
    return f->dlc == 8u && can_proto_special_kind(f->data) == CAN_SPECIAL_EXIT;
}

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK || hal_init(cfg.tick_us) != HAL_OK) {
        semihost_puts("link ops: init failed\n");
        return 2;
    }
    hal_mcu_set_tick_limit(OPS_TICKS);
    const can_policy_t *pol = hal_mcu_link_policy();
    uint32_t tick = 0, walk_seen = 0;
    for (;;) {
        const hal_err_t e = fw_loop_once(&g_fw);
        if (e == HAL_ERR_STOP)
            break;
        expect(e == HAL_OK, "hal_wait_next_tick", tick, (uint32_t)-e);
        tick++;
        const fw_state_t st = g_fw.tel.state;
        walk_seen += st == FW_STATE_WALK;
        if (tick == 9u)
            expect(st == FW_STATE_IDLE, "IDLE before the walk command (state)", tick, (uint32_t)st);
        if (tick == 20u)
            expect(st == FW_STATE_WALK && pol->mode == CAN_POLICY_OK, "WALK after walk (state)", tick, (uint32_t)st);
        if (tick == 35u)
            expect(st == FW_STATE_IDLE, "IDLE after stop (state)", tick, (uint32_t)st);
        if (tick == 45u) {
            expect(pol->mode == CAN_POLICY_SAFE && pol->cause == CAN_POLICY_CAUSE_DRIVE_FAULT,
                   "policy SAFE, cause drive fault (mode)", tick, (uint32_t)pol->mode);
            expect(st == FW_STATE_FAULT && g_fw.tel.fault_code == FW_FAULT_DRIVE, "firmware FAULT, drive (fault)", tick,
                   g_fw.tel.fault_code);
            expect(is_exit(&s_last_sent[0]) && is_exit(&s_last_sent[1]), "exit motor mode to both drives", tick, 0u);
        }
        if (tick == 58u)
            expect(st == FW_STATE_FAULT && pol->mode == CAN_POLICY_SAFE, "walk refused while FAULT (state)", tick,
                   (uint32_t)st);
        if (tick == 75u)
            expect(st == FW_STATE_IDLE && pol->mode == CAN_POLICY_OK, "IDLE and policy OK after re-enable (state)",
                   tick, (uint32_t)st);
        if (tick == 95u)
            expect(st == FW_STATE_WALK && pol->mode == CAN_POLICY_OK, "WALK after the second walk (state)", tick,
                   (uint32_t)st);
    }
    uint32_t frames = 0, bad = 0, applied = 0, refused = 0;
    hal_mcu_operator_counts(&frames, &bad);
    fw_command_counts(&g_fw, &applied, &refused);
    expect(frames == 6u && bad == 1u, "operator frames 6, malformed 1 (malformed)", tick, bad);
    expect(applied == 4u && refused == 1u, "commands applied 4 (walk, stop, re-enable, walk), refused 1 (refused)", tick,
           refused);
    expect(tick == OPS_TICKS, "ticks", tick, tick);
    semihost_puts("link ops: ");
    semihost_put_u32(tick);
    semihost_puts(" ticks, ");
    semihost_put_u32(walk_seen);
    semihost_puts(" in WALK, ");
    semihost_put_u32(s_sent);
    semihost_puts(" frames sent; operator frames ");
    semihost_put_u32(frames);
    semihost_puts(" (malformed ");
    semihost_put_u32(bad);
    semihost_puts("), applied ");
    semihost_put_u32(applied);
    semihost_puts(", refused ");
    semihost_put_u32(refused);
    semihost_puts("; final state ");
    semihost_puts(fw_state_name(g_fw.tel.state));
    semihost_puts(", policy ");
    semihost_puts(can_policy_mode_name(pol->mode));
    semihost_puts(s_fails == 0u ? "; ok\n" : "; FAILED\n");
    return s_fails == 0u ? 0 : 1;
}
