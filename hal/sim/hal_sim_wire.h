/* hal_sim_wire.h - the in-process CAN transport of hal/sim: the firmware's torques and readings cross the same frames in memory */
/* SPDX-License-Identifier: MIT */
#ifndef HAL_SIM_WIRE_H
#define HAL_SIM_WIRE_H

#include <stdbool.h>
#include <stdint.h>

#include "host_sim/world/can_mem.h"
#include "hal/can/can_policy.h"
#include "hal/hal.h"
#include "host_sim/world/plant.h"

/*
 * The host side is hal/socketcan's in lockstep (the same can_policy: enable sequence
 * zero -> enter -> torque, validation, stale/degrade/safe, the same sensor view); the
 * bus is two can_mem queues; the far side is can_mem_far_t (the drives of drive.h and
 * the IMU node), exactly what biped-drives runs on a SocketCAN interface. So a run
 * through this transport sees what a lockstep run over vcan sees: torque commands
 * quantised to the 12-bit t field, replies to 16/12 bits, the IMU frame's 2^-21 rad /
 * 2^-18 rad/s, and the exchange's one-tick delay (the readings used at tick k are the
 * replies of tick k-1, age_us = one period).
 *
 * A tick of the backend (hal_wait_next_tick):
 *   hal_sim_wire_exchange(w, plant, t_k, tau)  (polls the drives if the firmware wrote
 *       nothing this tick; the drives answer from the plant at t_k; IMU frame; tau =
 *       what the drives apply over the tick)
 *   plant_step(plant, period, tau)
 *   hal_sim_wire_receive(w, t_k, t_k+1)        (the host drains the replies, policy tick)
 * and hal_read_sensors = hal_sim_wire_sensors(w, t_k+1), hal_write_torques =
 * hal_sim_wire_write, hal_drives_enable = hal_sim_wire_enable.
 * No allocation; the queues are bounded (CAN_MEM_CAP).
 */
/* A frame the host side put on the bus (rx false: a command or poll, in send order) or took
 * in (rx true: in drain order, before the policy sees it). */
typedef void (*hal_sim_wire_tap_t)(void *ctx, bool rx, const can_frame8_t *f);

typedef struct {
    can_policy_t pol;
    can_mem_queue_t to_far, to_host;
    can_mem_far_t far;
    bool sent_this_tick;
    q9_22_t torque_nm[HAL_NLEGS];
    uint32_t period_us;
    uint32_t frames_on_bus;  /* every frame that crossed the in-memory bus */
    hal_sim_wire_tap_t tap;  /* NULL, or told of every frame the host side sends and receives */
    void *tap_ctx;
} hal_sim_wire_t;

/* Start at now_us (drives at rest, policy OK). drive_cfg NULL: the default drives. */
void hal_sim_wire_init(hal_sim_wire_t *w, uint32_t period_us, uint64_t now_us, const drive_config_t drive_cfg[2]);
/* Drive i's mounting, on both sides: the policy's (phi = dir p_drive + zero, q2_29) and the
 * simulated drive's (it measures dir (phi - zero), puts dir t on the joint). */
void hal_sim_wire_set_mount(hal_sim_wire_t *w, int i, int dir, double zero_rad);
/* hal_drives_enable: HAL_ERR_STATE when enabling is refused (policy SAFE). */
hal_err_t hal_sim_wire_enable(hal_sim_wire_t *w, bool enable, uint64_t now_us);
/* hal_write_torques: HAL_ERR_STATE while SAFE or disabled; one command per tick. */
hal_err_t hal_sim_wire_write(hal_sim_wire_t *w, const q9_22_t torque_nm[HAL_NLEGS]);
/* The bus over the tick that starts at now_us with the plant in its start state. */
void hal_sim_wire_exchange(hal_sim_wire_t *w, const plant_t *p, uint64_t now_us, double tau_nm[HAL_NLEGS]);
/* The host drains what arrived (received at rx_us) and ends its tick at now_us. */
void hal_sim_wire_receive(hal_sim_wire_t *w, uint64_t rx_us, uint64_t now_us);
/* hal_read_sensors at now_us. */
void hal_sim_wire_sensors(const hal_sim_wire_t *w, uint64_t now_us, hal_sensors_t *out);
/* The explicit re-enable after SAFE (as hal_socketcan_reenable). */
void hal_sim_wire_reenable(hal_sim_wire_t *w, uint64_t now_us);

#endif /* HAL_SIM_WIRE_H */
