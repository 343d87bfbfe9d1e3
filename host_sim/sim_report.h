/* sim_report.h - biped-sim's per-tick CSV log, per-step table and run summary */
/* SPDX-License-Identifier: MIT */
#ifndef SIM_REPORT_H
#define SIM_REPORT_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "host_sim/world/plant.h"

/*
 * CSV (one row per control tick, after the tick's integration; docs/simulator.md):
 *   t_s, tick, stance_leg (A|B), step (impacts so far), th1_rad, th2_rad, th3_rad,
 *   dth1_rad_s, dth2_rad_s, dth3_rad_s (model labels: 1 = stance, 2 = swing, 3 = torso),
 *   u1_nm, u2_nm (torque held over the tick, model labels for the stance leg at the END
 *   of the tick), tau_a_nm, tau_b_nm (per physical leg), stance_x_m (world), foot_x_m,
 *   foot_z_m (swing foot relative to the stance foot), hip_z_m, energy_j,
 *   then the controller's columns ctl_s, ctl_y1, ctl_y2, ctl_dy1, ctl_dy2, ctl_mode
 *   (firmware state 0 INIT 1 IDLE 2 WALK 3 FAULT), ctl_fault (latched FW_FAULT_* code),
 *   ctl_stance (A|B: the stance leg the firmware believes), ctl_u1_nm, ctl_u2_nm (its
 *   torques, model labels of ITS stance leg), ctl_compute_us (its measured compute time,
 *   HAL time: 0 in the lockstep simulator); empty when the controller leaves them
 *   NaN / -1 (the passive controller).
 * Table (stdout unless quiet): one row per impact, printed when it is seen.
 */

/* Columns the controller fills (sim_ctl_cols_clear: all empty). */
typedef struct {
    double s;          /* phase */
    double y[2], dy[2]; /* outputs and rates */
    int mode;          /* controller mode/state, -1 = empty */
    int64_t fault;     /* latest fault code, -1 = empty */
    int stance;        /* the controller's stance leg 0 = A, 1 = B, -1 = empty */
    double u[2];       /* its torques u1, u2 (N m) */
    int64_t compute_us; /* its compute time, -1 = empty */
} sim_ctl_cols_t;

/* What the caller knows about one tick that the plant does not. */
typedef struct {
    uint64_t tick;
    double t_s;
    double tau_nm[2];       /* applied per physical leg over the tick */
    uint32_t faults_total;  /* faults the firmware reported so far */
    uint32_t last_fault_code;
} sim_tick_info_t;

typedef struct {
    FILE *csv;
    FILE *out;              /* table and summary; NULL when quiet */
    bool events;            /* print every graze/scuff/penetration event */
    FILE *progress;         /* a line every progress_every impacts (NULL: none) */
    uint32_t progress_every, steps_target;
    /* orbit figures (sim_report_orbit): from step orbit_from_step on, the largest
     * |dtheta1-(k) - dtheta1-(k-1)|; the last SIM_REPORT_LAST impacts' dtheta1-, period, speed */
    uint32_t orbit_from_step;
    double orbit_max_change, prev_dth1_minus;
#define SIM_REPORT_LAST 10
    double last_dth1[SIM_REPORT_LAST], last_period_s[SIM_REPORT_LAST], last_len_m[SIM_REPORT_LAST];
    /* the table's clearance column (sim_report_set_phase): min swing-foot height over the
     * step for the phase s in [0.1, 0.4] U [0.6, 0.9], the gait tool's definition
     * (host_sim/gait_zd.c): away from lift-off (s = 0), landing (s = 1) and the mid-stance
     * graze (s ~ 0.5). s = (theta1 - theta1+) / (theta1- - theta1+) of the plant's state,
     * sampled at every tick, window edges crossed between two ticks linearly interpolated.
     * Without a phase set, the plant's own figure (outside the graze zone |x| <= graze_x). */
    bool clr_phase_set;
    double clr_th1_plus_rad, clr_th1_minus_rad;
    double clr_min_m, clr_prev_s, clr_prev_z_m;
    bool clr_have_prev;
    uint32_t impacts_seen, events_seen, faults_at_step_start;
    /* the faults as of the previous tick: a row counts the faults before the tick that saw
     * its impact (that tick's firmware run computed on the post-impact state: the new step) */
    uint32_t faults_prev_tick, fault_code_prev_tick;
    uint64_t rows;
    double t_first_impact_s, x_first_impact_m;
    double t_last_s;
} sim_report_t;

void sim_ctl_cols_clear(sim_ctl_cols_t *c);

/* Open the CSV (path may be NULL: no log) and write its header. out = NULL: quiet.
 * Returns 0, or -1 with a message (naming the path and the system error) in err. */
int sim_report_open(sim_report_t *r, const char *csv_path, FILE *out, bool events, char *err, unsigned err_len);

/* Use the gait's phase for the clearance column (theta1_minus > theta1_plus). */
void sim_report_set_phase(sim_report_t *r, double theta1_plus_rad, double theta1_minus_rad);

/* One clearance sample (phase s, swing-foot height z): updates clr_min_m. Exposed for tests. */
void sim_report_clearance_sample(sim_report_t *r, double s, double z_m);
/* Start a new step's clearance (after an impact). */
void sim_report_clearance_reset(sim_report_t *r);

/* Print the table header (nothing when quiet). */
void sim_report_table_header(sim_report_t *r);

/* Log one tick: the CSV row, then a table row for each impact not yet printed. */
void sim_report_tick(sim_report_t *r, const plant_t *p, const sim_tick_info_t *ti, const sim_ctl_cols_t *ctl);

/* The run summary (steps, distance, speed, penetration, grazes, cost, why it ended). */
void sim_report_summary(const sim_report_t *r, const plant_t *p, const char *stop_text);

/* The orbit line: "orbit: ..." (nothing when quiet or fewer than 2 steps). */
void sim_report_orbit(const sim_report_t *r);

/* Close the CSV; returns 0 or -1 (write error, message in err). */
int sim_report_close(sim_report_t *r, char *err, unsigned err_len);

#endif /* SIM_REPORT_H */
