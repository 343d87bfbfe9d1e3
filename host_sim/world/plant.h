/* plant.h - the host-simulator plant: swing-phase integration, impact location and rules, falls (double) */
/* SPDX-License-Identifier: MIT */
#ifndef PLANT_H
#define PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "model/model.h"

/*
 * The plant holds the walker's state in the model's labels (q = (theta1 stance,
 * theta2 swing, theta3 torso), model/model.h) plus the bookkeeping the labels hide:
 * which PHYSICAL leg is the stance leg (PLANT_LEG_A = HAL_LEG_A = 0, PLANT_LEG_B = 1)
 * and the world x of the stance foot. Torques enter per PHYSICAL leg; the plant maps
 * them to u1 (stance hip) and u2 (swing hip) itself, so a torque held over a tick in
 * which an impact happens stays on the same motor (its model label swaps).
 *
 * plant_step() integrates one control tick with the torque held (zero-order hold):
 * fixed-step RK4 (default 1e-4 s, the tick is split into ceil(dt/h) equal substeps) or
 * an embedded Dormand-Prince 5(4) with rtol/atol. Events (impact, graze, scuff) are
 * located to <= PLANT_EVENT_TOL_S by bisection on the trial length of one integrator
 * step from the substep start. Full rules: docs/simulator.md.
 *
 * No allocation; every loop is bounded. Not thread-safe (one instance per thread).
 */

#define PLANT_LEG_A 0
#define PLANT_LEG_B 1
#define PLANT_IMPACT_LOG 256 /* impacts kept (ring); older ones are overwritten */
#define PLANT_EVENT_LOG 256  /* graze/scuff/penetration events kept (ring) */
#define PLANT_EVENT_TOL_S 1e-11 /* bracket width at which event bisection stops */
#define PLANT_MAX_IMPACTS_PER_TICK 4 /* more = chattering: a fall */

typedef enum {
    PLANT_RULE_CONTACT = 0, /* impact when the swing foot reaches the ground in front, moving down */
    PLANT_RULE_THETA = 1    /* impact when theta1 reaches theta1d (foot may pass through the ground) */
} plant_rule_t;

typedef enum {
    PLANT_OK = 0,
    PLANT_FALLEN = 1,   /* the run is over: see plant_fall() / plant_fall_message() */
    PLANT_EARG = -2     /* a bad argument or configuration (message in plant_fall_message) */
} plant_status_t;

typedef enum {
    PLANT_FALL_NONE = 0,
    PLANT_FALL_HIP_LOW,        /* hip height r cos(theta1) < hip_min_frac * r (default 1/2) */
    PLANT_FALL_TORSO,          /* |theta3| > torso_max_rad (default pi/2) */
    PLANT_FALL_INVALID_IMPACT, /* an impact failed a validity check (stop_on_invalid) */
    PLANT_FALL_FOOT_DEEP,      /* contact rule: swing foot deeper than fall_depth_m */
    PLANT_FALL_CHATTER,        /* more than PLANT_MAX_IMPACTS_PER_TICK impacts in one tick */
    PLANT_FALL_NUMERIC         /* a non-finite state or the adaptive step underflowed */
} plant_fall_t;

/* Validity bits of an impact (0 = valid). */
#define PLANT_INV_FZ 1u       /* Fz <= 0: the ground would pull */
#define PLANT_INV_FRICTION 2u /* |Fx / Fz| > mu: the foot would slip */
#define PLANT_INV_LIFTOFF 4u  /* the new swing foot moves down (or not up) after impact */
#define PLANT_INV_MODEL 8u    /* model_impact failed */

typedef struct {
    model_params_t model;
    plant_rule_t rule;
    double theta1d_rad;    /* THETA rule threshold (pi/8 for the book gait) */
    bool adaptive;         /* false: RK4 at h_s; true: Dormand-Prince 5(4) */
    double h_s;            /* RK4 step (upper bound; the tick is split evenly), 1e-4 */
    double rtol, atol;     /* adaptive tolerances, 1e-10 and 1e-12 */
    double mu;             /* friction coefficient for the impact check, 0.7 */
    double graze_x_m;      /* |foot x| <= this at a downward ground crossing: a graze, 0.02 m */
    double fall_depth_m;   /* contact rule: swing foot this far below ground = fall, 0.05 m */
    double hip_min_frac;   /* fall when hip height < hip_min_frac * r, 0.5 */
    double torso_max_rad;  /* fall when |theta3| > this, pi/2 */
    bool stop_on_invalid;  /* an invalid impact ends the run (default true) */
} plant_config_t;

typedef struct {
    double q_rad[3];     /* model labels: stance, swing, torso */
    double dq_rad_s[3];
    int stance_leg;      /* physical leg in stance: PLANT_LEG_A or PLANT_LEG_B */
    double stance_x_m;   /* world x of the stance foot */
    double t_s;          /* simulated time */
} plant_state_t;

/* What happened at one impact, and the facts of the step it ended. */
typedef struct {
    uint32_t step;              /* 1 for the first impact of the run */
    double t_s;                 /* impact time */
    int stance_leg_before;      /* physical stance leg before the impact (the other after) */
    double step_length_m;       /* swing foot x relative to the stance foot at impact */
    double stance_x_after_m;    /* world x of the new stance foot */
    double q_minus_rad[3], dq_minus_rad_s[3]; /* pre-impact, old labels */
    double q_plus_rad[3], dq_plus_rad_s[3];   /* post-impact, new labels */
    double impulse_ns[2];       /* ground impulse (Fx, Fz) at the landing foot */
    double ke_minus_j, ke_plus_j; /* kinetic energy; loss = minus - plus */
    double swing_vz_plus_m_s;   /* new swing foot vertical velocity just after */
    uint32_t invalid;           /* PLANT_INV_* bits; 0 = valid */
    /* the step this impact ended (from the previous impact, or the run start) */
    double period_s;
    double peak_u_nm[2];        /* peak |u1|, |u2| (model labels) over the step */
    double min_clearance_m;     /* min foot height over the step outside the graze zone */
    double max_penetration_m;   /* max depth below ground over the step (>= 0), graze zone included */
    uint32_t grazes;            /* graze events during the step */
} plant_impact_t;

typedef enum {
    PLANT_EV_GRAZE = 0,   /* downward ground crossing with |x| <= graze_x_m (not an impact) */
    PLANT_EV_SCUFF = 1,   /* downward ground crossing behind the stance foot, x < -graze_x_m */
    PLANT_EV_PENETRATION = 2, /* end of an interval below ground: depth = its deepest point */
    PLANT_EV_FRONT_NOIMPACT = 3 /* THETA rule: downward crossing in front, passed through */
} plant_event_kind_t;

typedef struct {
    plant_event_kind_t kind;
    uint32_t step;   /* impacts so far when it happened */
    double t_s;      /* crossing time, or time of the deepest point */
    double x_m;      /* foot x relative to the stance foot */
    double depth_m;  /* PENETRATION: max depth (> 0); others 0 */
} plant_event_t;

typedef struct {
    plant_config_t cfg;
    plant_state_t s;
    plant_fall_t fall;
    char fall_msg[200];
    /* current step's running statistics */
    double step_t0_s, step_peak_u_nm[2], step_min_clear_m, step_max_pen_m;
    uint32_t step_grazes;
    /* current below-ground interval */
    bool pen_active;
    double pen_depth_m, pen_t_s, pen_x_m;
    double max_penetration_m, max_penetration_t_s; /* over the whole run */
    double h_adapt_s;        /* adaptive: next trial step */
    uint64_t n_rhs;          /* model_qddot evaluations (cost figure) */
    uint32_t n_grazes, n_scuffs; /* over the whole run */
    uint32_t n_impacts;      /* total; the ring holds the last PLANT_IMPACT_LOG */
    plant_impact_t impacts[PLANT_IMPACT_LOG];
    uint32_t n_events;
    plant_event_t events[PLANT_EVENT_LOG];
} plant_t;

/* Defaults: contact rule, theta1d = pi/8, RK4 at 1e-4 s, rtol 1e-10, atol 1e-12, mu 0.7,
 * graze_x 0.02 m, fall depth 0.05 m, hip 1/2 r, torso pi/2, stop on invalid. */
void plant_config_default(plant_config_t *cfg);

/* Validate cfg and the initial state, reset every log. Returns PLANT_OK or PLANT_EARG
 * (message in plant_fall_message). */
plant_status_t plant_init(plant_t *p, const plant_config_t *cfg, const plant_state_t *s0);

/* Advance by dt_s (> 0, <= 1 s) with torque tau_nm[leg] per PHYSICAL leg held. Returns
 * PLANT_OK, PLANT_FALLEN (state frozen at the fall; also when already fallen) or
 * PLANT_EARG. */
plant_status_t plant_step(plant_t *p, double dt_s, const double tau_nm[2]);

/* Model-label torques for the current stance leg: u1 = tau[stance], u2 = tau[other]. */
void plant_model_u(const plant_t *p, const double tau_nm[2], double u_nm[2]);

/* Swing foot (x, z) relative to the stance foot; hip height (m). */
void plant_swing_foot(const plant_t *p, double xz_m[2]);
double plant_hip_height_m(const plant_t *p);

plant_fall_t plant_fall(const plant_t *p);
const char *plant_fall_message(const plant_t *p); /* "" while walking */
const char *plant_fall_name(plant_fall_t f);

/* Impact number k (0-based, in order) or NULL if k >= count or overwritten. */
uint32_t plant_impact_count(const plant_t *p);
const plant_impact_t *plant_impact_get(const plant_t *p, uint32_t k);
uint32_t plant_event_count(const plant_t *p);
const plant_event_t *plant_event_get(const plant_t *p, uint32_t k);
const char *plant_event_name(plant_event_kind_t k);

/* Format the violations of an impact ("Fz = -3.1 N s <= 0; ...") into buf. */
void plant_impact_violation_text(const plant_t *p, const plant_impact_t *im, char *buf, unsigned len);

#endif /* PLANT_H */
