/* sim_walk.h - the closed loop of biped-sim: the fixed-point firmware (fw_loop_once) on the lockstep sim HAL, start-up, injection */
/* SPDX-License-Identifier: MIT */
#ifndef SIM_WALK_H
#define SIM_WALK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/fw.h"
#include "hal/sim/hal_sim.h"
#include "host_sim/sim_report.h"

/*
 * Start-up (docs/walking.md): sim_walk_start configures hal/sim (plant, initial state,
 * injected faults), hal_init(tick), fw_init (state INIT). Tick 0 (t = 0): fw_tick runs
 * INIT -> IDLE (first healthy sensor tick; the drives are enabled, zero torque, the
 * estimator picks the stance leg), then FW_CMD_WALK (IDLE -> WALK) and a second fw_tick
 * at the same time stamp computes the WALK torque, so the controller acts from t = 0.
 * Then each sim_walk_tick is the firmware's one loop pass, fw_loop_once: hal_wait_next_tick
 * (the plant integrates one period with the torque held), fw_notify_missed_tick on
 * HAL_ERR_TIMEOUT, fw_tick, the operator command of hal/sim's schedule if one is due. After
 * the run the drives are disabled (as fw_run does).
 * With sim.can_wire (biped-sim --wire can) the readings of tick k are the CAN replies of
 * tick k-1, so tick 0 has none: the firmware first runs at tick 1 (INIT -> IDLE, drives
 * enabled), FW_CMD_WALK follows that tick, and WALK acts from tick 2 -- the start-up of
 * biped-fwcan on vcan and of biped-drives --in-process.
 */

typedef enum {
    SIM_INJ_SENSOR = 0, /* hal_sim_inject_sensor(ch, mode, tick) */
    SIM_INJ_DRIVE = 1,  /* hal_sim_inject_drive_fault(leg, code 0x51, tick) */
    SIM_INJ_DEADLINE = 2 /* hal_sim_inject_missed_deadline(tick, 2) */
} sim_inj_kind_t;

typedef struct {
    sim_inj_kind_t kind;
    hal_sim_channel_t ch;
    hal_sim_sensor_fault_t mode;
    int leg;
    uint64_t tick;
} sim_inject_t;

#define SIM_WALK_MAX_INJ 8
#define SIM_INJ_DRIVE_CODE 0x51u /* the drive fault code the simulated drive reports */

typedef struct {
    hal_sim_config_t sim;     /* plant, rule, initial state, stop conditions, sensors */
    uint32_t tick_us;         /* control period (1000) */
    fw_config_t fw;           /* firmware configuration (tick_us is set from tick_us) */
    gait_fx_t gait;           /* the gait the firmware runs */
    bool fw_model_set;        /* true: the firmware's model parameters are fw_model (e.g. g = 9.8) */
    model_params_t fw_model;
    sim_inject_t inj[SIM_WALK_MAX_INJ];
    unsigned n_inj;
} sim_walk_cfg_t;

typedef struct {
    fw_t fw;
    sim_walk_cfg_t cfg;
    bool walk_cmd_ok;         /* FW_CMD_WALK was accepted at tick 0 */
    uint32_t fault_step;      /* the step in which the firmware last entered FAULT (0: never): the
                               * plant's impacts then + 1, the table's numbering */
    uint64_t ticks;           /* fw_tick calls */
    double fw_wall_sum_s, fw_wall_max_s; /* wall-clock time of the firmware's part of each pass (fw_tick, the command; not the plant's wait) */
} sim_walk_t;

/* Defaults: hal_sim_config_default (contact rule, book-gait start), 1000 us,
 * fw_config_default, GAIT_DEFAULT, firmware model parameters MODEL_FX_PARAMS_DEFAULT. */
void sim_walk_cfg_default(sim_walk_cfg_t *c);

/* Parse "KIND@TICK" (KIND: imu-invalid imu-stale hip-a-invalid hip-a-stale hip-b-invalid
 * hip-b-stale contact-invalid contact-stale drive-a drive-b deadline). 0 or -1. */
int sim_inject_parse(const char *text, sim_inject_t *out);
extern const char SIM_INJECT_KINDS[]; /* the list above, for help texts */

/* Whether the firmware takes the physical parameters p as its model: the host conversion
 * (model_fx_params_explain) and fw_set_model_params on a scratch instance (fw_init with cfg
 * and gait). 0, or -1 with the first limit hit in why ("... the gravity term g1c = ... N m is
 * outside Q9.22's range [-512, 512)"). */
int sim_walk_model_check(const model_params_t *p, const fw_config_t *cfg, const gait_fx_t *gait, char *why,
                         size_t whylen);
/* The values of parameter k the firmware takes with the others as in p (cfg's firmware
 * configuration and gait): model_param_range over sim_walk_model_check. 0 or -1. */
int sim_walk_model_range(const sim_walk_cfg_t *cfg, const model_params_t *p, model_param_t k, double *lo, double *hi);

/* Configure, inject, hal_init, fw_init, start-up of tick 0. Returns 0, or -1 with a
 * message in err (a bad configuration). */
int sim_walk_start(sim_walk_t *w, const sim_walk_cfg_t *cfg, char *err, size_t errlen);

/* One tick. Returns 0 (the tick ran), 1 (the run is over: hal_sim_stop_reason), -1 (a HAL
 * wait error). The drives are disabled when it returns non-zero. */
int sim_walk_tick(sim_walk_t *w);

/* The controller's CSV columns from the firmware telemetry. */
void sim_walk_cols(const sim_walk_t *w, sim_ctl_cols_t *cols);

/* One logger row (tick info from hal/sim) into the report. */
void sim_walk_log(const sim_walk_t *w, sim_report_t *rep, bool with_ctl);

#endif /* SIM_WALK_H */
