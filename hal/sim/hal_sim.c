/* hal_sim.c - lockstep simulator backend of hal.h: the plant advances only in hal_wait_next_tick */
/* SPDX-License-Identifier: MIT */
#include "hal/sim/hal_sim.h"

#include "hal/can/can_config.h"
#include "hal/sim/hal_sim_wire.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define MAX_INJ 16
#define PERIOD_MIN_US 100u
#define PERIOD_MAX_US 100000u

static const double PI = 3.14159265358979323846;

typedef struct { hal_sim_channel_t ch; hal_sim_sensor_fault_t mode; uint64_t from; } inj_sensor_t;
typedef struct { int leg; uint32_t code; uint64_t from; } inj_drive_t;
typedef struct { uint64_t at; uint32_t k; } inj_deadline_t;

static struct {
    hal_sim_config_t cfg;
    bool configured, initialised, enabled;
    char err[160];
    inj_sensor_t sens[MAX_INJ];
    inj_drive_t drv[MAX_INJ];
    inj_deadline_t dl[MAX_INJ];
    unsigned n_sens, n_drv, n_dl;
    struct { uint64_t at; hal_cmd_t cmd; } cmd[MAX_INJ]; /* the operator's schedule, in tick order */
    unsigned n_cmd, next_cmd;
    double wait_wall_s; /* wall-clock time inside the last hal_wait_next_tick */
    uint64_t waits;     /* hal_wait_next_tick calls returned since hal_init */
    plant_t plants[2];  /* the plant and, with TICK_CONTACT, a trial copy (see advance_tick) */
    plant_t *p;         /* the current one */
    uint32_t period_us;
    uint64_t tick;
    uint64_t time_us;   /* hal_time_now_us: tick * period (FREE), floor of t_s in us (CONTACT) */
    double t_s;         /* time of the current tick: grid_t0_s + grid_k * period */
    double grid_t0_s;   /* the tick grid's origin: 0, or the last touchdown (CONTACT) */
    uint64_t grid_k;
    uint32_t synced, sync_missed;
    hal_sim_stop_t stop;
    char stop_text[240];
    double tau_cmd_nm[HAL_NLEGS], tau_applied_nm[HAL_NLEGS];
    hal_sensors_t snap;
    uint64_t rng;
    struct timespec wall0;
    hal_fault_t faults[HAL_SIM_FAULT_LOG];
    uint32_t n_faults;
    hal_sim_wire_t wire; /* can_wire: the in-memory CAN transport */
} S;

/* ---- configuration ------------------------------------------------------------------ */

void hal_sim_config_default(hal_sim_config_t *c)
{
    memset(c, 0, sizeof *c);
    plant_config_default(&c->plant);
    const double qm[3] = HAL_SIM_BOOK_Q_MINUS, dqm[3] = HAL_SIM_BOOK_DQ_MINUS;
    double imp[2];
    if (model_impact(&c->plant.model, qm, dqm, c->init.q_rad, c->init.dq_rad_s, imp) != MODEL_OK) {
        memcpy(c->init.q_rad, qm, sizeof qm); /* never for valid params; keep something finite */
        memset(c->init.dq_rad_s, 0, sizeof c->init.dq_rad_s);
    }
    c->init.stance_leg = HAL_LEG_A;
    c->contact_threshold_m = 0.0; /* closes on touching the ground (docs/simulator.md) */
    c->seed = 1;
    c->wire_dir[0] = CAN_CFG_DIR_A;
    c->wire_dir[1] = CAN_CFG_DIR_B;
    c->wire_zero_rad[0] = 1e-6 * CAN_CFG_ZERO_A_URAD;
    c->wire_zero_rad[1] = 1e-6 * CAN_CFG_ZERO_B_URAD;
}

static const char *config_error(const hal_sim_config_t *c)
{
    if (!(c->max_duration_s >= 0.0 && c->max_duration_s <= 1e6)) return "max duration must be in [0, 1e6] s";
    if (!(c->contact_threshold_m >= 0.0 && c->contact_threshold_m < 0.1)) return "contact threshold must be in [0, 0.1) m";
    if (!(c->enc_noise_rad >= 0.0 && c->enc_noise_rad < 1.0) || !(c->imu_noise_rad >= 0.0 && c->imu_noise_rad < 1.0) ||
        !(c->imu_rate_noise_rad_s >= 0.0 && c->imu_rate_noise_rad_s < 10.0))
        return "sensor noise must be >= 0 (angles < 1 rad, rate < 10 rad/s)";
    if (c->contact_switch != HAL_SIM_CONTACT_AUTO && c->contact_switch != HAL_SIM_CONTACT_HEIGHT &&
        c->contact_switch != HAL_SIM_CONTACT_IMPACT)
        return "contact switch model must be AUTO, HEIGHT or IMPACT";
    if (c->tick_sync != HAL_SIM_TICK_FREE && c->tick_sync != HAL_SIM_TICK_CONTACT)
        return "tick sync must be FREE or CONTACT";
    if (!(c->drive_limit_nm >= 0.0 && c->drive_limit_nm < 500.0)) return "drive limit must be in [0, 500) N m";
    if (c->can_wire && c->tick_sync != HAL_SIM_TICK_FREE)
        return "the CAN wire needs tick sync FREE (it is lockstep with whole ticks)";
    if (c->can_wire && (c->enc_noise_rad > 0.0 || c->imu_noise_rad > 0.0 || c->imu_rate_noise_rad_s > 0.0 ||
                        c->enc_counts_per_rev > 0))
        return "the CAN wire takes no sensor noise or encoder quantisation (its frames quantise)";
    for (int i = 0; i < 2; i++) {
        if (c->wire_dir[i] != 1 && c->wire_dir[i] != -1) return "a drive's mounting direction must be +1 or -1";
        if (!(fabs(c->wire_zero_rad[i]) < 3.14159265358979)) return "a drive's zero must lie inside (-pi, pi) rad";
    }
    return NULL;
}

hal_err_t hal_sim_configure(const hal_sim_config_t *c)
{
    if (c == NULL) return HAL_ERR_ARG;
    const char *e = config_error(c);
    if (e != NULL) {
        snprintf(S.err, sizeof S.err, "hal_sim: %s", e);
        return HAL_ERR_ARG;
    }
    S.cfg = *c;
    S.configured = true;
    S.n_sens = S.n_drv = S.n_dl = S.n_cmd = S.next_cmd = 0;
    S.err[0] = '\0';
    return HAL_OK;
}

const char *hal_sim_error_text(void) { return S.err; }

hal_err_t hal_sim_inject_sensor(hal_sim_channel_t ch, hal_sim_sensor_fault_t mode, uint64_t from_tick)
{
    if ((unsigned)ch >= HAL_SIM_NCH || (mode != HAL_SIM_SENSOR_STALE && mode != HAL_SIM_SENSOR_INVALID) ||
        S.n_sens >= MAX_INJ || S.cfg.can_wire)
        return HAL_ERR_ARG;
    S.sens[S.n_sens++] = (inj_sensor_t){ch, mode, from_tick};
    return HAL_OK;
}

hal_err_t hal_sim_inject_drive_fault(int leg, uint32_t code, uint64_t from_tick)
{
    if ((leg != HAL_LEG_A && leg != HAL_LEG_B) || code == 0 || S.n_drv >= MAX_INJ || S.cfg.can_wire) return HAL_ERR_ARG;
    S.drv[S.n_drv++] = (inj_drive_t){leg, code, from_tick};
    return HAL_OK;
}

hal_err_t hal_sim_inject_missed_deadline(uint64_t at_tick, uint32_t k_ticks)
{
    if (at_tick == 0 || k_ticks == 0 || k_ticks > 100000u || S.n_dl >= MAX_INJ) return HAL_ERR_ARG;
    S.dl[S.n_dl++] = (inj_deadline_t){at_tick, k_ticks};
    return HAL_OK;
}

hal_err_t hal_sim_schedule_command(uint64_t at_tick, hal_cmd_t cmd)
{
    if ((cmd != HAL_CMD_WALK && cmd != HAL_CMD_STOP && cmd != HAL_CMD_REENABLE) || S.n_cmd >= MAX_INJ ||
        (S.n_cmd > 0 && at_tick < S.cmd[S.n_cmd - 1].at))
        return HAL_ERR_ARG;
    S.cmd[S.n_cmd].at = at_tick;
    S.cmd[S.n_cmd].cmd = cmd;
    S.n_cmd++;
    return HAL_OK;
}

hal_cmd_t hal_take_command(void)
{
    if (!S.initialised || S.next_cmd >= S.n_cmd || S.cmd[S.next_cmd].at > S.tick) return HAL_CMD_NONE;
    return S.cmd[S.next_cmd++].cmd;
}

double hal_sim_wait_wall_s(void) { return S.wait_wall_s; }

uint64_t hal_sim_waits(void) { return S.waits; }

/* ---- sensor model ------------------------------------------------------------------- */

static double rng_uniform(void) /* splitmix64 -> (0, 1) */
{
    uint64_t z = (S.rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static double gauss(double sigma) /* Box-Muller; draws nothing when sigma = 0 */
{
    if (sigma <= 0.0) return 0.0;
    double u1 = rng_uniform(), u2 = rng_uniform();
    return sigma * sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

static double wrap_pi(double a) { return a - 2.0 * PI * floor((a + PI) / (2.0 * PI)); }

static int32_t to_fx(double x, int frac) /* round to nearest, saturate */
{
    double v = x * ldexp(1.0, frac);
    if (!(v == v)) return 0;
    if (v >= 2147483647.0) return INT32_MAX;
    if (v <= -2147483648.0) return INT32_MIN;
    return (int32_t)lround(v);
}

static hal_sim_sensor_fault_t sensor_mode(hal_sim_channel_t ch)
{
    hal_sim_sensor_fault_t m = HAL_SIM_SENSOR_OK;
    for (unsigned i = 0; i < S.n_sens; i++)
        if (S.sens[i].ch == ch && S.tick >= S.sens[i].from && S.sens[i].mode > m) m = S.sens[i].mode;
    return m;
}

static void age_channel(hal_channel_t *c, hal_sim_sensor_fault_t mode, uint64_t dt_us)
{
    uint64_t a = (uint64_t)c->age_us + dt_us;
    c->age_us = a > UINT32_MAX ? UINT32_MAX : (uint32_t)a;
    if (mode == HAL_SIM_SENSOR_INVALID) c->valid = false;
}

static void set_channel(hal_channel_t *c, double angle_rad, double rate_rad_s)
{
    c->angle_rad = to_fx(wrap_pi(angle_rad), FX_F_Q2_29);
    c->rate_rad_s = to_fx(rate_rad_s, FX_F_Q5_26);
    c->age_us = 0;
    c->valid = true;
}

/* The swing-foot switch follows the height (HEIGHT, or AUTO with the contact rule), or never
 * closes during the swing (IMPACT, or AUTO with the theta rule): then only the rule's impact,
 * which makes that foot the stance foot, closes it. */
static bool swing_switch_by_height(void)
{
    if (S.cfg.contact_switch == HAL_SIM_CONTACT_HEIGHT) return true;
    if (S.cfg.contact_switch == HAL_SIM_CONTACT_IMPACT) return false;
    return S.cfg.plant.rule == PLANT_RULE_CONTACT;
}

/* HEIGHT model: closed at height <= threshold, except a foot at or above the ground that
 * moves up: it is leaving the ground (right after an impact the old stance foot is at
 * z = -z- >= 0 and lifts off at v_z+ > 0; a switch reads open then, docs/simulator.md).
 * Below the ground (z < 0, after a graze) the foot presses into it: closed. */
static bool swing_switch_closed(double z_m)
{
    if (z_m > S.cfg.contact_threshold_m) return false;
    if (z_m < 0.0) return true;
    const plant_state_t *s = &S.p->s;
    double vz = S.cfg.plant.model.r_m * (sin(s->q_rad[1]) * s->dq_rad_s[1] - sin(s->q_rad[0]) * s->dq_rad_s[0]);
    return !(vz > 0.0); /* z = r (cos t1 - cos t2): dz/dt = r (-sin t1 dt1 + sin t2 dt2) */
}

/* Take the snapshot of tick S.tick; dt_us is the time since the previous one. */
static void sample(uint64_t dt_us)
{
    const plant_state_t *s = &S.p->s;
    int st = s->stance_leg;
    double leg_rad[2], leg_rate[2];
    leg_rad[st] = s->q_rad[0], leg_rate[st] = s->dq_rad_s[0];
    leg_rad[1 - st] = s->q_rad[1], leg_rate[1 - st] = s->dq_rad_s[1];
    for (int i = 0; i < HAL_NLEGS; i++) {
        hal_sim_sensor_fault_t m = sensor_mode((hal_sim_channel_t)i);
        if (m != HAL_SIM_SENSOR_OK) {
            age_channel(&S.snap.hip[i], m, dt_us);
            continue;
        }
        double phi = s->q_rad[2] - leg_rad[i] + gauss(S.cfg.enc_noise_rad); /* phi_i = theta3 - theta_leg_i */
        if (S.cfg.enc_counts_per_rev > 0) {
            double lsb = 2.0 * PI / (double)S.cfg.enc_counts_per_rev;
            phi = lsb * round(phi / lsb);
        }
        set_channel(&S.snap.hip[i], phi, s->dq_rad_s[2] - leg_rate[i]);
    }
    hal_sim_sensor_fault_t m = sensor_mode(HAL_SIM_CH_IMU);
    if (m != HAL_SIM_SENSOR_OK)
        age_channel(&S.snap.imu_pitch, m, dt_us);
    else
        set_channel(&S.snap.imu_pitch, s->q_rad[2] + gauss(S.cfg.imu_noise_rad),
                    s->dq_rad_s[2] + gauss(S.cfg.imu_rate_noise_rad_s));
    m = sensor_mode(HAL_SIM_CH_CONTACT);
    if (m == HAL_SIM_SENSOR_OK) {
        double xz[2];
        plant_swing_foot(S.p, xz);
        S.snap.foot_contact[st] = true;
        S.snap.foot_contact[1 - st] = swing_switch_by_height() && swing_switch_closed(xz[1]);
        S.snap.contact_valid = true;
    } else if (m == HAL_SIM_SENSOR_INVALID) {
        S.snap.contact_valid = false;
    }
    for (int i = 0; i < HAL_NLEGS; i++) {
        S.snap.drive_fault[i] = 0;
        for (unsigned k = 0; k < S.n_drv; k++)
            if (S.drv[k].leg == i && S.tick >= S.drv[k].from) S.snap.drive_fault[i] = S.drv[k].code;
    }
}

/* ---- hal.h ---------------------------------------------------------------------------- */

hal_err_t hal_init(uint32_t tick_period_us)
{
    if (tick_period_us < PERIOD_MIN_US || tick_period_us > PERIOD_MAX_US) {
        snprintf(S.err, sizeof S.err, "hal_sim: tick period %u us outside [%u, %u]", (unsigned)tick_period_us,
                 PERIOD_MIN_US, PERIOD_MAX_US);
        return HAL_ERR_ARG;
    }
    if (!S.configured) {
        hal_sim_config_default(&S.cfg);
        S.configured = true;
    }
    S.initialised = false;
    S.p = &S.plants[0];
    plant_state_t s0 = S.cfg.init;
    s0.t_s = 0.0;
    if (plant_init(S.p, &S.cfg.plant, &s0) != PLANT_OK) {
        snprintf(S.err, sizeof S.err, "hal_sim: %.140s", plant_fall_message(S.p));
        return HAL_ERR_ARG;
    }
    S.period_us = tick_period_us;
    S.tick = 0;
    S.time_us = 0;
    S.t_s = S.grid_t0_s = 0.0;
    S.grid_k = 0;
    S.synced = S.sync_missed = 0;
    S.stop = HAL_SIM_RUNNING;
    S.stop_text[0] = '\0';
    S.enabled = false;
    memset(S.tau_cmd_nm, 0, sizeof S.tau_cmd_nm);
    memset(S.tau_applied_nm, 0, sizeof S.tau_applied_nm);
    S.n_faults = 0;
    S.rng = S.cfg.seed;
    memset(&S.snap, 0, sizeof S.snap);
    S.next_cmd = 0;
    S.waits = 0;
    sample(0);
    if (S.cfg.can_wire) {
        hal_sim_wire_init(&S.wire, tick_period_us, 0, NULL);
        for (int i = 0; i < 2; i++) hal_sim_wire_set_mount(&S.wire, i, S.cfg.wire_dir[i], S.cfg.wire_zero_rad[i]);
    }
    clock_gettime(CLOCK_MONOTONIC, &S.wall0);
    S.initialised = true;
    return HAL_OK;
}

uint64_t hal_time_now_us(void) { return S.initialised ? S.time_us : 0; }

/* The torque each drive produces over the tick starting at S.tick. */
static void applied_torque(double tau[HAL_NLEGS])
{
    for (int i = 0; i < HAL_NLEGS; i++) {
        double t = S.enabled ? S.tau_cmd_nm[i] : 0.0;
        for (unsigned k = 0; k < S.n_drv; k++)
            if (S.drv[k].leg == i && S.tick >= S.drv[k].from) t = 0.0; /* a faulted drive is limp */
        double lim = S.cfg.drive_limit_nm;
        if (lim > 0.0) t = fmax(-lim, fmin(lim, t));
        tau[i] = t;
    }
}

static void check_stop(void)
{
    const plant_t *p = S.p;
    double t_s = S.t_s;
    uint32_t n = plant_impact_count(p);
    if (plant_fall(p) != PLANT_FALL_NONE) {
        S.stop = HAL_SIM_FELL;
        snprintf(S.stop_text, sizeof S.stop_text, "fall: %.200s", plant_fall_message(p));
    } else if (S.cfg.max_steps > 0 && n >= S.cfg.max_steps) {
        S.stop = HAL_SIM_STEPS_DONE;
        snprintf(S.stop_text, sizeof S.stop_text, "walked %u steps in %.3f s", (unsigned)n, t_s);
    } else if (S.cfg.max_duration_s > 0.0 && t_s >= S.cfg.max_duration_s - 1e-9) {
        S.stop = HAL_SIM_DURATION_DONE;
        snprintf(S.stop_text, sizeof S.stop_text, "duration %.3f s reached after %u steps", t_s, (unsigned)n);
    }
}

/* Sleep to the wall-clock deadline of tick S.tick; true when more than a period late. */
static bool pace(void)
{
    uint64_t ns = (uint64_t)S.wall0.tv_nsec + S.time_us * 1000u;
    struct timespec target = {S.wall0.tv_sec + (time_t)(ns / 1000000000u), (long)(ns % 1000000000u)}, now;
    for (int i = 0; i < 100 && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &target, NULL) == EINTR; i++) {
    }
    clock_gettime(CLOCK_MONOTONIC, &now);
    double late_s = (double)(now.tv_sec - target.tv_sec) + 1e-9 * (double)(now.tv_nsec - target.tv_nsec);
    return late_s > 1e-6 * (double)S.period_us;
}

/* Could the swing foot land (contact rule) or theta1 reach theta1d (theta rule) within
 * dt_s? Conservative: 5 mm (1 mrad) plus three times the distance covered at the current
 * rate; a landing it misses is counted (sync_missed) and simply not synchronised. */
static bool impact_possible(double dt_s)
{
    const plant_state_t *s = &S.p->s;
    if (S.cfg.plant.rule == PLANT_RULE_THETA) {
        double gap = S.cfg.plant.theta1d_rad - s->q_rad[0];
        return gap <= 1e-3 + 3.0 * fmax(0.0, s->dq_rad_s[0]) * dt_s;
    }
    double xz[2];
    plant_swing_foot(S.p, xz);
    double r = S.cfg.plant.model.r_m;
    double vz = r * (sin(s->q_rad[1]) * s->dq_rad_s[1] - sin(s->q_rad[0]) * s->dq_rad_s[0]);
    return xz[0] > 0.0 && xz[1] <= 0.005 + 3.0 * fmax(0.0, -vz) * dt_s;
}

/* TICK_CONTACT: try the tick on the trial copy; if it lands, run the real plant only to
 * the located touchdown (+ SYNC_PAST_S, so that the re-integration with its own substeps
 * surely crosses) and return that length; else adopt the trial. */
#define SYNC_PAST_S 1e-9
static double sync_step(double dt_s)
{
    plant_t *trial = (S.p == &S.plants[0]) ? &S.plants[1] : &S.plants[0];
    *trial = *S.p;
    uint32_t n0 = plant_impact_count(S.p);
    (void)plant_step(trial, dt_s, S.tau_applied_nm);
    const plant_impact_t *im = plant_impact_count(trial) > n0 ? plant_impact_get(trial, n0) : NULL;
    double d1 = im != NULL ? im->t_s - S.p->s.t_s + SYNC_PAST_S : dt_s;
    if (im == NULL || !(d1 > 0.0 && d1 < dt_s)) {
        S.p = trial; /* no landing inside (or at its very end): the trial is the tick */
        return dt_s;
    }
    (void)plant_step(S.p, d1, S.tau_applied_nm);
    if (plant_impact_count(S.p) > n0) {
        /* the new step's statistics start at its touchdown: the SYNC_PAST_S tail (the held
         * torque for 1 ns in the new roles, a numerical margin) is not a torque peak */
        S.p->step_peak_u_nm[0] = S.p->step_peak_u_nm[1] = 0.0;
        return d1;
    }
    if (plant_fall(S.p) != PLANT_FALL_NONE) return d1;
    (void)plant_step(S.p, dt_s - d1, S.tau_applied_nm); /* not re-found: an ordinary tick */
    return dt_s;
}

/* Integrate one tick with the torques in force; advance the clock. */
static void advance_tick(void)
{
    double dt_s = (double)S.period_us * 1e-6;
    if (S.cfg.can_wire) { /* hal_sim_wire.h's tick: exchange, step, receive */
        uint64_t t_k_us = S.time_us;
        hal_sim_wire_exchange(&S.wire, S.p, t_k_us, S.tau_applied_nm);
        double lim = S.cfg.drive_limit_nm;
        for (int i = 0; i < HAL_NLEGS && lim > 0.0; i++) S.tau_applied_nm[i] = fmax(-lim, fmin(lim, S.tau_applied_nm[i]));
        (void)plant_step(S.p, dt_s, S.tau_applied_nm);
        S.tick++;
        S.time_us = S.tick * S.period_us;
        S.t_s = (double)S.time_us * 1e-6;
        hal_sim_wire_receive(&S.wire, t_k_us, S.time_us);
        return;
    }
    applied_torque(S.tau_applied_nm);
    uint32_t n0 = plant_impact_count(S.p);
    bool try_sync = S.cfg.tick_sync == HAL_SIM_TICK_CONTACT && impact_possible(dt_s);
    double len_s = dt_s;
    if (try_sync) len_s = sync_step(dt_s);
    else (void)plant_step(S.p, dt_s, S.tau_applied_nm);
    S.tick++;
    if (S.cfg.tick_sync != HAL_SIM_TICK_CONTACT) {
        S.time_us = S.tick * S.period_us;
        S.t_s = (double)S.time_us * 1e-6;
        return;
    }
    if (len_s < dt_s) { /* ended at the touchdown: the grid restarts there */
        S.grid_t0_s = S.p->s.t_s;
        S.grid_k = 0;
        if (S.synced < UINT32_MAX) S.synced++;
    } else {
        S.grid_k++;
        if (plant_impact_count(S.p) > n0 && S.sync_missed < UINT32_MAX) S.sync_missed++;
    }
    S.t_s = S.grid_t0_s + (double)S.grid_k * dt_s;
    uint64_t us = (uint64_t)floor(S.t_s * 1e6 + 1e-6); /* +1e-6 us: 0.999999.. ticks is 1 */
    S.time_us = us > S.time_us ? us : S.time_us;        /* never back */
}

static double wall_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static hal_err_t wait_next_tick(void);

hal_err_t hal_wait_next_tick(void)
{
    const double t0_s = wall_now_s();
    const hal_err_t e = wait_next_tick();
    S.wait_wall_s = wall_now_s() - t0_s;
    S.waits++;
    return e;
}

static hal_err_t wait_next_tick(void)
{
    if (!S.initialised) return HAL_ERR_STATE;
    if (S.stop != HAL_SIM_RUNNING) return HAL_ERR_STOP;
    uint64_t n = 1;
    bool late = false;
    for (unsigned i = 0; i < S.n_dl; i++) {
        if (S.dl[i].at == S.tick + 1) {
            n += S.dl[i].k;
            late = true;
        }
    }
    uint64_t done = 0, t0_us = S.time_us;
    while (done < n && S.stop == HAL_SIM_RUNNING) {
        advance_tick();
        done++;
        check_stop();
    }
    sample(S.time_us - t0_us);
    if (S.cfg.realtime && pace()) late = true;
    if (S.stop != HAL_SIM_RUNNING) return HAL_ERR_STOP;
    return late ? HAL_ERR_TIMEOUT : HAL_OK;
}

hal_err_t hal_read_sensors(hal_sensors_t *out)
{
    if (out == NULL) return HAL_ERR_ARG;
    if (!S.initialised) return HAL_ERR_STATE;
    if (S.cfg.can_wire) hal_sim_wire_sensors(&S.wire, S.time_us, out);
    else *out = S.snap;
    return HAL_OK;
}

hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (torque_nm == NULL) return HAL_ERR_ARG;
    if (!S.initialised || !S.enabled) return HAL_ERR_STATE;
    for (int i = 0; i < HAL_NLEGS; i++) S.tau_cmd_nm[i] = ldexp((double)torque_nm[i], -FX_F_Q9_22);
    return S.cfg.can_wire ? hal_sim_wire_write(&S.wire, torque_nm) : HAL_OK;
}

hal_err_t hal_drives_enable(bool enable)
{
    if (!S.initialised) return HAL_ERR_STATE;
    if (S.cfg.can_wire && hal_sim_wire_enable(&S.wire, enable, S.time_us) != HAL_OK) return HAL_ERR_STATE;
    S.enabled = enable;
    memset(S.tau_cmd_nm, 0, sizeof S.tau_cmd_nm); /* both transitions start from 0 N m */
    return HAL_OK;
}

void hal_report_fault(const hal_fault_t *fault)
{
    if (fault == NULL) return;
    S.faults[S.n_faults % HAL_SIM_FAULT_LOG] = *fault;
    if (S.n_faults < UINT32_MAX) S.n_faults++;
}

/* ---- state of the run -------------------------------------------------------------- */

const plant_t *hal_sim_plant(void) { return S.p != NULL ? S.p : &S.plants[0]; }
uint64_t hal_sim_tick(void) { return S.tick; }
uint32_t hal_sim_tick_period_us(void) { return S.period_us; }
hal_sim_stop_t hal_sim_stop_reason(void) { return S.stop; }
const char *hal_sim_stop_text(void) { return S.stop_text; }
void hal_sim_wire_set_tap(hal_sim_wire_tap_t tap, void *ctx)
{
    S.wire.tap = tap;
    S.wire.tap_ctx = ctx;
}
const can_policy_t *hal_sim_wire_policy(void) { return S.cfg.can_wire ? &S.wire.pol : NULL; }
bool hal_sim_drives_enabled(void) { return S.enabled; }
uint32_t hal_sim_fault_count(void) { return S.n_faults; }

void hal_sim_sync_stats(uint32_t *synced, uint32_t *missed)
{
    if (synced != NULL) *synced = S.synced;
    if (missed != NULL) *missed = S.sync_missed;
}

void hal_sim_applied_torque(double tau_nm[HAL_NLEGS]) { memcpy(tau_nm, S.tau_applied_nm, sizeof S.tau_applied_nm); }
void hal_sim_commanded_torque(double tau_nm[HAL_NLEGS]) { memcpy(tau_nm, S.tau_cmd_nm, sizeof S.tau_cmd_nm); }

const hal_fault_t *hal_sim_fault_get(uint32_t k)
{
    if (k >= S.n_faults || S.n_faults - k > HAL_SIM_FAULT_LOG) return NULL;
    return &S.faults[k % HAL_SIM_FAULT_LOG];
}
