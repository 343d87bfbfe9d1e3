/* cmd_sim.c - biped-sim: run the walker in the lockstep simulator (passive for now) and report each step */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal.h"
#include "sim/hal_sim.h"
#include "sim_report.h"

static const char USAGE[] =
    "usage: biped-sim [options]\n"
    "Walk the three-link biped in the lockstep host simulator and print one table row per step.\n"
    "Controller: passive (drives enabled, zero torque). Initial state: the impact map applied to\n"
    "the book gait's pre-impact state q- = (pi/8, -pi/8, 0.49647) rad,\n"
    "dq- = (1.5499, -2.03162, -0.43151) rad/s, leg A in stance at x = 0 (docs/simulator.md).\n"
    "\n"
    "  --steps N       stop after N impacts (default 10; 0 = no limit, needs --duration)\n"
    "  --duration T    stop at simulated time T s (default 60)\n"
    "  --impact RULE   contact (default: swing foot reaches the ground in front) or theta\n"
    "  --theta1d RAD   theta rule: impact when theta1 reaches RAD (default pi/8 = 0.3927)\n"
    "  --dt H          RK4 step in s (default 1e-4; the tick is split into equal substeps)\n"
    "  --adaptive      Dormand-Prince 5(4) instead of RK4 (--rtol, --atol; default 1e-10, 1e-12)\n"
    "  --tick US       control period in us (default 1000)\n"
    "  --realtime      pace ticks to the wall clock\n"
    "  --log FILE      write one CSV row per tick (columns below)\n"
    "  --noise SIGMA   Gaussian noise (rad) on hip encoders and IMU pitch (default 0)\n"
    "  --seed N        noise seed (default 1)\n"
    "  --events        print every graze, scuff and penetration event\n"
    "  --quiet         no table, no summary (errors and the fall message still go to stderr)\n"
    "  --help          this text\n"
    "\n"
    "CSV columns: t_s tick stance_leg(A|B) step th1_rad th2_rad th3_rad dth1_rad_s dth2_rad_s\n"
    "  dth3_rad_s u1_nm u2_nm tau_a_nm tau_b_nm stance_x_m foot_x_m foot_z_m hip_z_m energy_j\n"
    "  ctl_s ctl_y1 ctl_y2 ctl_dy1 ctl_dy2 ctl_mode ctl_fault (model labels: 1 stance, 2 swing,\n"
    "  3 torso; the ctl_* columns are the controller's, empty for the passive run).\n"
    "Table: step, impact time, step length, period, speed (length/period), peak |u1| |u2| N m,\n"
    "  impact kinetic-energy loss J, min foot clearance mm outside the mid-stance graze zone,\n"
    "  grazes, firmware faults in the step, impact validity.\n"
    "Exit: 0 all requested steps walked (or the duration ran out with --steps 0), 1 fall or\n"
    "  steps not reached, 2 bad arguments.\n";

typedef struct {
    hal_sim_config_t sim;
    uint32_t tick_us;
    const char *log_path;
    bool quiet, events;
} opts_t;

static int bad_arg(const char *opt, const char *val, const char *want)
{
    fprintf(stderr, "biped-sim: %s: '%s' is not %s (try --help)\n", opt, val ? val : "(missing)", want);
    return 2;
}

static int num(const char *opt, const char *val, double lo, double hi, double *out)
{
    char want[96];
    snprintf(want, sizeof want, "a number in [%g, %g]", lo, hi);
    if (val == NULL) return bad_arg(opt, val, want);
    char *end = NULL;
    errno = 0;
    double v = strtod(val, &end);
    if (errno != 0 || end == val || *end != '\0' || !(v >= lo && v <= hi)) return bad_arg(opt, val, want);
    *out = v;
    return 0;
}

static int whole(const char *opt, const char *val, double lo, double hi, double *out)
{
    int rc = num(opt, val, lo, hi, out);
    if (rc == 0 && *out != floor(*out)) return bad_arg(opt, val, "a whole number");
    return rc;
}

/* Parse argv into o; 0 ok, 1 help printed, 2 bad argument. */
static int parse(int argc, char **argv, opts_t *o)
{
    double v = 0.0;
    bool steps_given = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        int rc = 0;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return 1;
        } else if (strcmp(a, "--adaptive") == 0) {
            o->sim.plant.adaptive = true;
            continue;
        } else if (strcmp(a, "--realtime") == 0) {
            o->sim.realtime = true;
            continue;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = true;
            continue;
        } else if (strcmp(a, "--events") == 0) {
            o->events = true;
            continue;
        } else if (strcmp(a, "--steps") == 0) {
            if ((rc = whole(a, val, 0, 1e6, &v)) == 0) o->sim.max_steps = (uint32_t)v, steps_given = true;
        } else if (strcmp(a, "--duration") == 0) {
            if ((rc = num(a, val, 1e-3, 1e5, &v)) == 0) o->sim.max_duration_s = v;
        } else if (strcmp(a, "--impact") == 0) {
            if (val != NULL && strcmp(val, "contact") == 0) o->sim.plant.rule = PLANT_RULE_CONTACT;
            else if (val != NULL && strcmp(val, "theta") == 0) o->sim.plant.rule = PLANT_RULE_THETA;
            else rc = bad_arg(a, val, "'contact' or 'theta'");
        } else if (strcmp(a, "--theta1d") == 0) {
            if ((rc = num(a, val, 0.01, 1.5, &v)) == 0) o->sim.plant.theta1d_rad = v;
        } else if (strcmp(a, "--dt") == 0) {
            if ((rc = num(a, val, 1e-7, 1e-2, &v)) == 0) o->sim.plant.h_s = v;
        } else if (strcmp(a, "--rtol") == 0) {
            if ((rc = num(a, val, 1e-14, 1e-2, &v)) == 0) o->sim.plant.rtol = v;
        } else if (strcmp(a, "--atol") == 0) {
            if ((rc = num(a, val, 1e-16, 1e-2, &v)) == 0) o->sim.plant.atol = v;
        } else if (strcmp(a, "--tick") == 0) {
            if ((rc = whole(a, val, 100, 100000, &v)) == 0) o->tick_us = (uint32_t)v;
        } else if (strcmp(a, "--log") == 0) {
            if (val == NULL || val[0] == '\0') rc = bad_arg(a, val, "a file name");
            o->log_path = val;
        } else if (strcmp(a, "--noise") == 0) {
            if ((rc = num(a, val, 0.0, 0.5, &v)) == 0) o->sim.enc_noise_rad = o->sim.imu_noise_rad = v;
        } else if (strcmp(a, "--seed") == 0) {
            if ((rc = whole(a, val, 0, 9007199254740992.0, &v)) == 0) o->sim.seed = (uint64_t)v;
        } else {
            fprintf(stderr, "biped-sim: unknown option '%s' (argument %d; try --help)\n", a, i);
            return 2;
        }
        if (rc != 0) return rc;
        i++; /* the option's value */
    }
    if (steps_given && o->sim.max_steps == 0 && o->sim.max_duration_s <= 0.0) o->sim.max_duration_s = 60.0;
    return 0;
}

/* ---- the controller slot: replace these two functions to plug a controller in ------ */

static void controller_init(void) { (void)hal_drives_enable(true); }

/* Passive: read the sensors (as a controller would) and command zero torque. */
static void controller_tick(sim_ctl_cols_t *cols)
{
    hal_sensors_t sens;
    static const q9_22_t zero_nm[HAL_NLEGS] = {0, 0};
    (void)hal_read_sensors(&sens);
    (void)hal_write_torques(zero_nm);
    sim_ctl_cols_clear(cols);
}

/* ---- logging ----------------------------------------------------------------------- */

static void logger_row(sim_report_t *rep, const sim_ctl_cols_t *cols)
{
    sim_tick_info_t ti;
    memset(&ti, 0, sizeof ti);
    ti.tick = hal_sim_tick();
    ti.t_s = 1e-6 * (double)hal_time_now_us();
    hal_sim_applied_torque(ti.tau_nm);
    ti.faults_total = hal_sim_fault_count();
    const hal_fault_t *f = ti.faults_total > 0 ? hal_sim_fault_get(ti.faults_total - 1) : NULL;
    ti.last_fault_code = f != NULL ? f->code : 0;
    sim_report_tick(rep, hal_sim_plant(), &ti, cols);
}

int main(int argc, char **argv)
{
    opts_t o;
    memset(&o, 0, sizeof o);
    hal_sim_config_default(&o.sim);
    o.sim.max_steps = 10;
    o.sim.max_duration_s = 60.0;
    o.tick_us = 1000;
    int rc = parse(argc, argv, &o);
    if (rc != 0) return rc == 1 ? 0 : 2;
    if (hal_sim_configure(&o.sim) != HAL_OK || hal_init(o.tick_us) != HAL_OK) {
        fprintf(stderr, "biped-sim: %s\n", hal_sim_error_text());
        return 2;
    }
    sim_report_t rep;
    char err[300];
    if (sim_report_open(&rep, o.log_path, o.quiet ? NULL : stdout, o.events, err, sizeof err) != 0) {
        fprintf(stderr, "biped-sim: %s\n", err);
        return 2;
    }
    sim_report_table_header(&rep);
    controller_init();
    sim_ctl_cols_t cols;
    sim_ctl_cols_clear(&cols);
    logger_row(&rep, &cols); /* tick 0: the initial state */
    hal_err_t e;
    while ((e = hal_wait_next_tick()) == HAL_OK || e == HAL_ERR_TIMEOUT) {
        controller_tick(&cols);
        logger_row(&rep, &cols);
    }
    sim_ctl_cols_clear(&cols);
    logger_row(&rep, &cols); /* the tick that ended the run */
    sim_report_summary(&rep, hal_sim_plant(), hal_sim_stop_text());
    if (sim_report_close(&rep, err, sizeof err) != 0) {
        fprintf(stderr, "biped-sim: %s\n", err);
        return 1;
    }
    hal_sim_stop_t why = hal_sim_stop_reason();
    if (why == HAL_SIM_FELL) {
        fprintf(stderr, "biped-sim: the walker fell: %s\n", plant_fall_message(hal_sim_plant()));
        return 1;
    }
    if (why == HAL_SIM_STEPS_DONE || (why == HAL_SIM_DURATION_DONE && o.sim.max_steps == 0)) return 0;
    fprintf(stderr, "biped-sim: %s: %u of %u steps walked\n", hal_sim_stop_text(),
            (unsigned)plant_impact_count(hal_sim_plant()), (unsigned)o.sim.max_steps);
    return 1;
}
