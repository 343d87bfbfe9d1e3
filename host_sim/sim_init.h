/* sim_init.h - biped-sim's gait choice (compiled-in or file) and its documented initial state: the gait's orbit just after an impact */
/* SPDX-License-Identifier: MIT */
#ifndef SIM_INIT_H
#define SIM_INIT_H

#include <stdbool.h>
#include <stddef.h>

#include "host_sim/gait.h"
#include "model/model.h"
#include "host_sim/world/plant.h"
#include "firmware/gait.h"

/*
 * A gait as biped-sim uses it: the fixed-point gait the firmware runs (fx) and the same
 * gait in double (g) for the host side (initial state, reference controller).
 *   "default": fx = GAIT_DEFAULT (firmware/gaits.h), g = fx converted exactly to double;
 *   "book":    fx = GAIT_BOOK, g = gait_book() (host_sim/gait_textbook.h);
 *   else a .gait file (docs/gait.md) read by gait_read, fx = gait_to_fx(g).
 * is_book: the name is "book" (or the file's `name` is book): a gait defined with the
 * theta impact rule at pi/8 (docs/model.md, reference gaits).
 */
typedef struct {
    gait_t g;
    gait_fx_t fx;
    bool is_book;
    char label[80];
} sim_gait_t;

/* Returns 0, or -1 with a message ("file:line: ..." from gait_io) in err. */
int sim_gait_load(const char *name_or_path, sim_gait_t *out, char *err, size_t errlen);

/* gait_fx_t -> gait_t, exact (every Q2.29 value is a double); no facts. */
void sim_gait_from_fx(const gait_fx_t *fx, gait_t *out);

/* Below this hybrid-invariance residual (gait_zd_invariance_residual) the zero-dynamics orbit
 * is the gait's periodic orbit and the orbit start applies; above it the zero dynamics do not
 * survive the impact. 1e-3: coefficients rounded to 4 decimals stay below it (2.7e-4 for the
 * default gait), the book gait (1.9) and the classic theta2 = -theta1 gait (2.2) do not. */
#define SIM_INIT_INVARIANCE_TOL 1e-3

/* Where the walk starts (docs/walking.md, "Initial state"). */
typedef enum {
    SIM_START_ORBIT = 0,       /* the periodic orbit of the hybrid zero dynamics (the book gait: its
                                * published pre-impact state) */
    SIM_START_FIXED_POINT = 1, /* the fixed point of the closed-loop Poincare map (gait_stab, as
                                * biped-stability finds it) */
    SIM_START_DTHETA1 = 2      /* on the constraint surface at s = 1 with a given dtheta1- */
} sim_start_kind_t;

typedef struct {
    sim_start_kind_t kind;
    int orbit_grid;         /* intervals of gait_zd_analyse (0: 1000) */
    double dtheta1_rad_s;   /* SIM_START_DTHETA1: the pre-impact stance rate */
    double vel_scale;       /* the pre-impact velocity is scaled by this (0: 1) before the impact */
    /* SIM_START_FIXED_POINT: the closed loop whose fixed point is taken -- the plant (rule,
     * theta1d, integrator) and the controller (ref_ctl: law, PD gains, saturation) */
    plant_config_t plant;
    bool ctc;
    double kp_per_s2, kd_per_s, u_max_nm;
} sim_start_t;

/* Defaults: the orbit start, 1000 intervals, scale 1; for the fixed point plant_config_default
 * and ref_ctl_cfg_default's HZD, PD 100 / 20, 65 N m. */
void sim_start_default(sim_start_t *st);

/* What the start found. */
typedef struct {
    double dtheta1_minus_rad_s;  /* the pre-impact stance rate (before vel_scale) */
    double invariance_residual;  /* gait_zd_invariance_residual (0 for the book gait's start) */
    int newton_iterations;       /* SIM_START_FIXED_POINT: Newton's iterations */
    double fixed_point_residual; /* and |P(x) - x| there */
} sim_start_info_t;

/*
 * The initial state, leg A in stance at x = 0, t = 0, just after an impact:
 *  - SIM_START_ORBIT, the book gait: the impact map (eqs 7-8) applied to the published
 *    pre-impact state q- = (pi/8, -pi/8, 0.49647), dq- = (1.5499, -2.03162, -0.43151) (docs/model.md);
 *  - SIM_START_ORBIT, any other gait: its periodic orbit of the hybrid zero dynamics, the
 *    pre-impact state on the constraint surface at s = 1: q- = (theta1-, b_swing(1),
 *    b_torso(1)), dq- = (1, b_swing'(1) s', b_torso'(1) s') dtheta1-, s' = 1 / (theta1- -
 *    theta1+), dtheta1- the fixed point of the restricted Poincare map (gait_zd_analyse on
 *    orbit_grid intervals). Refused when the gait is not hybrid invariant (residual above
 *    SIM_INIT_INVARIANCE_TOL: the analysis does not apply), when it has no orbit, and when
 *    the gait file's dtheta1_minus fact (computed at this g) disagrees with the orbit
 *    (gait_zd_check_fact);
 *  - SIM_START_FIXED_POINT: the fixed point of the closed-loop Poincare map (plant + ref_ctl
 *    of st, gait_stab_fixed_point), Newton from the surface state of the zero-dynamics orbit
 *    (1.5 rad/s when there is none);
 *  - SIM_START_DTHETA1: the surface state at s = 1 with st->dtheta1_rad_s;
 * then dq- times st->vel_scale and the impact map. q_minus/dq_minus (may be NULL) receive the
 * pre-impact state, info (may be NULL) what was found. Returns 0, or -1 with a message in err.
 */
int sim_init_start(const sim_gait_t *gait, const model_params_t *p, const sim_start_t *st, plant_state_t *out,
                   double q_minus_rad[3], double dq_minus_rad_s[3], sim_start_info_t *info, char *err,
                   size_t errlen);

/* The orbit start (SIM_START_ORBIT, 1000 intervals, scale 1). *dth1_minus_rad_s (may be NULL)
 * receives the dtheta1- used. */
int sim_init_state(const sim_gait_t *gait, const model_params_t *p, plant_state_t *out, double *dth1_minus_rad_s,
                   char *err, size_t errlen);

/* The orbit start with the pre-impact velocity dq- scaled by vel_scale (a perturbation of the
 * orbit, e.g. 1.2 or 0.8) before the impact map. */
int sim_init_state_scaled(const sim_gait_t *gait, const model_params_t *p, double vel_scale, plant_state_t *out,
                          char *err, size_t errlen);

/* The pre-impact state of the orbit start (before the impact map). Same returns. */
int sim_init_pre_impact(const sim_gait_t *gait, const model_params_t *p, double q_rad[3], double dq_rad_s[3],
                        char *err, size_t errlen);

#endif /* SIM_INIT_H */
