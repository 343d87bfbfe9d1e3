/* cmd_sim.c - biped-sim: the fixed-point firmware walks the biped in the lockstep host simulator; per-step table, CSV log */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host_sim/gait_zd.h"
#include "host_sim/optval.h"
#include "host_sim/outcheck.h"
#include "host_sim/sim_init.h"
#include "host_sim/sim_report.h"
#include "host_sim/sim_walk.h"

static const char USAGE[] =
    "usage: biped-sim [options]\n"
    "The fixed-point firmware (firmware/fw.h, fw_tick at 1 kHz) walks the three-link biped in the\n"
    "lockstep host simulator (hal/sim, host_sim/world/plant.h); one table row per step (docs/walking.md).\n"
    "Start-up: tick 0 runs INIT -> IDLE (healthy sensors, drives on), FW_CMD_WALK, then the WALK step.\n"
    "Initial state (--start): the gait's periodic orbit just after an impact (its zero-dynamics fixed\n"
    "point through the impact map; the book gait: its published pre-impact state), leg A in stance\n"
    "at x = 0.\n"
    "\n"
    "  --steps N         stop after N impacts (default 20; 0 = no limit, needs --duration)\n"
    "  --duration T      stop at simulated time T s (default 10 + 5 N s; 60 with --steps 0)\n"
    "  --gait G          default (compiled in, default), book (compiled in), or a .gait FILE\n"
    "  --controller C    hzd (default) or ctc (docs/controller.md)\n"
    "  --kp KP --kd KD   PD gains of v = -Kp y - Kd dy (default 100 s^-2, 20 s^-1)\n"
    "  --impact RULE     contact (default; theta for the book gait): the swing foot reaches the\n"
    "                    ground in front; theta: theta1 reaches theta1d (the foot may pass below\n"
    "                    the ground; the simulated contact switch then closes only at that impact)\n"
    "  --theta1d RAD     theta rule threshold (default: the gait's theta1_minus; book: pi/8)\n"
    "  --g G             gravity m/s^2 for the plant and the firmware's model (default 9.81), in\n"
    "                    [0.1, 15.75]: above 15.7538 the firmware's gravity term g1c = g (2 MH +\n"
    "                    3 m + 2 MT) r / 2 leaves Q9.22 (< 512 N m)\n"
    "  --dt H            RK4 step in s (default 1e-4)\n"
    "  --adaptive        Dormand-Prince 5(4) instead of RK4 (--rtol, --atol; default 1e-10, 1e-12)\n"
    "  --tick US         control period in us (default 1000)\n"
    "  --tick-sync M     contact (default): a tick in which the swing foot lands ends at the\n"
    "                    touchdown and the 1 ms grid restarts there (on an MCU: the contact\n"
    "                    switch's interrupt restarts SysTick); free: a fixed grid (plain SysTick)\n"
    "  --wire W          ideal (default): the firmware reads the sampled plant and its torque\n"
    "                    reaches the plant exactly; can: both cross biped-drives' CAN frames in\n"
    "                    memory (hal/sim/hal_sim_wire.h, docs/can.md): 12-bit torque commands,\n"
    "                    16/12-bit replies, readings one tick late, the firmware first runs at\n"
    "                    tick 1 and walks from tick 2. can implies --tick-sync free (the wire is\n"
    "                    lockstep with whole ticks; --tick-sync contact with it is an error) and\n"
    "                    allows no --noise and only deadline injections\n"
    "";

static const char USAGE_MORE[] =
    "  --clearance C     phase (default): the clearance column as described below; plant: the\n"
    "                    plant's own figure (outside the graze zone), as biped-drives prints it\n"
    "  --start S         orbit (default): the zero-dynamics orbit; needs a hybrid-invariant gait\n"
    "                    (residual <= 1e-3) and checks a gait file's dtheta1_minus fact against it\n"
    "                    (0.1 %); fixed-point: the fixed point of the closed-loop Poincare map\n"
    "                    (plant + ref_ctl with this controller, gains and 65 N m saturation, as\n"
    "                    biped-stability); dtheta1=X: the constraint surface at s = 1 with\n"
    "                    dtheta1- = X rad/s. Then the impact map\n"
    "  --orbit-grid N    intervals of the zero-dynamics analysis that finds the initial orbit's\n"
    "                    dtheta1-, even, 20..4000 (default 1000; biped-drives uses 400); not for\n"
    "                    the book gait\n"
    "  --debounce N      firmware contact debounce in ticks (default 2, fw_config_default); a\n"
    "                    landing seen by both switches (swing closed, stance open) swaps at once\n"
    "  --perturb F       scale the initial pre-impact velocity by (1 + F), F in [-0.5, 0.5]\n"
    "  --orbit-from K    the orbit line's max step-to-step change counts from step K (default 101,\n"
    "                    or N/2 + 1 when N < 200)\n"
    "  --inject K@TICK   inject a fault at a tick (repeatable, up to 8). K: imu-invalid imu-stale\n"
    "                    hip-a-invalid hip-a-stale hip-b-invalid hip-b-stale contact-invalid\n"
    "                    contact-stale drive-a drive-b deadline (2 ticks missed)\n"
    "  --realtime        pace ticks to the wall clock\n"
    "  --log FILE        write one CSV row per tick (columns below)\n"
    "  --noise SIGMA     Gaussian noise (rad) on hip encoders and IMU pitch (default 0)\n"
    "  --seed N          noise seed (default 1)\n"
    "  --events          print every graze, scuff and penetration event\n"
    "  --bench           print simulated seconds per wall second and the fw_tick wall time\n"
    "  --quiet           no table, no summary, no progress (errors and the fall message still\n"
    "                    go to stderr)\n"
    "  --help            this text\n"
    "\n";

static const char USAGE2[] =
    "CSV columns (one row per tick, tick 0 first): t_s tick stance_leg(A|B) step th1_rad th2_rad\n"
    "  th3_rad dth1_rad_s dth2_rad_s dth3_rad_s u1_nm u2_nm tau_a_nm tau_b_nm stance_x_m foot_x_m\n"
    "  foot_z_m hip_z_m energy_j, then the firmware's: ctl_s ctl_y1 ctl_y2 ctl_dy1 ctl_dy2 ctl_mode\n"
    "  (state 0 INIT 1 IDLE 2 WALK 3 FAULT) ctl_fault (latched fault code, fw_fault.h) ctl_stance\n"
    "  (A|B, the firmware's belief) ctl_u1_nm ctl_u2_nm ctl_compute_us (HAL time: 0 in lockstep).\n"
    "  Model labels: 1 stance, 2 swing, 3 torso. Full table: docs/simulator.md.\n"
    "Table: step, impact time, step length, period, speed (length/period), peak |u1| |u2| N m,\n"
    "  impact kinetic-energy loss J, min swing-foot clearance mm for s in [0.1, 0.4] U [0.6, 0.9]\n"
    "  (the gait tool's definition: away from lift-off, landing and the mid-stance graze;\n"
    "  s from the plant's theta1, sampled per tick, window edges interpolated),\n"
    "  grazes, firmware faults in the step, impact validity.\n"
    "Exit: 0 all requested steps walked (or the duration ran out with --steps 0) with no firmware\n"
    "  fault, 1 a fall, a firmware fault or steps not reached, 2 bad arguments.\n";

typedef struct {
    sim_walk_cfg_t w;
    const char *gait_name, *log_path;
    bool quiet, events, bench, impact_given, theta1d_given, duration_given, sync_given, clr_plant;
    double g_m_s2, perturb;
    double th1_plus_rad, th1_minus_rad; /* the gait's, for the clearance column's phase */
    uint32_t orbit_from;
    int orbit_grid; /* 0: sim_init's own */
    sim_start_t start;
} opts_t;

static const char PROG[] = "biped-sim"; /* for the messages */

/* The options without a value. Returns 1 if a is one of them. */
static int flag(const char *a, opts_t *o)
{
    if (strcmp(a, "--adaptive") == 0) o->w.sim.plant.adaptive = true;
    else if (strcmp(a, "--realtime") == 0) o->w.sim.realtime = true;
    else if (strcmp(a, "--quiet") == 0) o->quiet = true;
    else if (strcmp(a, "--events") == 0) o->events = true;
    else if (strcmp(a, "--bench") == 0) o->bench = true;
    else return 0;
    return 1;
}

/* --g: a number from G_MIN up to the largest g the firmware's model formats take with the
 * other parameters (sim_walk_model_range; 15.75 with the defaults), rounded down to 4
 * significant digits; a refusal names the limit hit 0.01 % above the edge. 0 or 2. */
#define G_MIN_M_S2 0.1
static int option_g(const char *a, const char *val, opts_t *o, double *out)
{
    model_params_t p = o->w.sim.plant.model;
    double lo = 0.0, hi = 0.0;
    char reason[360] = "the firmware takes no g";
    if (sim_walk_model_range(&o->w, &p, MODEL_PARAM_G, &lo, &hi) == 0) {
        p.g_m_s2 = hi * (1.0 + 1e-4); /* just beyond the edge: the limit hit there */
        char why[280];
        if (sim_walk_model_check(&p, &o->w.fw, &o->w.gait, why, sizeof why) != 0)
            snprintf(reason, sizeof reason, "above %.6g m/s^2 %s", hi, why);
        else
            snprintf(reason, sizeof reason, "the firmware's model formats take g up to %.6g m/s^2", hi);
        const double e = pow(10.0, floor(log10(hi)) - 3.0);
        hi = floor(hi / e) * e; /* 4 significant digits, never above the edge */
    }
    lo = fmax(lo, G_MIN_M_S2);
    char want[440];
    snprintf(want, sizeof want, "a number in [%g, %g] (%s)", lo, hi, reason);
    char *end = NULL;
    errno = 0;
    const double v = val != NULL ? strtod(val, &end) : (double)NAN;
    if (val == NULL || errno != 0 || end == val || *end != '\0' || !(v >= lo && v <= hi))
        return optval_bad(PROG, a, val, want);
    *out = v;
    return 0;
}

/* --start orbit | fixed-point | dtheta1=X (X in (0, 20] rad/s). 0 or 2. */
static int option_start(const char *a, const char *val, sim_start_t *st)
{
    static const char WANT[] = "orbit, fixed-point or dtheta1=X with X a rate in (0, 20] rad/s";
    if (val != NULL && strcmp(val, "orbit") == 0) st->kind = SIM_START_ORBIT;
    else if (val != NULL && strcmp(val, "fixed-point") == 0) st->kind = SIM_START_FIXED_POINT;
    else if (val != NULL && strncmp(val, "dtheta1=", 8) == 0) {
        char *end = NULL;
        errno = 0;
        const double v = strtod(val + 8, &end);
        if (errno != 0 || end == val + 8 || *end != '\0' || !(v > 0.0 && v <= 20.0))
            return optval_bad(PROG, a, val, WANT);
        st->kind = SIM_START_DTHETA1;
        st->dtheta1_rad_s = v;
    } else {
        return optval_bad(PROG, a, val, WANT);
    }
    return 0;
}

/* One option with its value. Returns 0, 2 (bad), or 3 (unknown option). */
static int option(const char *a, const char *val, opts_t *o)
{
    double v = 0.0;
    int c = 0, rc = 0;
    hal_sim_config_t *s = &o->w.sim;
    if (strcmp(a, "--steps") == 0) {
        if ((rc = optval_whole(PROG, a, val, 0, 1e6, &v)) == 0) s->max_steps = (uint32_t)v;
    } else if (strcmp(a, "--duration") == 0) {
        if ((rc = optval_num(PROG, a, val, 1e-3, 1e5, &v)) == 0) s->max_duration_s = v, o->duration_given = true;
    } else if (strcmp(a, "--gait") == 0) {
        if (val == NULL || val[0] == '\0') rc = optval_bad(PROG, a, val, "default, book or a gait file");
        o->gait_name = val;
    } else if (strcmp(a, "--controller") == 0) {
        if ((rc = optval_choice(PROG, a, val, "hzd", "ctc", &c)) == 0)
            o->w.fw.controller = c ? FW_CTL_CTC : FW_CTL_HZD;
    } else if (strcmp(a, "--kp") == 0) {
        if ((rc = optval_num(PROG, a, val, 0, 10000, &v)) == 0)
            o->w.fw.kp_per_s2 = (q16_15_t)lround(ldexp(v, FX_F_Q16_15));
    } else if (strcmp(a, "--kd") == 0) {
        if ((rc = optval_num(PROG, a, val, 0, 1000, &v)) == 0)
            o->w.fw.kd_per_s = (q16_15_t)lround(ldexp(v, FX_F_Q16_15));
    } else if (strcmp(a, "--impact") == 0) {
        if ((rc = optval_choice(PROG, a, val, "contact", "theta", &c)) == 0)
            s->plant.rule = c ? PLANT_RULE_THETA : PLANT_RULE_CONTACT, o->impact_given = true;
    } else if (strcmp(a, "--theta1d") == 0) {
        if ((rc = optval_num(PROG, a, val, 0.01, 1.5, &v)) == 0) s->plant.theta1d_rad = v, o->theta1d_given = true;
    } else if (strcmp(a, "--g") == 0) {
        if ((rc = option_g(a, val, o, &v)) == 0) o->g_m_s2 = v;
    } else if (strcmp(a, "--dt") == 0) {
        if ((rc = optval_num(PROG, a, val, 1e-7, 1e-2, &v)) == 0) s->plant.h_s = v;
    } else if (strcmp(a, "--rtol") == 0) {
        if ((rc = optval_num(PROG, a, val, 1e-14, 1e-2, &v)) == 0) s->plant.rtol = v;
    } else if (strcmp(a, "--atol") == 0) {
        if ((rc = optval_num(PROG, a, val, 1e-16, 1e-2, &v)) == 0) s->plant.atol = v;
    } else if (strcmp(a, "--tick") == 0) {
        if ((rc = optval_whole(PROG, a, val, 100, 100000, &v)) == 0) o->w.tick_us = (uint32_t)v;
    } else if (strcmp(a, "--tick-sync") == 0) {
        if ((rc = optval_choice(PROG, a, val, "contact", "free", &c)) == 0)
            s->tick_sync = c ? HAL_SIM_TICK_FREE : HAL_SIM_TICK_CONTACT, o->sync_given = true;
    } else if (strcmp(a, "--wire") == 0) {
        if ((rc = optval_choice(PROG, a, val, "ideal", "can", &c)) == 0) s->can_wire = c != 0;
    } else if (strcmp(a, "--clearance") == 0) {
        if ((rc = optval_choice(PROG, a, val, "phase", "plant", &c)) == 0) o->clr_plant = c != 0;
    } else if (strcmp(a, "--start") == 0) {
        rc = option_start(a, val, &o->start);
    } else if (strcmp(a, "--orbit-grid") == 0) {
        if ((rc = optval_whole(PROG, a, val, GAIT_ZD_MIN_INTERVALS, GAIT_ZD_MAX_INTERVALS, &v)) == 0 && (int)v % 2 != 0)
            rc = optval_bad(PROG, a, val, "an even whole number in [20, 4000]");
        if (rc == 0) o->orbit_grid = (int)v;
    } else if (strcmp(a, "--debounce") == 0) {
        if ((rc = optval_whole(PROG, a, val, 1, 100, &v)) == 0) o->w.fw.contact_debounce_ticks = (uint32_t)v;
    } else if (strcmp(a, "--perturb") == 0) {
        if ((rc = optval_num(PROG, a, val, -0.5, 0.5, &v)) == 0) o->perturb = v;
    } else if (strcmp(a, "--orbit-from") == 0) {
        if ((rc = optval_whole(PROG, a, val, 2, 1e6, &v)) == 0) o->orbit_from = (uint32_t)v;
    } else if (strcmp(a, "--log") == 0) {
        if (val == NULL || val[0] == '\0') rc = optval_bad(PROG, a, val, "a file name");
        o->log_path = val;
    } else if (strcmp(a, "--noise") == 0) {
        if ((rc = optval_num(PROG, a, val, 0.0, 0.5, &v)) == 0) s->enc_noise_rad = s->imu_noise_rad = v;
    } else if (strcmp(a, "--seed") == 0) {
        if ((rc = optval_whole(PROG, a, val, 0, 9007199254740992.0, &v)) == 0) s->seed = (uint64_t)v;
    } else if (strcmp(a, "--inject") == 0) {
        if (o->w.n_inj >= SIM_WALK_MAX_INJ) rc = optval_bad(PROG, a, val, "allowed: at most 8 injections");
        else if (sim_inject_parse(val, &o->w.inj[o->w.n_inj]) != 0)
            rc = optval_bad(PROG, a, val,
                            "KIND@TICK with a tick >= 1 and KIND one of: imu-invalid imu-stale hip-a-invalid "
                            "hip-a-stale hip-b-invalid hip-b-stale contact-invalid contact-stale drive-a "
                            "drive-b deadline");
        else o->w.n_inj++;
    } else {
        return 3;
    }
    return rc;
}

/* Parse argv into o; 0 ok, 1 help printed, 2 bad argument. */
static int parse(int argc, char **argv, opts_t *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            fputs(USAGE_MORE, stdout);
            fputs(USAGE2, stdout);
            return 1;
        }
        if (flag(a, o)) continue;
        int rc = option(a, val, o);
        if (rc == 3) return optval_unknown(PROG, a, i);
        if (rc != 0) return rc;
        i++; /* the option's value */
    }
    if (o->w.sim.can_wire) {
        if (o->sync_given && o->w.sim.tick_sync != HAL_SIM_TICK_FREE) {
            fprintf(stderr, "biped-sim: --wire can needs --tick-sync free (the CAN wire is lockstep with whole ticks)\n");
            return 2;
        }
        o->w.sim.tick_sync = HAL_SIM_TICK_FREE;
    }
    if (!o->duration_given)
        o->w.sim.max_duration_s = o->w.sim.max_steps > 0 ? 10.0 + 5.0 * (double)o->w.sim.max_steps : 60.0;
    return 0;
}

/* Gait, impact rule defaults, gravity and the initial state. 0 or 2 (message printed). */
static int setup(opts_t *o, sim_gait_t *gait)
{
    char err[300];
    if (sim_gait_load(o->gait_name, gait, err, sizeof err) != 0) {
        fprintf(stderr, "biped-sim: --gait: %s\n", err);
        return 2;
    }
    o->w.gait = gait->fx;
    o->th1_plus_rad = gait->g.theta1_plus_rad, o->th1_minus_rad = gait->g.theta1_minus_rad;
    plant_config_t *pc = &o->w.sim.plant;
    if (gait->is_book && !o->impact_given) pc->rule = PLANT_RULE_THETA; /* the book gait is defined with it */
    if (!o->theta1d_given) pc->theta1d_rad = gait->g.theta1_minus_rad;
    if (o->g_m_s2 > 0.0) {
        pc->model.g_m_s2 = o->g_m_s2;
        o->w.fw_model = pc->model;
        o->w.fw_model_set = true;
    }
    sim_start_t *st = &o->start;
    if (o->orbit_grid > 0) st->orbit_grid = o->orbit_grid;
    st->vel_scale = 1.0 + o->perturb;
    st->plant = *pc; /* the fixed point of this closed loop: plant, rule, controller, saturation */
    st->ctc = o->w.fw.controller == FW_CTL_CTC;
    st->kp_per_s2 = ldexp((double)o->w.fw.kp_per_s2, -FX_F_Q16_15);
    st->kd_per_s = ldexp((double)o->w.fw.kd_per_s, -FX_F_Q16_15);
    st->u_max_nm = ldexp((double)o->w.fw.u_max_nm, -FX_F_Q9_22);
    sim_start_info_t info;
    if (sim_init_start(gait, &pc->model, st, &o->w.sim.init, NULL, NULL, &info, err, sizeof err) != 0) {
        fprintf(stderr, "biped-sim: initial state: %s\n", err);
        return 2;
    }
    if (!o->quiet && st->kind == SIM_START_FIXED_POINT)
        printf("start: the closed-loop fixed point (plant + ref_ctl, control every %g s), dtheta1- %.6f rad/s, "
               "|P(x) - x| = %.2g after %d Newton iterations\n",
               pc->h_s, info.dtheta1_minus_rad_s, info.fixed_point_residual, info.newton_iterations);
    else if (!o->quiet && st->kind == SIM_START_DTHETA1)
        printf("start: the constraint surface at s = 1 with dtheta1- %.6f rad/s\n", info.dtheta1_minus_rad_s);
    return 0;
}

static double wall_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void print_end(const opts_t *o, const sim_walk_t *w, double wall_s)
{
    fw_telemetry_t t;
    fw_get_telemetry(&w->fw, &t);
    double sim_s = 1e-6 * (double)hal_time_now_us();
    if (!o->quiet)
        printf("firmware: state %s, %u stance swaps, %u saturated ticks, last fault %s, %u HAL errors\n",
               fw_state_name(t.state), (unsigned)t.stance_swaps, (unsigned)t.saturated_ticks,
               fw_fault_name(t.last_fault_code), (unsigned)t.hal_errors);
    if (!o->quiet && o->w.sim.tick_sync == HAL_SIM_TICK_CONTACT) {
        uint32_t synced = 0, missed = 0;
        hal_sim_sync_stats(&synced, &missed);
        printf("tick: touchdown-synchronous, %u ticks ended at a touchdown, %u landings inside an ordinary tick\n",
               (unsigned)synced, (unsigned)missed);
    }
    if (o->bench)
        printf("bench: %.3f simulated s in %.3f wall s: %.1f sim-s/wall-s (RK4 h = %g s%s, tick %u us); "
               "fw_tick wall time mean %.2f us, max %.1f us over %llu calls\n",
               sim_s, wall_s, wall_s > 0.0 ? sim_s / wall_s : 0.0, o->w.sim.plant.h_s,
               o->w.sim.plant.adaptive ? ", adaptive" : "", (unsigned)o->w.tick_us,
               w->ticks > 0 ? 1e6 * w->fw_wall_sum_s / (double)w->ticks : 0.0, 1e6 * w->fw_wall_max_s,
               (unsigned long long)w->ticks);
}

/* Exit status and the messages for the way the run ended. */
static int verdict(const opts_t *o, const sim_walk_t *w)
{
    fw_telemetry_t t;
    fw_get_telemetry(&w->fw, &t);
    const plant_t *p = hal_sim_plant();
    int rc = 0;
    if (!w->walk_cmd_ok) {
        fprintf(stderr, "biped-sim: the firmware did not reach IDLE at tick 0 (state %s): FW_CMD_WALK refused\n",
                fw_state_name(t.state));
        rc = 1;
    }
    if (t.state == FW_STATE_FAULT) {
        fprintf(stderr, "biped-sim: firmware fault %s (code %u) at t = %.3f s, step %u: drives disabled\n",
                fw_fault_name(t.fault_code), (unsigned)t.fault_code, 1e-6 * (double)t.fault_time_us,
                (unsigned)w->fault_step);
        rc = 1;
    }
    hal_sim_stop_t why = hal_sim_stop_reason();
    if (why == HAL_SIM_FELL) {
        fprintf(stderr, "biped-sim: FALL during step %u: %s\n", (unsigned)plant_impact_count(p) + 1u,
                plant_fall_message(p));
        return 1;
    }
    if (why == HAL_SIM_STEPS_DONE || (why == HAL_SIM_DURATION_DONE && o->w.sim.max_steps == 0)) return rc;
    fprintf(stderr, "biped-sim: %s: %u of %u steps walked\n", hal_sim_stop_text(), (unsigned)plant_impact_count(p),
            (unsigned)o->w.sim.max_steps);
    return 1;
}

static int run(opts_t *o)
{
    sim_walk_t *w = malloc(sizeof *w); /* large (fw_t + config); host only */
    if (w == NULL) {
        fprintf(stderr, "biped-sim: out of memory\n");
        return 1;
    }
    char err[300];
    sim_report_t rep;
    if (sim_walk_start(w, &o->w, err, sizeof err) != 0) {
        fprintf(stderr, "biped-sim: %s\n", err);
        free(w);
        return 2;
    }
    if (sim_report_open(&rep, o->log_path, o->quiet ? NULL : stdout, o->events, err, sizeof err) != 0) {
        fprintf(stderr, "biped-sim: %s\n", err);
        free(w);
        return 2;
    }
    if (!o->quiet && o->w.sim.max_steps >= 200) {
        rep.progress = stderr;
        rep.progress_every = 100;
        rep.steps_target = o->w.sim.max_steps;
    }
    uint32_t n = o->w.sim.max_steps;
    rep.orbit_from_step = o->orbit_from > 0 ? o->orbit_from : (n >= 200 || n == 0) ? 101u : n / 2u + 1u;
    if (!o->clr_plant) sim_report_set_phase(&rep, o->th1_plus_rad, o->th1_minus_rad);
    sim_report_table_header(&rep);
    double wall0 = wall_now_s();
    sim_walk_log(w, &rep, true); /* tick 0 */
    int t;
    while ((t = sim_walk_tick(w)) == 0) sim_walk_log(w, &rep, true);
    double wall_s = wall_now_s() - wall0;
    sim_walk_log(w, &rep, true); /* the tick that ended the run (the firmware did not run on it) */
    sim_report_summary(&rep, hal_sim_plant(), hal_sim_stop_text());
    sim_report_orbit(&rep);
    print_end(o, w, wall_s);
    int rc = sim_report_close(&rep, err, sizeof err) != 0 ? (fprintf(stderr, "biped-sim: %s\n", err), 1) : 0;
    if (t < 0) {
        fprintf(stderr, "biped-sim: hal_wait_next_tick failed\n");
        rc = 1;
    }
    int v = verdict(o, w);
    free(w);
    return rc != 0 ? rc : v;
}

int main(int argc, char **argv)
{
    opts_t o;
    memset(&o, 0, sizeof o);
    sim_walk_cfg_default(&o.w);
    sim_start_default(&o.start);
    o.w.sim.max_steps = 20;
    o.gait_name = "default";
    int rc = parse(argc, argv, &o);
    if (rc != 0) return rc == 1 ? outcheck_exit(PROG, 0, 2) : 2; /* 1: --help written */
    sim_gait_t gait;
    if ((rc = setup(&o, &gait)) != 0) return rc;
    return outcheck_exit(PROG, run(&o), 1);
}
