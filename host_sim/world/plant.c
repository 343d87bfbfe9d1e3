/* plant.c - the host-simulator plant: RK4 / Dormand-Prince swing phase, located impacts, grazes, falls */
/* SPDX-License-Identifier: MIT */
#include "host_sim/world/plant.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NY 6                     /* y = (q, dq) */
#define PEN_EPS_M 1e-9           /* deeper than this counts as below ground */
#define ADAPT_MAX_TRIES 60       /* rejected trial steps before giving up */
#define ADAPT_H_MIN_S 1e-12
#define ADAPT_MAX_STEPS 200000u  /* accepted steps per tick, a bound only */
#define REM_EPS_S 1e-12          /* a tick remainder below this is done */

static const double PI = 3.14159265358979323846;

void plant_config_default(plant_config_t *cfg)
{
    cfg->model = MODEL_PARAMS_DEFAULT;
    cfg->rule = PLANT_RULE_CONTACT;
    cfg->theta1d_rad = PI / 8.0;
    cfg->adaptive = false;
    cfg->h_s = 1e-4;
    cfg->rtol = 1e-10;
    cfg->atol = 1e-12;
    cfg->mu = 0.7;
    cfg->graze_x_m = 0.02;
    cfg->fall_depth_m = 0.05;
    cfg->hip_min_frac = 0.5;
    cfg->torso_max_rad = PI / 2.0;
    cfg->stop_on_invalid = true;
}

/* ---- dynamics and integrators ------------------------------------------------ */

/* y' = (dq, D^-1 (B u - C dq - G)), eq (1) via model_qddot. */
static void rhs(plant_t *p, const double u[2], const double y[NY], double dy[NY])
{
    model_qddot(&p->cfg.model, y, y + 3, u, dy + 3);
    dy[0] = y[3];
    dy[1] = y[4];
    dy[2] = y[5];
    p->n_rhs++;
}

static void axpy(double out[NY], const double y[NY], double h, const double k[NY])
{
    for (int i = 0; i < NY; i++) out[i] = y[i] + h * k[i];
}

/* Classical RK4, one step of length h. */
static void rk4(plant_t *p, const double u[2], const double y0[NY], double h, double y1[NY])
{
    double k1[NY], k2[NY], k3[NY], k4[NY], t[NY];
    rhs(p, u, y0, k1);
    axpy(t, y0, 0.5 * h, k1);
    rhs(p, u, t, k2);
    axpy(t, y0, 0.5 * h, k2);
    rhs(p, u, t, k3);
    axpy(t, y0, h, k3);
    rhs(p, u, t, k4);
    for (int i = 0; i < NY; i++) y1[i] = y0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* Dormand-Prince 5(4): y1 the 5th-order solution, err = y5 - y4 (may be NULL). */
static void dp45(plant_t *p, const double u[2], const double y0[NY], double h, double y1[NY], double err[NY])
{
    static const double A[6][6] = {
        {1.0 / 5.0, 0, 0, 0, 0, 0},
        {3.0 / 40.0, 9.0 / 40.0, 0, 0, 0, 0},
        {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0, 0, 0},
        {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0, 0},
        {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0},
        {35.0 / 384.0, 0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
    };
    static const double E[7] = {71.0 / 57600.0, 0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                                22.0 / 525.0, -1.0 / 40.0};
    double k[7][NY], t[NY];
    rhs(p, u, y0, k[0]);
    for (int s = 1; s < 7; s++) {
        for (int i = 0; i < NY; i++) {
            double acc = 0.0;
            for (int j = 0; j < s; j++) acc += A[s - 1][j] * k[j][i];
            t[i] = y0[i] + h * acc;
        }
        if (s == 6) memcpy(y1, t, sizeof t); /* row 6 of A is the 5th-order b (FSAL) */
        if (s < 6 || err != NULL) rhs(p, u, t, k[s]);
    }
    if (err == NULL) return;
    for (int i = 0; i < NY; i++) {
        double acc = 0.0;
        for (int s = 0; s < 7; s++) acc += E[s] * k[s][i];
        err[i] = h * acc;
    }
}

/* The step used for event location: one step of trial length h from y0. */
static void trial_step(plant_t *p, const double u[2], const double y0[NY], double h, double y1[NY])
{
    if (p->cfg.adaptive)
        dp45(p, u, y0, h, y1, NULL);
    else
        rk4(p, u, y0, h, y1);
}

/* ---- geometry and event functions ---------------------------------------------- */

static double foot_z(const plant_t *p, const double y[NY])
{
    return p->cfg.model.r_m * (cos(y[0]) - cos(y[1])); /* swing foot height */
}
static double foot_x(const plant_t *p, const double y[NY])
{
    return p->cfg.model.r_m * (sin(y[0]) - sin(y[1]));
}

typedef enum { EV_GROUND = 0, EV_THETA = 1 } ev_fn_t;

/* Both events are "g > 0 before, g <= 0 after". */
static double ev_g(const plant_t *p, ev_fn_t f, const double y[NY])
{
    return f == EV_GROUND ? foot_z(p, y) : p->cfg.theta1d_rad - y[0];
}

/* Bisection on the trial length: returns tau in (0, h] with g(step(y0, tau)) <= 0 and
 * g > 0 at tau - PLANT_EVENT_TOL_S (or at 0); y_at is the state at tau. */
static double locate(plant_t *p, ev_fn_t f, const double u[2], const double y0[NY], double h, double y_at[NY])
{
    double lo = 0.0, hi = h, y[NY];
    for (int it = 0; it < 80 && hi - lo > PLANT_EVENT_TOL_S; it++) {
        double mid = 0.5 * (lo + hi);
        trial_step(p, u, y0, mid, y);
        if (ev_g(p, f, y) > 0.0)
            lo = mid;
        else
            hi = mid;
    }
    trial_step(p, u, y0, hi, y_at);
    return hi;
}

/* ---- logs -------------------------------------------------------------------------- */

static void log_event(plant_t *p, plant_event_kind_t kind, double t_s, double x_m, double depth_m)
{
    plant_event_t *e = &p->events[p->n_events % PLANT_EVENT_LOG];
    e->kind = kind;
    e->step = p->n_impacts;
    e->t_s = t_s;
    e->x_m = x_m;
    e->depth_m = depth_m;
    if (p->n_events < UINT32_MAX) p->n_events++;
}

static void set_fall(plant_t *p, plant_fall_t f, const char *msg)
{
    p->fall = f;
    /* step k is the one the k-th impact ends (the table's numbering): impacts so far + 1 */
    if (snprintf(p->fall_msg, sizeof p->fall_msg, "t = %.6f s, step %u: %s: %s", p->s.t_s,
                 (unsigned)p->n_impacts + 1u, plant_fall_name(f), msg) < 0)
        p->fall_msg[0] = '\0';
}

static void reset_step_stats(plant_t *p)
{
    p->step_t0_s = p->s.t_s;
    p->step_peak_u_nm[0] = p->step_peak_u_nm[1] = 0.0;
    p->step_min_clear_m = (double)INFINITY;
    p->step_max_pen_m = 0.0;
    p->step_grazes = 0;
}

static void close_penetration(plant_t *p)
{
    if (!p->pen_active) return;
    log_event(p, PLANT_EV_PENETRATION, p->pen_t_s, p->pen_x_m, p->pen_depth_m);
    p->pen_active = false;
}

/* Statistics and fall checks at an accepted state (the plant's current one). */
static void after_accept(plant_t *p)
{
    const double *y = p->s.q_rad;
    double yy[NY] = {y[0], y[1], y[2], p->s.dq_rad_s[0], p->s.dq_rad_s[1], p->s.dq_rad_s[2]};
    double z = foot_z(p, yy), x = foot_x(p, yy), r = p->cfg.model.r_m;
    if (fabs(x) > p->cfg.graze_x_m && z < p->step_min_clear_m) p->step_min_clear_m = z;
    if (z < -PEN_EPS_M) {
        if (!p->pen_active || -z > p->pen_depth_m) {
            p->pen_depth_m = -z;
            p->pen_t_s = p->s.t_s;
            p->pen_x_m = x;
        }
        p->pen_active = true;
        if (-z > p->step_max_pen_m) p->step_max_pen_m = -z;
        if (-z > p->max_penetration_m) {
            p->max_penetration_m = -z;
            p->max_penetration_t_s = p->s.t_s;
        }
    } else {
        close_penetration(p);
    }
    char msg[160];
    for (int i = 0; i < NY; i++) {
        if (!isfinite(yy[i])) {
            set_fall(p, PLANT_FALL_NUMERIC, "non-finite state");
            return;
        }
    }
    if (r * cos(y[0]) < p->cfg.hip_min_frac * r) {
        snprintf(msg, sizeof msg, "hip height %.4f m < %.4f m (theta1 = %.4f rad)", r * cos(y[0]),
                 p->cfg.hip_min_frac * r, y[0]);
        set_fall(p, PLANT_FALL_HIP_LOW, msg);
    } else if (fabs(y[2]) > p->cfg.torso_max_rad) {
        snprintf(msg, sizeof msg, "|theta3| = %.4f rad > %.4f rad", fabs(y[2]), p->cfg.torso_max_rad);
        set_fall(p, PLANT_FALL_TORSO, msg);
    } else if (p->cfg.rule == PLANT_RULE_CONTACT && z < -p->cfg.fall_depth_m) {
        snprintf(msg, sizeof msg, "swing foot %.4f m below ground (limit %.4f m) at x = %.4f m", -z,
                 p->cfg.fall_depth_m, x);
        set_fall(p, PLANT_FALL_FOOT_DEEP, msg);
    }
}

/* ---- the impact -------------------------------------------------------------------- */

static uint32_t check_impact(const plant_t *p, plant_impact_t *im, model_err_t e)
{
    uint32_t bad = 0;
    if (e != MODEL_OK) return PLANT_INV_MODEL;
    double fx = im->impulse_ns[0], fz = im->impulse_ns[1];
    if (!(fz > 0.0))
        bad |= PLANT_INV_FZ;
    else if (fabs(fx / fz) > p->cfg.mu)
        bad |= PLANT_INV_FRICTION;
    if (!(im->swing_vz_plus_m_s > 0.0)) bad |= PLANT_INV_LIFTOFF;
    return bad;
}

/* Apply eqs (7)-(8) at the located pre-impact state y, relabel, log. */
static void do_impact(plant_t *p, const double y[NY], double t_s)
{
    const model_params_t *mp = &p->cfg.model;
    plant_impact_t im;
    memset(&im, 0, sizeof im);
    im.step = p->n_impacts + 1;
    im.t_s = t_s;
    im.stance_leg_before = p->s.stance_leg;
    memcpy(im.q_minus_rad, y, sizeof im.q_minus_rad);
    memcpy(im.dq_minus_rad_s, y + 3, sizeof im.dq_minus_rad_s);
    im.step_length_m = foot_x(p, y);
    model_err_t e = model_impact(mp, im.q_minus_rad, im.dq_minus_rad_s, im.q_plus_rad, im.dq_plus_rad_s, im.impulse_ns);
    double v[2] = {0.0, 0.0};
    if (e == MODEL_OK) model_swing_foot_vel(mp, im.q_plus_rad, im.dq_plus_rad_s, v);
    im.swing_vz_plus_m_s = v[1];
    im.ke_minus_j = model_kinetic_j(mp, im.q_minus_rad, im.dq_minus_rad_s);
    im.ke_plus_j = e == MODEL_OK ? model_kinetic_j(mp, im.q_plus_rad, im.dq_plus_rad_s) : im.ke_minus_j;
    im.invalid = check_impact(p, &im, e);
    p->s.t_s = t_s;
    close_penetration(p);
    im.period_s = t_s - p->step_t0_s;
    im.peak_u_nm[0] = p->step_peak_u_nm[0];
    im.peak_u_nm[1] = p->step_peak_u_nm[1];
    im.min_clearance_m = p->step_min_clear_m;
    im.max_penetration_m = p->step_max_pen_m;
    im.grazes = p->step_grazes;
    if (e == MODEL_OK) {
        memcpy(p->s.q_rad, im.q_plus_rad, sizeof p->s.q_rad);
        memcpy(p->s.dq_rad_s, im.dq_plus_rad_s, sizeof p->s.dq_rad_s);
        p->s.stance_leg = p->s.stance_leg == PLANT_LEG_A ? PLANT_LEG_B : PLANT_LEG_A;
        p->s.stance_x_m += im.step_length_m;
    }
    im.stance_x_after_m = p->s.stance_x_m;
    p->impacts[p->n_impacts % PLANT_IMPACT_LOG] = im;
    if (p->n_impacts < UINT32_MAX) p->n_impacts++;
    reset_step_stats(p);
    if (im.invalid != 0 && (p->cfg.stop_on_invalid || e != MODEL_OK)) {
        char txt[160];
        plant_impact_violation_text(p, &im, txt, sizeof txt);
        set_fall(p, PLANT_FALL_INVALID_IMPACT, txt);
    }
}

void plant_impact_violation_text(const plant_t *p, const plant_impact_t *im, char *buf, unsigned len)
{
    if (len == 0) return;
    buf[0] = '\0';
    size_t n = 0;
    double fx = im->impulse_ns[0], fz = im->impulse_ns[1];
    if (im->invalid & PLANT_INV_MODEL) n += (size_t)snprintf(buf + n, len - n, "impact map failed; ");
    if (n < len && (im->invalid & PLANT_INV_FZ))
        n += (size_t)snprintf(buf + n, len - n, "Fz = %.4g N s <= 0; ", fz);
    if (n < len && (im->invalid & PLANT_INV_FRICTION))
        n += (size_t)snprintf(buf + n, len - n, "|Fx/Fz| = %.4g > mu = %.3g; ", fabs(fx / fz), p->cfg.mu);
    if (n < len && (im->invalid & PLANT_INV_LIFTOFF))
        n += (size_t)snprintf(buf + n, len - n, "new swing foot vz+ = %.4g m/s <= 0 (does not lift off); ",
                              im->swing_vz_plus_m_s);
    if (n >= 2 && n < len) buf[n - 2] = '\0';
}

/* ---- stepping ---------------------------------------------------------------------- */

static void pack(const plant_t *p, double y[NY])
{
    memcpy(y, p->s.q_rad, 3 * sizeof(double));
    memcpy(y + 3, p->s.dq_rad_s, 3 * sizeof(double));
}
static void unpack(plant_t *p, const double y[NY])
{
    memcpy(p->s.q_rad, y, 3 * sizeof(double));
    memcpy(p->s.dq_rad_s, y + 3, 3 * sizeof(double));
}

/* Events of the substep y0 -> y1 (length h, from the plant's time). Returns true when an
 * impact happened (the plant is then at the post-impact state and time), false to accept y1. */
static bool events(plant_t *p, const double u[2], const double y0[NY], double h, const double y1[NY])
{
    double t0 = p->s.t_s, tau_th = -1.0, yth[NY] = {0}; /* written by locate when tau_th >= 0 */
    if (p->cfg.rule == PLANT_RULE_THETA && ev_g(p, EV_THETA, y0) > 0.0 && ev_g(p, EV_THETA, y1) <= 0.0)
        tau_th = locate(p, EV_THETA, u, y0, h, yth);
    if (foot_z(p, y0) > 0.0 && foot_z(p, y1) <= 0.0) {
        double yg[NY], tau_g = locate(p, EV_GROUND, u, y0, h, yg);
        if (tau_th < 0.0 || tau_g < tau_th) {
            double x = foot_x(p, yg), gx = p->cfg.graze_x_m;
            if (p->cfg.rule == PLANT_RULE_CONTACT && x > gx) {
                do_impact(p, yg, t0 + tau_g);
                return true;
            }
            plant_event_kind_t k = x < -gx ? PLANT_EV_SCUFF : (x <= gx ? PLANT_EV_GRAZE : PLANT_EV_FRONT_NOIMPACT);
            if (k == PLANT_EV_GRAZE) p->step_grazes++, p->n_grazes++;
            if (k == PLANT_EV_SCUFF) p->n_scuffs++;
            log_event(p, k, t0 + tau_g, x, 0.0);
        }
    }
    if (tau_th >= 0.0) {
        do_impact(p, yth, t0 + tau_th);
        return true;
    }
    return false;
}

/* One accepted Dormand-Prince step of at most rem; false (and a fall) on step underflow. */
static bool adaptive_step(plant_t *p, const double u[2], const double y0[NY], double rem, double *h_out,
                          double y1[NY])
{
    bool truncated = p->h_adapt_s > rem;
    double h = truncated ? rem : p->h_adapt_s, err[NY];
    for (int k = 0; k < ADAPT_MAX_TRIES && h >= ADAPT_H_MIN_S; k++) {
        dp45(p, u, y0, h, y1, err);
        double en = 0.0;
        for (int i = 0; i < NY; i++) {
            double sc = p->cfg.atol + p->cfg.rtol * fmax(fabs(y0[i]), fabs(y1[i]));
            en = fmax(en, fabs(err[i]) / sc);
        }
        if (!isfinite(en)) en = 1e10;
        double fac = en > 0.0 ? 0.9 * pow(en, -0.2) : 5.0;
        fac = fmin(5.0, fmax(0.2, fac));
        if (en <= 1.0) {
            double hn = fmin(1.0, h * fac);
            p->h_adapt_s = truncated ? fmax(p->h_adapt_s, hn) : hn;
            *h_out = h;
            return true;
        }
        h *= fac;
        truncated = false;
    }
    set_fall(p, PLANT_FALL_NUMERIC, "adaptive step size underflow");
    return false;
}

plant_status_t plant_step(plant_t *p, double dt_s, const double tau_nm[2])
{
    if (p == NULL || tau_nm == NULL) return PLANT_EARG;
    if (p->fall != PLANT_FALL_NONE) return PLANT_FALLEN;
    if (!(dt_s > 0.0 && dt_s <= 1.0) || !isfinite(tau_nm[0]) || !isfinite(tau_nm[1])) return PLANT_EARG;
    double t_end = p->s.t_s + dt_s;
    double n_sub = ceil(dt_s / p->cfg.h_s - 1e-9);
    double h_fix = dt_s / (n_sub < 1.0 ? 1.0 : n_sub);
    uint32_t impacts = 0;
    uint32_t bound = p->cfg.adaptive ? ADAPT_MAX_STEPS : (uint32_t)n_sub + 2u * (PLANT_MAX_IMPACTS_PER_TICK + 2u);
    for (uint32_t it = 0; it < bound; it++) {
        double rem = t_end - p->s.t_s;
        if (rem <= REM_EPS_S) break;
        double u[2], y0[NY], y1[NY], h;
        plant_model_u(p, tau_nm, u);
        for (int i = 0; i < 2; i++)
            if (fabs(u[i]) > p->step_peak_u_nm[i]) p->step_peak_u_nm[i] = fabs(u[i]);
        pack(p, y0);
        if (p->cfg.adaptive) {
            if (!adaptive_step(p, u, y0, rem, &h, y1)) return PLANT_FALLEN;
        } else {
            h = fmin(h_fix, rem);
            rk4(p, u, y0, h, y1);
        }
        if (events(p, u, y0, h, y1)) {
            if (++impacts > PLANT_MAX_IMPACTS_PER_TICK && p->fall == PLANT_FALL_NONE)
                set_fall(p, PLANT_FALL_CHATTER, "too many impacts in one tick");
        } else {
            unpack(p, y1);
            p->s.t_s += h;
        }
        if (p->fall == PLANT_FALL_NONE) after_accept(p);
        if (p->fall != PLANT_FALL_NONE) return PLANT_FALLEN;
    }
    p->s.t_s = t_end;
    return PLANT_OK;
}

/* ---- set-up and accessors ---------------------------------------------------------- */

static const char *config_error(const plant_config_t *c)
{
    if (model_params_validate(&c->model) != MODEL_OK) return model_strerror(model_params_validate(&c->model));
    if (c->rule != PLANT_RULE_CONTACT && c->rule != PLANT_RULE_THETA) return "unknown impact rule";
    if (!(c->theta1d_rad > 0.0 && c->theta1d_rad < PI / 2.0)) return "theta1d must be in (0, pi/2) rad";
    if (!(c->h_s >= 1e-7 && c->h_s <= 1e-2)) return "integrator step h must be in [1e-7, 1e-2] s";
    if (!(c->rtol >= 1e-14 && c->rtol <= 1e-2) || !(c->atol >= 1e-16 && c->atol <= 1e-2))
        return "rtol must be in [1e-14, 1e-2] and atol in [1e-16, 1e-2]";
    if (!(c->mu > 0.0 && isfinite(c->mu))) return "mu must be finite and > 0";
    if (!(c->graze_x_m >= 0.0 && c->graze_x_m < c->model.r_m)) return "graze_x must be in [0, r) m";
    if (!(c->fall_depth_m > 0.0 && isfinite(c->fall_depth_m))) return "fall depth must be finite and > 0";
    if (!(c->hip_min_frac >= 0.0 && c->hip_min_frac < 1.0)) return "hip_min_frac must be in [0, 1)";
    if (!(c->torso_max_rad > 0.0 && c->torso_max_rad <= PI)) return "torso_max must be in (0, pi] rad";
    return NULL;
}

plant_status_t plant_init(plant_t *p, const plant_config_t *cfg, const plant_state_t *s0)
{
    if (p == NULL || cfg == NULL || s0 == NULL) return PLANT_EARG;
    memset(p, 0, sizeof *p);
    p->cfg = *cfg;
    const char *err = config_error(cfg);
    for (int i = 0; err == NULL && i < 3; i++)
        if (!isfinite(s0->q_rad[i]) || !isfinite(s0->dq_rad_s[i])) err = "initial state not finite";
    if (err == NULL && s0->stance_leg != PLANT_LEG_A && s0->stance_leg != PLANT_LEG_B)
        err = "stance leg must be PLANT_LEG_A (0) or PLANT_LEG_B (1)";
    if (err == NULL && !(isfinite(s0->stance_x_m) && isfinite(s0->t_s))) err = "stance x or t not finite";
    if (err != NULL) {
        snprintf(p->fall_msg, sizeof p->fall_msg, "bad plant configuration: %s", err);
        return PLANT_EARG;
    }
    p->s = *s0;
    p->h_adapt_s = cfg->h_s;
    reset_step_stats(p);
    return PLANT_OK;
}

void plant_model_u(const plant_t *p, const double tau_nm[2], double u_nm[2])
{
    u_nm[0] = tau_nm[p->s.stance_leg];     /* u1: stance hip */
    u_nm[1] = tau_nm[1 - p->s.stance_leg]; /* u2: swing hip */
}

void plant_swing_foot(const plant_t *p, double xz_m[2])
{
    double r = p->cfg.model.r_m;
    xz_m[0] = r * (sin(p->s.q_rad[0]) - sin(p->s.q_rad[1]));
    xz_m[1] = r * (cos(p->s.q_rad[0]) - cos(p->s.q_rad[1]));
}

double plant_hip_height_m(const plant_t *p) { return p->cfg.model.r_m * cos(p->s.q_rad[0]); }
plant_fall_t plant_fall(const plant_t *p) { return p->fall; }
const char *plant_fall_message(const plant_t *p) { return p->fall_msg; }
uint32_t plant_impact_count(const plant_t *p) { return p->n_impacts; }
uint32_t plant_event_count(const plant_t *p) { return p->n_events; }

const plant_impact_t *plant_impact_get(const plant_t *p, uint32_t k)
{
    if (k >= p->n_impacts || p->n_impacts - k > PLANT_IMPACT_LOG) return NULL;
    return &p->impacts[k % PLANT_IMPACT_LOG];
}

const plant_event_t *plant_event_get(const plant_t *p, uint32_t k)
{
    if (k >= p->n_events || p->n_events - k > PLANT_EVENT_LOG) return NULL;
    return &p->events[k % PLANT_EVENT_LOG];
}

const char *plant_fall_name(plant_fall_t f)
{
    switch (f) {
    case PLANT_FALL_NONE: return "none";
    case PLANT_FALL_HIP_LOW: return "hip too low";
    case PLANT_FALL_TORSO: return "torso beyond limit";
    case PLANT_FALL_INVALID_IMPACT: return "invalid impact";
    case PLANT_FALL_FOOT_DEEP: return "swing foot far below ground";
    case PLANT_FALL_CHATTER: return "impact chatter";
    case PLANT_FALL_NUMERIC: return "numerical failure";
    }
    return "unknown";
}

const char *plant_event_name(plant_event_kind_t k)
{
    switch (k) {
    case PLANT_EV_GRAZE: return "graze";
    case PLANT_EV_SCUFF: return "scuff";
    case PLANT_EV_PENETRATION: return "penetration";
    case PLANT_EV_FRONT_NOIMPACT: return "front-crossing";
    }
    return "unknown";
}
