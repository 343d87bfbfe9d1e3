/* hal_sim_wire.c - the in-process CAN transport: hal_socketcan's policy, two in-memory queues, the far side of can_mem.h */
/* SPDX-License-Identifier: MIT */
#include "hal/sim/hal_sim_wire.h"

#include <math.h>
#include <string.h>

void hal_sim_wire_init(hal_sim_wire_t *w, uint32_t period_us, uint64_t now_us, const drive_config_t drive_cfg[2])
{
    memset(w, 0, sizeof *w);
    can_policy_config_t pc;
    can_policy_config_default(&pc);
    can_policy_init(&w->pol, &pc, now_us);
    can_mem_init(&w->to_far);
    can_mem_init(&w->to_host);
    can_mem_far_init(&w->far, drive_cfg);
    w->period_us = period_us;
}

void hal_sim_wire_set_mount(hal_sim_wire_t *w, int i, int dir, double zero_rad)
{
    w->pol.cfg.dir[i] = (int8_t)(dir < 0 ? -1 : 1);
    w->pol.cfg.zero_rad[i] = (q2_29_t)lround(ldexp(zero_rad, 29));
    can_mem_far_set_mount(&w->far, i, dir, zero_rad);
}

static void send_tick(hal_sim_wire_t *w)
{
    can_policy_tx_t kind = can_policy_next_tx(&w->pol);
    for (unsigned i = 0; i < HAL_NLEGS; i++) {
        can_frame8_t f;
        can_policy_tx_frame(&w->pol, kind, i, w->torque_nm[i], &f);
        if (can_mem_push(&w->to_far, &f)) {
            w->pol.st.tx_frames++;
            if (w->tap) w->tap(w->tap_ctx, false, &f);
        } else {
            w->pol.st.tx_dropped++;
        }
    }
    w->sent_this_tick = true;
}

hal_err_t hal_sim_wire_enable(hal_sim_wire_t *w, bool enable, uint64_t now_us)
{
    if (!enable) memset(w->torque_nm, 0, sizeof w->torque_nm);
    return can_policy_set_motor(&w->pol, enable, now_us) ? HAL_OK : HAL_ERR_STATE;
}

hal_err_t hal_sim_wire_write(hal_sim_wire_t *w, const q9_22_t torque_nm[HAL_NLEGS])
{
    if (torque_nm == NULL) return HAL_ERR_ARG;
    if (w->pol.mode == CAN_POLICY_SAFE || !w->pol.want_motor) return HAL_ERR_STATE;
    if (w->sent_this_tick) return HAL_OK; /* one command per drive per tick */
    memcpy(w->torque_nm, torque_nm, sizeof w->torque_nm);
    send_tick(w);
    return HAL_OK;
}

void hal_sim_wire_exchange(hal_sim_wire_t *w, const plant_t *p, uint64_t now_us, double tau_nm[HAL_NLEGS])
{
    if (!w->sent_this_tick) send_tick(w); /* the drives are polled every tick */
    can_frame8_t f, rep;
    for (unsigned k = 0; k < CAN_MEM_CAP && can_mem_pop(&w->to_far, &f); k++) {
        w->frames_on_bus++;
        if (can_mem_far_on_frame(&w->far, p, &f, now_us, &rep) >= 0 && can_mem_push(&w->to_host, &rep))
            w->frames_on_bus++;
    }
    can_mem_far_imu(&w->far, p, &f);
    if (can_mem_push(&w->to_host, &f)) w->frames_on_bus++;
    can_mem_far_torques(&w->far, p, now_us, 1e-6 * (double)w->period_us, tau_nm);
}

void hal_sim_wire_receive(hal_sim_wire_t *w, uint64_t rx_us, uint64_t now_us)
{
    can_frame8_t f;
    for (unsigned k = 0; k < CAN_MEM_CAP && can_mem_pop(&w->to_host, &f); k++) {
        if (w->tap) w->tap(w->tap_ctx, true, &f);
        (void)can_policy_rx(&w->pol, &f, rx_us);
    }
    can_policy_end_tick(&w->pol, now_us);
    w->sent_this_tick = false;
}

void hal_sim_wire_sensors(const hal_sim_wire_t *w, uint64_t now_us, hal_sensors_t *out)
{
    can_policy_sensors(&w->pol, now_us, w->period_us, out);
}

void hal_sim_wire_reenable(hal_sim_wire_t *w, uint64_t now_us) { can_policy_reenable(&w->pol, now_us); }
