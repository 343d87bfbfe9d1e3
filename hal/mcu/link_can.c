/* link_can.c - hal_mcu.c's drive link: hal/can/can_policy.c over a frame transport (mcu_can.h); poll, drain, fault policy, as hal/socketcan */
/* SPDX-License-Identifier: MIT */
#include "hal/can/can_config.h"
#include "hal/can/can_policy.h"
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_can.h"
#include "hal/mcu/mcu_link.h"

/*
 * A tick, as hal/socketcan in lockstep and hal/sim's CAN wire (the same can_policy):
 *   fw_tick: hal_write_torques -> one command frame per drive (kind from the policy: zero,
 *            enter motor mode, torque, exit), at most once a tick;
 *   hal_wait_next_tick: a poll (the same kinds, torque 0) when the firmware wrote nothing;
 *            the wait; the drain of everything received (validated, newest reply per
 *            drive, the IMU frame), received at the tick's start; the policy's end of tick
 *            (stale, degraded, safe);
 *   hal_read_sensors: the policy's view at the tick instant.
 * Transport trouble: a frame that does not fit is dropped and counted (never retried within
 * the tick); bus-off is an error frame of class bus-off (SAFE: exit motor mode to both drives,
 * latched); a receive overflow is one of class controller problem (counted; the lost replies
 * show as misses); a transport error is SAFE with cause IO.
 * Bounded: at most LINK_DRAIN_MAX frames are taken in a tick (the bus carries 5).
 */
#define LINK_DRAIN_MAX 32u

static can_policy_t s_pol;
static uint8_t s_op_code;          /* a valid operator command not yet taken (0: none) */
static uint32_t s_op_frames, s_op_bad;
static bool s_sent_this_tick;
static q9_22_t s_torque_nm[HAL_NLEGS];
static uint32_t s_period_us;
static uint64_t s_now_us; /* the instant the link's last tick ended */

static void send_frame(const can_frame8_t *f)
{
    switch (mcu_can_send(f)) {
    case MCU_CAN_OK: s_pol.st.tx_frames++; break;
    case MCU_CAN_BUSOFF:
        s_pol.st.tx_dropped++;
        can_policy_error_frame(&s_pol, CAN_POLICY_ERR_BUSOFF);
        break;
    case MCU_CAN_FULL:
    case MCU_CAN_NONE: s_pol.st.tx_dropped++; break;
    case MCU_CAN_ERROR:
    default:
        s_pol.st.tx_dropped++;
        can_policy_go_safe(&s_pol, CAN_POLICY_CAUSE_IO);
        break;
    }
}

static void send_tick(void)
{
    const can_policy_tx_t kind = can_policy_next_tx(&s_pol);
    for (unsigned i = 0; i < HAL_NLEGS; i++) {
        can_frame8_t f;
        can_policy_tx_frame(&s_pol, kind, i, s_torque_nm[i], &f);
        send_frame(&f);
    }
    s_sent_this_tick = true;
}

/* An operator frame (can_proto_operator_decode): the newest valid command waits for
 * mcu_link_take_command (hal_take_command); a malformed one is counted and ignored. */
static void operator_frame(const can_frame8_t *f)
{
    s_op_frames++;
    uint8_t c = 0;
    if (can_proto_operator_decode(f, &c) != CAN_PROTO_OK) {
        s_op_bad++;
        return;
    }
    s_op_code = c;
}

hal_err_t mcu_link_init(uint32_t period_us)
{
    s_op_code = 0u;
    s_op_frames = 0u;
    s_op_bad = 0u;
    can_policy_config_t pc;
    can_policy_config_default(&pc);
    can_policy_init(&s_pol, &pc, 0u);
    s_period_us = period_us;
    s_now_us = 0u;
    s_sent_this_tick = false;
    s_torque_nm[HAL_LEG_A] = 0;
    s_torque_nm[HAL_LEG_B] = 0;
    if (mcu_can_init() != MCU_CAN_OK) {
        can_policy_go_safe(&s_pol, CAN_POLICY_CAUSE_IO);
        return HAL_ERR_IO;
    }
    return HAL_OK;
}

void mcu_link_before_wait(void)
{
    if (!s_sent_this_tick)
        send_tick(); /* the drives are polled every tick */
}

void mcu_link_after_tick(uint64_t rx_us, uint64_t now_us)
{
    for (unsigned k = 0; k < LINK_DRAIN_MAX; k++) {
        can_frame8_t f;
        const mcu_can_err_t r = mcu_can_receive(&f);
        if (r == MCU_CAN_NONE)
            break;
        if (r != MCU_CAN_OK) {
            can_policy_go_safe(&s_pol, CAN_POLICY_CAUSE_IO);
            break;
        }
        if (f.id == CAN_CFG_ID_OPERATOR)
            operator_frame(&f);
        else
            (void)can_policy_rx(&s_pol, &f, rx_us);
    }
    if (mcu_can_take_overrun())
        can_policy_error_frame(&s_pol, CAN_POLICY_ERR_CRTL);
    if (mcu_can_bus_off())
        can_policy_error_frame(&s_pol, CAN_POLICY_ERR_BUSOFF);
    can_policy_end_tick(&s_pol, now_us);
    s_now_us = now_us;
    s_sent_this_tick = false;
}

void mcu_link_sensors(uint64_t now_us, hal_sensors_t *out)
{
    can_policy_sensors(&s_pol, now_us, s_period_us, out);
}

hal_err_t mcu_link_write(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (s_pol.mode == CAN_POLICY_SAFE || !s_pol.want_motor)
        return HAL_ERR_STATE;
    if (s_sent_this_tick)
        return HAL_OK; /* one command per drive per tick */
    s_torque_nm[HAL_LEG_A] = torque_nm[HAL_LEG_A];
    s_torque_nm[HAL_LEG_B] = torque_nm[HAL_LEG_B];
    send_tick();
    return HAL_OK;
}

hal_err_t mcu_link_enable(bool enable, uint64_t now_us)
{
    if (!enable) {
        s_torque_nm[HAL_LEG_A] = 0;
        s_torque_nm[HAL_LEG_B] = 0;
    }
    return can_policy_set_motor(&s_pol, enable, now_us) ? HAL_OK : HAL_ERR_STATE;
}

const can_policy_t *hal_mcu_link_policy(void) { return &s_pol; }

hal_cmd_t mcu_link_take_command(void)
{
    const uint8_t c = s_op_code;
    s_op_code = 0u;
    if (c == CAN_CFG_OP_REENABLE)
        can_policy_reenable(&s_pol, s_now_us); /* the SAFE latch first, then the firmware's */
    return (hal_cmd_t)c; /* can_proto_operator_decode: 0 (none) or a code of hal_cmd_t */
}

void hal_mcu_operator_counts(uint32_t *frames, uint32_t *bad)
{
    *frames = s_op_frames;
    *bad = s_op_bad;
}

