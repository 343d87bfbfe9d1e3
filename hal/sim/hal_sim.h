/* hal_sim.h - the lockstep simulator backend's own API: configuration, fault injection, plant access */
/* SPDX-License-Identifier: MIT */
#ifndef HAL_SIM_H
#define HAL_SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/hal.h"
#include "hal/sim/hal_sim_wire.h"
#include "host_sim/world/plant.h"

/*
 * Only host programs and tests use this header; firmware sees hal.h alone.
 * Call order: hal_sim_config_default(&c), edit c, hal_sim_configure(&c), any
 * hal_sim_inject_*(), then hal_init(period). hal_init without hal_sim_configure uses
 * the defaults. hal_sim_configure clears the injected faults; hal_init clears the
 * firmware fault log and restarts the plant from c.init at t = 0.
 *
 * Ticks: tick 0 is hal_init (t = 0); each hal_wait_next_tick() integrates the plant by
 * one period with the torques in force and makes tick n+1 (t = (n+1) * period; with
 * tick_sync CONTACT a tick ends early at a touchdown and the grid restarts there, and
 * hal_time_now_us is the real time floored to 1 us). The
 * sensor snapshot returned by hal_read_sensors() is taken at each tick. Full rules in
 * docs/simulator.md. Not thread-safe; one simulated robot per process.
 */

typedef enum {
    HAL_SIM_CH_HIP_A = 0,  /* hip encoder of leg A */
    HAL_SIM_CH_HIP_B = 1,  /* hip encoder of leg B */
    HAL_SIM_CH_IMU = 2,    /* torso pitch and rate */
    HAL_SIM_CH_CONTACT = 3 /* both foot contact switches */
} hal_sim_channel_t;
#define HAL_SIM_NCH 4

typedef enum {
    HAL_SIM_SENSOR_OK = 0,
    HAL_SIM_SENSOR_STALE = 1,  /* value frozen, valid stays as it was, age grows */
    HAL_SIM_SENSOR_INVALID = 2 /* valid = false (contact: contact_valid = false), age grows */
} hal_sim_sensor_fault_t;

typedef enum {
    HAL_SIM_RUNNING = 0,
    HAL_SIM_STEPS_DONE,    /* max_steps impacts happened */
    HAL_SIM_DURATION_DONE, /* simulated time reached max_duration_s */
    HAL_SIM_FELL           /* the plant reported a fall (plant_fall_message) */
} hal_sim_stop_t;

/* How the swing foot's contact switch is simulated (the stance foot's always reads true). */
typedef enum {
    HAL_SIM_CONTACT_AUTO = 0,   /* follow the impact rule: HEIGHT for contact, IMPACT for theta */
    HAL_SIM_CONTACT_HEIGHT = 1, /* closed while the swing foot is <= contact_threshold_m high */
    HAL_SIM_CONTACT_IMPACT = 2  /* never closed during the swing: it closes when the rule's impact
                                   makes that foot the stance foot (theta rule: the foot may pass
                                   below the ground before theta1d without touching anything) */
} hal_sim_contact_t;

/* The tick grid (docs/simulator.md, "Touchdown-synchronous tick"). */
typedef enum {
    HAL_SIM_TICK_FREE = 0,   /* fixed period: tick n at n * period (a plain SysTick loop) */
    HAL_SIM_TICK_CONTACT = 1 /* a tick in which the swing foot lands ends at the plant's located
                                touchdown instant and the grid restarts there (on an MCU: the
                                contact switch's interrupt restarts SysTick, hal/mcu/tick_sync.c);
                                that tick is shorter than the period, once per step */
} hal_sim_tick_t;

typedef struct {
    plant_config_t plant;        /* model parameters, impact rule, integrator, fall limits */
    plant_state_t init;          /* initial state (t_s is ignored: the run starts at 0) */
    uint32_t max_steps;          /* stop after this many impacts (0 = no limit) */
    double max_duration_s;       /* stop when simulated time reaches this (0 = no limit) */
    hal_sim_contact_t contact_switch; /* swing-foot switch model (AUTO) */
    double contact_threshold_m;  /* HEIGHT: swing-foot switch closes at height <= this (0 m) */
    double enc_noise_rad;        /* Gaussian noise (std) on each hip angle (0) */
    double imu_noise_rad;        /* Gaussian noise on the pitch angle (0) */
    double imu_rate_noise_rad_s; /* Gaussian noise on the pitch rate (0) */
    uint32_t enc_counts_per_rev; /* hip angle quantisation (0 = none) */
    uint64_t seed;               /* noise generator seed (same seed = same run) */
    double drive_limit_nm;       /* each drive clamps |tau| to this (0 = no clamp) */
    bool realtime;               /* also pace ticks to the wall clock */
    hal_sim_tick_t tick_sync;    /* FREE (default) or CONTACT */
    bool can_wire;               /* false (default, "ideal"): the firmware reads the sampled plant
                                    and its torques reach the plant exactly; true ("can"): both
                                    cross the CAN frames in memory (hal_sim_wire.h): 12-bit torque
                                    commands, 16/12-bit replies, the IMU frame, readings one tick
                                    late. Needs tick_sync FREE (the wire is lockstep with whole
                                    ticks), no sensor noise or quantisation of hal_sim's own (the
                                    frames quantise) and no sensor or drive fault injection */
    int wire_dir[2];             /* can_wire: how drive A, B is mounted (hal/can/can_config.h, */
    double wire_zero_rad[2];     /* default CAN_CFG_DIR_*, CAN_CFG_ZERO_*): +1 or -1; |zero| < pi;
                                    the host's policy and the simulated drives both get it */
} hal_sim_config_t;

/* The "book" gait's fixed-point pre-impact state (docs/model.md, reference gait 1, g0 = 9.8 figures). */
#define HAL_SIM_BOOK_Q_MINUS {0.39269908169872414, -0.39269908169872414, 0.49647}
#define HAL_SIM_BOOK_DQ_MINUS {1.5499, -2.03162, -0.43151}

/* Defaults: plant_config_default, init = the impact map applied to the book gait's
 * pre-impact state (so the run starts just after a landing), leg A in stance at x = 0,
 * no step or time limit, contact switch AUTO with a 0 m threshold, no noise, seed 1, no clamp,
 * tick FREE. */
void hal_sim_config_default(hal_sim_config_t *c);

/* Check and store c; clears injected faults. HAL_ERR_ARG (text: hal_sim_error_text) on a
 * bad field. */
hal_err_t hal_sim_configure(const hal_sim_config_t *c);
const char *hal_sim_error_text(void);

/* Fault injection (up to 16 of each). from_tick: first tick at which it applies.
 * Sensor: the channel's sample at ticks >= from_tick is stale or invalid (to the end).
 * Drive: drive_fault[leg] = code and that drive is limp (0 torque) from from_tick.
 * Missed deadline: the wait that would make tick at_tick makes tick at_tick + k_ticks
 * instead (the plant integrates all of them, torques held) and returns HAL_ERR_TIMEOUT. */
hal_err_t hal_sim_inject_sensor(hal_sim_channel_t ch, hal_sim_sensor_fault_t mode, uint64_t from_tick);
hal_err_t hal_sim_inject_drive_fault(int leg, uint32_t code, uint64_t from_tick);
hal_err_t hal_sim_inject_missed_deadline(uint64_t at_tick, uint32_t k_ticks);

/* The operator's schedule (up to 16, in tick order; cleared by hal_sim_configure): from tick
 * at_tick on, hal_take_command hands out cmd (one a call, in order). HAL_ERR_ARG for
 * HAL_CMD_NONE or a code outside hal_cmd_t, a 17th, or a tick before the previous one's. */
hal_err_t hal_sim_schedule_command(uint64_t at_tick, hal_cmd_t cmd);
/* The wall-clock time (s) the last hal_wait_next_tick took: the plant's share of a loop pass. */
double hal_sim_wait_wall_s(void);
/* hal_wait_next_tick calls returned since hal_init (during a wait: the ones before it). */
uint64_t hal_sim_waits(void);

/* State of the run. */
const plant_t *hal_sim_plant(void); /* the plant (read only) for logging */
uint64_t hal_sim_tick(void);
uint32_t hal_sim_tick_period_us(void);
hal_sim_stop_t hal_sim_stop_reason(void);
const char *hal_sim_stop_text(void); /* one line: why the run ended ("" while running) */
/* Torque per physical leg the plant received over the last tick (after disable/fault/clamp). */
void hal_sim_applied_torque(double tau_nm[HAL_NLEGS]);
/* Torque per physical leg last commanded through hal_write_torques (N m). */
void hal_sim_commanded_torque(double tau_nm[HAL_NLEGS]);
bool hal_sim_drives_enabled(void);
/* TICK_CONTACT: ticks ended at a touchdown, and landings that happened inside an ordinary
 * tick (the look-ahead did not try them; 0 expected). Either pointer may be NULL. */
void hal_sim_sync_stats(uint32_t *synced, uint32_t *missed);

/* can_wire only (after hal_init, which clears it): tell tap of every frame the host side
 * sends and receives (hal_sim_wire_tap_t), e.g. to record the bus for the MCU's drive-link
 * PIL; and the host side's policy (mode, counters). NULL policy without the wire. */
void hal_sim_wire_set_tap(hal_sim_wire_tap_t tap, void *ctx);
const can_policy_t *hal_sim_wire_policy(void);

/* Faults the firmware reported via hal_report_fault (ring of 256, oldest overwritten). */
#define HAL_SIM_FAULT_LOG 256
uint32_t hal_sim_fault_count(void);
const hal_fault_t *hal_sim_fault_get(uint32_t k); /* NULL if k >= count or overwritten */

#endif /* HAL_SIM_H */
